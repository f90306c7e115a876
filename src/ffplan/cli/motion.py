"""Command-line options and helpers for trajectories (paper §2, eq. 7), shared by every manoeuvre.

The defaults and :func:`motion_report` live in the core (:mod:`ffplan.defaults`, :mod:`ffplan.motion`);
they are re-exported here for the commands.

Options, in command-line units::

    --speed V            speed limit along the path (cruise speed), m/s
    --accel A            acceleration and braking limit, m/s² ('inf': instantaneous)
    --steer-rate R       steering-rate limit of the road wheels, deg/s ('inf': none)
    --trajectory FILE    write the trajectory as CSV

Defaults for manoeuvres from rest (parking, moving off, shift, connect):

* ``--speed 1.0`` m/s (3.6 km/h): walking pace, the speed of a careful
  parking manoeuvre (automated parking systems stay below about 2 m/s);
* ``--accel 0.5`` m/s²: gentle, below the 1-2 m/s² passengers find comfortable,
  so that starting and stopping take about 2 s each;
* ``--steer-rate 30`` deg/s at the road wheels: about 450 deg/s at the steering
  wheel with a 15:1 steering ratio, a brisk driver or a power-steering
  actuator; turning the wheels from lock to lock (80°) takes 2.7 s.

Use in a command (the defaults go in the signature, as typer wants)::

    def park(..., speed: SpeedOpt = DEFAULT_SPEED, accel: AccelOpt = DEFAULT_ACCEL,
             steer_rate: SteerRateOpt = DEFAULT_STEER_RATE_DEG_S, trajectory: TrajectoryOpt = None):
        summary = motion_report(route, vehicle, speed, accel, steer_rate, trajectory)
        data = {**plan.as_dict(), **summary}                 # the --json object
        rows = motion_rows(summary)                          # (quantity, value, unit) for a table
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Optional

import typer

from ffplan.cli.options import output_file
from ffplan.motion import DEFAULT_ACCEL, DEFAULT_SPEED, DEFAULT_STEER_RATE_DEG_S, limits, motion_report, write_trajectory

__all__ = [
    "DEFAULT_SPEED",
    "DEFAULT_ACCEL",
    "DEFAULT_STEER_RATE_DEG_S",
    "SpeedOpt",
    "AccelOpt",
    "SteerRateOpt",
    "TrajectoryOpt",
    "speed_value",
    "limit_value",
    "output_file",
    "limits",
    "motion_report",
    "write_trajectory",
    "motion_rows",
    "motion_table",
]

def speed_value(value: Optional[float]) -> Optional[float]:
    """Callback: a speed in m/s, positive and finite, within ffplan's range (1 mm/s to 1000 m/s)."""
    from ffplan.cli.options import _callback
    from ffplan.validation import SPEED

    return _callback(SPEED)(value)


def limit_value(unit: str):
    """A callback for a positive limit in ``unit`` within its documented range, or inf for none.

    ``unit`` picks the range: ``deg/s`` a steering rate (:data:`ffplan.validation.STEER_RATE_DEG_S`),
    anything else an acceleration in m/s² (:data:`ffplan.validation.ACCEL`).
    """
    from ffplan.cli.options import _callback
    from ffplan.validation import ACCEL, STEER_RATE_DEG_S

    return _callback(STEER_RATE_DEG_S if unit == "deg/s" else ACCEL)


SpeedOpt = Annotated[
    float,
    typer.Option(
        "--speed",
        metavar="V",
        callback=speed_value,
        help="Speed limit along the path (the cruise speed), m/s. 1 m/s is walking pace, a careful parking speed.",
    ),
]
AccelOpt = Annotated[
    float,
    typer.Option(
        "--accel",
        metavar="A",
        callback=limit_value("m/s²"),
        help=(
            "Acceleration and braking limit, m/s²; inf for instantaneous speed changes. "
            "0.5 m/s² is gentle (passengers find up to 1-2 m/s² comfortable)."
        ),
    ),
]
SteerRateOpt = Annotated[
    float,
    typer.Option(
        "--steer-rate",
        metavar="DEG_S",
        callback=limit_value("deg/s"),
        help=(
            "Steering-rate limit of the road wheels, deg/s; inf for none. Steering set at standstill "
            "turns at this rate, and the vehicle slows where it would be exceeded. 30 deg/s at the "
            "wheels is about 450 deg/s at the steering wheel (15:1 ratio), a brisk driver."
        ),
    ),
]
TrajectoryOpt = Annotated[
    Optional[Path],
    typer.Option(
        "--trajectory",
        metavar="FILE.csv",
        callback=output_file, readable=False,
        help=(
            "Write the trajectory as CSV: t (s), s (m), x (m), y (m), heading_deg, steer_deg, "
            "speed (m/s, negative in reverse), steer_rate_deg_s, gear (forward/reverse/standstill); '-': stdout, "
            "the table then on stderr."
        ),
    ),
]


def motion_rows(summary: dict[str, object]) -> list[tuple[str, str, str]]:
    """Table rows (quantity, value, unit) for a trajectory summary."""
    from ffplan.output import fmt

    if summary.get("duration") is None:  # a path that cannot be driven has no trajectory
        return [("trajectory", "none", "; ".join(map(str, summary.get("motion_warnings") or [])))]
    slowed = "no"
    if summary.get("slowed_for_steer_rate"):
        slowed = f"yes, +{float(summary.get('time_added_for_steer_rate') or 0.0):.2f} s"
    rows = [
        ("duration", fmt(summary["duration"], 2), "s"),
        ("distance driven", fmt(summary.get("driven_distance"), 2), "m"),
        ("peak speed", fmt(summary["peak_speed"], 2), "m/s"),
        ("peak steering rate", fmt(summary["peak_steer_rate_deg_s"], 1), "deg/s"),
        ("peak lateral acceleration", fmt(summary["peak_lateral_accel"], 2), "m/s²"),
        ("standstill steering time", fmt(summary["standstill_time"], 2), "s"),
        ("slowed for steering rate", slowed, ""),
    ]
    jump = float(summary.get("steer_jump_in_motion_deg") or 0.0)
    if jump > 0.0:
        rows.append(("steering jump while moving", fmt(jump, 2), "deg (not drivable)"))
    for warning in summary.get("motion_warnings") or []:
        rows.append(("warning", str(warning), ""))
    return rows


def motion_table(summary: dict[str, object], title: str = "Trajectory"):  # -> rich.table.Table
    """A rich table of :func:`motion_rows`."""
    from ffplan.output import table

    limit = summary.get("steer_rate_limit_deg_s")
    accel = summary.get("accel_limit")
    caption = (
        f"limits: speed {summary.get('speed_limit')} m/s, acceleration "
        f"{'none' if accel is None else f'{accel:g} m/s²'}, steering rate "
        f"{'none' if limit is None else f'{float(limit):g} deg/s'}"
    )
    return table(title, [("quantity", "left"), "value", ("unit", "left")], [list(r) for r in motion_rows(summary)],
                 caption=caption)

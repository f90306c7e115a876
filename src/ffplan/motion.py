"""Trajectories of a planned route in command-line units: the limits as the options give them, and the summary.

The options of every manoeuvre's trajectory (paper §2, eq. 7), with their
defaults in :mod:`ffplan.defaults`:

* ``speed``: speed limit along the path (the cruise speed), m/s (default 1.0);
* ``accel``: acceleration and braking limit, m/s² (inf or None: instantaneous; default 0.5);
* ``steer_rate``: steering-rate limit of the road wheels, **deg/s** (inf or None: none; default 30).

>>> limits(0.5, 30.0)
(0.5, 0.5235987755982988)
>>> limits(float("inf"), None)
(None, None)
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from ffplan.defaults import ACCEL, SPEED, STEER_RATE_DEG_S

__all__ = ["DEFAULT_SPEED", "DEFAULT_ACCEL", "DEFAULT_STEER_RATE_DEG_S", "limits", "motion_report",
           "write_trajectory"]

#: Default speed limit for manoeuvres from rest, m/s (:data:`ffplan.defaults.SPEED`).
DEFAULT_SPEED = SPEED
#: Default acceleration limit, m/s² (:data:`ffplan.defaults.ACCEL`).
DEFAULT_ACCEL = ACCEL
#: Default steering-rate limit of the road wheels, deg/s (:data:`ffplan.defaults.STEER_RATE_DEG_S`).
DEFAULT_STEER_RATE_DEG_S = STEER_RATE_DEG_S


def limits(accel: float | None, steer_rate_deg_s: float | None) -> tuple[float | None, float | None]:
    """Command-line limits (m/s², deg/s; inf or None: none) → core limits (m/s², rad/s or None)."""
    a = None if accel is None or math.isinf(accel) else float(accel)
    r = None if steer_rate_deg_s is None or math.isinf(steer_rate_deg_s) else math.radians(steer_rate_deg_s)
    return a, r


def write_trajectory(trajectory: Any, path: Path | str | None) -> None:
    """Write ``trajectory.columns()`` as CSV to ``path`` (atomically); nothing when ``path`` is None."""
    if path is None:
        return
    from ffplan.output import write_csv

    write_csv(trajectory.columns(), path)


def plan_motion(route: Any, vehicle: Any, speed: float = SPEED, accel: float | None = ACCEL,
                steer_rate: float | None = STEER_RATE_DEG_S, **kw: Any):
    """The trajectory along ``route`` with the limits in command-line units (``steer_rate`` in deg/s).

    Returns a :class:`ffplan.trajectory.Trajectory`; ``**kw`` go to
    :func:`ffplan.trajectory.plan_trajectory`.
    """
    from ffplan.trajectory import plan_trajectory

    a, r = limits(accel, steer_rate)
    return plan_trajectory(route, vehicle, speed=speed, accel=a, steer_rate=r, **kw)


def motion_report(
    route: Any,
    vehicle: Any,
    speed: float,
    accel: float | None,
    steer_rate: float | None,
    trajectory_path: Path | str | None = None,
    **kw: Any,
) -> dict[str, object]:
    """Plan the trajectory along ``route``, write it when asked, and return its summary.

    Parameters
    ----------
    route : ffplan.route.Route
    vehicle : ffplan.vehicle.Vehicle
    speed : float
        m/s (the ``--speed`` value).
    accel : float or None
        m/s² as given by ``--accel`` (inf or None: instantaneous).
    steer_rate : float or None
        **deg/s** as given by ``--steer-rate`` (inf or None: no limit).
    trajectory_path : path or None
        The ``--trajectory`` file.
    **kw
        Passed to :func:`ffplan.trajectory.plan_trajectory` (``start_speed``,
        ``end_speed``, ``start_steer``, ``end_steer``, ``step``).

    Returns
    -------
    dict
        :meth:`ffplan.trajectory.Trajectory.summary`, to merge into the command's JSON.
    """
    trajectory = plan_motion(route, vehicle, speed, accel, steer_rate, **kw)
    write_trajectory(trajectory, trajectory_path)
    return trajectory.summary()

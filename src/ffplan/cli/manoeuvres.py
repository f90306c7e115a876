"""Commands of the manoeuvres in motion and between configurations: ``lanechange``, ``overtake``,
``shift``, ``connect`` (paper §4.4, §3.1-3.2).

Each parses its options, calls one core planner, and renders the plan: a
table (or ``--json``), the path samples (``--csv``), the trajectory
(``--trajectory``) and a picture (``--png``). Files are written even for an
infeasible plan. Exit 0 feasible, 1 infeasible (the reason on stderr), 2 bad input.
"""

from __future__ import annotations

import contextlib
import math
import sys
from enum import Enum
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ffplan import defaults
from ffplan.cli.animate import DEFAULT_PLAYBACK, GifOpt, PlaybackOpt, write_animation
from ffplan.cli.motion import (
    DEFAULT_ACCEL,
    DEFAULT_SPEED,
    DEFAULT_STEER_RATE_DEG_S,
    AccelOpt,
    SpeedOpt,
    SteerRateOpt,
    TrajectoryOpt,
    limit_value,
    limits,
    motion_rows,
    speed_value,
    write_trajectory,
)
from ffplan.cli.options import (
    configuration,
    CurveName,
    JsonOpt,
    MaxSteerOpt,
    VehicleOpt,
    VehiclesDirOpt,
    finite_length,
    load_vehicle,
    non_negative_length,
    non_negative_speed,
    output_file,
    picture_file,
    positive_length,
    signed_length,
    steer_limit,
)
from ffplan.errors import EXIT_INFEASIBLE, FieldError, OptionError

#: Spacing of the path samples written by --csv, m.
PATH_STEP = defaults.PATH_STEP


#: The steering limit of the manoeuvres in motion (lane change, overtaking), default 15° (§4.4).
MaxSteerInMotionOpt = Annotated[
    float, typer.Option("--max-steer", metavar="DEG", callback=steer_limit,
                        help="Steering limit in motion, degrees (paper §4.4: 15); capped at the vehicle's.")
]
CsvOpt = Annotated[
    Optional[Path],
    typer.Option(
        "--csv",
        metavar="FILE.csv",
        callback=output_file, readable=False,
        help=(
            "Write the path samples as CSV (every 0.05 m): leg, gear, s (m), x (m), y (m), heading_deg, "
            "curvature (1/m), steer_deg; '-': stdout, the table then on stderr."
        ),
    ),
]
PngOpt = Annotated[
    Optional[Path],
    typer.Option("--png", metavar="FILE", callback=picture_file, readable=False, help="Draw the manoeuvre: .png, .svg or .pdf."),
]


# --------------------------------------------------------------------------- rendering


def _path_columns(route: Any, vehicle: Any) -> dict[str, Any]:
    from ffplan.output import route_columns

    return route_columns(route, vehicle, PATH_STEP)


def _write_files(plan: Any, route: Any, vehicle: Any, csv: Path | None, trajectory: Path | None,
                 png: Path | None, manoeuvre: str, columns: dict[str, Any] | None = None) -> None:
    from ffplan.output import write_csv

    if csv is not None:
        if columns is None:
            if route is not None:
                columns = _path_columns(route, vehicle)
            else:
                from ffplan.output import ROUTE_COLUMNS

                columns = {k: [] for k in ROUTE_COLUMNS}
        write_csv(columns, csv)
    if trajectory is not None:
        if getattr(plan, "trajectory", None) is not None:
            write_trajectory(plan.trajectory, trajectory)
        else:
            from ffplan.trajectory import COLUMNS

            write_csv({k: [] for k in COLUMNS}, trajectory)
    if png is not None:
        from ffplan import plotting
        from ffplan.manoeuvres.registry import get

        plotting.save_figure(get(manoeuvre).plot(plan), png)





def _finish(plan: Any, data: dict[str, Any], json: bool, title: str, rows: list[tuple[str, str, str]]) -> None:
    """Print the answer (JSON or a table), and exit 1 with the reason when it is infeasible."""
    if json:
        from ffplan.output import dumps_json

        typer.echo(dumps_json(data))
    else:
        from ffplan.output import console, table

        verdict = "feasible" if plan.feasible else "INFEASIBLE"
        all_rows = [*rows, *motion_rows(data), ("verdict", verdict, "")]
        console().print(table(title, [("quantity", "left"), "value", ("unit", "left")], [list(r) for r in all_rows]))
    if not plan.feasible:
        sys.stderr.write(f"ffplan: infeasible: {plan.reason}\n")
        raise typer.Exit(EXIT_INFEASIBLE)


@contextlib.contextmanager
def _curve_option():
    """The planner's complaint about its ``curve`` field, named as the option ``--curve`` (the arcs in motion)."""
    try:
        yield
    except FieldError as exc:
        if exc.field != "curve":
            raise
        raise OptionError("--curve", exc.message) from None


def _fmt(value: Any, digits: int = 3) -> str:
    from ffplan.output import fmt

    return fmt(value, digits)


# --------------------------------------------------------------------------- lanechange


def lanechange(
    speed: Annotated[
        float, typer.Option("--speed", metavar="V", callback=speed_value,
                            help="Speed of the vehicle, m/s, kept throughout.")
    ],
    vehicle: VehicleOpt = defaults.VEHICLE,
    lane_width: Annotated[
        float, typer.Option("--lane-width", metavar="Y", callback=positive_length,
                            help="Lane width: the lateral offset Y, m, to the left.")
    ] = defaults.LANE_WIDTH,
    max_lat_accel: Annotated[
        float, typer.Option("--max-lat-accel", metavar="A", callback=limit_value("m/s²"),
                            help="Lateral acceleration limit v²κ, m/s² (2 ≈ 0.2 g, comfortable); inf for none.")
    ] = defaults.MAX_LAT_ACCEL,
    max_steer: MaxSteerInMotionOpt = defaults.MAX_STEER_IN_MOTION_DEG,
    curve: Annotated[
        CurveName, typer.Option("--curve", "-c", case_sensitive=False,
                                help="Fitting curve: quintic, or fitted (fitted to these limits for the shortest X, "
                                     "never longer than the quintic's); cubic and cosine jump the steering at their ends: exit 1; "
                                     "arcs reverses it at standstill midway: exit 2.")
    ] = CurveName.quintic,
    accel: AccelOpt = DEFAULT_ACCEL,
    steer_rate: SteerRateOpt = DEFAULT_STEER_RATE_DEG_S,
    trajectory: TrajectoryOpt = None,
    csv: CsvOpt = None,
    png: PngOpt = None,
    gif: GifOpt = None,
    playback: PlaybackOpt = DEFAULT_PLAYBACK,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
) -> None:
    """Lane change at speed: one parallel transfer to the next lane (paper §4.4, Fig. 2).

    X is the shortest transfer whose steering stays within --max-steer (eq. 19-23), whose
    lateral acceleration v²κ stays within --max-lat-accel, and whose steering rate v·|dφ/ds|
    stays within --steer-rate, all at --speed. X grows with speed (the paper's "the higher
    the speed the smaller X" is backwards: κ must stay below a/v²). The cubic and cosine
    curves need the steering to jump at both ends, impossible while moving: exit 1.
    """
    from ffplan.manoeuvres.lanechange import plan_lanechange

    car = load_vehicle(vehicle, vehicles_dir)
    a, r = limits(accel, steer_rate)
    with _curve_option():
        plan = plan_lanechange(
            car, speed=speed, lane_width=lane_width, max_lat_accel=None if math.isinf(max_lat_accel) else max_lat_accel,
            max_steer_deg=max_steer, curve="cosine" if curve.value == "triangular" else curve.value,
            accel=a, steer_rate=r,
        )
    _write_files(plan, plan.route, car, csv, trajectory, png, "lanechange")
    data = plan.as_dict()
    choice = plan.choice
    rows = [
        ("transfer length X", _fmt(choice.length), f"m, set by the {choice.governed_by}"),
        ("  X for the steering limit", _fmt(choice.x_steer), f"m ({choice.steer_limit_deg:g}°)"),
        ("  X for the lateral acceleration", _fmt(choice.x_lat_accel), "m" if plan.max_lat_accel is None
         else f"m ({plan.max_lat_accel:g} m/s²)"),
        ("  X for the steering rate", _fmt(choice.x_steer_rate), "m"),
        ("peak steering", _fmt(plan.peak_steer_deg, 2), f"deg, at x = {plan.peak_steer_x:.2f} m"),
        ("min turning radius", _fmt(data["min_radius"], 1), "m"),
        ("path length", _fmt(data["path_length"], 2), "m"),
    ]
    if plan.end_steer_jump_deg > 1e-9:
        rows.append(("steering jump at each end", _fmt(plan.end_steer_jump_deg, 2), "deg (eq. 8; at standstill only)"))
    title = f"Lane change: {car.name} at {speed:g} m/s, {plan.curve.name}, lane {lane_width:g} m"
    write_animation("lanechange", plan, plan.trajectory, gif, playback, title)
    _finish(plan, data, json, title, rows)


# --------------------------------------------------------------------------- overtake


def overtake(
    obstacle_length: Annotated[
        float, typer.Option("--obstacle-length", metavar="LEN", callback=positive_length,
                            help="Length of the obstacle, m.")
    ],
    vehicle: VehicleOpt = defaults.VEHICLE,
    obstacle_width: Annotated[
        Optional[float], typer.Option("--obstacle-width", metavar="W", callback=positive_length,
                                      help="Width of the obstacle, m (default: the vehicle's width).")
    ] = None,
    offset: Annotated[
        float, typer.Option("--offset", "-y", metavar="Y", callback=positive_length,
                            help="Lateral offset to the passing lane, m, to the left (a lane width).")
    ] = defaults.OVERTAKE_OFFSET,
    speed: Annotated[
        float, typer.Option("--speed", metavar="V", callback=speed_value,
                            help="Speed of the vehicle, m/s, kept throughout (default 36 km/h).")
    ] = defaults.OVERTAKE_SPEED,
    obstacle_speed: Annotated[
        float, typer.Option("--obstacle-speed", metavar="VO", callback=non_negative_speed,
                            help="Speed of the obstacle, m/s, in the same direction; 0 = stationary.")
    ] = defaults.OBSTACLE_SPEED,
    max_steer: MaxSteerInMotionOpt = defaults.MAX_STEER_IN_MOTION_DEG,
    max_lat_accel: Annotated[
        float, typer.Option("--max-lat-accel", metavar="A", callback=limit_value("m/s²"),
                            help="Lateral acceleration limit, m/s²; inf for the paper's X (steering limit only).")
    ] = defaults.MAX_LAT_ACCEL,
    clearance: Annotated[
        float, typer.Option("--clearance", metavar="C", callback=non_negative_length,
                            help="Clearance kept between the bodies throughout, m.")
    ] = defaults.OVERTAKE_CLEARANCE,
    gap_ahead: Annotated[
        float, typer.Option("--gap-ahead", metavar="G", callback=non_negative_length,
                            help="Return only when the rear bumper is G m past the obstacle's front, m.")
    ] = defaults.GAP_AHEAD,
    curve: Annotated[
        CurveName, typer.Option("--curve", "-c", case_sensitive=False,
                                help="Curve of both transfers: quintic, or fitted (fitted to the same limits for "
                                     "the shortest X, never longer); cubic and cosine need standstill steering: exit 1; "
                                     "arcs: exit 2.")
    ] = CurveName.quintic,
    accel: AccelOpt = DEFAULT_ACCEL,
    steer_rate: SteerRateOpt = DEFAULT_STEER_RATE_DEG_S,
    trajectory: TrajectoryOpt = None,
    csv: CsvOpt = None,
    png: PngOpt = None,
    gif: GifOpt = None,
    playback: PlaybackOpt = DEFAULT_PLAYBACK,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
) -> None:
    """Pass a stationary obstacle or overtake a moving one: two transfers and a straight (paper §4.4, Fig. 13).

    X as for a lane change (steering limit, lateral acceleration, steering rate at --speed).
    Reports where to start relative to the obstacle's rear edge so that the whole body keeps
    --clearance from it, the straight needed to return only --gap-ahead past it (lengthened by
    the obstacle's own travel when it moves), the total length and time, and the smallest
    clearance over the manoeuvre. The return transfer mirrors the first.
    """
    from ffplan.manoeuvres.overtake import plan_overtake

    car = load_vehicle(vehicle, vehicles_dir)
    a, r = limits(accel, steer_rate)
    with _curve_option():
        plan = plan_overtake(
            car, obstacle_length=obstacle_length, obstacle_width=obstacle_width, offset=offset, speed=speed,
            obstacle_speed=obstacle_speed, max_steer_deg=max_steer,
            max_lat_accel=None if math.isinf(max_lat_accel) else max_lat_accel,
            clearance=clearance, gap_ahead=gap_ahead, accel=a, steer_rate=r,
            curve="cosine" if curve.value == "triangular" else curve.value,
        )
    columns = None
    if csv is not None:
        columns = _overtake_columns(plan, car)
    _write_files(plan, plan.route, car, csv, trajectory, png, "overtake", columns)
    data = plan.as_dict()
    choice = plan.choice
    rows = [
        ("transfer length X", _fmt(choice.length), f"m, set by the {choice.governed_by}"),
        ("peak steering", _fmt(plan.peak_steer_deg, 2), f"deg (limit {choice.steer_limit_deg:g})"),
        ("start: rear axle to obstacle's rear edge", _fmt(plan.start_distance), "m"),
        ("start: front bumper to obstacle's rear edge", _fmt(data["start_gap"]), "m"),
        ("straight", _fmt(plan.straight_length), "m"
         + (f" ({_fmt(plan.straight_relative)} m relative to the obstacle)" if plan.moving else "")),
        ("total length 2X + S", _fmt(plan.total_length), "m"),
        ("return begins past the obstacle's front", _fmt(plan.return_gap), "m (rear bumper)"),
        ("smallest clearance", _fmt(plan.min_clearance), f"m ({plan.min_clearance_leg or '—'})"),
        ("obstacle travel", _fmt(data["obstacle_travel"], 2), "m"),
    ]
    what = f"moving at {obstacle_speed:g} m/s" if obstacle_speed > 0 else "stationary"
    title = f"Overtaking: {car.name} at {speed:g} m/s, obstacle {obstacle_length:g} m {what}"
    write_animation("overtake", plan, plan.trajectory, gif, playback, title)
    _finish(plan, data, json, title, rows)


def _overtake_columns(plan: Any, vehicle: Any) -> dict[str, Any]:
    """Path samples with the time (at --speed) and the clearance to the obstacle at that time."""
    import numpy as np

    from ffplan.footprint import Rect, body_corners, signed_distance

    columns = _path_columns(plan.route, vehicle)
    tr = plan.trajectory
    moving = tr.gear != 0
    t = np.interp(columns["s"], tr.s[moving], tr.t[moving])
    columns = {"leg": columns.pop("leg"), "gear": columns.pop("gear"), "t": t, **columns}
    if plan.start_distance is not None:
        obstacle = Rect("obstacle", 0.0, plan.obstacle_length, -0.5 * plan.obstacle_width, 0.5 * plan.obstacle_width)
        rel = columns["x"] - (plan.start_distance + plan.obstacle_speed * t)
        quads = body_corners(vehicle, rel, columns["y"], np.radians(columns["heading_deg"]))
        columns["clearance"] = signed_distance(quads, obstacle)
    return columns


# --------------------------------------------------------------------------- shift


def shift(
    offset: Annotated[
        float, typer.Option("--offset", "-y", metavar="Y", callback=signed_length,
                            help="Sideways move, m: positive to the left, negative to the right.")
    ],
    space_ahead: Annotated[
        float, typer.Option("--space-ahead", metavar="A", callback=non_negative_length,
                            help="Free length beyond the front bumper, m.")
    ],
    space_behind: Annotated[
        float, typer.Option("--space-behind", metavar="B", callback=non_negative_length,
                            help="Free length beyond the rear bumper, m.")
    ] = 0.0,
    advance: Annotated[
        float, typer.Option("--advance", metavar="DX", callback=finite_length,
                            help="Where the final location is along the vehicle, m (positive ahead).")
    ] = 0.0,
    vehicle: VehicleOpt = defaults.VEHICLE,
    curve: Annotated[
        CurveName, typer.Option("--curve", "-c", case_sensitive=False,
                                help="Fitting curve of both transfers (cosine needs the least space).")
    ] = CurveName.quintic,
    max_steer: MaxSteerOpt = None,
    speed: SpeedOpt = DEFAULT_SPEED,
    accel: AccelOpt = DEFAULT_ACCEL,
    steer_rate: SteerRateOpt = DEFAULT_STEER_RATE_DEG_S,
    trajectory: TrajectoryOpt = None,
    csv: CsvOpt = None,
    png: PngOpt = None,
    gif: GifOpt = None,
    playback: PlaybackOpt = DEFAULT_PLAYBACK,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
) -> None:
    """Move sideways in a parking lot: a forward and a backward transfer via a third location (paper §4.4, Fig. 14).

    Forward first where the space ahead is enough, else reverse first; the third location
    is placed so that the manoeuvre needs the least space (both legs at the steering limit;
    they differ when --advance is not 0). The space needed is the farthest any corner of the
    body reaches. Infeasible (exit 1) with the shortfall in metres when neither order fits.
    """
    from ffplan.manoeuvres.shift import plan_shift

    car = load_vehicle(vehicle, vehicles_dir, max_steer_deg=max_steer)
    a, r = limits(accel, steer_rate)
    plan = plan_shift(
        car, offset=offset, space_ahead=space_ahead, space_behind=space_behind, advance=advance,
        curve="cosine" if curve.value == "triangular" else curve.value, speed=speed, accel=a, steer_rate=r,
    )
    _write_files(plan, plan.route, car, csv, trajectory, png, "shift")
    data = plan.as_dict()
    chosen = plan.chosen
    x3, y3 = chosen.intermediate
    rows = [
        ("X_min for the whole offset", _fmt(plan.x_min), f"m ({plan.curve.name}, {car.max_steer_deg:g}°)"),
        ("legs", chosen.strategy, ""),
        ("intermediate location 3", f"({x3:.3f}, {y3:.3f})", "m, heading 0°"),
    ]
    for leg in data["legs"]:
        rows.append((f"  {leg['gear']} {leg['kind']}", _fmt(leg["length"]),
                     f"m long, {leg['offset']:+.3f} m sideways, peak steering {leg['peak_steer_deg']:.1f}°"))
    rows += [
        ("space ahead: needed / free", f"{chosen.needed_ahead:.3f} / {plan.space_ahead:.3f}", "m"),
        ("space behind: needed / free", f"{chosen.needed_behind:.3f} / {plan.space_behind:.3f}", "m"),
    ]
    title = f"Lateral shift: {car.name}, Y = {offset:g} m" + (f", advance {advance:g} m" if advance else "")
    write_animation("shift", plan, plan.trajectory, gif, playback, title)
    _finish(plan, data, json, title, rows)


# --------------------------------------------------------------------------- connect


class ConnectCurve(str, Enum):
    """The fit of ``connect``: auto = quintic when both steering angles are given, else cubic."""

    auto = "auto"
    quintic = "quintic"
    cubic = "cubic"
    fitted = "fitted"  # accepted so that every command takes every curve name; refused with the reason


def connect(
    start: Annotated[
        str, typer.Option("--from", metavar="X,Y,HEADING_DEG[,STEER_DEG]", callback=configuration,
                          help="Start configuration: rear-axle x, y in m, heading of the front and steering in degrees.")
    ],
    goal: Annotated[
        str, typer.Option("--to", metavar="X,Y,HEADING_DEG[,STEER_DEG]", callback=configuration,
                          help="Goal configuration, as --from. Give STEER_DEG on both or on neither.")
    ],
    curve: Annotated[
        ConnectCurve, typer.Option("--curve", "-c", case_sensitive=False,
                                   help="quintic (eq. 9-10), cubic (eq. 11), or auto: quintic when STEER_DEG is given "
                                        "(fitted: exit 2, it is a parallel transfer).")
    ] = ConnectCurve.auto,
    reverse: Annotated[
        bool, typer.Option("--reverse", help="Drive backwards (the headings stay those of the front).")
    ] = False,
    vehicle: VehicleOpt = defaults.VEHICLE,
    max_steer: MaxSteerOpt = None,
    speed: SpeedOpt = DEFAULT_SPEED,
    accel: AccelOpt = DEFAULT_ACCEL,
    steer_rate: SteerRateOpt = DEFAULT_STEER_RATE_DEG_S,
    trajectory: TrajectoryOpt = None,
    csv: CsvOpt = None,
    png: PngOpt = None,
    gif: GifOpt = None,
    playback: PlaybackOpt = DEFAULT_PLAYBACK,
    vehicles_dir: VehiclesDirOpt = None,
    json: JsonOpt = False,
) -> None:
    """A path from one configuration to another by function fitting (paper §2, §3.1-3.2).

    With both steering angles, the quintic of eq. 9-10 meets position, heading and steering
    (eq. 6); without, the cubic of eq. 11 meets position and heading (eq. 8) and the steering
    is set at standstill. The fit is made along the chord from start to goal, so a heading
    90° or more from the chord cannot be represented by y = f(x) (exit 1). Coinciding
    positions get a transitional configuration and two legs (§3.1). Exit 1 when the path
    needs more steering than the vehicle has.
    """
    from ffplan.manoeuvres.connect import plan_connect

    if curve is ConnectCurve.fitted:
        raise OptionError("--curve", "fitted is a parallel transfer (level at both ends, fitted to a park or a "
                                     "transfer); connect fits between two arbitrary configurations: use quintic, "
                                     "cubic or auto")
    car = load_vehicle(vehicle, vehicles_dir, max_steer_deg=max_steer)
    a, r = limits(accel, steer_rate)
    try:
        plan = plan_connect(
            car, start=start, goal=goal, curve=None if curve is ConnectCurve.auto else curve.value,
            reverse=reverse, speed=speed, accel=a, steer_rate=r,
        )
    except FieldError as exc:
        option = {"start": "--from", "goal": "--to"}.get(exc.field, "--from/--to")
        raise OptionError(option, exc.message) from None
    _write_files(plan, plan.route, car, csv, trajectory, png, "connect")
    data = plan.as_dict()
    rows = [
        ("curve", f"{plan.curve} ({'eq. 9-10' if plan.curve == 'quintic' else 'eq. 11'})", ""),
        ("chord", _fmt(plan.chord_length), f"m at {math.degrees(plan.chord_heading):.2f}°"),
        ("start / goal direction from the chord",
         f"{_fmt(data['start_angle_to_chord_deg'], 2)} / {_fmt(data['goal_angle_to_chord_deg'], 2)}", "deg"),
    ]
    if plan.transitional is not None:
        t = plan.transitional
        rows.append(("transitional configuration", f"({t.x:.3f}, {t.y:.3f}, {t.heading_deg:.2f}°)", "m, m, deg"))
    for leg in data["legs"]:
        rows.append((f"  {leg['label']} ({leg['gear']})", _fmt(leg["path_length"]),
                     f"m; steering {leg['start_steer_deg']:.2f}° → {leg['end_steer_deg']:.2f}°, "
                     f"peak {leg['peak_steer_deg']:.2f}°"))
    rows.append(("peak steering", _fmt(data["peak_steer_deg"], 2), f"deg (limit {car.max_steer_deg:g})"))
    title = f"Connect: {car.name} from ({plan.start.x:g}, {plan.start.y:g}, {plan.start.heading_deg:g}°) " \
            f"to ({plan.goal.x:g}, {plan.goal.y:g}, {plan.goal.heading_deg:g}°)" + (" in reverse" if reverse else "")
    write_animation("connect", plan, plan.trajectory, gif, playback, title)
    _finish(plan, data, json, title, rows)

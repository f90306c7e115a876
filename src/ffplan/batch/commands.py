"""The batch commands: ``xmin``, one per manoeuvre of the manoeuvre registry, then ``gaps``.

``xmin`` and ``gaps`` (queries, not manoeuvres) are registered here. The
manoeuvres' commands are registered from :data:`ffplan.manoeuvres.registry.MANOEUVRES`,
in its order: the built-in ones name the hand-written, vectorised entries
below (``PARK``, ``MOVEOFF``, ...), a new manoeuvre gets one generated from
its declared parameters (:func:`ffplan.batch.registry.command_of`). A
manoeuvre registered later (or removed) is added to (removed from)
:data:`~ffplan.batch.registry.COMMANDS` as it happens.

Each answer function maps the options exactly as the command line does
(the commands of :mod:`ffplan.cli`) and calls the same row
functions as the one-case planners (``x_min_array``, ``park_rows``,
``moveoff_rows``), so a batch row holds the numbers of the single command's
``--json`` output.
"""

from __future__ import annotations

import math

import numpy as np

from ffplan import defaults
from ffplan.batch.registry import (
    Cases,
    Command,
    CommandOutput,
    Option,
    register,
    results_of,
    row_by_row,
    unique_stable,
    vehicle_fields,
)

__all__ = ["VEHICLE", "OFFSET", "MAX_STEER", "VEHICLES_DIR", "CLEARANCE", "KERB", "LENGTH", "PARKED_VEHICLE",
           "MOTION", "XMIN", "PARK", "MOVEOFF", "LANECHANGE", "OVERTAKE", "SHIFT", "CONNECT", "TURN", "GAPS"]

# Options shared by several commands (the same names and rules as the command line's).
VEHICLE = Option("vehicle", "vehicle", default=defaults.VEHICLE,
                 help=f"profile name or YAML file (default {defaults.VEHICLE})")
OFFSET = Option("offset", "length", help="lateral offset Y, m (default: the profile's)")
MAX_STEER = Option("max_steer", "angle", help="steering limit, degrees in (0, 90) (default: the profile's)")
VEHICLES_DIR = Option("vehicles_dir", "directory",
                      help="directory of profiles for this row (default: ffplan batch --vehicles-dir, or $FFPLAN_VEHICLES)")
CLEARANCE = Option("clearance", "distance", default=defaults.CLEARANCE,
                   help=f"clearance kept to every obstacle, m (default {defaults.CLEARANCE:g})")
KERB = Option("kerb", "distance", help="kerb beyond the parked cars' kerb-side edge, m (default: none)")
LENGTH = Option("length", "length", help="transfer length X, m (default: X_min or longer where better)")
PARKED_VEHICLE = Option("parked_vehicle", "vehicle", help="profile of the parked cars (default: the vehicle)")

# The trajectory options of the manoeuvres from rest (ffplan.motion). A park or moveoff row gets its
# trajectory figures only when it gives one of them: a trajectory costs ~1 ms, five park rows' worth.
SPEED = Option("speed", "speed", help=f"speed limit along the path, m/s (default {defaults.SPEED:.1f})")
ACCEL = Option("accel", "limit", help=f"acceleration limit, m/s², inf for none (default {defaults.ACCEL:g})")
STEER_RATE = Option("steer_rate", "limit",
                    help=f"steering-rate limit, deg/s, inf for none (default {defaults.STEER_RATE_DEG_S:g})")
MOTION = (SPEED, ACCEL, STEER_RATE)
#: The scalar trajectory figures merged into every manoeuvre's --json (Trajectory.summary without its list).
MOTION_RESULTS = (
    "duration driven_distance peak_speed peak_accel peak_steer_rate_deg_s peak_lateral_accel standstill_time "
    "standstill_phases:int gear_changes:int slowed_for_steer_rate:bool time_added_for_steer_rate "
    "steer_jump_in_motion_deg speed_limit accel_limit steer_rate_limit_deg_s"
)


def _names(vehicles: np.ndarray) -> list[str]:
    return [v.name for v in vehicles]


def _curves() -> tuple:
    from ffplan.manoeuvres.geometry import CURVE_CODES

    return CURVE_CODES


def _math_tan(angle: np.ndarray) -> np.ndarray:
    """``math.tan`` of each angle [rad], shape of ``angle``: called once per distinct value, not per row.

    ``np.tan`` need not round as the C library's ``tan`` does (numpy may use its own SIMD code), so the
    figure would no longer be the single command's to the last bit; the limits of a chunk are few
    (one per vehicle profile, as a rule), so this costs one ``math.tan`` per distinct limit.
    """
    angle = np.asarray(angle, dtype=float)
    bits, _, inverse = unique_stable(angle.view(np.int64))  # by bit pattern: -0.0 and 0.0 each keep their own tan
    return np.array([math.tan(a) for a in bits.view(np.float64).tolist()], dtype=float)[inverse.reshape(angle.shape)]


def _xmin(cases: Cases) -> CommandOutput:
    from ffplan.steering import x_min_array

    vehicles = cases["vehicle"]
    L, profile_steer, profile_offset = vehicle_fields(vehicles, "wheelbase", "max_steer_deg", "offset")
    steer_deg = np.where(np.isnan(cases["max_steer"]), profile_steer, cases["max_steer"])
    offset = np.where(np.isnan(cases["offset"]), profile_offset, cases["offset"])
    max_steer = np.radians(steer_deg)
    codes = cases["curve"]
    x_min, k1, k2 = (np.empty(cases.size) for _ in range(3))
    curves = _curves()
    for code in unique_stable(codes)[0]:
        rows = codes == code
        x_min[rows], k1[rows], k2[rows] = x_min_array(curves[int(code)], L[rows], offset[rows], max_steer[rows])
    by_code = {k: curves[k] for k in set(codes.tolist())}  # one registry look-up per curve, not per row
    chosen = [by_code[k] for k in codes.tolist()]
    # a family with no member at the offset (two arcs: Y >= 2 R_min) is bad input, as ffplan xmin says
    errors: list[str | None] | None = None
    missing = np.flatnonzero(~np.isfinite(x_min))
    if missing.size:
        names = _names(vehicles)
        errors = [None] * cases.size
        for i in missing.tolist():
            r_min = float(L[i]) / math.tan(float(max_steer[i]))
            errors[i] = (f"column 'offset': the {chosen[i].name} curve has no transfer at Y = {float(offset[i]):g} m: "
                         f"it needs an offset below 2·R_min = {2 * r_min:.3f} m for {names[i]}")
    return CommandOutput({
        "vehicle": _names(vehicles),
        "curve": [c.name for c in chosen],
        "offset": offset,
        "wheelbase": L,
        "max_steer_deg": steer_deg,
        # as XMin does, with math.tan, so that the figure is the single command's to the last bit
        "r_min": L / _math_tan(max_steer),
        "x_min": x_min,
        "k1": k1,
        "k2": k2,
        "equation": [c.x_min_equation for c in chosen],
        "continuous_steering": [c.continuous_steering for c in chosen],
    }, errors=errors)


XMIN = register(Command(
    name="xmin",
    summary="X_min of one curve for a vehicle and offset (paper §4.2)",
    options=(
        VEHICLE,
        Option("curve", "curve", default=defaults.XMIN_CURVE,
               help="quintic (default), cubic, cosine or triangular; one curve per row"),
        OFFSET,
        MAX_STEER,
        VEHICLES_DIR,
    ),
    results=results_of(
        "vehicle:str curve:str offset:float wheelbase:float max_steer_deg:float r_min:float x_min:float k1:float "
        "k2:float equation:str continuous_steering:bool"),
    answer=_xmin,
))


def _scene(cases: Cases) -> dict[str, np.ndarray]:
    """The vehicle arrays of park_rows / moveoff_rows, as the command line builds them (``_vehicle_rows``)."""
    vehicles = cases["vehicle"]
    parked = np.array([p if p is not None else v for v, p in zip(vehicles, cases["parked_vehicle"])], dtype=object)
    L, TF, TB, W, profile_steer, profile_offset = vehicle_fields(
        vehicles, "wheelbase", "front_overhang", "rear_overhang", "width", "max_steer_deg", "offset")
    parked_width, parked_length = vehicle_fields(parked, "width", "length")
    steer_deg = np.where(np.isnan(cases["max_steer"]), profile_steer, cases["max_steer"])
    return dict(
        vehicle=vehicles, parked=parked,
        arrays=dict(wheelbase=L, front_overhang=TF, rear_overhang=TB, width=W, max_steer=np.radians(steer_deg),
                    parked_width=parked_width, parked_length=parked_length,
                    offset=np.where(np.isnan(cases["offset"]), profile_offset, cases["offset"])),
    )


def _with_names(rows, scene) -> CommandOutput:
    columns = dict(rows.columns)
    feasible = np.asarray(columns["feasible"], dtype=bool)
    ordered = {"feasible": feasible, "reason": columns.pop("reason"), "vehicle": _names(scene["vehicle"]),
               "parked_vehicle": _names(scene["parked"])}
    columns.pop("feasible")
    ordered.update(columns)
    return CommandOutput(ordered, feasible, _family_errors(ordered, scene))


def _family_errors(out: dict, scene) -> list[str | None] | None:
    """Rows whose curve has no member there (two arcs: Y ≥ 2 R_min, or X ≤ Y) are bad input, as on the CLI."""
    from ffplan.curves import ParallelTransfer, get_curve
    from ffplan.errors import FieldError

    errors: list[str | None] = [None] * len(out["curve"])
    for i, name in enumerate(out["curve"]):
        fit = get_curve(name) if isinstance(name, str) else None
        if fit is None or not math.isfinite(fit.max_ratio):
            continue
        offset = float(out["offset"][i])
        r_min = float(scene["arrays"]["wheelbase"][i]) / math.tan(float(scene["arrays"]["max_steer"][i]))
        if not math.isfinite(float(out["length"][i])):
            errors[i] = (f"column 'offset': the {fit.name} curve needs an offset below 2·R_min = {2 * r_min:.3f} m "
                         f"for {_names(scene['vehicle'])[i]}, got {offset:g} m")
            continue
        try:
            ParallelTransfer(fit, float(out["length"][i]), offset)
        except FieldError as exc:
            errors[i] = f"column '{exc.field}': {exc.message}"
    return errors if any(errors) else None


def _limits(cases: Cases, i: int) -> dict[str, float]:
    """The trajectory limits of row i as the command line takes them (its defaults where not given)."""
    from ffplan.motion import DEFAULT_ACCEL, DEFAULT_SPEED, DEFAULT_STEER_RATE_DEG_S

    def given(name: str, default: float) -> float:
        value = float(cases[name][i])
        return default if math.isnan(value) else value

    return {"speed": given("speed", DEFAULT_SPEED), "accel": given("accel", DEFAULT_ACCEL),
            "steer_rate": given("steer_rate", DEFAULT_STEER_RATE_DEG_S)}


_MOTION_NAMES = frozenset(r.name for r in results_of(MOTION_RESULTS))


def _motion(cases: Cases, output: CommandOutput, reverse: bool) -> CommandOutput:
    """Add the trajectory figures to the rows that give a trajectory option (the others leave them empty)."""
    from ffplan.motion import motion_report
    from ffplan.curves import ParallelTransfer, get_curve
    from ffplan.route import Leg, Route

    names = [r.name for r in results_of(MOTION_RESULTS)]
    columns = {name: [None] * cases.size for name in names}
    wanted = ~(np.isnan(cases["speed"]) & np.isnan(cases["accel"]) & np.isnan(cases["steer_rate"]))
    if output.errors is not None:  # bad-input rows have no trajectory
        wanted &= np.array([e is None for e in output.errors])
    out = output.columns
    for i in np.flatnonzero(wanted).tolist():
        vehicle = cases["vehicle"][i]
        steer = float(cases["max_steer"][i])
        if not math.isnan(steer):
            vehicle = vehicle.with_overrides(max_steer_deg=steer)
        leg = Leg(ParallelTransfer(get_curve(out["curve"][i]), float(out["length"][i]), float(out["offset"][i])),
                  reverse=reverse)
        lim = _limits(cases, i)
        summary = motion_report(Route([leg]), vehicle, lim["speed"], lim["accel"], lim["steer_rate"], None)
        for name in names:
            columns[name][i] = summary[name]
    output.columns.update(columns)
    return output


#: The columns every park and moveoff row ends with (``legs`` as a count): ffplan.manoeuvres.tight.MOVES_KEYS.
MOVES_RESULTS = ("moves:int max_moves:int shape:str legs:int worst_clearance closest:str final_lateral_error "
                 "final_heading_error_deg multi_move_start_offset multi_move_driven_distance multi_move_gap_min")
MAX_MOVES = Option("max_moves", "moves", default=defaults.MAX_MOVES,
                   help=f"most moves allowed, 1 for the one-move answer only (default {defaults.MAX_MOVES})",
                   appended=True)


def _several_moves(cases: Cases, output: CommandOutput, names: tuple[str, ...], candidates: np.ndarray,
                   plan_row) -> CommandOutput:
    """Add the moves columns; rows in ``candidates`` (one move does not fit) are planned again in several moves.

    A row planned again takes every column from the planner's answer (``plan_row(i)``, as the command's
    ``--json`` computes it), so that it is the command's answer for the same options.
    """
    from ffplan.manoeuvres.tight import MOVES_KEYS, worst_clearance

    out = output.columns
    if candidates.any():  # rows planned again get any value: plain lists
        for key, column in out.items():
            out[key] = column.tolist() if isinstance(column, np.ndarray) else list(column)
    size = cases.size
    moves = {key: [None] * size for key in MOVES_KEYS}
    feasible = np.asarray(output.feasible, dtype=bool).copy()
    wanted = ~(np.isnan(cases["speed"]) & np.isnan(cases["accel"]) & np.isnan(cases["steer_rate"]))
    for i in range(size):
        moves["max_moves"][i] = int(cases["max_moves"][i])
        if candidates[i]:
            plan = plan_row(i)
            if wanted[i]:
                lim = _limits(cases, i)
                plan = plan.with_motion(lim["speed"], lim["accel"], lim["steer_rate"])
            data = plan.as_dict()
            for key, column in out.items():
                if key in data and (wanted[i] or key not in _MOTION_NAMES):
                    column[i] = data[key]
            for key in MOVES_KEYS:
                moves[key][i] = len(data[key]) if key == "legs" else data[key]
            feasible[i] = bool(data["feasible"])
            out["feasible"][i] = feasible[i]
        elif feasible[i]:
            worst, closest = worst_clearance({n: out[n][i] for n in names}, names)
            moves["moves"][i], moves["shape"][i], moves["legs"][i] = 1, "one-move", 1
            moves["worst_clearance"][i], moves["closest"][i] = worst, closest
        else:
            moves["legs"][i] = 0
    out.update(moves)
    return CommandOutput(out, feasible, output.errors)


def _row_vehicle(cases: Cases, i: int):
    vehicle = cases["vehicle"][i]
    steer = float(cases["max_steer"][i])
    return vehicle if math.isnan(steer) else vehicle.with_overrides(max_steer_deg=steer)


def _given(cases: Cases, name: str, i: int) -> float | None:
    value = float(cases[name][i])
    return None if math.isnan(value) else value


def _park(cases: Cases) -> CommandOutput:
    from ffplan.manoeuvres.parking import park_rows
    from ffplan.batch.registry import CURVE_AUTO

    scene = _scene(cases)
    rows = park_rows(**scene["arrays"], gap=cases["gap"], clearance=cases["clearance"], kerb=cases["kerb"],
                     start=cases["start"], length=cases["length"], curve=cases["curve"])
    output = _motion(cases, _with_names(rows, scene), reverse=True)
    out = output.columns
    # the rows one move cannot park in: too short a gap, auto curve, no start or length given (as plan_park_moves)
    candidates = (~np.asarray(output.feasible, dtype=bool)) & (cases["max_moves"] > 1) & np.isnan(cases["start"]) \
        & np.isnan(cases["length"]) & (cases["curve"] == CURVE_AUTO) \
        & (np.asarray(out["gap"], dtype=float) < np.asarray(out["gap_min"], dtype=float) - 1e-9)

    def plan_row(i: int):
        from ffplan.manoeuvres.tight import plan_park_moves

        return plan_park_moves(_row_vehicle(cases, i), float(cases["gap"][i]), curve="auto",
                               offset=_given(cases, "offset", i), clearance=float(cases["clearance"][i]),
                               kerb=_given(cases, "kerb", i), parked=scene["parked"][i],
                               max_moves=int(cases["max_moves"][i]))

    return _several_moves(cases, output, ("clearance_car1", "clearance_car2", "clearance_kerb"), candidates,
                          plan_row)


_PLAN_RESULTS = "feasible:bool reason:str vehicle:str parked_vehicle:str curve:str offset:float"

PARK = Command(
    name="park",
    summary="reverse parking between two parked cars (paper §4.3, Fig. 8)",
    options=(
        VEHICLE,
        Option("gap", "length", required=True, help="the space from car 1's rear to car 2's front, m (required)"),
        Option("curve", "curve", default=defaults.PARK_CURVE, auto=True, help="auto (default) or a curve"),
        OFFSET,
        Option("start", "coordinate", help="start offset, m (default: the middle of the feasible window)"),
        LENGTH,
        CLEARANCE,
        KERB,
        PARKED_VEHICLE,
        MAX_STEER,
        *MOTION,
        VEHICLES_DIR,
        MAX_MOVES,
    ),
    results=results_of(
        f"{_PLAN_RESULTS} gap clearance kerb length x_min peak_steer_deg max_steer_deg start_offset "
        "start_offset_min start_offset_max start_offset_max_contact start_offset_max_corner corner_test_binding:bool "
        f"gap_min one_move_limit clearance_car1 clearance_car2 clearance_kerb road_sweep kerb_swing {MOTION_RESULTS}")
    + results_of(MOVES_RESULTS, appended=True),
    answer=_park,
)


def _moveoff(cases: Cases) -> CommandOutput:
    from ffplan.manoeuvres.parking import moveoff_rows

    scene = _scene(cases)
    rows = moveoff_rows(**scene["arrays"], clearance=cases["clearance"], space_ahead=cases["space_ahead"],
                        space_behind=cases["space_behind"], kerb=cases["kerb"], length=cases["length"],
                        curve=cases["curve"])
    output = _motion(cases, _with_names(rows, scene), reverse=False)
    reasons = output.columns["reason"]
    # as plan_moveoff_moves: both spaces given, no length, and one move short of space
    candidates = (~np.asarray(output.feasible, dtype=bool)) & (cases["max_moves"] > 1) \
        & ~np.isnan(cases["space_ahead"]) & ~np.isnan(cases["space_behind"]) & np.isnan(cases["length"]) \
        & np.array(["space" in str(r) for r in reasons], dtype=bool)

    def plan_row(i: int):
        from ffplan.manoeuvres.tight import plan_moveoff_moves

        curves = _curves_of(cases, i)
        return plan_moveoff_moves(_row_vehicle(cases, i), space_ahead=float(cases["space_ahead"][i]),
                                  space_behind=float(cases["space_behind"][i]), curve=curves,
                                  offset=_given(cases, "offset", i), clearance=float(cases["clearance"][i]),
                                  kerb=_given(cases, "kerb", i), parked=scene["parked"][i],
                                  max_moves=int(cases["max_moves"][i]))

    return _several_moves(cases, output, ("clearance_ahead", "clearance_behind", "clearance_kerb"), candidates,
                          plan_row)


def _curves_of(cases: Cases, i: int) -> str:
    from ffplan.batch.registry import CURVE_AUTO

    code = int(cases["curve"][i])
    return "auto" if code == CURVE_AUTO else _curve_names()[code]


def _curve_names() -> tuple:
    from ffplan.curves import CURVES

    return tuple(CURVES)


MOVEOFF = Command(
    name="moveoff",
    summary="moving off from behind a parked car (paper Fig. 12)",
    options=(
        VEHICLE,
        Option("space_ahead", "length", help="space to the car ahead, m (default: report the space needed)"),
        Option("space_behind", "distance", help="space to a car behind, m (default: none)"),
        Option("curve", "curve", default=defaults.MOVEOFF_CURVE, auto=True,
               help="quintic (default), another curve, or auto"),
        OFFSET,
        LENGTH,
        CLEARANCE,
        KERB,
        PARKED_VEHICLE,
        MAX_STEER,
        *MOTION,
        VEHICLES_DIR,
        MAX_MOVES,
    ),
    results=results_of(
        f"{_PLAN_RESULTS} space_ahead space_behind clearance kerb length x_min peak_steer_deg max_steer_deg "
        "exit_gap_min exit_gap_min_corner space_behind_min gap_min clearance_ahead clearance_behind clearance_kerb "
        f"road_sweep kerb_swing {MOTION_RESULTS}") + results_of(MOVES_RESULTS, appended=True),
    answer=_moveoff,
)


# --------------------------------------------------------------------------- issue 4: one case at a time
# The planners of lane change, overtaking, shift and connect answer one case; row_by_row maps them over the
# rows, with the options converted exactly as the command line converts its own.


def _rate_limits(accel: float | None, steer_rate: float | None, default: bool = True) -> dict[str, float | None]:
    """Command-line limits (m/s², deg/s; inf: none) → the planners' (m/s², rad/s or None)."""
    from ffplan.motion import DEFAULT_ACCEL, DEFAULT_STEER_RATE_DEG_S, limits

    a, r = limits(DEFAULT_ACCEL if accel is None else accel,
                  DEFAULT_STEER_RATE_DEG_S if steer_rate is None else steer_rate)
    return {"accel": a, "steer_rate": r}


def _lat(value: float) -> float | None:
    return None if math.isinf(value) else value


def _curve(name: str) -> str | None:
    return None if name == "auto" else name


def _lanechange(vehicle, speed, lane_width, max_lat_accel, max_steer, curve, accel, steer_rate):
    from ffplan.manoeuvres.lanechange import plan_lanechange

    return plan_lanechange(vehicle, speed=speed, lane_width=lane_width, max_lat_accel=_lat(max_lat_accel),
                           max_steer_deg=max_steer, curve=curve, **_rate_limits(accel, steer_rate))


def _overtake(vehicle, obstacle_length, obstacle_width, offset, speed, obstacle_speed, max_steer, max_lat_accel,
              clearance, gap_ahead, accel, steer_rate, curve):
    from ffplan.manoeuvres.overtake import plan_overtake

    return plan_overtake(vehicle, obstacle_length=obstacle_length, obstacle_width=obstacle_width, offset=offset,
                         speed=speed, obstacle_speed=obstacle_speed, max_steer_deg=max_steer,
                         max_lat_accel=_lat(max_lat_accel), clearance=clearance, gap_ahead=gap_ahead,
                         curve=curve, **_rate_limits(accel, steer_rate))


def _shift(vehicle, offset, space_ahead, space_behind, advance, curve, max_steer, speed, accel, steer_rate):
    from ffplan.motion import DEFAULT_SPEED
    from ffplan.manoeuvres.shift import plan_shift

    if max_steer is not None:
        vehicle = vehicle.with_overrides(max_steer_deg=max_steer)
    return plan_shift(vehicle, offset=offset, space_ahead=space_ahead, space_behind=space_behind, advance=advance,
                      curve=curve, speed=DEFAULT_SPEED if speed is None else speed, **_rate_limits(accel, steer_rate))


def _connect(vehicle, **options):
    from ffplan.motion import DEFAULT_SPEED
    from ffplan.manoeuvres.connect import plan_connect

    if options["max_steer"] is not None:
        vehicle = vehicle.with_overrides(max_steer_deg=options["max_steer"])
    speed = options["speed"]
    return plan_connect(vehicle, start=options["from"], goal=options["to"], curve=_curve(options["curve"]),
                        reverse=options["reverse"], speed=DEFAULT_SPEED if speed is None else speed,
                        **_rate_limits(options["accel"], options["steer_rate"]))


MAX_STEER_IN_MOTION = Option("max_steer", "angle", default=defaults.MAX_STEER_IN_MOTION_DEG,
                             help=f"steering limit in motion, degrees (default {defaults.MAX_STEER_IN_MOTION_DEG:g}, "
                                  "§4.4; capped at the vehicle's)")
MAX_LAT_ACCEL = Option("max_lat_accel", "limit", default=defaults.MAX_LAT_ACCEL,
                       help=f"lateral acceleration limit, m/s², inf for none (default {defaults.MAX_LAT_ACCEL:g})")
ACCEL_IN_MOTION = Option("accel", "limit", default=None,
                         help=f"acceleration limit, m/s², inf for none (default {defaults.ACCEL:g})")

LANECHANGE = Command(
    name="lanechange",
    summary="lane change at speed (paper §4.4, Fig. 2)",
    options=(
        VEHICLE,
        Option("speed", "speed", required=True, help="speed, m/s (required)"),
        Option("lane_width", "length", default=defaults.LANE_WIDTH, help=f"lane width Y, m (default {defaults.LANE_WIDTH:g})"),
        MAX_LAT_ACCEL,
        MAX_STEER_IN_MOTION,
        Option("curve", "curve", default="quintic", help="quintic (default); cubic and cosine cannot be driven in motion"),
        ACCEL_IN_MOTION,
        STEER_RATE,
        VEHICLES_DIR,
    ),
    results=results_of(
        "manoeuvre:str vehicle:str curve:str speed lane_width max_lat_accel max_steer_deg steer_limit_deg "
        "transfer_length governed_by:str x_steer x_lat_accel x_steer_rate peak_steer_deg peak_steer_x peak_curvature "
        f"min_radius peak_lateral_accel_at_speed end_steer_jump_deg path_length feasible:bool reason:str {MOTION_RESULTS}"),
    answer=row_by_row(_lanechange),
)

OVERTAKE = Command(
    name="overtake",
    summary="passing or overtaking an obstacle: two transfers and a straight (paper §4.4, Fig. 13)",
    options=(
        VEHICLE,
        Option("obstacle_length", "length", required=True, help="length of the obstacle, m (required)"),
        Option("obstacle_width", "length", help="width of the obstacle, m (default: the vehicle's)"),
        Option("offset", "length", default=defaults.OVERTAKE_OFFSET,
               help=f"lateral offset to the passing lane, m (default {defaults.OVERTAKE_OFFSET:g})"),
        Option("speed", "speed", default=defaults.OVERTAKE_SPEED, help=f"speed, m/s (default {defaults.OVERTAKE_SPEED:g})"),
        Option("obstacle_speed", "speed0", default=defaults.OBSTACLE_SPEED, help="speed of the obstacle, m/s (default 0: stationary)"),
        MAX_STEER_IN_MOTION,
        MAX_LAT_ACCEL,
        Option("clearance", "distance", default=defaults.OVERTAKE_CLEARANCE,
               help=f"clearance kept between the bodies, m (default {defaults.OVERTAKE_CLEARANCE:g})"),
        Option("gap_ahead", "distance", default=defaults.GAP_AHEAD,
               help=f"gap past the obstacle before returning, m (default {defaults.GAP_AHEAD:g})"),
        ACCEL_IN_MOTION,
        STEER_RATE,
        VEHICLES_DIR,
        # added after the columns above were frozen: last (its echo column in_curve exists already, from park)
        Option("curve", "curve", default="quintic",
               help="curve of both transfers: quintic (default) or fitted; cubic and cosine cannot be driven in "
                    "motion", appended=True),
    ),
    results=results_of(
        "manoeuvre:str vehicle:str curve:str speed obstacle_speed obstacle_moving:bool obstacle_length obstacle_width "
        "offset clearance gap_ahead max_lat_accel max_steer_deg steer_limit_deg transfer_length governed_by:str "
        "x_steer x_lat_accel x_steer_rate peak_steer_deg lateral_gap start_distance start_gap straight_length "
        "straight_relative obstacle_travel_on_straight total_length path_length obstacle_travel return_gap end_gap "
        f"min_clearance min_clearance_leg:str feasible:bool reason:str {MOTION_RESULTS}"),
    answer=row_by_row(_overtake),
)

SHIFT = Command(
    name="shift",
    summary="a sideways move in a parking lot by two transfers (paper §4.4, Fig. 14)",
    options=(
        Option("offset", "signed", required=True, help="sideways move, m: positive to the left (required)"),
        Option("space_ahead", "distance", required=True, help="free length beyond the front bumper, m (required)"),
        Option("space_behind", "distance", default=0.0, help="free length beyond the rear bumper, m (default 0)"),
        Option("advance", "coordinate", default=0.0, help="where the final location is along the vehicle, m (default 0)"),
        VEHICLE,
        Option("curve", "curve", default="quintic", help="curve of both transfers (default quintic)"),
        MAX_STEER,
        *MOTION,
        VEHICLES_DIR,
    ),
    results=results_of(
        "manoeuvre:str vehicle:str curve:str offset advance max_steer_deg space_ahead space_behind x_min order:str "
        "strategy:str needed_ahead needed_behind spare_ahead spare_behind path_length feasible:bool reason:str "
        f"{MOTION_RESULTS}"),
    answer=row_by_row(_shift),
)

CONNECT = Command(
    name="connect",
    summary="a path between two configurations (paper §3.1-3.2)",
    options=(
        Option("from", "configuration", required=True, help="start X,Y,HEADING_DEG[,STEER_DEG] (required)"),
        Option("to", "configuration", required=True, help="goal X,Y,HEADING_DEG[,STEER_DEG] (required)"),
        Option("curve", "curve", default="auto", auto=True,
               help="auto (quintic with both steering angles, else cubic), quintic or cubic"),
        Option("reverse", "flag", default=False, help="drive backwards (default false)"),
        VEHICLE,
        MAX_STEER,
        *MOTION,
        VEHICLES_DIR,
    ),
    results=results_of(
        "manoeuvre:str vehicle:str curve:str reverse:bool chord_length chord_heading_deg start_angle_to_chord_deg "
        f"goal_angle_to_chord_deg peak_steer_deg steer_limit_deg path_length feasible:bool reason:str {MOTION_RESULTS}"),
    answer=row_by_row(_connect),
)


# --------------------------------------------------------------------------- issue 8: turn and gaps
# Their options and results are appended after the columns frozen before them.


class _Counted:
    """A plan whose ``legs`` list is a count in batch (the other keys as its --json)."""

    def __init__(self, data: dict) -> None:
        self.data = data

    def as_dict(self) -> dict:
        return {k: (len(v) if k == "legs" else v) for k, v in self.data.items()}


def _turn(vehicle, road_width, max_moves, clearance, max_steer, speed, accel, steer_rate):
    from ffplan.manoeuvres.turn import plan_turn
    from ffplan.motion import DEFAULT_ACCEL, DEFAULT_SPEED, DEFAULT_STEER_RATE_DEG_S

    if max_steer is not None:
        vehicle = vehicle.with_overrides(max_steer_deg=max_steer)
    plan = plan_turn(vehicle, road_width, clearance=clearance, max_moves=int(max_moves)).with_motion(
        DEFAULT_SPEED if speed is None else speed, DEFAULT_ACCEL if accel is None else accel,
        DEFAULT_STEER_RATE_DEG_S if steer_rate is None else steer_rate)
    return _Counted(plan.as_dict())


def _gaps(vehicle, max_moves, clearance, kerb, parked_vehicle):
    from ffplan.api import GAPS_MAX_MOVES
    from ffplan.errors import FieldError
    from ffplan.manoeuvres.tight import gaps_answer

    if max_moves > GAPS_MAX_MOVES:  # as ffplan gaps --max-moves and ffplan.gaps: each row bisects every count
        raise FieldError("max_moves", f"must be a whole number of moves from 1 to {GAPS_MAX_MOVES} for gaps, "
                                      f"got {int(max_moves)}")

    return _Counted(gaps_answer(vehicle, int(max_moves), clearance=clearance, kerb=kerb, parked=parked_vehicle))


TURN = Command(
    name="turn",
    summary="turning round between two kerbs: a U-turn or three or more moves at full lock",
    options=(
        VEHICLE,
        Option("road_width", "length", required=True, help="kerb to kerb, m (required)", appended=True),
        Option("max_moves", "moves", default=defaults.MAX_MOVES,
               help=f"most moves allowed (default {defaults.MAX_MOVES})", appended=True),
        Option("clearance", "distance", default=0.0, help="clearance kept to both kerbs, m (default 0)"),
        MAX_STEER,
        *MOTION,
        VEHICLES_DIR,
    ),
    results=results_of(
        "feasible:bool reason:str vehicle:str road_width clearance max_moves:int moves:int legs:int min_clearance "
        "closest:str "
        "final_heading_error_deg " + MOTION_RESULTS.replace("road_width", "road_width clearance").replace(
            "duration driven_distance", "driven_distance duration"), appended=True),
    answer=row_by_row(_turn),
)

GAPS = Command(
    name="gaps",
    summary="the smallest parallel-parking gap with at most max_moves moves",
    options=(
        VEHICLE,
        Option("max_moves", "moves", default=11, help="most moves (default 11)", appended=True),
        CLEARANCE,
        KERB,
        PARKED_VEHICLE,
        VEHICLES_DIR,
    ),
    results=results_of("vehicle:str clearance kerb max_moves:int moves:int gap_min ratio_to_length driven_distance "
                       "one_move_limit vehicle_length paper_curve:str paper_curve_gap_min", appended=True),
    answer=row_by_row(_gaps),
)


# --------------------------------------------------------------------------- the registration, in output order
# xmin (above), the manoeuvres in the registry's order, then gaps: the order of the frozen output columns.


def _follow(event: str, manoeuvre) -> None:
    """Keep COMMANDS in step with the manoeuvre registry (an entry registered or removed after this import)."""
    from ffplan.batch.registry import COMMANDS

    if manoeuvre.batch is None:
        return
    if event == "register":
        if manoeuvre.batch in COMMANDS:
            raise ValueError(f"manoeuvre {manoeuvre.name!r}: the batch command {manoeuvre.batch!r} exists already")
        register(manoeuvre.batch_entry())
    elif COMMANDS.get(manoeuvre.batch) is manoeuvre.batch_entry():
        del COMMANDS[manoeuvre.batch]


def _register_manoeuvres() -> None:
    from ffplan.manoeuvres.registry import MANOEUVRES, subscribe

    for manoeuvre in MANOEUVRES.values():
        if manoeuvre.batch is not None:
            register(manoeuvre.batch_entry())
    register(GAPS)
    subscribe(_follow)


_register_manoeuvres()

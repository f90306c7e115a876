"""The public functions of ffplan, in the command line's names, units and defaults.

Each function does what the command of the same name does, and its plan's
``as_dict()`` is that command's ``--json`` object. Lengths are metres,
speeds m/s, accelerations m/s², angles degrees (``max_steer_deg``) and
steering rates deg/s (``steer_rate_deg_s``); ``inf`` (or None) for a limit
means none. The defaults are those of :mod:`ffplan.defaults`. A vehicle is a
:class:`~ffplan.vehicle.Vehicle`, a built-in profile name (``car``, ``truck``,
``robot``) or a profile file.

>>> import ffplan
>>> car = ffplan.vehicle("car")
>>> plan = ffplan.park(car, gap=6.2)
>>> plan.feasible, plan.curve.name
(True, 'cosine')
>>> round(ffplan.x_min(car, curve="cosine").x_min, 3)
5.82
"""

from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import Any, Union

import numpy as np
from numpy.typing import ArrayLike

from ffplan import defaults
from ffplan.errors import FieldError
from ffplan.vehicle import Vehicle

__all__ = ["vehicle", "x_min", "park", "moveoff", "lanechange", "overtake", "shift", "connect", "turn", "gaps",
           "trajectory"]

#: What a vehicle argument may be: a Vehicle, a built-in profile name or a profile file.
VehicleLike = Union[Vehicle, str, Path]


def vehicle(spec: VehicleLike = defaults.VEHICLE, *, vehicles_dir: Path | str | None = None,
            offset: float | None = None, max_steer_deg: float | None = None) -> Vehicle:
    """A vehicle: a built-in profile name, a profile name in ``vehicles_dir``, or a profile file.

    Parameters
    ----------
    spec : str, Path or Vehicle
        ``car``, ``truck``, ``robot``, a name found in ``vehicles_dir`` (or
        ``$FFPLAN_VEHICLES``), or the path of a YAML profile.
    vehicles_dir : path, optional
        A directory of profiles searched before the built-in ones.
    offset : float, optional
        Replaces the profile's default lateral offset Y, m.
    max_steer_deg : float, optional
        Replaces the profile's steering limit, degrees in (0, 90).

    Raises
    ------
    ffplan.InputError
        An unknown name or an invalid profile (the message names the file and field).

    Examples
    --------
    >>> car = vehicle("car")
    >>> car.wheelbase, car.max_steer_deg, car.offset
    (2.4, 40.0, 2.4)
    >>> vehicle("car", max_steer_deg=35).max_steer_deg
    35.0
    """
    if isinstance(spec, Vehicle):
        found = spec
    else:
        from ffplan.profiles import resolve_vehicle

        found = resolve_vehicle(str(spec), vehicles_dir)
    return found.with_overrides(offset=offset, max_steer_deg=max_steer_deg)


def _scalar(value: Any, name: str) -> float:
    """One real number given as keyword ``name`` (a numpy scalar or 0-d array is one), as a float.

    The manoeuvres take one case each: an array, a list, a string that is not a number, None for a
    required value, a bool or a complex number is bad input naming ``name`` (a FieldError, a
    ValueError), not an error from deep inside the planner.
    """
    from ffplan.validation import number

    if isinstance(value, np.ndarray):
        if value.ndim:
            raise FieldError(name, f"must be one number, got an array of shape {value.shape} "
                                   "(the manoeuvres plan one case: ffplan.run_jobs plans many)")
        value = value.item()
    elif isinstance(value, np.generic):
        value = value.item()
    return number(value, name)


def _moves(value: Any, name: str = "max_moves") -> int:
    """A whole number of moves >= 1 (an int or numpy integer, not a bool or a float)."""
    from numbers import Integral

    if isinstance(value, bool) or not isinstance(value, Integral) or value < 1:
        from ffplan.validation import quote

        raise FieldError(name, f"must be a whole number of moves >= 1, got {quote(value)}")
    return int(value)


def _tolerance(value: Any) -> tuple[float, float]:
    """(lateral m, heading degrees), both positive and finite, as ``--tolerance LAT,DEG``."""
    from ffplan.validation import quote

    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise FieldError("tolerance", f"must be two numbers (lateral m, heading degrees), got {quote(value)}")
    pair = (_scalar(value[0], "tolerance"), _scalar(value[1], "tolerance"))
    if not all(math.isfinite(v) and v > 0 for v in pair):
        raise FieldError("tolerance", f"both tolerances must be positive finite numbers, got ({quote(value[0])}, "
                                      f"{quote(value[1])})")
    return pair


def _ranges() -> dict:
    """The ranges checked here, where the planners check a value late or not at all (the command line's)."""
    from ffplan import validation

    return {"speed": validation.SPEED, "accel": validation.ACCEL, "steer_rate_deg_s": validation.STEER_RATE_DEG_S,
            "road_width": validation.LENGTH}


def _checked(required: tuple[str, ...] = (), optional: tuple[str, ...] = ()):
    """Check a facade function's numeric keywords (:func:`_scalar`), ``max_moves`` and ``tolerance``.

    ``required``: must be numbers; ``optional``: numbers or None (not given). The motion limits and
    ``road_width`` are checked against the command line's ranges (:func:`_ranges`) here, at the call,
    rather than when ``plan.trajectory`` is first read; the other ranges are the planners' own checks.
    """
    def wrap(func):
        @functools.wraps(func)
        def checked(*args: Any, **kwargs: Any):
            ranges = _ranges()
            for name in (*required, *optional):
                if name in kwargs and (name in required or kwargs[name] is not None):
                    value = _scalar(kwargs[name], name)
                    kwargs[name] = ranges[name].check(value, name) if name in ranges else value
            if "max_moves" in kwargs:
                kwargs["max_moves"] = _moves(kwargs["max_moves"])
            if "tolerance" in kwargs:
                kwargs["tolerance"] = _tolerance(kwargs["tolerance"])
            return func(*args, **kwargs)

        return checked

    return wrap


#: The motion limits every manoeuvre takes (numbers, or None/inf for none).
_MOTION = ("speed", "accel", "steer_rate_deg_s")


def _sigma(deg_per_m: float | None) -> float | None:
    """σ in rad/m from °/m checked against :data:`ffplan.validation.STEER_GRADIENT_DEG_M` (None: the default)."""
    from ffplan.validation import STEER_GRADIENT_DEG_M

    if deg_per_m is None:
        return None
    return math.radians(STEER_GRADIENT_DEG_M.check(deg_per_m, "max_steer_gradient_deg_m"))


def _vehicle(spec: VehicleLike, vehicles_dir: Path | str | None = None, max_steer_deg: float | None = None) -> Vehicle:
    return vehicle(spec, vehicles_dir=vehicles_dir, max_steer_deg=max_steer_deg)


def _limit(value: float | None) -> float | None:
    """A limit of the command line (inf or None: none) as the core takes it (None: none)."""
    return None if value is None or math.isinf(value) else float(value)


def _x_min_inputs(offset: ArrayLike | None, max_steer_deg: ArrayLike | None) -> tuple:
    """``offset`` (m) and ``max_steer_deg`` checked against the command line's ranges, element by element.

    A scalar stays a scalar (a float), an array an array of floats; a value out of range (an offset of
    0, below it or NaN, a steering limit of 90°) is a FieldError naming the argument and the first bad value.
    """
    from ffplan import validation

    checked = []
    for value, name, range_ in ((offset, "offset", validation.LENGTH),
                                (max_steer_deg, "max_steer_deg", validation.STEER_LIMIT_DEG)):
        if value is None:
            checked.append(None)
        elif np.ndim(value) == 0:
            checked.append(range_.check(_scalar(value, name), name))
        else:
            try:
                values = np.asarray(value, dtype=float)
            except (TypeError, ValueError):
                raise FieldError(name, "must be numbers (a float or an array of floats)") from None
            good = np.isfinite(values) & (values >= range_.low) & (values <= range_.high)
            if not good.all():
                range_.check(float(values[~good].flat[0]), name)  # raises, naming the first bad value
            checked.append(values)
    return tuple(checked)


def x_min(vehicle: VehicleLike = defaults.VEHICLE, curve: str = defaults.XMIN_CURVE, offset: ArrayLike | None = None,
          max_steer_deg: ArrayLike | None = None, *, vehicles_dir: Path | str | None = None):
    """X_min, the shortest parallel transfer of ``curve`` within the steering limit (paper §4.2, eq. 19-23).

    Parameters
    ----------
    vehicle : Vehicle, str or Path
    curve : str
        ``quintic`` (default, as ``ffplan batch``'s xmin), ``cubic``, ``cosine``, ``triangular``, ``arcs`` or
        ``fitted`` (for scalars, as ``ffplan xmin --curve fitted``: the member fitted to the vehicle's park at
        0.05 m clearance and the default σ; for arrays, and in batch rows, the family's own member, the quintic).
    offset : float or ndarray, optional
        Y, m (default: the vehicle's).
    max_steer_deg : float or ndarray, optional
        φmax, degrees (default: the vehicle's).

    Returns
    -------
    XMin or ndarray
        For scalars, an :class:`~ffplan.steering.XMin` (``.x_min`` in m; ``as_dict()`` is one element of
        ``ffplan xmin --json``); when ``offset`` or ``max_steer_deg`` is an array, the X_min values (m) in
        their broadcast shape (NaN where the curve has no member: two arcs need Y < 2·R_min).

    Raises
    ------
    ffplan.FieldError
        An offset or steering limit out of range, or (scalars) an offset the curve has no member at.

    Examples
    --------
    >>> round(x_min("car", curve="cubic").x_min, 4)
    6.4177
    >>> x_min("car", curve="cosine", offset=[1.2, 2.4]).round(3)
    array([4.116, 5.82 ])
    """
    car = _vehicle(vehicle, vehicles_dir)
    offset, max_steer_deg = _x_min_inputs(offset, max_steer_deg)
    if np.ndim(offset) == 0 and np.ndim(max_steer_deg) == 0:
        from ffplan.steering import x_min_for

        car = car.with_overrides(max_steer_deg=None if max_steer_deg is None else float(max_steer_deg))
        chosen: object = curve
        if isinstance(curve, str) and curve.strip().lower() == "fitted":
            # as ffplan xmin --curve fitted: the member fitted to this vehicle's park (c = 0.05 m, default σ)
            from ffplan.manoeuvres.fitting import fitted_for

            chosen = fitted_for(car, offset=None if offset is None else float(offset)).curve
        found = x_min_for(car, chosen, None if offset is None else float(offset))
        if found.x_min is None or not math.isfinite(found.x_min):  # as ffplan xmin: a family with no member here
            raise FieldError("offset", f"the {found.curve.name} curve has no transfer at Y = {found.offset:g} m: it "
                                       f"needs an offset below 2·R_min = {2 * car.r_min:.3f} m for {car.name}")
        return found
    from ffplan.curves import get_curve
    from ffplan.steering import x_min_array

    Y = np.asarray(car.offset if offset is None else offset, dtype=float)
    phi = np.radians(np.asarray(car.max_steer_deg if max_steer_deg is None else max_steer_deg, dtype=float))
    shape = np.broadcast_shapes(Y.shape, phi.shape)
    values, _, _ = x_min_array(get_curve(curve), np.full(shape, car.wheelbase).ravel(), np.broadcast_to(Y, shape).ravel(),
                               np.broadcast_to(phi, shape).ravel())
    return np.asarray(values, dtype=float).reshape(shape)


@_checked(("gap",), ("clearance", "kerb", "start", "offset", "length", "max_steer_deg", *_MOTION,
                          "max_steer_gradient_deg_m"))
def park(vehicle: VehicleLike = defaults.VEHICLE, *, gap: float, curve: str = defaults.PARK_CURVE,
         clearance: float = defaults.CLEARANCE, kerb: float | None = None, start: float | None = None,
         offset: float | None = None, length: float | None = None, parked_vehicle: VehicleLike | None = None,
         max_steer_deg: float | None = None, speed: float = defaults.SPEED, accel: float | None = defaults.ACCEL,
         steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S, vehicles_dir: Path | str | None = None,
         max_moves: int = defaults.MAX_MOVES, tolerance: tuple[float, float] = defaults.TOLERANCE,
         max_steer_gradient_deg_m: float | None = None):
    """Reverse parking into ``gap`` between two parked cars (paper §4.3, Fig. 8): ``ffplan park``.

    Parameters
    ----------
    vehicle : Vehicle, str or Path
    gap : float
        Δx2, from car 1's rear edge to car 2's front edge, m.
    curve : str
        ``auto`` (the usable curve needing the shortest gap; continuous steering on ties) or a curve.
    clearance : float
        Kept to car 1, car 2 and the kerb throughout, m (eq. 29's 0.05).
    kerb : float, optional
        A kerb this far beyond the parked cars' kerb-side edge, m.
    start : float, optional
        Δx1, car 1's rear edge ahead of the rear axle at the start, m (default: mid-window).
    offset, length : float, optional
        Y and X, m (defaults: the vehicle's offset; X_min or longer where better).
    parked_vehicle : Vehicle, str or Path, optional
        The parked cars (default: the same as ``vehicle``).
    max_steer_deg : float, optional
        Replaces the vehicle's steering limit, degrees.
    speed, accel, steer_rate_deg_s : float
        The trajectory's limits, m/s, m/s², deg/s (inf: none).
    max_moves : int
        The most moves allowed (1: one reverse move only); with more, a gap too short for one move is
        parked in the fewest moves that fit (issue 8).
    tolerance : (float, float)
        Largest final lateral error (m) and heading error (degrees) of a multi-move park.
    max_steer_gradient_deg_m : float, optional
        σ, the bound on |dφ/ds| that the ``fitted`` curve is fitted to, °/m (default: the steering-rate
        limit over the speed limit; inf: none).

    Returns
    -------
    ParkPlan
        ``feasible``, ``reason``, ``route``, ``trajectory``, ``as_dict()`` (the ``--json``), ``plot()``.

    Examples
    --------
    >>> plan = park("car", gap=6.2)
    >>> plan
    ParkPlan(car, gap 6.20 m: feasible, cosine X 5.82 m, start 0.89 m)
    >>> park("car", gap=5.0, max_moves=1).reason
    'gap 5.00 m is 0.37 m short of the 5.37 m the cosine curve needs'
    >>> park("car", gap=4.5).moves
    4
    """
    import math

    from ffplan.manoeuvres.moves import plan_park_moves

    car = _vehicle(vehicle, vehicles_dir, max_steer_deg)
    parked = None if parked_vehicle is None else _vehicle(parked_vehicle, vehicles_dir)
    sigma = _sigma(max_steer_gradient_deg_m)
    return plan_park_moves(car, gap, max_moves=max_moves, tolerance=tolerance, curve=curve, offset=offset,
                           start=start, length=length, clearance=clearance, kerb=kerb, parked=parked,
                           max_steer_gradient=sigma).with_motion(speed, accel, steer_rate_deg_s)


@_checked((), ("space_ahead", "space_behind", "clearance", "kerb", "offset", "length", "max_steer_deg", *_MOTION,
               "max_steer_gradient_deg_m"))
def moveoff(vehicle: VehicleLike = defaults.VEHICLE, *, space_ahead: float | None = None,
            space_behind: float | None = None, curve: str = defaults.MOVEOFF_CURVE,
            clearance: float = defaults.CLEARANCE, kerb: float | None = None, offset: float | None = None,
            length: float | None = None, parked_vehicle: VehicleLike | None = None,
            max_steer_deg: float | None = None, speed: float = defaults.SPEED, accel: float | None = defaults.ACCEL,
            steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S, vehicles_dir: Path | str | None = None,
            max_moves: int = defaults.MAX_MOVES, tolerance: tuple[float, float] = defaults.TOLERANCE,
            max_steer_gradient_deg_m: float | None = None):
    """Moving off forwards from behind a parked car (paper Fig. 12, eq. 32): ``ffplan moveoff``.

    Without ``space_ahead`` the answer is the space needed (``exit_gap_min``, m);
    ``space_behind`` places a car behind; with both and a space too short for one move, the exit takes
    the fewest moves up to ``max_moves`` (the park reversed in time). Other parameters as :func:`park`.

    Examples
    --------
    >>> plan = moveoff("car")
    >>> round(plan.as_dict()["exit_gap_min"], 3)
    1.682
    """
    import math

    from ffplan.manoeuvres.moves import plan_moveoff_moves

    car = _vehicle(vehicle, vehicles_dir, max_steer_deg)
    parked = None if parked_vehicle is None else _vehicle(parked_vehicle, vehicles_dir)
    sigma = _sigma(max_steer_gradient_deg_m)
    return plan_moveoff_moves(car, space_ahead=space_ahead, space_behind=space_behind, max_moves=max_moves,
                              tolerance=tolerance, curve=curve, offset=offset, length=length, clearance=clearance,
                              kerb=kerb, parked=parked, max_steer_gradient=sigma).with_motion(speed, accel,
                                                                                             steer_rate_deg_s)


@_checked(("road_width",), ("clearance", "max_steer_deg", *_MOTION))
def turn(vehicle: VehicleLike = defaults.VEHICLE, *, road_width: float, max_moves: int = defaults.MAX_MOVES,
         clearance: float = 0.0, max_steer_deg: float | None = None, speed: float = defaults.SPEED,
         accel: float | None = defaults.ACCEL, steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S,
         vehicles_dir: Path | str | None = None):
    """Turning round (heading +180°) between two kerbs ``road_width`` m apart: ``ffplan turn``.

    A U-turn in one move where it fits, else a three-point turn or more moves at full lock, each
    ending where the body comes within ``clearance`` (m) of a kerb; at most ``max_moves``.

    Examples
    --------
    >>> turn("car", road_width=8.6)
    TurnPlan(car, road 8.60 m: feasible, 1 move, 3 legs, 8.99 m driven)
    >>> turn("car", road_width=5.5).moves
    3
    """
    from ffplan.manoeuvres.turn import plan_turn

    car = _vehicle(vehicle, vehicles_dir, max_steer_deg)
    return plan_turn(car, road_width, clearance=clearance, max_moves=max_moves).with_motion(speed, accel,
                                                                                           steer_rate_deg_s)


#: The most moves ``gaps`` tabulates (as ``ffplan gaps --max-moves``), and its default.
GAPS_MAX_MOVES, GAPS_DEFAULT_MOVES = 30, 11


@_checked((), ("clearance", "kerb"))
def gaps(vehicle: VehicleLike = defaults.VEHICLE, *, max_moves: int = GAPS_DEFAULT_MOVES,
         clearance: float = defaults.CLEARANCE, kerb: float | None = None,
         parked_vehicle: VehicleLike | None = None, vehicles_dir: Path | str | None = None) -> dict[str, Any]:
    """The smallest parallel-parking gap for 1, 2, ..., ``max_moves`` moves: ``ffplan gaps --json``.

    Row n is the smallest gap (m) that :func:`park` parks in with at most n moves (bisected to 1 mm), beside
    the one-move limit TB + c + sqrt((r_P + c)² − (R_min + W/2 − Wp)²) and the vehicle's length (the limit
    as the moves grow, not attained). A gap no plan reaches is None.

    Returns
    -------
    dict
        The ``--json`` object: ``rows`` (``moves``, ``gap_min``, ``ratio_to_length``, ``driven_distance``),
        the last row's figures, ``one_move_limit``, ``vehicle_length``, ``paper_curve``,
        ``paper_curve_gap_min``.

    Examples
    --------
    >>> [round(r["gap_min"], 3) for r in gaps("car", max_moves=2)["rows"]]
    [5.166, 4.735]
    """
    from ffplan import validation
    from ffplan.jsonable import to_jsonable
    from ffplan.manoeuvres.tight import gaps_answer

    moves = _moves(max_moves)
    if moves > GAPS_MAX_MOVES:
        raise FieldError("max_moves", f"must be a whole number of moves from 1 to {GAPS_MAX_MOVES}, got {moves}")
    clearance = validation.DISTANCE.check(clearance, "clearance")
    kerb = None if kerb is None else validation.DISTANCE.check(kerb, "kerb")
    car = _vehicle(vehicle, vehicles_dir)
    parked = None if parked_vehicle is None else _vehicle(parked_vehicle, vehicles_dir)
    return to_jsonable(gaps_answer(car, moves, clearance=clearance, kerb=kerb, parked=parked))


@_checked(("speed",), ("lane_width", "max_lat_accel", "max_steer_deg", "accel", "steer_rate_deg_s"))
def lanechange(vehicle: VehicleLike = defaults.VEHICLE, *, speed: float, lane_width: float = defaults.LANE_WIDTH,
               max_lat_accel: float | None = defaults.MAX_LAT_ACCEL,
               max_steer_deg: float = defaults.MAX_STEER_IN_MOTION_DEG, curve: str = "quintic",
               accel: float | None = defaults.ACCEL, steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S,
               vehicles_dir: Path | str | None = None):
    """A lane change at ``speed`` (m/s) to the lane ``lane_width`` m to the left (paper §4.4): ``ffplan lanechange``.

    X is the shortest transfer within ``max_steer_deg`` (degrees, capped at the vehicle's), the lateral
    acceleration ``max_lat_accel`` (m/s², inf: none) and ``steer_rate_deg_s`` (deg/s) at that speed.

    Examples
    --------
    >>> plan = lanechange("car", speed=20)
    >>> plan.feasible, plan.choice.governed_by
    (True, 'lateral acceleration')
    """
    from ffplan.manoeuvres.lanechange import plan_lanechange
    from ffplan.motion import limits

    a, r = limits(accel, steer_rate_deg_s)
    return plan_lanechange(_vehicle(vehicle, vehicles_dir), speed=speed, lane_width=lane_width,
                           max_lat_accel=_limit(max_lat_accel), max_steer_deg=max_steer_deg,
                           curve="cosine" if curve == "triangular" else curve, accel=a, steer_rate=r)


@_checked(("obstacle_length",), ("obstacle_width", "offset", "speed", "obstacle_speed", "max_steer_deg",
                                     "max_lat_accel", "clearance", "gap_ahead", "accel", "steer_rate_deg_s"))
def overtake(vehicle: VehicleLike = defaults.VEHICLE, *, obstacle_length: float, obstacle_width: float | None = None,
             offset: float = defaults.OVERTAKE_OFFSET, speed: float = defaults.OVERTAKE_SPEED,
             obstacle_speed: float = defaults.OBSTACLE_SPEED, max_steer_deg: float = defaults.MAX_STEER_IN_MOTION_DEG,
             max_lat_accel: float | None = defaults.MAX_LAT_ACCEL, clearance: float = defaults.OVERTAKE_CLEARANCE,
             gap_ahead: float = defaults.GAP_AHEAD, accel: float | None = defaults.ACCEL,
             steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S, vehicles_dir: Path | str | None = None):
    """Pass (``obstacle_speed`` 0) or overtake an obstacle ahead (paper §4.4, Fig. 13): ``ffplan overtake``.

    Examples
    --------
    >>> plan = overtake("car", obstacle_length=4.5)
    >>> plan.feasible
    True
    """
    from ffplan.manoeuvres.overtake import plan_overtake
    from ffplan.motion import limits

    a, r = limits(accel, steer_rate_deg_s)
    return plan_overtake(_vehicle(vehicle, vehicles_dir), obstacle_length=obstacle_length,
                         obstacle_width=obstacle_width, offset=offset, speed=speed, obstacle_speed=obstacle_speed,
                         max_steer_deg=max_steer_deg, max_lat_accel=_limit(max_lat_accel), clearance=clearance,
                         gap_ahead=gap_ahead, accel=a, steer_rate=r)


@_checked(("offset", "space_ahead"), ("space_behind", "advance", "max_steer_deg", *_MOTION))
def shift(vehicle: VehicleLike = defaults.VEHICLE, *, offset: float, space_ahead: float, space_behind: float = 0.0,
          advance: float = 0.0, curve: str = "quintic", max_steer_deg: float | None = None,
          speed: float = defaults.SPEED, accel: float | None = defaults.ACCEL,
          steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S, vehicles_dir: Path | str | None = None):
    """Move sideways by ``offset`` m with a forward and a backward transfer (paper §4.4, Fig. 14): ``ffplan shift``.

    Examples
    --------
    >>> plan = shift("car", offset=1.0, space_ahead=3.0)
    >>> plan.feasible, plan.chosen.strategy
    (True, 'forward-reverse')
    """
    from ffplan.manoeuvres.shift import plan_shift
    from ffplan.motion import limits

    a, r = limits(accel, steer_rate_deg_s)
    return plan_shift(_vehicle(vehicle, vehicles_dir, max_steer_deg), offset=offset, space_ahead=space_ahead,
                      space_behind=space_behind, advance=advance,
                      curve="cosine" if curve == "triangular" else curve, speed=speed, accel=a, steer_rate=r)


def _configuration(value: Any, name: str):
    from ffplan.manoeuvres.connect import Configuration

    if isinstance(value, Configuration):
        return value
    if isinstance(value, str):
        return Configuration.parse(value, name)
    return Configuration.parse(",".join(str(float(v)) for v in value), name)


@_checked((), ("max_steer_deg", *_MOTION))
def connect(vehicle: VehicleLike = defaults.VEHICLE, *, start: Any, goal: Any, curve: str = "auto",
            reverse: bool = False, max_steer_deg: float | None = None, speed: float = defaults.SPEED,
            accel: float | None = defaults.ACCEL, steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S,
            vehicles_dir: Path | str | None = None):
    """A path from ``start`` to ``goal`` by function fitting (paper §2, §3.1-3.2): ``ffplan connect``.

    ``start`` and ``goal``: ``"x,y,heading_deg[,steer_deg]"`` as ``--from``/``--to``, a tuple of those
    numbers, or a :class:`~ffplan.manoeuvres.connect.Configuration`. ``curve``: ``auto`` (quintic
    when both steering angles are given, else cubic), ``quintic`` or ``cubic``.

    Examples
    --------
    >>> plan = connect("car", start=(0, 0, 0), goal=(12, 3, 20))
    >>> plan.feasible, plan.curve
    (True, 'cubic')
    """
    from ffplan.manoeuvres.connect import plan_connect
    from ffplan.motion import limits

    a, r = limits(accel, steer_rate_deg_s)
    return plan_connect(_vehicle(vehicle, vehicles_dir, max_steer_deg), start=_configuration(start, "start"),
                        goal=_configuration(goal, "goal"), curve=None if curve == "auto" else curve,
                        reverse=reverse, speed=speed, accel=a, steer_rate=r)


def trajectory(plan: Any, *, speed: float | None = None, accel: float | None = defaults.ACCEL,
               steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S):
    """The trajectory (time along the path, paper eq. 7) of ``plan``'s route with other limits.

    Without arguments it is ``plan.trajectory``. ``speed`` (m/s) defaults to the plan's own (a lane
    change or overtake keeps its speed at both ends; the others start and end at rest);
    ``accel`` m/s², ``steer_rate_deg_s`` deg/s, inf or None for none.

    Examples
    --------
    >>> plan = park("car", gap=6.2)
    >>> round(trajectory(plan, speed=0.5).duration, 2) > round(plan.trajectory.duration, 2)
    True
    """
    if not hasattr(plan, "route") or not hasattr(plan, "vehicle"):
        raise TypeError(f"plan: must be a plan of ffplan.park, ffplan.turn, ... (with a route), "
                        f"got {type(plan).__name__}")
    if speed is None and accel == defaults.ACCEL and steer_rate_deg_s == defaults.STEER_RATE_DEG_S:
        return plan.trajectory
    if hasattr(plan, "with_motion"):
        return plan.with_motion(defaults.SPEED if speed is None else speed, accel, steer_rate_deg_s).trajectory
    if plan.route is None:
        return None
    from ffplan.manoeuvres.connect import ConnectPlan
    from ffplan.motion import plan_motion

    kw: dict[str, Any] = {}
    if hasattr(plan, "lane_width") or hasattr(plan, "obstacle_length"):  # in motion: at speed throughout
        speed = plan.speed if speed is None else speed
        kw = {"start_speed": speed, "end_speed": speed}
    if isinstance(plan, ConnectPlan):
        kw = {"start_steer": plan.start.steer or 0.0, "end_steer": plan.goal.steer or 0.0}
    return plan_motion(plan.route, plan.vehicle, defaults.SPEED if speed is None else speed, accel,
                       steer_rate_deg_s, **kw)

"""Lane change: one parallel transfer driven at speed (paper §4.4, Fig. 2).

The vehicle moves at speed v from the centre of its lane to the centre of the
next, Y = the lane width to its left, along one transfer curve. The only
question is the length X (§4.4). It is the shortest for which, at speed v,

* the steering stays within the limit for manoeuvres in motion (|φ| ≤ 15° in
  the paper), i.e. X ≥ X_min(φmax) (eq. 19-23);
* the lateral acceleration v²·κ stays within a comfort limit a: κ ≤ a/v²,
  which is the same as a steering limit atan(L·a/v²), so X ≥ X_min(atan(L·a/v²));
* when a steering-rate limit is given, the steering rate v·|dφ/ds| stays
  within it all along, so that the speed never has to drop (X ≥ X_rate).

The paper says that "the higher the speed of the vehicle the smaller the
corresponding value of X". That is backwards: the lateral acceleration v²κ
grows with the square of the speed, so X must *grow* with speed (roughly
X ∝ v once the lateral limit governs). ffplan does what is physically right.

Only a curve with continuous steering can be driven in motion: the cubic
and cosine curves need the steering to jump at both ends (eq. 8), which a
moving vehicle cannot do, so a lane change along them is infeasible (the plan
says by how many degrees the steering would have to jump). ``fitted`` is
fitted to the lane change's own limits (:func:`fit_in_motion`).
"""

from __future__ import annotations

import math

import numpy as np

from ffplan import defaults
from ffplan.curves import Curve, ParallelTransfer, get_curve
from ffplan.errors import FieldError
from ffplan.footprint import minimize_along
from ffplan.records import record
from ffplan.results import PlotMixin, verdict
from ffplan.route import Leg, Route
from ffplan.steering import curvature, peak_steer, x_min_array
from ffplan.trajectory import DEFAULT_STEP, Trajectory, plan_trajectory
from ffplan.vehicle import Vehicle

__all__ = [
    "DEFAULT_LANE_WIDTH",
    "DEFAULT_MAX_LAT_ACCEL",
    "DEFAULT_MAX_STEER_IN_MOTION_DEG",
    "TransferLength",
    "transfer_length_in_motion",
    "peak_dsteer_ds",
    "LaneChangePlan",
    "plan_lanechange",
]

#: The defaults, declared in :mod:`ffplan.defaults`: lane width (m), lateral acceleration limit (m/s²),
#: steering limit in motion (degrees, paper §4.4).
DEFAULT_LANE_WIDTH = defaults.LANE_WIDTH
DEFAULT_MAX_LAT_ACCEL = defaults.MAX_LAT_ACCEL
DEFAULT_MAX_STEER_IN_MOTION_DEG = defaults.MAX_STEER_IN_MOTION_DEG

#: Governing constraints of X, by the name used in the JSON output.
GOVERNED_BY = ("steering limit", "lateral acceleration", "steering rate")


def _check_positive(value: float, name: str, unit: str, allow_inf: bool = False) -> float:
    number = float(value)
    if math.isnan(number) or number <= 0.0 or (math.isinf(number) and not allow_inf):
        raise FieldError(name, f"must be a positive {'' if allow_inf else 'finite '}number of {unit}, got {value!r}")
    return number


def peak_dsteer_ds(transfer: ParallelTransfer, wheelbase: float) -> tuple[float, float]:
    """The largest |dφ/ds| along ``transfer`` and where (x), for travel in +x (rad/m, m).

    dφ/ds = L·(dκ/ds) / (1 + L²κ²), with dκ/ds from the exact y''' (route
    module). The curves are point-symmetric about their middle, so |dφ/ds|
    is symmetric and only the first half is searched: a grid, refined by
    golden-section search.
    """
    leg = Leg(transfer)

    def negative_rate(xf: np.ndarray) -> np.ndarray:
        return -np.abs(leg.sample(wheelbase, x_frame=np.atleast_1d(xf)).dsteer_ds)

    x, value = minimize_along(negative_rate, 0.0, 0.5 * transfer.length, samples=129, iterations=40)
    return -value, x


def _root_in_log(func, guess: float, rtol: float = 1e-10) -> float:
    """The root of a decreasing ``func`` of a length, by regula falsi (Illinois) in ln(length).

    ``func`` is about linear in ln(length) (the peak steering rate scales like
    X⁻³ while L·κ is small), so this converges in a handful of evaluations.
    """
    lo, hi = math.log(guess), math.log(guess)
    f_lo = f_hi = func(guess)
    for _ in range(200):  # the guess may be past the root: step down (by factors of e)
        if f_lo > 0.0:
            break
        lo -= 1.0
        f_lo = func(math.exp(lo))
    else:
        return math.exp(lo)  # within the limit at any length tried: it never governs
    for _ in range(200):
        if f_hi <= 0.0:
            break
        hi += 1.0
        f_hi = func(math.exp(hi))
    side = 0
    for _ in range(100):
        mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        f_mid = func(math.exp(mid))
        if f_mid > 0.0:
            lo, f_lo = mid, f_mid
            if side == -1:
                f_hi *= 0.5
            side = -1
        else:
            hi, f_hi = mid, f_mid
            if side == 1:
                f_lo *= 0.5
            side = 1
        if hi - lo < rtol or f_mid == 0.0:
            break
    return math.exp(hi)


@record(slots=True)
class TransferLength:
    """The length X of a transfer driven at speed, and the constraint that fixes it.

    Attributes
    ----------
    length : float
        X, m: the largest of the three below.
    x_steer : float
        X at which the peak steering equals the steering limit, m.
    x_lat_accel : float or None
        X at which the peak lateral acceleration v²κ equals the limit, m (None: no limit).
    x_steer_rate : float or None
        X at which the peak steering rate v·|dφ/ds| equals the limit, m (None: no limit).
    governed_by : str
        Which of them is the largest: "steering limit", "lateral acceleration" or "steering rate".
    steer_limit_deg : float
        The steering limit used, degrees.
    """

    length: float
    x_steer: float
    x_lat_accel: float | None
    x_steer_rate: float | None
    governed_by: str
    steer_limit_deg: float


def transfer_length_in_motion(
    curve: Curve | str,
    vehicle: Vehicle,
    *,
    offset: float,
    speed: float,
    max_lat_accel: float | None,
    max_steer_deg: float,
    steer_rate: float | None = None,
) -> TransferLength:
    """The shortest X of a transfer of offset Y driven at ``speed`` within all three limits.

    Parameters
    ----------
    curve : Curve or str
    vehicle : Vehicle
        Supplies L; its own steering limit caps ``max_steer_deg``.
    offset : float
        Y, m (its sign, the side, does not matter).
    speed : float
        v, m/s.
    max_lat_accel : float or None
        a, m/s² (None or inf: no limit).
    max_steer_deg : float
        Steering limit for the manoeuvre, degrees (capped at the vehicle's).
    steer_rate : float or None
        Steering-rate limit, rad/s (None: none).

    Notes
    -----
    Steering and lateral acceleration: X_min (eq. 19-23) for the limit
    min(φmax, atan(L·a/v²)), exact. Steering rate: the root in X of
    v·max|dφ/ds| = rate (the peak falls monotonically as X grows), by
    regula falsi in ln X; X_rate is the upper end of the final bracket, so
    the rate at X_rate is within the limit.
    """
    curve = get_curve(curve)
    wheelbase = vehicle.wheelbase
    y = abs(float(offset))
    limit_deg = min(float(max_steer_deg), vehicle.max_steer_deg)
    limits = [math.radians(limit_deg)]
    if max_lat_accel is not None and math.isfinite(max_lat_accel):
        limits.append(math.atan(wheelbase * max_lat_accel / speed**2))
    x_limits = x_min_array(curve, wheelbase, y, np.array(limits))[0]  # both in one (vectorised) search
    x_steer = float(x_limits[0])
    x_lat = float(x_limits[1]) if len(limits) > 1 else None
    x_rate = None
    if steer_rate is not None and math.isfinite(steer_rate):
        target = steer_rate / speed  # largest |dφ/ds| allowed, rad/m

        def excess(length: float) -> float:
            """ln(peak |dφ/ds| / allowed): falls monotonically, nearly linearly in ln X."""
            return math.log(peak_dsteer_ds(ParallelTransfer(curve, length, y), wheelbase)[0] / target)

        x_rate = _root_in_log(excess, max(x_steer, x_lat or 0.0))
    candidates = [(x_steer, GOVERNED_BY[0]), (x_lat or 0.0, GOVERNED_BY[1]), (x_rate or 0.0, GOVERNED_BY[2])]
    length, governed = max(candidates, key=lambda item: item[0])
    return TransferLength(length, x_steer, x_lat, x_rate, governed, limit_deg)


#: The fit's X on the search grid must be this much (relative) shorter than the quintic's there for the
#: quintic's exact X to be skipped: the grid and the exact X agree within ~3e-5 (measured; both ways).
_SURE_MARGIN = 1e-3


def fit_in_motion(fit: Curve, choice: TransferLength | None, vehicle: Vehicle, *, offset: float, speed: float,
                  max_lat_accel: float | None, max_steer_deg: float,
                  steer_rate: float | None) -> tuple[Curve, TransferLength]:
    """The ``fitted`` member for a transfer at speed, and its X: never longer than the quintic's.

    The member minimises X under the manoeuvre's own limits
    (:func:`ffplan.manoeuvres.fitting.fit_transfer`): |φ| ≤ min(φmax,
    atan(L·a/v²)) (steering limit and lateral acceleration) and |dφ/ds| ≤
    steer_rate / v (the steering rate at speed). Its X is then found exactly
    like any curve's (:func:`transfer_length_in_motion`), and the member with
    no terms (the quintic's shape) is kept if the fit is not shorter. ``fit``
    and ``choice``: the registered ``fitted`` and its X (the quintic's), or
    None to have it computed only where the comparison needs it (the fit is
    not clearly shorter on the search grid, by :data:`_SURE_MARGIN`).
    """
    from ffplan.manoeuvres.fitting import fit_transfer, grid_length

    limit = math.radians(min(float(max_steer_deg), vehicle.max_steer_deg))
    if max_lat_accel is not None and math.isfinite(max_lat_accel):
        limit = min(limit, math.atan(vehicle.wheelbase * max_lat_accel / speed**2))
    sigma = math.inf if steer_rate is None or not math.isfinite(steer_rate) else steer_rate / speed
    member = fit_transfer(wheelbase=vehicle.wheelbase, offset=offset, max_steer=limit, sigma=sigma)
    fitted = transfer_length_in_motion(member, vehicle, offset=offset, speed=speed, max_lat_accel=max_lat_accel,
                                       max_steer_deg=max_steer_deg, steer_rate=steer_rate)
    if choice is None:
        if not any(member.coefficients) and member.ramp is None:  # the quintic's shape: the same X, to the bit
            return fit, fitted
        bounds = dict(wheelbase=vehicle.wheelbase, offset=offset, max_steer=limit, sigma=sigma)
        if grid_length(member, **bounds) < (1.0 - _SURE_MARGIN) * grid_length(fit, **bounds):
            return member, fitted
        choice = transfer_length_in_motion(fit, vehicle, offset=offset, speed=speed, max_lat_accel=max_lat_accel,
                                           max_steer_deg=max_steer_deg, steer_rate=steer_rate)
    return (member, fitted) if fitted.length < choice.length else (fit, choice)


def check_drivable_in_motion(fit: Curve, manoeuvre: str, speed: float) -> Curve:
    """``fit``, or a :class:`FieldError` on ``curve`` for a curve that steers at standstill inside the transfer.

    The two arcs (``arcs``) reverse the steering at rest at their inflection: there is no
    member to drive at speed, not even an infeasible one (the cubic and cosine, whose steering
    jumps only at the ends, are answered infeasible with the size of the jump).
    """
    if fit.standstill_points:
        raise FieldError("curve", f"the {fit.name} curve reverses the steering at standstill at its inflection "
                                  f"(eq. 8), so {manoeuvre} at {speed:g} m/s cannot be driven on it; "
                                  "use quintic or fitted (continuous steering)")
    return fit


@record
class LaneChangePlan(PlotMixin):
    """A lane change at speed (§4.4): the transfer, its figures and its trajectory.

    Attributes
    ----------
    vehicle : Vehicle
    curve : Curve
    speed : float
        m/s, at both ends and throughout (unless slowed for the steering rate).
    lane_width : float
        Y, m, to the left.
    max_lat_accel : float or None
        m/s².
    max_steer_deg : float
        The steering limit asked for, degrees.
    choice : TransferLength
        X and the limits it was chosen against.
    peak_steer_deg, peak_steer_x : float
        The largest |φ| along the path (degrees) and where (m along x).
    peak_curvature : float
        Largest |κ|, 1/m.
    end_steer_jump_deg : float
        The steering change needed at each end at standstill (0 for the quintic), degrees.
    route : Route
    trajectory : Trajectory
    feasible : bool
    reason : str
    """

    vehicle: Vehicle
    curve: Curve
    speed: float
    lane_width: float
    max_lat_accel: float | None
    max_steer_deg: float
    choice: TransferLength
    peak_steer_deg: float
    peak_steer_x: float
    peak_curvature: float
    end_steer_jump_deg: float
    route: Route
    trajectory: Trajectory
    feasible: bool
    reason: str

    @property
    def transfer(self) -> ParallelTransfer:
        return self.route.legs[0].shape  # type: ignore[return-value]

    def __repr__(self) -> str:
        answer = (f"{self.curve.name} X {self.choice.length:.2f} m set by the {self.choice.governed_by}, "
                  f"{self.trajectory.duration:.2f} s")
        return (f"LaneChangePlan({self.vehicle.name} at {self.speed:g} m/s, lane {self.lane_width:.2f} m: "
                f"{verdict(self, answer)})")

    def as_dict(self) -> dict[str, object]:
        """The ``ffplan lanechange --json`` object (metres, m/s, m/s², degrees)."""
        choice = self.choice
        return {
            "manoeuvre": "lanechange",
            "vehicle": self.vehicle.name,
            "curve": self.curve.name,
            "speed": self.speed,
            "lane_width": self.lane_width,
            "max_lat_accel": self.max_lat_accel,
            "max_steer_deg": self.max_steer_deg,
            "steer_limit_deg": choice.steer_limit_deg,
            "transfer_length": choice.length,
            "governed_by": choice.governed_by,
            "x_steer": choice.x_steer,
            "x_lat_accel": choice.x_lat_accel,
            "x_steer_rate": choice.x_steer_rate,
            "peak_steer_deg": self.peak_steer_deg,
            "peak_steer_x": self.peak_steer_x,
            "peak_curvature": self.peak_curvature,
            "min_radius": math.inf if self.peak_curvature == 0 else 1.0 / self.peak_curvature,
            "peak_lateral_accel_at_speed": self.speed**2 * self.peak_curvature,
            "end_steer_jump_deg": self.end_steer_jump_deg,
            "path_length": self.route.length,
            "feasible": self.feasible,
            "reason": self.reason,
            **self.trajectory.summary(),
        }


def plan_lanechange(
    vehicle: Vehicle,
    *,
    speed: float,
    lane_width: float = DEFAULT_LANE_WIDTH,
    max_lat_accel: float | None = DEFAULT_MAX_LAT_ACCEL,
    max_steer_deg: float = DEFAULT_MAX_STEER_IN_MOTION_DEG,
    curve: Curve | str = "quintic",
    accel: float | None = None,
    steer_rate: float | None = None,
    step: float = DEFAULT_STEP,
) -> LaneChangePlan:
    """Plan a lane change to the left at ``speed`` (§4.4; X as in :func:`transfer_length_in_motion`).

    Parameters
    ----------
    vehicle : Vehicle
    speed : float
        v, m/s (> 0), kept at both ends.
    lane_width : float
        Y, m (> 0).
    max_lat_accel : float or None
        Lateral acceleration limit, m/s² (None or inf: none).
    max_steer_deg : float
        Steering limit in motion, degrees, in (0, 90); capped at the vehicle's limit.
    curve : Curve or str
        Fitting curve; only curves with continuous steering can be driven in motion: the quintic, or
        ``fitted`` (fitted to these limits by :func:`fit_in_motion`: never longer than the quintic).
    accel : float or None
        Acceleration limit for the trajectory, m/s² (used only if it must slow down).
    steer_rate : float or None
        Steering-rate limit, rad/s.
    step : float
        Sample spacing of the trajectory, m.

    Returns
    -------
    LaneChangePlan
        ``feasible`` is False (with the reason) for a curve whose steering jumps at its ends.
    """
    speed = _check_positive(speed, "speed", "m/s")
    lane_width = _check_positive(lane_width, "lane_width", "m")
    if max_lat_accel is not None:
        max_lat_accel = _check_positive(max_lat_accel, "max_lat_accel", "m/s²", allow_inf=True)
        if math.isinf(max_lat_accel):
            max_lat_accel = None
    if not 0.0 < float(max_steer_deg) < 90.0:
        raise FieldError("max_steer_deg", f"must be between 0 and 90 degrees (exclusive), got {max_steer_deg!r}")
    fit = check_drivable_in_motion(get_curve(curve), "a lane change", speed)
    if fit.name == "fitted":
        fit, choice = fit_in_motion(fit, None, vehicle, offset=lane_width, speed=speed,
                                    max_lat_accel=max_lat_accel, max_steer_deg=max_steer_deg, steer_rate=steer_rate)
    else:
        choice = transfer_length_in_motion(
            fit, vehicle, offset=lane_width, speed=speed, max_lat_accel=max_lat_accel,
            max_steer_deg=max_steer_deg, steer_rate=steer_rate,
        )
    transfer = ParallelTransfer(fit, choice.length, lane_width)
    peak = peak_steer(transfer, vehicle.wheelbase)
    jump = math.degrees(math.atan(vehicle.wheelbase * abs(float(curvature(transfer, 0.0)))))
    route = Route([Leg(transfer, label="lane change")])
    trajectory = plan_trajectory(
        route, vehicle, speed=speed, accel=accel, steer_rate=steer_rate,
        start_speed=speed, end_speed=speed, step=step,
    )
    feasible, reason = True, ""
    if not fit.continuous_steering:
        feasible = False
        reason = (
            f"the {fit.name} curve needs the steering to jump from 0° to {jump:.2f}° at the start and back "
            f"at the end (eq. 8: y'' ≠ 0 at its ends), possible only at standstill; a lane change is driven "
            f"at {speed:g} m/s: use the quintic"
        )
    return LaneChangePlan(
        vehicle=vehicle,
        curve=fit,
        speed=speed,
        lane_width=lane_width,
        max_lat_accel=max_lat_accel,
        max_steer_deg=float(max_steer_deg),
        choice=choice,
        peak_steer_deg=peak.steer_deg,
        peak_steer_x=peak.x,
        peak_curvature=peak.curvature,
        end_steer_jump_deg=jump,
        route=route,
        trajectory=trajectory,
        feasible=feasible,
        reason=reason,
    )

"""Obstacle avoidance and overtaking: two transfers joined by a straight (paper §4.4, Fig. 13).

The vehicle drives at speed v in the centre of its lane (rear axle on y = 0,
heading +x). An obstacle, a rectangle of length Lo and width Wo centred in
the same lane, is ahead, standing still or moving at vo < v. The vehicle
pulls out by Y along a quintic transfer of length X, drives a straight of
length S in the next lane, and returns along the mirror image of the first
transfer (Fig. 13).

* X is chosen as for a lane change (:func:`~ffplan.manoeuvres.lanechange.transfer_length_in_motion`):
  the shortest X whose steering stays within the limit for manoeuvres in
  motion (15°, §4.4: eq. 19-21, the exact X_min here), whose lateral
  acceleration v²κ stays within a comfort limit, and, with a steering-rate
  limit, whose steering rate v·|dφ/ds| does. The paper uses the steering
  limit alone; give an infinite lateral-acceleration limit for its X.
* Where to start: the smallest distance d from the vehicle's rear axle to
  the obstacle's rear edge (at the start) for which the whole body keeps the
  clearance c from the obstacle's footprint during the first transfer
  (exact signed distance of the two rectangles, footprint.signed_distance).
* The straight: the vehicle returns only when it is past the obstacle, its
  rear bumper G (``gap_ahead``) ahead of the obstacle's front edge, and when
  the whole return transfer keeps the clearance c.

For a moving obstacle everything is done in the obstacle's frame, where the
vehicle's pose at time t is (x(t) − vo·t, y(t), θ(t)); the vehicle keeps its
speed v, so t = s/v along the path. While the vehicle drives the straight the
obstacle moves on, so the straight must be longer than the relative advance
it has to make, S_rel, by the obstacle's travel in that time:
S = S_rel / (1 − vo/v).

The return transfer is the mirror image of the first: at the same distance
along each, y ↦ Y − y and the heading and steering change sign (a reflection
in the line y = Y/2, shifted along x; for these point-symmetric curves also
the reflection of the first transfer's path in the vertical line through the
middle of the straight).
"""

from __future__ import annotations

import math

import numpy as np

from ffplan import defaults
from ffplan.curves import QUINTIC, Curve, ParallelTransfer, get_curve
from ffplan.errors import FieldError
from ffplan.footprint import Rect, body_corners, minimize_along, signed_distance
from ffplan.manoeuvres.lanechange import (
    DEFAULT_LANE_WIDTH,
    DEFAULT_MAX_LAT_ACCEL,
    DEFAULT_MAX_STEER_IN_MOTION_DEG,
    TransferLength,
    check_drivable_in_motion,
    fit_in_motion,
    transfer_length_in_motion,
)
from ffplan.records import record
from ffplan.results import PlotMixin, verdict
from ffplan.route import Leg, Route, Straight
from ffplan.steering import peak_steer
from ffplan.trajectory import DEFAULT_STEP, Trajectory, plan_trajectory
from ffplan.vehicle import Vehicle

__all__ = [
    "DEFAULT_SPEED",
    "DEFAULT_CLEARANCE",
    "DEFAULT_GAP_AHEAD",
    "OvertakePlan",
    "plan_overtake",
]

#: The longest manoeuvre laid out along the road, m (ffplan's length range).
_LONGEST_ROAD = 1e4

#: The defaults, declared in :mod:`ffplan.defaults`: speed of the overtaking vehicle (m/s), clearance
#: between the bodies (m), gap past the obstacle before the return (m).
DEFAULT_SPEED = defaults.OVERTAKE_SPEED
DEFAULT_CLEARANCE = defaults.OVERTAKE_CLEARANCE
DEFAULT_GAP_AHEAD = defaults.GAP_AHEAD

_GRID = 201  # fewest samples of a transfer for the threshold search
_GRID_MAX = 1601  # most samples
_COARSE_SPACING = 0.25  # m: the largest spacing of the search grid
_FINE = 21  # samples of each zoom round: the bracket shrinks tenfold
_ZOOMS = 6  # rounds: from 0.5 m to 0.5 µm
_CANDIDATES = 2  # local maxima refined
_BISECTIONS = 34  # a bracket of tens of metres down to about a nanometre


def _check(value: float, name: str, unit: str, *, zero: bool = False, inf: bool = False) -> float:
    number = float(value)
    bad = math.isnan(number) or number < 0.0 or (number == 0.0 and not zero) or (math.isinf(number) and not inf)
    if bad:
        kind = "≥ 0" if zero else "> 0"
        raise FieldError(name, f"must be a {'' if inf else 'finite '}number of {unit} {kind}, got {value!r}")
    return number


# --------------------------------------------------------------------------- clearance thresholds


def _threshold(quads: np.ndarray, length: float, width: float, margin: float, ahead: bool) -> np.ndarray:
    """For each body quad (n, 4, 2): where the obstacle's rear edge may be at the nearest, shape (n,).

    The obstacle is the rectangle [e, e + length] × [−width/2, width/2]. With
    ``ahead``, the smallest e for which it lies ahead of the body with the
    signed distance ≥ ``margin`` (for every larger e too); otherwise the largest
    e for which it lies behind. −inf (ahead) or +inf (behind) when the body
    is clear of the obstacle's lane band by the margin whatever e is. Bisection
    on e, all quads at once: the signed distance between convex sets along a
    line of translation is convex, so {e: distance < margin} is one interval;
    the bisection starts from a position inside it.
    """
    xs = quads[..., 0]
    band = Rect("obstacle", 0.0, length, -0.5 * width, 0.5 * width)
    result = np.full(xs.shape[0], -np.inf if ahead else np.inf)

    def distance(q: np.ndarray, e: np.ndarray) -> np.ndarray:
        shifted = q.copy()
        shifted[..., 0] -= e[:, None]
        return signed_distance(shifted, band)

    # a position inside {e: distance < margin} when there is one: the body's centre abreast of the
    # obstacle's (overlapping bands), or one of its corners (a body clear of the band is nearest to
    # it at a corner, and the obstacle covering that corner's x is at that nearest distance)
    candidates = np.concatenate([0.5 * (xs.min(axis=1) + xs.max(axis=1))[:, None], xs], axis=1) - 0.5 * length
    nearest = np.stack([distance(quads, candidates[:, k]) for k in range(candidates.shape[1])], axis=1)
    pick = np.argmin(nearest, axis=1)
    inside = candidates[np.arange(xs.shape[0]), pick]
    blocked = nearest[np.arange(xs.shape[0]), pick] < margin
    if not np.any(blocked):
        return result
    q, xq, inside = quads[blocked], xs[blocked], inside[blocked]
    outside = xq.max(axis=1) + margin + 1.0 if ahead else xq.min(axis=1) - length - margin - 1.0
    for _ in range(_BISECTIONS):
        mid = 0.5 * (inside + outside)
        near = distance(q, mid) < margin
        inside = np.where(near, mid, inside)
        outside = np.where(near, outside, mid)
    result[blocked] = outside
    return result


@record
class _Template:
    """A transfer's body poses in the obstacle's frame, the leg starting at x = 0 (and its own y) at time 0."""

    leg: Leg
    xf_s: tuple[np.ndarray, np.ndarray]  # a dense table of frame x and arc length, for s(x)
    vehicle: Vehicle
    speed: float
    obstacle_speed: float

    @classmethod
    def of(cls, transfer: ParallelTransfer, vehicle: Vehicle, speed: float, obstacle_speed: float,
           y0: float = 0.0) -> "_Template":
        """The transfer starting at (0, ``y0``): along x the leg is placed later, across it is where it is."""
        leg = Leg(transfer, origin=(0.0, y0))
        table = leg.sample(1.0, count=2049)
        return cls(leg, (table.x_frame, table.s), vehicle, speed, obstacle_speed)

    def arc(self, xf: np.ndarray) -> np.ndarray:
        return np.interp(xf, *self.xf_s)

    def quads(self, xf: np.ndarray) -> np.ndarray:
        """Body corners (n, 4, 2) at frame x ``xf``, moved back by the obstacle's travel vo·s/v."""
        xf = np.atleast_1d(np.asarray(xf, dtype=float))
        samples = self.leg.sample(self.vehicle.wheelbase, x_frame=xf)
        x_rel = samples.x - self.obstacle_speed * self.arc(xf) / self.speed
        return body_corners(self.vehicle, x_rel, samples.y, samples.heading)

    def extreme_threshold(self, length: float, width: float, margin: float, ahead: bool) -> float:
        """max (ahead) or min (behind) over the transfer of :func:`_threshold`.

        A grid at most 0.25 m apart brackets the local extrema; around the best
        few, the bracket is narrowed by zooming: each round samples it afresh
        and keeps the two cells beside the best sample, a factor of ten per
        round. Peaks can be sharp (where the critical contact moves from a
        corner to an edge, rounded only by the margin), so no smoothness is
        assumed.
        """
        end = self.leg.shape.x_end
        count = int(np.clip(math.ceil(end / _COARSE_SPACING) + 1, _GRID, _GRID_MAX))
        grid = np.linspace(0.0, end, count)
        sign = 1.0 if ahead else -1.0
        values = sign * _threshold(self.quads(grid), length, width, margin, ahead)
        if not np.any(np.isfinite(values)):
            return float(sign * values[0])
        # local maxima of the coarse samples, best first
        padded = np.concatenate([[-np.inf], values, [-np.inf]])
        peaks = np.flatnonzero((values >= padded[:-2]) & (values >= padded[2:]) & np.isfinite(values))
        peaks = peaks[np.argsort(values[peaks])[::-1][:_CANDIDATES]]
        best = float(values[peaks[0]])
        for i in peaks:
            lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, count - 1)]
            for _ in range(_ZOOMS):
                fine = np.linspace(lo, hi, _FINE)
                refined = sign * _threshold(self.quads(fine), length, width, margin, ahead)
                j = int(np.argmax(refined))
                best = max(best, float(refined[j]))
                lo, hi = fine[max(j - 1, 0)], fine[min(j + 1, _FINE - 1)]
        return sign * best


# --------------------------------------------------------------------------- the plan


@record
class OvertakePlan(PlotMixin):
    """Passing a stationary or overtaking a moving obstacle (§4.4, Fig. 13).

    All positions are in the scene at the start: the vehicle's rear axle at
    the origin heading +x, the obstacle ahead in the same lane. Lengths m,
    speeds m/s, times s.

    Attributes
    ----------
    vehicle : Vehicle
    speed, obstacle_speed : float
    obstacle_length, obstacle_width : float
    offset : float
        Y, the lateral offset to the passing lane, m.
    clearance : float
        c, the clearance kept to the obstacle's footprint, m.
    gap_ahead : float
        G, m.
    max_lat_accel : float or None
    max_steer_deg : float
    choice : TransferLength
        X and what fixed it.
    peak_steer_deg : float
        The largest |φ| along a transfer, degrees.
    lateral_gap : float
        Y − (W + Wo)/2: the gap beside the obstacle while on the straight, m.
    start_distance : float or None
        d, from the rear axle at the start to the obstacle's rear edge, m.
    straight_length : float or None
        S, m (ground).
    straight_relative : float or None
        S_rel = S·(1 − vo/v), the advance on the obstacle during the straight, m.
    return_gap : float or None
        Obstacle front edge to the vehicle's rear bumper when the return begins, m.
    end_gap : float or None
        The same at the end of the manoeuvre, m.
    min_clearance : float or None
        Smallest signed distance between the bodies over the manoeuvre, m.
    min_clearance_leg : str or None
        Where it occurs: "pull-out", "straight" or "return".
    route : Route
    trajectory : Trajectory
    feasible : bool
    reason : str
    curve : Curve
        The transfers' curve (the quintic unless ``fitted`` was asked for).
    """

    vehicle: Vehicle
    speed: float
    obstacle_speed: float
    obstacle_length: float
    obstacle_width: float
    offset: float
    clearance: float
    gap_ahead: float
    max_lat_accel: float | None
    max_steer_deg: float
    choice: TransferLength
    peak_steer_deg: float
    lateral_gap: float
    start_distance: float | None
    straight_length: float | None
    straight_relative: float | None
    return_gap: float | None
    end_gap: float | None
    min_clearance: float | None
    min_clearance_leg: str | None
    route: Route
    trajectory: Trajectory
    feasible: bool
    reason: str
    curve: Curve = QUINTIC

    @property
    def moving(self) -> bool:
        return self.obstacle_speed > 0.0

    def obstacle_at(self, t: float) -> Rect | None:
        """The obstacle's footprint at time t (None when no start distance could be found)."""
        if self.start_distance is None:
            return None
        x0 = self.start_distance + self.obstacle_speed * t
        half = 0.5 * self.obstacle_width
        return Rect("obstacle", x0, x0 + self.obstacle_length, -half, half)

    @property
    def total_length(self) -> float | None:
        """2X + S, the distance covered along the road, m."""
        return None if self.straight_length is None else 2.0 * self.choice.length + self.straight_length

    def __repr__(self) -> str:
        total = "" if self.total_length is None else f", {self.total_length:.2f} m along the road"
        answer = f"X {self.choice.length:.2f} m{total}, {self.trajectory.duration:.2f} s"
        passing = "overtaking" if self.moving else "passing"
        return (f"OvertakePlan({self.vehicle.name} at {self.speed:g} m/s {passing} a {self.obstacle_length:.2f} m "
                f"obstacle: {verdict(self, answer)})")

    def as_dict(self) -> dict[str, object]:
        """The ``ffplan overtake --json`` object."""
        choice = self.choice
        duration = self.trajectory.duration
        start = self.obstacle_at(0.0)
        end = self.obstacle_at(duration)
        legs = []
        for leg in self.route.legs:
            a, b = leg.start_pose, leg.end_pose
            legs.append(
                {
                    "label": leg.label,
                    "kind": "straight" if isinstance(leg.shape, Straight) else "transfer",
                    "length": leg.shape.x_end - leg.shape.x_start,
                    "offset": getattr(leg.shape, "offset", 0.0),
                    "path_length": leg.arc_length(),
                    "start": {"x": a.x, "y": a.y, "heading_deg": a.heading_deg},
                    "end": {"x": b.x, "y": b.y, "heading_deg": b.heading_deg},
                }
            )
        return {
            "manoeuvre": "overtake",
            "vehicle": self.vehicle.name,
            "curve": self.curve.name,
            "speed": self.speed,
            "obstacle_speed": self.obstacle_speed,
            "obstacle_moving": self.moving,
            "obstacle_length": self.obstacle_length,
            "obstacle_width": self.obstacle_width,
            "offset": self.offset,
            "clearance": self.clearance,
            "gap_ahead": self.gap_ahead,
            "max_lat_accel": self.max_lat_accel,
            "max_steer_deg": self.max_steer_deg,
            "steer_limit_deg": choice.steer_limit_deg,
            "transfer_length": choice.length,
            "governed_by": choice.governed_by,
            "x_steer": choice.x_steer,
            "x_lat_accel": choice.x_lat_accel,
            "x_steer_rate": choice.x_steer_rate,
            "peak_steer_deg": self.peak_steer_deg,
            "lateral_gap": self.lateral_gap,
            "start_distance": self.start_distance,
            "start_gap": None if self.start_distance is None else self.start_distance - self.vehicle.front_reach,
            "straight_length": self.straight_length,
            "straight_relative": self.straight_relative,
            "obstacle_travel_on_straight": (
                None if self.straight_length is None or self.straight_relative is None
                else self.straight_length - self.straight_relative
            ),
            "total_length": self.total_length,
            "path_length": self.route.length,
            "obstacle_travel": self.obstacle_speed * duration,
            "return_gap": self.return_gap,
            "end_gap": self.end_gap,
            "min_clearance": self.min_clearance,
            "min_clearance_leg": self.min_clearance_leg,
            "obstacle_start": None if start is None else start.as_dict(),
            "obstacle_end": None if end is None else end.as_dict(),
            "legs": legs,
            "feasible": self.feasible,
            "reason": self.reason,
            **self.trajectory.summary(),
        }


def _clearance_along(leg: Leg, vehicle: Vehicle, time_of_x, obstacle: Rect, rear_edge) -> tuple[float, float]:
    """Smallest signed distance between the body on ``leg`` and the moving obstacle, and where (frame x).

    ``time_of_x`` maps frame x on the leg to the time the vehicle is there;
    ``rear_edge`` maps time to the obstacle's rear-edge position; ``obstacle``
    is its footprint with the rear edge at 0.
    """

    def func(xf: np.ndarray) -> np.ndarray:
        xf = np.atleast_1d(xf)
        samples = leg.sample(vehicle.wheelbase, x_frame=xf)
        quads = body_corners(vehicle, samples.x - rear_edge(time_of_x(xf)), samples.y, samples.heading)
        return signed_distance(quads, obstacle)

    xf, value = minimize_along(func, leg.shape.x_start, leg.shape.x_end, samples=201, iterations=45)
    return value, xf


def plan_overtake(
    vehicle: Vehicle,
    *,
    obstacle_length: float,
    obstacle_width: float | None = None,
    offset: float = DEFAULT_LANE_WIDTH,
    speed: float = DEFAULT_SPEED,
    obstacle_speed: float = defaults.OBSTACLE_SPEED,
    max_steer_deg: float = DEFAULT_MAX_STEER_IN_MOTION_DEG,
    max_lat_accel: float | None = DEFAULT_MAX_LAT_ACCEL,
    clearance: float = DEFAULT_CLEARANCE,
    gap_ahead: float = DEFAULT_GAP_AHEAD,
    accel: float | None = None,
    steer_rate: float | None = None,
    step: float = DEFAULT_STEP,
    curve: Curve | str = "quintic",
) -> OvertakePlan:
    """Plan passing (vo = 0) or overtaking (0 < vo < v) an obstacle ahead in the same lane.

    Parameters
    ----------
    vehicle : Vehicle
    obstacle_length : float
        Lo, m (> 0).
    obstacle_width : float or None
        Wo, m (default: the vehicle's width).
    offset : float
        Y, m, to the left (> 0).
    speed : float
        v, m/s (> 0), kept throughout.
    obstacle_speed : float
        vo, m/s (≥ 0); vo ≥ v is infeasible.
    max_steer_deg : float
        Steering limit in motion, degrees (capped at the vehicle's).
    max_lat_accel : float or None
        m/s² (None or inf: the paper's X, from the steering limit alone).
    clearance : float
        c, m (≥ 0).
    gap_ahead : float
        G, m (≥ 0).
    accel, steer_rate : float or None
        Limits for the trajectory (m/s², rad/s).
    step : float
        Trajectory sample spacing, m.
    curve : Curve or str
        The transfers' curve: the quintic, or ``fitted`` (fitted to the same limits for the shortest X,
        never longer than the quintic's); a curve with standstill steering is infeasible in motion.

    Returns
    -------
    OvertakePlan
        Infeasible (with the reason in numbers) when the obstacle is not
        slower than the vehicle or the offset leaves less than the clearance
        beside it.
    """
    speed = _check(speed, "speed", "m/s")
    obstacle_speed = _check(obstacle_speed, "obstacle_speed", "m/s", zero=True)
    obstacle_length = _check(obstacle_length, "obstacle_length", "m")
    obstacle_width = vehicle.width if obstacle_width is None else _check(obstacle_width, "obstacle_width", "m")
    offset = _check(offset, "offset", "m")
    clearance = _check(clearance, "clearance", "m", zero=True)
    gap_ahead = _check(gap_ahead, "gap_ahead", "m", zero=True)
    if max_lat_accel is not None:
        max_lat_accel = _check(max_lat_accel, "max_lat_accel", "m/s²", inf=True)
        if math.isinf(max_lat_accel):
            max_lat_accel = None
    if not 0.0 < float(max_steer_deg) < 90.0:
        raise FieldError("max_steer_deg", f"must be between 0 and 90 degrees (exclusive), got {max_steer_deg!r}")

    fit = check_drivable_in_motion(get_curve(curve), "an overtake", speed)
    if fit.name == "fitted":
        fit, choice = fit_in_motion(fit, None, vehicle, offset=offset, speed=speed, max_lat_accel=max_lat_accel,
                                    max_steer_deg=max_steer_deg, steer_rate=steer_rate)
    else:
        choice = transfer_length_in_motion(
            fit, vehicle, offset=offset, speed=speed, max_lat_accel=max_lat_accel,
            max_steer_deg=max_steer_deg, steer_rate=steer_rate,
        )
    x = choice.length
    out = ParallelTransfer(fit, x, offset)
    back = ParallelTransfer(fit, x, -offset)
    peak = peak_steer(out, vehicle.wheelbase)
    lateral_gap = offset - 0.5 * (vehicle.width + obstacle_width)
    relative = 1.0 - obstacle_speed / speed  # share of the vehicle's advance it gains on the obstacle

    reasons = []
    if not fit.steering_continuous_in_motion:
        reasons.append(f"the {fit.name} curve needs the steering to change at standstill (eq. 8), impossible at "
                       f"{speed:g} m/s: use the quintic or fitted")
    if obstacle_speed >= speed:
        reasons.append(
            f"the obstacle's speed {obstacle_speed:g} m/s is not below the vehicle's {speed:g} m/s: "
            f"it cannot be overtaken (the straight would never end)"
        )
    if lateral_gap < clearance:
        needed = clearance + 0.5 * (vehicle.width + obstacle_width)
        reasons.append(
            f"the offset {offset:.2f} m leaves a gap of {lateral_gap:.2f} m beside the obstacle, "
            f"{clearance - lateral_gap:.2f} m less than the clearance {clearance:.2f} m; "
            f"an offset of at least {needed:.2f} m is needed"
        )
    # lay the manoeuvre out with the clearance that can be kept (the gap beside, when smaller)
    margin = min(clearance, lateral_gap)
    start_distance = straight = straight_rel = None
    if lateral_gap > 0.0:
        pull_out = _Template.of(out, vehicle, speed, obstacle_speed)
        start_distance = pull_out.extreme_threshold(obstacle_length, obstacle_width, margin, ahead=True)
        if not math.isfinite(start_distance):  # the body never enters the obstacle's lane band
            start_distance = vehicle.front_reach + margin
    if start_distance is not None and obstacle_speed < speed:
        s_out = pull_out.xf_s[1][-1]
        returning = _Template.of(back, vehicle, speed, obstacle_speed, y0=offset)
        behind = returning.extreme_threshold(obstacle_length, obstacle_width, margin, ahead=False)
        need_clear = -behind  # the return must begin at least this far past the obstacle's rear edge
        need_gap = obstacle_length + gap_ahead + vehicle.rear_overhang
        need = max(need_clear, need_gap)
        # relative position of the rear axle at the end of the pull-out: x − vo·t − d
        at_end_out = x - obstacle_speed * s_out / speed - start_distance
        straight_rel = max(need - at_end_out, 0.0)
        straight = straight_rel / relative
        if 2 * x + straight > _LONGEST_ROAD:  # an obstacle barely slower: the straight runs on without end
            reasons.append(
                f"overtaking an obstacle only {speed - obstacle_speed:.3g} m/s slower needs a straight of "
                f"{straight:.3g} m ({straight / speed:.3g} s), more than the {_LONGEST_ROAD:g} m ffplan plans with"
            )
            straight = None
    legs = [Leg(out, label="pull-out")]
    if straight is not None:
        if straight > 0.0:
            legs.append(Leg(Straight(straight), origin=(x, offset), label="straight"))
        legs.append(Leg(back, origin=(x + straight, offset), label="return"))
    route = Route(legs)
    trajectory = plan_trajectory(
        route, vehicle, speed=speed, accel=accel, steer_rate=steer_rate,
        start_speed=speed, end_speed=speed, step=step,
    )

    return_gap = end_gap = min_clear = None
    min_leg = None
    if start_distance is not None and (straight is not None or obstacle_speed >= speed):
        # verify on the trajectory itself: its own times, the obstacle moved on to where it is then
        moving = trajectory.gear != 0
        s_row, t_row = trajectory.s[moving], trajectory.t[moving]
        half = 0.5 * obstacle_width
        obstacle = Rect("obstacle", 0.0, obstacle_length, -half, half)

        def rear_edge(t: np.ndarray | float) -> np.ndarray | float:
            return start_distance + obstacle_speed * t

        results = []
        s_start = 0.0
        for leg in legs:
            table = leg.sample(1.0, count=2049)

            def time_of_x(xf: np.ndarray, table=table, s_start=s_start) -> np.ndarray:
                return np.interp(s_start + np.interp(xf, table.x_frame, table.s), s_row, t_row)

            value, _ = _clearance_along(leg, vehicle, time_of_x, obstacle, rear_edge)
            results.append((value, leg.label))
            s_start += float(table.s[-1])
        min_clear, min_leg = min(results)
        if straight is not None:
            t_return = float(np.interp(s_start - legs[-1].arc_length(), s_row, t_row))
            return_gap = (x + straight) - vehicle.rear_overhang - (rear_edge(t_return) + obstacle_length)
            end_gap = (2 * x + straight) - vehicle.rear_overhang - (rear_edge(trajectory.duration) + obstacle_length)
    if not reasons and min_clear is not None and min_clear < clearance - 1e-6:
        # the layout is designed to keep the clearance; the trajectory is the judge
        reasons.append(
            f"the body comes within {min_clear:.3f} m of the obstacle on the {min_leg}, "
            f"{clearance - min_clear:.3f} m less than the clearance {clearance:.2f} m"
        )
    feasible = not reasons
    return OvertakePlan(
        vehicle=vehicle,
        speed=speed,
        obstacle_speed=obstacle_speed,
        obstacle_length=obstacle_length,
        obstacle_width=obstacle_width,
        offset=offset,
        clearance=clearance,
        gap_ahead=gap_ahead,
        max_lat_accel=max_lat_accel,
        max_steer_deg=float(max_steer_deg),
        choice=choice,
        peak_steer_deg=peak.steer_deg,
        lateral_gap=lateral_gap,
        start_distance=start_distance,
        straight_length=straight,
        straight_relative=straight_rel,
        return_gap=return_gap,
        end_gap=end_gap,
        min_clearance=min_clear,
        min_clearance_leg=min_leg,
        route=route,
        trajectory=trajectory,
        feasible=feasible,
        reason="; ".join(reasons),
        curve=fit,
    )

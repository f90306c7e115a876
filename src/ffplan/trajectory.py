"""Trajectories: time along a planned route, and the control inputs u1, u2 (paper §2, eq. 7).

A route fixes the *path*; a trajectory adds the time course along it (eq. 7,
x = x(t), y = f(x(t))). From the speed profile v(s) along the distance
travelled s follow the two inputs of the car-like robot (§2):

* u1 = ±v, the signed speed of the rear-axle midpoint (negative in reverse);
* u2 = dφ/dt = (dφ/ds)·v, the steering rate, with dφ/ds exact from y''' (eq. 3-5).

Speed profile
-------------
Along each stretch driven without stopping (a *segment*: consecutive legs in
the same gear whose steering is continuous at the joins) the speed is the
largest that keeps to

* the speed limit ``speed`` (the cruise speed);
* the acceleration limit ``accel`` (the same for braking), the speed at each
  end of the segment being fixed: 0 where the vehicle stops, ``start_speed``
  / ``end_speed`` at the ends of the route;
* the steering-rate limit ``steer_rate``: |u2| = v·|dφ/ds| ≤ rate, i.e. the
  speed ceiling v ≤ rate / |dφ/ds|, which slows the vehicle where the steering
  changes quickly along the path.

That largest profile is the minimum of a forward pass (accelerating from each
ceiling) and a backward pass (braking into each ceiling), both exact and
vectorised: v_i² = min_j (c_j² + 2a·|s_i − s_j|) over the ceilings c_j, a
running minimum. Between samples the acceleration is taken as constant, so
the time of an interval is Δt = 2Δs / (v_i + v_{i+1}) (exact where a limit
binds). Without an acceleration limit the speed follows the ceilings and
jumps at the ends of a segment.

Standstill phases
-----------------
The steering can change without moving only at standstill (§2, eq. 8). A
trajectory therefore contains an explicit standstill phase, turning the wheels
at the rate limit (or instantly without one),

* at the start of a route begun at rest, from ``start_steer`` (default 0: the
  wheels straight) to the steering the path needs there (non-zero for the
  cubic and cosine curves of eq. 8);
* between two segments: at every change of gear (the speed passes through 0),
  and wherever the steering of two legs differs at their join;
* at the end of a route ended at rest, back to ``end_steer`` (default 0).

A route begun or ended in motion whose steering differs from ``start_steer`` /
``end_steer`` there cannot be driven: the trajectory still contains the
instantaneous change (two rows at the same time) and records it in
:attr:`Trajectory.steer_jumps`, for the caller to declare the plan infeasible.

Rows
----
Each row is the state at time t and the instantaneous inputs there. Where
one phase ends and the next begins the row is repeated with the same t and
state, showing the one-sided values (speed jumps without an acceleration
limit; the steering rate jumps between a standstill phase and driving; an
instantaneous steering change shows as two rows of different steering, the
rate column holding ±inf). The heading is that of the vehicle's front,
continuous (unwrapped) and starting in (−180°, 180°].
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ffplan.errors import FieldError
from ffplan.records import record
from ffplan.route import Leg, LegSamples, Route, wrap_angle
from ffplan.vehicle import Vehicle

__all__ = [
    "GEAR_NAMES",
    "COLUMNS",
    "DEFAULT_STEP",
    "DEFAULT_MAX_STEER_STEP",
    "DEFAULT_MAX_TIME_STEP",
    "SteerJump",
    "Trajectory",
    "plan_trajectory",
    "empty_summary",
    "unavailable_summary",
]

FloatArray = NDArray[np.float64]

#: Gear codes of :attr:`Trajectory.gear` and their names in the CSV.
GEAR_NAMES = {1: "forward", -1: "reverse", 0: "standstill"}
#: The CSV columns of :meth:`Trajectory.columns`, in order.
COLUMNS = ("t", "s", "x", "y", "heading_deg", "steer_deg", "speed", "steer_rate_deg_s", "gear", "leg")
#: Default sample spacing along the path, m.
DEFAULT_STEP = 0.05
#: Default largest steering change between two samples, radians (0.25°).
DEFAULT_MAX_STEER_STEP = math.radians(0.25)
#: Default largest time between two samples while driving, s (refines slow starts from rest).
DEFAULT_MAX_TIME_STEP = 0.05

#: Steering angles closer than this are the same (rad): no standstill phase is needed.
_STEER_TOL = 1e-9
#: Relative tolerance for "the speed was lowered by the steering-rate ceiling".
_SLOW_TOL = 1e-9
#: The slowest a steering-rate ceiling may bring the vehicle to, m/s: a path whose steering changes
#: without bound in space (a transfer of a few millimetres) is crept along rather than never finished.
_CREEP = 1e-6
#: At most this many samples per leg, however slow or long: the sampling refinements share it out.
_MAX_SAMPLES = 200_000
#: Refinement passes for max_time_step at most (each divides a step next to rest by about √pieces).
_REFINE_PASSES = 12
#: At least this many samples per leg, however short: the steering of a short transfer still peaks inside it.
_MIN_SAMPLES = 33


@record(slots=True)
class SteerJump:
    """An instantaneous steering change while moving (not drivable), at the start or end of a route.

    Attributes
    ----------
    t, s : float
        Time (s) and distance travelled (m) where it happens.
    steer_from, steer_to : float
        Steering before and after, radians.
    """

    t: float
    s: float
    steer_from: float
    steer_to: float

    @property
    def size_deg(self) -> float:
        """|φ_to − φ_from|, degrees."""
        return abs(math.degrees(self.steer_to - self.steer_from))


@record
class Trajectory:
    """A route with time: samples of the state and the inputs (arrays of shape (n,)).

    Attributes
    ----------
    t : ndarray
        Time from the start, s (non-decreasing; repeated at phase boundaries).
    s : ndarray
        Distance travelled by the rear-axle midpoint, m (non-decreasing).
    x, y : ndarray
        Rear-axle midpoint, m.
    heading : ndarray
        Direction the front points, radians, continuous.
    steer : ndarray
        Steering angle φ, radians, positive to the vehicle's left.
    speed : ndarray
        u1, signed speed, m/s (negative in reverse).
    steer_rate : ndarray
        u2 = dφ/dt, rad/s (±inf for an instantaneous change).
    curvature : ndarray
        Path curvature κ with respect to the direction of travel, 1/m.
    gear : ndarray of int
        +1 forward, −1 reverse, 0 a standstill phase (see :data:`GEAR_NAMES`).
    leg : ndarray of int
        Index in ``route.legs`` of the leg each row belongs to (a standstill
        phase: of the leg driven next, or of the last leg at the end).
    wheelbase : float
        L, m.
    speed_limit : float
        Cruise speed limit, m/s.
    accel_limit : float or None
        Acceleration limit, m/s² (None: instantaneous speed changes).
    steer_rate_limit : float or None
        Steering-rate limit, rad/s (None: unlimited).
    slowed_for_steer_rate : bool
        True when the steering-rate ceiling lowered the speed somewhere.
    time_added_for_steer_rate : float
        How much longer the trajectory takes because of that, s.
    standstill_time : float
        Total time of the standstill phases (turning the wheels at rest), s.
    standstill_phases : int
        Number of standstill phases (including instantaneous ones).
    gear_changes : int
        Number of changes between forward and reverse.
    steer_jumps : tuple of SteerJump
        Instantaneous steering changes while moving (not drivable).
    warnings : tuple of str
        Limits that could not be kept (a start or end speed too high for them).
    """

    t: FloatArray
    s: FloatArray
    x: FloatArray
    y: FloatArray
    heading: FloatArray
    steer: FloatArray
    speed: FloatArray
    steer_rate: FloatArray
    curvature: FloatArray
    gear: NDArray[np.int_]
    leg: NDArray[np.int_]
    wheelbase: float
    speed_limit: float
    accel_limit: float | None
    steer_rate_limit: float | None
    slowed_for_steer_rate: bool
    time_added_for_steer_rate: float
    standstill_time: float
    standstill_phases: int
    gear_changes: int
    steer_jumps: tuple[SteerJump, ...] = field(default=())
    warnings: tuple[str, ...] = field(default=())
    #: The label of each leg of the route (``Leg.label``, e.g. ``move 2 forward arc``), for the ``leg`` column.
    leg_labels: tuple[str, ...] = field(default=())

    def __repr__(self) -> str:
        if not self.t.size:
            return "Trajectory(empty)"
        peak = float(np.max(np.abs(self.speed))) if self.speed.size else 0.0
        return (f"Trajectory({self.t.size} rows, {self.duration:.2f} s, {float(self.s[-1]):.2f} m driven, "
                f"peak speed {peak:.2f} m/s, {self.standstill_phases} standstill phases, "
                f"{self.gear_changes} gear changes)")

    @property
    def duration(self) -> float:
        """Total time, s."""
        return float(self.t[-1]) if self.t.size else 0.0

    @property
    def lateral_accel(self) -> FloatArray:
        """v²·κ at each row, m/s² (signed: positive to the left of the direction of travel)."""
        return self.speed**2 * self.curvature

    def columns(self) -> dict[str, np.ndarray]:
        """The CSV columns, in the order of :data:`COLUMNS` (degrees, m/s, deg/s; gear by name)."""
        names = np.array([GEAR_NAMES[g] for g in (-1, 0, 1)])
        return {
            "t": self.t,
            "s": self.s,
            "x": self.x,
            "y": self.y,
            "heading_deg": np.degrees(self.heading),
            "steer_deg": np.degrees(self.steer),
            "speed": self.speed,
            "steer_rate_deg_s": np.degrees(self.steer_rate),
            "gear": names[self.gear + 1],
            # the leg each row belongs to: its label where the route's legs have one, else its number from 1
            "leg": (np.array([label or str(i + 1) for i, label in enumerate(self.leg_labels)], dtype=object)[self.leg]
                    if self.leg_labels else self.leg + 1),
        }

    def summary(self) -> dict[str, object]:
        """Figures of the trajectory for a command's JSON object (SI units, degrees).

        Keys: ``duration`` (s), ``driven_distance`` (m), ``peak_speed`` (m/s,
        unsigned), ``peak_accel`` (m/s², |dv/dt| while driving),
        ``peak_steer_rate_deg_s`` (largest finite |u2|; instantaneous changes
        are excluded), ``peak_lateral_accel`` (m/s², max v²·|κ|),
        ``standstill_time`` (s), ``standstill_phases``, ``gear_changes``,
        ``slowed_for_steer_rate``, ``time_added_for_steer_rate`` (s),
        ``steer_jump_in_motion_deg`` (largest instantaneous change while moving,
        0 when none), ``speed_limit``, ``accel_limit``, ``steer_rate_limit_deg_s``
        (null: no limit), ``motion_warnings`` (list of text).
        """
        rate = np.abs(self.steer_rate)
        finite = rate[np.isfinite(rate)]
        moving = self.gear != 0
        dt = np.diff(self.t)
        dv = np.abs(np.diff(np.abs(self.speed)))
        both_moving = moving[1:] & moving[:-1] & (dt > 0)
        peak_accel = float(np.max(dv[both_moving] / dt[both_moving])) if np.any(both_moving) else 0.0
        return {
            "duration": self.duration,
            "driven_distance": float(self.s[-1]) if self.s.size else 0.0,
            "peak_speed": float(np.max(np.abs(self.speed))) if self.speed.size else 0.0,
            "peak_accel": peak_accel,
            "peak_steer_rate_deg_s": math.degrees(float(finite.max())) if finite.size else 0.0,
            "peak_lateral_accel": float(np.max(np.abs(self.lateral_accel))) if self.speed.size else 0.0,
            "standstill_time": self.standstill_time,
            "standstill_phases": self.standstill_phases,
            "gear_changes": self.gear_changes,
            "slowed_for_steer_rate": self.slowed_for_steer_rate,
            "time_added_for_steer_rate": self.time_added_for_steer_rate,
            "steer_jump_in_motion_deg": max((j.size_deg for j in self.steer_jumps), default=0.0),
            "speed_limit": self.speed_limit,
            "accel_limit": self.accel_limit,
            "steer_rate_limit_deg_s": (
                None if self.steer_rate_limit is None else round(math.degrees(self.steer_rate_limit), 10)
            ),
            "motion_warnings": list(self.warnings),
        }


def empty_summary(
    *, speed: float, accel: float | None, steer_rate: float | None, standstill_time: float = 0.0
) -> dict[str, object]:
    """The :meth:`Trajectory.summary` of a plan that drives nowhere (same keys, zeros)."""
    return {
        "duration": standstill_time,
        "driven_distance": 0.0,
        "peak_speed": 0.0,
        "peak_accel": 0.0,
        "peak_steer_rate_deg_s": 0.0 if steer_rate is None or standstill_time == 0 else math.degrees(steer_rate),
        "peak_lateral_accel": 0.0,
        "standstill_time": standstill_time,
        "standstill_phases": 1 if standstill_time > 0 else 0,
        "gear_changes": 0,
        "slowed_for_steer_rate": False,
        "time_added_for_steer_rate": 0.0,
        "steer_jump_in_motion_deg": 0.0,
        "speed_limit": speed,
        "accel_limit": accel,
        "steer_rate_limit_deg_s": None if steer_rate is None else round(math.degrees(steer_rate), 10),
        "motion_warnings": [],
    }


def unavailable_summary(*, speed: float, accel: float | None, steer_rate: float | None) -> dict[str, object]:
    """The :meth:`Trajectory.summary` keys for a path that cannot be driven: the limits, and nulls."""
    summary: dict[str, object] = {key: None for key in empty_summary(speed=speed, accel=accel, steer_rate=steer_rate)}
    summary.update(
        speed_limit=speed,
        accel_limit=accel,
        steer_rate_limit_deg_s=None if steer_rate is None else round(math.degrees(steer_rate), 10),
        motion_warnings=["not driven: the path needs more steering than the vehicle has"],
    )
    return summary


# --------------------------------------------------------------------------- checks


def _positive(value: float, name: str, unit: str) -> float:
    """A positive finite number (of ``unit``), through :func:`ffplan.validation.number`."""
    from ffplan.validation import number, quote

    number_ = number(value, name, f"a number of {unit}")
    if not math.isfinite(number_) or number_ <= 0.0:
        raise FieldError(name, f"must be a positive finite number of {unit}, got {quote(value)}")
    return number_


def _limit(value: float | None, name: str, unit: str) -> float | None:
    """A positive limit within its documented range (:mod:`ffplan.validation`); None or +inf mean no limit.

    ``accel`` is checked against ``ACCEL`` (m/s²), ``steer_rate`` (rad/s) against ``STEER_RATE_DEG_S``.
    """
    if value is None:
        return None
    from ffplan.validation import ACCEL, STEER_RATE_DEG_S, number

    number_ = number(value, name, f"a number of {unit}")
    if number_ == math.inf:
        return None
    if name == "steer_rate":
        STEER_RATE_DEG_S.check(math.degrees(_positive(number_, name, unit)), name)
        return number_
    if name == "accel":
        return ACCEL.check(number_, name)
    return _positive(number_, name, unit)


# --------------------------------------------------------------------------- sampling


@dataclass(eq=False, repr=False)  # private: only __init__ generated (each generated method costs start-up)
class _Window:
    """The part x_start ≤ x ≤ x_end of a shape; derivatives at an end that is a steering step are taken
    just inside it (1e-12 of the span), so each piece has its own steering there."""

    shape: object
    x_start: float
    x_end: float
    inner_start: bool
    inner_end: bool

    def _x(self, x):
        nudge = 1e-12 * max(abs(self.x_end - self.x_start), 1e-300)
        lo = self.x_start + nudge if self.inner_start else -np.inf
        hi = self.x_end - nudge if self.inner_end else np.inf
        return np.clip(np.asarray(x, dtype=float), lo, hi)

    def y(self, x):
        return self.shape.y(x)

    def dy(self, x):
        return self.shape.dy(self._x(x))

    def d2y(self, x):
        return self.shape.d2y(self._x(x))

    def d3y(self, x):
        return self.shape.d3y(self._x(x))


def _standstill_pieces(leg: Leg) -> list[Leg]:
    """``leg``, cut where its shape changes the steering at standstill (``standstill_x``: two arcs' middle)."""
    cuts = [x for x in getattr(leg.shape, "standstill_x", ()) if leg.shape.x_start < x < leg.shape.x_end]
    if not cuts:
        return [leg]
    bounds = [leg.shape.x_start, *cuts, leg.shape.x_end]
    return [Leg(_Window(leg.shape, a, b, k > 0, k < len(bounds) - 2), leg.origin, leg.angle, leg.reverse, leg.label)
            for k, (a, b) in enumerate(zip(bounds[:-1], bounds[1:]))]


def _subdivide(leg: Leg, wheelbase: float, part: LegSamples, pieces: NDArray[np.int_]) -> LegSamples:
    """Resample ``part`` with interval i of its frame-x grid cut into ``pieces[i]`` equal pieces.

    The pieces are scaled down where they would exceed :data:`_MAX_SAMPLES` in all.
    """
    if np.all(pieces <= 1):
        return part
    xf = part.x_frame
    pieces = np.maximum(pieces, 1)
    if pieces.sum() > _MAX_SAMPLES:
        pieces = np.maximum(np.floor(pieces * (_MAX_SAMPLES / pieces.sum())), 1).astype(int)
    interval = np.repeat(np.arange(pieces.size), pieces)
    first = np.repeat(np.cumsum(pieces) - pieces, pieces)
    fraction = (np.arange(interval.size) - first) / pieces[interval]
    fine = np.append(xf[interval] + np.diff(xf)[interval] * fraction, xf[-1])
    return leg.sample(wheelbase, x_frame=fine)


def _sample_leg(leg: Leg, wheelbase: float, step: float, max_steer_step: float) -> LegSamples:
    """Samples every ``step`` m of frame x, subdivided where the steering changes by more than ``max_steer_step``."""
    span = leg.shape.x_end - leg.shape.x_start
    count = int(min(_MAX_SAMPLES // 10, max(_MIN_SAMPLES, math.ceil(span / step) + 1)))
    coarse = leg.sample(wheelbase, count=count)
    # samples every ``step`` of frame x, and of path too (a steep transfer covers more path than x)
    pieces = np.maximum(np.ceil(np.abs(np.diff(coarse.steer)) / max_steer_step),
                        np.ceil(np.diff(coarse.s) / step)).astype(int)
    return _subdivide(leg, wheelbase, coarse, pieces)


# --------------------------------------------------------------------------- speed profile


@dataclass(eq=False, repr=False)  # private: only __init__ generated
class _Segment:
    """Samples of legs driven without stopping, concatenated (joins repeated)."""

    parts: list[int]  # indices of the legs' samples in this segment
    sizes: list[int]  # their sample counts
    s: FloatArray  # distance from the segment's start
    x: FloatArray
    y: FloatArray
    heading: FloatArray
    steer: FloatArray
    dsteer_ds: FloatArray
    curvature: FloatArray
    direction: int


def _segments(parts: list[LegSamples]) -> list[_Segment]:
    groups: list[list[int]] = []
    for index, part in enumerate(parts):
        if groups:
            last = parts[groups[-1][-1]]
            same_gear = last.direction == part.direction
            continuous = abs(float(last.steer[-1]) - float(part.steer[0])) <= _STEER_TOL
            if same_gear and continuous:
                groups[-1].append(index)
                continue
        groups.append([index])
    segments = []
    for group in groups:
        members = [parts[i] for i in group]
        offsets = np.cumsum([0.0] + [p.s[-1] for p in members[:-1]])

        def cat(name: str) -> FloatArray:
            return np.concatenate([getattr(p, name) for p in members])

        segments.append(
            _Segment(
                parts=group,
                sizes=[p.s.size for p in members],
                s=np.concatenate([p.s + o for p, o in zip(members, offsets)]),
                x=cat("x"),
                y=cat("y"),
                heading=cat("heading"),
                steer=cat("steer"),
                dsteer_ds=cat("dsteer_ds"),
                curvature=cat("curvature"),
                direction=members[0].direction,
            )
        )
    return segments


def _profile(s: FloatArray, ceiling: FloatArray, accel: float | None, v_begin: float, v_end: float) -> FloatArray:
    """The largest speed profile under ``ceiling`` with |dv/dt| ≤ accel, from ``v_begin`` to ``v_end``.

    With an acceleration limit, v_i² = min_j (c_j² + 2a·|s_i − s_j|) over the
    ceilings c_j (the end speeds being the ceilings of the end samples): the
    forward and backward passes as two running minima. The end speeds stay
    fixed even where the limits cannot keep them (the caller warns). Without
    one, the speed follows the ceilings; an end at rest is then left to the
    standstill row beside it (the speed jumps there).
    """
    cap = np.array(ceiling, dtype=float)
    if accel is None:
        if v_begin > 0.0:
            cap[0] = v_begin
        if v_end > 0.0:
            cap[-1] = v_end
        return cap
    w = cap * cap
    w[0] = v_begin * v_begin
    w[-1] = v_end * v_end
    two_a_s = 2.0 * accel * s
    forward = np.minimum.accumulate(w - two_a_s) + two_a_s
    backward = np.minimum.accumulate((w + two_a_s)[::-1])[::-1] - two_a_s
    v2 = np.minimum(forward, backward)
    v2[0] = v_begin * v_begin
    v2[-1] = v_end * v_end
    return np.sqrt(np.maximum(v2, 0.0))


def _times(s: FloatArray, v: FloatArray) -> FloatArray:
    """Time at each sample from t = 0, the acceleration constant between samples: Δt = 2Δs/(v_i + v_{i+1})."""
    ds = np.diff(s)
    mean = v[:-1] + v[1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        dt = np.where(ds > 0.0, 2.0 * ds / mean, 0.0)
    if not np.all(np.isfinite(dt)):
        raise ValueError("the speed profile stops inside a segment (a zero speed ceiling)")
    return np.concatenate([[0.0], np.cumsum(dt)])


@dataclass(eq=False, repr=False)  # private: only __init__ generated
class _Drive:
    """The speed profile of one segment.

    ``slowed`` and ``time_added`` compare it with the profile free of the steering-rate limit, computed
    only when asked (the refinement passes of :func:`_sampled_drives` need ``t`` alone).
    """

    v: FloatArray
    t: FloatArray
    rate_cap: FloatArray
    free: tuple[FloatArray, float, float | None, float, float]  # s, speed, accel, v_begin, v_end

    @functools.cached_property
    def _v_free(self) -> FloatArray:
        s, speed, accel, v_begin, v_end = self.free
        return _profile(s, np.full(s.size, speed), accel, v_begin, v_end)

    @functools.cached_property
    def slowed(self) -> bool:
        return bool(np.any(self.v < self._v_free * (1.0 - _SLOW_TOL) - 1e-12))

    @functools.cached_property
    def time_added(self) -> float:
        return float(self.t[-1] - _times(self.free[0], self._v_free)[-1])


def _drive(seg: _Segment, speed: float, accel: float | None, steer_rate: float | None,
           v_begin: float, v_end: float) -> _Drive:
    cruise = np.full(seg.s.size, speed)
    if steer_rate is None:
        rate_cap = np.full(seg.s.size, np.inf)
    else:
        with np.errstate(divide="ignore", invalid="ignore"):
            rate_cap = steer_rate / np.abs(seg.dsteer_ds)
        rate_cap = np.where(np.isnan(rate_cap), _CREEP, np.maximum(rate_cap, _CREEP))
    v = _profile(seg.s, np.minimum(cruise, rate_cap), accel, v_begin, v_end)
    return _Drive(v, _times(seg.s, v), rate_cap, (seg.s, speed, accel, v_begin, v_end))


# --------------------------------------------------------------------------- planning


def _end_speeds(index: int, count: int, start_speed: float, end_speed: float) -> tuple[float, float]:
    """Speeds at the ends of segment ``index`` of ``count``: the route's at its ends, rest between segments."""
    return (start_speed if index == 0 else 0.0), (end_speed if index == count - 1 else 0.0)


def _sampled_drives(legs: list[Leg], wheelbase: float, *, speed: float, accel: float | None,
                    steer_rate: float | None, start_speed: float, end_speed: float, step: float,
                    max_steer_step: float, max_time_step: float) -> tuple[list[_Segment], list[_Drive]]:
    """The samples of the driven ``legs``, grouped in segments, each with its speed profile.

    Samples every ``step`` (finer where the steering changes by more than ``max_steer_step``), then refined
    until no step between two samples takes longer than ``max_time_step``.
    """
    parts = [_sample_leg(leg, wheelbase, step, max_steer_step) for leg in legs]

    def plan(parts: list[LegSamples]) -> tuple[list[_Segment], list[_Drive]]:
        segments = _segments(parts)
        drives = [_drive(seg, speed, accel, steer_rate, *_end_speeds(i, len(segments), start_speed, end_speed))
                  for i, seg in enumerate(segments)]
        return segments, drives

    segments, drives = plan(parts)
    # further passes: finer samples where a step took longer than max_time_step. Cutting a step into p
    # pieces divides its time by p at speed, but only by about √p next to rest (there Δt = √(2Δs/a)), so
    # the first and last steps of a segment that starts or ends at rest need a few passes.
    for _ in range(_REFINE_PASSES):
        refined = False
        for seg, drive in zip(segments, drives):
            dt = np.diff(drive.t)
            start = 0
            for index, size in zip(seg.parts, seg.sizes):
                over = dt[start : start + size - 1] / max_time_step
                if np.any(over > 1.0 + 1e-9) and parts[index].s.size < _MAX_SAMPLES:
                    pieces = np.where(over > 1.0 + 1e-9, np.ceil(over * (1.0 + 1e-9)), 1.0).astype(int)
                    parts[index] = _subdivide(legs[index], wheelbase, parts[index], pieces)
                    refined = True
                start += size
        if not refined:
            break
        segments, drives = plan(parts)
    return segments, drives


def plan_trajectory(
    route: Route,
    vehicle: Vehicle,
    *,
    speed: float,
    accel: float | None = None,
    steer_rate: float | None = None,
    start_speed: float = 0.0,
    end_speed: float = 0.0,
    start_steer: float = 0.0,
    end_steer: float = 0.0,
    step: float = DEFAULT_STEP,
    max_steer_step: float = DEFAULT_MAX_STEER_STEP,
    max_time_step: float = DEFAULT_MAX_TIME_STEP,
) -> Trajectory:
    """Time along ``route``: speed profile, standstill phases and control inputs (eq. 7).

    Parameters
    ----------
    route : Route
        The legs to drive.
    vehicle : Vehicle
        Supplies the wheelbase L.
    speed : float
        Speed limit (cruise speed), m/s, > 0.
    accel : float or None
        Acceleration (and braking) limit, m/s²; None or inf: instantaneous changes.
    steer_rate : float or None
        Steering-rate limit |dφ/dt|, rad/s; None or inf: unlimited (standstill
        steering changes then take no time).
    start_speed, end_speed : float
        Speed at the start and end of the route, m/s, in [0, speed]; 0 starts
        (ends) at rest, with a standstill phase to set the steering.
    start_steer, end_steer : float
        Steering before the start and after the end, radians (default 0: the
        wheels straight), reached in the standstill phases at rest.
    step : float
        Sample spacing along each leg's own x axis, m.
    max_steer_step : float
        Largest steering change between consecutive samples, radians.
    max_time_step : float
        Largest time between consecutive samples while driving, s. The spacing
        is refined below ``step`` where either bound would be exceeded, so that
        the rows, read as inputs interpolated linearly in time, reproduce the
        path (slow starts from rest, quick steering).

    Returns
    -------
    Trajectory

    Raises
    ------
    FieldError
        For a limit that is not a positive number, or a start/end speed
        outside [0, speed].
    """
    speed = _positive(speed, "speed", "m/s")
    accel = _limit(accel, "accel", "m/s²")
    steer_rate = _limit(steer_rate, "steer_rate", "rad/s")
    step = _positive(step, "step", "m")
    max_steer_step = _positive(max_steer_step, "max_steer_step", "radians")
    max_time_step = _positive(max_time_step, "max_time_step", "s")
    for name, value in (("start_speed", start_speed), ("end_speed", end_speed)):
        if not math.isfinite(value) or not 0.0 <= value <= speed * (1 + 1e-12):
            raise FieldError(name, f"must be between 0 and the speed limit {speed:g} m/s, got {value!r}")
    start_speed = min(float(start_speed), speed)
    end_speed = min(float(end_speed), speed)
    wheelbase = vehicle.wheelbase

    # legs whose shape steers in steps inside (two arcs) are driven piece by piece, stopping between pieces
    pieces = [(i, piece) for i, leg in enumerate(route.legs) if leg.shape.x_end - leg.shape.x_start > 0.0
              for piece in _standstill_pieces(leg)]
    driven = [i for i, _ in pieces]
    legs = [piece for _, piece in pieces]
    segments, drives = _sampled_drives(legs, wheelbase, speed=speed, accel=accel, steer_rate=steer_rate,
                                       start_speed=start_speed, end_speed=end_speed, step=step,
                                       max_steer_step=max_steer_step, max_time_step=max_time_step)

    timeline = _Timeline(steer_rate)
    if not segments:
        pose = route.start_pose
        timeline.last = (pose.x, pose.y, pose.heading, start_steer, 0.0)
    for index, (seg, drive) in enumerate(zip(segments, drives)):
        v_begin, v_end = _end_speeds(index, len(segments), start_speed, end_speed)
        timeline.drive(seg, drive, [driven[i] for i in seg.parts], first=index == 0, v_begin=v_begin, v_end=v_end,
                       start_steer=start_steer, end_steer=end_steer, accel=accel)
    if end_speed == 0.0 or not segments:
        timeline.standstill(timeline.last, end_steer, driven[-1] if driven else len(route.legs) - 1)
    return timeline.trajectory(route, segments, drives, wheelbase=wheelbase, speed=speed, accel=accel)


class _Timeline:
    """The rows of a trajectory as they are laid end to end: standstill phases and driven segments (eq. 7).

    ``last`` is (x, y, heading, steer, curvature) at the end of the previous phase; ``clock`` and
    ``distance`` run on from phase to phase.
    """

    def __init__(self, steer_rate: float | None) -> None:
        self.steer_rate = steer_rate
        self.rows: list[dict[str, FloatArray]] = []
        self.warnings: list[str] = []
        self.jumps: list[SteerJump] = []
        self.clock = 0.0
        self.distance = 0.0
        self.standstill_time = 0.0
        self.standstill_phases = 0
        self.last: tuple[float, float, float, float, float] | None = None

    def standstill(self, state: tuple[float, float, float, float, float] | None, steer_to: float, leg: int) -> None:
        """Set the steering to ``steer_to`` at rest (eq. 8), at the steering-rate limit."""
        assert state is not None
        phase, duration = _standstill_rows(state, steer_to, leg, self.clock, self.distance, self.steer_rate)
        self.rows.append(phase)
        self.clock += duration
        self.standstill_time += duration
        self.standstill_phases += 1

    def drive(self, seg: "_Segment", drive: "_Drive", legs: list[int], *, first: bool, v_begin: float,
              v_end: float, start_steer: float, end_steer: float, accel: float | None) -> None:
        """One driven segment (one gear), with the standstill before it and any steering jump at its ends."""
        first_leg, final_leg = legs[0], legs[-1]
        # standstill before driving: at the start at rest, or between segments
        if first and v_begin == 0.0:
            self.standstill((float(seg.x[0]), float(seg.y[0]), float(seg.heading[0]), start_steer,
                             float(seg.curvature[0])), float(seg.steer[0]), first_leg)
        elif not first:
            self.standstill(self.last, float(seg.steer[0]), first_leg)
        self.warnings.extend(_warnings(seg, drive, accel, self.steer_rate, v_begin, v_end))
        # an instantaneous steering change at an end driven in motion
        if v_begin > 0.0 and abs(float(seg.steer[0]) - start_steer) > _STEER_TOL:
            self.jumps.append(SteerJump(self.clock, self.distance, start_steer, float(seg.steer[0])))
            self.rows.append(_row(self.clock, self.distance, seg, 0, start_steer, v_begin,
                                  float(seg.steer[0]) - start_steer, first_leg))
        self.rows.append(
            {
                "t": self.clock + drive.t,
                "s": self.distance + seg.s,
                "x": seg.x,
                "y": seg.y,
                "heading": seg.heading,
                "steer": seg.steer,
                "speed": seg.direction * drive.v + 0.0,  # + 0.0: no negative zeros
                "steer_rate": seg.dsteer_ds * drive.v,
                "curvature": seg.curvature,
                "gear": np.full(seg.s.size, seg.direction, dtype=int),
                "leg": np.repeat(legs, seg.sizes),
            }
        )
        self.clock += float(drive.t[-1])
        self.distance += float(seg.s[-1])
        if v_end > 0.0 and abs(float(seg.steer[-1]) - end_steer) > _STEER_TOL:
            self.jumps.append(SteerJump(self.clock, self.distance, float(seg.steer[-1]), end_steer))
            self.rows.append(_row(self.clock, self.distance, seg, -1, end_steer, v_end,
                                  end_steer - float(seg.steer[-1]), final_leg))
        self.last = (float(seg.x[-1]), float(seg.y[-1]), float(seg.heading[-1]), float(seg.steer[-1]),
                     float(seg.curvature[-1]))

    def trajectory(self, route: Route, segments: list["_Segment"], drives: list["_Drive"], *, wheelbase: float,
                   speed: float, accel: float | None) -> Trajectory:
        """The rows joined into a :class:`Trajectory` (heading unwrapped, continuous)."""
        cat = {key: np.concatenate([r[key] for r in self.rows]) for key in self.rows[0]}
        heading = np.unwrap(cat["heading"])
        heading = heading - (heading[0] - float(wrap_angle(heading[0])))
        directions = [seg.direction for seg in segments]
        return Trajectory(
            t=cat["t"],
            s=cat["s"],
            x=cat["x"],
            y=cat["y"],
            heading=heading,
            steer=cat["steer"],
            speed=cat["speed"],
            steer_rate=cat["steer_rate"],
            curvature=cat["curvature"],
            gear=cat["gear"].astype(int),
            leg=cat["leg"].astype(int),
            wheelbase=wheelbase,
            speed_limit=speed,
            accel_limit=accel,
            steer_rate_limit=self.steer_rate,
            slowed_for_steer_rate=any(d.slowed for d in drives),
            time_added_for_steer_rate=max(sum(d.time_added for d in drives), 0.0),
            standstill_time=self.standstill_time,
            standstill_phases=self.standstill_phases,
            gear_changes=sum(1 for a, b in zip(directions, directions[1:]) if a != b),
            steer_jumps=tuple(self.jumps),
            warnings=tuple(self.warnings),
            leg_labels=tuple(str(getattr(leg, "label", "") or "") for leg in route.legs),
        )


def _standstill_rows(state: tuple[float, float, float, float, float], steer_to: float, leg: int, clock: float,
                     distance: float, steer_rate: float | None) -> tuple[dict[str, FloatArray], float]:
    """The rows of a standstill phase from ``state`` = (x, y, heading, steer, curvature) to ``steer_to``, and its
    duration, s: one row if the steering is already there, else two (before and after, at the steering rate)."""
    x, y, heading, steer_from, kappa = state
    change = steer_to - steer_from
    if abs(change) <= _STEER_TOL:
        duration, rate = 0.0, 0.0
        steers = np.array([steer_from])
    else:
        duration = 0.0 if steer_rate is None else abs(change) / steer_rate
        rate = math.copysign(math.inf if steer_rate is None else steer_rate, change)
        steers = np.array([steer_from, steer_to])
    n = steers.size
    return {
        "t": clock + np.array([0.0, duration][:n]),
        "s": np.full(n, distance),
        "x": np.full(n, x),
        "y": np.full(n, y),
        "heading": np.full(n, heading),
        "steer": steers,
        "speed": np.zeros(n),
        "steer_rate": np.full(n, rate),
        "curvature": np.full(n, kappa),
        "gear": np.zeros(n, dtype=int),
        "leg": np.full(n, leg),
    }, duration


def _warnings(seg: _Segment, drive: _Drive, accel: float | None, steer_rate: float | None,
              v_begin: float, v_end: float) -> list[str]:
    """The limits a segment with fixed end speeds in motion could not keep."""
    found = []
    for where, v_fixed, cap in (("start", v_begin, drive.rate_cap[0]), ("end", v_end, drive.rate_cap[-1])):
        if v_fixed > 0.0 and steer_rate is not None and cap < v_fixed * (1.0 - 1e-9):
            found.append(
                f"the {where} speed {v_fixed:.2f} m/s exceeds the {cap:.2f} m/s at which the steering-rate "
                f"limit {math.degrees(steer_rate):g}°/s is kept at the {where} of the path"
            )
    if accel is not None and seg.s.size > 1:
        ds = np.diff(seg.s)
        dv2 = np.diff(drive.v**2)
        if np.any(np.abs(dv2[ds > 0]) > 2.0 * accel * ds[ds > 0] * (1.0 + 1e-6) + 1e-12):
            found.append(
                f"the acceleration limit {accel:g} m/s² cannot be kept between the start and end speeds "
                f"{v_begin:.2f} and {v_end:.2f} m/s over {seg.s[-1]:.2f} m"
            )
    return found


def _row(t: float, s: float, seg: _Segment, i: int, steer: float, v: float, change: float,
         leg: int) -> dict[str, FloatArray]:
    """One row at sample ``i`` of ``seg`` with another steering: the far side of an instantaneous change."""
    return {
        "t": np.array([t]),
        "s": np.array([s]),
        "x": np.array([seg.x[i]]),
        "y": np.array([seg.y[i]]),
        "heading": np.array([seg.heading[i]]),
        "steer": np.array([steer]),
        "speed": np.array([seg.direction * v]),
        "steer_rate": np.array([math.copysign(math.inf, change)]),
        "curvature": np.array([seg.curvature[i]]),
        "gear": np.array([seg.direction]),
        "leg": np.array([leg]),
    }

"""From one configuration to another: fitting y = f(x) between any two (paper §2, §3.1-3.2).

A configuration is (x, y, θ, φ): the rear-axle midpoint, the heading θ of the
front and, optionally, the steering φ. Eq. 6 turns it into conditions on y,
y' and y'' of a path y = f(x):

    y' = tan θ,   y'' = tan φ / (L·cos³θ)                        (eq. 6)

* with both steering angles given, the quintic of eq. 9-10 (C = T⁻¹A) meets
  all six conditions, and the steering is continuous at both ends;
* without them, the cubic of eq. 11 meets y and y' (eq. 8), and the steering
  is set at standstill at both ends.

The fit is made in the *chord frame*: origin at the start, x axis along the
chord from start to goal. Both ends then lie on its x axis (x_i = 0,
x_f = D, the chord length), which removes the singularity of T at x_i = x_f
(§3.1) whatever the headings. The vehicle always travels towards +x of that
frame, so a path exists only if both travel directions (the heading, or the
heading + 180° driving in reverse) are less than 90° from the chord: y = f(x)
cannot turn back on itself. When the two positions coincide, a transitional
configuration is inserted and two legs are planned (§3.1): out along the
bisector of the two headings and back, with a change of gear between.

Inside the fit the abscissa is normalised, u = x/D, so that T (eq. 10) is the
matrix for x_i = 0, x_f = 1 and is well conditioned at any scale.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.polynomial import polynomial as P
from numpy.typing import ArrayLike, NDArray

from ffplan import defaults
from ffplan.errors import FieldError
from ffplan.footprint import minimize_along
from ffplan.records import record
from ffplan.results import PlotMixin, verdict
from ffplan.route import Leg, Pose, Route, wrap_angle
from ffplan.trajectory import DEFAULT_STEP, Trajectory, empty_summary, plan_trajectory, unavailable_summary
from ffplan.vehicle import Vehicle

__all__ = [
    "Configuration",
    "PolynomialPath",
    "quintic_through",
    "cubic_through",
    "ConnectLeg",
    "ConnectPlan",
    "plan_connect",
]

FloatArray = NDArray[np.float64]

#: Positions closer than this are the same point, m.
COINCIDENT = 1e-6
#: The longest excursion to a transitional configuration tried, in vehicle lengths.
_LONGEST_EXCURSION = 100.0
#: A travel direction at least this close to 90° from the chord cannot be fitted, radians.
_RIGHT_ANGLE_TOL = 1e-9


@record(slots=True)
class Configuration:
    """A configuration (x, y, θ[, φ]): metres, and radians inside.

    Attributes
    ----------
    x, y : float
        Rear-axle midpoint, m.
    heading : float
        θ, direction the front points, radians.
    steer : float or None
        φ, radians, positive to the left; None when not given (set at standstill).
    """

    x: float
    y: float
    heading: float
    steer: float | None = None

    @classmethod
    def parse(cls, text: str, field: str = "configuration") -> "Configuration":
        """Parse ``X,Y,HEADING_DEG[,STEER_DEG]`` (metres and degrees).

        Raises
        ------
        FieldError
            Naming ``field`` and saying what is wrong, for anything else.
        """
        from ffplan.validation import COORDINATE, HEADING_DEG, MAX_DIGITS, STEER_DEG, quote

        text = str(text)
        if len(text) > 4 * (MAX_DIGITS + 1):
            raise FieldError(field, f"expected X,Y,HEADING_DEG[,STEER_DEG], got {quote(text)} "
                                    f"({len(text)} characters)")
        parts = [p.strip() for p in text.split(",")]
        if len(parts) not in (3, 4):
            raise FieldError(field, f"expected X,Y,HEADING_DEG or X,Y,HEADING_DEG,STEER_DEG, got {quote(text)}")
        names = ("X", "Y", "HEADING_DEG", "STEER_DEG")
        ranges = (COORDINATE, COORDINATE, HEADING_DEG, STEER_DEG)
        values = []
        for name, range_, part in zip(names, ranges, parts):
            try:
                number = float(part) if len(part) <= MAX_DIGITS else math.nan
            except ValueError:
                raise FieldError(field, f"{name} must be a number, got {quote(part)} in {quote(text)}") from None
            if not math.isfinite(number):
                raise FieldError(field, f"{name} must be finite, {range_.describe()}, got {quote(part)}")
            if not (range_.low <= abs(number) <= range_.high):
                raise FieldError(field, f"{name} must be {range_.describe()}, got {quote(part)}")
            values.append(number)
        steer = None
        if len(values) == 4:
            steer = math.radians(values[3])
        return cls(values[0], values[1], math.radians(values[2]), steer)

    @property
    def heading_deg(self) -> float:
        return math.degrees(float(wrap_angle(self.heading)))

    @property
    def steer_deg(self) -> float | None:
        return None if self.steer is None else math.degrees(self.steer)

    def as_dict(self) -> dict[str, object]:
        return {"x": self.x, "y": self.y, "heading_deg": self.heading_deg, "steer_deg": self.steer_deg}


@record
class PolynomialPath:
    """y = Σ c_j (x/D)^j over 0 ≤ x ≤ D: a shape for :class:`~ffplan.route.Leg` (eq. 9, 11).

    Attributes
    ----------
    coefficients_u : ndarray, shape (k,)
        Coefficients in u = x/D, lowest power first, m.
    length : float
        D, m.
    """

    coefficients_u: FloatArray
    length: float

    @property
    def x_start(self) -> float:
        return 0.0

    @property
    def x_end(self) -> float:
        return self.length

    @property
    def coefficients(self) -> FloatArray:
        """c_j of y = Σ c_j x^j in metres (the C of eq. 10)."""
        return self.coefficients_u / self.length ** np.arange(self.coefficients_u.size)

    def __post_init__(self) -> None:
        derivatives = [np.asarray(self.coefficients_u, dtype=float)]
        for _ in range(3):
            derivatives.append(P.polyder(derivatives[-1]))
        object.__setattr__(self, "_derivatives", tuple(derivatives))

    def _eval(self, x: ArrayLike, order: int) -> FloatArray:
        u = np.asarray(x, dtype=float) / self.length
        return P.polyval(u, self._derivatives[order]) / self.length**order  # type: ignore[attr-defined]

    def y(self, x: ArrayLike) -> FloatArray:
        return self._eval(x, 0)

    def dy(self, x: ArrayLike) -> FloatArray:
        return self._eval(x, 1)

    def d2y(self, x: ArrayLike) -> FloatArray:
        return self._eval(x, 2)

    def d3y(self, x: ArrayLike) -> FloatArray:
        return self._eval(x, 3)


def quintic_through(length: float, y0: float, y1: float, slope0: float, slope1: float,
                    curv0: float, curv1: float) -> PolynomialPath:
    """The quintic of eq. 9-10 with y, y', y'' given at x = 0 and x = D.

    Solves T C = A (eq. 10) in u = x/D, where T is the matrix of eq. 10 for
    x_i = 0, x_f = 1 and A = [y_i, y_f, D·y'_i, D·y'_f, D²·y''_i, D²·y''_f].
    """
    t = np.array(
        [
            [1, 0, 0, 0, 0, 0],
            [1, 1, 1, 1, 1, 1],
            [0, 1, 0, 0, 0, 0],
            [0, 1, 2, 3, 4, 5],
            [0, 0, 2, 0, 0, 0],
            [0, 0, 2, 6, 12, 20],
        ],
        dtype=float,
    )
    d = float(length)
    a = np.array([y0, y1, d * slope0, d * slope1, d * d * curv0, d * d * curv1])
    return PolynomialPath(np.linalg.solve(t, a), d)


def cubic_through(length: float, y0: float, y1: float, slope0: float, slope1: float) -> PolynomialPath:
    """The cubic of eq. 11 with y, y' given at x = 0 and x = D (eq. 8).

    Eq. 11 with x_i = 0, x_f = 1 in u = x/D (c = 1):
    y = y_i (u−1)²(1+2u) + y_f u²(1−2(u−1)) + y'_i·D·u(u−1)² + y'_f·D·u²(u−1).
    """
    d = float(length)
    um1_sq = P.polymul([-1.0, 1.0], [-1.0, 1.0])  # (u − 1)²
    u_sq = np.array([0.0, 0.0, 1.0])
    terms = [
        y0 * P.polymul(um1_sq, [1.0, 2.0]),
        y1 * P.polymul(u_sq, [3.0, -2.0]),
        slope0 * d * P.polymul([0.0, 1.0], um1_sq),
        slope1 * d * P.polymul(u_sq, [-1.0, 1.0]),
    ]
    coefficients = np.zeros(4)
    for term in terms:
        coefficients[: term.size] += term
    return PolynomialPath(coefficients, d)


@record
class ConnectLeg:
    """One fitted leg: its place in the scene and the steering it needs.

    Attributes
    ----------
    leg : Leg
    curve : str
        "quintic" or "cubic".
    peak_steer : float
        Largest |φ| along it, radians.
    peak_at : tuple of float
        Where, scene (x, y), m.
    start_steer, end_steer : float
        The steering the path needs at its ends, radians.
    """

    leg: Leg
    curve: str
    peak_steer: float
    peak_at: tuple[float, float]
    start_steer: float
    end_steer: float

    def as_dict(self) -> dict[str, object]:
        shape: PolynomialPath = self.leg.shape  # type: ignore[assignment]
        a, b = self.leg.start_pose, self.leg.end_pose
        return {
            "label": self.leg.label,
            "gear": "reverse" if self.leg.reverse else "forward",
            "curve": self.curve,
            "chord_length": shape.length,
            "chord_heading_deg": math.degrees(float(wrap_angle(self.leg.angle))),
            "coefficients": shape.coefficients.tolist(),
            "path_length": self.leg.arc_length(),
            "peak_steer_deg": math.degrees(self.peak_steer),
            "peak_steer_at": {"x": self.peak_at[0], "y": self.peak_at[1]},
            "start_steer_deg": math.degrees(self.start_steer),
            "end_steer_deg": math.degrees(self.end_steer),
            "start": {"x": a.x, "y": a.y, "heading_deg": a.heading_deg},
            "end": {"x": b.x, "y": b.y, "heading_deg": b.heading_deg},
        }


@record
class ConnectPlan(PlotMixin):
    """A path between two configurations (§3.1-3.2), or why there is none.

    Attributes
    ----------
    vehicle : Vehicle
    start, goal : Configuration
    curve : str
        "quintic" or "cubic".
    reverse : bool
    chord_length : float
        Distance between the two positions, m.
    chord_heading : float
        Direction of the chord, start to goal, radians.
    start_angle, goal_angle : float
        The travel directions relative to the chord, radians.
    transitional : Pose or None
        The configuration inserted when the positions coincide.
    legs : tuple of ConnectLeg
        Empty when there is no path (or nothing to drive).
    trajectory : Trajectory or None
        None when nothing is driven, and when the path needs more steering
        than the vehicle has (it cannot be driven at any speed).
    summary : dict
        The trajectory's summary (zeros when nothing is driven, nulls when it
        cannot be driven).
    feasible : bool
    reason : str
    """

    vehicle: Vehicle
    start: Configuration
    goal: Configuration
    curve: str
    reverse: bool
    chord_length: float
    chord_heading: float
    start_angle: float | None
    goal_angle: float | None
    transitional: Pose | None
    legs: tuple[ConnectLeg, ...]
    trajectory: Trajectory | None
    summary: dict[str, object]
    feasible: bool
    reason: str

    @property
    def route(self) -> Route | None:
        return Route([c.leg for c in self.legs]) if self.legs else None

    @property
    def peak_steer(self) -> float | None:
        return max((c.peak_steer for c in self.legs), default=None)

    def __repr__(self) -> str:
        def where(c: Configuration) -> str:
            return f"({c.x:g}, {c.y:g}, {c.heading_deg:g}°)"

        answer = f"{self.curve}, {len(self.legs)} leg{'s' if len(self.legs) != 1 else ''}"
        if self.trajectory is not None:
            answer += f", {self.trajectory.duration:.2f} s"
        return f"ConnectPlan({self.vehicle.name} {where(self.start)} → {where(self.goal)}: {verdict(self, answer)})"

    def as_dict(self) -> dict[str, object]:
        """The ``ffplan connect --json`` object."""
        peak = self.peak_steer
        deg = lambda a: None if a is None else math.degrees(a)  # noqa: E731
        return {
            "manoeuvre": "connect",
            "vehicle": self.vehicle.name,
            "curve": self.curve,
            "reverse": self.reverse,
            "start": self.start.as_dict(),
            "goal": self.goal.as_dict(),
            "chord_length": self.chord_length,
            "chord_heading_deg": math.degrees(self.chord_heading),
            "start_angle_to_chord_deg": deg(self.start_angle),
            "goal_angle_to_chord_deg": deg(self.goal_angle),
            "transitional": (
                None if self.transitional is None
                else {"x": self.transitional.x, "y": self.transitional.y, "heading_deg": self.transitional.heading_deg}
            ),
            "legs": [c.as_dict() for c in self.legs],
            "peak_steer_deg": deg(peak),
            "steer_limit_deg": self.vehicle.max_steer_deg,
            "path_length": sum(c.leg.arc_length() for c in self.legs),
            "feasible": self.feasible,
            "reason": self.reason,
            **self.summary,
        }


def _stationary_point(shape: PolynomialPath, x: float, half_width: float) -> float:
    """The peak of |κ| near ``x``, as the root of d|κ|/dx in [x − h, x + h] (eq. 4 differentiated).

    The value of a smooth maximum is flat to first order, so a search on |κ| itself places it only to
    about the square root of the float precision (1e-8 of the length); the root of its derivative,
    (y'''(1 + y'²) − 3 y' y''²)·sign(y''), is found by bisection to the last bit. Where the
    derivative does not change sign across the bracket (the peak is at an end of the leg, or at a
    kink where κ = 0), ``x`` is kept.
    """
    def slope(at: float) -> float:
        d1, d2, d3 = float(shape.dy(at)), float(shape.d2y(at)), float(shape.d3y(at))
        return math.copysign(1.0, d2) * (d3 * (1.0 + d1 * d1) - 3.0 * d1 * d2 * d2)

    lo, hi = max(x - half_width, 0.0), min(x + half_width, shape.length)
    if not (slope(lo) > 0.0 > slope(hi)):
        return x
    while True:
        mid = 0.5 * (lo + hi)
        if not lo < mid < hi:
            return mid
        if slope(mid) > 0.0:
            lo = mid
        else:
            hi = mid


def _fit(curve: str, vehicle: Vehicle, origin: tuple[float, float], angle: float, length: float,
         start: tuple[float, float | None], end: tuple[float, float | None], reverse: bool, label: str) -> ConnectLeg:
    """Fit one leg in the chord frame (``angle``, ``origin``) between travel directions and steering.

    ``start`` and ``end`` are (travel direction relative to the chord, steering φ or None).
    """
    direction = -1.0 if reverse else 1.0
    wheelbase = vehicle.wheelbase
    (psi0, phi0), (psi1, phi1) = start, end
    slope0, slope1 = math.tan(psi0), math.tan(psi1)
    if curve == "quintic":
        # eq. 6: y'' = κ / cos³ψ, κ = tan φ / L with respect to the direction of travel
        k0 = direction * math.tan(phi0 or 0.0) / wheelbase
        k1 = direction * math.tan(phi1 or 0.0) / wheelbase
        shape = quintic_through(length, 0.0, 0.0, slope0, slope1, k0 / math.cos(psi0) ** 3, k1 / math.cos(psi1) ** 3)
    else:
        shape = cubic_through(length, 0.0, 0.0, slope0, slope1)
    leg = Leg(shape, origin=origin, angle=angle, reverse=reverse, label=label)

    def negative_curvature(xf: np.ndarray) -> np.ndarray:  # −|κ| (eq. 4)
        return -np.abs(shape.d2y(xf)) / (1.0 + shape.dy(xf) ** 2) ** 1.5

    x_peak, value = minimize_along(negative_curvature, 0.0, length, samples=257, iterations=50)
    x_peak = _stationary_point(shape, x_peak, length / 256.0)
    value = min(value, float(negative_curvature(np.array(x_peak))))
    px, py = leg.to_scene(x_peak, shape.y(x_peak))
    ends = leg.sample(wheelbase, x_frame=np.array([0.0, length])).steer
    return ConnectLeg(leg, curve, math.atan(wheelbase * -value), (float(px), float(py)),
                      float(ends[0]) + 0.0, float(ends[1]) + 0.0)


def _travel(heading: float, reverse: bool) -> float:
    return heading + (math.pi if reverse else 0.0)


def plan_connect(
    vehicle: Vehicle,
    *,
    start: Configuration,
    goal: Configuration,
    curve: str | None = None,
    reverse: bool = False,
    speed: float = defaults.SPEED,
    accel: float | None = None,
    steer_rate: float | None = None,
    step: float = DEFAULT_STEP,
) -> ConnectPlan:
    """Plan a path from ``start`` to ``goal`` (§3.1-3.2), driven forwards or (``reverse``) backwards.

    Parameters
    ----------
    vehicle : Vehicle
        Supplies L and the steering limit.
    start, goal : Configuration
        Steering given on both or on neither.
    curve : {"quintic", "cubic"} or None
        None: the quintic when both steering angles are given, else the cubic.
        The quintic without steering angles takes φ = 0 at both ends; the cubic
        with them sets the path's steering from and to them at standstill.
    reverse : bool
        Drive backwards: the headings are those of the front, the direction of
        travel is opposite.
    speed, accel, steer_rate :
        Trajectory limits (m/s, m/s², rad/s), from rest to rest.
    step : float
        Trajectory sample spacing, m.

    Returns
    -------
    ConnectPlan
        Infeasible (no legs) when a heading is 90° or more from the chord, or
        (with legs) when the path needs more steering than the vehicle has.

    Raises
    ------
    FieldError
        For steering given at one end only, or beyond the vehicle's limit.
    """
    if (start.steer is None) != (goal.steer is None):
        given = "start" if start.steer is not None else "goal"
        raise FieldError(
            "steer", f"STEER_DEG is given for the {given} only: give it for both configurations "
            "(quintic, continuous steering) or for neither (cubic, steering set at standstill)"
        )
    for name, config in (("start", start), ("goal", goal)):
        if config.steer is not None and abs(config.steer) > vehicle.max_steer * (1 + 1e-12):
            raise FieldError(
                name, f"STEER_DEG {math.degrees(config.steer):g} exceeds the {vehicle.name}'s steering limit "
                f"{vehicle.max_steer_deg:g}°"
            )
    if curve is None:
        curve = "quintic" if start.steer is not None else "cubic"
    if curve not in ("quintic", "cubic"):
        raise FieldError("curve", f"must be quintic or cubic, got {curve!r}")
    start_steer = start.steer or 0.0
    goal_steer = goal.steer or 0.0
    dx, dy = goal.x - start.x, goal.y - start.y
    chord = math.hypot(dx, dy)

    def finish(legs: list[ConnectLeg], transitional: Pose | None, angles, reason: str = "") -> ConnectPlan:
        trajectory = None
        if not reason and legs:
            worst = max(legs, key=lambda c: c.peak_steer)
            if worst.peak_steer > vehicle.max_steer * (1 + 1e-9):
                reason = (
                    f"the {curve} path needs {math.degrees(worst.peak_steer):.2f}° of steering at "
                    f"({worst.peak_at[0]:.2f}, {worst.peak_at[1]:.2f}) m; the limit of {vehicle.name} is "
                    f"{vehicle.max_steer_deg:g}°"
                )
        if legs and not reason:
            route = Route([c.leg for c in legs])
            trajectory = plan_trajectory(route, vehicle, speed=speed, accel=accel, steer_rate=steer_rate,
                                         start_steer=start_steer, end_steer=goal_steer, step=step)
            summary = trajectory.summary()
        elif legs:
            # a path needing more steering than the vehicle has cannot be driven at any speed (§4.2)
            summary = unavailable_summary(speed=speed, accel=accel, steer_rate=steer_rate)
        else:
            turn = abs(goal_steer - start_steer) if not reason else 0.0
            summary = empty_summary(speed=speed, accel=accel, steer_rate=steer_rate,
                                    standstill_time=0.0 if steer_rate is None else turn / steer_rate)
            if reason:
                summary = unavailable_summary(speed=speed, accel=accel, steer_rate=steer_rate)
        return ConnectPlan(vehicle, start, goal, curve, reverse, chord, chord_heading, angles[0], angles[1],
                           transitional, tuple(legs), trajectory, summary, not reason, reason)

    if chord >= COINCIDENT:
        chord_heading = math.atan2(dy, dx)
        psi0 = float(wrap_angle(_travel(start.heading, reverse) - chord_heading))
        psi1 = float(wrap_angle(_travel(goal.heading, reverse) - chord_heading))
        bad = [(n, c, p) for n, c, p in (("start", start, psi0), ("goal", goal, psi1))
               if abs(p) >= math.pi / 2 - _RIGHT_ANGLE_TOL]
        if bad:
            words = []
            for name, config, psi in bad:
                words.append(
                    f"the {name} {'travel direction' if reverse else 'heading'} "
                    f"{math.degrees(float(wrap_angle(_travel(config.heading, reverse)))):.1f}° is "
                    f"{abs(math.degrees(psi)):.1f}° from the chord (start to goal at "
                    f"{math.degrees(chord_heading):.1f}°)"
                )
            other = [abs(float(wrap_angle(_travel(c.heading, not reverse) - chord_heading))) for c in (start, goal)]
            if all(o < math.pi / 2 - _RIGHT_ANGLE_TOL for o in other):
                hint = "; try driving it " + ("forwards (without --reverse)" if reverse else "in reverse (--reverse)")
            else:
                hint = "; plan it in two legs through an intermediate configuration"
            reason = (
                "; ".join(words) + ": a path y = f(x) along the chord cannot turn through 90° or more" + hint
            )
            return finish([], None, (psi0, psi1), reason)
        leg = _fit(curve, vehicle, (start.x, start.y), chord_heading, chord,
                   (psi0, start.steer), (psi1, goal.steer), reverse, "leg")
        return finish([leg], None, (psi0, psi1))

    # the two positions coincide (§3.1)
    chord_heading = 0.0
    turn = float(wrap_angle(goal.heading - start.heading))
    if abs(turn) <= 1e-12:
        return finish([], None, (None, None))  # nothing to drive (the steering may still be set at rest)
    if abs(turn) >= math.pi - _RIGHT_ANGLE_TOL:
        reason = (
            f"the goal is at the start facing the opposite way ({math.degrees(turn):.1f}°): a transitional "
            "configuration on the bisector cannot turn through 180° in two legs (each leg would have to turn "
            "90°); plan it in more legs, e.g. a three-point turn"
        )
        return finish([], None, (None, None), reason)
    bisector = start.heading + 0.5 * turn  # the transitional configuration's heading
    out = 1.0 if not reverse else -1.0  # first leg forwards (or in reverse), second back

    def layout(distance: float) -> tuple[list[ConnectLeg], Pose]:
        tx = start.x + out * distance * math.cos(bisector)
        ty = start.y + out * distance * math.sin(bisector)
        first_angle = bisector if not reverse else bisector + math.pi
        first = _fit(curve, vehicle, (start.x, start.y), first_angle, distance,
                     (-0.5 * turn, start.steer), (0.0, None if start.steer is None else 0.0), reverse, "to transitional")
        second = _fit(curve, vehicle, (tx, ty), first_angle + math.pi, distance,
                      (0.0, None if goal.steer is None else 0.0), (0.5 * turn, goal.steer), not reverse, "to goal")
        return [first, second], Pose(tx, ty, bisector)

    def excess(distance: float) -> float:
        legs, _ = layout(distance)
        return max(c.peak_steer for c in legs) - vehicle.max_steer

    # the shortest excursion within the steering limit (peak steering falls as it lengthens)
    lo, hi = 1e-3 * vehicle.wheelbase, vehicle.r_min
    longest = _LONGEST_EXCURSION * vehicle.length
    while excess(hi) > 0.0 and hi < longest:
        lo, hi = hi, 2.0 * hi
    if excess(hi) > 0.0:
        reason = (
            f"turning {abs(math.degrees(turn)):.1f}° on the spot through a transitional configuration would "
            f"need an excursion longer than {longest:.0f} m to stay within the steering limit "
            f"{vehicle.max_steer_deg:g}° (each leg turns {abs(math.degrees(turn)) / 2:.1f}°); plan it in more legs"
        )
        return finish([], None, (-0.5 * turn, 0.5 * turn), reason)
    while hi - lo > 1e-7 * hi:  # 0.1 µm per metre is far finer than the vehicle is known
        mid = math.sqrt(lo * hi)
        if excess(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    legs, transitional = layout(hi)
    driven = sum(c.leg.arc_length() for c in legs)
    if driven > 2.0 * longest:
        # near a half turn each leg leaves nearly at right angles to its chord: y = f(x) degenerates
        reason = (
            f"turning {abs(math.degrees(turn)):.1f}° on the spot through a transitional configuration gives a "
            f"path of {driven:.0f} m (each leg leaves {abs(math.degrees(turn)) / 2:.1f}° from its chord); "
            "plan it in more legs"
        )
        return finish([], None, (-0.5 * turn, 0.5 * turn), reason)
    return finish(legs, transitional, (-0.5 * turn, 0.5 * turn))

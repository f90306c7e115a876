"""Lateral shift in a parking lot: a forward and a backward transfer (paper §4.4, Fig. 14).

The vehicle stands at location 1 (rear axle at the origin, heading +x) and
is to stand at location 2, moved sideways by Y (positive: to the left) and,
optionally, along by ``advance``, with the same heading. It cannot move
sideways directly (eq. 1), so it drives to an intermediate location 3 and
from there to location 2 (Fig. 14):

* ``forward-reverse``: a forward transfer to location 3 ahead, then a
  backward transfer to location 2, where there is clear space ahead;
* ``reverse-forward``: the other way round, where the space is behind.

The two transfers need not be symmetric, and one may be a straight line
(§4.4). Location 3 is chosen to use the least space: with the shares y3 and
Y − y3 of the offset and the transfer lengths X1 (to location 3) and X2 (from
it), X1 − X2 = advance (forward first), each transfer must be at least its
X_min (eq. 19-23) for the steering limit, and location 3 is put where
X1 = max(X_min(y3), advance + X_min(Y − y3)) is smallest: where the two are
equal, both legs then at the steering limit. With advance = 0 that is the
symmetric split y3 = Y/2; otherwise the legs differ in offset and length. When
the advance alone is longer than X_min(Y), one forward transfer to location 2
is enough and the second leg vanishes (a leg with no lateral share would be a
straight line; the shortest plan never needs one, but the layout allows it).

The space is a free strip: ``space_ahead`` beyond the front bumper and
``space_behind`` beyond the rear bumper at location 1. The space needed is
the full footprint's reach: the farthest any corner of the body goes forward
(backward) over the whole manoeuvre, beyond the front (rear) bumper at
location 1, found along each leg by a grid refined with golden-section search.
"""

from __future__ import annotations

import math

import numpy as np

from ffplan import defaults
from ffplan.curves import Curve, ParallelTransfer, get_curve
from ffplan.errors import FieldError
from ffplan.footprint import body_corners, minimize_along
from ffplan.records import record
from ffplan.results import PlotMixin, verdict
from ffplan.route import Leg, Route, Straight
from ffplan.steering import peak_steer, x_min_array
from ffplan.trajectory import DEFAULT_STEP, Trajectory, plan_trajectory
from ffplan.vehicle import Vehicle

__all__ = ["STRATEGIES", "ShiftOption", "ShiftPlan", "plan_shift", "body_reach"]

#: The two orders of the legs, by name.
STRATEGIES = ("forward-reverse", "reverse-forward")
_TOL = 1e-9  # m: a space equal to the need to this tolerance is enough


def body_reach(leg: Leg, vehicle: Vehicle) -> tuple[float, float]:
    """(min, max) over ``leg`` of the x of the body's corners, m (scene frame)."""

    def corners_x(xf: np.ndarray) -> np.ndarray:
        samples = leg.sample(vehicle.wheelbase, x_frame=np.atleast_1d(xf))
        return body_corners(vehicle, samples.x, samples.y, samples.heading)[..., 0]

    lo, hi = leg.shape.x_start, leg.shape.x_end
    _, least = minimize_along(lambda xf: corners_x(xf).min(axis=-1), lo, hi, samples=201, iterations=50)
    _, most = minimize_along(lambda xf: -corners_x(xf).max(axis=-1), lo, hi, samples=201, iterations=50)
    return least, -most


def _x_min(curve: Curve, vehicle: Vehicle, offset: np.ndarray | float) -> np.ndarray:
    """X_min for offsets |o| (0 for a zero offset: a straight line needs no length)."""
    o = np.abs(np.asarray(offset, dtype=float))
    with np.errstate(divide="ignore", invalid="ignore"):
        xm = x_min_array(curve, vehicle.wheelbase, np.where(o > 0, o, 1.0), vehicle.max_steer)[0]
    return np.where(o > 0, xm, 0.0)


def _split(curve: Curve, vehicle: Vehicle, offset: float, advance: float) -> tuple[float, float]:
    """(y3, X1): the share of |offset| done by the first leg and its length.

    Minimises X1 = max(X_min(y3), advance + X_min(Y − y3)) over y3 ∈ [0, Y]
    (``advance`` measured in the first leg's direction of travel). The first
    term grows and the second falls with y3, so the minimum is where they are
    equal, or at an end of [0, Y]: found on a grid (all X_min at once), then by
    regula falsi (Illinois) inside the grid cell of the crossing.
    """
    y = abs(offset)

    def gap(y3: np.ndarray) -> np.ndarray:  # first − second, increasing in y3
        both = _x_min(curve, vehicle, np.concatenate([y3, y - y3]))
        return both[: y3.size] - (advance + both[y3.size :])

    grid = np.linspace(0.0, y, 65)
    values = gap(grid)
    if values[-1] <= 0.0:  # the first leg does the whole offset; the second is straight (or nothing)
        return y, max(float(_x_min(curve, vehicle, y)), advance)
    if values[0] >= 0.0:  # no first leg at all: the second does everything
        return 0.0, 0.0
    i = int(np.argmax(values > 0.0))
    lo, hi, f_lo, f_hi = grid[i - 1], grid[i], values[i - 1], values[i]
    side = 0
    for _ in range(100):
        mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        f_mid = float(gap(np.array([mid]))[0])
        if f_mid < 0.0:
            lo, f_lo = mid, f_mid
            if side == -1:
                f_hi *= 0.5
            side = -1
        else:
            hi, f_hi = mid, f_mid
            if side == 1:
                f_lo *= 0.5
            side = 1
        if hi - lo < 1e-12 * max(y, 1.0) or f_mid == 0.0:
            break
    y3 = float(mid)
    return y3, max(float(_x_min(curve, vehicle, y3)), advance + float(_x_min(curve, vehicle, y - y3)))


def _leg(curve: Curve, start: tuple[float, float], end: tuple[float, float], reverse: bool, label: str) -> Leg | None:
    """The leg from ``start`` to ``end`` (both heading +x), driven forwards (+x) or in reverse (−x)."""
    dx, dy = end[0] - start[0], end[1] - start[1]
    length = -dx if reverse else dx
    if length <= _TOL and abs(dy) <= _TOL:
        return None
    if length <= 0.0:
        raise ValueError("a leg must travel in its direction of motion")
    # in the leg's frame the vehicle travels towards +x: rotated by π for reverse
    lateral = -dy if reverse else dy
    shape = Straight(length) if abs(lateral) <= _TOL else ParallelTransfer(curve, length, lateral)
    return Leg(shape, origin=start, angle=math.pi if reverse else 0.0, reverse=reverse, label=label)


@record
class ShiftOption:
    """One order of the legs, laid out, with the space it needs.

    Attributes
    ----------
    order : str
        The order planned: "forward-reverse" or "reverse-forward".
    intermediate : tuple of float
        Location 3, rear axle (x, y), m; heading 0.
    route : Route
    needed_ahead, needed_behind : float
        How far the body reaches beyond the front / rear bumper at location 1, m (≥ 0).
    feasible : bool
        Whether the space ahead and behind is enough.
    """

    order: str
    intermediate: tuple[float, float]
    route: Route
    needed_ahead: float
    needed_behind: float
    feasible: bool

    @property
    def strategy(self) -> str:
        """The gears of the legs actually driven: "forward-reverse", "reverse-forward", "forward" or "reverse".

        One leg only where the advance makes the other unnecessary.
        """
        return "-".join("reverse" if leg.reverse else "forward" for leg in self.route.legs)

    def shortfall(self, space_ahead: float, space_behind: float) -> float:
        return max(self.needed_ahead - space_ahead, 0.0) + max(self.needed_behind - space_behind, 0.0)

    def as_dict(self) -> dict[str, object]:
        return {
            "order": self.order,
            "strategy": self.strategy,
            "intermediate": {"x": self.intermediate[0], "y": self.intermediate[1], "heading_deg": 0.0},
            "needed_ahead": self.needed_ahead,
            "needed_behind": self.needed_behind,
            "feasible": self.feasible,
        }


def _option(strategy: str, curve: Curve, vehicle: Vehicle, offset: float, advance: float,
            space_ahead: float, space_behind: float) -> ShiftOption:
    sign = 1.0 if offset > 0 else -1.0
    forward_first = strategy == STRATEGIES[0]
    # advance measured in the first leg's direction of travel
    y3, x1 = _split(curve, vehicle, offset, advance if forward_first else -advance)
    x3 = x1 if forward_first else -x1
    third = (x3 + 0.0, sign * y3 + 0.0)  # + 0.0: no negative zeros
    legs = [
        _leg(curve, (0.0, 0.0), third, not forward_first, "to location 3"),
        _leg(curve, third, (advance, offset), forward_first, "to location 2"),
    ]
    route = Route([leg for leg in legs if leg is not None])
    reach = [body_reach(leg, vehicle) for leg in route.legs]
    ahead = max(hi for _, hi in reach) - vehicle.front_reach
    behind = -vehicle.rear_overhang - min(lo for lo, _ in reach)
    # rounding: the body's own bumper at location 1 or 2 reaches exactly 0
    needed_ahead = ahead if ahead > _TOL else 0.0
    needed_behind = behind if behind > _TOL else 0.0
    feasible = needed_ahead <= space_ahead + _TOL and needed_behind <= space_behind + _TOL
    return ShiftOption(strategy, third, route, needed_ahead, needed_behind, feasible)


@record
class ShiftPlan(PlotMixin):
    """A lateral shift (Fig. 14): the chosen option, the other, and the trajectory.

    Attributes
    ----------
    vehicle : Vehicle
    curve : Curve
    offset, advance : float
        Location 2 relative to location 1, m.
    space_ahead, space_behind : float
        m.
    x_min : float
        X_min of one transfer of the whole offset, m (the paper's test against the space).
    chosen : ShiftOption
        The option used (the feasible one, forward first preferred; else the one short by least).
    options : tuple of ShiftOption
        Both.
    trajectory : Trajectory
    feasible : bool
    reason : str
    """

    vehicle: Vehicle
    curve: Curve
    offset: float
    advance: float
    space_ahead: float
    space_behind: float
    x_min: float
    chosen: ShiftOption
    options: tuple[ShiftOption, ...]
    trajectory: Trajectory
    feasible: bool
    reason: str

    @property
    def route(self) -> Route:
        return self.chosen.route

    def __repr__(self) -> str:
        answer = f"{self.chosen.strategy}, {self.curve.name}, {self.trajectory.duration:.2f} s"
        return f"ShiftPlan({self.vehicle.name}, offset {self.offset:.2f} m: {verdict(self, answer)})"

    def as_dict(self) -> dict[str, object]:
        """The ``ffplan shift --json`` object."""
        legs = []
        for leg in self.route.legs:
            a, b = leg.start_pose, leg.end_pose
            shape = leg.shape
            transfer = isinstance(shape, ParallelTransfer)
            legs.append(
                {
                    "label": leg.label,
                    "gear": "reverse" if leg.reverse else "forward",
                    "kind": "transfer" if transfer else "straight",
                    "length": shape.x_end - shape.x_start,
                    "offset": b.y - a.y,
                    "x_min": float(_x_min(self.curve, self.vehicle, b.y - a.y)),
                    "peak_steer_deg": peak_steer(shape, self.vehicle.wheelbase).steer_deg if transfer else 0.0,
                    "path_length": leg.arc_length(),
                    "start": {"x": a.x, "y": a.y, "heading_deg": a.heading_deg},
                    "end": {"x": b.x, "y": b.y, "heading_deg": b.heading_deg},
                }
            )
        chosen = self.chosen
        return {
            "manoeuvre": "shift",
            "vehicle": self.vehicle.name,
            "curve": self.curve.name,
            "offset": self.offset,
            "advance": self.advance,
            "max_steer_deg": self.vehicle.max_steer_deg,
            "space_ahead": self.space_ahead,
            "space_behind": self.space_behind,
            "x_min": self.x_min,
            "order": chosen.order,
            "strategy": chosen.strategy,
            "intermediate": chosen.as_dict()["intermediate"],
            "needed_ahead": chosen.needed_ahead,
            "needed_behind": chosen.needed_behind,
            "spare_ahead": self.space_ahead - chosen.needed_ahead,
            "spare_behind": self.space_behind - chosen.needed_behind,
            "legs": legs,
            "options": [option.as_dict() for option in self.options],
            "path_length": self.route.length,
            "feasible": self.feasible,
            "reason": self.reason,
            **self.trajectory.summary(),
        }


def _describe(option: ShiftOption, space_ahead: float, space_behind: float) -> str:
    parts = []
    for name, space, need in (("ahead", space_ahead, option.needed_ahead), ("behind", space_behind, option.needed_behind)):
        if need > space + _TOL:
            parts.append(f"space {name} {space:.2f} m is {need - space:.2f} m short of the {need:.2f} m needed")
    order = "forward first, then reverse" if option.order == STRATEGIES[0] else "reverse first, then forward"
    return f"{' and '.join(parts)} ({order})"


def plan_shift(
    vehicle: Vehicle,
    *,
    offset: float,
    space_ahead: float,
    space_behind: float = 0.0,
    advance: float = 0.0,
    curve: Curve | str = "quintic",
    speed: float = defaults.SPEED,
    accel: float | None = None,
    steer_rate: float | None = None,
    step: float = DEFAULT_STEP,
) -> ShiftPlan:
    """Plan a sideways move by ``offset`` from rest to rest (Fig. 14).

    Parameters
    ----------
    vehicle : Vehicle
        Its steering limit applies (manoeuvring at parking speed).
    offset : float
        Y, m, non-zero (positive: to the left).
    space_ahead, space_behind : float
        Free length beyond the front / rear bumper at location 1, m (≥ 0).
    advance : float
        Location 2's position along x relative to location 1, m.
    curve : Curve or str
        The fitting curve of both transfers. ``fitted``: the member with the shortest X under the
        steering limit (no gradient bound, like every curve's X_min here) for half the offset.
    speed, accel, steer_rate :
        Trajectory limits (m/s, m/s², rad/s).
    step : float
        Trajectory sample spacing, m.

    Returns
    -------
    ShiftPlan
        Infeasible, with the shortfall in metres, when neither order fits the space.
    """
    offset = float(offset)
    if not math.isfinite(offset) or offset == 0.0:
        raise FieldError("offset", f"must be a non-zero finite number of metres, got {offset!r}")
    for name, value in (("space_ahead", space_ahead), ("space_behind", space_behind)):
        if not math.isfinite(value) or value < 0.0:
            raise FieldError(name, f"must be a finite number of metres >= 0, got {value!r}")
    if not math.isfinite(advance):
        raise FieldError("advance", f"must be a finite number of metres, got {advance!r}")
    fit = get_curve(curve)
    if fit.name == "fitted" and fit == get_curve("fitted"):
        # the shortest transfer under the steering limit alone (the shift's legs are X_min for every curve),
        # fitted to half the offset (the legs' split when advance = 0)
        from ffplan.manoeuvres.fitting import fit_transfer

        fit = fit_transfer(wheelbase=vehicle.wheelbase, offset=0.5 * abs(offset), max_steer=vehicle.max_steer)
    options = tuple(_option(s, fit, vehicle, offset, advance, space_ahead, space_behind) for s in STRATEGIES)
    feasible_options = [o for o in options if o.feasible]
    if feasible_options:
        chosen, reason = feasible_options[0], ""
    else:
        chosen = min(options, key=lambda o: o.shortfall(space_ahead, space_behind))
        reason = "; ".join(_describe(o, space_ahead, space_behind) for o in options)
    trajectory = plan_trajectory(chosen.route, vehicle, speed=speed, accel=accel, steer_rate=steer_rate, step=step)
    return ShiftPlan(
        vehicle=vehicle,
        curve=fit,
        offset=offset,
        advance=float(advance),
        space_ahead=float(space_ahead),
        space_behind=float(space_behind),
        x_min=float(_x_min(fit, vehicle, offset)),
        chosen=chosen,
        options=options,
        trajectory=trajectory,
        feasible=bool(feasible_options),
        reason=reason,
    )

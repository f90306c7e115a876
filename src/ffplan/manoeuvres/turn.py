"""Turning round between two kerbs: a U-turn in one move where it fits, else three or more moves.

Frame: the near kerb is the line y = 0 (the vehicle's right), the far kerb y = road_width; the
vehicle starts at x = 0 with heading 0, parallel to the near kerb and as close to it as the first
arc allows: turning left at full lock the rear kerb-side corner swings out by
√(TB² + (R + W/2)²) − (R + W/2), so the right side starts that much beyond the clearance c.
Every move is at full lock (R = L / tan φmax): forwards to the left until the body comes within c
of the far kerb, in reverse to the right (the heading still grows) until within c of the near kerb,
and so on until the heading reaches π (the turn is complete: parallel to the kerbs, facing back).
Contacts are exact first contacts of the whole body rectangle (see :mod:`ffplan.manoeuvres.tight`).
"""

from __future__ import annotations

import math

from ffplan import defaults
from ffplan.footprint import Rect
from ffplan.results import PlotMixin, verdict
from ffplan.manoeuvres.tight import (
    DEFAULT_MAX_MOVES,
    Escape,
    Motion,
    _advance,
    _Frame,
    _leg_clearance,
    _pose_dict,
    _Scene,
    escape_legs,
)
from ffplan.records import record
from ffplan.route import Route
from ffplan.vehicle import Vehicle

__all__ = ["TurnPlan", "plan_turn", "smallest_road"]

_FAR = 1.0e4


@record(repr=False)
class TurnPlan(PlotMixin):
    """A turn: feasible or why not, the moves and legs (scene frame above), obstacles (the kerbs).

    An infeasible turn keeps the moves tried before the planner stopped (``moves``, ``route``, ``legs_info``;
    where none could be driven, ``route`` is the vehicle standing at its start, ``moves`` 0), so that its
    CSV, picture, animation and trajectory show why, as an infeasible park's do.
    """

    vehicle: Vehicle
    feasible: bool
    reason: str
    road_width: float
    clearance: float
    moves: int
    route: Route | None
    leg_moves: tuple[int, ...]
    obstacles: tuple[Rect, ...]
    legs_info: tuple[dict[str, object], ...]
    final_heading_error_deg: float | None
    driven_distance: float | None
    max_moves: int = DEFAULT_MAX_MOVES
    #: Trajectory limits (m/s, m/s², deg/s; None or inf: none), as the other manoeuvres' plans.
    speed: float = defaults.SPEED
    accel: float | None = defaults.ACCEL
    steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S

    def __repr__(self) -> str:
        legs = len(self.legs_info)
        answer = (f"{self.moves} move{'' if self.moves == 1 else 's'}, {legs} leg{'' if legs == 1 else 's'}, "
                  f"{self.driven_distance:.2f} m driven" if self.feasible else "")
        return f"TurnPlan({self.vehicle.name}, road {self.road_width:.2f} m: {verdict(self, answer)})"

    def with_motion(self, speed: float = defaults.SPEED, accel: float | None = defaults.ACCEL,
                    steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S) -> "TurnPlan":
        """The same plan with other trajectory limits (m/s, m/s², deg/s; None or inf: none)."""
        from dataclasses import replace

        return replace(self, speed=speed, accel=accel, steer_rate_deg_s=steer_rate_deg_s)

    @property
    def trajectory(self):
        """The trajectory along every move (:func:`ffplan.motion.plan_motion`): infeasible, along the moves tried."""
        if self.route is None:
            return None
        from ffplan.motion import plan_motion

        return plan_motion(self.route, self.vehicle, self.speed, self.accel, self.steer_rate_deg_s)

    @property
    def motion(self) -> dict[str, object]:
        """The trajectory's summary keys (null where infeasible: nothing is driven)."""
        trajectory = self.trajectory
        if trajectory is not None:
            return trajectory.summary()
        from ffplan.motion import limits
        from ffplan.trajectory import unavailable_summary

        accel, rate = limits(self.accel, self.steer_rate_deg_s)
        return unavailable_summary(speed=self.speed, accel=accel, steer_rate=rate)

    def as_dict(self) -> dict[str, object]:
        """The ``--json`` object: the verdict, the moves and legs, the worst clearance, then the trajectory's keys.

        ``min_clearance`` (m) and ``closest``: the smallest clearance to a kerb over every move;
        ``driven_distance``: the distance driven (m, the trajectory's).
        """
        worst = min(self.legs_info, key=lambda leg: leg["clearance"], default=None)
        return {"feasible": self.feasible, "reason": self.reason, "vehicle": self.vehicle.name,
                "road_width": self.road_width, "clearance": self.clearance, "max_moves": self.max_moves,
                "moves": self.moves if self.feasible else None, "legs": list(self.legs_info),
                "min_clearance": None if worst is None else worst["clearance"],
                "closest": None if worst is None else worst["closest"],
                "final_heading_error_deg": self.final_heading_error_deg, "driven_distance": self.driven_distance,
                "obstacles": [r.as_dict() for r in self.obstacles], **self.motion}


def _turn_escape(vehicle: Vehicle, road_width: float, clearance: float, max_moves: int) -> Escape:
    half = 0.5 * vehicle.width
    boxes = {"near_kerb": (-_FAR, _FAR, -_FAR, 0.0), "far_kerb": (-_FAR, _FAR, road_width, road_width + _FAR)}
    scene = _Scene(vehicle, boxes, clearance)
    R = vehicle.r_min
    # the start: parallel to the near kerb, as close as the first arc's rear swing allows (its closest
    # approach to the near kerb is then exactly c)
    swing = math.hypot(vehicle.rear_overhang, R + half) - (R + half)
    pose = (0.0, half + clearance + swing, 0.0)
    motions: list[Motion] = []
    contacts: list[str | None] = []
    gear = 1
    for move in range(1, max_moves + 1):
        room = R * (math.pi - pose[2])
        t, name = scene.contact(pose, gear, gear, room)
        if t < 1e-4:
            return Escape(False, move, 0.0, motions, contacts, reason=f"stuck after {move - 1} move{'' if move == 2 else 's'}: the body reaches a kerb before it turns")
        motions.append(Motion(gear, gear, t, move))
        contacts.append(name)
        x, y, h = _advance(pose, gear, gear / R, t)
        pose = (float(x), float(y), float(h))
        if name is None:  # reached heading π without contact
            return Escape(True, move, 0.0, motions, contacts)
        gear = -gear
    return Escape(False, max_moves, 0.0, motions, contacts, reason=f"not turned round within {max_moves} moves")


def start_side(vehicle: Vehicle, clearance: float) -> float:
    """y of the rear-axle midpoint at the start (see the module docstring), m."""
    R, half = vehicle.r_min, 0.5 * vehicle.width
    return half + clearance + math.hypot(vehicle.rear_overhang, R + half) - (R + half)


def plan_turn(vehicle: Vehicle, road_width: float, *, clearance: float = 0.0,
              max_moves: int = DEFAULT_MAX_MOVES) -> TurnPlan:
    """Turn round (heading +180°) between two kerbs ``road_width`` apart in the fewest moves (module docstring).

    Parameters
    ----------
    vehicle : Vehicle
    road_width : float
        Kerb to kerb, m.
    clearance : float
        Kept to both kerbs by the whole footprint, m.
    max_moves : int
    """
    from ffplan.errors import FieldError

    if not math.isfinite(road_width) or road_width <= 0:
        raise FieldError("road_width", f"must be a positive number of metres, got {road_width!r}")
    if int(max_moves) != max_moves or max_moves < 1:
        raise FieldError("max_moves", f"must be a whole number of moves >= 1, got {max_moves!r}")
    span = (-vehicle.length - 1.0, 2.0 * vehicle.r_min + vehicle.length + 1.0)  # drawn; the planner's kerbs are endless
    obstacles = (Rect("near_kerb", *span, -0.3, 0.0), Rect("far_kerb", *span, road_width, road_width + 0.3))
    frame = _Frame(0.0, start_side(vehicle, clearance), half_turn=False)
    if road_width < vehicle.width + 2 * clearance:
        return _attempt(vehicle, f"the road ({road_width:.3f} m) is narrower than the vehicle and its clearances "
                        f"({vehicle.width + 2 * clearance:.3f} m)", road_width, clearance, [], obstacles, max_moves,
                        frame)
    escape = _turn_escape(vehicle, road_width, clearance, max_moves)
    items = escape_legs(vehicle, escape, frame, reverse_in_time=False)
    if not escape.feasible:
        return _attempt(vehicle, f"{escape.reason} in a {road_width:.3f} m road (tried {max_moves} "
                        f"move{'' if max_moves == 1 else 's'})", road_width, clearance, items, obstacles, max_moves,
                        frame)
    info = _legs_info(vehicle, items, obstacles, clearance)
    route = Route([leg for _, leg in items])
    heading_error = abs((math.degrees(route.end_pose.heading) - 180.0 + 180.0) % 360.0 - 180.0)
    kind = "U-turn" if escape.moves == 1 else f"{escape.moves}-point turn" if escape.moves == 3 else f"{escape.moves} moves"
    return TurnPlan(vehicle, True, f"{kind} at full lock in a {road_width:.3f} m road", road_width, clearance,
                    escape.moves, route, tuple(m for m, _ in items), obstacles, tuple(info), heading_error,
                    route.length, max_moves)


def _legs_info(vehicle: Vehicle, items, obstacles, clearance: float) -> list[dict[str, object]]:
    """The ``legs`` of ``--json``: move, gear, shape, length, start and end poses, clearance and closest kerb."""
    info = []
    for move, leg in items:
        s = leg.sample(vehicle.wheelbase, count=2)
        value, name = _leg_clearance(vehicle, leg, obstacles, clearance)
        start, end = leg.start_pose, leg.end_pose
        info.append({"move": move, "gear": "forward" if leg.direction > 0 else "reverse", "shape": "arc",
                     "length": leg.arc_length(), "start": _pose_dict((start.x, start.y, start.heading), float(s.steer[0])),
                     "end": _pose_dict((end.x, end.y, end.heading), float(s.steer[-1])), "clearance": value,
                     "closest": name})
    return info


def _attempt(vehicle: Vehicle, reason: str, road_width: float, clearance: float, items, obstacles,
             max_moves: int, frame) -> TurnPlan:
    """An infeasible turn, with the moves tried before the planner stopped: drawn, sampled and timed to show why.

    Where no move could be driven (the road is too narrow to start), the route is the vehicle standing at
    its start pose (one leg of length 0), so that the picture shows it against the kerbs.
    """
    from ffplan.route import Leg, Straight

    if items:
        legs = [leg for _, leg in items]
        info = _legs_info(vehicle, items, obstacles, clearance)
    else:
        legs = [Leg(Straight(0.0), origin=(frame.x0, frame.y0), label="start (no move fits)")]
        info = []
    moves = max((move for move, _ in items), default=0)
    return TurnPlan(vehicle, False, reason, road_width, clearance, moves, Route(legs),
                    tuple(move for move, _ in items) or (0,), obstacles, tuple(info), None, None, max_moves)


def smallest_road(vehicle: Vehicle, moves: int, *, clearance: float = 0.0, tol: float = 1e-3) -> float:
    """The narrowest road the turn fits in with at most ``moves`` moves (bisection to ``tol``), m."""
    lo, hi = vehicle.width + 2 * clearance, 2.0 * (vehicle.r_min + vehicle.length + clearance) + vehicle.width
    if not plan_turn(vehicle, hi, clearance=clearance, max_moves=moves).feasible:
        return math.inf
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if plan_turn(vehicle, mid, clearance=clearance, max_moves=moves).feasible:
            hi = mid
        else:
            lo = mid
    return hi

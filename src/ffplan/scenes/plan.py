"""Planning in a scene: :func:`plan_scene` and its answer, :class:`ScenePlan`.

The search (:mod:`ffplan.scenes.search`) finds a way; the smoothing
(:mod:`ffplan.scenes.smoothing`) makes the steering continuous within each
move; then every leg is checked exactly before the answer is given:

* the steering |φ| ≤ φmax along every leg (its largest curvature, sampled and
  refined), and continuous at every joint inside a move (to 1e-9 rad);
* the clearance of the whole body rectangle to every obstacle and inside the
  boundary, over every leg, certified (:meth:`Collision.clearances
  <ffplan.scenes.collision.Collision.clearances>`): never below c;
* the final pose against the goal, within ``tolerance``.

A smoothed path that fails a check is refused and the search goes on. A
start or goal whose body overlaps an obstacle or leaves the boundary, a goal
the rear axle cannot reach around the obstacles (enclosed), a search that
runs out of nodes or of time: answers with ``feasible`` False and a reason
naming what blocks, never exceptions. Bad arguments raise
:class:`~ffplan.errors.FieldError` naming the argument.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ffplan import defaults
from ffplan.errors import FieldError
from ffplan.route import Leg, Pose, Route, wrap_angle
from ffplan.scenes.collision import BOUNDARY, Collision
from ffplan.scenes.model import Scene, read_scene
from ffplan.validation import quote
from ffplan.vehicle import Vehicle

__all__ = ["ScenePlan", "plan_scene", "DEFAULT_TIME_LIMIT", "DEFAULT_SIGMA_DEG_M"]

#: Default time limit of a scene plan, s.
DEFAULT_TIME_LIMIT = 10.0
#: The steering-gradient bound σ the smoothing keeps where it can, °/m (the fitted curves' default).
DEFAULT_SIGMA_DEG_M = 30.0
#: The longest time limit accepted, s (a day).
_LONGEST = 86_400.0
#: The most moves accepted.
_MOST_MOVES = 100
#: Steering at two sides of a joint inside a move closer than this is continuous, rad.
_CONTINUOUS = 1e-9
#: A start or goal this little (m) below the clearance is at it (a street plan ends at exactly c).
_AT_CLEARANCE = 1e-9
#: The certified clearance of every leg is at least c minus this, m (the certificate's own resolution,
#: Λ·1e-7 m, where the body touches c, as at a start or goal given at exactly c).
_CERTIFIED = 1e-6


def _pose_dict(x: float, y: float, heading: float, steer: float) -> dict[str, float]:
    deg = math.degrees(float(wrap_angle(heading)))
    return {"x": float(x), "y": float(y), "heading_deg": deg, "steer_deg": math.degrees(steer) + 0.0}


def _shape_name(leg: Leg) -> str:
    from ffplan.manoeuvres.tight import Arc

    if isinstance(leg.shape, Arc):
        return "arc"
    from ffplan.route import Straight

    return "straight" if isinstance(leg.shape, Straight) else "quintic"


@dataclass(frozen=True, eq=False)
class ScenePlan:
    """A plan in a scene: feasible or why not, the moves and legs, and the figures checked.

    Coordinates in :meth:`as_dict`, :attr:`route`, :meth:`columns` and the trajectory are the scene's
    own; :attr:`local_legs` are relative to ``scene.origin`` (the start position).

    Attributes
    ----------
    scene : Scene
    vehicle : Vehicle
    clearance : float
        c, m.
    feasible : bool
    reason : str
    local_legs : tuple of Leg
        The legs in driving order, local coordinates.
    leg_moves : tuple of int
        The move (from 1) of each leg.
    legs_info : tuple of dict
        Per leg: move, gear, shape, length, start and end (x, y, heading_deg, steer_deg), clearance and
        closest (an obstacle's index or ``"boundary"``), as park's legs.
    moves, gear_changes : int
    driven_distance : float or None
        m.
    worst_clearance : float or None
        The least clearance over every leg, m.
    closest : int or str or None
    final_position_error : float or None
        m, from the goal.
    final_heading_error_deg : float or None
    steering_continuous_in_motion : bool or None
        Whether the steering is continuous within every move (it may change only at a standstill,
        where the gear changes).
    planning_time_s : float
    expansions : int
        Search nodes expanded.
    max_moves : int
    time_limit : float
    tolerance : (float, float)
    search : dict
        How it was found: resolution, direction, analytic expansion.
    """

    scene: Scene
    vehicle: Vehicle
    clearance: float
    feasible: bool
    reason: str
    local_legs: tuple[Leg, ...] = ()
    leg_moves: tuple[int, ...] = ()
    legs_info: tuple[dict[str, object], ...] = ()
    moves: int = 0
    gear_changes: int = 0
    driven_distance: float | None = None
    worst_clearance: float | None = None
    closest: int | str | None = None
    final_position_error: float | None = None
    final_heading_error_deg: float | None = None
    steering_continuous_in_motion: bool | None = None
    planning_time_s: float = 0.0
    expansions: int = 0
    max_moves: int = defaults.MAX_MOVES
    time_limit: float = DEFAULT_TIME_LIMIT
    tolerance: tuple[float, float] = defaults.TOLERANCE
    search: dict[str, object] = field(default_factory=dict)
    speed: float = defaults.SPEED
    accel: float | None = defaults.ACCEL
    steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S

    def __repr__(self) -> str:
        if self.feasible:
            answer = (f"feasible, {self.moves} move{'' if self.moves == 1 else 's'}, {len(self.local_legs)} legs, "
                      f"{self.driven_distance:.2f} m driven, clearance {self.worst_clearance:.3f} m")
        else:
            answer = f"infeasible: {self.reason}"
        return f"ScenePlan({self.vehicle.name}: {answer})"

    # -- the route and the motion ---------------------------------------------
    @property
    def route(self) -> Route | None:
        """The legs in the scene's own coordinates (None when infeasible)."""
        if not self.local_legs:
            return None
        ox, oy = self.scene.origin
        return Route([replace(leg, origin=(leg.origin[0] + ox, leg.origin[1] + oy)) for leg in self.local_legs])

    @property
    def local_route(self) -> Route | None:
        """The legs relative to the scene's origin (the start position)."""
        return Route(self.local_legs) if self.local_legs else None

    def with_motion(self, speed: float = defaults.SPEED, accel: float | None = defaults.ACCEL,
                    steer_rate_deg_s: float | None = defaults.STEER_RATE_DEG_S) -> "ScenePlan":
        """The same plan with other trajectory limits (m/s, m/s², deg/s; None or inf: none)."""
        return replace(self, speed=speed, accel=accel, steer_rate_deg_s=steer_rate_deg_s)

    @property
    def trajectory(self):
        """The trajectory along every move (:func:`ffplan.trajectory.plan_trajectory`), scene coordinates; None
        when infeasible."""
        route = self.route
        if route is None:
            return None
        from ffplan.trajectory import plan_trajectory

        accel = None if self.accel is None or math.isinf(self.accel) else float(self.accel)
        rate = (None if self.steer_rate_deg_s is None or math.isinf(self.steer_rate_deg_s)
                else math.radians(self.steer_rate_deg_s))
        return plan_trajectory(route, self.vehicle, speed=self.speed, accel=accel, steer_rate=rate)

    @property
    def motion(self) -> dict[str, object]:
        """The trajectory's summary keys (nulls where infeasible: nothing is driven)."""
        trajectory = self.trajectory
        if trajectory is not None:
            return trajectory.summary()
        from ffplan.trajectory import unavailable_summary

        accel = None if self.accel is None or math.isinf(self.accel) else float(self.accel)
        rate = (None if self.steer_rate_deg_s is None or math.isinf(self.steer_rate_deg_s)
                else math.radians(self.steer_rate_deg_s))
        summary = unavailable_summary(speed=self.speed, accel=accel, steer_rate=rate)
        summary["motion_warnings"] = ["not driven: no plan"]
        return summary

    # -- output -----------------------------------------------------------------
    def as_dict(self) -> dict[str, object]:
        """The ``--json`` object: the verdict, the moves and legs, the checked figures, then the trajectory's keys.

        ``closest`` names an obstacle by its index in the scene (from 0) or ``"boundary"``; ``expansions``
        counts search nodes; coordinates are the scene's own.
        """
        scene = self.scene

        def pose(p: Pose) -> dict[str, float]:
            return {"x": p.x, "y": p.y, "heading_deg": math.degrees(float(wrap_angle(p.heading)))}

        out: dict[str, object] = {
            "manoeuvre": "scene",
            "feasible": self.feasible,
            "reason": self.reason,
            "vehicle": self.vehicle.name,
            "clearance": self.clearance,
            "max_moves": self.max_moves,
            "time_limit": self.time_limit,
            "tolerance": {"position": self.tolerance[0], "heading_deg": self.tolerance[1]},
            "start": pose(scene.start),
            "goal": pose(scene.goal),
            "obstacles": len(scene.obstacles),
            "moves": self.moves if self.feasible else None,
            "gear_changes": self.gear_changes if self.feasible else None,
            "legs": [dict(leg) for leg in self.legs_info],
            "driven_distance": self.driven_distance,
            "worst_clearance": self.worst_clearance,
            "closest": self.closest,
            "final_position_error": self.final_position_error,
            "final_heading_error_deg": self.final_heading_error_deg,
            "steering_continuous_in_motion": self.steering_continuous_in_motion,
            "planning_time_s": self.planning_time_s,
            "expansions": self.expansions,
            "search": dict(self.search),
        }
        motion = self.motion
        out.update({k: v for k, v in motion.items() if k not in out})
        return out

    def columns(self, step: float = 0.02) -> dict[str, np.ndarray]:
        """The path's CSV columns, samples at most ``step`` m apart along each leg, scene coordinates.

        ``leg`` (its label), ``gear``, ``s`` (distance travelled, m), ``x, y`` (rear-axle midpoint), ``heading_deg``
        (of the front, in (−180, 180]), ``curvature`` (1/m, signed along the travel), ``steer_deg``, then
        ``NAME_x, NAME_y`` of the points park traces: the rear axle, the right rear wheel and the body's four
        corners (front_left, front_right, rear_left, rear_right).
        """
        from ffplan.footprint import TRACKED_POINTS, place, tracked_points

        if not self.local_legs:
            from ffplan.output import ROUTE_COLUMNS

            return {name: np.array([]) for name in ROUTE_COLUMNS}
        ox, oy = self.scene.origin
        parts = []
        offset = 0.0
        for i, leg in enumerate(self.local_legs):
            fine = leg.sample(self.vehicle.wheelbase, count=257)
            length = float(fine.s[-1])
            count = max(2, int(math.ceil(length / step - 1e-9)) + 1)
            xf = np.interp(np.linspace(0.0, length, count), fine.s, fine.x_frame)
            xf[0], xf[-1] = leg.shape.x_start, leg.shape.x_end
            part = leg.sample(self.vehicle.wheelbase, x_frame=xf)
            parts.append((i, leg, part, offset))
            offset += float(part.s[-1])
        labels = np.concatenate([np.full(p.x.size, leg.label or f"leg {i + 1}", dtype=object) for i, leg, p, _ in parts])
        x = np.concatenate([p.x for *_, p, _ in parts])
        y = np.concatenate([p.y for *_, p, _ in parts])
        heading = np.concatenate([p.heading for *_, p, _ in parts])
        points = tracked_points(self.vehicle)
        located = place(np.array([points[n] for n in TRACKED_POINTS]), x, y, heading)
        columns: dict[str, np.ndarray] = {
            "leg": labels,
            "gear": np.concatenate([np.full(p.x.size, "forward" if p.direction > 0 else "reverse") for *_, p, _ in parts]),
            "s": np.concatenate([p.s + o for *_, p, o in parts]),
            "x": x + ox,
            "y": y + oy,
            "heading_deg": np.degrees(wrap_angle(heading)),
            "curvature": np.concatenate([p.curvature for *_, p, _ in parts]),
            "steer_deg": np.degrees(np.concatenate([p.steer for *_, p, _ in parts])),
        }
        for k, name in enumerate(TRACKED_POINTS):
            columns[f"{name}_x"] = located[:, k, 0] + ox
            columns[f"{name}_y"] = located[:, k, 1] + oy
        return columns

    def plot(self, ax: Any = None) -> Any:
        """Draw the plan: obstacles, boundary, start and goal bodies, every move in its own colour with its
        number and direction, the swept footprint. Returns the new Figure, or the Axes when one is given."""
        from ffplan.plotting.scene import plot_scene_plan

        return plot_scene_plan(self, ax=ax)


# --------------------------------------------------------------------------- arguments


def _check_number(value: object, name: str, low: float, high: float, *, low_open: bool = False,
                  unit: str = "") -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise FieldError(name, f"must be a number{unit and ' of ' + unit}, got {quote(value)}")
    number = float(value)
    if not math.isfinite(number) or number < low or number > high or (low_open and number <= low):
        lower = f"above {low:g}" if low_open else f"at least {low:g}"
        raise FieldError(name, f"must be {lower} and at most {high:g}{unit and ' ' + unit}, got {quote(value)}")
    return number


def _vehicle(vehicle: object, scene: Scene, vehicles_dir) -> Vehicle:
    if vehicle is None:
        vehicle = scene.vehicle if scene.vehicle is not None else defaults.VEHICLE
    if isinstance(vehicle, Vehicle):
        return vehicle
    if isinstance(vehicle, str):
        from ffplan.profiles import resolve_vehicle

        return resolve_vehicle(vehicle, vehicles_dir)
    raise FieldError("vehicle", f"must be a Vehicle, a profile name or a profile file, got {quote(vehicle)}")


# --------------------------------------------------------------------------- the planner


def _infeasible(scene, vehicle, clearance, reason, begin, **extra) -> ScenePlan:
    return ScenePlan(scene, vehicle, clearance, False, reason, planning_time_s=time.perf_counter() - begin, **extra)


def _pose_problem(collision: Collision, scene: Scene, which: str, pose: Pose, clearance: float) -> str | None:
    """Why the body at the start or goal is not allowed, or None."""
    value, closest = collision.pose_clearance(pose.x, pose.y, pose.heading)
    if value >= clearance - _AT_CLEARANCE and value > 0.0:
        return None
    blocking = collision.overlapped(pose.x, pose.y, pose.heading, clearance - _AT_CLEARANCE)
    words = []
    for name in blocking or [closest]:
        if name == BOUNDARY:
            words.append("leaves the boundary (the drivable area)" if value == 0.0 or _outside(collision, pose)
                         else f"comes within {value:.3f} m of the boundary (clearance {clearance:g} m)")
        else:
            words.append(f"overlaps {scene.obstacle_name(name)}" if _overlaps(collision, pose, name)
                         else f"comes within {_distance_to(collision, pose, name):.3f} m of {scene.obstacle_name(name)} "
                              f"(clearance {clearance:g} m)")
    return f"the {which} pose's body " + "; ".join(dict.fromkeys(words))


def _outside(collision: Collision, pose: Pose) -> bool:
    body = collision.bodies([pose.x], [pose.y], [pose.heading])[0]
    return not collision.area.covers(body)


def _overlaps(collision: Collision, pose: Pose, index: int) -> bool:
    body = collision.bodies([pose.x], [pose.y], [pose.heading])[0]
    return bool(body.intersects(collision.polygons[int(index)]))


def _distance_to(collision: Collision, pose: Pose, index: int) -> float:
    body = collision.bodies([pose.x], [pose.y], [pose.heading])[0]
    return float(body.distance(collision.polygons[int(index)]))


def _room_to_move(collision: Collision, pose: Pose) -> int:
    """How many of the drives of a car length from ``pose`` (both gears; full lock either way, half lock,
    straight) keep the body clear: few in a slot, all in open space."""
    from ffplan.scenes.search import advance

    levels = np.array([-1.0, -0.5, 0.0, 0.5, 1.0]) * collision.vehicle.kappa_max
    gear = np.repeat([1.0, -1.0], levels.size)[:, None]
    k = np.tile(levels, 2)[:, None]
    t = np.linspace(0.1, 1.0, 10)[None, :] * collision.vehicle.length
    x, y, h = advance(pose.x, pose.y, pose.heading, gear, k, t)
    return int(np.count_nonzero(collision.free(x, y, h).all(axis=1)))


def _peak_steer(leg: Leg, wheelbase: float) -> float:
    """The largest |φ| along a leg, rad: exact for an arc or a straight; else the largest |κ| of 257 samples,
    resampled twice 33 times between the neighbours of the largest (to 1e-6 of the leg's length)."""
    from ffplan.manoeuvres.tight import Arc
    from ffplan.route import Straight

    if isinstance(leg.shape, Arc):
        return math.atan(wheelbase / leg.shape.radius)
    if isinstance(leg.shape, Straight):
        return 0.0
    shape = leg.shape
    lo, hi = float(shape.x_start), float(shape.x_end)
    best = 0.0
    for count in (257, 33, 33):
        xf = np.linspace(lo, hi, count)
        d1, d2 = shape.dy(xf), shape.d2y(xf)
        kappa = np.abs(d2) / (1.0 + d1 * d1) ** 1.5
        i = int(np.argmax(kappa))
        best = max(best, float(kappa[i]))
        lo, hi = float(xf[max(i - 1, 0)]), float(xf[min(i + 1, count - 1)])
    return math.atan(wheelbase * best)


def plan_scene(scene: Scene | Any, vehicle: Vehicle | str | None = None, clearance: float | None = None,
               max_moves: int = defaults.MAX_MOVES, time_limit: float = DEFAULT_TIME_LIMIT,
               tolerance: tuple[float, float] = defaults.TOLERANCE, *, vehicles_dir: Any = None,
               sigma_deg_m: float = DEFAULT_SIGMA_DEG_M) -> ScenePlan:
    """Plan from the scene's start to its goal around its obstacles, inside its boundary.

    Parameters
    ----------
    scene : Scene, path or mapping
        The scene (a path or mapping is read by :func:`~ffplan.scenes.model.read_scene`).
    vehicle : Vehicle, str or None
        The vehicle; None: the scene's, else the built-in ``car``.
    clearance : float or None
        c, m, kept by the whole body to every obstacle and inside the boundary; None: the scene's, else 0.05.
    max_moves : int
        The most moves (drives between changes of gear), 1 to 100.
    time_limit : float
        s, > 0: the planner answers within it ("no plan found within S s" when it runs out).
    tolerance : (float, float)
        The final pose's largest position error (m) and heading error (degrees).
    vehicles_dir : path, optional
        Where to look for a vehicle named by the scene or ``vehicle``.
    sigma_deg_m : float
        The steering-gradient bound |dφ/ds| the smoothing keeps where it can, °/m.

    Returns
    -------
    ScenePlan

    Raises
    ------
    FieldError
        Naming the argument, for a bad one (and :class:`~ffplan.scenes.model.SceneError` for a bad scene).
    """
    begin = time.perf_counter()
    if not isinstance(scene, Scene):
        if isinstance(scene, (str, bytes)) or hasattr(scene, "__fspath__") or isinstance(scene, dict):
            scene = read_scene(scene, vehicles_dir=vehicles_dir)
        else:
            raise FieldError("scene", f"must be a Scene, a scene file or a mapping, got {quote(scene)}")
    vehicle = _vehicle(vehicle, scene, vehicles_dir)
    if clearance is None:
        clearance = scene.clearance if scene.clearance is not None else defaults.CLEARANCE
    clearance = _check_number(clearance, "clearance", 0.0, 10.0, unit="m")
    if isinstance(max_moves, bool) or not isinstance(max_moves, (int, np.integer)) or not 1 <= max_moves <= _MOST_MOVES:
        if not (isinstance(max_moves, float) and max_moves.is_integer() and 1 <= max_moves <= _MOST_MOVES):
            raise FieldError("max_moves", f"must be a whole number of moves from 1 to {_MOST_MOVES}, got {quote(max_moves)}")
    max_moves = int(max_moves)
    time_limit = _check_number(time_limit, "time_limit", 0.0, _LONGEST, low_open=True, unit="s")
    if isinstance(tolerance, (str, bytes)) or not hasattr(tolerance, "__len__") or len(tolerance) != 2:
        raise FieldError("tolerance", f"must be (position m, heading degrees), got {quote(tolerance)}")
    tolerance = (_check_number(tolerance[0], "tolerance", 0.0, 1e3, low_open=True, unit="m"),
                 _check_number(tolerance[1], "tolerance", 0.0, 180.0, low_open=True, unit="degrees"))
    sigma = math.radians(_check_number(sigma_deg_m, "sigma_deg_m", 0.0, 1e6, low_open=True, unit="°/m"))
    deadline = begin + time_limit
    common = dict(max_moves=max_moves, time_limit=time_limit, tolerance=tolerance)

    collision = Collision(scene.polygons, scene.area, vehicle, clearance)
    start, goal = scene.local_start, scene.local_goal
    body_area = vehicle.width * vehicle.length
    if scene.area.area < body_area:
        return _infeasible(scene, vehicle, clearance, f"the boundary ({scene.area.area:.3f} m²) is smaller than the "
                           f"{vehicle.name} ({vehicle.length:g} × {vehicle.width:g} m)", begin, **common)
    room = {}
    for which, pose in (("start", start), ("goal", goal)):
        problem = _pose_problem(collision, scene, which, pose, clearance)
        if problem:
            return _infeasible(scene, vehicle, clearance, problem, begin, **common)
        room[which] = collision.pose_clearance(pose.x, pose.y, pose.heading)[0]

    from ffplan.scenes.search import Heuristic, search_schedule

    to_goal = Heuristic(collision, (goal.x, goal.y, goal.heading), vehicle.r_min, clearance)
    if not math.isfinite(float(to_goal.grid_value(np.array([start.x]), np.array([start.y]))[0])):
        return _infeasible(scene, vehicle, clearance, "the goal is enclosed: no way for the vehicle around the "
                           "obstacles from the start to the goal (the rear axle cannot pass between them)", begin,
                           **common)
    to_start = Heuristic(collision, (start.x, start.y, start.heading), vehicle.r_min, clearance)
    accepted: dict[str, Any] = {}

    def accept(segments, kind, resolution, direction) -> bool:
        found = _smooth_and_check(segments, start, goal, collision, vehicle, clearance, sigma, deadline,
                                  resolution.margin)
        if found is None:
            return False
        accepted.update(found, kind=kind, resolution=resolution, direction=direction)
        return True

    solution, expansions, why = search_schedule(
        collision, (start.x, start.y, start.heading),
        (goal.x, goal.y, goal.heading), max_moves=max_moves, deadline=deadline, accept=accept,
        vehicle_length=vehicle.length, clearance=clearance, heuristics={"forward": to_goal, "backward": to_start},
        tighter="backward" if _room_to_move(collision, goal) <= _room_to_move(collision, start) else "forward")
    if solution is None:
        if why == "time":
            reason = f"no plan found within {time_limit:g} s"
        else:
            reason = (f"no plan found: the search ran out of places to go at every resolution within "
                      f"{max_moves} move{'' if max_moves == 1 else 's'} (it is complete only up to its resolution)")
        return _infeasible(scene, vehicle, clearance, reason, begin, expansions=expansions, **common)
    return _answer(scene, vehicle, clearance, accepted, expansions, begin, common, goal)


def _smooth_and_check(segments, start: Pose, goal: Pose, collision: Collision, vehicle: Vehicle, clearance: float,
                      sigma: float, deadline: float, margin: float) -> dict[str, Any] | None:
    """Smooth every move and check the legs (module docstring); the legs and their figures, or None.

    ``margin``: the room the search kept beyond the clearance, which the smoothing may use.
    """
    from ffplan.scenes.smoothing import SHRINKS, moves_of, smooth_move

    wheelbase, max_steer = vehicle.wheelbase, vehicle.max_steer
    moves = moves_of(segments, (start.x, start.y, start.heading), (goal.x, goal.y, goal.heading))
    legs: list[Leg] = []
    leg_moves: list[int] = []
    for number, move in enumerate(moves, start=1):
        label = f"move {number} {'forward' if move.gear > 0 else 'reverse'}"
        done = None
        for shrink in SHRINKS:
            if time.perf_counter() > deadline:
                return None
            candidate = smooth_move(move, wheelbase, max_steer, sigma, shrink, label=label, deviation=margin)
            if candidate is not None and _dense_free(candidate, collision, wheelbase):
                done = candidate
                break
        if done is None:
            return None
        legs.extend(done)
        leg_moves.extend([number] * len(done))
    # exact checks: steering, continuity, clearance
    peaks = [_peak_steer(leg, wheelbase) for leg in legs]
    if max(peaks) > max_steer * (1.0 + 1e-9):
        return None
    ends = [leg.sample(wheelbase, x_frame=np.array([leg.shape.x_start, leg.shape.x_end])).steer for leg in legs]
    continuous = all(abs(float(ends[i][1]) - float(ends[i + 1][0])) <= _CONTINUOUS
                     for i in range(len(legs) - 1) if leg_moves[i] == leg_moves[i + 1])
    kappas = [math.tan(p) / wheelbase for p in peaks]
    found = collision.clearances(legs, kappa_max=kappas, target=clearance)
    if (min(f.lower_bound for f in found) < clearance - _CERTIFIED or min(f.value for f in found) < clearance - _AT_CLEARANCE
            or min(f.value for f in found) <= 0.0):
        return None
    return dict(legs=legs, leg_moves=leg_moves, clearances=found, ends=ends, continuous=continuous, peaks=peaks,
                moves=len(moves))


def _dense_free(legs: list[Leg], collision: Collision, wheelbase: float, spacing: float = 0.05) -> bool:
    """Whether the body keeps the clearance at samples every ``spacing`` m of every leg (a quick check first)."""
    xs, ys, hs = [], [], []
    for leg in legs:
        count = max(2, int(math.ceil(leg.arc_length() / spacing)) + 1)
        x, y, h = leg.poses(np.linspace(leg.shape.x_start, leg.shape.x_end, count))
        xs.append(x)
        ys.append(y)
        hs.append(h)
    return bool(np.all(collision.free(np.concatenate(xs), np.concatenate(ys), np.concatenate(hs))))


def _answer(scene, vehicle, clearance, found, expansions, begin, common, goal) -> ScenePlan:
    legs: list[Leg] = found["legs"]
    moves = found["moves"]
    ox, oy = scene.origin
    info = []
    for leg, move, (a, b), c in zip(legs, found["leg_moves"], found["ends"], found["clearances"]):
        start, end = leg.start_pose, leg.end_pose
        info.append({
            "move": move,
            "gear": "forward" if leg.direction > 0 else "reverse",
            "shape": _shape_name(leg),
            "length": leg.arc_length(),
            "start": _pose_dict(start.x + ox, start.y + oy, start.heading, float(a)),
            "end": _pose_dict(end.x + ox, end.y + oy, end.heading, float(b)),
            "clearance": c.value,
            "closest": c.closest,
        })
    worst = min(found["clearances"], key=lambda c: c.value)
    end = legs[-1].end_pose
    position_error = math.hypot(end.x - goal.x, end.y - goal.y)
    heading_error = abs(math.degrees(float(wrap_angle(end.heading - goal.heading))))
    tolerance = common["tolerance"]
    feasible = position_error <= tolerance[0] and heading_error <= tolerance[1]
    driven = float(sum(i["length"] for i in info))
    reason = (f"{moves} move{'' if moves == 1 else 's'} ({len(legs)} legs, {driven:.2f} m driven, clearance "
              f"{worst.value:.3f} m to {scene.obstacle_name(worst.closest)})" if feasible
              else f"the final pose misses the goal by {position_error:.4f} m / {heading_error:.3f}°, more than the "
                   f"tolerance")
    resolution = found["resolution"]
    search = {"direction": found["direction"], "analytic": found["kind"], "cell": resolution.cell,
              "heading_cells": resolution.headings, "step": resolution.step, "margin": resolution.margin}
    return ScenePlan(scene, vehicle, clearance, feasible, reason, tuple(legs), tuple(found["leg_moves"]), tuple(info),
                     moves, moves - 1, driven, worst.value, worst.closest, position_error, heading_error,
                     found["continuous"], time.perf_counter() - begin, expansions, search=search, **common)

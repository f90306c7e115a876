"""An independent check of scene plans: the footprint, the kinematics and the steering, by its own geometry.

Nothing here uses ffplan's collision, search or smoothing code. It takes a plan's legs (what the plan
says the vehicle drives) and

* places the body rectangle (its own corner arithmetic: −TB ≤ a ≤ L + TF, |l| ≤ W/2) every ``spacing``
  metres of arc length along every leg and asks Shapely whether any body overlaps an obstacle or leaves
  the boundary, and how close it comes (the smallest distance over all samples);
* re-integrates every leg from its start pose by the kinematic model ẋ = u cos θ, ẏ = u sin θ,
  θ̇ = u tan φ / L (classical Runge–Kutta over the distance travelled, u = ±1 per metre, φ read from the
  leg's own steering) and measures how far that lands from the leg's end pose;
* reads the steering at both sides of every joint inside a move (continuity) and its peak.
"""

from __future__ import annotations

import math

import numpy as np
import shapely


def body_corners(vehicle, x, y, h) -> np.ndarray:
    """Corners (n, 4, 2) of the body at poses (1-D arrays): front right, front left, rear left, rear right."""
    x, y, h = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, h))
    front = vehicle.wheelbase + vehicle.front_overhang
    rear = -vehicle.rear_overhang
    half = vehicle.width / 2.0
    a = np.array([front, front, rear, rear])
    l = np.array([-half, half, half, -half])
    c, s = np.cos(h)[:, None], np.sin(h)[:, None]
    return np.stack([x[:, None] + c * a - s * l, y[:, None] + s * a + c * l], axis=-1)


def _uniform_frames(leg, wheelbase: float, spacing: float) -> np.ndarray:
    fine = leg.sample(wheelbase, count=513)
    n = max(2, int(math.ceil(fine.s[-1] / spacing)) + 1)
    xf = np.interp(np.linspace(0.0, fine.s[-1], n), fine.s, fine.x_frame)
    xf[0], xf[-1] = leg.shape.x_start, leg.shape.x_end
    return xf


def footprint(plan, spacing: float = 0.01) -> dict[str, float | bool]:
    """Whether the body stays clear of the obstacles and inside the boundary at every sample, and the least
    distance to any of them (local coordinates of the plan's scene)."""
    scene, vehicle = plan.scene, plan.vehicle
    xs, ys, hs = [], [], []
    for leg in plan.local_legs:
        x, y, h = leg.poses(_uniform_frames(leg, vehicle.wheelbase, spacing))
        xs.append(x)
        ys.append(y)
        hs.append(h)
    bodies = shapely.polygons(body_corners(vehicle, np.concatenate(xs), np.concatenate(ys), np.concatenate(hs)))
    area = shapely.Polygon(scene.local_boundary)
    obstacles = [shapely.Polygon(v) for v in scene.local_obstacles]
    inside = bool(np.all(shapely.covers(area, bodies)))
    hit = False
    least = float(np.min(shapely.distance(bodies, area.exterior)))
    for obstacle in obstacles:
        hit |= bool(np.any(shapely.intersects(bodies, obstacle)))
        least = min(least, float(np.min(shapely.distance(bodies, obstacle))))
    return {"inside": inside, "collides": hit, "least_distance": least}


def reintegration_error(leg, wheelbase: float, step: float = 0.002) -> float:
    """How far (m, and the heading error in radians times 1 m) the kinematic model, driven from the leg's start
    with the leg's steering along its length, ends from the leg's end pose."""
    fine = leg.sample(wheelbase, count=2049)
    length = float(fine.s[-1])
    n = max(2, int(math.ceil(length / step)))
    ds = length / n
    gear = -1.0 if leg.reverse else 1.0

    def steer(s: float) -> float:
        return float(np.interp(s, fine.s, fine.steer))

    def f(state, s):
        _, _, th = state
        phi = steer(s)
        return np.array([gear * math.cos(th), gear * math.sin(th), gear * math.tan(phi) / wheelbase])

    start, end = leg.start_pose, leg.end_pose
    state = np.array([start.x, start.y, start.heading])
    s = 0.0
    for _ in range(n):
        k1 = f(state, s)
        k2 = f(state + 0.5 * ds * k1, s + 0.5 * ds)
        k3 = f(state + 0.5 * ds * k2, s + 0.5 * ds)
        k4 = f(state + ds * k3, s + ds)
        state = state + ds / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        s += ds
    turn = math.remainder(state[2] - end.heading, 2 * math.pi)
    return max(math.hypot(state[0] - end.x, state[1] - end.y), abs(turn))


def steering(plan) -> dict[str, float]:
    """The peak |φ| over all legs (dense samples) and the largest jump of φ at a joint inside a move (rad)."""
    wheelbase = plan.vehicle.wheelbase
    peak, jump = 0.0, 0.0
    ends = []
    for leg in plan.local_legs:
        samples = leg.sample(wheelbase, count=257)
        peak = max(peak, float(np.max(np.abs(samples.steer))))
        ends.append((float(samples.steer[0]), float(samples.steer[-1])))
    for i in range(len(ends) - 1):
        if plan.leg_moves[i] == plan.leg_moves[i + 1]:
            jump = max(jump, abs(ends[i][1] - ends[i + 1][0]))
    return {"peak": peak, "jump": jump}


def check_plan(plan, *, clearance: float | None = None) -> None:
    """Assert everything the oracle can check of a feasible plan (its clearance c by default)."""
    c = plan.clearance if clearance is None else clearance
    assert plan.feasible, plan.reason
    seen = footprint(plan)
    assert seen["inside"], "the body leaves the boundary"
    assert not seen["collides"], "the body overlaps an obstacle"
    # the plan's certified clearance against the oracle's dense minimum (samples only see more, never less)
    assert seen["least_distance"] >= c - 1e-9, (seen["least_distance"], c)
    assert plan.worst_clearance <= seen["least_distance"] + 1e-6, (plan.worst_clearance, seen["least_distance"])
    for leg in plan.local_legs:
        assert reintegration_error(leg, plan.vehicle.wheelbase) <= 1e-3
    steer = steering(plan)
    assert steer["peak"] <= plan.vehicle.max_steer * (1 + 1e-9), math.degrees(steer["peak"])
    assert steer["jump"] <= 1e-6, steer["jump"]
    assert plan.steering_continuous_in_motion is True
    end = plan.local_legs[-1].end_pose
    goal = plan.scene.local_goal
    assert math.hypot(end.x - goal.x, end.y - goal.y) <= plan.tolerance[0]
    assert abs(math.degrees(math.remainder(end.heading - goal.heading, 2 * math.pi))) <= plan.tolerance[1]
    # the moves: gears alternate between moves and are constant within one
    gears = [leg.reverse for leg in plan.local_legs]
    for i in range(len(gears) - 1):
        same_move = plan.leg_moves[i] == plan.leg_moves[i + 1]
        assert (gears[i] == gears[i + 1]) == same_move
    assert plan.moves == len(set(plan.leg_moves)) and plan.gear_changes == plan.moves - 1

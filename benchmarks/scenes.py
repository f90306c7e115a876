"""Scene planning benchmark: ffplan's plan_scene against OMPL's RRTConnect on 20 cases of the vector format.

Sections (``python benchmarks/scenes.py SECTION ...``):

* ``make``: write the cases below as ``benchmarks/scenes/NN_name.csv`` (the parking-benchmark vector
  format: x0, y0, θ0, xf, yf, θf, m, n1 … nm, vertices; poses of the rear-axle midpoint, radians). They are
  this project's own cases, built from the kinds the format is known for (parallel, perpendicular and
  angled slots, redundant obstacles, narrow passages, route choices, far-from-origin coordinates, concave
  obstacles, a large lot), not copies of the public set.
* ``run``: every case with ``plan_scene`` (benchmark-car, clearance 0, 10 s) and with the peer, OMPL
  (``ompl`` on PyPI): ``ReedsSheppStateSpace(R_min)`` with ``RRTConnect``, the same validity check
  (the body polygon against the obstacles and inside the boundary, Shapely), 10 s, the path simplified.
  Both answers are checked by an independent dense oracle (the body every centimetre, Shapely), and
  ffplan's final pose and steering too. Prints one row per case, the medians, and on how many cases ffplan
  is at least as good on each figure.
* ``scale``: planning time against the number of random boxes (10, 100, 1000 in a 100 m × 100 m lot)
  and against the start–goal distance.
* ``street``: ``ffplan.park("car", gap=4.6)`` as a scene, planned again (clearance 0.05).

Run from a normal (non-editable) install with the bench extra: ``pip install ".[bench]"``.
Figures are measured in the same run; the machine's load is printed with them.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
CASES_DIR = HERE / "scenes"

# the benchmark car (vehicles/benchmark-car.yaml)
WHEELBASE, FRONT, REAR, WIDTH, MAX_STEER = 2.8, 0.96, 0.929, 1.942, 0.75
CENTRE = (WHEELBASE + FRONT - REAR) / 2.0  # body centre ahead of the rear axle, m
CAR_LENGTH, CAR_WIDTH = 4.7, 1.95  # the parked cars


# --------------------------------------------------------------------------- geometry of the cases


def rect(cx: float, cy: float, length: float, width: float, angle: float = 0.0) -> list[tuple[float, float]]:
    """A rectangle centred at (cx, cy), ``length`` along ``angle``, counter-clockwise."""
    c, s = math.cos(angle), math.sin(angle)
    out = []
    for a, b in ((0.5, 0.5), (-0.5, 0.5), (-0.5, -0.5), (0.5, -0.5)):
        u, v = a * length, b * width
        out.append((cx + c * u - s * v, cy + s * u + c * v))
    return out


def box(x0: float, y0: float, x1: float, y1: float) -> list[tuple[float, float]]:
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def rear_axle(cx: float, cy: float, heading: float) -> tuple[float, float, float]:
    """The rear-axle midpoint of the benchmark car whose body is centred at (cx, cy)."""
    return cx - CENTRE * math.cos(heading), cy - CENTRE * math.sin(heading), heading


def parallel(gap: float, start: tuple[float, float, float]) -> tuple:
    """Two parked cars with ``gap`` between them along the kerb (y = 0, a pavement below it), the goal centred."""
    y = 0.3 + CAR_WIDTH / 2.0
    obstacles = [rect(-CAR_LENGTH / 2.0, y, CAR_LENGTH, CAR_WIDTH), rect(gap + CAR_LENGTH / 2.0, y, CAR_LENGTH, CAR_WIDTH),
                 box(-15.0, -1.5, gap + 15.0, 0.0)]
    goal = rear_axle(gap / 2.0, 0.3 + WIDTH / 2.0 + 0.004, 0.0)
    return start, goal, obstacles


def bays(angle: float, width: float, depth: float, aisle: float, free: int, count: int = 5,
         nose_in: bool = False, wall: bool = True) -> tuple:
    """A row of bays at ``angle`` to the aisle (the x axis), their fronts on y = 0, cars in all but bay ``free``,
    an aisle ``aisle`` wide up to a wall; the goal centred in the free bay, reversed in unless ``nose_in``."""
    pitch = width / math.sin(angle)  # along the aisle
    depth_axis = -angle  # into the row (down and to the right)
    obstacles = []
    goal = None
    along = depth / 2.0 + 0.05
    for i in range(count):
        # bay i's centre, half its depth into the row from the fronts
        fx = (i - count // 2) * pitch
        cx, cy = fx + along * math.cos(depth_axis), along * math.sin(depth_axis)
        if i == free:
            heading = depth_axis if nose_in else depth_axis + math.pi
            goal = rear_axle(cx, cy, heading)
        else:
            obstacles.append(rect(cx, cy, CAR_LENGTH, CAR_WIDTH, depth_axis))
    span = count * pitch + 12.0
    # the row's back wall and the aisle's far wall
    back = depth * math.sin(angle) + 1.0
    obstacles.append(box(-span / 2.0, -back - 1.0, span / 2.0, -back))
    if wall:
        obstacles.append(box(-span / 2.0, aisle, span / 2.0, aisle + 1.0))
    return goal, obstacles


def transform(case: tuple, dx: float, dy: float, turn: float = 0.0, heading_offset: float = 0.0) -> tuple:
    """The case rotated by ``turn`` about the origin and moved by (dx, dy); headings + ``heading_offset`` (whole
    turns, to write them unnormalised)."""
    start, goal, obstacles = case
    c, s = math.cos(turn), math.sin(turn)

    def point(x, y):
        return dx + c * x - s * y, dy + s * x + c * y

    def pose(p):
        x, y = point(p[0], p[1])
        return x, y, p[2] + turn + heading_offset

    return pose(start), pose(goal), [[point(*v) for v in poly] for poly in obstacles]


def cases() -> dict[str, tuple]:
    """The 20 cases: name → (start, goal, obstacles)."""
    out: dict[str, tuple] = {}
    out["parallel_7m"] = parallel(7.0, (11.0, 3.6, 0.0))
    out["parallel_6m3"] = parallel(6.3, (10.0, 3.7, 0.0))
    out["parallel_5m8"] = parallel(5.8, (9.5, 3.5, 0.0))
    out["parallel_from_behind"] = parallel(6.6, (-9.0, 4.5, 0.35))
    goal, obstacles = bays(math.pi / 2, 2.7, 5.0, 6.5, free=2)
    out["perpendicular_reverse"] = ((-9.0, 3.2, 0.0), goal, obstacles)
    goal, obstacles = bays(math.pi / 2, 2.7, 5.0, 6.5, free=2, nose_in=True)
    out["perpendicular_nose_in"] = ((-9.0, 3.2, 0.0), goal, obstacles)
    goal, obstacles = bays(math.pi / 2, 2.5, 5.0, 5.2, free=2)
    out["perpendicular_tight_aisle"] = ((-8.0, 2.6, 0.0), goal, obstacles)
    goal, obstacles = bays(math.radians(60), 2.6, 5.0, 5.0, free=2, nose_in=True)
    out["angled_60_nose_in"] = ((-10.0, 2.5, 0.0), goal, obstacles)
    goal, obstacles = bays(math.radians(45), 2.6, 5.0, 5.5, free=2)
    out["angled_45_reverse"] = ((12.0, 2.6, math.pi), goal, obstacles)
    # redundant obstacles: the 7 m slot with duplicates, contained copies and far clutter
    start, goal, obstacles = parallel(6.8, (11.0, 3.6, 0.0))
    extra = [list(obstacles[0]), rect(-2.35, 1.275, 2.0, 1.0), rect(9.15, 1.275, 1.0, 0.5)]
    rng = np.random.default_rng(18)
    for _ in range(24):
        cx, cy = rng.uniform(-14, 20), rng.uniform(-7, -2.0)
        extra.append(rect(cx, cy, rng.uniform(0.2, 1.5), rng.uniform(0.2, 1.5), rng.uniform(0, math.pi)))
    out["redundant_obstacles"] = (start, goal, obstacles + extra)
    # a narrow gate: 2.25 m between two walls, approached off its line
    walls = [box(-1.0, -20.0, 1.0, -1.125), box(-1.0, 1.125, 1.0, 20.0)]
    out["narrow_gate"] = ((-8.0, 3.5, 0.4), (7.0, 0.0, 0.0), walls)
    # a narrow corridor with a dog-leg: 2.6 m wide, shifting 3.5 m sideways over a 9 m joint
    corridor = [box(-30.0, -20.0, 13.0, -1.3), box(-30.0, 1.3, 4.0, 30.0), box(4.0, 4.8, 40.0, 30.0),
                box(13.0, -20.0, 40.0, 2.2)]
    out["narrow_corridor"] = ((-8.0, 0.0, 0.0), (19.0, 3.5, 0.0), corridor)
    # route choice: the straight way is a passage 1.7 m wide (narrower than the car); round the block is open
    block = [box(-3.0, -1.0, 3.0, 2.9), box(-3.0, 4.6, 3.0, 30.0)]
    out["route_choice"] = ((-8.0, 3.75, 0.0), (8.0, 3.75, 0.0), block)
    # zig-zag: three walls with openings 4.5 m wide on alternate sides
    zig = [box(-6.0, -30.0, -5.0, 3.5), box(-6.0, 8.0, -5.0, 30.0), box(0.0, -3.5, 1.0, 30.0),
           box(0.0, -30.0, 1.0, -8.0), box(6.0, -30.0, 7.0, 3.5), box(6.0, 8.0, 7.0, 30.0)]
    out["zigzag"] = ((-10.0, -4.0, math.pi / 2), (11.0, 5.5, 0.0), zig)
    # far from the origin: the 6.3 m slot near x = 4.5e9 m
    out["far_origin_parallel"] = transform(parallel(6.3, (10.0, 3.7, 0.0)), 4.5e9, 1234.5)
    # far and turned, headings written unnormalised (−4.1 rad and such)
    goal, obstacles = bays(math.pi / 2, 2.7, 5.0, 6.5, free=2)
    out["far_turned_perpendicular"] = transform(((-9.0, 3.2, 0.0), goal, obstacles), -3.7e6, 8.2e6, turn=2.183,
                                                heading_offset=-2 * math.pi)
    # a concave garage: one U-shaped polygon, reverse in
    inner, depth = 2.9, 5.6
    garage = [(-inner / 2 - 0.3, -depth - 0.3), (inner / 2 + 0.3, -depth - 0.3), (inner / 2 + 0.3, 0.0),
              (inner / 2, 0.0), (inner / 2, -depth), (-inner / 2, -depth), (-inner / 2, 0.0), (-inner / 2 - 0.3, 0.0)]
    out["concave_garage"] = ((-8.0, 3.5, 0.0), rear_axle(0.0, -depth / 2 - 0.2, math.pi / 2), [garage])
    # an L-shaped building, park along its inner side
    ell = [(-10.0, -10.0), (10.0, -10.0), (10.0, -1.0), (-4.0, -1.0), (-4.0, 8.0), (-10.0, 8.0)]
    out["concave_L"] = ((8.0, 3.0, math.pi), rear_axle(-2.6, 2.0, math.pi / 2), [ell])
    # a large lot: three rows of perpendicular bays (35 parked cars) and two pillars; the free bay is in the
    # third row, which faces a second aisle reached round the rows' end
    lot = []
    goal = None
    for row, cy in enumerate((-2.5, 9.0, 14.0)):
        for i in range(12):
            cx = -16.5 + i * 3.0
            if row == 2 and i == 9:
                goal = rear_axle(cx, cy, math.pi / 2)  # reversed in from the second aisle
                continue
            lot.append(rect(cx, cy, CAR_LENGTH, CAR_WIDTH, math.pi / 2))
    lot.append(rect(0.0, 3.25, 0.6, 0.6))  # pillars in the aisles
    lot.append(rect(4.5, 19.8, 0.6, 0.6))
    out["large_lot"] = ((-17.0, 3.25, 0.0), goal, lot)
    # a three-point turn: a dead-end street 6.8 m wide, the goal facing back
    street = [box(-15.0, -1.0, 25.0, 0.0), box(-15.0, 6.8, 25.0, 7.8), box(12.0, 0.0, 13.0, 6.8)]
    out["three_point_turn"] = ((-8.0, 1.6, 0.0), (-6.0, 5.2, math.pi), street)
    return out


def numbers(case: tuple) -> list[float]:
    """The vector format's numbers of a case."""
    (x0, y0, t0), (xf, yf, tf), obstacles = case
    values: list[float] = [x0, y0, t0, xf, yf, tf, len(obstacles)]
    values += [len(p) for p in obstacles]
    for poly in obstacles:
        for x, y in poly:
            values += [x, y]
    return values


def make() -> None:
    CASES_DIR.mkdir(exist_ok=True)
    for old in CASES_DIR.glob("*.csv"):
        old.unlink()
    for i, (name, case) in enumerate(cases().items(), start=1):
        path = CASES_DIR / f"{i:02d}_{name}.csv"
        path.write_text(",".join(repr(float(v)) if not float(v).is_integer() or abs(v) > 1e15 else str(int(v))
                                 for v in numbers(case)) + "\n")
        print(path.relative_to(HERE.parent))


# --------------------------------------------------------------------------- the independent oracle


def _body(x, y, h):
    """Body corners of the benchmark car (own geometry): shape (n, 4, 2)."""
    c, s = np.cos(h)[:, None], np.sin(h)[:, None]
    a = np.array([WHEELBASE + FRONT, WHEELBASE + FRONT, -REAR, -REAR])[None, :]
    l = np.array([-WIDTH / 2, WIDTH / 2, WIDTH / 2, -WIDTH / 2])[None, :]
    return np.stack([x[:, None] + c * a - s * l, y[:, None] + s * a + c * l], axis=-1)


def oracle_poses(scene, x, y, h) -> tuple[bool, float]:
    """(collision-free and inside, smallest distance) of the body at local poses, by Shapely on own polygons."""
    import shapely

    polys = shapely.polygons(_body(np.asarray(x), np.asarray(y), np.asarray(h)))
    obstacles = shapely.union_all([shapely.Polygon(v) for v in scene.local_obstacles]) if scene.local_obstacles else None
    area = shapely.Polygon(scene.local_boundary)
    inside = shapely.covers(area, polys)
    free = ~shapely.intersects(polys, obstacles) if obstacles is not None else np.ones(len(polys), bool)
    d_obs = shapely.distance(polys, obstacles) if obstacles is not None else np.full(len(polys), np.inf)
    d_area = shapely.distance(polys, area.exterior)
    return bool(np.all(inside & free)), float(np.min(np.minimum(d_obs, d_area)))


def oracle_plan(scene, plan) -> dict[str, object]:
    """Dense checks of a feasible ffplan plan: footprint every 1 cm, final pose, steering bound and continuity."""
    xs, ys, hs, steer, moves = [], [], [], [], []
    for leg, move in zip(plan.local_legs, plan.leg_moves):
        fine = leg.sample(WHEELBASE, count=257)
        n = max(2, int(math.ceil(fine.s[-1] / 0.01)) + 1)
        xf = np.interp(np.linspace(0, fine.s[-1], n), fine.s, fine.x_frame)
        part = leg.sample(WHEELBASE, x_frame=xf)
        xs.append(part.x), ys.append(part.y), hs.append(part.heading)
        steer.append(part.steer), moves.append(np.full(part.x.size, move))
    x, y, h = np.concatenate(xs), np.concatenate(ys), np.concatenate(hs)
    ok, dist = oracle_poses(scene, x, y, h)
    goal = scene.local_goal
    jumps = 0.0
    for i in range(len(steer) - 1):
        if moves[i][0] == moves[i + 1][0]:
            jumps = max(jumps, abs(float(steer[i][-1] - steer[i + 1][0])))
    end = plan.local_legs[-1].end_pose
    return {"free": ok, "distance": dist, "position_error": math.hypot(end.x - goal.x, end.y - goal.y),
            "heading_error_deg": abs(math.degrees(math.remainder(end.heading - goal.heading, 2 * math.pi))),
            "peak_steer": float(max(np.abs(s).max() for s in steer)), "steer_jump": jumps}


# --------------------------------------------------------------------------- the peer


def ompl_plan(scene, time_limit: float, resolution: float | None = None) -> dict[str, object]:
    """OMPL RRTConnect in a ReedsSheppStateSpace(R_min) with the body-polygon validity check (Shapely).

    ``resolution``: the motions' validity checked every this many metres (None: OMPL's default, 1 % of the
    space's extent, which can step over a corner of an obstacle).
    """
    import shapely
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    radius = WHEELBASE / math.tan(MAX_STEER)
    space = ob.ReedsSheppStateSpace(radius)
    x0, y0, x1, y1 = scene.area.bounds
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, x0)
    bounds.setLow(1, y0)
    bounds.setHigh(0, x1)
    bounds.setHigh(1, y1)
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)
    obstacles = shapely.union_all([shapely.Polygon(v) for v in scene.local_obstacles]) if scene.local_obstacles else None
    area = shapely.Polygon(scene.local_boundary)
    if obstacles is not None:
        shapely.prepare(obstacles)
    shapely.prepare(area)
    a = np.array([WHEELBASE + FRONT, WHEELBASE + FRONT, -REAR, -REAR])
    l = np.array([-WIDTH / 2, WIDTH / 2, WIDTH / 2, -WIDTH / 2])

    def valid(state) -> bool:
        x, y, h = state.getX(), state.getY(), state.getYaw()
        c, s = math.cos(h), math.sin(h)
        body = shapely.Polygon(np.stack([x + c * a - s * l, y + s * a + c * l], axis=-1))
        return bool(area.covers(body) and (obstacles is None or not obstacles.intersects(body)))

    setup.setStateValidityChecker(valid)
    if resolution is not None:
        setup.getSpaceInformation().setStateValidityCheckingResolution(resolution / space.getMaximumExtent())
    start, goal = space.allocState(), space.allocState()
    for state, pose in ((start, scene.local_start), (goal, scene.local_goal)):
        state.setX(pose.x)
        state.setY(pose.y)
        state.setYaw(math.remainder(pose.heading, 2 * math.pi) if pose.heading < math.pi else -math.pi)  # [-π, π)
    setup.setStartAndGoalStates(start, goal)
    setup.setPlanner(og.RRTConnect(setup.getSpaceInformation()))
    begin = time.perf_counter()
    setup.solve(time_limit)
    elapsed = time.perf_counter() - begin
    if not setup.haveExactSolutionPath():
        return {"solved": False, "time": elapsed}
    found = setup.getLastPlanComputationTime()
    setup.simplifySolution()
    path = setup.getSolutionPath()
    length = path.length()
    path.interpolate(max(2, int(math.ceil(length / 0.01)) + 1))
    n = path.getStateCount()
    xs = np.array([path.getState(i).getX() for i in range(n)])
    ys = np.array([path.getState(i).getY() for i in range(n)])
    hs = np.array([path.getState(i).getYaw() for i in range(n)])
    step = np.diff(xs) * np.cos(hs[:-1]) + np.diff(ys) * np.sin(hs[:-1])
    gears = np.sign(step[np.abs(step) > 1e-9])
    changes = int(np.count_nonzero(gears[1:] != gears[:-1]))
    free, _ = oracle_poses(scene, xs, ys, hs)
    return {"solved": True, "time": found, "distance": length, "gear_changes": changes, "free": free}


# --------------------------------------------------------------------------- sections


def _load():
    from ffplan.scenes import read_scene

    return [(p.stem, read_scene(p)) for p in sorted(CASES_DIR.glob("*.csv"))]


def _warm_up() -> None:
    """Imports and first-call costs of both planners, outside the timings (each process pays them once)."""
    import scipy.ndimage  # noqa: F401  (the distance grid, built only in harder scenes)
    import scipy.sparse.csgraph  # noqa: F401

    from ffplan.scenes import Scene, plan_scene

    plan_scene(Scene((0.0, 0.0, 0.0), (6.0, 1.0, 0.3), [[[2, 3], [4, 3], [4, 5]]]), "benchmark-car", clearance=0.0)
    import ompl.base  # noqa: F401
    import ompl.geometric  # noqa: F401


def run(args) -> None:
    from ffplan.scenes import plan_scene

    _warm_up()
    loaded = _load()
    if args.cases:
        loaded = [(n, s) for n, s in loaded if any(c in n for c in args.cases)]
    checked = "OMPL's default" if args.peer_resolution is None else f"every {args.peer_resolution:g} m"
    print(f"load average before: {os.getloadavg()[0]:.2f}; time limit {args.time_limit:g} s per case per planner; "
          f"OMPL's motions checked at {checked}")
    header = (f"{'case':28s} | {'ffplan':>6s} {'time s':>7s} {'dist m':>7s} {'gears':>5s} {'clear m':>7s} {'ok':>3s} "
              f"| {'ompl':>5s} {'time s':>7s} {'dist m':>7s} {'gears':>5s} {'ok':>3s}")
    print(header)
    print("-" * len(header))
    rows = []
    for name, scene in loaded:
        plan = plan_scene(scene, "benchmark-car", clearance=0.0, time_limit=args.time_limit)
        ours = {"solved": plan.feasible, "time": plan.planning_time_s}
        if plan.feasible:
            check = oracle_plan(scene, plan)
            good = (check["free"] and check["position_error"] <= 0.01 and check["heading_error_deg"] <= 0.5
                    and check["peak_steer"] <= MAX_STEER * (1 + 1e-9) and check["steer_jump"] <= 1e-6
                    and plan.steering_continuous_in_motion)
            ours.update(distance=plan.driven_distance, gear_changes=plan.gear_changes, clearance=plan.worst_clearance,
                        ok=good)
        peer = (ompl_plan(scene, args.time_limit, args.peer_resolution) if not args.no_peer
                else {"solved": False, "time": math.nan})
        rows.append((name, ours, peer))

        def cell(d, key, fmt):
            return format(d[key], fmt) if key in d else "-"

        print(f"{name:28s} | {('yes' if ours['solved'] else 'NO'):>6s} {ours['time']:7.3f} {cell(ours, 'distance', '7.2f'):>7s} "
              f"{cell(ours, 'gear_changes', '5d'):>5s} {cell(ours, 'clearance', '7.3f'):>7s} "
              f"{('yes' if ours.get('ok') else '-') if ours['solved'] else '-':>3s} "
              f"| {('yes' if peer['solved'] else 'NO'):>5s} {peer['time']:7.3f} {cell(peer, 'distance', '7.2f'):>7s} "
              f"{cell(peer, 'gear_changes', '5d'):>5s} {('yes' if peer.get('free') else 'no') if peer['solved'] else '-':>3s}",
              flush=True)
    print("-" * len(header))
    solved_ours = sum(1 for _, o, _ in rows if o["solved"])
    solved_peer = sum(1 for _, _, p in rows if p["solved"])
    checked = sum(1 for _, o, _ in rows if o.get("ok"))
    med_ours = statistics.median(o["time"] for _, o, _ in rows)
    med_peer = statistics.median(p["time"] if p["solved"] else args.time_limit for _, _, p in rows)
    both = [(o, p) for _, o, p in rows if o["solved"] and p["solved"]]
    dist_ok = sum(1 for o, p in both if o["distance"] <= p["distance"] + 1e-9)
    gear_ok = sum(1 for o, p in both if o["gear_changes"] <= p["gear_changes"])
    print(f"solved: ffplan {solved_ours}/{len(rows)} (all checks passed: {checked}), OMPL {solved_peer}/{len(rows)} "
          f"(dense-oracle collision-free: {sum(1 for _, _, p in rows if p.get('free'))})")
    print(f"median planning time: ffplan {med_ours:.3f} s, OMPL {med_peer:.3f} s (time to first solution; an "
          f"unsolved case counts as the limit)")
    print(f"cases both solved: {len(both)}; ffplan's driven distance <= OMPL's on {dist_ok}, gear changes <= on "
          f"{gear_ok}; wins counted over the cases both solved")
    print(f"median driven distance (both solved): ffplan {statistics.median([o['distance'] for o, _ in both]) if both else math.nan:.2f} m, "
          f"OMPL {statistics.median([p['distance'] for _, p in both]) if both else math.nan:.2f} m; median gear changes: "
          f"ffplan {statistics.median([o['gear_changes'] for o, _ in both]) if both else math.nan}, "
          f"OMPL {statistics.median([p['gear_changes'] for _, p in both]) if both else math.nan}")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


def scale(args) -> None:
    from ffplan.scenes import Scene, plan_scene

    _warm_up()
    rng = np.random.default_rng(7)
    print(f"load average: {os.getloadavg()[0]:.2f}")
    print("planning time against the number of random boxes (sides 0.5-2 m) in a 100 m x 100 m "
          "lot, start (-40, -40) to goal (40, 40):")
    print(f"{'boxes':>6s} {'repeat':>6s} {'feasible':>8s} {'time s':>8s} {'expansions':>10s} {'driven m':>9s} "
          f"{'setup s':>8s}  (setup: the collision grid and the two heuristic grids, timed alone)")
    for count in (10, 100, 1000):
        for repeat in range(args.repeat):
            boxes = []
            while len(boxes) < count:
                cx, cy = rng.uniform(-50, 50, 2)
                if math.hypot(cx + 40, cy + 40) < 6 or math.hypot(cx - 40, cy - 40) < 6:
                    continue
                w, h = rng.uniform(0.5, 2.0, 2)
                boxes.append(rect(cx, cy, w, h, rng.uniform(0, math.pi)))
            scene = Scene((-40.0, -40.0, 0.0), (40.0, 40.0, 0.0), boxes, box(-50, -50, 50, 50))
            plan = plan_scene(scene, "benchmark-car", clearance=0.0, time_limit=args.time_limit)
            print(f"{count:6d} {repeat + 1:6d} {str(plan.feasible):>8s} {plan.planning_time_s:8.3f} {plan.expansions:10d} "
                  f"{plan.driven_distance or math.nan:9.2f} {_setup_time(scene):8.3f}", flush=True)
    print("planning time against the start-goal distance (100 random boxes fixed, goal moved along the diagonal):")
    boxes = []
    while len(boxes) < 100:
        cx, cy = rng.uniform(-50, 50, 2)
        if abs(cx - cy) < 8:  # keep the diagonal corridor open enough to compare distances
            continue
        w, h = rng.uniform(0.5, 2.0, 2)
        boxes.append(rect(cx, cy, w, h, rng.uniform(0, math.pi)))
    print(f"{'distance m':>10s} {'feasible':>8s} {'time s':>8s} {'expansions':>10s} {'driven m':>9s}")
    for d in (10, 20, 40, 80, 120):
        g = -40.0 + d / math.sqrt(2.0)
        scene = Scene((-40.0, -40.0, math.pi / 4), (g, g, math.pi / 4), boxes, box(-50, -50, 50, 50))
        plan = plan_scene(scene, "benchmark-car", clearance=0.0, time_limit=args.time_limit)
        print(f"{d:10.0f} {str(plan.feasible):>8s} {plan.planning_time_s:8.3f} {plan.expansions:10d} "
              f"{plan.driven_distance or math.nan:9.2f}", flush=True)


def _setup_time(scene) -> float:
    """Seconds to build what a search needs before its first node: the distance grid and both heuristics."""
    from ffplan.profiles import resolve_vehicle
    from ffplan.scenes.collision import Collision
    from ffplan.scenes.search import Heuristic

    car = resolve_vehicle("benchmark-car")
    begin = time.perf_counter()
    collision = Collision(scene.polygons, scene.area, car, 0.0)
    collision.build_grid()
    for pose in (scene.local_start, scene.local_goal):
        Heuristic(collision, (pose.x, pose.y, pose.heading), car.r_min, 0.0)
    return time.perf_counter() - begin


def street(args) -> None:
    import ffplan
    from ffplan.scenes import plan_scene, street_scene

    park = ffplan.park("car", gap=4.6)
    scene = street_scene(park)
    plan = plan_scene(scene, time_limit=args.time_limit)
    print(f"park: {park!r}")
    print(f"scene: {scene!r}, clearance {scene.clearance}")
    print(f"plan_scene: {plan!r}; moves {plan.moves} (park {park.moves}); worst clearance {plan.worst_clearance}; "
          f"planning time {plan.planning_time_s:.2f} s; {plan.reason}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="section", required=True)
    sub.add_parser("make")
    r = sub.add_parser("run")
    r.add_argument("cases", nargs="*")
    r.add_argument("--time-limit", type=float, default=10.0)
    r.add_argument("--no-peer", action="store_true")
    r.add_argument("--peer-resolution", type=float, default=None,
                   help="check OMPL's motions every this many metres (default: OMPL's own, 1%% of the extent)")
    s = sub.add_parser("scale")
    s.add_argument("--time-limit", type=float, default=10.0)
    s.add_argument("--repeat", type=int, default=3)
    t = sub.add_parser("street")
    t.add_argument("--time-limit", type=float, default=10.0)
    args = parser.parse_args(argv)
    {"make": lambda a: make(), "run": run, "scale": scale, "street": street}[args.section](args)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Planning in scenes: feasible answers pass the independent oracle; blocked ones say what blocks; bad arguments
name the argument; the answer's JSON, CSV, trajectory and picture."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import ffplan
from ffplan.errors import FieldError
from ffplan.scenes import Scene, plan_scene, street_scene

import oracle

pytestmark = pytest.mark.oracle
CAR = ffplan.vehicle("benchmark-car")


def box(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def slot_scene(gap=7.0, **kw):
    """A parallel slot between two parked cars, kerb below, the car in the lane ahead."""
    y = 0.3 + 0.975
    obstacles = [[[-4.7, y - 0.975], [0, y - 0.975], [0, y + 0.975], [-4.7, y + 0.975]],
                 [[gap, y - 0.975], [gap + 4.7, y - 0.975], [gap + 4.7, y + 0.975], [gap, y + 0.975]],
                 box(-15, -1.5, gap + 15, 0)]
    centre = (CAR.wheelbase + CAR.front_overhang - CAR.rear_overhang) / 2
    return Scene((gap + 4.0, 3.6, 0.0), (gap / 2 - centre, 0.3 + CAR.width / 2 + 0.004, 0.0), obstacles, **kw)


@pytest.fixture(scope="module")
def slot_plan():
    return plan_scene(slot_scene(), CAR, clearance=0.0, time_limit=20)


def test_parallel_slot_passes_the_oracle(slot_plan):
    plan = slot_plan
    oracle.check_plan(plan)
    assert plan.moves <= 3 and plan.gear_changes == plan.moves - 1
    assert plan.final_position_error <= 1e-6 and plan.final_heading_error_deg <= 1e-6
    assert plan.expansions >= 0 and plan.planning_time_s > 0


def test_straight_ahead_is_one_forward_move():
    scene = Scene((0.0, 0.0, 0.0), (14.0, 0.0, 0.0), [box(5, 1.6, 7, 4), box(5, -4, 7, -1.6)])
    plan = plan_scene(scene, CAR, clearance=0.2, time_limit=20)
    oracle.check_plan(plan)
    assert plan.moves == 1 and all(leg["gear"] == "forward" for leg in plan.legs_info)
    assert plan.driven_distance == pytest.approx(14.0, abs=0.5)
    assert plan.worst_clearance >= 0.2


def test_clearance_is_kept_at_every_value():
    for c in (0.0, 0.15):
        plan = plan_scene(slot_scene(gap=7.5), CAR, clearance=c, time_limit=20)
        oracle.check_plan(plan, clearance=c)


def test_json_is_the_contract(slot_plan):
    d = slot_plan.as_dict()
    for key in ("feasible", "reason", "moves", "gear_changes", "legs", "driven_distance", "worst_clearance",
                "closest", "final_position_error", "final_heading_error_deg", "steering_continuous_in_motion",
                "planning_time_s", "expansions", "vehicle", "clearance"):
        assert key in d, key
    assert d["vehicle"] == "benchmark-car" and d["feasible"] is True and d["steering_continuous_in_motion"] is True
    for leg in d["legs"]:
        assert set(leg) == {"move", "gear", "shape", "length", "start", "end", "clearance", "closest"}
        assert set(leg["start"]) == {"x", "y", "heading_deg", "steer_deg"}
        assert leg["shape"] in ("arc", "straight", "quintic") and leg["gear"] in ("forward", "reverse")
        assert leg["closest"] in (0, 1, 2, "boundary")
    assert d["worst_clearance"] == min(leg["clearance"] for leg in d["legs"])
    assert d["driven_distance"] == pytest.approx(sum(leg["length"] for leg in d["legs"]), rel=1e-12)
    json.dumps(d, allow_nan=False)  # plain JSON


def test_csv_columns_samples_two_centimetres_apart_in_scene_coordinates():
    scene = slot_scene()
    far = Scene(*(((p.x + 4.5e9, p.y - 7.0, p.heading + 2 * math.pi)) for p in (scene.start, scene.goal)),
                [[[x + 4.5e9, y - 7.0] for x, y in o.vertices] for o in scene.obstacles])
    plan = plan_scene(far, CAR, clearance=0.0, time_limit=20)
    oracle.check_plan(plan)
    cols = plan.columns()
    from ffplan.output import ROUTE_COLUMNS

    assert tuple(cols) == ROUTE_COLUMNS
    ds = np.diff(cols["s"])
    assert np.all(ds <= 0.02 + 1e-12) and np.all(ds >= 0)
    assert cols["x"][0] == pytest.approx(far.start.x, abs=1e-5) and cols["y"][-1] == pytest.approx(far.goal.y, abs=1e-5)
    assert abs(cols["x"][-1] - far.goal.x) <= 0.01
    # the corners are the body's, in the scene's coordinates
    length = np.hypot(cols["front_left_x"] - cols["rear_left_x"], cols["front_left_y"] - cols["rear_left_y"])
    np.testing.assert_allclose(length, CAR.length, atol=2e-5)  # µm coordinates near 4.5e9 m


def test_trajectory_and_motion(slot_plan):
    trajectory = slot_plan.trajectory
    assert trajectory.gear_changes == slot_plan.gear_changes
    assert float(trajectory.s[-1]) == pytest.approx(slot_plan.driven_distance, rel=1e-6)
    assert trajectory.summary()["steer_jump_in_motion_deg"] == 0.0
    slow = slot_plan.with_motion(speed=0.5)
    assert slow.trajectory.duration > trajectory.duration


def test_plot_returns_the_figure_or_the_axes(slot_plan):
    import matplotlib

    matplotlib.use("Agg")
    figure = slot_plan.plot()
    assert figure.axes and figure.axes[0].get_lines()
    ax = figure.axes[0]
    assert slot_plan.plot(ax) is ax
    assert slot_plan.scene.plot(ax) is ax
    import matplotlib.pyplot as plt

    plt.close("all")


# --------------------------------------------------------------------------- answers that block


def test_start_in_collision_is_an_answer_naming_the_obstacle():
    scene = Scene((0.0, 0.0, 0.0), (12.0, 0.0, 0.0), [box(2, -0.5, 3, 0.5)])
    plan = plan_scene(scene, CAR, clearance=0.0)
    assert not plan.feasible and plan.reason == "the start pose's body overlaps obstacles[0]"
    assert plan.as_dict()["moves"] is None and plan.route is None and plan.trajectory is None


def test_goal_near_an_obstacle_within_the_clearance():
    scene = Scene((0.0, 0.0, 0.0), (12.0, 0.0, 0.0), [{"name": "pillar", "vertices": box(16.0, 0.0, 17.0, 1.0)}])
    plan = plan_scene(scene, CAR, clearance=0.5)
    assert not plan.feasible
    assert plan.reason.startswith("the goal pose's body comes within 0.2") and "obstacles[0] (pillar)" in plan.reason


def test_goal_outside_the_boundary_and_a_boundary_smaller_than_the_car():
    scene = Scene((0.0, 0.0, 0.0), (12.0, 0.0, 0.0), [], box(-2, -2, 14, 2))
    plan = plan_scene(scene, CAR, clearance=0.0)
    assert not plan.feasible and plan.reason == "the goal pose's body leaves the boundary (the drivable area)"
    tiny = Scene((0.0, 0.0, 0.0), (0.5, 0.0, 0.0), [], box(-1, -1, 2, 1))
    plan = plan_scene(tiny, CAR, clearance=0.0)
    assert not plan.feasible and plan.reason.startswith("the boundary (6.000 m²) is smaller than the benchmark-car")


def test_goal_enclosed_is_found_without_searching():
    ring = [box(10, -4, 22, -3), box(10, 3, 22, 4), box(10, -4, 11, 4), box(21, -4, 22, 4)]
    scene = Scene((0.0, 0.0, 0.0), (14.0, 0.0, 0.0), ring)
    plan = plan_scene(scene, CAR, clearance=0.0, time_limit=10)
    assert not plan.feasible and plan.reason.startswith("the goal is enclosed")
    assert plan.expansions == 0


def test_time_limit_gives_an_answer():
    plan = plan_scene(slot_scene(gap=5.9), CAR, clearance=0.0, time_limit=1e-6)
    assert not plan.feasible and plan.reason == "no plan found within 1e-06 s"


def test_a_move_limit_the_scene_needs_more_than():
    # a goal behind the start, facing the same way: no single forward or reverse move turns that round
    scene = Scene((0.0, 0.0, 0.0), (0.0, 0.0, math.pi), [box(-12, 3.2, 12, 4), box(-12, -4, 12, -3.2)])
    plan = plan_scene(scene, CAR, clearance=0.0, max_moves=1, time_limit=3)
    assert not plan.feasible


# --------------------------------------------------------------------------- arguments


@pytest.mark.parametrize("kw, words", [
    (dict(vehicle=3), r"field 'vehicle': must be a Vehicle"),
    (dict(vehicle="bus"), r"field 'vehicle': no vehicle 'bus'"),
    (dict(clearance=-0.1), r"field 'clearance': must be at least 0"),
    (dict(clearance=math.nan), r"field 'clearance'"),
    (dict(clearance="0.1"), r"field 'clearance': must be a number"),
    (dict(max_moves=0), r"field 'max_moves'"),
    (dict(max_moves=1.5), r"field 'max_moves'"),
    (dict(max_moves=True), r"field 'max_moves'"),
    (dict(time_limit=0), r"field 'time_limit': must be above 0"),
    (dict(time_limit=math.inf), r"field 'time_limit'"),
    (dict(tolerance=(0.01,)), r"field 'tolerance'"),
    (dict(tolerance=(0.0, 0.5)), r"field 'tolerance'"),
    (dict(sigma_deg_m=-1), r"field 'sigma_deg_m'"),
])
def test_bad_arguments_name_the_argument(kw, words):
    with pytest.raises(FieldError, match=words):
        plan_scene(slot_scene(), **kw)


def test_scene_argument_may_be_a_file_or_mapping(tmp_path):
    with pytest.raises(FieldError, match=r"field 'scene'"):
        plan_scene(42)
    data = {"start": {"x": 0, "y": 0, "heading_deg": 0}, "goal": {"x": 12, "y": 0, "heading_deg": 0}, "obstacles": []}
    plan = plan_scene(data, "car", clearance=0.1)
    assert plan.feasible and plan.vehicle.name == "car" and plan.moves == 1


# --------------------------------------------------------------------------- the street as a scene


@pytest.mark.slow
def test_a_park_planned_again_as_a_scene_keeps_its_clearance():
    park = ffplan.park("car", gap=6.2, kerb=0.3)
    scene = street_scene(park)
    plan = plan_scene(scene, time_limit=60)
    oracle.check_plan(plan, clearance=park.clearance)
    assert plan.moves <= 3


def test_the_docstring_example_runs():
    import doctest

    import ffplan.scenes

    result = doctest.testmod(ffplan.scenes, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0

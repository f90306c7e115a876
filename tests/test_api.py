"""The public API (``import ffplan``): lazy imports, plans as the commands' JSON, reprs, the registry, doctests."""

from __future__ import annotations

import doctest
import importlib
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import ffplan
from ffplan.output import dumps_json


def _json(plan) -> object:
    """The plan's as_dict as the command line would print it."""
    return json.loads(dumps_json(plan.as_dict()))


# --------------------------------------------------------------------------- lazy imports

HEAVY = ("typer", "rich", "matplotlib")


def _loaded_after(code: str) -> list[str]:
    script = code + "\nimport sys\nprint(' '.join(sorted({m.split('.')[0] for m in sys.modules})))"
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""
    return done.stdout.split()


def test_import_ffplan_loads_no_command_line_and_no_plotting():
    loaded = _loaded_after("import ffplan")
    assert not [m for m in HEAVY if m in loaded]
    assert "numpy" not in loaded  # the facade is resolved on first use


def test_planning_a_park_and_its_json_load_no_command_line_and_no_plotting():
    loaded = _loaded_after(
        "import ffplan, json\n"
        "plan = ffplan.park('car', gap=6.2, kerb=0.3)\n"
        "assert plan.feasible and plan.trajectory.duration > 0\n"
        "json.dumps(plan.as_dict(), default=float)\n"
        "ffplan.x_min('truck', curve='cubic', offset=[2.0, 3.0])\n")
    assert not [m for m in HEAVY if m in loaded]


def test_batch_runs_without_the_command_line():
    loaded = _loaded_after(
        "import ffplan, sys\n"
        "answers = ffplan.run_jobs({'command': ['park', 'moveoff'], 'gap': ['6.2', ''], 'speed': ['0.8', '1.2']})\n"
        "assert list(answers.columns()['status']) == ['ok', 'ok'], answers.columns()\n"
        "assert not [m for m in sys.modules if m.startswith('ffplan.cli')]\n")
    assert not [m for m in HEAVY if m in loaded]


def test_the_submodules_named_like_facade_functions_do_not_hide_them():
    import ffplan.trajectory
    import ffplan.vehicle  # noqa: F401 (binding the submodule must leave the function in place)
    from ffplan.trajectory import Trajectory
    from ffplan.vehicle import Vehicle

    assert callable(ffplan.vehicle) and ffplan.vehicle("car").__class__ is Vehicle
    assert isinstance(ffplan.trajectory(ffplan.park("car", gap=6.2)), Trajectory)


def test_an_unknown_attribute_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        ffplan.nothing  # noqa: B018


# --------------------------------------------------------------------------- as_dict is the command's --json

CASES = [
    ("park", dict(gap=6.2), ["--gap", "6.2"]),
    ("park", dict(gap=5.4, kerb=0.25, clearance=0.1, curve="quintic", speed=0.8, steer_rate_deg_s=float("inf")),
     ["--gap", "5.4", "--kerb", "0.25", "--clearance", "0.1", "--curve", "quintic", "--speed", "0.8",
      "--steer-rate", "inf"]),
    ("park", dict(gap=4.0), ["--gap", "4.0"]),  # infeasible: the same answer, exit 1
    ("park", dict(vehicle="truck", gap=14.0, parked_vehicle="car", max_steer_deg=35),
     ["--vehicle", "truck", "--gap", "14", "--parked-vehicle", "car", "--max-steer", "35"]),
    ("moveoff", dict(), []),
    ("moveoff", dict(space_ahead=1.8, space_behind=0.5, kerb=0.2, accel=float("inf")),
     ["--space-ahead", "1.8", "--space-behind", "0.5", "--kerb", "0.2", "--accel", "inf"]),
    ("lanechange", dict(speed=25), ["--speed", "25"]),
    ("lanechange", dict(speed=12, lane_width=3.0, max_lat_accel=float("inf"), curve="cubic"),
     ["--speed", "12", "--lane-width", "3", "--max-lat-accel", "inf", "--curve", "cubic"]),
    ("overtake", dict(obstacle_length=4.5), ["--obstacle-length", "4.5"]),
    ("overtake", dict(obstacle_length=4.5, speed=25, obstacle_speed=20),
     ["--obstacle-length", "4.5", "--speed", "25", "--obstacle-speed", "20"]),
    ("shift", dict(offset=1.0, space_ahead=3.0), ["--offset", "1", "--space-ahead", "3"]),
    ("shift", dict(offset=1.0, space_ahead=0.2), ["--offset", "1", "--space-ahead", "0.2"]),
    ("connect", dict(start="0,0,0", goal="12,3,20"), ["--from", "0,0,0", "--to", "12,3,20"]),
    ("connect", dict(start=(0, 0, 0, 5), goal=(10, 2, 10, -5), reverse=True),
     ["--from", "0,0,0,5", "--to", "10,2,10,-5", "--reverse"]),
]


@pytest.mark.parametrize("name,kwargs,args", CASES, ids=[f"{c[0]}-{i}" for i, c in enumerate(CASES)])
def test_as_dict_is_the_commands_json(ffplan, name, kwargs, args):
    import ffplan as lib

    run = ffplan(name, *args, "--json")
    plan = getattr(lib, name)(**kwargs)
    assert run.code == (0 if plan.feasible else 1), run.err
    assert _json(plan) == json.loads(run.out)


@pytest.mark.parametrize("kwargs,args", [
    (dict(curve="quintic"), ["--curve", "quintic"]),
    (dict(vehicle="truck", curve="cubic", offset=3.0), ["--vehicle", "truck", "--curve", "cubic", "--offset", "3"]),
    (dict(curve="cosine", max_steer_deg=30), ["--curve", "cosine", "--max-steer", "30"]),
])
def test_x_min_as_dict_is_the_xmin_commands_json(ffplan, kwargs, args):
    import ffplan as lib

    run = ffplan("xmin", *args, "--json")
    assert run.code == 0, run.err
    assert [_json(lib.x_min(**kwargs))] == json.loads(run.out)


# --------------------------------------------------------------------------- x_min over arrays

def test_x_min_over_arrays_is_the_scalar_one_element_by_element():
    car = ffplan.vehicle("car")
    offsets = np.array([0.5, 1.2, 2.4, 3.5, 7.0])
    for curve in ("quintic", "cubic", "cosine", "triangular"):
        values = ffplan.x_min(car, curve=curve, offset=offsets)
        assert values.shape == offsets.shape
        for y, value in zip(offsets, values):
            assert value == pytest.approx(ffplan.x_min(car, curve=curve, offset=float(y)).x_min, rel=1e-13)
    steer = np.array([[20.0], [30.0], [40.0]])  # broadcasts against the offsets: shape (3, 5)
    grid = ffplan.x_min(car, curve="cubic", offset=offsets, max_steer_deg=steer)
    assert grid.shape == (3, 5)
    # eq. 22: X_min = √(6LY / tan φmax), in closed form
    expected = np.sqrt(6 * car.wheelbase * offsets / np.tan(np.radians(steer)))
    assert grid == pytest.approx(expected, rel=1e-12)


def test_the_steering_at_x_min_is_the_limit():
    from ffplan.curves import ParallelTransfer
    from ffplan.steering import peak_steer

    car = ffplan.vehicle("car")
    result = ffplan.x_min(car, curve="quintic", offset=2.0)
    peak = peak_steer(ParallelTransfer(result.curve, result.x_min, 2.0), car.wheelbase)
    assert math.degrees(abs(peak.steer)) == pytest.approx(car.max_steer_deg, rel=1e-9)
    assert float(result) == result.x_min


# --------------------------------------------------------------------------- reprs and the plan protocol

PLANS = [
    ("park", dict(gap=6.2), "ParkPlan(car, gap 6.20 m: feasible, cosine X 5.82 m, start 0.89 m)"),
    ("park", dict(gap=5.0, max_moves=1), "ParkPlan(car, gap 5.00 m: infeasible: gap 5.00 m is 0.37 m short"),
    ("park", dict(gap=5.0), "ParkPlan(car, gap 5.00 m: feasible in 2 moves"),
    ("moveoff", dict(), "MoveOffPlan(car: feasible, quintic X 5.94 m, needs 1.68 m ahead)"),
    ("moveoff", dict(space_ahead=0.5), "MoveOffPlan(car, 0.50 m ahead: infeasible: space ahead 0.50 m"),
    # more moves: the moves, not the one-move curve that did not fit
    ("moveoff", dict(space_ahead=0.5, space_behind=1.0), "MoveOffPlan(car, 0.50 m ahead: feasible in 2 moves, 4 legs"),
    ("moveoff", dict(vehicle="truck", space_ahead=0.5, space_behind=5.0, kerb=0.4),
     "MoveOffPlan(truck, 0.50 m ahead: feasible in 2 moves, 4 legs, 19.05 m driven)"),
    ("lanechange", dict(speed=20), "LaneChangePlan(car at 20 m/s, lane 3.50 m: feasible, quintic X 63.47 m"),
    ("overtake", dict(obstacle_length=4.5), "OvertakePlan(car at 10 m/s passing a 4.50 m obstacle: feasible, X 31.59 m"),
    ("shift", dict(offset=1.0, space_ahead=3.0), "ShiftPlan(car, offset 1.00 m: feasible, forward-reverse"),
    ("connect", dict(start="0,0,0", goal="12,3,20"), "ConnectPlan(car (0, 0, 0°) → (12, 3, 20°): feasible, cubic"),
]


@pytest.mark.parametrize("name,kwargs,start", PLANS, ids=[f"{p[0]}-{i}" for i, p in enumerate(PLANS)])
def test_a_plan_reads_in_one_line_with_its_answer(name, kwargs, start):
    plan = getattr(ffplan, name)(**kwargs)
    text = repr(plan)
    assert "\n" not in text and text.startswith(start), text
    assert len(text) < 300
    if not plan.feasible:
        assert plan.reason in text


@pytest.mark.parametrize("name,kwargs,_", PLANS, ids=[f"{p[0]}-{i}" for i, p in enumerate(PLANS)])
def test_every_plan_follows_the_protocol(name, kwargs, _):
    from ffplan.manoeuvres.registry import get
    from ffplan.results import Plan
    from ffplan.route import Route

    plan = getattr(ffplan, name)(**kwargs)
    assert isinstance(plan, Plan)
    assert isinstance(plan, get(name).result_type)
    assert isinstance(plan.feasible, bool) and isinstance(plan.reason, str)
    assert isinstance(plan.route, Route) and plan.route.legs
    data = plan.as_dict()
    assert data["feasible"] is plan.feasible and data["reason"] == plan.reason
    assert data["duration"] == pytest.approx(plan.trajectory.duration)


def test_park_and_moveoff_carry_their_trajectory_with_the_limits_given():
    plan = ffplan.park("car", gap=6.2)
    slow = ffplan.park("car", gap=6.2, speed=0.5)
    assert plan.trajectory is plan.trajectory  # computed once
    assert plan.trajectory.summary()["speed_limit"] == 1.0
    assert slow.trajectory.summary()["speed_limit"] == 0.5
    assert slow.trajectory.duration > plan.trajectory.duration
    assert ffplan.trajectory(plan, speed=0.5).duration == pytest.approx(slow.trajectory.duration)
    # the trajectory ends where the route does: at the parked pose
    end = plan.route.end_pose
    assert (plan.trajectory.x[-1], plan.trajectory.y[-1]) == pytest.approx((end.x, end.y), abs=1e-9)
    moveoff = ffplan.moveoff("car", steer_rate_deg_s=float("inf"))
    assert moveoff.as_dict()["steer_rate_limit_deg_s"] is None


def test_the_trajectory_of_a_lane_change_keeps_its_speed_at_both_ends():
    plan = ffplan.lanechange("car", speed=15)
    again = ffplan.trajectory(plan, accel=1.0)
    assert again.speed[0] == pytest.approx(15.0) and again.speed[-1] == pytest.approx(15.0)


def test_plot_draws_with_matplotlib_on_given_axes_or_a_new_figure():
    pytest.importorskip("matplotlib")
    from ffplan import plotting

    plt = plotting.pyplot()
    park = ffplan.park("car", gap=6.2, kerb=0.3)
    figure, ax = plt.subplots()
    artists = park.plot(ax=ax)
    assert artists and ax.get_title().startswith("ParkPlan(car")
    plt.close(figure)
    lane = ffplan.lanechange("car", speed=20)
    drawn = lane.plot()
    assert hasattr(drawn, "savefig")
    plt.close(drawn)
    figure, ax = plt.subplots()
    assert len(lane.plot(ax=ax)) >= 3  # the path and the start and end bodies
    plt.close(figure)
    for plan in (park, ffplan.park("car", gap=4.6), ffplan.turn("car", road_width=6.0)):
        drawn = plan.plot()  # without axes: a new figure, for the parking scenes too
        assert hasattr(drawn, "savefig") and drawn.axes[0].get_title().startswith(repr(plan)[:8])
        plt.close(drawn)


# --------------------------------------------------------------------------- vehicles and errors

def test_vehicle_by_name_by_file_and_from_yaml(tmp_path):
    path = tmp_path / "van.yaml"
    path.write_text("name: van\nwidth: 2.0\nfront_overhang: 0.9\nwheelbase: 3.3\nrear_overhang: 1.1\n"
                    "max_steer_deg: 35\noffset: 2.8\n")
    assert ffplan.vehicle("van", vehicles_dir=tmp_path).wheelbase == 3.3
    assert ffplan.vehicle(path) == ffplan.Vehicle.from_yaml(path)
    assert ffplan.vehicle(str(path), max_steer_deg=30).max_steer_deg == 30
    assert ffplan.park(path, gap=8.0).vehicle.name == "van"


def test_bad_input_raises_the_projects_errors(tmp_path):
    with pytest.raises(ffplan.InputError, match="lorry"):
        ffplan.vehicle("lorry")
    with pytest.raises(ffplan.FieldError, match="gap"):
        ffplan.park("car", gap=-1.0)
    (tmp_path / "bad.yaml").write_text("name: bad\nwidth: -2\n")
    with pytest.raises(ffplan.ProfileError):
        ffplan.Vehicle.from_yaml(tmp_path / "bad.yaml")
    assert issubclass(ffplan.InputError, ffplan.FfplanError)


def test_run_jobs_is_the_batch_core():
    answers = ffplan.run_jobs({"command": ["xmin"], "vehicle": ["truck"], "curve": ["cubic"]})
    (x,) = answers.columns()["x_min"]
    assert x == pytest.approx(ffplan.x_min("truck", curve="cubic").x_min, rel=1e-13)


# --------------------------------------------------------------------------- the registry

def test_every_registered_manoeuvre_is_a_facade_function_a_batch_command_and_a_figure():
    from ffplan.batch import COMMANDS
    from ffplan.manoeuvres.registry import MANOEUVRES, resolve

    for name, entry in MANOEUVRES.items():
        assert getattr(ffplan, name) is entry.plan
        assert entry.batch in COMMANDS
        assert callable(resolve(entry.figure))


# --------------------------------------------------------------------------- the docstring examples

PUBLIC_MODULES = ["ffplan", "ffplan.api", "ffplan.defaults", "ffplan.jsonable", "ffplan.motion", "ffplan.vehicle",
                  "ffplan.manoeuvres.registry"]


@pytest.mark.parametrize("name", PUBLIC_MODULES)
def test_the_docstring_examples_run(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0, f"{name} has no examples"
    assert result.failed == 0


def test_the_namespace_is_the_facade_only():
    # in a fresh interpreter: submodules imported later are bound on the package, as Python does
    import subprocess
    import sys

    code = "import ffplan; print(' '.join(n for n in dir(ffplan) if not n.startswith('_')))"
    names = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    import ffplan

    assert names == sorted(ffplan.__all__[1:])

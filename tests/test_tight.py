"""Multi-move parking, checked by an independent integration of the kinematics and the tests' polygon oracle."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from ffplan.cli import app
from ffplan.manoeuvres.one_move import one_move_gap
from ffplan.manoeuvres.tight import plan_park_moves
from ffplan.profiles import resolve_vehicle
from ffplan.vehicle import Vehicle
from oracle_parking import box_corners, convex_signed_distance

pytestmark = pytest.mark.oracle

runner = CliRunner()


def _integrate(start: dict, gear: str, steer_deg: float, length: float, wheelbase: float, n: int):
    """RK4 of ẋ = u cos θ, ẏ = u sin θ, θ̇ = u tan φ / L over the distance ``length`` (u = ±1): poses (n+1, 3)."""
    u = 1.0 if gear == "forward" else -1.0
    k = math.tan(math.radians(steer_deg)) / wheelbase
    state = np.array([start["x"], start["y"], math.radians(start["heading_deg"])])

    def f(s):
        return np.array([u * math.cos(s[2]), u * math.sin(s[2]), u * k])

    h = length / n
    out = [state.copy()]
    for _ in range(n):
        k1 = f(state)
        k2 = f(state + 0.5 * h * k1)
        k3 = f(state + 0.5 * h * k2)
        k4 = f(state + h * k3)
        state = state + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(state.copy())
    return np.array(out)


def _body(v: dict, poses: np.ndarray) -> np.ndarray:
    ab = np.array([[v["L"] + v["TF"], -v["W"] / 2], [v["L"] + v["TF"], v["W"] / 2], [-v["TB"], v["W"] / 2],
                   [-v["TB"], -v["W"] / 2]])
    c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    x = poses[:, 0:1] + ab[:, 0] * c - ab[:, 1] * s
    y = poses[:, 1:2] + ab[:, 0] * s + ab[:, 1] * c
    return np.stack([x, y], axis=-1)


def check_plan(answer: dict, vehicle: Vehicle, clearance: float) -> None:
    """Every leg integrated from its start; legs join; clearance ≥ c − 1e-6 on dense poses; final pose parked."""
    dims = {"L": vehicle.wheelbase, "TF": vehicle.front_overhang, "TB": vehicle.rear_overhang, "W": vehicle.width}
    boxes = [box_corners(o["x_min"], o["x_max"], o["y_min"], o["y_max"]) for o in answer["obstacles"]]
    legs = answer["legs"]
    assert legs and answer["moves"] == legs[-1]["move"]
    start = legs[0]["start"]
    assert start["heading_deg"] == pytest.approx(180.0) and abs(start["y"]) < 1e-9  # from the lane pose
    pose = None
    gears = []
    for leg in legs:
        if pose is not None:  # legs join: each starts where the integration of the previous ended
            assert leg["start"]["x"] == pytest.approx(pose[0], abs=1e-6)
            assert leg["start"]["y"] == pytest.approx(pose[1], abs=1e-6)
        assert abs(abs(leg["start"]["steer_deg"]) - vehicle.max_steer_deg) < 1e-9 or abs(leg["start"]["steer_deg"]) < 1e-9
        n = max(20, int(leg["length"] / 0.002))
        poses = _integrate(leg["start"] if pose is None else {"x": pose[0], "y": pose[1],
                                                              "heading_deg": math.degrees(pose[2])},
                           leg["gear"], leg["start"]["steer_deg"], leg["length"], vehicle.wheelbase, n)
        body = _body(dims, poses)
        for box in boxes:
            assert float(convex_signed_distance(body, box).min()) >= clearance - 1e-6
        pose = poses[-1]
        gears.append((leg["move"], leg["gear"]))
    # moves alternate gear; a move is the driving between two gear changes
    per_move = {}
    for move, gear in gears:
        per_move.setdefault(move, set()).add(gear)
    assert all(len(g) == 1 for g in per_move.values())
    order = [per_move[m].pop() for m in sorted(per_move)]
    assert all(a != b for a, b in zip(order, order[1:]))
    # the integrated final pose is parallel on the parked line, within 1 cm and 0.5°
    assert abs(pose[1] - answer["offset"]) < 0.01
    assert abs((math.degrees(pose[2]) - 180.0 + 180.0) % 360.0 - 180.0) < 0.5
    assert answer["final_lateral_error"] <= 0.01 and answer["final_heading_error_deg"] <= 0.5


@pytest.mark.parametrize(("gap", "clearance", "kerb"), [(4.75, 0.05, None), (4.5, 0.05, None), (4.5, 0.0, None),
                                                         (4.4, 0.05, 0.3)])
def test_multi_move_park_is_sound(gap, clearance, kerb):
    car = resolve_vehicle("car")
    plan = plan_park_moves(car, gap, clearance=clearance, kerb=kerb)
    assert plan.feasible, plan.reason
    answer = plan.as_dict()
    assert answer["moves"] >= 2
    check_plan(answer, car, clearance)
    # each contact is exact: some leg touches the clearance to within 1e-6 m
    assert min(leg["clearance"] for leg in answer["legs"]) == pytest.approx(clearance, abs=1e-6)


def test_move_count_is_monotone_in_the_gap():
    car = resolve_vehicle("car")
    counts = [plan_park_moves(car, g).as_dict().get("moves") or 1 for g in (5.4, 5.0, 4.7, 4.5, 4.35)]
    assert counts == sorted(counts) and counts[0] == 1 and counts[-1] > 2


def test_one_move_when_it_fits_and_max_moves_one_is_todays_answer():
    car = resolve_vehicle("car")
    from ffplan.manoeuvres.parking import plan_park

    fits = plan_park_moves(car, 6.2).as_dict()
    today = plan_park(car, 6.2).as_dict()
    assert {k: fits[k] for k in today} == today  # every key of the one-move answer, unchanged
    assert (fits["moves"], fits["shape"], len(fits["legs"])) == (1, "one-move", 1)
    assert fits["worst_clearance"] == min(fits["clearance_car1"], fits["clearance_car2"])
    one = plan_park_moves(car, 4.5, max_moves=1).as_dict()
    assert not one["feasible"] and one["moves"] is None and one["legs"] == [] and one["max_moves"] == 1
    assert one["gap_min"] == plan_park(car, 4.5).gap_min  # gap_min stays the one-move gap


@pytest.mark.parametrize("seed", range(4))
def test_random_vehicles_give_sound_plans_or_reasons(seed):
    rng = np.random.default_rng(seed)
    v = Vehicle(name="random", wheelbase=float(rng.uniform(1.0, 3.5)), front_overhang=float(rng.uniform(0.1, 1.2)),
                rear_overhang=float(rng.uniform(0.1, 1.4)), width=float(rng.uniform(1.0, 2.2)),
                max_steer_deg=float(rng.uniform(25, 45)), offset=2.0)
    parked_width = float(rng.uniform(0.8, 1.2) * v.width)
    parked = Vehicle(name="parked", wheelbase=v.wheelbase, front_overhang=v.front_overhang,
                     rear_overhang=v.rear_overhang, width=parked_width, max_steer_deg=40.0, offset=2.0)
    offset = parked_width + 0.8
    limit = float(one_move_gap(v.wheelbase, v.front_overhang, v.rear_overhang, v.width, v.max_steer, parked_width,
                               0.05))
    gap = 0.5 * (limit + v.length)
    plan = plan_park_moves(v, gap, offset=offset, parked=parked, max_moves=15)
    answer = plan.as_dict()
    assert plan.feasible, plan.reason  # halfway between the one-move limit and the length: a few moves do
    assert answer["moves"] >= 2
    check_plan(answer, v, 0.05)


def test_cli_multi_move_json_keeps_every_key_and_adds_the_moves():
    result = runner.invoke(app, ["park", "--gap", "4.5", "--json"])
    assert result.exit_code == 0, result.output
    answer = json.loads(result.stdout)
    one = json.loads(runner.invoke(app, ["park", "--gap", "6.2", "--json"]).stdout)
    assert set(one) <= set(answer)
    for key in ("moves", "legs", "final_lateral_error", "final_heading_error_deg"):
        assert key in answer
    assert set(answer["legs"][0]) >= {"move", "gear", "shape", "length", "start", "end", "clearance", "closest"}


def test_cli_infeasible_says_moves_tried_and_smallest_gap(tmp_path):
    result = runner.invoke(app, ["park", "--gap", "4.4", "--max-moves", "3"])
    assert result.exit_code == 1
    assert "tried 3 moves" in result.stderr and "smallest gap with 3 moves" in result.stderr


def test_cli_bad_tolerance_is_exit_2():
    result = runner.invoke(app, ["park", "--gap", "4.5", "--tolerance", "abc"])
    assert result.exit_code == 2 and "--tolerance" in result.stderr


def test_cli_writes_every_move_to_csv_and_png(tmp_path):
    csv, png = tmp_path / "p.csv", tmp_path / "p.png"
    result = runner.invoke(app, ["park", "--gap", "4.5", "--csv", str(csv), "--png", str(png)])
    assert result.exit_code == 0, result.output
    text = csv.read_text().splitlines()
    assert text[0].startswith("leg,gear,")
    labels = {line.split(",")[0] for line in text[1:]}
    assert {"move 1 reverse arc", "move 2 forward arc"} <= labels
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize("gap", [4.7, 4.45])
def test_moveoff_is_the_park_reversed_in_time(gap):
    from ffplan.manoeuvres.tight import plan_escape, plan_moveoff_moves

    car = resolve_vehicle("car")
    park = plan_park_moves(car, gap).as_dict()
    at = plan_escape(car, gap, offset=car.offset, clearance=0.05).car1_at
    ahead = at - car.wheelbase - car.front_overhang
    behind = gap - at - car.rear_overhang
    off = plan_moveoff_moves(car, space_ahead=ahead, space_behind=behind)
    assert off.feasible, off.reason
    out = off.as_dict()
    assert out["moves"] == park["moves"]
    for a, b in zip(park["legs"], reversed(out["legs"])):
        assert a["length"] == pytest.approx(b["length"], abs=1e-9)
        assert a["gear"] != b["gear"]  # driven backwards in the other gear ...
        assert a["start"]["steer_deg"] == pytest.approx(b["start"]["steer_deg"], abs=1e-9)  # ... at the same steering
        assert a["move"] == park["moves"] + 1 - b["move"]
    # one move less space is not enough for one move: the one-move answer reports why
    assert not plan_moveoff_moves(car, space_ahead=ahead, space_behind=behind, max_moves=1).feasible


def test_cli_moveoff_multi_move_exit_codes():
    ok = runner.invoke(app, ["moveoff", "--space-ahead", "0.4", "--space-behind", "0.4", "--json"])
    assert ok.exit_code == 0, ok.output
    assert json.loads(ok.stdout)["moves"] >= 2
    stuck = runner.invoke(app, ["moveoff", "--space-ahead", "0.1", "--space-behind", "0.1", "--max-moves", "2"])
    assert stuck.exit_code == 1 and "within 2 moves" in stuck.stderr


def test_gaps_agree_with_park():
    from ffplan.manoeuvres.tight import gap_table

    car = resolve_vehicle("car")
    rows, limit = gap_table(car, 3)
    gaps = [r["gap_min"] for r in rows]
    assert gaps == sorted(gaps, reverse=True)  # monotone: more moves never need a longer gap
    # one move: park's default planner (full-lock arcs and a straight) reaches the one-move limit, which no
    # single reverse move can beat, and so parks in gaps the fitted curves cannot
    assert limit <= rows[0]["gap_min"] <= limit + 1e-3
    assert rows[0]["gap_min"] < plan_park_moves(car, 10.0).gap_min
    assert car.length < rows[-1]["gap_min"] < rows[0]["gap_min"]
    one = plan_park_moves(car, rows[0]["gap_min"] + 0.01)
    assert one.feasible and one.as_dict()["moves"] == 1 and one.as_dict()["shape"] == "multi-move"
    check_plan(one.as_dict(), car, 0.05)
    assert plan_park_moves(car, rows[0]["gap_min"] - 0.01).as_dict()["moves"] == 2
    assert not plan_park_moves(car, rows[0]["gap_min"] + 0.01, max_moves=1).feasible  # the fitted curves: no
    for row in rows[1:]:
        n, g = row["moves"], row["gap_min"]
        above = plan_park_moves(car, g + 0.01, max_moves=n)
        assert above.feasible and above.as_dict()["moves"] <= n
        assert not plan_park_moves(car, g - 0.01, max_moves=n - 1).feasible


@pytest.mark.parametrize("name, clearance", [("truck", 0.05), ("robot", 0.0)])
def test_one_move_row_is_the_one_move_limit_for_the_built_in_vehicles(name, clearance):
    from ffplan.manoeuvres.tight import gap_table

    v = resolve_vehicle(name)
    rows, limit = gap_table(v, 1, clearance=clearance)
    assert limit <= rows[0]["gap_min"] <= limit + 1e-3
    at = plan_park_moves(v, rows[0]["gap_min"] + 0.01, clearance=clearance)
    assert at.feasible and at.as_dict()["moves"] == 1
    check_plan(at.as_dict(), v, clearance)
    assert plan_park_moves(v, rows[0]["gap_min"] - 0.01, clearance=clearance).as_dict()["moves"] >= 2


def test_cli_gaps_json_keys():
    result = runner.invoke(app, ["gaps", "--max-moves", "2", "--json"])
    assert result.exit_code == 0, result.output
    answer = json.loads(result.stdout)
    assert [r["moves"] for r in answer["rows"]] == [1, 2]
    assert set(answer["rows"][0]) == {"moves", "gap_min", "ratio_to_length", "driven_distance"}
    assert answer["one_move_limit"] == pytest.approx(5.166065757477247)
    assert answer["rows"][0]["gap_min"] == pytest.approx(answer["one_move_limit"], abs=1e-3)
    # the fitted curves' one-move gap is kept: the cosine's, as park --max-moves 1 reports it
    assert answer["paper_curve"] == "cosine"
    assert answer["paper_curve_gap_min"] == pytest.approx(json.loads(runner.invoke(
        app, ["park", "--gap", "4.5", "--max-moves", "1", "--json"]).stdout)["gap_min"])


def _integrate_trajectory(rows: list[dict], wheelbase: float) -> np.ndarray:
    """Integrate ẋ = u1 cos θ, ẏ = u1 sin θ, θ̇ = u1 tan φ / L over the trajectory's rows (trapezoid in t)."""
    state = np.array([float(rows[0]["x"]), float(rows[0]["y"]), math.radians(float(rows[0]["heading_deg"]))])
    for a, b in zip(rows, rows[1:]):
        dt = float(b["t"]) - float(a["t"])
        if dt <= 0:
            continue
        n = 8
        for j in range(n):  # the inputs linear between rows, substeps of midpoint integration
            w = (j + 0.5) / n
            u = (1 - w) * float(a["speed"]) + w * float(b["speed"])
            phi = math.radians((1 - w) * float(a["steer_deg"]) + w * float(b["steer_deg"]))
            h = state[2] + 0.5 * dt / n * u * math.tan(phi) / wheelbase
            state = state + dt / n * np.array([u * math.cos(h), u * math.sin(h), u * math.tan(phi) / wheelbase])
    return state


@pytest.mark.parametrize("argv", [["park", "--gap", "4.5"], ["moveoff", "--space-ahead", "0.5", "--space-behind", "0.5"],
                                  ["turn", "--road-width", "5.5"]])
def test_trajectory_holds_every_move_in_order_and_integrates_to_the_final_pose(tmp_path, argv):
    import csv as csv_module

    car = resolve_vehicle("car")
    path = tmp_path / "t.csv"
    result = runner.invoke(app, [*argv, "--trajectory", str(path), "--json"])
    assert result.exit_code == 0, result.output
    answer = json.loads(result.stdout)
    rows = list(csv_module.DictReader(path.open()))
    assert list(rows[0])[-2:] == ["gear", "leg"]
    moves = [int(r["leg"].split()[1]) for r in rows]
    assert moves == sorted(moves) and set(moves) == set(range(1, answer["moves"] + 1))
    gears = {int(r["leg"].split()[1]): r["leg"].split()[2] for r in rows}
    assert all(r["gear"] in ("standstill", gears[int(r["leg"].split()[1])]) for r in rows)
    final = answer["legs"][-1]["end"]
    x, y, h = _integrate_trajectory(rows, car.wheelbase)
    assert math.hypot(x - final["x"], y - final["y"]) < 0.01
    assert abs((math.degrees(h) - final["heading_deg"] + 180.0) % 360.0 - 180.0) < 0.5


def test_answers_read_as_a_person_writes(ffplan):
    # one move is "1 move" (a 5.2 m gap takes one move of arcs and a straight), obstacles are named in
    # words, and a straight's steering is +0.0, never -0.0
    run = ffplan("park", "--gap", "5.2")
    assert run.code == 0 and run.out.startswith("feasible: 1 move at full lock ("), run.out[:80]
    run = ffplan("park", "--gap", "4.6")
    assert "car 1" in run.out and "car1 " not in run.out and "-0.0 " not in run.out
    run = ffplan("moveoff", "--space-ahead", "0.4", "--space-behind", "0.3")
    assert run.code == 0 and "car ahead" in run.out and "car _ahead" not in run.out
    run = ffplan("turn", "--road-width", "1e308")
    assert run.code == 2 and "--road-width" in run.err


def test_root_finder_and_bounded_minimum_agree_with_scipy():
    # the contact searches use plain-float Brent methods (no scipy import on a multi-move park): the same
    # roots and minima as scipy's brentq and minimize_scalar(method="bounded")
    from scipy.optimize import brentq, minimize_scalar

    from ffplan.manoeuvres.tight import _brent_root, _fminbound

    for a in np.linspace(-1.5, 1.5, 7):
        f = lambda x, a=a: math.cos(3.0 * x + a) - 0.3 * x  # noqa: E731
        xs = np.linspace(-2.0, 2.0, 401)
        v = np.array([f(x) for x in xs])
        j = int(np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))[0])
        root = _brent_root(f, xs[j], xs[j + 1], xtol=1e-12)
        assert abs(f(root)) < 1e-11 and root == pytest.approx(brentq(f, xs[j], xs[j + 1], xtol=1e-12), abs=1e-12)
        g = lambda x, a=a: abs(x - a) + 0.5 * math.sin(4.0 * x)  # noqa: E731  (a kink: distances have them)
        x, value = _fminbound(g, -2.0, 2.0, xatol=1e-12)
        ref = minimize_scalar(g, bounds=(-2.0, 2.0), method="bounded", options={"xatol": 1e-12})
        assert value == pytest.approx(float(ref.fun), abs=1e-12) and value == pytest.approx(g(x))


@pytest.mark.parametrize("clearance", [0.05, 0.0])
def test_contacts_are_exact_first_contacts_also_from_a_touching_start(clearance):
    # a reverse from the parked pose (front c from car 1), then forwards from where it touched (the leg starts
    # at the clearance): each stops where the whole body first comes within c, checked against the polygon
    # oracle on a dense grid; 1 cm further it is closer than c
    from ffplan.manoeuvres.tight import _advance, _boxes, _Scene

    car = resolve_vehicle("car")
    front = car.wheelbase + car.front_overhang
    boxes = _boxes(car, car, 4.5, front + clearance, kerb=0.3)
    scene = _Scene(car, boxes, clearance)
    dims = {"L": car.wheelbase, "TF": car.front_overhang, "TB": car.rear_overhang, "W": car.width}
    polys = [box_corners(*b) for b in boxes.values()]

    def oracle(pose, gear, k, s):
        x, y, h = _advance(pose, gear, k, np.atleast_1d(s))
        body = _body(dims, np.stack([x, y, h], axis=-1))
        return np.min([convex_signed_distance(body, box) for box in polys], axis=0)

    pose = (0.0, 0.0, 0.0)
    for gear in (-1, 1, -1):
        k = gear / scene.R
        t, name = scene.contact(pose, gear, gear, 3.0)
        assert name is not None and 1e-3 < t < 3.0
        assert float(oracle(pose, gear, k, t)[0]) == pytest.approx(clearance, abs=1e-9)
        assert float(oracle(pose, gear, k, np.linspace(0.0, t, 4001)).min()) >= clearance - 1e-9
        assert float(oracle(pose, gear, k, t + 0.01)[0]) < clearance - 1e-4
        x, y, h = _advance(pose, gear, k, t)
        pose = (float(x), float(y), float(h))


def test_a_multi_move_park_needs_no_scipy():
    # scipy.optimize costs a cold start more than the whole plan: park, moveoff and turn in several moves do without
    import subprocess
    import sys

    code = ("import sys, ffplan; from ffplan.manoeuvres.tight import plan_park_moves; "
            "from ffplan.manoeuvres.turn import plan_turn; car = ffplan.vehicle('car'); "
            "assert plan_park_moves(car, 4.5).as_dict()['moves'] == 4; assert plan_turn(car, 5.5).feasible; "
            "print('scipy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "False"


def _moveoff_keeps_clearance(answer: dict, vehicle: Vehicle, clearance: float) -> None:
    """Every leg of a move-off integrated from its start on dense poses, against every obstacle: ≥ c − 1e-6."""
    dims = {"L": vehicle.wheelbase, "TF": vehicle.front_overhang, "TB": vehicle.rear_overhang, "W": vehicle.width}
    boxes = [box_corners(o["x_min"], o["x_max"], o["y_min"], o["y_max"]) for o in answer["obstacles"]]
    pose = None
    for leg in answer["legs"]:
        if pose is not None:
            assert (leg["start"]["x"], leg["start"]["y"]) == pytest.approx((pose[0], pose[1]), abs=1e-6)
        poses = _integrate(leg["start"], leg["gear"], leg["start"]["steer_deg"], leg["length"], vehicle.wheelbase,
                           max(20, int(leg["length"] / 0.002)))
        body = _body(dims, poses)
        assert min(float(convex_signed_distance(body, box).min()) for box in boxes) >= clearance - 1e-6
        pose = poses[-1]


def test_moveoff_backs_up_straight_where_full_lock_reversing_finds_no_way_out():
    # the truck 0.4 m from a kerb, 0.5 m from the car ahead: reversing at full lock swings its rear into the
    # kerb at once, so with any room behind the full-lock search found "no way out within 15 moves"
    import ffplan as lib
    from ffplan.manoeuvres import tight

    truck = lib.vehicle("truck")
    plan = lib.moveoff(truck, space_ahead=0.5, space_behind=1000.0, kerb=0.4)
    d = plan.as_dict()
    assert plan.feasible and d["moves"] == 2, plan.reason
    first = d["legs"][0]
    assert (first["move"], first["gear"], first["shape"], first["start"]["steer_deg"]) == (1, "reverse", "straight", 0.0)
    back = first["length"]
    assert f"{back:.2f} m straight back, then out" in plan.reason
    assert all(leg["move"] == 2 and leg["gear"] == "forward" for leg in d["legs"][1:])
    assert d["final_lateral_error"] <= 0.01 and d["final_heading_error_deg"] <= 0.5
    _moveoff_keeps_clearance(d, truck, 0.05)
    assert not lib.moveoff(truck, space_ahead=0.5, space_behind=1000.0, kerb=0.4, max_moves=1).feasible
    # the straight is the shortest that lets the forward move out: 1 cm less and that move finds no way
    car1_at = truck.wheelbase + truck.front_overhang + 0.5
    gap = car1_at + truck.rear_overhang + 1000.0
    scene = tight._Scene(truck, tight._boxes(truck, truck, gap, car1_at, 0.4), 0.05)
    assert tight._finish(scene, (-back, 0.0, 0.0), truck.offset, 2) is not None
    assert tight._finish(scene, (-(back - 0.01), 0.0, 0.0), truck.offset, 2) is None
    # the car behind just far enough (c beyond the straight's end) lets it; a centimetre nearer does not
    assert lib.moveoff(truck, space_ahead=0.5, space_behind=back + 0.05 + 1e-3, kerb=0.4).as_dict()["moves"] == 2
    assert not lib.moveoff(truck, space_ahead=0.5, space_behind=back + 0.05 - 0.01, kerb=0.4).feasible


def test_moveoff_keeps_its_full_lock_answer_where_that_takes_two_moves():
    # backing up straight is only tried where the full-lock search needs more than two moves, or fails
    import ffplan as lib

    d = lib.moveoff("car", space_ahead=0.5, space_behind=1.0).as_dict()
    assert d["moves"] == 2 and all(leg["shape"] == "arc" or leg["move"] == 2 for leg in d["legs"])

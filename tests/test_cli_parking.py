"""park, moveoff and table as a user runs them: contracts, exit codes, messages, files."""

from __future__ import annotations

import csv
import io
import json

import pytest

from conftest import assert_input_error
from ffplan.manoeuvres.parking import plan_moveoff, plan_park
from ffplan.profiles import resolve_vehicle

PARK_KEYS = {
    "feasible", "reason", "vehicle", "curve", "offset", "gap", "clearance", "length", "start_offset",
    "start_offset_max", "start_offset_max_corner", "gap_min", "one_move_limit", "clearance_car1",
    "clearance_car2", "clearance_kerb", "road_sweep", "kerb_swing", "obstacles",
}
RECT_KEYS = {"name", "x_min", "x_max", "y_min", "y_max"}


def test_park_json_contract(ffplan_sub):
    run = ffplan_sub("park", "--gap", "6.2", "--json")
    assert run.code == 0, run.err
    data = json.loads(run.out)
    assert PARK_KEYS <= data.keys()
    assert data["feasible"] is True and data["vehicle"] == "car" and data["gap"] == 6.2
    assert data["clearance_kerb"] is None
    names = [o["name"] for o in data["obstacles"]]
    assert names == ["car1", "car2"]
    for o in data["obstacles"]:
        assert RECT_KEYS <= o.keys()
    car1, car2 = data["obstacles"]
    # the obstacles sit in the CSV's frame: car 1's rear edge at the start offset, car 2 one gap behind it
    assert car1["x_max"] == pytest.approx(data["start_offset"])
    assert car2["x_min"] == pytest.approx(data["start_offset"] + 6.2)
    assert car1["y_max"] == pytest.approx(data["offset"] + 0.8)  # the parked line: Y + W/2
    assert data["clearance_car1"] >= 0.05 and data["clearance_car2"] >= 0.05
    # the trajectory (eq. 7) with the default limits: from rest to rest, the cosine's end steering set at standstill
    for key in ("duration", "peak_speed", "peak_steer_rate_deg_s", "peak_lateral_accel", "standstill_time"):
        assert isinstance(data[key], float), key
    assert data["peak_speed"] == pytest.approx(1.0) and data["peak_steer_rate_deg_s"] <= 30.0 + 1e-9
    assert data["standstill_time"] == pytest.approx(2 * 40.0 / 30.0)  # 0 → 40° and back at 30°/s


def test_park_trajectory_file_is_driven_in_reverse(ffplan, tmp_path):
    out = tmp_path / "t.csv"
    assert ffplan("park", "--gap", "6.2", "--speed", "0.8", "--steer-rate", "20", "--trajectory", str(out)).code == 0
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert list(rows[0]) == ["t", "s", "x", "y", "heading_deg", "steer_deg", "speed", "steer_rate_deg_s", "gear",
                            "leg"]  # the leg column appended (issue 8)
    moving = [r for r in rows if r["gear"] != "standstill"]
    assert moving and all(r["gear"] == "reverse" and float(r["speed"]) <= 0 for r in moving)
    assert min(float(r["speed"]) for r in rows) == pytest.approx(-0.8)
    assert float(rows[-1]["y"]) == pytest.approx(2.4, abs=1e-6)


def test_park_too_short_is_an_answer_with_exit_1_and_numbers(ffplan):
    need = plan_park(resolve_vehicle("car"), 50.0).chosen.gap_min
    run = ffplan("park", "--gap", "4.9", "--max-moves", "1")
    assert run.code == 1
    reason = f"gap 4.90 m is {need - 4.9:.2f} m short of the {need:.2f} m the cosine curve needs"
    assert reason in run.out
    assert run.err_lines == [f"ffplan: infeasible: {reason}"]
    assert "Trajectory (eq. 7)" in run.out
    assert "Traceback" not in run.err
    data = json.loads(ffplan("park", "--gap", "4.9", "--max-moves", "1", "--json").out)
    assert data["feasible"] is False and "short" in data["reason"]


def test_park_threshold_through_the_cli(ffplan):
    need = plan_park(resolve_vehicle("car"), 50.0, clearance=0.1).chosen.gap_min
    assert ffplan("park", "--gap", f"{need - 0.01:.4f}", "--clearance", "0.1", "--max-moves", "1", "--json").code == 1
    assert ffplan("park", "--gap", f"{need + 0.01:.4f}", "--clearance", "0.1", "--max-moves", "1", "--json").code == 0


def test_park_options_reach_the_plan(ffplan):
    data = json.loads(ffplan("park", "--gap", "7", "--curve", "quintic", "--offset", "2.6", "--clearance", "0.1",
                             "--kerb", "0.3", "--json").out)
    assert data["curve"] == "quintic" and data["offset"] == 2.6 and data["clearance"] == 0.1 and data["kerb"] == 0.3
    assert data["clearance_kerb"] == pytest.approx(0.3 - data["kerb_swing"])
    assert [o["name"] for o in data["obstacles"]] == ["car1", "car2", "kerb"]
    kerb = data["obstacles"][2]
    assert kerb["y_min"] == pytest.approx(2.6 + 0.8 + 0.3)
    truck = json.loads(ffplan("park", "--vehicle", "truck", "--gap", "14", "--parked-vehicle", "car", "--json").out)
    assert truck["parked_vehicle"] == "car"
    assert truck["obstacles"][0]["x_max"] - truck["obstacles"][0]["x_min"] == pytest.approx(3.8)


def test_park_csv_has_the_six_traced_points_in_the_scene_frame(ffplan, tmp_path):
    out = tmp_path / "park.csv"
    run = ffplan("park", "--gap", "6.2", "--csv", str(out))
    assert run.code == 0
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    first, last = rows[0], rows[-1]
    for key in ("x", "y", "heading_deg", "steer_deg", "front_left_x", "front_right_y", "rear_left_x",
                "rear_right_y", "rear_axle_x", "rear_right_wheel_y"):
        assert key in first
    car = resolve_vehicle("car")
    # at the start the front points along −x: the front right corner is at (−(L+TF), +W/2), eq. 24
    assert float(first["front_right_x"]) == pytest.approx(-car.front_reach, abs=1e-6)
    assert float(first["front_right_y"]) == pytest.approx(car.width / 2, abs=1e-6)
    assert abs(float(first["heading_deg"])) == pytest.approx(180.0)
    assert float(last["y"]) == pytest.approx(car.offset, abs=1e-6)
    assert float(last["rear_right_wheel_y"]) == pytest.approx(car.offset + car.width / 2, abs=1e-6)  # track = W


def test_park_png_feasible_and_infeasible(ffplan_sub, tmp_path):
    for gap, code in (("6.2", 0), ("4.5", 1)):
        out = tmp_path / f"park-{gap}.png"
        run = ffplan_sub("park", "--gap", gap, "--kerb", "0.3", "--max-moves", "1", "--png", str(out))
        assert run.code == code, run.err
        assert out.read_bytes()[:4] == b"\x89PNG" and out.stat().st_size > 20_000


@pytest.mark.parametrize(
    "args,needles",
    [
        (["--gap", "-1"], ["--gap", "positive"]),
        (["--gap", "nan"], ["--gap", "finite"]),
        ([], ["--gap"]),
        (["--gap", "6", "--clearance", "-0.1"], ["--clearance", ">= 0"]),
        (["--gap", "6", "--kerb", "inf"], ["--kerb", "finite"]),
        (["--gap", "6", "--start", "inf"], ["--start", "finite"]),
        (["--gap", "6", "--length", "0"], ["--length", "positive"]),
        (["--gap", "6", "--curve", "spline"], ["--curve", "auto"]),
        (["--gap", "6", "--parked-vehicle", "bus"], ["--parked-vehicle", "known: benchmark-car, car, robot, truck"]),
        (["--gap", "6", "--png", "out.jpg"], ["--png", ".png, .svg or .pdf"]),
        (["--gap", "6", "--max-steer", "95"], ["--max-steer"]),
    ],
)
def test_park_bad_input(ffplan, args, needles):
    assert_input_error(ffplan("park", *args), *needles)


def test_no_half_written_file_on_bad_input(ffplan, tmp_path):
    out = tmp_path / "never.csv"
    assert ffplan("park", "--gap", "6", "--curve", "spline", "--csv", str(out)).code == 2
    assert not out.exists()


def test_moveoff_json_and_exit_codes(ffplan):
    need = plan_moveoff(resolve_vehicle("car")).chosen.exit_gap_min
    data = json.loads(ffplan("moveoff", "--json").out)
    assert data["curve"] == "quintic" and data["exit_gap_min"] == pytest.approx(need) and data["feasible"]
    assert {"exit_gap_min", "obstacles", "clearance_ahead", "road_sweep", "kerb_swing"} <= data.keys()
    short = ffplan("moveoff", "--space-ahead", f"{need - 0.05:.3f}")
    assert short.code == 1 and "short of the" in short.out
    assert short.err_lines == [f"ffplan: infeasible: space ahead {need - 0.05:.2f} m is 0.05 m short of the {need:.2f} m "
                               "the quintic curve needs"]
    assert "Trajectory (eq. 7)" in short.out and "duration" in short.out
    assert ffplan("moveoff", "--space-ahead", f"{need + 0.05:.3f}", "--space-behind", "0.3").code == 0
    assert_input_error(ffplan("moveoff", "--space-ahead", "-2"), "--space-ahead")


def test_moveoff_png(ffplan, tmp_path):
    out = tmp_path / "m.svg"
    assert ffplan("moveoff", "--space-ahead", "2", "--kerb", "0.2", "--png", str(out)).code == 0
    assert out.read_text().startswith("<?xml")


def test_table_json_and_csv(ffplan, tmp_path):
    rows = json.loads(ffplan("table", "--json").out)
    assert len(rows) == 9
    for r in rows:
        assert {"vehicle", "curve", "r_min", "offset", "x_min", "start_offset_max", "gap_min", "exit_gap_min", "paper"} <= r.keys()
        assert set(r["paper"]) == {"r_min", "offset", "x_min", "start_offset_max", "gap_min", "exit_gap_min"}
    car = next(r for r in rows if r["vehicle"] == "car" and r["curve"] == "quintic")
    assert car["paper"]["r_min"] == 2.38 and "r_min" in car["flagged"]
    out = tmp_path / "t.csv"
    assert ffplan("table", "--clearance", "0.05", "--csv", str(out)).code == 0
    table = list(csv.DictReader(io.StringIO(out.read_text())))
    assert len(table) == 9 and float(table[0]["clearance"]) == 0.05
    assert {"gap_min", "paper_gap_min", "difference_gap_min", "flagged"} <= table[0].keys()
    human = ffplan("table")
    assert human.code == 0 and "paper" in human.out and "misprint" in human.out

"""The manoeuvre commands as a user runs them: JSON contracts, exit codes, messages, files, start-up."""

from __future__ import annotations

import csv
import io
import json
import math
import subprocess
import sys

import pytest

from conftest import assert_input_error
from ffplan.trajectory import COLUMNS

SUMMARY_KEYS = {
    "duration", "driven_distance", "peak_speed", "peak_accel", "peak_steer_rate_deg_s", "peak_lateral_accel",
    "standstill_time", "standstill_phases", "gear_changes", "slowed_for_steer_rate", "time_added_for_steer_rate",
    "steer_jump_in_motion_deg", "speed_limit", "accel_limit", "steer_rate_limit_deg_s", "motion_warnings",
}
KEYS = {
    "lanechange": {
        "manoeuvre", "vehicle", "curve", "speed", "lane_width", "max_lat_accel", "max_steer_deg", "steer_limit_deg",
        "transfer_length", "governed_by", "x_steer", "x_lat_accel", "x_steer_rate", "peak_steer_deg", "peak_steer_x",
        "peak_curvature", "min_radius", "peak_lateral_accel_at_speed", "end_steer_jump_deg", "path_length",
        "feasible", "reason",
    },
    "overtake": {
        "manoeuvre", "vehicle", "curve", "speed", "obstacle_speed", "obstacle_moving", "obstacle_length",
        "obstacle_width", "offset", "clearance", "gap_ahead", "max_lat_accel", "max_steer_deg", "steer_limit_deg",
        "transfer_length", "governed_by", "x_steer", "x_lat_accel", "x_steer_rate", "peak_steer_deg", "lateral_gap",
        "start_distance", "start_gap", "straight_length", "straight_relative", "obstacle_travel_on_straight",
        "total_length", "path_length", "obstacle_travel", "return_gap", "end_gap", "min_clearance",
        "min_clearance_leg", "obstacle_start", "obstacle_end", "legs", "feasible", "reason",
    },
    "shift": {
        "manoeuvre", "vehicle", "curve", "offset", "advance", "max_steer_deg", "space_ahead", "space_behind", "x_min",
        "order", "strategy", "intermediate", "needed_ahead", "needed_behind", "spare_ahead", "spare_behind", "legs",
        "options", "path_length", "feasible", "reason",
    },
    "connect": {
        "manoeuvre", "vehicle", "curve", "reverse", "start", "goal", "chord_length", "chord_heading_deg",
        "start_angle_to_chord_deg", "goal_angle_to_chord_deg", "transitional", "legs", "peak_steer_deg",
        "steer_limit_deg", "path_length", "feasible", "reason",
    },
}
FEASIBLE = {
    "lanechange": ["--speed", "25"],
    "overtake": ["--obstacle-length", "4.5", "--obstacle-speed", "5"],
    "shift": ["--offset", "1.5", "--space-ahead", "5"],
    "connect": ["--from", "0,0,0", "--to", "12,3,20"],
}


def _rows(text: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(text)))


@pytest.mark.parametrize("command", list(KEYS))
def test_json_is_one_object_with_the_documented_keys(ffplan, command):
    run = ffplan(command, *FEASIBLE[command], "--json")
    assert run.code == 0, run.err
    data = json.loads(run.out)
    assert set(data) == KEYS[command] | SUMMARY_KEYS
    assert data["manoeuvre"] == command and data["feasible"] is True and data["reason"] == ""
    assert data["duration"] > 0 and run.err == ""


def test_lanechange_reports_x_and_the_motion_in_a_table(ffplan):
    run = ffplan("lanechange", "--speed", "25", "--vehicle", "truck")
    assert run.code == 0
    data = json.loads(ffplan("lanechange", "--speed", "25", "--vehicle", "truck", "--json").out)
    for text in ("transfer length X", f"{data['transfer_length']:.3f}", "lateral acceleration", "duration",
                 "peak steering rate", "peak lateral acceleration", "feasible"):
        assert text in run.out, text


def test_lanechange_x_grows_with_speed_on_the_command_line(ffplan):
    x = [json.loads(ffplan("lanechange", "--speed", v, "--json").out)["transfer_length"] for v in ("10", "20", "30")]
    assert x[0] < x[1] < x[2]


def test_infeasible_answers_exit_1_with_the_reason_in_numbers(ffplan):
    cases = [
        (["lanechange", "--speed", "25", "--curve", "cubic"], ["jump from 0° to", "standstill", "quintic"]),
        (["overtake", "--obstacle-length", "4.5", "--speed", "10", "--obstacle-speed", "12"],
         ["12 m/s is not below the vehicle's 10 m/s"]),
        (["shift", "--offset", "1.5", "--space-ahead", "2"], ["space ahead 2.00 m is", "m short of the", "m needed"]),
        (["connect", "--from", "0,0,0", "--to", "-10,-2,0"], ["168.7° from the chord", "--reverse"]),
        (["connect", "--from", "0,0,0", "--to", "3,0,80"], ["of steering at", "limit of car is 40°"]),
    ]
    for args, needles in cases:
        for json_flag in ([], ["--json"]):
            run = ffplan(*args, *json_flag)
            assert run.code == 1, (args, run.err)
            assert run.err.startswith("ffplan: infeasible: ") and len(run.err_lines) == 1, run.err
            for needle in needles:
                assert needle in run.err, (needle, run.err)
            if json_flag:
                data = json.loads(run.out)
                assert data["feasible"] is False and data["reason"] == run.err.strip()[len("ffplan: infeasible: "):]


@pytest.mark.parametrize(
    "args,needles",
    [
        (["lanechange"], ["--speed"]),
        (["lanechange", "--speed", "-5"], ["--speed", "m/s"]),
        (["lanechange", "--speed", "inf"], ["--speed", "finite"]),
        (["lanechange", "--speed", "20", "--accel", "0"], ["--accel", "m/s²", "inf for no limit"]),
        (["lanechange", "--speed", "20", "--steer-rate", "nan"], ["--steer-rate", "deg/s"]),
        (["lanechange", "--speed", "20", "--max-lat-accel", "-2"], ["--max-lat-accel", "m/s²"]),
        (["lanechange", "--speed", "20", "--max-steer", "90"], ["--max-steer", "between 0 and 90"]),
        (["lanechange", "--speed", "20", "--lane-width", "0"], ["--lane-width", "metres"]),
        (["lanechange", "--speed", "20", "--png", "x.jpg"], ["--png", ".png, .svg or .pdf"]),
        (["lanechange", "--speed", "20", "--trajectory", "/no/such/dir/t.csv"], ["--trajectory", "does not exist"]),
        (["lanechange", "--speed", "20", "--vehicle", "bus"], ["--vehicle", "known: benchmark-car, car, robot, truck"]),
        (["overtake"], ["--obstacle-length"]),
        (["overtake", "--obstacle-length", "4", "--obstacle-speed", "-1"], ["--obstacle-speed", "m/s"]),
        (["overtake", "--obstacle-length", "4", "--clearance", "-0.1"], ["--clearance", ">= 0"]),
        (["overtake", "--obstacle-length", "4", "--gap-ahead", "nan"], ["--gap-ahead"]),
        (["overtake", "--obstacle-length", "4", "--obstacle-width", "0"], ["--obstacle-width"]),
        (["shift", "--offset", "0", "--space-ahead", "3"], ["--offset", "non-zero"]),
        (["shift", "--offset", "1"], ["--space-ahead"]),
        (["shift", "--offset", "1", "--space-ahead", "-1"], ["--space-ahead", ">= 0"]),
        (["shift", "--offset", "1", "--space-ahead", "3", "--advance", "inf"], ["--advance", "finite"]),
        (["connect", "--from", "1,2", "--to", "3,4,5"], ["--from", "X,Y,HEADING_DEG"]),
        (["connect", "--from", "1,2,3", "--to", "3,4,east"], ["--to", "HEADING_DEG must be a number"]),
        (["connect", "--from", "0,0,0,5", "--to", "10,0,0"], ["--from/--to", "for both configurations"]),
        (["connect", "--from", "0,0,0,50", "--to", "10,0,0,0"], ["--from", "exceeds the car's steering limit 40"]),
        (["connect", "--from", "0,0,0", "--to", "10,0,0", "--curve", "spline"], ["--curve"]),
    ],
)
def test_bad_input_is_one_line_and_exit_2(ffplan, args, needles):
    assert_input_error(ffplan(*args), *needles)


def test_files_are_written_with_their_columns(ffplan, tmp_path):
    for command in KEYS:
        csv_path, traj, png = tmp_path / f"{command}.csv", tmp_path / f"{command}-t.csv", tmp_path / f"{command}.png"
        run = ffplan(command, *FEASIBLE[command], "--csv", str(csv_path), "--trajectory", str(traj), "--png", str(png))
        assert run.code == 0, run.err
        path_rows = _rows(csv_path.read_text())
        assert {"leg", "gear", "s", "x", "y", "heading_deg", "curvature", "steer_deg"} <= set(path_rows[0])
        traj_text = traj.read_text()
        assert traj_text.splitlines()[0] == ",".join(COLUMNS)
        rows = _rows(traj_text)
        assert float(rows[0]["t"]) == 0.0 and {r["gear"] for r in rows} <= {"forward", "reverse", "standstill"}
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary files left


def test_the_trajectory_file_agrees_with_the_json(ffplan, tmp_path):
    traj = tmp_path / "t.csv"
    run = ffplan("shift", "--offset", "1.0", "--space-ahead", "5", "--speed", "1.5", "--accel", "inf", "--steer-rate", "20",
                 "--trajectory", str(traj), "--json")
    data = json.loads(run.out)
    rows = _rows(traj.read_text())
    assert float(rows[-1]["t"]) == pytest.approx(data["duration"], abs=1e-6)
    assert max(abs(float(r["speed"])) for r in rows) == pytest.approx(data["peak_speed"], abs=1e-6) == 1.5
    assert max(abs(float(r["steer_rate_deg_s"])) for r in rows) <= 20.0 + 1e-6
    assert any(float(r["speed"]) < 0 for r in rows)  # the reverse leg
    assert data["gear_changes"] == 1 and data["steer_rate_limit_deg_s"] == 20.0


def test_infeasible_plans_still_write_their_files(ffplan, tmp_path):
    for args in (["shift", "--offset", "1.5", "--space-ahead", "2"], ["connect", "--from", "0,0,0", "--to", "-10,-2,0"],
                 ["lanechange", "--speed", "25", "--curve", "cosine"]):
        png, path_csv, traj = tmp_path / "x.png", tmp_path / "x.csv", tmp_path / "t.csv"
        run = ffplan(*args, "--png", str(png), "--csv", str(path_csv), "--trajectory", str(traj))
        assert run.code == 1
        assert png.read_bytes()[:4] == b"\x89PNG"
        assert path_csv.read_text().startswith("leg,gear,s,x,y")
        assert traj.read_text().splitlines()[0] == ",".join(COLUMNS)
        for p in (png, path_csv, traj):
            p.unlink()


def test_overtake_csv_has_the_clearance_to_the_moving_obstacle(ffplan, tmp_path):
    out = tmp_path / "o.csv"
    run = ffplan("overtake", "--obstacle-length", "4.5", "--obstacle-speed", "5", "--csv", str(out), "--json")
    data = json.loads(run.out)
    rows = _rows(out.read_text())
    clearance = [float(r["clearance"]) for r in rows]
    assert min(clearance) >= data["clearance"] - 1e-5
    assert min(clearance) == pytest.approx(data["min_clearance"], abs=5e-3)
    assert float(rows[-1]["t"]) == pytest.approx(data["duration"], rel=1e-6)


def test_help_everywhere_has_an_example_and_units(ffplan_sub):
    for command in KEYS:
        run = ffplan_sub(command, "--help")
        assert run.code == 0
        assert f"Example: ffplan {command}" in run.out
        for unit in ("m/s", "m/s²", "deg/s"):
            assert unit in run.out, (command, unit)
    listing = ffplan_sub("--help").out
    for command in KEYS:
        assert command in listing


@pytest.mark.parametrize("command", list(KEYS))
def test_json_answers_import_neither_scipy_nor_matplotlib(tmp_path, command):
    proc = subprocess.run([sys.executable, "-X", "importtime", "-m", "ffplan", command, *FEASIBLE[command], "--json"],
                          cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0
    json.loads(proc.stdout)
    imported = {line.split("|")[-1].strip().split(".")[0] for line in proc.stderr.splitlines() if "|" in line}
    assert "numpy" in imported  # the import log is really there
    assert not imported & {"scipy", "matplotlib"}


def test_motion_report_for_other_commands(tmp_path):
    from ffplan.cli.motion import motion_report, motion_rows
    from ffplan.curves import ParallelTransfer, get_curve
    from ffplan.profiles import resolve_vehicle
    from ffplan.route import Leg, Route

    car = resolve_vehicle("car")
    route = Route([Leg(ParallelTransfer(get_curve("cosine"), 6.0, 2.4), reverse=True)])
    out = tmp_path / "park.csv"
    summary = motion_report(route, car, 1.0, 0.5, 30.0, out)
    assert SUMMARY_KEYS <= set(summary)
    assert summary["steer_rate_limit_deg_s"] == 30.0 and summary["standstill_time"] > 0
    assert out.read_text().splitlines()[0] == ",".join(COLUMNS)
    unlimited = motion_report(route, car, 1.0, math.inf, math.inf, None)
    assert unlimited["accel_limit"] is None and unlimited["steer_rate_limit_deg_s"] is None
    assert unlimited["standstill_time"] == 0.0 and unlimited["duration"] < summary["duration"]
    labels = [row[0] for row in motion_rows(summary)]
    for label in ("duration", "peak speed", "peak steering rate", "peak lateral acceleration"):
        assert label in labels

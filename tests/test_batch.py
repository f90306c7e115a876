"""ffplan batch: one answer per job in input order, error rows, formats, identical output for any --jobs,
atomic files, the same numbers as the single commands, and the batch columns as a frozen contract."""

from __future__ import annotations

import contextlib
from types import SimpleNamespace
import csv
import io
import json
import os
import pty
import re
import select
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from conftest import _ffplan_command, assert_input_error
from ffplan.batch import COMMANDS, Command, output_columns, row_by_row, run_batch, run_jobs
from ffplan.batch.io import csv_header, format_csv, format_jsonl
from ffplan.errors import FieldError
from ffplan.manoeuvres.parking import plan_moveoff, plan_park
from ffplan.manoeuvres.tight import plan_moveoff_moves, plan_park_moves
from ffplan.profiles import resolve_vehicle
from ffplan.steering import x_min_for

# --------------------------------------------------------------------------- the frozen contract

XMIN_OPTIONS = [
    'vehicle', 'curve', 'offset', 'max_steer', 'vehicles_dir'
]

XMIN_RESULTS = [
    'vehicle', 'curve', 'offset', 'wheelbase', 'max_steer_deg', 'r_min', 'x_min', 'k1', 'k2',
    'equation', 'continuous_steering'
]

PARK_OPTIONS = [
    'vehicle', 'gap', 'curve', 'offset', 'start', 'length', 'clearance', 'kerb', 'parked_vehicle',
    'max_steer', 'speed', 'accel', 'steer_rate', 'vehicles_dir', 'max_moves'
]

#: Every park and moveoff row ends with these (issue 8: several moves; ``legs`` as a count).
MOVES_RESULTS = [
    'moves', 'max_moves', 'shape', 'legs', 'worst_clearance', 'closest', 'final_lateral_error',
    'final_heading_error_deg', 'multi_move_start_offset', 'multi_move_driven_distance', 'multi_move_gap_min'
]

PARK_RESULTS = [
    'feasible', 'reason', 'vehicle', 'parked_vehicle', 'curve', 'offset', 'gap', 'clearance', 'kerb',
    'length', 'x_min', 'peak_steer_deg', 'max_steer_deg', 'start_offset', 'start_offset_min',
    'start_offset_max', 'start_offset_max_contact', 'start_offset_max_corner', 'corner_test_binding',
    'gap_min', 'one_move_limit', 'clearance_car1', 'clearance_car2', 'clearance_kerb', 'road_sweep',
    'kerb_swing', 'duration', 'driven_distance', 'peak_speed', 'peak_accel', 'peak_steer_rate_deg_s',
    'peak_lateral_accel', 'standstill_time', 'standstill_phases', 'gear_changes',
    'slowed_for_steer_rate', 'time_added_for_steer_rate', 'steer_jump_in_motion_deg', 'speed_limit',
    'accel_limit', 'steer_rate_limit_deg_s', *MOVES_RESULTS
]

MOVEOFF_OPTIONS = [
    'vehicle', 'space_ahead', 'space_behind', 'curve', 'offset', 'length', 'clearance', 'kerb',
    'parked_vehicle', 'max_steer', 'speed', 'accel', 'steer_rate', 'vehicles_dir', 'max_moves'
]

MOVEOFF_RESULTS = [
    'feasible', 'reason', 'vehicle', 'parked_vehicle', 'curve', 'offset', 'space_ahead', 'space_behind',
    'clearance', 'kerb', 'length', 'x_min', 'peak_steer_deg', 'max_steer_deg', 'exit_gap_min',
    'exit_gap_min_corner', 'space_behind_min', 'gap_min', 'clearance_ahead', 'clearance_behind',
    'clearance_kerb', 'road_sweep', 'kerb_swing', 'duration', 'driven_distance', 'peak_speed',
    'peak_accel', 'peak_steer_rate_deg_s', 'peak_lateral_accel', 'standstill_time', 'standstill_phases',
    'gear_changes', 'slowed_for_steer_rate', 'time_added_for_steer_rate', 'steer_jump_in_motion_deg',
    'speed_limit', 'accel_limit', 'steer_rate_limit_deg_s', *MOVES_RESULTS
]

LANECHANGE_OPTIONS = [
    'vehicle', 'speed', 'lane_width', 'max_lat_accel', 'max_steer', 'curve', 'accel', 'steer_rate',
    'vehicles_dir'
]

LANECHANGE_RESULTS = [
    'manoeuvre', 'vehicle', 'curve', 'speed', 'lane_width', 'max_lat_accel', 'max_steer_deg',
    'steer_limit_deg', 'transfer_length', 'governed_by', 'x_steer', 'x_lat_accel', 'x_steer_rate',
    'peak_steer_deg', 'peak_steer_x', 'peak_curvature', 'min_radius', 'peak_lateral_accel_at_speed',
    'end_steer_jump_deg', 'path_length', 'feasible', 'reason', 'duration', 'driven_distance',
    'peak_speed', 'peak_accel', 'peak_steer_rate_deg_s', 'peak_lateral_accel', 'standstill_time',
    'standstill_phases', 'gear_changes', 'slowed_for_steer_rate', 'time_added_for_steer_rate',
    'steer_jump_in_motion_deg', 'speed_limit', 'accel_limit', 'steer_rate_limit_deg_s'
]

OVERTAKE_OPTIONS = [
    'vehicle', 'obstacle_length', 'obstacle_width', 'offset', 'speed', 'obstacle_speed', 'max_steer',
    'max_lat_accel', 'clearance', 'gap_ahead', 'accel', 'steer_rate', 'vehicles_dir', 'curve'
]

OVERTAKE_RESULTS = [
    'manoeuvre', 'vehicle', 'curve', 'speed', 'obstacle_speed', 'obstacle_moving', 'obstacle_length',
    'obstacle_width', 'offset', 'clearance', 'gap_ahead', 'max_lat_accel', 'max_steer_deg',
    'steer_limit_deg', 'transfer_length', 'governed_by', 'x_steer', 'x_lat_accel', 'x_steer_rate',
    'peak_steer_deg', 'lateral_gap', 'start_distance', 'start_gap', 'straight_length',
    'straight_relative', 'obstacle_travel_on_straight', 'total_length', 'path_length',
    'obstacle_travel', 'return_gap', 'end_gap', 'min_clearance', 'min_clearance_leg', 'feasible',
    'reason', 'duration', 'driven_distance', 'peak_speed', 'peak_accel', 'peak_steer_rate_deg_s',
    'peak_lateral_accel', 'standstill_time', 'standstill_phases', 'gear_changes',
    'slowed_for_steer_rate', 'time_added_for_steer_rate', 'steer_jump_in_motion_deg', 'speed_limit',
    'accel_limit', 'steer_rate_limit_deg_s'
]

SHIFT_OPTIONS = [
    'offset', 'space_ahead', 'space_behind', 'advance', 'vehicle', 'curve', 'max_steer', 'speed',
    'accel', 'steer_rate', 'vehicles_dir'
]

SHIFT_RESULTS = [
    'manoeuvre', 'vehicle', 'curve', 'offset', 'advance', 'max_steer_deg', 'space_ahead',
    'space_behind', 'x_min', 'order', 'strategy', 'needed_ahead', 'needed_behind', 'spare_ahead',
    'spare_behind', 'path_length', 'feasible', 'reason', 'duration', 'driven_distance', 'peak_speed',
    'peak_accel', 'peak_steer_rate_deg_s', 'peak_lateral_accel', 'standstill_time', 'standstill_phases',
    'gear_changes', 'slowed_for_steer_rate', 'time_added_for_steer_rate', 'steer_jump_in_motion_deg',
    'speed_limit', 'accel_limit', 'steer_rate_limit_deg_s'
]

CONNECT_OPTIONS = [
    'from', 'to', 'curve', 'reverse', 'vehicle', 'max_steer', 'speed', 'accel', 'steer_rate',
    'vehicles_dir'
]

CONNECT_RESULTS = [
    'manoeuvre', 'vehicle', 'curve', 'reverse', 'chord_length', 'chord_heading_deg',
    'start_angle_to_chord_deg', 'goal_angle_to_chord_deg', 'peak_steer_deg', 'steer_limit_deg',
    'path_length', 'feasible', 'reason', 'duration', 'driven_distance', 'peak_speed', 'peak_accel',
    'peak_steer_rate_deg_s', 'peak_lateral_accel', 'standstill_time', 'standstill_phases',
    'gear_changes', 'slowed_for_steer_rate', 'time_added_for_steer_rate', 'steer_jump_in_motion_deg',
    'speed_limit', 'accel_limit', 'steer_rate_limit_deg_s'
]

HEADER = (
    "row,command,in_vehicle,in_curve,in_offset,in_max_steer,in_vehicles_dir,in_gap,in_start,in_length,"
    "in_clearance,in_kerb,in_parked_vehicle,in_speed,in_accel,in_steer_rate,in_space_ahead,"
    "in_space_behind,in_lane_width,in_max_lat_accel,in_obstacle_length,in_obstacle_width,"
    "in_obstacle_speed,in_gap_ahead,in_advance,in_from,in_to,in_reverse,status,error,vehicle,curve,"
    "offset,wheelbase,max_steer_deg,r_min,x_min,k1,k2,equation,continuous_steering,feasible,reason,"
    "parked_vehicle,gap,clearance,kerb,length,peak_steer_deg,start_offset,start_offset_min,"
    "start_offset_max,start_offset_max_contact,start_offset_max_corner,corner_test_binding,gap_min,"
    "one_move_limit,clearance_car1,clearance_car2,clearance_kerb,road_sweep,kerb_swing,duration,"
    "driven_distance,peak_speed,peak_accel,peak_steer_rate_deg_s,peak_lateral_accel,standstill_time,"
    "standstill_phases,gear_changes,slowed_for_steer_rate,time_added_for_steer_rate,"
    "steer_jump_in_motion_deg,speed_limit,accel_limit,steer_rate_limit_deg_s,space_ahead,space_behind,"
    "exit_gap_min,exit_gap_min_corner,space_behind_min,clearance_ahead,clearance_behind,manoeuvre,speed,"
    "lane_width,max_lat_accel,steer_limit_deg,transfer_length,governed_by,x_steer,x_lat_accel,"
    "x_steer_rate,peak_steer_x,peak_curvature,min_radius,peak_lateral_accel_at_speed,end_steer_jump_deg,"
    "path_length,obstacle_speed,obstacle_moving,obstacle_length,obstacle_width,gap_ahead,lateral_gap,"
    "start_distance,start_gap,straight_length,straight_relative,obstacle_travel_on_straight,total_length,"
    "obstacle_travel,return_gap,end_gap,min_clearance,min_clearance_leg,advance,order,strategy,"
    "needed_ahead,needed_behind,spare_ahead,spare_behind,reverse,chord_length,chord_heading_deg,"
    "start_angle_to_chord_deg,goal_angle_to_chord_deg,moves,max_moves,shape,legs,worst_clearance,closest,"
    "final_lateral_error,final_heading_error_deg,multi_move_start_offset,multi_move_driven_distance,"
    "multi_move_gap_min,road_width,ratio_to_length,vehicle_length,paper_curve,paper_curve_gap_min,in_max_moves,"
    "in_road_width"
)

TURN_OPTIONS = ['vehicle', 'road_width', 'max_moves', 'clearance', 'max_steer', 'speed', 'accel', 'steer_rate',
                'vehicles_dir']
TURN_RESULTS = [
    'feasible', 'reason', 'vehicle', 'road_width', 'clearance', 'max_moves', 'moves', 'legs', 'min_clearance',
    'closest', 'final_heading_error_deg', 'driven_distance', 'duration', 'peak_speed', 'peak_accel',
    'peak_steer_rate_deg_s', 'peak_lateral_accel', 'standstill_time', 'standstill_phases', 'gear_changes',
    'slowed_for_steer_rate', 'time_added_for_steer_rate', 'steer_jump_in_motion_deg', 'speed_limit',
    'accel_limit', 'steer_rate_limit_deg_s'
]
GAPS_OPTIONS = ['vehicle', 'max_moves', 'clearance', 'kerb', 'parked_vehicle', 'vehicles_dir']
GAPS_RESULTS = ['vehicle', 'clearance', 'kerb', 'max_moves', 'moves', 'gap_min', 'ratio_to_length',
                'driven_distance', 'one_move_limit', 'vehicle_length', 'paper_curve', 'paper_curve_gap_min']

FROZEN = {
    "xmin": (XMIN_OPTIONS, XMIN_RESULTS),
    "park": (PARK_OPTIONS, PARK_RESULTS),
    "moveoff": (MOVEOFF_OPTIONS, MOVEOFF_RESULTS),
    "lanechange": (LANECHANGE_OPTIONS, LANECHANGE_RESULTS),
    "overtake": (OVERTAKE_OPTIONS, OVERTAKE_RESULTS),
    "shift": (SHIFT_OPTIONS, SHIFT_RESULTS),
    "connect": (CONNECT_OPTIONS, CONNECT_RESULTS),
    "turn": (TURN_OPTIONS, TURN_RESULTS),
    "gaps": (GAPS_OPTIONS, GAPS_RESULTS),
}


@pytest.mark.parametrize("name", list(FROZEN))
def test_batch_columns_of_each_command_are_frozen(name):
    options, results = FROZEN[name]
    command = COMMANDS[name]
    assert [o.name for o in command.options] == options
    assert [r.name for r in command.results] == results


def test_output_header_is_frozen():
    assert ",".join(output_columns()) == HEADER
    assert csv_header() == HEADER + "\n"


def test_registered_results_are_the_scalar_fields_of_the_single_commands_json():
    car = resolve_vehicle("car")

    def scalars(data: dict) -> list[str]:
        return [k for k, v in data.items() if not isinstance(v, (list, dict)) or k == "legs"]  # legs: a count

    # the plans' as_dict ends with the trajectory's summary, then the moves' keys, as the command's --json does
    assert [r.name for r in COMMANDS["park"].results] == scalars(plan_park_moves(car, 6.2, kerb=0.3).as_dict())
    assert [r.name for r in COMMANDS["park"].results] == scalars(plan_park_moves(car, 4.6).as_dict())
    assert [r.name for r in COMMANDS["moveoff"].results] == scalars(
        plan_moveoff_moves(car, space_behind=1.0).as_dict())
    assert [r.name for r in COMMANDS["xmin"].results] == scalars(x_min_for(car, "quintic").as_dict())


@pytest.mark.parametrize("name,args", [
    ("park", ["--gap", "6.2"]), ("moveoff", []), ("xmin", ["--curve", "cubic"]), ("lanechange", ["--speed", "25"]),
    ("overtake", ["--obstacle-length", "4.5"]), ("shift", ["--offset", "1.5", "--space-ahead", "4"]),
    ("connect", ["--from", "0,0,0", "--to", "0,0,60"]),  # with a transitional configuration: an object
    ("turn", ["--road-width", "5.5"]), ("gaps", ["--max-moves", "2"]),  # issue 8: the same result columns
])
def test_batch_rows_carry_every_scalar_key_of_the_commands_json(ffplan, name, args):
    """The batch result fields are the command's ``--json`` fields as the command line prints them."""
    data = json.loads(ffplan(name, *args, "--json").out)
    data = data[0] if isinstance(data, list) else data
    counted = ("legs",) if name in ("park", "moveoff", "turn") else ()  # a park's legs: a count in batch
    scalars = [k for k, v in data.items() if not isinstance(v, (list, dict)) or k in counted]
    missing = [k for k in scalars if k not in {r.name for r in COMMANDS[name].results}]
    assert not missing, f"{name} --json has fields the batch rows lack: {missing}"
    assert [r.name for r in COMMANDS[name].results] == scalars


ISSUE_4_CASES = [
    ("lanechange", {"speed": "25"}),
    ("lanechange", {"speed": "12", "curve": "cubic", "vehicle": "truck"}),  # infeasible in motion
    ("overtake", {"obstacle_length": "4.5", "speed": "25", "obstacle_speed": "20"}),
    ("overtake", {"obstacle_length": "4.5", "offset": "1.6"}),  # too little room beside it: infeasible
    ("overtake", {"obstacle_length": "4.5", "curve": "fitted"}),  # fitted to the limits in motion: shorter X
    ("overtake", {"obstacle_length": "4.5", "curve": "cosine"}),  # standstill steering at speed: infeasible
    ("overtake", {"obstacle_length": "4.5", "curve": "triangular", "speed": "5"}),  # the paper's name of cosine
    ("shift", {"offset": "1.5", "space_ahead": "4"}),
    ("shift", {"offset": "-1.2", "space_ahead": "1", "space_behind": "3", "max_steer": "35", "speed": "0.5"}),
    ("connect", {"from": "0,0,30,5", "to": "12,4,-10,-3"}),
    ("connect", {"from": "0,0,0", "to": "0,0,60", "steer_rate": "inf"}),
    ("connect", {"from": "0,0,0", "to": "10,2,100"}),  # heading 90° or more from the chord: infeasible
    ("turn", {"road_width": "5.5"}),  # a three-point turn
    ("turn", {"road_width": "8.6", "speed": "0.5", "max_moves": "1"}),  # a U-turn
    ("turn", {"road_width": "5.5", "max_moves": "1"}),  # infeasible in one move
    ("gaps", {"max_moves": "2", "clearance": "0"}),
]


@pytest.mark.slow
@pytest.mark.parametrize("name,options", ISSUE_4_CASES)
def test_an_issue_4_row_is_its_commands_json(ffplan, tmp_path, name, options):
    row = _batch_row(ffplan, tmp_path, {"command": name, **options})
    args = [f"--{k.replace('_', '-')}={v}" for k, v in options.items()]
    single = ffplan(name, *args, "--json")
    assert single.code in (0, 1), single.err
    expected = json.loads(single.out)
    assert row["status"] == ("ok" if expected.get("feasible", True) else "infeasible")
    if "legs" in FROZEN[name][1]:
        expected["legs"] = len(expected["legs"])  # a count in batch
    for key in FROZEN[name][1]:
        assert row[key] == expected[key], key


def test_an_overtake_row_takes_the_curve_of_ffplan_overtake_curve(ffplan, tmp_path):
    """The batch ``curve`` column of overtake: the CLI's default (quintic), names and rules."""
    rows = {curve: _batch_row(ffplan, tmp_path, {"command": "overtake", "obstacle_length": "4.5", "curve": curve})
            for curve in ("", "quintic", "fitted", "cubic")}
    assert rows[""]["curve"] == "quintic" and rows[""]["transfer_length"] == rows["quintic"]["transfer_length"]
    assert rows["fitted"]["status"] == "ok" and rows["fitted"]["curve"] == "fitted"
    # fitted to the same limits, never longer than the quintic (issue 9)
    assert rows["fitted"]["transfer_length"] <= rows["quintic"]["transfer_length"] + 1e-9
    assert rows["cubic"]["status"] == "infeasible" and "standstill" in rows["cubic"]["reason"]
    (tmp_path / "bad.jsonl").write_text(json.dumps({"command": "overtake", "obstacle_length": "4.5",
                                                    "curve": "spline"}) + "\n")
    bad = ffplan("batch", "bad.jsonl", "--format", "jsonl")  # an error row: exit 1, the other rows answered
    assert bad.code == 1 and "column 'curve': unknown curve 'spline'; valid: quintic" in bad.err


# --------------------------------------------------------------------------- helpers


def write_csv(path: Path, rows: list[dict[str, object]], header: list[str] | None = None) -> Path:
    header = header or list(dict.fromkeys(k for row in rows for k in row))
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, header, restval="")
        writer.writeheader()
        writer.writerows(rows)
    return path


def read_answers(text: str) -> list[dict[str, str]]:
    rows = list(csv.DictReader(io.StringIO(text)))
    return rows


MIXED = [
    {"command": "xmin", "vehicle": "truck", "curve": "cubic"},
    {"command": "park", "vehicle": "car", "gap": "6.2"},
    {"command": "park", "vehicle": "car", "gap": "4.9", "max_moves": "1"},  # too short for one move: infeasible
    {"command": "moveoff", "vehicle": "car", "space_ahead": "1.8"},
    {"command": "uturn", "vehicle": "car"},  # no such command
    {"command": "park", "vehicle": "car", "gap": "six"},  # bad number
    {"command": "xmin", "vehicle": "missing/van.yaml"},  # missing vehicle file
    {"command": "xmin", "vehicle": "car", "gap": "6"},  # a column xmin does not take
    {"command": "xmin", "vehicle": "robot", "curve": "triangular", "offset": "1.5", "max_steer": "35"},
]


def test_count_order_status_and_errors_of_a_mixed_csv(ffplan, tmp_path):
    write_csv(tmp_path / "jobs.csv", MIXED)
    run = ffplan("batch", "jobs.csv")
    assert run.code == 1, run.err  # every row answered, some are error rows
    rows = read_answers(run.out)
    assert run.out.splitlines()[0] == HEADER
    assert len(rows) == len(MIXED)
    assert [r["row"] for r in rows] == [str(i) for i in range(1, len(MIXED) + 1)]
    assert [r["command"] for r in rows] == [job["command"] for job in MIXED]
    assert [r["status"] for r in rows] == ["ok", "ok", "infeasible", "ok", "error", "error", "error", "error", "ok"]
    errors = [r["error"] for r in rows]
    assert errors[4] == ("row 5 (line 6): unknown command 'uturn'; did you mean 'turn'? batch runs xmin, park, "
                         "moveoff, lanechange, overtake, shift, connect, turn, gaps")
    assert errors[5] == "row 6 (line 7): column 'gap': must be a number of metres, got 'six'"
    assert errors[6] == "row 7 (line 8): column 'vehicle': no such profile file 'missing/van.yaml'"
    assert errors[7].startswith("row 8 (line 9): column 'gap' is not an option of xmin")
    assert all(r["error"] == "" for r in rows if r["status"] != "error")
    # echoes are the raw cells; results the --json fields
    assert rows[8]["in_curve"] == "triangular" and rows[8]["curve"] == "cosine"
    assert rows[8]["in_offset"] == "1.5" and float(rows[8]["offset"]) == 1.5
    assert rows[1]["in_curve"] == "" and rows[1]["curve"] in ("quintic", "cubic", "cosine")
    assert rows[1]["feasible"] == "true" and rows[2]["feasible"] == "false" and "short" in rows[2]["reason"]
    assert rows[1]["clearance"] == "0.05" and rows[1]["kerb"] == ""  # default applied; no kerb is empty
    assert rows[0]["x_min"] and rows[0]["gap_min"] == ""  # xmin rows leave park's columns empty
    assert rows[4]["x_min"] == "" and rows[4]["vehicle"] == ""  # error rows have no results
    # stderr: the first error messages and one summary line, nothing on stdout but CSV
    assert run.err_lines[-1].startswith("ffplan: batch: 9 rows: 4 ok, 1 infeasible, 4 errors in ")
    assert "ffplan: row 5 (line 6): unknown command 'uturn'" in run.err
    assert "... and 1 more error rows" in run.err


def test_exit_0_when_every_row_is_ok_or_infeasible(ffplan, tmp_path):
    write_csv(tmp_path / "jobs.csv", MIXED[:4])
    run = ffplan("batch", "jobs.csv")
    assert run.code == 0
    assert run.err_lines == [run.err_lines[-1]]
    assert run.err_lines[0].startswith("ffplan: batch: 4 rows: 3 ok, 1 infeasible, 0 errors in ")


@pytest.mark.parametrize(
    "job,needles",
    [
        ({"command": "park", "vehicle": "car"}, ["column 'gap' is required by park"]),
        ({"command": "park", "gap": "-1"}, ["column 'gap'", "positive finite number of metres, got '-1'"]),
        ({"command": "park", "gap": "nan"}, ["column 'gap'", "positive finite"]),
        ({"command": "park", "gap": "6", "clearance": "-0.1"}, ["column 'clearance'", ">= 0"]),
        ({"command": "park", "gap": "6", "start": "inf"}, ["column 'start'", "finite"]),
        ({"command": "xmin", "max_steer": "90"}, ["column 'max_steer'", "between 0 and 90"]),
        ({"command": "xmin", "curve": "spline"}, ["column 'curve'", "unknown curve 'spline'", "triangular"]),
        ({"command": "xmin", "curve": "all"}, ["column 'curve'", "one row per curve"]),
        ({"command": "xmin", "curve": "auto"}, ["column 'curve'", "unknown curve 'auto'"]),
        ({"command": "xmin", "max-steer": "30"}, ["column 'max-steer'", "did you mean 'max_steer'?"]),
        ({"command": "park", "gap": "6", "png": "a.png"}, ["column 'png' is not available in batch"]),
        ({"command": "moveoff", "gap": "6"}, ["column 'gap' is not an option of moveoff"]),
        ({"command": "xmin", "vehicle": "bus"}, ["column 'vehicle'", "no vehicle 'bus'", "known: benchmark-car, car, robot, truck"]),
        ({"command": "park", "gap": "6", "parked_vehicle": "bus"}, ["column 'parked_vehicle'", "no vehicle 'bus'"]),
        ({"command": "xmin", "vehicles_dir": "nowhere"}, ["column 'vehicles_dir'", "no such directory 'nowhere'"]),
        ({"command": "pakr", "gap": "6"}, ["unknown command 'pakr'; did you mean 'park'?"]),
        ({"command": "", "gap": "6"}, ["column 'command' is empty"]),
    ],
)
def test_a_malformed_row_is_an_error_row_naming_row_and_column(job, needles):
    answers = run_jobs({k: [v, "xmin" if k == "command" else ""] for k, v in job.items()})
    assert answers.status[0] == "error" and answers.status[1] == "ok"  # the other row is still answered
    assert answers.error[0].startswith("row 1: ")
    for needle in needles:
        assert needle in answers.error[0]


def test_rows_with_too_many_cells_are_errors_and_short_rows_are_padded(ffplan, tmp_path):
    (tmp_path / "jobs.csv").write_text("command,vehicle,curve\nxmin,car,cubic,extra\nxmin,truck\n\nxmin\n")
    rows = read_answers(ffplan("batch", "jobs.csv").out)
    assert [r["status"] for r in rows] == ["error", "ok", "ok"]
    assert rows[0]["error"].startswith("row 1 (line 2): 4 cells, but the header names 3 columns")
    assert rows[1]["curve"] == "quintic"  # the default of a batch xmin row
    assert rows[2]["row"] == "3" and rows[2]["vehicle"] == "car"  # the blank line is not a job
    assert "line 5" not in rows[2]["error"]


def test_header_problems_stop_the_batch_with_exit_2_and_touch_no_output(ffplan, tmp_path):
    (tmp_path / "out.csv").write_text("previous answers\n")
    (tmp_path / "nocommand.csv").write_text("vehicle,gap\ncar,6\n")
    assert_input_error(ffplan("batch", "nocommand.csv", "-o", "out.csv"), "no 'command' column")
    (tmp_path / "twice.csv").write_text("command,gap,gap\npark,6,7\n")
    assert_input_error(ffplan("batch", "twice.csv", "-o", "out.csv"), "column 'gap' twice")
    assert_input_error(ffplan("batch", "absent.csv", "-o", "out.csv"), "no such file 'absent.csv'")
    assert_input_error(ffplan("batch", str(tmp_path), "-o", "out.csv"), "is a directory")
    write_csv(tmp_path / "ok.csv", MIXED[:1])
    assert_input_error(ffplan("batch", "ok.csv", "--jobs", "0"), "--jobs", ">= 1")
    assert_input_error(ffplan("batch", "ok.csv", "--vehicles-dir", "nowhere"), "--vehicles-dir")
    assert_input_error(ffplan("batch", "ok.csv", "--format", "xml"), "--format")
    assert_input_error(ffplan("batch", "ok.csv", "-o", "nodir/out.csv"), "--output", "no such directory 'nodir'")
    assert_input_error(ffplan("batch", "ok.csv", "-o", "."), "--output", "is a directory")
    assert (tmp_path / "out.csv").read_text() == "previous answers\n"
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []


def test_an_unknown_header_column_is_a_warning_and_its_filled_cells_error_rows(ffplan, tmp_path):
    write_csv(tmp_path / "jobs.csv", [{"command": "park", "gap": "6.2", "clearence": "0.1"},
                                      {"command": "park", "gap": "6.2", "clearence": ""}])
    run = ffplan("batch", "jobs.csv")
    assert run.code == 1
    assert "ffplan: warning: jobs.csv: column 'clearence' is not an option of any batch command" in run.err
    assert "did you mean 'clearance'?" in run.err
    assert [r["status"] for r in read_answers(run.out)] == ["error", "ok"]


def test_no_jobs_is_a_header_and_exit_0_but_a_csv_without_a_header_is_bad_input(ffplan, tmp_path):
    (tmp_path / "empty.csv").write_text("")
    assert_input_error(ffplan("batch", "empty.csv"), "empty.csv: empty", "header")
    (tmp_path / "header.csv").write_text("command,vehicle\n")
    assert ffplan("batch", "header.csv").out == HEADER + "\n"
    (tmp_path / "empty.jsonl").write_text("\n")
    run = ffplan("batch", "empty.jsonl", "--format", "jsonl")
    assert run.code == 0 and run.out == "" and "0 rows" in run.err


def test_a_byte_order_mark_and_spaces_around_header_names_are_fine(ffplan, tmp_path):
    (tmp_path / "excel.csv").write_bytes("\ufeffcommand , vehicle\r\nxmin,truck\r\n".encode("utf-8"))
    run = ffplan("batch", "excel.csv")
    assert run.code == 0, run.err
    assert read_answers(run.out)[0]["vehicle"] == "truck"


# --------------------------------------------------------------------------- formats, stdin


def test_jsonl_in_and_out_carry_each_commands_keys_only(ffplan, tmp_path):
    lines = [
        json.dumps({"command": "xmin", "vehicle": "truck", "curve": "cubic"}),
        "",
        json.dumps({"command": "park", "gap": 6.2, "clearance": None, "kerb": "0.3"}),
        "{not json",
        "[1, 2]",
        json.dumps({"command": "park", "gap": True}),
        json.dumps({"command": "uturn", "vehicle": "car", "gap": 30}),
    ]
    (tmp_path / "jobs.jsonl").write_text("\n".join(lines) + "\n")
    run = ffplan("batch", "jobs.jsonl", "--format", "jsonl")
    assert run.code == 1
    rows = [json.loads(line) for line in run.out.splitlines()]
    assert [r["row"] for r in rows] == [1, 2, 3, 4, 5, 6]
    assert [r["status"] for r in rows] == ["ok", "ok", "error", "error", "error", "error"]
    xmin, park = rows[0], rows[1]
    assert list(xmin) == ["row", "command", *("in_" + o for o in XMIN_OPTIONS), "status", "error", *XMIN_RESULTS]
    assert list(park) == ["row", "command", *("in_" + o for o in PARK_OPTIONS), "status", "error", *PARK_RESULTS]
    assert park["in_gap"] == 6.2 and park["in_kerb"] == "0.3" and park["in_clearance"] is None
    assert park["gap"] == 6.2 and park["kerb"] == 0.3 and park["clearance"] == 0.05
    assert park["feasible"] is True and isinstance(park["clearance_kerb"], float)
    assert xmin["continuous_steering"] is False and xmin["k1"] == 0.0
    assert rows[2]["error"].startswith("row 3 (line 4): not valid JSON")
    assert rows[3]["error"] == "row 4 (line 5): must be a JSON object of column: value, got list"
    assert rows[4]["error"] == "row 5 (line 6): column 'gap': must be a number of metres, got True"
    assert rows[5]["in_vehicle"] == "car" and rows[5]["in_gap"] == 30  # an unknown command's cells are echoed
    assert "x_min" not in rows[5] and "gap_min" not in rows[5]


def test_csv_and_jsonl_carry_the_same_numbers(ffplan, tmp_path):
    write_csv(tmp_path / "jobs.csv", MIXED)
    as_csv = read_answers(ffplan("batch", "jobs.csv").out)
    run = ffplan("batch", "jobs.csv", "-o", "answers.jsonl")  # the format follows -o's extension
    assert run.out == ""
    as_jsonl = [json.loads(line) for line in (tmp_path / "answers.jsonl").read_text().splitlines()]
    # the same jobs as JSON Lines in (by --input-format) give the same answers
    (tmp_path / "jobs.txt").write_text("".join(json.dumps(job) + "\n" for job in MIXED))
    again = ffplan("batch", "jobs.txt", "--input-format", "jsonl", "--format", "jsonl").out
    def without_lines(rows: list[dict]) -> list[dict]:  # CSV has a header line, JSON Lines not
        return [{**r, "error": r["error"] and re.sub(r" \(line \d+\)", "", r["error"])} for r in rows]

    assert without_lines([json.loads(line) for line in again.splitlines()]) == without_lines(as_jsonl)
    for row_csv, row_json in zip(as_csv, as_jsonl):
        for key, value in row_json.items():
            cell = row_csv[key]
            if value is None:
                assert cell == ""
            elif isinstance(value, bool):
                assert cell == ("true" if value else "false")
            elif isinstance(value, float):
                assert float(cell) == value  # full precision: the cell reads back to the same float
            else:
                assert cell == str(value)


def test_standard_input_and_piping_into_other_programs(ffplan_sub, tmp_path):
    text = "command,vehicle,curve\nxmin,car,quintic\nxmin,truck,cubic\n"
    run = ffplan_sub("batch", "-", stdin=text)
    assert run.code == 0, run.err
    assert [r["vehicle"] for r in read_answers(run.out)] == ["car", "truck"]
    run = ffplan_sub("batch", "-", "--input-format", "jsonl", "--format", "jsonl",
                     stdin='{"command": "xmin", "vehicle": "robot"}\n')
    assert json.loads(run.out)["wheelbase"] == 1.1
    # `ffplan batch big.csv | head -3`: the answers are incomplete, so the run ends by SIGPIPE as the single
    # commands do (not exit 0), without a traceback
    jobs = tmp_path / "big.csv"
    jobs.write_text("command,vehicle\n" + "xmin,car\n" * 20000)
    proc = subprocess.Popen([*_ffplan_command(), "batch", str(jobs), "--jobs", "1"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, cwd=tmp_path)
    head = [proc.stdout.readline() for _ in range(3)]
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == -signal.SIGPIPE
    assert head[0].decode().startswith("row,command,") and head[1].startswith(b"1,xmin,car")
    assert "Traceback" not in err


def test_no_progress_bar_without_a_terminal_but_one_on_a_terminal(ffplan_sub, tmp_path):
    write_csv(tmp_path / "jobs.csv", MIXED[:2])
    run = ffplan_sub("batch", "jobs.csv")
    assert len(run.err_lines) == 1 and run.err_lines[0].startswith("ffplan: batch: 2 rows")
    master, slave = pty.openpty()
    proc = subprocess.Popen([*_ffplan_command(), "batch", "jobs.csv"], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=slave)
    os.close(slave)
    seen = b""
    while True:
        try:
            data = os.read(master, 4096)
        except OSError:  # the other end closed
            break
        if not data:
            break
        seen += data
    os.close(master)
    out = proc.stdout.read().decode()
    assert proc.wait(timeout=60) == 0
    shown = seen.decode(errors="replace")
    assert "rows/s" in shown and "ETA" in shown and "\x1b[" in shown  # a rich progress line, on stderr only
    assert out.startswith(HEADER) and "\x1b" not in out


# --------------------------------------------------------------------------- parallel, identical output


def _mixed_jobs(count: int, seed: int = 7) -> list[dict[str, str]]:
    rng = np.random.default_rng(seed)
    jobs = []
    for i in range(count):
        pick = rng.random()
        if pick < 0.9:
            jobs.append({"command": "xmin", "vehicle": ["car", "truck", "robot"][i % 3],
                         "curve": ["quintic", "cubic", "cosine"][(i // 3) % 3], "offset": f"{rng.uniform(0.5, 4):.4f}"})
        elif pick < 0.95:
            jobs.append({"command": "park", "gap": f"{rng.uniform(4.5, 8):.3f}", "clearance": f"{rng.uniform(0, 0.2):.3f}"})
        elif pick < 0.98:
            jobs.append({"command": "moveoff", "space_ahead": f"{rng.uniform(0.5, 3):.3f}", "curve": "auto"})
        else:
            jobs.append({"command": ["shift", "park", "xmin"][i % 3], "gap": "x", "offset": "-1"})
    return jobs


@pytest.mark.slow
def test_output_is_identical_bytes_with_one_or_two_jobs(ffplan_sub, tmp_path):
    write_csv(tmp_path / "jobs.csv", _mixed_jobs(5000))  # three chunks: the pool is used
    one = ffplan_sub("batch", "jobs.csv", "--jobs", "1", "-o", "one.csv")
    two = ffplan_sub("batch", "jobs.csv", "--jobs", "2", "-o", "two.csv")
    assert one.code == two.code == 1, (one.err, two.err)
    first, second = (tmp_path / "one.csv").read_bytes(), (tmp_path / "two.csv").read_bytes()
    assert first == second
    assert first.count(b"\n") == 5001


@pytest.mark.slow
@pytest.mark.parametrize("output_format", ["csv", "jsonl"])
def test_library_runs_are_identical_for_any_jobs_and_chunk_placement(tmp_path, output_format):
    source = io.StringIO()
    writer = csv.DictWriter(source, ["command", "vehicle", "curve", "offset", "gap", "clearance", "space_ahead"],
                            restval="")
    writer.writeheader()
    writer.writerows(_mixed_jobs(700, seed=3))
    texts = []
    for jobs in (1, 2, 3):
        sink = io.StringIO()
        summary = run_batch(io.StringIO(source.getvalue()), sink, jobs=jobs, chunk_rows=64,
                            output_format=output_format)
        assert summary.rows == 700
        texts.append(sink.getvalue())
    assert texts[0] == texts[1] == texts[2]


# --------------------------------------------------------------------------- atomic files


def _running_batch(tmp_path: Path, *args: str, stdout=subprocess.DEVNULL) -> subprocess.Popen:
    """``ffplan batch - --jobs 2 ARGS`` fed 7,000 jobs on a pipe that stays open: the run cannot end by itself.

    Chunk 1 (rows 1–2048) goes to the worker, chunk 2 is answered here; chunk 3 goes to the worker once it
    has returned chunk 1, which is then written; chunk 4 waits for more input. So once the first answers
    are out, the run is demonstrably in progress, with its worker started, and it stays so.
    """
    # SIGINT restored to its default: a background job of a script inherits it ignored, and then so would ffplan
    proc = subprocess.Popen([*_ffplan_command(), "batch", "-", "--jobs", "2", *args], cwd=tmp_path,
                            stdin=subprocess.PIPE, stdout=stdout, stderr=subprocess.PIPE,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    rng = np.random.default_rng(1)
    jobs = "".join(f"xmin,{v},{o:.4f}\n" for v, o in zip(rng.choice(["car", "truck"], 7000), rng.uniform(1, 4, 7000)))
    proc.stdin.write(("command,vehicle,offset\n" + jobs).encode())
    proc.stdin.flush()
    return proc


def _wait_for(condition, proc: subprocess.Popen, what: str, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert proc.poll() is None, f"ffplan ended before {what}: {proc.stderr.read().decode()}"
        assert time.monotonic() < deadline, f"no {what} within {timeout} s"
        time.sleep(0.02)


def _temporary_files(directory: Path, name: str) -> list[Path]:
    return [p for p in directory.iterdir() if p.name.startswith(f".{name}.")]


def _output_being_written(pid: int, directory: Path, name: str) -> int:
    """Bytes in the file that process ``pid`` is writing in ``directory`` before it has a name (0: none yet).

    That file is nameless (O_TMPFILE: /proc shows it as ``DIR/#N (deleted)``), or, without O_TMPFILE, a
    temporary named ``.NAME.*``.
    """
    size = 0
    for fd in Path(f"/proc/{pid}/fd").iterdir():
        try:
            target = os.readlink(fd)
        except OSError:
            continue
        if target.startswith(f"{directory}/#") or target.startswith(f"{directory}/.{name}."):
            with contextlib.suppress(OSError):
                size = max(size, os.stat(fd).st_size)
    return size


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_an_interrupted_run_leaves_no_file_under_the_final_name(tmp_path, sig):
    (tmp_path / "out.csv").write_text("previous answers\n")
    proc = _running_batch(tmp_path, "-o", "out.csv")
    try:
        # the first chunk's answers, from the worker, have reached the temporary file
        _wait_for(lambda: _output_being_written(proc.pid, tmp_path, "out.csv") > 0, proc,
                  "answers in the temporary file")
        proc.send_signal(sig)
        proc.wait(timeout=60)  # with its input still open: only the signal can have ended it
        err = proc.stderr.read()
    finally:
        proc.kill()
        proc.stdin.close()
    assert proc.returncode == 130, err
    assert err.decode() == "ffplan: interrupted\n"  # nothing else: no traceback of a worker or the fork server
    assert (tmp_path / "out.csv").read_text() == "previous answers\n"
    assert not _temporary_files(tmp_path, "out.csv")


def _descendants(pid: int) -> set[int]:
    """Processes below ``pid`` (Linux /proc), by parent links."""
    parents: dict[int, int] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            parents[int(entry.name)] = int(stat.rsplit(")", 1)[1].split()[1])
    found, frontier = set(), {pid}
    while frontier:
        frontier = {child for child, parent in parents.items() if parent in frontier} - found
        found |= frontier
    return found


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc to find the workers")
def test_a_killed_run_leaves_no_worker_fork_server_or_resource_tracker(tmp_path):
    proc = _running_batch(tmp_path, stdout=subprocess.PIPE)
    try:
        ready, _, _ = select.select([proc.stdout], [], [], 120)
        assert ready, "no answer within 120 s"
        assert proc.stdout.readline().startswith(b"row,command,")
        ready, _, _ = select.select([proc.stdout], [], [], 120)
        assert ready, "no answer within 120 s"
        assert proc.stdout.readline().startswith(b"1,xmin,")  # the worker's first answer: the run is under way
        helpers = _descendants(proc.pid)
        assert helpers  # the fork server and a worker (and the resource tracker)
        proc.kill()
        proc.wait(timeout=60)
        # `ffplan batch ... | gzip` ends: every process holding the pipe has gone
        deadline = time.monotonic() + 60
        while True:
            ready, _, _ = select.select([proc.stdout], [], [], max(0.0, deadline - time.monotonic()))
            assert ready, "the output pipe is still held open 60 s after the kill"
            if not os.read(proc.stdout.fileno(), 65536):
                break
        # and each ends (the last ones may still be exiting when the pipe closes)
        while [pid for pid in helpers if _alive(pid)]:
            left = {pid: Path(f"/proc/{pid}/cmdline").read_bytes() for pid in helpers if _alive(pid)}
            assert time.monotonic() < deadline, f"still running after 60 s: {left}"
            time.sleep(0.05)
    finally:
        proc.kill()
        for pid in _descendants(proc.pid):
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)


def test_a_run_killed_while_writing_its_output_file_leaves_nothing_behind(tmp_path):
    # kill -KILL: no handler runs, yet the answers being written have no name yet (O_TMPFILE)
    if not hasattr(os, "O_TMPFILE"):
        pytest.skip("needs Linux O_TMPFILE")
    (tmp_path / "out.csv").write_text("previous answers\n")
    proc = _running_batch(tmp_path, "-o", "out.csv")
    try:
        _wait_for(lambda: _output_being_written(proc.pid, tmp_path, "out.csv") > 0, proc,
                  "answers in the file being written")
        helpers = _descendants(proc.pid)
        proc.kill()
        proc.wait(timeout=60)
    finally:
        proc.kill()
        proc.stdin.close()
        for pid in _descendants(proc.pid) | locals().get("helpers", set()):
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]
    assert (tmp_path / "out.csv").read_text() == "previous answers\n"


def test_a_run_that_fails_midway_leaves_the_previous_file(ffplan, tmp_path):
    good = "".join("xmin,car\n" for _ in range(5000)).encode()
    (tmp_path / "jobs.csv").write_bytes(b"command,vehicle\n" + good + b"xmin,\xff\xfe\n")
    (tmp_path / "out.csv").write_text("previous answers\n")
    assert_input_error(ffplan("batch", "jobs.csv", "-o", "out.csv"), "not UTF-8")
    assert (tmp_path / "out.csv").read_text() == "previous answers\n"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.csv.")]
    write_csv(tmp_path / "jobs.csv", MIXED)
    assert ffplan("batch", "jobs.csv", "-o", "out.csv").code == 1  # error rows: a complete answer, written
    assert (tmp_path / "out.csv").read_text().startswith(HEADER)


# --------------------------------------------------------------------------- the same numbers as the single commands


def _batch_row(ffplan, tmp_path, job: dict[str, str]) -> dict:
    (tmp_path / "one.jsonl").write_text(json.dumps(job) + "\n")
    run = ffplan("batch", "one.jsonl", "--format", "jsonl")
    assert run.code == 0, run.err
    return json.loads(run.out)


def _van(directory: Path) -> Path:
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / "van.yaml"
    path.write_text("name: van\nwidth: 2.0\nfront_overhang: 0.9\nwheelbase: 3.3\nrear_overhang: 1.1\n"
                    "max_steer_deg: 35\noffset: 2.8\n")
    return path


PARK_CASES = [
    {"gap": "6.2"},
    {"gap": "4.9"},
    {"gap": "7", "curve": "quintic", "offset": "2.6", "clearance": "0.1", "kerb": "0.3"},
    {"gap": "6.5", "start": "0.9", "length": "6.3", "curve": "cubic"},
    {"gap": "14", "vehicle": "truck", "parked_vehicle": "car", "max_steer": "38"},
    {"gap": "9", "vehicle": "profiles/van.yaml", "clearance": "0", "kerb": "0.05"},
    {"gap": "6.2", "speed": "0.7", "steer_rate": "20"},  # with the trajectory figures
    {"gap": "5.6", "curve": "quintic", "accel": "inf"},
    {"gap": "4.6"},  # several moves (issue 8)
    {"gap": "4.6", "max_moves": "1"},  # the one-move answer: infeasible
    {"gap": "4.8", "kerb": "0.2", "speed": "0.7"},  # several moves, with the trajectory of every move
]
#: The trajectory figures: in a batch row only when it gives speed, accel or steer_rate (each costs ~1 ms).
MOTION_KEYS = set(PARK_RESULTS[PARK_RESULTS.index("duration"):PARK_RESULTS.index("steer_rate_limit_deg_s") + 1])


def _compared(keys, options):
    motion = any(k in options for k in ("speed", "accel", "steer_rate"))
    return [k for k in keys if motion or k not in MOTION_KEYS]


@pytest.mark.parametrize("options", PARK_CASES)
def test_a_park_row_is_the_park_commands_json(ffplan, tmp_path, options):
    _van(tmp_path / "profiles")
    row = _batch_row(ffplan, tmp_path, {"command": "park", **options})
    args = [f"--{k.replace('_', '-')}={v}" for k, v in options.items()]
    single = ffplan("park", *args, "--json")
    assert single.code in (0, 1)
    expected = json.loads(single.out)
    assert row["status"] == ("ok" if expected["feasible"] else "infeasible")
    expected["legs"] = len(expected["legs"])
    for key in _compared(PARK_RESULTS, options):
        assert row[key] == expected[key], key  # the same floats, to the last bit
    if not any(k in options for k in ("speed", "accel", "steer_rate")):
        assert all(row[key] is None for key in MOTION_KEYS)


MOVEOFF_CASES = [
    {},
    {"space_ahead": "1.8", "space_behind": "0.5"},
    {"space_ahead": "0.4", "curve": "auto", "kerb": "0.2", "clearance": "0.1"},
    {"vehicle": "truck", "parked_vehicle": "robot", "offset": "3.0", "length": "14"},
    {"space_ahead": "2", "speed": "1.5"},
    {"space_ahead": "0.5", "space_behind": "0.5"},  # several moves (issue 8)
]


@pytest.mark.parametrize("options", MOVEOFF_CASES)
def test_a_moveoff_row_is_the_moveoff_commands_json(ffplan, tmp_path, options):
    row = _batch_row(ffplan, tmp_path, {"command": "moveoff", **options})
    args = [f"--{k.replace('_', '-')}={v}" for k, v in options.items()]
    expected = json.loads(ffplan("moveoff", *args, "--json").out)
    expected["legs"] = len(expected["legs"])
    for key in _compared(MOVEOFF_RESULTS, options):
        assert row[key] == expected[key], key


@pytest.mark.parametrize("options", [
    {"curve": "quintic"},
    {"curve": "cubic", "vehicle": "truck"},
    {"curve": "triangular", "offset": "3", "max_steer": "30"},
    {"curve": "quintic", "vehicle": "robot", "offset": "0.7", "max_steer": "44.5"},
])
def test_an_xmin_row_is_the_xmin_commands_json(ffplan, tmp_path, options):
    row = _batch_row(ffplan, tmp_path, {"command": "xmin", **options})
    args = [f"--{k.replace('_', '-')}={v}" for k, v in options.items()]
    (expected,) = json.loads(ffplan("xmin", *args, "--json").out)
    for key in XMIN_RESULTS:
        if key in ("x_min", "k1", "k2"):
            # the single command computes one case on numpy scalars, the batch on arrays: the quintic's
            # bisection can round the last bit differently (see docs/batch.md)
            assert row[key] == pytest.approx(expected[key], rel=1e-13, abs=1e-15), key
        else:
            assert row[key] == expected[key], key


# --------------------------------------------------------------------------- vehicles


def test_vehicle_files_are_relative_to_the_current_directory(ffplan_sub, tmp_path):
    work, data = tmp_path / "work", tmp_path / "data"
    _van(work / "profiles")
    data.mkdir()
    write_csv(data / "jobs.csv", [
        {"command": "xmin", "vehicle": "profiles/van.yaml"},
        {"command": "xmin", "vehicle": "van", "vehicles_dir": "profiles"},
        {"command": "xmin", "vehicle": "van"},
    ])
    run = ffplan_sub("batch", str(data / "jobs.csv"), cwd=work)
    rows = read_answers(run.out)
    assert [r["status"] for r in rows] == ["ok", "ok", "error"]
    assert rows[0]["wheelbase"] == rows[1]["wheelbase"] == "3.3"
    assert "no vehicle 'van'" in rows[2]["error"]
    # --vehicles-dir is the default directory of every row; $FFPLAN_VEHICLES reaches the workers too
    assert read_answers(ffplan_sub("batch", str(data / "jobs.csv"), "--vehicles-dir", "profiles", cwd=work).out)[2][
        "status"] == "ok"
    many = data / "many.csv"
    write_csv(many, [{"command": "xmin", "vehicle": "van"}] * 5000)
    run = ffplan_sub("batch", str(many), "--jobs", "2", cwd=tmp_path, env={"FFPLAN_VEHICLES": str(work / "profiles")})
    assert run.code == 0, run.err_lines[:3]


def test_an_invalid_profile_is_an_error_row_naming_the_file_and_field(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nwidth: -2\nfront_overhang: 0.9\nwheelbase: 3.3\nrear_overhang: 1.1\n"
                   "max_steer_deg: 35\noffset: 2.8\n")
    answers = run_jobs({"command": ["xmin", "xmin"], "vehicle": [str(bad), "car"]})
    assert answers.status == ["error", "ok"]
    assert f"column 'vehicle': {bad}: field 'width'" in answers.error[0]


# --------------------------------------------------------------------------- the core as a library


def test_repeated_work_is_computed_once(monkeypatch):
    calls = []
    park = COMMANDS["park"]

    def counting(cases):
        calls.append(cases.size)
        return park.answer(cases)

    monkeypatch.setitem(COMMANDS, "park", replace(park, answer=counting))
    jobs = {"command": ["park"] * 90 + ["xmin"] * 10,
            "gap": ["6.2", "6.20", "7", " 6.2 ", "8"] * 18 + [""] * 10,  # 6.2 written three ways: one case
            "clearance": ["", "0.05", "", "", ""] * 18 + [""] * 10}  # the default, or written out: one case
    answers = run_jobs(jobs)
    assert calls == [3]
    columns = answers.columns()
    assert columns["gap_min"][0] == columns["gap_min"][1] == columns["gap_min"][3]
    assert columns["in_gap"][:4] == ["6.2", "6.20", "7", " 6.2 "]


def test_the_row_by_row_adapter_registers_a_one_case_planner(monkeypatch):
    park = COMMANDS["park"]

    def plan(vehicle, gap, curve, offset, start, length, clearance, kerb, parked_vehicle, max_steer, max_moves,
             **motion):
        if gap > 50:
            raise FieldError("gap", "longer than any street here")
        answer = plan_park_moves(vehicle.with_overrides(max_steer_deg=max_steer), gap, curve=curve, offset=offset,
                                 start=start, length=length, clearance=clearance, kerb=kerb, parked=parked_vehicle,
                                 max_moves=int(max_moves)).as_dict()
        return SimpleNamespace(as_dict=lambda: {**answer, "legs": len(answer["legs"])})  # a count in batch

    monkeypatch.setitem(COMMANDS, "park1", Command("park1", park.options, park.results, row_by_row(plan)))
    cases = {"gap": ["6.2", "4.9", "7", "60"], "kerb": ["", "0.3", "0.2", ""], "curve": ["", "", "quintic", ""],
             "max_steer": ["", "", "36", ""], "max_moves": ["", "1", "", ""]}  # 4.9 m: too short for one move
    vectorised = run_jobs({"command": ["park"] * 4, **cases}).columns()
    adapted = run_jobs({"command": ["park1"] * 4, **cases}).columns()
    assert adapted["status"] == ["ok", "infeasible", "ok", "error"]
    assert adapted["error"][3] == "row 4: field 'gap': longer than any street here"
    # a plan's as_dict carries its trajectory (default limits); a vectorised park row only when it gives limits
    for key in PARK_RESULTS:
        if key not in MOTION_KEYS:
            assert adapted[key][:3] == vectorised[key][:3], key
    assert adapted["speed_limit"][:3] == [1.0, 1.0, 1.0] and vectorised["speed_limit"][:3] == [None, None, None]


def test_columns_in_columns_out_and_the_text_formats_agree():
    answers = run_jobs({"command": ["xmin", "park", "moveoff"], "gap": [None, 6.2, None],
                        "space_ahead": [None, None, "2.0"]})
    columns = answers.columns()
    assert list(columns) == output_columns()
    assert all(len(v) == 3 for v in columns.values())
    assert columns["status"] == ["ok", "ok", "ok"]
    text = format_csv(answers)
    assert text.count("\n") == 3
    lines = [json.loads(line) for line in format_jsonl(answers).splitlines()]
    assert [line["x_min"] for line in lines] == columns["x_min"]


TEXT = st.sampled_from(["", " ", "car", "truck", "bus", "6.2", "0", "-1", "1e3", "nan", "inf", "abc", "quintic",
                        "auto", "triangular", "all", "30", "90", "0.05", "nowhere/x.yaml"])
COMMAND = st.sampled_from(["xmin", "park", "moveoff", "lanechange", "", " park ", "PARK"])


@given(st.lists(st.tuples(COMMAND, TEXT, TEXT, TEXT, TEXT, TEXT), min_size=0, max_size=12))
def test_any_table_gets_one_answer_per_row_and_never_raises(rows):
    names = ["vehicle", "gap", "curve", "max_steer", "clearance"]
    jobs = {"command": [r[0] for r in rows], **{n: [r[k + 1] for r in rows] for k, n in enumerate(names)}}
    answers = run_jobs(jobs, first_row=10)
    assert answers.size == len(rows) and answers.rows == list(range(10, 10 + len(rows)))
    for i, (status, error) in enumerate(zip(answers.status, answers.error)):
        assert status in ("ok", "infeasible", "error")
        assert (error is not None) == (status == "error")
        if error:
            assert error.startswith(f"row {10 + i}: ")
    assert format_csv(answers).count("\n") == len(rows)
    for line in format_jsonl(answers).splitlines():
        json.loads(line)  # strictly valid JSON (no NaN)


# --------------------------------------------------------------------------- dependencies stay light


def test_the_default_install_imports_no_dask_nor_pandas_and_help_no_batch(tmp_path):
    code = (
        "import sys\n"
        "from ffplan.cli import app\n"
        "assert 'ffplan.batch' not in sys.modules, 'ffplan --help must not import the batch runner'\n"
        "import io\n"
        "from ffplan.batch import run_batch\n"
        "out = io.StringIO()\n"
        "run_batch(io.StringIO('command,vehicle,gap\\nxmin,car,\\npark,car,6.2\\n'), out)\n"
        "bad = [m for m in ('dask', 'pandas', 'pyarrow', 'distributed') if m in sys.modules]\n"
        "assert not bad, bad\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def test_only_the_dask_example_mentions_dask_or_pandas():
    import ast

    import ffplan

    offenders = []
    for path in Path(ffplan.__file__).parent.rglob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            if any(n.split(".")[0] in ("dask", "pandas", "distributed") for n in names):
                offenders.append(path.name)
    assert set(offenders) <= {"dask_example.py"}


def test_the_dask_example_says_how_to_install_dask(monkeypatch):
    from ffplan.batch import dask_example

    monkeypatch.setitem(sys.modules, "dask", None)
    with pytest.raises(ImportError, match=r"pip install 'ffplan\[dask\]'"):
        dask_example.answer_csv("jobs.csv")


def test_a_bug_in_one_row_fails_that_row_only(monkeypatch):
    """An unexpected exception (a bug) is an error row naming it; every other row is still answered."""
    park = COMMANDS["park"]

    def fragile(cases):
        if np.any(cases["gap"] > 50):
            raise ZeroDivisionError("float division by zero")
        return park.answer(cases)

    def fragile_plan(vehicle, gap, **options):
        if gap > 50:
            raise RuntimeError("no plan")
        return plan_park(vehicle, gap)

    monkeypatch.setitem(COMMANDS, "fragile", Command("fragile", park.options, park.results, fragile))
    monkeypatch.setitem(COMMANDS, "fragile1", Command("fragile1", park.options, park.results, row_by_row(fragile_plan)))
    for name in ("fragile", "fragile1"):
        answers = run_jobs({"command": [name] * 3, "gap": ["6.2", "60", "4.9"],
                            "max_moves": ["", "", "1"]})  # 4.9 m: too short for one move
        assert answers.status == ["ok", "error", "infeasible"]
        assert answers.error[1].startswith("row 2: internal error: ")
        assert "please report it" in answers.error[1]
        assert answers.columns()["gap_min"][0] == run_jobs({"command": ["park"], "gap": ["6.2"]}).columns()["gap_min"][0]


def test_command_names_are_case_insensitive_like_curve_names():
    answers = run_jobs({"command": ["PARK", " Park ", "xMin"], "gap": ["6.2", "6.2", ""]})
    assert answers.status == ["ok", "ok", "ok"]
    assert answers.commands == ["PARK", " Park ", "xMin"]  # echoed as given


def test_an_output_that_is_the_input_file_is_refused_and_the_jobs_kept(ffplan, tmp_path):
    jobs = tmp_path / "jobs.csv"
    jobs.write_text("command,vehicle\nxmin,car\n")
    (tmp_path / "link.csv").symlink_to(jobs)
    for output in ("jobs.csv", "./jobs.csv", "link.csv"):
        run = ffplan("batch", "jobs.csv", "-o", output)
        assert_input_error(run, "--output", "input file")
        assert jobs.read_text() == "command,vehicle\nxmin,car\n"

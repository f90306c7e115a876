"""Defects found by a hostile review of this stage (multi-move, turn, gaps, curves, batch), each pinned by a test."""

from __future__ import annotations

import pytest

from conftest import assert_input_error


@pytest.fixture
def jobs(tmp_path):
    path = tmp_path / "jobs.csv"
    path.write_text("command,offset\nxmin,2.0\n", encoding="utf-8")
    return path


def test_batch_of_an_empty_path_says_an_empty_path_not_a_directory(ffplan):
    run = ffplan("batch", "")
    assert_input_error(run, "argument FILE", "an empty path", "'-' for standard input")
    assert "directory" not in run.err


@pytest.mark.parametrize("flag", ["-o", "--output"])
def test_batch_output_to_an_empty_path_says_an_empty_path(ffplan, jobs, flag):
    run = ffplan("batch", str(jobs), flag, "")
    assert_input_error(run, "option --output", "an empty path")
    assert "directory" not in run.err


def test_batch_help_lists_every_batch_command(ffplan):
    from ffplan.batch import COMMANDS

    text = " ".join(ffplan("batch", "--help").out.split())
    listed = text.split("command is any planning command:")[1].split("(case")[0]
    assert {name.strip(" ,") for name in listed.split()} == set(COMMANDS)


# --- the library: bad arguments are a FieldError (a ValueError) naming the argument, at the call --------------

@pytest.mark.parametrize("call, name", [
    (lambda lib: lib.park("car", gap=None), "gap"),
    (lambda lib: lib.park("car", gap=[6.2]), "gap"),
    (lambda lib: lib.park("car", gap=__import__("numpy").array([6.2, 7.0])), "gap"),
    (lambda lib: lib.park("car", gap=6 + 0j), "gap"),
    (lambda lib: lib.park("car", gap=True), "gap"),
    (lambda lib: lib.park("car", gap="six"), "gap"),
    (lambda lib: lib.park("car", gap=6.2, clearance="x"), "clearance"),
    (lambda lib: lib.park("car", gap=6.2, speed=0), "speed"),
    (lambda lib: lib.park("car", gap=6.2, accel=-1), "accel"),
    (lambda lib: lib.park("car", gap=4.6, max_moves=True), "max_moves"),
    (lambda lib: lib.park("car", gap=4.6, tolerance=(0.01,)), "tolerance"),
    (lambda lib: lib.park("car", gap=4.6, tolerance="0.01,0.5"), "tolerance"),
    (lambda lib: lib.park("car", gap=4.6, tolerance=(-1, 0.5)), "tolerance"),
    (lambda lib: lib.park("car", gap=4.6, tolerance=(float("nan"), 0.5)), "tolerance"),
    (lambda lib: lib.moveoff("car", space_ahead="x"), "space_ahead"),
    (lambda lib: lib.turn("car", road_width=1e308), "road_width"),
    (lambda lib: lib.turn("car", road_width=6, max_moves=2.0), "max_moves"),
    (lambda lib: lib.turn("car", road_width=6, speed=float("inf")), "speed"),
    (lambda lib: lib.overtake("car", obstacle_length="x"), "obstacle_length"),
    (lambda lib: lib.shift("car", offset=None, space_ahead=3.0), "offset"),
    (lambda lib: lib.lanechange("car", speed=[20]), "speed"),
    (lambda lib: lib.x_min("car", offset=-1.0), "offset"),
    (lambda lib: lib.x_min("car", offset=0.0), "offset"),
    (lambda lib: lib.x_min("car", offset=[1.0, float("nan")]), "offset"),
    (lambda lib: lib.x_min("car", offset=["a"]), "offset"),
    (lambda lib: lib.x_min("car", max_steer_deg=[30, 95]), "max_steer_deg"),
], ids=range(26))
def test_a_bad_library_argument_is_a_value_error_naming_it(call, name):
    import warnings

    import ffplan as lib
    from ffplan.errors import FieldError

    with warnings.catch_warnings():
        warnings.simplefilter("error")  # 1e308 used to overflow with a RuntimeWarning in the turn planner
        with pytest.raises(FieldError) as caught:
            call(lib)
    assert isinstance(caught.value, ValueError)
    assert caught.value.field == name, str(caught.value)


def test_the_library_keeps_taking_what_it_took():
    import numpy as np

    import ffplan as lib

    assert lib.park("car", gap=np.float64(6.2), max_moves=np.int64(3)).feasible
    assert lib.park("car", gap=np.array(6.2), accel=None, steer_rate_deg_s=float("inf")).feasible
    assert lib.park("car", gap=4.6, tolerance=[0.02, 1.0]).moves == 3
    assert lib.turn("car", road_width=8.6).moves == 1
    assert lib.x_min("car", curve="cosine", offset=[1.2, 2.4]).round(3).tolist() == [4.116, 5.82]
    assert lib.x_min("car", offset=np.array([], dtype=float)).shape == (0,)


@pytest.mark.parametrize("plan", [None, "plan", 3.0])
def test_trajectory_of_something_that_is_not_a_plan_is_a_type_error_naming_plan(plan):
    import ffplan as lib

    with pytest.raises(TypeError, match="plan: must be a plan"):
        lib.trajectory(plan)


@pytest.mark.parametrize("jobs, needle", [
    (5, "jobs: must be a mapping"),
    ([("command", ["xmin"])], "jobs: must be a mapping"),
    ({"command": "xmin"}, "column 'command' must be a sequence"),  # was four rows: 'x', 'm', 'i', 'n'
    ({"command": ["xmin"], "offset": 2.0}, "column 'offset' must be a sequence"),
])
def test_run_jobs_refuses_columns_that_are_not_columns(jobs, needle):
    import ffplan as lib

    with pytest.raises(TypeError, match=needle):
        lib.run_jobs(jobs)


# --- contradictory options: --max-moves N > 1 with an option under which one move only is planned -------------

@pytest.mark.parametrize("args, clash", [
    (("park", "--gap", "4.6", "--curve", "quintic", "--max-moves", "5"), "--curve quintic"),
    (("park", "--gap", "4.6", "--max-moves", "3", "--start", "1.0"), "--start 1.0"),
    (("park", "--gap", "4.6", "--length", "7", "--max-moves", "2"), "--length 7.0"),
    (("moveoff", "--space-ahead", "1", "--space-behind", "0.3", "--length", "7", "--max-moves", "4"), "--length 7.0"),
])
def test_max_moves_with_an_option_that_plans_one_move_is_bad_input_naming_both(ffplan, args, clash):
    # it was exit 1 "gap 4.60 m is 0.93 m short of the 5.53 m the quintic curve needs": --max-moves silently unused
    run = ffplan(*args)
    assert_input_error(run, "option --max-moves", "one move", clash, "drop --max-moves")


@pytest.mark.parametrize("args, code", [
    (("park", "--gap", "4.6", "--curve", "quintic"), 1),  # the default --max-moves: the one-move answer, as ever
    (("park", "--gap", "4.6", "--curve", "quintic", "--max-moves", "1"), 1),
    (("park", "--gap", "4.6", "--curve", "auto", "--max-moves", "5"), 0),
    (("moveoff", "--space-ahead", "1", "--space-behind", "0.3", "--max-moves", "4"), 0),
])
def test_max_moves_alone_or_with_one_move_options_answers_as_before(ffplan, args, code):
    assert ffplan(*args).code == code


# --- gaps: a row is a gap that park parks in, or none -----------------------------------------------------------

@pytest.mark.parametrize("args", [("--kerb", "0"), ("--clearance", "1")], ids=["kerb at the parked line", "clearance"])
def test_gaps_reports_no_gap_where_park_parks_at_none(ffplan, args):
    # a kerb at the parked line leaves no room for the 5 cm clearance at the end; a 1 m clearance cannot be kept
    # beside car 1 at the car's offset (2.4 - 1.6 = 0.8 m): park refuses every gap, so gaps must not list one
    # (it listed 5.370 m and 10.059 m for every move count)
    import json

    for gap in ("5.5", "12", "30"):
        park = ffplan("park", "--gap", gap, *args, "--json")
        assert park.code == 1, (gap, park.out[:300])
    run = ffplan("gaps", "--max-moves", "3", *args, "--json")
    assert run.code == 0, run.err
    answer = json.loads(run.out)
    assert [r["gap_min"] for r in answer["rows"]] == [None, None, None]
    assert answer["gap_min"] is None and answer["paper_curve"] is None and answer["paper_curve_gap_min"] is None
    table = ffplan("gaps", "--max-moves", "2", *args)
    assert table.code == 0 and "none parks here" in " ".join(table.out.split())


def test_park_says_why_no_gap_parks_rather_than_naming_a_one_move_gap_that_does_not(ffplan):
    run = ffplan("park", "--gap", "4.9", "--kerb", "0")
    assert run.code == 1
    assert run.err_lines[0].startswith("ffplan: infeasible: no gap parks in 1 to 15 moves here")
    assert "the kerb must be at least" in run.err
    assert "up to the one-move gap" not in run.err


def test_gaps_rows_still_agree_with_park_where_the_kerb_allows_a_park(ffplan):
    import json

    answer = json.loads(ffplan("gaps", "--max-moves", "2", "--kerb", "0.1", "--json").out)
    first = answer["rows"][0]["gap_min"]
    assert first is not None and first > answer["one_move_limit"]
    assert ffplan("park", "--gap", f"{first + 0.01}", "--kerb", "0.1").code == 0
    assert ffplan("park", "--gap", f"{first - 0.01}", "--kerb", "0.1").code == 1


@pytest.mark.slow
def test_curves_marks_the_curves_that_park_at_no_gap(ffplan):
    import json

    answer = json.loads(ffplan("curves", "--kerb", "0", "--json").out)
    assert not any(r["feasible"] for r in answer)  # as park --kerb 0 --curve C refuses every gap
    assert ffplan("park", "--gap", "30", "--kerb", "0", "--curve", "arcs").code == 1
    run = ffplan("curves", "--kerb", "0")
    assert run.code == 0
    text = " ".join(run.out.split())
    assert text.count("✗") == len(answer) + 1 and "parks at no gap here" in text


def test_curves_table_of_a_usable_park_has_no_marks_and_no_negative_zero(ffplan):
    run = ffplan("curves")
    assert run.code == 0
    assert "✗" not in run.out and "-0.0" not in run.out  # arcs is at the limit: -2e-13 % printed as -0.0


# --- vehicles import: the output never replaces the file it reads ------------------------------------------------

AUTOWARE = """/**:
  ros__parameters:
    wheel_base: 2.79
    wheel_tread: 1.64
    front_overhang: 1.0
    rear_overhang: 1.1
    left_overhang: 0.128
    right_overhang: 0.128
    max_steer_angle: 0.70
"""


@pytest.mark.parametrize("spelling", ["same", "dot", "link"])
def test_vehicles_import_onto_its_own_input_is_refused_and_the_input_kept(ffplan, tmp_path, spelling):
    source = tmp_path / "aw.yaml"
    source.write_text(AUTOWARE, encoding="utf-8")
    (tmp_path / "link.yaml").symlink_to(source)
    given = {"same": "aw.yaml", "dot": "./aw.yaml", "link": "link.yaml"}[spelling]
    run = ffplan("vehicles", "import", given, "-o", "aw.yaml" if spelling == "link" else given)
    assert_input_error(run, "option --output", "is the input file", "another file")
    assert source.read_text(encoding="utf-8") == AUTOWARE  # it was replaced by the ffplan profile


def test_vehicles_import_to_dash_writes_stdout_named_after_the_input(ffplan, tmp_path):
    (tmp_path / "aw.yaml").write_text(AUTOWARE, encoding="utf-8")
    run = ffplan("vehicles", "import", "aw.yaml", "-o", "-")
    assert run.code == 0, run.err  # it was "the profile's name ... got '-'"
    assert "name: aw" in run.out
    assert ffplan("vehicles", "import", "aw.yaml", "-o", "aw2.yaml").code == 0
    assert "name: aw2" in (tmp_path / "aw2.yaml").read_text(encoding="utf-8")


# --- no output replaces the vehicle profile the run reads ---------------------------------------------------------

@pytest.mark.parametrize("args", [
    ("park", "--gap", "6.2", "--vehicle", "my.yaml", "--csv", "my.yaml"),
    ("park", "--gap", "6.2", "--vehicle", "my.yaml", "--trajectory", "./my.yaml"),
    ("park", "--gap", "6.2", "--vehicle", "my.yaml", "--csv", "link.csv"),
    ("path", "--vehicle", "my.yaml", "-o", "my.yaml"),
    ("turn", "--road-width", "9", "--vehicle", "my.yaml", "--csv", "my.yaml"),
    ("batch", "jobs.csv", "-o", "my.yaml", "--jobs", "1"),
], ids=["park --csv", "park --trajectory", "a link to it", "path -o", "turn --csv", "batch -o (a row's vehicle)"])
def test_an_output_onto_the_vehicle_profile_read_is_refused_and_the_profile_kept(ffplan, tmp_path, args):
    from ffplan.profiles import builtin_dir

    profile = (builtin_dir() / "car.yaml").read_text(encoding="utf-8")  # the installed one: CI runs tests outside the tree
    (tmp_path / "my.yaml").write_text(profile.replace("name: car", "name: my"), encoding="utf-8")
    (tmp_path / "link.csv").symlink_to(tmp_path / "my.yaml")
    (tmp_path / "jobs.csv").write_text("command,vehicle\nxmin,my.yaml\n", encoding="utf-8")
    before = (tmp_path / "my.yaml").read_bytes()
    run = ffplan(*args)
    assert_input_error(run, "cannot write", "vehicle profile", "another file")
    assert (tmp_path / "my.yaml").read_bytes() == before  # it was replaced by the CSV
    assert sorted(p.name for p in tmp_path.iterdir()) == ["jobs.csv", "link.csv", "my.yaml"]  # no temporary left
    assert ffplan("park", "--gap", "6.2", "--vehicle", "my.yaml", "--csv", "out.csv").code == 0
    assert ffplan("batch", "jobs.csv", "-o", "answers.csv", "--jobs", "1").code == 0


@pytest.mark.slow
@pytest.mark.parametrize("offset", ["0.3", "1.64"])
def test_curves_at_an_offset_that_starts_inside_the_clearance_park_nowhere_as_park_says(ffplan, offset):
    import json

    # the car beside 1.6 m wide parked cars with a 5 cm clearance needs Y >= 1.65 m: park refuses every gap
    assert ffplan("park", "--gap", "30", "--offset", offset, "--curve", "quintic", "--max-moves", "1").code == 1
    answer = json.loads(ffplan("curves", "--offset", offset, "--json").out)
    assert [r["feasible"] for r in answer] == [False] * len(answer)  # they were all true
    assert all(r["feasible"] for r in json.loads(ffplan("curves", "--offset", "1.65", "--json").out))


@pytest.mark.slow
def test_curves_says_which_curve_it_leaves_out_and_why(ffplan):
    run = ffplan("curves", "--offset", "6")
    assert run.code == 0
    text = " ".join(run.out.split())
    assert "not shown: arcs" in text and "2·R_min = 5.720 m" in text  # the arcs row vanished without a word
    assert "not shown" not in " ".join(ffplan("curves").out.split())


# --- moveoff: more room behind never makes the way out harder ----------------------------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("vehicle, ahead", [("car", 0.5), ("robot", 0.8), ("truck", 0.5)])
def test_moveoff_never_needs_more_moves_with_more_room_behind(vehicle, ahead):
    import ffplan as lib
    from oracle_parking import box_corners, convex_signed_distance
    from test_tight import _body, _integrate

    car = lib.vehicle(vehicle)
    dims = {"L": car.wheelbase, "TF": car.front_overhang, "TB": car.rear_overhang, "W": car.width}
    moves = []
    for behind in (1.0, 1.5, 2.0, 3.0, 5.0, 20.0, 1000.0):
        d = lib.moveoff(vehicle, space_ahead=ahead, space_behind=behind).as_dict()
        moves.append((d["moves"] or 1) if d["feasible"] else 99)
        if not d["feasible"] or d["moves"] is None:
            continue
        assert d["final_lateral_error"] <= 0.01 and d["final_heading_error_deg"] <= 0.5
        boxes = [box_corners(o["x_min"], o["x_max"], o["y_min"], o["y_max"]) for o in d["obstacles"]]
        for leg in d["legs"]:  # the tests' own integration and polygon oracle, against the real car behind
            poses = _integrate(leg["start"], leg["gear"], leg["start"]["steer_deg"], leg["length"], car.wheelbase,
                               max(20, int(leg["length"] / 0.005)))
            body = _body(dims, poses)
            assert min(float(convex_signed_distance(body, box).min()) for box in boxes) >= 0.05 - 1e-6
    # it was [2, 2, 2, 99, 99, 99, 99] for the car: "no way out within 15 moves" from 3 m behind on
    assert moves == sorted(moves, reverse=True) and moves[-1] <= 2, moves


def test_a_json_line_naming_a_column_twice_is_an_error_row_not_the_last_value(ffplan, tmp_path):
    import json

    # as a CSV header naming a column twice, or a profile naming a field twice, is refused
    (tmp_path / "jobs.jsonl").write_text('{"command": "xmin", "offset": 2, "offset": 3}\n{"command": "xmin"}\n',
                                         encoding="utf-8")
    run = ffplan("batch", "jobs.jsonl", "-f", "jsonl", "--jobs", "1")
    assert run.code == 1
    rows = [json.loads(line) for line in run.out.splitlines()]
    assert [r["status"] for r in rows] == ["error", "ok"]  # the first was answered with offset 3
    assert rows[0]["error"] == "row 1 (line 1): not a usable JSON line (column 'offset' given twice)"


# --- ffplan.gaps: the facade has every planning answer of the command line ----------------------------------------

def test_the_facade_answers_gaps_as_the_command_does(ffplan):
    import json

    import ffplan as lib

    assert "gaps" in dir(lib) and "gaps" in lib.__all__  # ffplan.gaps was an AttributeError
    assert lib.gaps("car", max_moves=3, kerb=0.2) == json.loads(ffplan("gaps", "--max-moves", "3", "--kerb", "0.2",
                                                                         "--json").out)


@pytest.mark.parametrize("kwargs, name", [({"max_moves": 31}, "max_moves"), ({"max_moves": 2.0}, "max_moves"),
                                          ({"clearance": -1}, "clearance"), ({"kerb": "x"}, "kerb")])
def test_gaps_names_a_bad_argument(kwargs, name):
    import ffplan as lib
    from ffplan.errors import FieldError

    with pytest.raises(FieldError) as caught:
        lib.gaps("car", **kwargs)
    assert caught.value.field == name


# --- a path ending with '/' names a directory: it never replaces the file before the '/' ---------------------------

@pytest.mark.parametrize("args", [
    ("park", "--gap", "6.2", "--csv", "afile/"),
    ("park", "--gap", "6.2", "--csv=afile/"),
    ("park", "--gap", "6.2", "--trajectory", "afile/"),
    ("turn", "--road-width", "9", "--csv", "afile/"),
    ("path", "-o", "afile/"),
    ("batch", "jobs.csv", "-o", "afile/"),
    ("park", "--gap", "6.2", "--csv", "new.csv/"),
], ids=lambda a: " ".join(a))
def test_an_output_path_ending_with_a_slash_is_refused_and_the_file_kept(ffplan, tmp_path, args):
    (tmp_path / "afile").write_text("keep\n", encoding="utf-8")
    (tmp_path / "jobs.csv").write_text("command\nxmin\n", encoding="utf-8")
    run = ffplan(*args)
    assert_input_error(run, "ends with '/'", "names a directory", "give a file name")
    assert (tmp_path / "afile").read_text(encoding="utf-8") == "keep\n"  # Path('afile/') is Path('afile'): replaced
    assert not (tmp_path / "new.csv").exists()


def test_an_output_inside_a_regular_file_says_that_file_is_not_a_directory(ffplan, tmp_path):
    (tmp_path / "afile").write_text("keep\n", encoding="utf-8")
    run = ffplan("park", "--gap", "6.2", "--csv", "afile/x.csv")
    assert_input_error(run, "'--csv'", "the directory 'afile' of 'afile/x.csv' is not a directory")  # "does not exist"
    assert_input_error(ffplan("park", "--gap", "6.2", "--csv", "nodir/x.csv"), "'nodir' of 'nodir/x.csv' does not exist")


def test_an_arcs_xmin_past_two_r_min_is_bad_input_in_batch_and_the_library_as_on_the_command_line(ffplan, tmp_path):
    import json

    import ffplan as lib
    from ffplan.errors import FieldError

    assert_input_error(ffplan("xmin", "--curve", "arcs", "--offset", "6"), "'--offset'", "2·R_min = 5.720 m")
    (tmp_path / "jobs.csv").write_text("command,curve,offset\nxmin,arcs,6\nxmin,arcs,2\n", encoding="utf-8")
    run = ffplan("batch", "jobs.csv", "-f", "jsonl", "--jobs", "1")
    rows = [json.loads(line) for line in run.out.splitlines()]
    assert [r["status"] for r in rows] == ["error", "ok"]  # it was "ok" with x_min null
    assert "no transfer at Y = 6 m" in rows[0]["error"] and "2·R_min = 5.720 m" in rows[0]["error"]
    assert run.code == 1
    with pytest.raises(FieldError, match="2·R_min = 5.720 m"):
        lib.x_min("car", curve="arcs", offset=6.0)  # it was an XMin of X_min nan
    assert lib.x_min("car", curve="arcs", offset=[6.0, 2.0]).round(4).tolist()[1] == 4.3453


def test_json_lines_read_as_csv_say_how_to_read_them(ffplan, tmp_path):
    (tmp_path / "jobs.txt").write_text('{"command": "xmin"}\n', encoding="utf-8")  # not .jsonl: read as CSV
    assert_input_error(ffplan("batch", "jobs.txt"), "no 'command' column", "--input-format jsonl")
    assert "--input-format" not in ffplan("batch", "jobs.csv").err  # (no such file: another message)


@pytest.mark.parametrize("cell", ["3_0", "2.0", "1e1", "0x2", "٣", "2 moves"])
def test_batch_max_moves_is_a_whole_number_as_the_command_line_writes_it(tmp_path, cell):
    """'3_0' was read as 30 moves and '2.0' or '1e1' accepted, where --max-moves refuses them."""
    from ffplan.batch import run_jobs

    out = run_jobs({"command": ["park", "park"], "vehicle": ["car", "car"], "gap": ["6.2", "6.2"],
                    "max_moves": [cell, " +2 "]})
    assert out.status == ["error", "ok"]
    assert "column 'max_moves': must be a whole number of moves from 1 to 99" in out.error[0]


def test_batch_gaps_rows_take_at_most_thirty_moves_as_ffplan_gaps_does():
    from ffplan.batch import run_jobs

    out = run_jobs({"command": ["gaps"], "vehicle": ["car"], "max_moves": ["31"]})
    assert out.status == ["error"]
    assert "'max_moves': must be a whole number of moves from 1 to 30 for gaps, got 31" in out.error[0]


def test_a_planner_field_the_user_gave_as_an_option_is_named_as_that_option(ffplan):
    """park --offset 6 --curve arcs: the planner's "field 'offset'" is the user's --offset."""
    for args in (("park", "--offset", "6", "--curve", "arcs", "--gap", "6"),
                 ("park", "--offset=6", "--curve", "arcs", "--gap", "6")):
        run = ffplan(*args)
        assert run.code == 2
        assert run.err.startswith("ffplan: error: option --offset: the arcs curve needs an offset below 2·R_min")
        assert len(run.err.strip().splitlines()) == 1


def test_a_quote_never_closed_is_named_not_a_cell_holding_the_rest_of_the_file(ffplan, tmp_path):
    """'xmin,"car' then two more rows: the csv module ran the cell to the end, one row 'car\\nxmin,car...'."""
    jobs = tmp_path / "jobs.csv"
    jobs.write_text('command,vehicle\nxmin,truck\nxmin,"car\nxmin,car\nxmin,robot\n')
    out = tmp_path / "out.csv"
    run = ffplan("batch", str(jobs), "-o", str(out))
    assert run.code == 1
    assert "row 2 (line 3): not a CSV row (a quote opened on line 3 is never closed: lines 3-5" in run.err
    import csv

    rows = list(csv.DictReader(out.open(newline="")))
    assert [r["status"] for r in rows] == ["ok", "error"]
    # a quoted cell over several lines that is closed stays one cell, and the rows after it are read
    jobs.write_text('command,vehicle\nxmin,"tr\nuck"\nxmin,"robot"\n')
    run = ffplan("batch", str(jobs), "-o", str(out))
    rows = list(csv.DictReader(out.open(newline="")))
    assert [r["status"] for r in rows] == ["error", "ok"] and "no vehicle 'tr\\x0auck'" in rows[0]["error"]


def test_the_library_x_min_of_fitted_is_the_command_lines(ffplan):
    """ffplan.x_min('car', curve='fitted') took the family's own member (the quintic's 5.936 m) where
    ffplan xmin --curve fitted fits the member to the car's park."""
    import json

    import ffplan as lib

    for extra, offset in (((), None), (("--offset", "2"), 2.0)):
        run = ffplan("xmin", "--curve", "fitted", "--json", *extra)
        assert run.code == 0, run.err
        (cli,) = json.loads(run.out)
        assert lib.x_min("car", curve="fitted", offset=offset).as_dict() == cli
        assert cli["x_min"] > lib.x_min("car", curve="quintic", offset=offset).x_min + 0.1


def test_batch_file_and_output_follow_the_one_file_name_rule(ffplan, tmp_path):
    """batch FILE and -o take the same rule as every file option (ffplan.validation.file_name_problem)."""
    jobs = tmp_path / "jobs.csv"
    jobs.write_text("command,vehicle\nxmin,car\n")
    for args, start in ((("batch", "jobs.csv/"), "argument FILE: 'jobs.csv/' ends with '/'"),
                        (("batch", ""), "argument FILE: an empty path; give a file name, or '-' for standard input"),
                        (("batch", "jobs.csv", "-o", "out.csv/"), "option --output: 'out.csv/' ends with '/'"),
                        (("batch", "jobs.csv", "-o", ""), "option --output: an empty path; give a file name, or '-'")):
        run = ffplan(*args)  # the fixture runs in tmp_path
        assert run.code == 2, args
        assert run.err.startswith(f"ffplan: error: {start}"), run.err
        assert len(run.err.strip().splitlines()) == 1
    assert not (tmp_path / "out.csv").exists()

"""User-facing fixes from a hostile review: data on stdout stays data, bad input names its option.

Each test fails on the code before its fix: the table printed after a ``--csv -``
on stdout, ``lanechange --curve arcs`` naming the field ``length``, a steering
gradient of 1e-9 °/m answered with a 27 km gap, ``-o ''`` called "'.' is a
directory", a directory given as a vehicle called "no vehicle", the turn's kerbs
in the legend as "parked cars", and format_jsonl's own float conversion.
"""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest

from conftest import assert_input_error

#: One command of every family that writes --csv and --trajectory, and the verdict its table starts with.
_COMMANDS = [
    ("park", "--gap", "6.2"),
    ("moveoff",),
    ("turn", "--road-width", "9"),
    ("lanechange", "--speed", "10"),
    ("overtake", "--obstacle-length", "4.5"),
    ("shift", "--offset", "3", "--space-ahead", "20"),
    ("connect", "--from", "0,0,0", "--to", "6,2,0"),
]


def _csv_rows(text: str) -> list[list[str]]:
    rows = list(csv.reader(io.StringIO(text)))
    assert rows, "nothing on stdout"
    assert all(len(r) == len(rows[0]) for r in rows), "stdout is not one CSV table"
    return rows


@pytest.mark.parametrize("command", _COMMANDS, ids=lambda c: c[0])
@pytest.mark.parametrize("option", ["--csv", "--trajectory"])
def test_with_data_on_stdout_the_table_goes_to_stderr_and_stdout_is_the_csv_alone(ffplan, command, option):
    to_file = ffplan(*command)
    assert to_file.code == 0 and to_file.err == ""
    piped = ffplan(*command, option, "-")
    assert piped.code == 0
    rows = _csv_rows(piped.out)
    header = rows[0]
    assert ("leg" in header and "x" in header) if option == "--csv" else ("t" in header and "speed" in header)
    # the same table as without the pipe, now on stderr: a shell user still reads it on the terminal
    assert piped.err == to_file.out
    # and the next command run in the same process prints its table on stdout again
    again = ffplan(*command)
    assert again.out == to_file.out and again.err == ""


def test_an_infeasible_park_with_csv_on_stdout_keeps_stdout_clean_and_says_why_on_stderr(ffplan):
    run = ffplan("park", "--gap", "4.0", "--max-moves", "1", "--csv", "-")
    assert run.code == 1
    assert _csv_rows(run.out)[0][:2] == ["leg", "gear"]
    assert "INFEASIBLE" in run.err or "infeasible" in run.err
    assert run.err.rstrip().splitlines()[-1].startswith("ffplan: infeasible: ")


@pytest.mark.parametrize("command", [("lanechange", "--speed", "10"),
                                     ("overtake", "--obstacle-length", "4.5")], ids=lambda c: c[0])
def test_arcs_in_motion_is_bad_input_on_the_curve_option_saying_what_is_valid(ffplan, command):
    run = ffplan(*command, "--curve", "arcs")
    assert_input_error(run, "option --curve", "arcs", "standstill", "quintic or fitted")
    assert "length" not in run.err
    # the cubic still answers: infeasible (exit 1) with the size of its steering jump
    assert ffplan(*command, "--curve", "cubic").code == 1


def test_the_library_names_the_curve_field_for_arcs_in_motion():
    from ffplan.errors import FieldError
    from ffplan.manoeuvres.lanechange import plan_lanechange
    from ffplan.profiles import resolve_vehicle

    with pytest.raises(FieldError) as info:
        plan_lanechange(resolve_vehicle("car"), speed=10.0, curve="arcs")
    assert info.value.field == "curve"


@pytest.mark.parametrize("value", ["1e-9", "0.5", "0.999", "2e6"])
def test_a_steering_gradient_outside_its_range_is_bad_input_naming_the_option_and_the_range(ffplan, value):
    run = ffplan("park", "--gap", "6.2", "--curve", "fitted", "--max-steer-gradient", value)
    assert_input_error(run, "--max-steer-gradient", "between 1 and 1e+06 °/m", "inf")


@pytest.mark.slow
def test_the_gentlest_steering_gradient_still_answers_with_a_gap_of_metres(ffplan):
    """σ = 1 °/m, the lowest accepted: a long gap (its steering ramps are long), but metres, not kilometres."""
    run = ffplan("park", "--gap", "6.2", "--curve", "fitted", "--max-steer-gradient", "1", "--json")
    assert run.code == 1  # a 6.2 m gap is too short for such gentle steering: an answer, with the numbers
    answer = json.loads(run.out)
    assert 6.2 < answer["gap_min"] < 100.0
    assert ffplan("park", "--gap", "6.2", "--curve", "fitted", "--max-steer-gradient", "inf").code == 0


def test_the_library_checks_the_steering_gradient_with_the_same_range():
    import ffplan as lib
    from ffplan.errors import FieldError

    with pytest.raises(FieldError, match="between 1 and 1e"):
        lib.park("car", gap=6.2, curve="fitted", max_steer_gradient_deg_m=1e-9)


@pytest.mark.parametrize("args", [
    ("plot", "curves", "-o", ""),
    ("plot", "curves", "--output="),
    ("park", "--gap", "6.2", "--csv", ""),
    ("park", "--gap", "6.2", "--png", ""),
    ("park", "--gap", "6.2", "--trajectory", ""),
    ("lanechange", "--speed", "10", "--gif", ""),
    ("path", "-o", ""),
    ("vehicles", "import", ""),
], ids=lambda a: " ".join(a))
def test_an_empty_path_is_called_an_empty_path_not_the_current_directory(ffplan, args):
    run = ffplan(*args)
    assert_input_error(run, "an empty path", "give a file name")
    assert "'.'" not in run.err
    if "" in args and args[args.index("") - 1].startswith("-"):
        flag = args[args.index("") - 1]
    else:
        flag = next((a.rstrip("=") for a in args if a.endswith("=")), None)
    assert (f"'{flag}'" in run.err) if flag else ("argument FILE" in run.err)


def test_a_dot_is_still_a_directory(ffplan):
    assert_input_error(ffplan("plot", "curves", "-o", "."), "'.' is a directory")


@pytest.mark.parametrize("spec", ["dd", "./dd", "DIR"])
def test_a_directory_given_as_a_vehicle_says_it_is_a_directory_and_what_is_valid(ffplan, tmp_path, spec):
    (tmp_path / "dd").mkdir()
    spec = str(tmp_path / "dd") if spec == "DIR" else spec
    run = ffplan("vehicles", "show", spec)
    assert_input_error(run, "is a directory", "profile name or a YAML file", "--vehicles-dir")
    assert "no vehicle" not in run.err
    assert_input_error(ffplan("park", "--gap", "6", "--vehicle", spec), "option --vehicle", "is a directory")
    # a profile of that name still wins over a directory of that name
    (tmp_path / "car").mkdir()
    assert ffplan("vehicles", "show", "car").code == 0


def _gif_legend(monkeypatch, kind, plan, trajectory, path) -> list[str]:
    """The texts of the legend of an animation's figure, read as its GIF is written."""
    from ffplan.plotting import animation

    seen: list[str] = []
    write = animation._write_gif

    def spy(figure, *args, **kwargs):
        seen.extend(t.get_text() for legend in figure.legends for t in legend.get_texts())
        return write(figure, *args, **kwargs)

    monkeypatch.setattr(animation, "_write_gif", spy)
    animation.animate_plan(kind, plan, trajectory, path, playback=8.0)
    return seen


def test_the_turn_animation_calls_its_kerbs_kerbs_and_a_park_keeps_its_parked_cars(tmp_path, monkeypatch):
    from ffplan.manoeuvres.parking import plan_park
    from ffplan.manoeuvres.turn import plan_turn
    from ffplan.motion import plan_motion
    from ffplan.profiles import resolve_vehicle

    car = resolve_vehicle("car")
    turn = plan_turn(car, 6.0)
    texts = _gif_legend(monkeypatch, "turn", turn, plan_motion(turn.route, car), tmp_path / "turn.gif")
    assert "kerbs" in texts and "parked cars" not in texts
    park = plan_park(car, 6.2, kerb=0.3)
    texts = _gif_legend(monkeypatch, "park", park, plan_motion(park.route, car), tmp_path / "park.gif")
    assert "kerb" in texts and "parked cars" in texts


def test_format_jsonl_writes_non_finite_floats_as_null_through_the_one_conversion():
    from ffplan.jsonable import to_jsonable

    column = np.array([1.5, math.nan, math.inf, -math.inf, -0.0, 2.0])
    assert to_jsonable(column) == [1.5, None, None, None, -0.0, 2.0]
    assert json.dumps(to_jsonable(column), allow_nan=False) == "[1.5, null, null, null, -0.0, 2.0]"
    # a 2-D array still goes element by element
    assert to_jsonable(np.array([[1.0, math.nan]])) == [[1.0, None]]


def test_batch_jsonl_answers_null_for_a_missing_float_and_are_unchanged_otherwise(ffplan, tmp_path):
    (tmp_path / "jobs.csv").write_text("command,gap\npark,6.2\npark,3.0\n")
    run = ffplan("batch", "jobs.csv", "-o", "out.jsonl")
    assert run.code in (0, 1)
    lines = [json.loads(line) for line in (tmp_path / "out.jsonl").read_text().splitlines()]
    assert [r["status"] for r in lines][0] == "ok"
    assert all(v is None or not isinstance(v, float) or math.isfinite(v) for r in lines for v in r.values())

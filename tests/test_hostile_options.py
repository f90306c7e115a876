"""Hostile command-line option values (issue 10, classes 1, 4, 5, 6): every answer is 0, 1 or 2, never a warning.

Numbers are generated as a person or a script might write them (huge integers,
1e308, 1e-320, nan, inf, '2.4e0', blanks, unicode, control characters) and
given to the options of every kind: lengths, distances, speeds, accelerations,
steering rates, steering limits and the components of ``connect``'s poses. The
core runs with numpy's floating-point warnings raised as errors, so a passing
test also proves that nothing would be printed on stderr.
"""

from __future__ import annotations

import importlib
import math

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from conftest import assert_input_error
from hostile import judge, strict

_SETTINGS = settings(max_examples=40, suppress_health_check=[HealthCheck.function_scoped_fixture])

_SPECIAL = ["1e308", "-1e308", "1e-320", "-1e-320", "5e-324", "nan", "-nan", "inf", "-inf", "infinity", "2.4e0",
            "1E3", ".5", "0", "-0", "", " ", "\t", "1_000", "６", "٣", "0x10", "1e", "e5", "1,5", "\x1b[2J",
            "1\x00", "9" * 400, "9" * 5000, "-" + "9" * 4400, "0." + "0" * 500 + "1", "1" + "0" * 309,
            "89.9999", "89.99999", "0.01", "0.009", "1e-6", "1e6", "10000", "10000.0001", "1e-4", "9e-5"]

numbers = st.one_of(
    st.sampled_from(_SPECIAL),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(min_value=1e-12, max_value=1e12).map(lambda v: f"{v:.6g}"),
    st.integers(min_value=-(10 ** 30), max_value=10 ** 30).map(str),
    st.text(max_size=12),
)

#: (command and fixed arguments, option) pairs covering every kind of numeric option.
TARGETS = [
    (["xmin", "--json", "--curve", "cosine"], "--offset"),
    (["xmin", "--json", "--curve", "quintic"], "--max-steer"),
    (["park", "--gap", "6.2", "--json"], "--accel"),
    (["park", "--gap", "6.2", "--json"], "--steer-rate"),
    (["park", "--gap", "6.2", "--json"], "--speed"),
    (["park", "--gap", "6.2", "--json"], "--max-steer"),
    (["park", "--gap", "6.2", "--json"], "--clearance"),
    (["park", "--gap", "6.2", "--json"], "--start"),
    (["park", "--json"], "--gap"),
    (["lanechange", "--speed", "10", "--json"], "--max-lat-accel"),
    (["lanechange", "--json"], "--speed"),
    (["shift", "--offset", "1", "--json"], "--space-ahead"),
    (["overtake", "--obstacle-length", "4", "--json"], "--obstacle-speed"),
]


@_SETTINGS
@given(target=st.sampled_from(TARGETS), value=numbers)
@example(target=TARGETS[2], value="1e308")
@example(target=TARGETS[2], value="1e-320")
@example(target=TARGETS[3], value="1e308")
@example(target=TARGETS[5], value="1e-320")
@example(target=TARGETS[0], value="9" * 5000)
def test_a_hostile_number_in_any_option_is_an_answer_or_one_line_of_bad_input(ffplan, target, value):
    args, option = target
    run = strict(lambda: ffplan(*args, f"{option}={value}"))
    judge("options: numbers", run)


@_SETTINGS
@given(part=st.sampled_from(["X", "Y", "HEADING_DEG", "STEER_DEG"]), value=numbers)
@example(part="X", value="1e308")
@example(part="HEADING_DEG", value="1e308")
def test_a_hostile_component_of_a_pose_is_an_answer_or_one_line_of_bad_input(ffplan, part, value):
    pose = {"X": "12", "Y": "3", "HEADING_DEG": "20", "STEER_DEG": "0"}
    pose[part] = value
    goal = ",".join(pose[k] for k in ("X", "Y", "HEADING_DEG", "STEER_DEG"))
    run = strict(lambda: ffplan("connect", "--from", "0,0,0,0", "--to", goal, "--json"))
    judge("options: poses", run)


# --------------------------------------------------------------------------- the examples of the issue, exactly


@pytest.mark.parametrize("args,needles", [
    (["park", "--gap", "6.2", "--accel", "1e308"], ["--accel", "between 0.001 and 1000 m/s²"]),
    (["park", "--gap", "6.2", "--accel", "1e-320"], ["--accel", "between 0.001 and 1000 m/s²"]),
    (["park", "--gap", "6.2", "--max-steer", "1e-320"], ["--max-steer", "between 0 and 90"]),
    (["park", "--gap", "6.2", "--steer-rate", "1e308"], ["--steer-rate", "deg/s"]),
    (["park", "--gap", "6.2", "--steer-rate", "1e-320"], ["--steer-rate", "deg/s"]),
    (["connect", "--from", "0,0,0", "--to", "1e308,0,0"], ["--to", "X must be between -10000 and 10000 m"]),
    (["connect", "--from", "0,0,0", "--to", "0,0,1e308"], ["--to", "HEADING_DEG", "3600"]),
    (["xmin", "--offset", "9" * 5000], ["--offset"]),
    (["park", "--gap", "6.2", "--vehicles-dir", ""], ["--vehicles-dir", "empty"]),
])
def test_the_extreme_values_of_the_issue_are_bad_input(ffplan, args, needles):
    assert_input_error(strict(lambda: ffplan(*args)), *needles)


@pytest.mark.slow
@pytest.mark.parametrize("option", ["--accel", "--steer-rate", "--speed", "--max-steer"])
def test_both_ends_of_each_documented_range_are_answered_without_a_warning(ffplan, option):
    """The bounds themselves are valid input: the core computes there without a floating-point warning."""
    from ffplan import validation

    rng = {"--accel": validation.ACCEL, "--steer-rate": validation.STEER_RATE_DEG_S,
           "--speed": validation.SPEED, "--max-steer": validation.STEER_LIMIT_DEG}[option]
    for value in (rng.low, rng.high):
        run = strict(lambda: ffplan("park", "--gap", "6.2", "--json", option, repr(value)))
        assert run.code in (0, 1), (option, value, run.err)
        assert run.err_lines == [] or run.err_lines[0].startswith("ffplan: infeasible"), run.err


def test_a_number_means_the_same_in_a_profile_an_option_and_a_batch_cell(tmp_path, ffplan):
    """'2.4e0' (text to YAML 1.1) is 2.4 everywhere; a 400-digit integer is refused everywhere, naming the field."""
    from ffplan import validation

    importlib.import_module("ffplan.batch.commands")  # registers the commands
    from ffplan.batch.registry import COMMANDS, CellError, parse_cell

    offset = next(o for o in COMMANDS["xmin"].options if o.name == "offset")
    assert parse_cell(offset, "2.4e0") == 2.4
    with pytest.raises(CellError, match="at most 100 characters"):
        parse_cell(offset, "9" * 400)
    with pytest.raises(CellError, match="at most 100 digits"):
        parse_cell(offset, 10 ** 400)
    assert validation.number("2.4e0", "f") == 2.4 and validation.number(7, "f") == 7.0
    with pytest.raises(Exception, match="must be a number"):
        validation.number(True, "f")
    a = ffplan("xmin", "--json", "--offset", "2.4e0")
    b = ffplan("xmin", "--json", "--offset", "2.4")
    assert a.code == 0 and a.out == b.out


def test_quoted_values_are_bounded_and_escaped():
    from ffplan import validation

    text = validation.quote("\x1b[2J" + "x" * 500)
    assert len(text) <= validation.QUOTE_LIMIT + 2 and "\x1b" not in text and text.endswith("…'")
    assert "digits" in validation.quote(10 ** 5000)
    assert validation.quote([1, 2, 3]) == "a list of 3 items"
    assert math.isinf(validation.ACCEL.check("inf", "accel"))

"""Hostile vehicle profiles (issue 10, classes 1, 2, 3, 5): text, numbers, structures, sizes and aliases.

Every profile is either a vehicle (exit 0) or bad input: exit 2 with one line
naming the file, never an internal error, a traceback, a warning, a hang or a
message longer than a line should be.
"""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from conftest import assert_input_error
from hostile import judge, strict

_SETTINGS = settings(max_examples=40, suppress_health_check=[HealthCheck.function_scoped_fixture])

GOOD = {"name": "hostile", "width": "1.6", "front_overhang": "0.6", "wheelbase": "2.4", "rear_overhang": "0.8",
        "max_steer_deg": "40", "offset": "2.4"}
FIELDS = [*GOOD, "description", "length", "track", "unknown_field"]

scalars = st.one_of(
    st.sampled_from(["2.4e0", "1e3", "1E-2", ".5", "+1.5", "0x10", "0o17", "1_000", "190:20:30", "~", "null", "yes",
                     "no", ".inf", "-.inf", ".nan", "1e308", "1e-320", "9" * 400, "9" * 5000, "'1.6'", '"\\e[2J"',
                     "!!binary aGVsbG8=", "!!python/object:os.system ls", "2001-12-14", "[1, 2]", "{a: 1}",
                     "[" * 40 + "]" * 40, "&a 1", "*a", "|\n  text", "", "'\x1b[31m'", "\"[bold]x[/] [/]\""]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-(10 ** 50), max_value=10 ** 50).map(str),
    st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=30).map(lambda t: repr(t)),
)


def _profile(fields: dict[str, str]) -> str:
    return "".join(f"{k}: {v}\n" for k, v in fields.items())


def _check(ffplan, path, category: str) -> None:
    for args in (("vehicles", "show", str(path), "--json"), ("xmin", "--vehicle", str(path), "--json")):
        run = strict(lambda: ffplan(*args))
        extra = None
        if run.code == 2 and path.name not in run.err:
            extra = "error does not name the file"
        if run.code == 0 and not run.out.strip():
            extra = "exit 0 without an answer"
        judge(category, run, extra)


@pytest.mark.slow
@_SETTINGS
@given(field=st.sampled_from(FIELDS), value=scalars)
@example(field="width", value="9" * 5000)
@example(field="width", value="9" * 400)
@example(field="wheelbase", value="2.4e0")
@example(field="description", value="[[[[[[[[[[[[[[[[[[[[x]]]]]]]]]]]]]]]]]]]]")
@example(field="description", value='"\\e[2J\\e[31m[/]"')
def test_a_hostile_value_in_any_field_is_a_vehicle_or_one_line_naming_the_file(ffplan, tmp_path, field, value):
    path = tmp_path / "hostile.yaml"
    path.write_text(_profile({**GOOD, field: value}), encoding="utf-8")
    _check(ffplan, path, "profiles: field values")


documents = st.one_of(
    st.text(max_size=200),
    st.binary(max_size=200).map(lambda b: b.decode("latin-1")),
    st.recursive(st.one_of(st.none(), st.booleans(), st.integers(), st.text(max_size=5)),
                 lambda children: st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=3), children,
                                                                                     max_size=3),
                 max_leaves=12).map(repr),
    st.integers(1, 60).map(lambda n: _profile(GOOD) + "description: " + "[" * n + "]" * n + "\n"),
    st.integers(1, 60).map(lambda n: _profile(GOOD) + "description:" + "".join(f"\n{'  ' * i}- " for i in range(n)) + "x\n"),
    st.integers(1, 9).map(lambda n: "a0: &a0 [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]\n" for i in range(1, n)) + _profile(GOOD)),
    st.sampled_from(["? [a, b]\n: 1\n" + _profile(GOOD), "? {a: 1}\n: 1\n" + _profile(GOOD), "[1, 2]\n", "--- 1\n",
                     _profile(GOOD) + "---\n" + _profile(GOOD), _profile(GOOD).replace("name: hostile", "name: 7"),
                     _profile(GOOD) + "name: again\n", "\ufeff" + _profile(GOOD), _profile(GOOD).replace(": ", ":\t")]),
)


@pytest.mark.slow
@_SETTINGS
@given(text=documents)
def test_a_hostile_document_is_a_vehicle_or_one_line_naming_the_file(ffplan, tmp_path, text):
    path = tmp_path / "hostile.yaml"
    path.write_bytes(text.encode("utf-8", "surrogatepass"))
    _check(ffplan, path, "profiles: documents")


# --------------------------------------------------------------------------- bombs and sizes, exactly


def test_an_alias_bomb_is_refused_at_the_first_alias(ffplan, tmp_path):
    levels = "".join(f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 9)}]\n" for i in range(1, 12))
    path = tmp_path / "bomb.yaml"
    path.write_text(_profile(GOOD) + "l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n" + levels)
    assert_input_error(ffplan("vehicles", "show", str(path)), "bomb.yaml", "aliases")


def test_a_file_over_the_size_limit_is_refused_without_reading_it(ffplan, tmp_path):
    from ffplan.profiles import MAX_PROFILE_BYTES

    path = tmp_path / "huge.yaml"
    with open(path, "wb") as handle:
        handle.truncate(1 << 30)  # 1 GiB of NUL bytes, sparse: nothing is written
    assert_input_error(ffplan("vehicles", "show", str(path)), "huge.yaml", f"at most {MAX_PROFILE_BYTES} bytes")
    keys = tmp_path / "keys.yaml"
    keys.write_text(_profile(GOOD) + "".join(f"k{i}: {i}\n" for i in range(200_000)))
    assert_input_error(ffplan("vehicles", "show", str(keys)), "keys.yaml", "64 KiB")
    limit = tmp_path / "limit.yaml"
    body = _profile(GOOD) + "description: '"
    limit.write_text(body + "x" * (MAX_PROFILE_BYTES - len(body) - 2) + "'\n")
    assert os.path.getsize(limit) == MAX_PROFILE_BYTES
    assert ffplan("vehicles", "show", str(limit), "--json").code == 0


def test_nesting_deeper_than_the_limit_is_refused_without_recursion(ffplan, tmp_path):
    from ffplan.profiles import MAX_DEPTH

    path = tmp_path / "deep.yaml"
    path.write_text(_profile(GOOD) + "description: " + "[" * 20000 + "]" * 20000 + "\n")
    assert_input_error(ffplan("vehicles", "show", str(path)), "deep.yaml", f"more than {MAX_DEPTH} levels")


@pytest.mark.parametrize("value,needle", [
    ("9" * 400, "field 'width'"), ("9" * 5000, "field 'width'"), ("[1, 2]", "a single value"),
    ("{a: 1}", "a single value"), ("true", "must be a number of metres"),
])
def test_numbers_that_are_not_floats_name_the_field(ffplan, tmp_path, value, needle):
    path = tmp_path / "n.yaml"
    path.write_text(_profile({**GOOD, "width": value}))
    run = ffplan("vehicles", "show", str(path))
    assert_input_error(run, "n.yaml", needle)
    assert len(run.err) < 400


def test_2_4e0_is_a_number_in_a_profile(ffplan, tmp_path):
    path = tmp_path / "e.yaml"
    path.write_text(_profile({**GOOD, "wheelbase": "2.4e0", "offset": "24E-1"}))
    run = ffplan("vehicles", "show", str(path), "--json")
    assert run.code == 0 and '"wheelbase": 2.4' in run.out and '"offset": 2.4' in run.out


def test_vehicles_show_escapes_terminal_control_sequences(ffplan, tmp_path):
    path = tmp_path / "esc.yaml"
    path.write_text(_profile({**GOOD, "description": '"\\e[2J\\e[31mred [bold]x[/] [/]"'}))
    run = ffplan("vehicles", "show", str(path))
    assert run.code == 0, run.err
    assert "\x1b" not in run.out and "\\x1b[2J" in run.out and "[bold]x[/] [/]" in run.out
    listing = ffplan("vehicles", "--vehicles-dir", str(tmp_path))
    assert "\x1b" not in listing.out

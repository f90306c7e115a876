"""Error messages stay bounded, as docs/limits.md promises: a value is quoted in at most 60 characters, a path in 80.

Huge values go into every field of every vehicle format ffplan reads (its own profile, Autoware,
CommonRoad, MATLAB at the top level and nested), into every key of them, into every option and argument of
every command and into every parameter of every facade function. Whatever the value, the answer is a
vehicle or one line of bad input of a bounded length, never the value written out whole.
"""

from __future__ import annotations

import copy
import inspect
import json

import pytest

from conftest import assert_input_error
from hostile import cli_commands

#: The longest error line accepted: the message's own words, a bounded value (60) and a bounded path (80).
LINE_LIMIT = 400
BIG = "x" * 60_000  # as much as a profile may hold (64 KiB)
LONG = "x" * 4_000  # far past every bound, and quick to parse in the hundreds of files of the sweep

BASES = {
    "ffplan": {"name": "v", "description": "d", "width": 1.6, "front_overhang": 0.6, "wheelbase": 2.4,
               "rear_overhang": 0.8, "length": 3.8, "max_steer_deg": 40, "offset": 2.4, "track": 1.5},
    "autoware": {"/**": {"ros__parameters": {
        "wheel_base": 2.79, "front_overhang": 0.96, "rear_overhang": 1.02, "wheel_tread": 1.64,
        "left_overhang": 0.128, "right_overhang": 0.128, "max_steer_angle": 0.7}}},
    "commonroad": {"l": 4.508, "w": 1.61, "a": 1.156, "b": 1.422,
                   "steering": {"min": -1.066, "max": 1.066, "v_min": -0.4, "v_max": 0.4},
                   "trailer": {"l": 13.6, "w": 2.55, "l_hitch": 12.0, "l_total": 16.5, "l_wb": 8.1}},
    "matlab": {"Length": 4.7, "Width": 1.8, "Height": 1.4, "Wheelbase": 2.8, "FrontOverhang": 0.9,
               "RearOverhang": 1.0, "WorldUnits": "meters"},
    "matlab_nested": {"vehicleDimensions": {"Length": 4.7, "Width": 1.8, "Wheelbase": 2.8, "FrontOverhang": 0.9,
                                            "RearOverhang": 1.0}},
}

HUGE = {
    "text": LONG,
    "digits": "9" * 4000,
    "list": [LONG] * 2,
    "mapping": {LONG: LONG},
    "number": 1e308,
}


def _paths(tree: dict, prefix: tuple = ()):
    for key, value in tree.items():
        yield prefix + (key,)
        if isinstance(value, dict):
            yield from _paths(value, prefix + (key,))


def _replace(tree: dict, path: tuple, value: object) -> dict:
    out = copy.deepcopy(tree)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return out


def _rename(tree: dict, path: tuple, new_key: str) -> dict:
    out = copy.deepcopy(tree)
    node = out
    for key in path[:-1]:
        node = node[key]
    node[new_key] = node.pop(path[-1])
    return out


def _cases():
    for fmt, base in BASES.items():
        for path in _paths(base):
            for kind, value in HUGE.items():
                yield f"{fmt}:{'.'.join(path)}={kind}", _replace(base, path, value)
            yield f"{fmt}:{'.'.join(path)} renamed", _rename(base, path, LONG)


def _bounded(run, what: str) -> None:
    assert run.code in (0, 2), (what, run.code, run.err[:300])
    if run.code == 2:
        assert_input_error(run)
        assert len(run.err_lines[0]) <= LINE_LIMIT, (what, len(run.err_lines[0]), run.err[:300])
    assert "x" * 61 not in run.err and "9" * 61 not in run.err, what  # a value is quoted in at most 60


@pytest.mark.hostile
@pytest.mark.slow
def test_huge_values_in_every_field_of_every_format_give_a_bounded_message(ffplan, tmp_path):
    checked = 0
    for what, data in _cases():
        path = tmp_path / "vehicle.json"  # JSON is YAML: every format reads it
        path.write_text(json.dumps(data))
        _bounded(ffplan("xmin", "--vehicle", str(path), "--curve", "cubic"), what)  # vehicles show: the same loader
        checked += 1
    assert checked > 150  # every field of five layouts, five kinds of value and a renamed key each


@pytest.mark.hostile
def test_the_two_reported_paths_quote_the_value_in_at_most_sixty_characters(ffplan, tmp_path):
    path = tmp_path / "v.json"
    path.write_text(json.dumps(_replace(BASES["commonroad"], ("steering",), BIG)))
    run = ffplan("vehicles", "show", str(path))
    assert_input_error(run, "field 'steering'", "must be a mapping", "'" + "x" * 59 + "…'")
    path.write_text(json.dumps(_replace(BASES["matlab"], ("WorldUnits",), BIG)))
    run = ffplan("vehicles", "show", str(path))
    assert_input_error(run, "field 'WorldUnits'", "must be 'meters'", "'" + "x" * 59 + "…'")


@pytest.mark.hostile
def test_a_long_profile_name_that_does_not_match_its_file_is_quoted_bounded(ffplan, tmp_path):
    shelf = tmp_path / "shelf"
    shelf.mkdir()
    (shelf / "v.yaml").write_text(json.dumps({**BASES["ffplan"], "name": "a" * 60_000}))
    _bounded(ffplan("xmin", "--vehicles-dir", str(shelf), "--vehicle", "v"), "name against stem")
    _bounded(ffplan("vehicles", "--vehicles-dir", str(shelf)), "vehicles listing")


#: What a command needs besides the option under test (by option, or '' for its argument), so that the
#: option is what is judged.
_REQUIRED = {"park": {"--gap": ["--gap", "6.2"]}, "turn": {"--road-width": ["--road-width", "8"]},
             "lanechange": {"--speed": ["--speed", "5"]}, "shift": {"--offset": ["--offset", "1.5"]},
             "plot": {"": ["curves"], "--output": ["-o", "p.png"]}}


@pytest.mark.hostile
@pytest.mark.slow
def test_huge_values_in_every_option_and_argument_give_a_bounded_message(ffplan):
    checked = 0
    for path, command in cli_commands():
        for param in command.params:
            if param.name == "help" or getattr(param, "is_flag", False):
                continue
            if param.param_type_name == "option":
                key = [o for o in param.opts if o.startswith("--")][0]
                spellings = [[key, BIG], [f"{key}={BIG}"]]
            else:
                key = ""
                spellings = [[BIG]]
            extra = [a for option, given in _REQUIRED.get(path[0], {}).items() if option != key for a in given]
            for given in spellings:
                run = ffplan(*path, *given, *extra)
                what = f"{' '.join(path)} {param.name}"
                assert run.code in (0, 1, 2), (what, run.code, run.err[:300])
                if run.code == 2:
                    assert len(run.err_lines) == 1 and len(run.err_lines[0]) <= LINE_LIMIT, (what, run.err[:300])
                assert "x" * 61 not in run.err, what
                checked += 1
    assert checked > 150


@pytest.mark.hostile
@pytest.mark.slow
def test_huge_values_in_every_facade_parameter_give_a_bounded_exception():
    import ffplan

    car = ffplan.vehicle("car")
    required = {"park": {"gap": 6.2}, "turn": {"road_width": 8.0}, "lanechange": {"speed": 5.0},
                "shift": {"offset": 1.5, "space_ahead": 4.0}, "overtake": {"obstacle_length": 4.5}, "connect": {"start": "0,0,0", "goal": "8,2,0"}}
    checked = 0
    for name in ("park", "moveoff", "gaps", "turn", "lanechange", "overtake", "shift", "connect", "x_min",
                 "vehicle"):
        function = getattr(ffplan, name)
        for param in inspect.signature(function).parameters.values():
            if param.kind in (param.VAR_KEYWORD, param.VAR_POSITIONAL):
                continue
            args = {**required.get(name, {}), param.name: BIG}
            if name != "vehicle" and param.name != "vehicle":
                args.setdefault("vehicle", car)
            try:
                function(**args)
            except ffplan.FfplanError as exc:
                assert len(str(exc)) <= LINE_LIMIT and "x" * 61 not in str(exc), (name, param.name, str(exc)[:200])
            checked += 1
    assert checked > 40


@pytest.mark.hostile
def test_a_batch_vehicles_dir_cell_the_system_cannot_name_is_an_error_row(ffplan, tmp_path):
    """A 4000-character directory (over NAME_MAX) is that row's bad input, not an internal error."""
    import csv

    jobs = tmp_path / "jobs.csv"
    jobs.write_text(f"command,gap,vehicles_dir\npark,6.2,{'d' * 4000}\npark,6.2,{tmp_path / 'nowhere'}\npark,6.2,\n")
    out = tmp_path / "out.csv"
    run = ffplan("batch", str(jobs), "-o", str(out), "--jobs", "1")
    assert run.code == 1, run.err
    rows = list(csv.DictReader(out.open()))
    assert [r["status"] for r in rows] == ["error", "error", "ok"]
    assert "file name too long" in rows[0]["error"] and "internal error" not in rows[0]["error"]
    assert "no such directory" in rows[1]["error"]
    assert all(len(r["error"]) <= LINE_LIMIT for r in rows)


@pytest.mark.hostile
def test_batch_headers_and_keys_are_quoted_bounded(ffplan, tmp_path):
    name = "h" * 100  # the longest header name a batch reads
    cases = {"twice.csv": f"command,{name},{name}\nxmin,1,2\n",
             "nocommand.csv": ",".join(["g" * 90] * 40) + "\n1\n",
             "twice.jsonl": json.dumps({"command": "xmin"})[:-1] + f', "{LONG}": 1, "{LONG}": 2}}\n'}
    for file, text in cases.items():
        (tmp_path / file).write_text(text)
        run = ffplan("batch", str(tmp_path / file), "-o", str(tmp_path / "out.csv"))
        assert run.code in (1, 2), (file, run.err)
        assert all(len(line) <= LINE_LIMIT for line in run.err_lines), (file, run.err[:300])
        assert not any(c * 61 in run.err for c in "hgx"), (file, run.err[:300])  # a value quoted in at most 60
        if (tmp_path / "out.csv").exists():  # the row's error column
            import csv

            rows = list(csv.DictReader((tmp_path / "out.csv").open()))
            assert rows and all(len(row["error"]) <= LINE_LIMIT and "x" * 61 not in row["error"] for row in rows), \
                (file, rows[0]["error"][:300])
            (tmp_path / "out.csv").unlink()

"""Vehicle files of other tools as users have them: written in millimetres, a CommonRoad truck with its trailer,
a MATLAB script that builds ``vehicleDimensions(...)``.

* A length in millimetres (a 2,790 m wheelbase) is refused with a hint naming the unit, as a steering limit in
  degrees is;
* a CommonRoad ``trailer`` is reported as ignored by ``vehicles show`` (table, JSON) and ``vehicles import``;
* a MATLAB script's literal ``vehicleDimensions`` call is read (never run), with MATLAB's defaults for what
  it does not set; anything that is not a literal is bad input naming it.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import assert_input_error

DATA = Path(__file__).parent / "data" / "vehicles"
TRUCK_WITH_TRAILER = DATA / "parameters_vehicle4.yaml"  # CommonRoad's own file, unchanged

AUTOWARE = {"/**": {"ros__parameters": {"wheel_base": 2.79, "front_overhang": 0.96, "rear_overhang": 1.02,
                                        "wheel_tread": 1.64, "left_overhang": 0.128, "right_overhang": 0.128,
                                        "max_steer_angle": 0.7}}}
COMMONROAD = {"l": 4.508, "w": 1.61, "a": 1.156, "b": 1.422, "steering": {"max": 1.066, "min": -1.066}}
MATLAB = {"Length": 4.7, "Width": 1.8, "Wheelbase": 2.8, "FrontOverhang": 0.9, "RearOverhang": 1.0}


def _show(ffplan, path: Path) -> dict:
    run = ffplan("vehicles", "show", str(path), "--json")
    assert run.code == 0, run.err
    return json.loads(run.out)


# --------------------------------------------------------------------------- millimetres


def _in_millimetres(data: dict, path: tuple[str, ...]) -> dict:
    out = json.loads(json.dumps(data))
    node = out
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = round(node[path[-1]] * 1000.0, 6)
    return out


_LENGTHS = [("autoware", AUTOWARE, ("/**", "ros__parameters", key)) for key in
            ("wheel_base", "front_overhang", "rear_overhang", "wheel_tread", "left_overhang")] + \
           [("commonroad", COMMONROAD, (key,)) for key in ("l", "w", "a", "b")] + \
           [("matlab", MATLAB, (key,)) for key in MATLAB]


@pytest.mark.parametrize("fmt, data, path", _LENGTHS, ids=[f"{f}:{p[-1]}" for f, _, p in _LENGTHS])
def test_a_length_written_in_millimetres_is_refused_with_a_hint_naming_the_unit(ffplan, tmp_path, fmt, data, path):
    wrong = _in_millimetres(data, path)
    value = wrong
    for key in path:
        value = value[key]
    file = tmp_path / "v.json"
    file.write_text(json.dumps(wrong))
    run = ffplan("vehicles", "show", str(file))
    assert value > 100.0  # every length here, in millimetres, is beyond the 100 m of a road vehicle
    if value >= 1000:
        needles = ["looks like millimetres", f"e.g. {value / 1000:.4g})"]
    else:  # 128 could be centimetres (1.28 m) as well as millimetres (0.128 m)
        needles = ["looks like centimetres or millimetres", f"or {value / 1000:.4g})"]
    assert_input_error(run, f"field '{'.'.join(path)}'", "at most 100 m", *needles)


def test_a_whole_file_in_millimetres_is_refused_at_its_first_length(ffplan, tmp_path):
    file = tmp_path / "vehicle_info.param.yaml"
    params = {k: (v * 1000 if k != "max_steer_angle" else v) for k, v in AUTOWARE["/**"]["ros__parameters"].items()}
    file.write_text(yaml.safe_dump({"/**": {"ros__parameters": params}}))
    assert_input_error(ffplan("xmin", "--vehicle", str(file)), "wheel_base", "2790 looks like millimetres",
                       "the format gives metres, e.g. 2.79")


def test_lengths_of_a_road_vehicle_are_read_as_metres(ffplan, tmp_path):
    """The bound is no road vehicle's: a 12 m rigid truck with 3 m overhangs is read as it is."""
    file = tmp_path / "truck.json"
    file.write_text(json.dumps({**MATLAB, "Length": 18.0, "Wheelbase": 12.0, "FrontOverhang": 3.0,
                                "RearOverhang": 3.0, "Width": 2.55}))
    shown = _show(ffplan, file)
    assert (shown["wheelbase"], shown["length"]) == (12.0, 18.0)


# --------------------------------------------------------------------------- the CommonRoad trailer


def test_a_commonroad_trailer_is_reported_as_ignored(ffplan, tmp_path):
    shown = _show(ffplan, TRUCK_WITH_TRAILER)
    assert shown["wheelbase"] == pytest.approx(3.6, rel=1e-12)  # the tractor: a + b
    assert shown["length"] == pytest.approx(5.1, rel=1e-12)  # its l, not the trailer's 13.6 or l_total 16.5
    ignored = shown["import"]["ignored"]
    assert list(ignored) == ["trailer"]
    assert "l 13.6 m" in ignored["trailer"] and "l_total 16.5 m" in ignored["trailer"]
    assert "not planned" in ignored["trailer"] and "sweep" in ignored["trailer"]
    table = ffplan("vehicles", "show", str(TRUCK_WITH_TRAILER))
    assert table.code == 0
    assert "Ignored: trailer" in " ".join(table.out.split())
    profile = ffplan("vehicles", "import", str(TRUCK_WITH_TRAILER))
    assert profile.code == 0 and "# Ignored: trailer: a trailer (l 13.6 m" in profile.out
    written = tmp_path / "truck.yaml"
    written.write_text(profile.out)
    assert _show(ffplan, written)["wheelbase"] == shown["wheelbase"]  # the profile loads back, comments and all


def test_a_file_without_a_trailer_ignores_nothing(ffplan, tmp_path):
    file = tmp_path / "car.json"
    file.write_text(json.dumps(COMMONROAD))
    assert _show(ffplan, file)["import"]["ignored"] == {}


# --------------------------------------------------------------------------- MATLAB scripts

SCRIPT = """\
% Ego vehicle of the parking scenario (Automated Driving Toolbox)
%{
   An earlier try, commented out: vehicleDimensions('Length', 99)
%}
egoDims = vehicleDimensions('Wheelbase', 2.8, 'FrontOverhang', 0.9, ... the overhangs next
                            'RearOverhang', 1.0, "Width", 1.8, 'WorldUnits', 'meters');  % a comment
egoDims.Height = 1.5;
scenario = drivingScenario;
car = vehicle(scenario, 'ClassID', 1, 'Length', egoDims.Length);
"""


def test_a_real_matlab_script_with_name_value_pairs_is_read(ffplan, tmp_path):
    script = tmp_path / "ego.m"
    script.write_text(SCRIPT)
    shown = _show(ffplan, script)
    assert (shown["wheelbase"], shown["front_overhang"], shown["rear_overhang"], shown["width"]) == (2.8, 0.9, 1.0, 1.8)
    assert shown["length"] == pytest.approx(4.7, rel=1e-12)
    notes = shown["import"]["notes"]
    assert shown["import"]["format"] == "matlab"
    assert notes["wheelbase"] == "from 'Wheelbase', 2.8 (line 5)"
    assert notes["width"] == 'from "Width", 1.8 (line 5)'
    table = tmp_path / "ego.yaml"  # the same vehicle as a vehicleDimensions table gives the same answers
    table.write_text(yaml.safe_dump(MATLAB))
    for command in (["park", "--gap", "7", "--json"], ["xmin", "--curve", "all", "--json"]):
        a, b = ffplan(*command, "--vehicle", str(script)), ffplan(*command, "--vehicle", str(table))
        assert a.code == b.code == 0
        assert json.loads(a.out.replace("ego.m", "X")) == json.loads(b.out.replace("ego.yaml", "X"))


@pytest.mark.parametrize("text, expected", [
    ("d = vehicleDimensions(4.7, 1.8, 1.4);", {"length": 4.7, "width": 1.8, "wheelbase": 2.8}),
    ("d = vehicleDimensions(5.0, 1.9, 1.5, 'FrontOverhang', 1.1);", {"length": 5.0, "front_overhang": 1.1,
                                                                       "wheelbase": 2.9}),
    ("d = vehicleDimensions(Length=5.2, Width=2.0, RearOverhang=1.2);", {"wheelbase": 3.1, "width": 2.0}),
    ("d = vehicleDimensions('length', 4.5, 'WHEELBASE', 2.6);", {"length": 4.5, "wheelbase": 2.6}),
    ("d = vehicleDimensions;\nd.Length = 5.0;\nd.RearOverhang = 1.1;", {"length": 5.0, "wheelbase": 3.0}),
    ("d = vehicleDimensions('Wheelbase', 3.0);", {"length": 4.9, "wheelbase": 3.0}),
    ("d = vehicleDimensions();", {"length": 4.7, "wheelbase": 2.8, "width": 1.8}),
], ids=["positional", "positional and pairs", "Name=Value", "any case", "assignments", "wheelbase only", "defaults"])
def test_the_literal_forms_of_the_call_and_matlabs_defaults(ffplan, tmp_path, text, expected):
    script = tmp_path / "v.m"
    script.write_text(text + "\n")
    shown = _show(ffplan, script)
    for key, value in expected.items():
        assert shown[key] == pytest.approx(value, rel=1e-12), (key, shown[key])
    assert shown["length"] == pytest.approx(shown["front_overhang"] + shown["wheelbase"] + shown["rear_overhang"],
                                            rel=1e-12)
    defaulted = shown["import"]["defaulted"]
    assert "max_steer_deg" in defaulted  # vehicleDimensions holds no steering limit


@pytest.mark.parametrize("text, needles", [
    ("L = 2.8;\nd = vehicleDimensions('Wheelbase', L);", ["argument 2 of vehicleDimensions(...) on line 2", "'L'",
                                                         "never runs the script"]),
    ("d = vehicleDimensions('Length', 4.7 + 0.1);", ["argument 2", "'4.7 + 0.1'", "not a literal"]),
    ("a = vehicleDimensions(4, 1.8, 1.4);\nb = vehicleDimensions(5, 1.8, 1.4);", ["2 vehicleDimensions(...) calls",
                                                                               "lines 1, 2"]),
    ("d = vehicleDimensions(4.7, 1.8);", ["starts with 2 numbers", "three (length, width, height)"]),
    ("d = vehicleDimensions('Lenght', 4.7);", ["field 'Lenght'", "unknown property", "Wheelbase"]),
    ("d = vehicleDimensions('Length', 4.7, 'length', 5);", ["field 'Length'", "given twice"]),
    ("d = vehicleDimensions('Length');", ["without a value"]),
    ("d = vehicleDimensions('WorldUnits', 'millimeters');", ["WorldUnits", "must be 'meters'"]),
    ("d = vehicleDimensions('Length', 4700, 'Width', 1800);", ["Length", "4700 looks like millimetres"]),
    ("d = vehicleDimensions(4.7, 1.8, 1.4);\nd.Wheelbase = wb;", ["field 'Wheelbase'", "'wb'", "line 2"]),
    ("x = 1;\ny = x';\n", ["a MATLAB script without a vehicleDimensions(...) call"]),
    ("d = vehicleDimensions('Length', 4.7", ["no closing ')'"]),
])
def test_what_is_not_read_is_bad_input_naming_it(ffplan, tmp_path, text, needles):
    script = tmp_path / "v.m"
    script.write_text(text + "\n")
    assert_input_error(ffplan("vehicles", "show", str(script)), *needles)


def test_a_script_is_read_never_run(ffplan, tmp_path):
    script = tmp_path / "v.m"
    witness = tmp_path / "ran"
    script.write_text(f"system('touch {witness}');\nd = vehicleDimensions(4.7, 1.8, 1.4);\n")
    assert _show(ffplan, script)["wheelbase"] == pytest.approx(2.8)
    assert not witness.exists()


def test_a_profile_that_mentions_the_call_is_still_a_profile(ffplan, tmp_path):
    profile = tmp_path / "mine.yaml"
    profile.write_text("name: mine\ndescription: measured, then vehicleDimensions(4.7, 1.8, 1.4) in MATLAB\n"
                       "width: 1.6\nfront_overhang: 0.6\nwheelbase: 2.4\nrear_overhang: 0.8\nmax_steer_deg: 40\n"
                       "offset: 2.4\n")
    shown = _show(ffplan, profile)
    assert shown["wheelbase"] == 2.4 and "import" not in shown


lengths = st.floats(min_value=0.05, max_value=20.0, allow_nan=False).map(lambda v: round(v, 3))


@pytest.mark.hostile
@pytest.mark.slow
@settings(max_examples=40, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(wheelbase=lengths, front=lengths, rear=lengths, width=lengths, style=st.sampled_from(
    ["pairs", "Name=Value", "positional", "assignments"]), quote=st.sampled_from(["'", '"']),
    case=st.sampled_from([str, str.lower, str.upper]), spaces=st.sampled_from(["", " ", "  "]),
    newline=st.booleans())
def test_any_spelling_of_the_literal_call_reads_the_same_vehicle(ffplan, tmp_path, wheelbase, front, rear, width,
                                                                 style, quote, case, spaces, newline):
    length = round(front + wheelbase + rear, 3)
    values = {"Length": length, "Width": width, "FrontOverhang": front, "RearOverhang": rear}
    sep = f",{spaces}" + (" ...\n    " if newline else "")
    if style == "pairs":
        body = sep.join(f"{quote}{case(k)}{quote}{sep}{v!r}" for k, v in values.items())
        text = f"v = vehicleDimensions({body});"
    elif style == "Name=Value":
        text = f"v = vehicleDimensions({sep.join(f'{k}={spaces}{v!r}' for k, v in values.items())});"
    elif style == "positional":
        text = (f"v = vehicleDimensions({length!r}{sep}{width!r}{sep}1.4{sep}{quote}{case('FrontOverhang')}{quote}"
                f"{sep}{front!r}{sep}{quote}RearOverhang{quote}{sep}{rear!r});")
    else:
        text = "v = vehicleDimensions;\n" + "".join(f"v.{k}{spaces}={spaces}{val!r};  % set\n"
                                                    for k, val in values.items())
    script = tmp_path / "v.m"
    script.write_text(text + "\n")
    run = ffplan("vehicles", "show", str(script), "--json")
    derived = length - front - rear
    if derived < 1e-4:  # a wheelbase that rounding made vanish: refused, as the table would be
        assert run.code == 2
        return
    assert run.code == 0, (text, run.err)
    shown = json.loads(run.out)
    assert shown["wheelbase"] == pytest.approx(derived, rel=1e-9, abs=1e-9)
    assert (shown["front_overhang"], shown["rear_overhang"], shown["width"]) == (front, rear, width)


_PIECES = ["vehicleDimensions", "(", ")", "'", '"', "''", ",", "=", "==", "...", "%", "%{", "%}", "\n", ";", " ",
           "4.7", "-1", "1e3", ".5", "Length", "Wheelbase", "WorldUnits", "meters", "v", ".", "[", "]", "{", "}",
           "x'", "v.Length", "\t", "é", "\x00"]


@pytest.mark.hostile
@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(_PIECES), max_size=40))
def test_the_script_reader_answers_any_text_with_a_table_nothing_or_bad_input(pieces):
    from ffplan import formats
    from ffplan.errors import ProfileError

    text = "".join(pieces)
    try:
        script = formats.matlab_script(text, "fuzz.m")
    except ProfileError as exc:
        assert len(str(exc)) <= 400
        return
    if script is None:
        assert formats._CALL_RE.search("\n".join(formats._code_lines(text))) is None
        return
    try:
        formats.convert(script, "fuzz.m")
    except ProfileError as exc:
        assert len(str(exc)) <= 400

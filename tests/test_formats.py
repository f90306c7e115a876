"""Vehicle files of Autoware, CommonRoad and MATLAB: the mapping's numbers, the stated defaults,
bad input naming the field as the format spells it, and the import round trip."""

from __future__ import annotations

import json
import math
import textwrap
from pathlib import Path

import pytest

from conftest import assert_input_error
from ffplan import formats
from ffplan.errors import ProfileError
from ffplan.profiles import import_file, load_profile, resolve_vehicle

DATA = Path(__file__).parent / "data" / "vehicles"
AUTOWARE = DATA / "vehicle_info.param.yaml"
COMMONROAD = DATA / "parameters_vehicle2.yaml"
MATLAB_JSON = DATA / "vehicle_dimensions.json"
MATLAB_YAML = DATA / "vehicle_dimensions.yaml"


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


# --------------------------------------------------------------------------- the mapping


def test_autoware_mapping():
    v = load_profile(AUTOWARE)
    assert v.wheelbase == 2.79 and v.front_overhang == 1.0 and v.rear_overhang == 1.1
    assert v.width == pytest.approx(0.128 + 1.64 + 0.128, abs=1e-12)  # left + tread + right overhang
    assert v.track == 1.64  # wheel_tread: between the wheel centres
    assert v.max_steer_deg == pytest.approx(math.degrees(0.70))  # radians in the file
    assert v.length == pytest.approx(1.0 + 2.79 + 1.1)
    assert v.r_min == pytest.approx(2.79 / math.tan(0.70))
    assert v.offset == pytest.approx(1.5 * v.width)  # the stated default
    assert v.name == "vehicle_info.param"  # from the file name


def test_commonroad_mapping_states_its_overhang_assumption():
    v, imported = import_file(COMMONROAD)
    assert imported.format == "commonroad"
    assert v.wheelbase == pytest.approx(1.156 + 1.422)  # a + b
    assert v.width == 1.61
    assert v.length == pytest.approx(4.508)  # the body keeps its length l
    assert v.front_overhang == v.rear_overhang == pytest.approx((4.508 - 1.156 - 1.422) / 2)
    assert v.max_steer_deg == pytest.approx(math.degrees(1.066))
    assert v.track is None  # CommonRoad has no track: the documented default, the width
    assert imported.notes["front_overhang"].startswith("assumed")
    assert set(imported.defaulted) == {"name", "description", "front_overhang", "rear_overhang", "offset", "track"}


@pytest.mark.parametrize("path", [MATLAB_JSON, MATLAB_YAML], ids=["json", "yaml"])
def test_matlab_mapping_and_its_steering_default(path):
    v, imported = import_file(path)
    assert imported.format == "matlab"
    assert (v.length, v.width, v.wheelbase, v.front_overhang, v.rear_overhang) == (4.7, 1.8, 2.8, 0.9, 1.0)
    assert v.max_steer_deg == formats.DEFAULT_MAX_STEER_DEG == 40.0
    assert imported.notes["max_steer_deg"].startswith("default")
    assert v.offset == pytest.approx(2.7)


def test_offset_default_is_the_papers_car_for_the_papers_width():
    imported = formats.convert({"Length": 3.8, "Width": 1.6, "Wheelbase": 2.4, "FrontOverhang": 0.6,
                                "RearOverhang": 0.8}, "car.json")
    assert imported.profile["offset"] == pytest.approx(2.4)  # Table I: the car's Y = 2.4 m


def test_a_native_profile_is_not_taken_for_a_foreign_format():
    assert formats.detect({"name": "car", "width": 1.6}) is None
    from ffplan.profiles import builtin_dir

    assert import_file(builtin_dir() / "car.yaml")[1] is None


def test_a_mapped_vehicle_plans_like_the_same_native_profile(tmp_path, ffplan):
    native = write(tmp_path, "same.yaml", """\
        name: same
        width: 1.8
        front_overhang: 0.9
        wheelbase: 2.8
        rear_overhang: 1.0
        max_steer_deg: 40
        offset: 2.7
        """)
    a = ffplan("park", "--vehicle", str(native), "--gap", "6.5", "--json")
    b = ffplan("park", "--vehicle", str(MATLAB_JSON), "--gap", "6.5", "--json")
    assert a.code == b.code
    da, db = json.loads(a.out), json.loads(b.out)
    for key in ("feasible", "curve", "length", "start_offset", "gap_min"):
        assert da[key] == db[key], key


# --------------------------------------------------------------------------- bad input


AUTOWARE_TEXT = AUTOWARE.read_text()


@pytest.mark.parametrize("field", formats._AUTOWARE_FIELDS)
def test_autoware_missing_field_names_it(tmp_path, ffplan, field):
    text = "\n".join(line for line in AUTOWARE_TEXT.splitlines() if not line.strip().startswith(field + ":"))
    path = write(tmp_path, "vehicle_info.param.yaml", text)
    run = ffplan("xmin", "--vehicle", str(path))
    assert_input_error(run, path.name, f"/**.ros__parameters.{field}", "missing")


def test_autoware_steering_in_degrees_is_named_as_such(tmp_path, ffplan):
    path = write(tmp_path, "v.yaml", AUTOWARE_TEXT.replace("max_steer_angle: 0.70", "max_steer_angle: 40"))
    run = ffplan("xmin", "--vehicle", str(path))
    assert_input_error(run, "max_steer_angle", "radians", "looks like degrees")


def test_autoware_text_for_a_number_names_the_field(tmp_path, ffplan):
    path = write(tmp_path, "v.yaml", AUTOWARE_TEXT.replace("wheel_tread: 1.64", "wheel_tread: wide"))
    assert_input_error(ffplan("vehicles", "show", str(path)), "wheel_tread", "number of metres", "'wide'")


@pytest.mark.parametrize("remove, field", [("l: 4.508", "'l'"), ("a: 1.156", "'a'"), ("  max: 1.066", "'steering.max'")])
def test_commonroad_missing_field_names_it(tmp_path, ffplan, remove, field):
    text = "\n".join(line for line in COMMONROAD.read_text().splitlines() if not line.startswith(remove))
    path = write(tmp_path, "p.yaml", text)
    assert_input_error(ffplan("xmin", "--vehicle", str(path)), f"field {field}", "missing")


def test_commonroad_wheelbase_longer_than_the_body(tmp_path, ffplan):
    path = write(tmp_path, "p.yaml", COMMONROAD.read_text().replace("l: 4.508", "l: 2.5"))
    assert_input_error(ffplan("xmin", "--vehicle", str(path)), "field 'l'", "a + b = 2.578")


def test_matlab_wrong_units_and_inconsistent_length(tmp_path, ffplan):
    feet = write(tmp_path, "d.yaml", MATLAB_YAML.read_text().replace("WorldUnits: meters", "WorldUnits: feet"))
    assert_input_error(ffplan("xmin", "--vehicle", str(feet)), "WorldUnits", "'feet'")
    short = write(tmp_path, "e.yaml", MATLAB_YAML.read_text().replace("Length: 4.7", "Length: 4.0"))
    assert_input_error(ffplan("xmin", "--vehicle", str(short)), "Length", "4.7")
    nowheel = write(tmp_path, "f.json", json.dumps({"vehicleDimensions": {"Length": 4.7, "Width": 1.8,
                                                                          "FrontOverhang": 0.9, "RearOverhang": 1.0}}))
    assert_input_error(ffplan("xmin", "--vehicle", str(nowheel)), "vehicleDimensions.Wheelbase", "missing")


def test_a_mapped_value_fails_the_native_checks_like_a_profile():
    # The steering limit is a fine Autoware value (below pi/2 rad), but in degrees beyond ffplan's 89.9999.
    data = {"/**": {"ros__parameters": {"wheel_base": 2.79, "front_overhang": 1.0, "rear_overhang": 1.1,
                                        "wheel_tread": 1.6, "left_overhang": 0.1, "right_overhang": 0.1,
                                        "max_steer_angle": 1.570795}}}
    with pytest.raises(ProfileError) as info:
        formats.import_vehicle(data, "steep.yaml")
    assert info.value.field == "max_steer_deg"
    assert "from max_steer_angle (radians → degrees)" in str(info.value) and "89.9999" in str(info.value)


# --------------------------------------------------------------------------- show and import


def test_vehicles_show_states_the_format_and_the_defaults(ffplan):
    run = ffplan("vehicles", "show", str(COMMONROAD))
    assert run.code == 0, run.err
    assert "CommonRoad" in run.out and "assumed: (l - a - b) / 2" in run.out
    assert "Defaulted or assumed" in run.out and "offset" in run.out
    data = json.loads(ffplan("vehicles", "show", str(AUTOWARE), "--json").out)
    assert data["import"]["format"] == "autoware"
    assert "offset" in data["import"]["defaulted"] and "wheelbase" not in data["import"]["defaulted"]
    assert data["import"]["notes"]["width"] == "from left_overhang + wheel_tread + right_overhang"
    assert "import" not in json.loads(ffplan("vehicles", "show", "car", "--json").out)  # the contract unchanged


@pytest.mark.parametrize("path", [AUTOWARE, COMMONROAD, MATLAB_JSON, MATLAB_YAML], ids=lambda p: p.name)
def test_import_round_trip(tmp_path, ffplan, path):
    run = ffplan("vehicles", "import", str(path), "-o", str(tmp_path / "mine.yaml"))
    assert run.code == 0, run.err
    written = load_profile(tmp_path / "mine.yaml")
    original = load_profile(path)
    assert written.name == "mine"  # the -o file name, so that --vehicles-dir finds it
    assert written == type(original)(**{**{f: getattr(original, f) for f in (
        "width", "front_overhang", "wheelbase", "rear_overhang", "max_steer_deg", "offset", "track", "description")},
        "name": "mine"})
    assert resolve_vehicle("mine", tmp_path) == written


def test_import_to_stdout_with_a_name(ffplan, tmp_path):
    run = ffplan("vehicles", "import", str(AUTOWARE), "--name", "ego")
    assert run.code == 0, run.err
    assert "name: ego" in run.out and "# default: 1.5 × the width" in run.out
    (tmp_path / "ego.yaml").write_text(run.out)
    assert load_profile(tmp_path / "ego.yaml").wheelbase == 2.79


def test_import_bad_name_and_missing_file(ffplan):
    assert_input_error(ffplan("vehicles", "import", str(AUTOWARE), "--name", "two words"), "--name")
    assert_input_error(ffplan("vehicles", "import", "nowhere.yaml"), "nowhere.yaml")


def test_a_file_of_no_known_format(tmp_path, ffplan):
    path = write(tmp_path, "x.yaml", "colour: red\n")
    assert_input_error(ffplan("vehicles", "import", str(path)), str(path))


@pytest.mark.parametrize("value, needles", [
    ("1e-3", None),                                   # YAML 1.1 text for a number: read as a person means it
    ("9" * 500, ("wheel_tread", "at most")),          # an absurd integer: refused before any conversion
    ("[1, 2]", ("wheel_tread", "must be")),           # a structure where a number belongs
])
def test_numbers_in_other_formats_follow_the_rules_of_profiles(tmp_path, ffplan, value, needles):
    path = write(tmp_path, "v.yaml", AUTOWARE_TEXT.replace("wheel_tread: 1.64", f"wheel_tread: {value}"))
    run = ffplan("vehicles", "show", str(path), "--json")
    if needles is None:
        assert run.code == 0, run.err
    else:
        assert_input_error(run, *needles)

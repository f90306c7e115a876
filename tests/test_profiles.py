"""Vehicle profiles: the built-ins, lookup, and every validation error (one line naming file and field)."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import pytest

from ffplan.errors import FieldError, InputError, ProfileError
from ffplan.profiles import ENV_VAR, builtin_dir, builtin_names, list_profiles, load_profile, resolve_vehicle
from ffplan.vehicle import Vehicle

GOOD = """\
name: van
width: 2.0
front_overhang: 0.9
wheelbase: 3.3
rear_overhang: 1.1
max_steer_deg: 35
offset: 2.8
"""

TABLE_ONE = {  # Wang & Cartmell Table I: W, TF, L, TB, TL, Y
    "truck": (2.5, 1.3, 6.2, 2.5, 10.0, 3.5),
    "car": (1.6, 0.6, 2.4, 0.8, 3.8, 2.4),
    "robot": (1.5, 0.2, 1.1, 0.2, 1.5, 2.0),
}


def write(tmp_path: Path, text: str, name: str = "van.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


@pytest.mark.parametrize("name", sorted(TABLE_ONE))
def test_builtins_have_the_table_one_dimensions(name):
    v = resolve_vehicle(name)
    W, TF, L, TB, TL, Y = TABLE_ONE[name]
    assert (v.width, v.front_overhang, v.wheelbase, v.rear_overhang, v.offset) == (W, TF, L, TB, Y)
    assert v.length == pytest.approx(TL)
    assert v.max_steer_deg == 40
    assert v.source == "built-in"
    assert v.track_width == v.width  # documented default when `track` is absent


def test_builtin_names():
    assert builtin_names() == ["benchmark-car", "car", "robot", "truck"]


def test_builtin_profiles_ship_inside_the_installed_package():
    import ffplan

    package = Path(ffplan.__file__).resolve().parent
    if (package.parent.name == "src") and (package.parents[1] / "pyproject.toml").exists():
        pytest.skip("running from a source checkout (editable install)")
    assert builtin_dir() == package / "vehicles"
    assert sorted(p.name for p in builtin_dir().glob("*.yaml")) == ["benchmark-car.yaml", "car.yaml", "robot.yaml", "truck.yaml"]


def test_r_min_of_the_car_is_2_86_not_the_printed_2_38():
    assert resolve_vehicle("car").r_min == pytest.approx(2.4 / math.tan(math.radians(40)))
    assert resolve_vehicle("car").r_min == pytest.approx(2.860, abs=5e-4)


def test_a_good_file_loads(tmp_path):
    v = load_profile(write(tmp_path, GOOD))
    assert v == Vehicle("van", 2.0, 0.9, 3.3, 1.1, 35.0, 2.8)
    assert v.length == pytest.approx(5.3)


def test_lookup_by_path_and_by_directory_and_environment(tmp_path, monkeypatch):
    path = write(tmp_path, GOOD)
    assert resolve_vehicle(str(path)).name == "van"
    assert resolve_vehicle("van", vehicles_dir=tmp_path).source == str(path)
    monkeypatch.setenv(ENV_VAR, str(tmp_path))
    assert resolve_vehicle("van").name == "van"
    assert resolve_vehicle("car").source == "built-in"


def test_a_user_profile_shadows_a_builtin_of_the_same_name(tmp_path):
    write(tmp_path, GOOD.replace("name: van", "name: car"), "car.yaml")
    found, errors = list_profiles(tmp_path)
    assert not errors
    by_name = {v.name: v for v in found}
    assert by_name["car"].wheelbase == 3.3
    assert sorted(by_name) == ["benchmark-car", "car", "robot", "truck"]


def test_unknown_vehicle_lists_the_known_names():
    with pytest.raises(FieldError, match=r"no vehicle 'cart'; did you mean 'car'\? known: benchmark-car, car, robot, truck"):
        resolve_vehicle("cart")


def test_missing_directory_is_named(tmp_path):
    with pytest.raises(InputError, match="--vehicles-dir: no such directory"):
        resolve_vehicle("car", vehicles_dir=tmp_path / "nope")


def test_name_must_match_the_file_in_a_profile_directory(tmp_path):
    write(tmp_path, GOOD, "other.yaml")
    with pytest.raises(ProfileError, match="field 'name': 'van' does not match the file name 'other.yaml'"):
        resolve_vehicle("other", vehicles_dir=tmp_path)


BAD = [
    # (yaml text, field named, words in the message)
    (GOOD.replace("wheelbase:", "wheel_base:"), "wheel_base", "did you mean 'wheelbase'"),
    (GOOD + "colour: red\n", "colour", "unknown field"),
    (GOOD.replace("offset: 2.8\n", ""), "offset", "missing"),
    (GOOD.replace("width: 2.0", "width: wide"), "width", "must be a number of metres"),
    (GOOD.replace("width: 2.0", "width: -2.0"), "width", "positive"),
    (GOOD.replace("width: 2.0", "width: 0"), "width", "positive"),
    (GOOD.replace("width: 2.0", "width: .nan"), "width", "finite"),
    (GOOD.replace("width: 2.0", "width: true"), "width", "must be a number"),
    (GOOD.replace("max_steer_deg: 35", "max_steer_deg: 90"), "max_steer_deg", "between 0 and 90"),
    (GOOD.replace("max_steer_deg: 35", "max_steer_deg: 0"), "max_steer_deg", "between 0 and 90"),
    (GOOD.replace("max_steer_deg: 35", "max_steer_deg: -10"), "max_steer_deg", "between 0 and 90"),
    (GOOD + "length: 5.0\n", "length", "does not equal"),
    (GOOD + "track: 2.5\n", "track", "must not exceed the body width"),
    (GOOD.replace("name: van", "name: 'a b'"), "name", "must be a word"),
    (GOOD.replace("name: van", "name: 12"), "name", "must be a word"),
]


@pytest.mark.parametrize("text,field,words", BAD)
def test_validation_names_the_file_and_field(tmp_path, text, field, words):
    path = write(tmp_path, text)
    with pytest.raises(ProfileError) as info:
        load_profile(path)
    message = str(info.value)
    assert message.startswith(f"{path}: field '{field}': ")
    assert words in message
    assert "\n" not in message


def test_length_within_a_millimetre_is_accepted(tmp_path):
    assert load_profile(write(tmp_path, GOOD + "length: 5.3009\n")).length == pytest.approx(5.3)


@pytest.mark.parametrize(
    "text,words",
    [
        ("name: [unclosed\n", "malformed YAML at line"),
        ("- just\n- a list\n", "must be a mapping"),
        ("", "must be a mapping of field: value, got empty"),
        (GOOD + "width: 3.0\n", "duplicate key 'width'"),
        ("!!python/object/apply:os.system ['echo pwned']\n", "malformed YAML"),
    ],
)
def test_malformed_files(tmp_path, text, words):
    path = write(tmp_path, text)
    with pytest.raises(ProfileError, match=words) as info:
        load_profile(path)
    assert str(info.value).startswith(str(path))


def test_reload_after_the_file_changes(tmp_path):
    path = write(tmp_path, GOOD)
    assert load_profile(path).wheelbase == 3.3
    path.write_text(GOOD.replace("wheelbase: 3.3", "wheelbase: 3.45"))
    import os

    os.utime(path, ns=(1, 1))
    assert load_profile(path).wheelbase == 3.45


def test_listing_reports_bad_files_without_hiding_good_ones(tmp_path):
    write(tmp_path, GOOD)
    write(tmp_path, GOOD.replace("name: van", "name: bad").replace("width: 2.0", "width: -1"), "bad.yaml")
    found, errors = list_profiles(tmp_path)
    assert "van" in {v.name for v in found}
    assert len(errors) == 1 and "bad.yaml: field 'width'" in str(errors[0])

"""Hostile files and names: profile names YAML reads as something else, messages bounded in every field of
every vehicle format, inputs that cannot be read, outputs that cannot be read back.

Each test is what a user can really do: name a profile ``yes`` or ``2001-01-01``, hand ffplan a 60 KB value
in a foreign vehicle file, point it at a profile it may not read, write to a file it may only write.
"""

from __future__ import annotations

import copy
import json
import os
import shutil
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from conftest import assert_input_error

DATA = Path(__file__).parent / "data" / "vehicles"
AUTOWARE = DATA / "vehicle_info.param.yaml"

_SETTINGS = settings(max_examples=40, suppress_health_check=[HealthCheck.function_scoped_fixture])

#: Words YAML 1.1 (PyYAML) reads as a bool, nothing, a number or a date, all of them valid profile names.
YAML_WORDS = ["yes", "Yes", "YES", "no", "No", "on", "On", "ON", "off", "Off", "true", "True", "false", "FALSE",
              "null", "Null", "NULL", "123", "0", "007", "1.5", "1e3", "1.5e3", "0x10", "0o17", "0b101", "1_000",
              "1_000.5", "2001-01-01", "2001-02-30", "9" * 120, "1" * 60]

names = st.one_of(
    st.sampled_from(YAML_WORDS),
    st.from_regex(r"\A[A-Za-z0-9][A-Za-z0-9_.-]{0,20}\Z"),
)


def _profile_name(ffplan, path: Path) -> str:
    run = ffplan("vehicles", "show", str(path), "--json")
    assert run.code == 0, run.err
    return json.loads(run.out)["name"]


@pytest.mark.hostile
@_SETTINGS
@given(name=names)
@example(name="yes")
@example(name="2001-01-01")
def test_an_imported_profile_keeps_its_name_whatever_yaml_would_read_it_as(ffplan, tmp_path, name):
    """``vehicles import --name N`` writes N so that ``vehicles show`` and ``--vehicles-dir`` read N back."""
    shelf = tmp_path / "shelf"
    shelf.mkdir(exist_ok=True)
    target = shelf / f"{name}.yaml"
    run = ffplan("vehicles", "import", str(AUTOWARE), "--name", name, "-o", str(target))
    assert run.code == 0, run.err
    assert _profile_name(ffplan, target) == name
    # found by name in a profile directory: the file's stem and its name agree
    found = ffplan("xmin", "--vehicles-dir", str(shelf), "--vehicle", name, "--curve", "cubic", "--json")
    assert found.code == 0, found.err
    assert yaml.safe_load(target.read_text())["name"] == name  # any YAML reader, not only ffplan's
    target.unlink()


@pytest.mark.hostile
@pytest.mark.parametrize("stem", ["no", "on", "off", "NULL", "0x10", "1_000", "2001-01-01", "123", "1.5"])
def test_the_name_taken_from_a_file_stem_loads_back(ffplan, tmp_path, stem):
    """Without --name the name is the -o file's stem, else the input's: both load back as that word."""
    source = tmp_path / f"{stem}.yaml"
    shutil.copy(AUTOWARE, source)
    run = ffplan("vehicles", "import", str(source))  # to stdout: the input's stem
    assert run.code == 0, run.err
    written = tmp_path / "stdout.yaml"
    written.write_text(run.out)
    assert _profile_name(ffplan, written) == stem
    out = tmp_path / "out" / f"{stem}.yaml"
    out.parent.mkdir()
    run = ffplan("vehicles", "import", str(AUTOWARE), "-o", str(out))  # the -o file's stem
    assert run.code == 0, run.err
    assert _profile_name(ffplan, out) == stem


def test_plain_names_stay_plain(ffplan, tmp_path):
    out = tmp_path / "ego.yaml"
    assert ffplan("vehicles", "import", str(AUTOWARE), "-o", str(out)).code == 0
    assert "name: ego  #" in out.read_text()


def test_a_hand_written_name_yaml_reads_as_a_bool_says_to_quote_it(ffplan, tmp_path):
    profile = tmp_path / "yes.yaml"
    profile.write_text("name: yes\nwidth: 1.6\nfront_overhang: 0.6\nwheelbase: 2.4\nrear_overhang: 0.8\n"
                       "max_steer_deg: 40\noffset: 2.4\n")
    assert_input_error(ffplan("vehicles", "show", str(profile)), "field 'name'", "got True",
                       'write the name in quotes, e.g. name: "yes"')
    profile.write_text(profile.read_text().replace("name: yes", 'name: "yes"'))
    assert _profile_name(ffplan, profile) == "yes"

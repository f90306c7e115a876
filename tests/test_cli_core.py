"""The core commands as a user runs them: exit codes, messages, and the JSON/CSV contracts."""

from __future__ import annotations

import csv
import io
import json
import math

import pytest

from conftest import assert_input_error
from ffplan.steering import x_min

XMIN_KEYS = {"vehicle", "curve", "offset", "wheelbase", "max_steer_deg", "r_min", "x_min", "k1", "k2"}


def test_xmin_json_contract_from_another_directory(ffplan_sub):
    run = ffplan_sub("xmin", "--vehicle", "car", "--curve", "all", "--json")
    assert run.code == 0, run.err
    rows = json.loads(run.out)  # stdout is nothing but JSON
    assert [r["curve"] for r in rows] == ["quintic", "cubic", "cosine"]
    for row in rows:
        assert XMIN_KEYS <= row.keys()
        assert row["vehicle"] == "car" and row["offset"] == 2.4 and row["wheelbase"] == 2.4
        assert row["r_min"] == pytest.approx(2.4 / math.tan(math.radians(40)))
        assert row["k2"] == pytest.approx(row["x_min"] / row["offset"])
    cosine = rows[2]
    assert cosine["x_min"] == pytest.approx(math.pi * math.sqrt(2.4 * 2.4 / (2 * math.tan(math.radians(40)))))
    assert run.err == ""


def test_xmin_table_lists_each_curve(ffplan_sub):
    run = ffplan_sub("xmin", "--vehicle", "truck")
    assert run.code == 0
    for name in ("quintic", "cubic", "cosine", "R_min [m]", "X_min [m]"):  # units shown, not read as markup
        assert name in run.out
    assert "7.389" in run.out  # R_min of the truck


@pytest.mark.slow
def test_table_headers_show_their_units_on_every_console(ffplan_sub):
    """A header such as 'length [m]' is text: neither the plain tables of a pipe nor rich may eat '[m]'."""
    piped = ffplan_sub("park", "--gap", "4.5")
    assert piped.code == 0 and "length [m]" in piped.out and "clearance [m]" in piped.out
    assert "park time [s]" in ffplan_sub("curves").out
    coloured = ffplan_sub("xmin", env={"FORCE_COLOR": "1"})  # rich's own rendering, with its escape codes
    assert coloured.code == 0 and "\x1b[" in coloured.out and "R_min [m]" in coloured.out


def test_xmin_overrides_and_alias(ffplan):
    run = ffplan("xmin", "--curve", "triangular", "--offset", "3", "--max-steer", "30", "--json")
    assert run.code == 0
    (row,) = json.loads(run.out)
    assert row["curve"] == "cosine" and row["offset"] == 3.0 and row["max_steer_deg"] == 30.0
    assert row["x_min"] == pytest.approx(x_min("cosine", wheelbase=2.4, offset=3, max_steer_deg=30).x_min)


@pytest.mark.parametrize(
    "args,needles",
    [
        (["--offset", "-1"], ["--offset", "positive"]),
        (["--offset", "0"], ["--offset", "positive"]),
        (["--offset", "nan"], ["--offset", "finite"]),
        (["--offset", "inf"], ["--offset", "finite"]),
        (["--offset", "abc"], ["--offset"]),
        (["--max-steer", "90"], ["--max-steer", "between 0 and 90"]),
        (["--max-steer", "0"], ["--max-steer", "between 0 and 90"]),
        (["--curve", "spline"], ["--curve", "quintic", "cosine"]),
        (["--vehicle", "bus"], ["--vehicle", "known: benchmark-car, car, robot, truck"]),
        (["--vehicle", "nowhere.yaml"], ["--vehicle", "no such profile file"]),
        (["--vehicles-dir", "/no/such/dir"], ["--vehicles-dir", "no such directory"]),
        (["--frobnicate"], ["--frobnicate"]),
    ],
)
@pytest.mark.slow
def test_xmin_bad_options(ffplan_sub, args, needles):
    """Through the installed console script, from another directory, as a user runs it."""
    assert_input_error(ffplan_sub("xmin", *args), *needles)


def test_bad_profile_file_is_one_line_naming_file_and_field(ffplan_sub, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nwidth: 1.6\nfront_overhang: 0.6\nwheel_base: 2.4\nrear_overhang: 0.8\nmax_steer_deg: 40\noffset: 2\n")
    run = ffplan_sub("xmin", "--vehicle", str(bad))
    assert_input_error(run, str(bad), "field 'wheel_base'", "did you mean 'wheelbase'")


def test_environment_directory_of_profiles(ffplan_sub, tmp_path):
    d = tmp_path / "fleet"
    d.mkdir()
    (d / "van.yaml").write_text("name: van\nwidth: 2\nfront_overhang: 0.9\nwheelbase: 3.3\nrear_overhang: 1.1\nmax_steer_deg: 35\noffset: 2.8\n")
    run = ffplan_sub("xmin", "--vehicle", "van", "--json", env={"FFPLAN_VEHICLES": str(d)})
    assert run.code == 0, run.err
    assert json.loads(run.out)[0]["vehicle"] == "van"
    listing = ffplan_sub("vehicles", "--json", env={"FFPLAN_VEHICLES": str(d)})
    assert {v["name"] for v in json.loads(listing.out)} == {"benchmark-car", "car", "robot", "truck", "van"}


def test_vehicles_list_with_bad_profiles_is_one_line_and_exit_2(ffplan, tmp_path):
    d = tmp_path / "fleet"
    d.mkdir()
    good = "name: {n}\nwidth: 2\nfront_overhang: 0.9\nwheelbase: 3.3\nrear_overhang: 1.1\nmax_steer_deg: 35\noffset: 2.8\n"
    (d / "van.yaml").write_text(good.format(n="van"))
    (d / "bad.yaml").write_text(good.format(n="bad").replace("width: 2", "width: -2"))
    (d / "worse.yaml").write_text(good.format(n="worse").replace("wheelbase", "wheel_base"))
    assert_input_error(ffplan("vehicles", "--vehicles-dir", str(d)), "bad.yaml: field 'width'", "(and 1 more invalid profile)")
    assert ffplan("vehicles", "show", "van", "--vehicles-dir", str(d)).code == 0


def test_vehicles_list_and_show(ffplan):
    run = ffplan("vehicles")
    assert run.code == 0
    for name in ("car", "truck", "robot", "built-in", "R_min"):
        assert name in run.out
    shown = ffplan("vehicles", "show", "robot", "--json")
    data = json.loads(shown.out)
    assert data["wheelbase"] == 1.1 and data["length"] == pytest.approx(1.5)
    assert_input_error(ffplan("vehicles", "show", "bus"), "no vehicle 'bus'")


def _csv(text):
    return list(csv.DictReader(io.StringIO(text)))


def test_path_csv_meets_the_boundary_conditions(ffplan):
    run = ffplan("path", "--curve", "quintic", "--length", "6.5", "--offset", "2.4", "--step", "0.5")
    assert run.code == 0, run.err
    rows = _csv(run.out)
    assert {"x", "y", "heading_deg", "curvature", "steer_deg"} <= rows[0].keys()
    assert float(rows[0]["x"]) == 0 and float(rows[-1]["x"]) == pytest.approx(6.5)
    assert float(rows[-1]["y"]) == pytest.approx(2.4)
    assert float(rows[0]["steer_deg"]) == 0 and float(rows[-1]["steer_deg"]) == pytest.approx(0, abs=1e-9)
    assert len(rows) == 14


def test_path_defaults_to_x_min_and_writes_a_file(ffplan, tmp_path):
    out = tmp_path / "p.csv"
    run = ffplan("path", "--curve", "cosine", "-o", str(out))
    assert run.code == 0 and run.out == ""
    rows = _csv(out.read_text())
    assert float(rows[-1]["x"]) == pytest.approx(x_min("cosine", wheelbase=2.4, offset=2.4, max_steer_deg=40).x_min, abs=1e-6)
    assert abs(float(rows[0]["steer_deg"])) == pytest.approx(40.0, abs=1e-6)


def test_path_that_needs_too_much_steering_is_an_answer_with_exit_1(ffplan):
    run = ffplan("path", "--curve", "cubic", "--length", "6.0")
    assert run.code == 1
    needed = math.degrees(math.atan(6 * 2.4 * 2.4 / 6.0**2))  # eq. 22 solved for φ at X = 6
    limit = x_min("cubic", wheelbase=2.4, offset=2.4, max_steer_deg=40).x_min
    assert f"needs {needed:.2f}°" in run.err and "allows 40" in run.err and f"X_min = {limit:.3f}" in run.err
    assert "Traceback" not in run.err
    assert _csv(run.out)  # the path itself is still given


def test_plot_writes_each_figure(ffplan_sub, tmp_path):
    for kind, ext in (("curves", "png"), ("heading", "svg"), ("steering", "pdf"), ("k1k2", "png")):
        out = tmp_path / f"{kind}.{ext}"
        run = ffplan_sub("plot", kind, "-o", str(out))
        assert run.code == 0, run.err
        head = out.read_bytes()[:8]
        assert head.startswith({"png": b"\x89PNG", "svg": b"<?xml", "pdf": b"%PDF"}[ext])
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []  # no temp files left


def test_plot_rejects_unknown_extension_and_kind(ffplan):
    assert_input_error(ffplan("plot", "steering", "-o", "fig.jpg"), "--output", ".png, .svg or .pdf")
    assert_input_error(ffplan("plot", "spiral", "-o", "fig.png"), "spiral")


@pytest.mark.slow
def test_version_and_help_everywhere(ffplan_sub):
    from ffplan import __version__

    run = ffplan_sub("--version")
    assert run.code == 0 and run.out.strip() == f"ffplan {__version__}"
    commands = (["xmin"], ["path"], ["plot"], ["vehicles"], ["vehicles", "show"], ["park"], ["moveoff"], ["table"],
                ["lanechange"], ["overtake"], ["shift"], ["connect"], ["batch"])
    for command in commands:
        help_run = ffplan_sub(*command, "--help")
        assert help_run.code == 0, command
        assert "Example: ffplan" in help_run.out, command


def test_module_entry_point(tmp_path):
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "ffplan", "xmin", "--json"], cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0 and json.loads(proc.stdout)


def test_a_reader_that_stops_early_ends_ffplan_by_sigpipe_not_exit_1(tmp_path):
    """`ffplan path | head -1`: the Unix way (SIGPIPE), not typer's silent exit 1, which would read "infeasible"."""
    import signal
    import subprocess

    from conftest import _ffplan_command

    # 3 MB of CSV: far more than a pipe holds, so ffplan is still writing when the reader goes
    proc = subprocess.Popen([*_ffplan_command(), "path", "--step", "0.0001"], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env={**__import__("os").environ, "COLUMNS": "100"})
    assert proc.stdout.readline()
    proc.stdout.close()
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGPIPE
    assert b"Traceback" not in err


def test_a_bug_is_one_line_and_exit_3_never_a_traceback(ffplan, monkeypatch):
    import ffplan.steering as steering

    def broken(*args, **kwargs):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(steering, "x_min_for", broken)
    run = ffplan("xmin", "--json")
    assert run.code == 3 and run.out == ""
    assert run.err_lines == ["ffplan: internal error: ZeroDivisionError: float division by zero "
                             "(please report it with the command that caused it)"]


@pytest.mark.parametrize("args,needles", [
    (["park", "--gap", "6.2", "--csv", "/proc/no/x.csv"], ["--csv", "does not exist"]),
    (["park", "--gap", "6.2", "--csv", "/proc/x.csv"], ["cannot write '/proc/x.csv'"]),
    (["plot", "curves", "-o", "/proc/x.png"], ["cannot write '/proc/x.png'"]),
    (["park", "--gap", "6.2", "--offset", "1e6"], ["--offset", "between 0.0001 and 10000 m"]),
    (["park", "--gap", "6.2", "--length", "1e-300"], ["--length", "between 0.0001 and 10000 m"]),
    (["lanechange", "--speed", "1e300"], ["--speed", "between 0.001 and 1000 m/s"]),
    (["park", "--gap", "6.2", "--json", "--csv", "-"], ["--csv - and --json both write to stdout"]),
    (["table", "--json", "--csv=-"], ["--csv - and --json both write to stdout"]),
    (["shift", "--offset", "1", "--space-ahead", "4", "--trajectory", "-", "--json"], ["--trajectory"]),
])
def test_outputs_that_cannot_be_written_and_values_out_of_range(ffplan_sub, args, needles):
    assert_input_error(ffplan_sub(*args), *needles)


@pytest.mark.parametrize("args", [
    ["park", "--gap", "6.2", "--steer-rate", "1e-6", "--json"],
    ["lanechange", "--speed", "0.001", "--json"],
    ["shift", "--offset", "0.0001", "--space-ahead", "5", "--json"],
    ["park", "--gap", "6.2", "--max-steer", "89.9999", "--json"],
    ["park", "--gap", "6.2", "--length", "0.001", "--json"],
    ["overtake", "--obstacle-length", "4", "--obstacle-speed", "9.999999999", "--json"],
])
@pytest.mark.slow
def test_extreme_but_legal_values_are_answers(ffplan_sub, args):
    """Slow, tiny or nearly degenerate requests are answered (0 or 1) quickly, not crashed on."""
    run = ffplan_sub(*args)
    assert run.code in (0, 1), run.err
    assert json.loads(run.out)["feasible"] is (run.code == 0)
    assert "Traceback" not in run.err


@pytest.mark.slow
@pytest.mark.parametrize("text,field,words", __import__("test_profiles").BAD)
def test_every_profile_error_through_the_command_line(ffplan_sub, tmp_path, text, field, words):
    path = tmp_path / "van.yaml"
    path.write_text(text)
    assert_input_error(ffplan_sub("xmin", "--vehicle", str(path)), f"{path}: field '{field}'", words)


def test_a_curve_that_cannot_make_the_offset_is_bad_input_for_xmin_and_left_out_by_curves(ffplan):
    # two arcs of R_min reach at most 2·R_min = 5.72 m sideways for the car
    assert_input_error(ffplan("xmin", "--curve", "arcs", "--offset", "6"), "--offset", "arcs", "5.720")
    assert ffplan("xmin", "--curve", "arcs", "--offset", "5.7").code == 0
    run = ffplan("curves", "--offset", "6", "--json")
    assert run.code == 0, run.err
    names = [row["curve"] for row in json.loads(run.out)]
    assert "arcs" not in names and "quintic" in names


def test_a_contact_at_rounding_noise_is_shown_as_zero_not_minus_zero(ffplan_sub):
    """The three-point turn in a 6 m road touches the near kerb at about -1e-13 m: the table says 0.000."""
    run = ffplan_sub("turn", "--road-width", "6")
    assert run.code == 0 and "near kerb" in run.out
    assert "-0.000" not in run.out and " 0.000" in run.out

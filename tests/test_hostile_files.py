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
YAML_WORDS = ["y", "n", "Y", "yes", "Yes", "YES", "no", "No", "on", "On", "ON", "off", "Off", "true", "True", "false", "FALSE",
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
@pytest.mark.slow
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
    if name[:1].isdigit() or name.lower() in ("y", "n"):  # YAML 1.2 would read 1e3 as a number
        assert f'name: "{name}"' in target.read_text()
    target.unlink()


@pytest.mark.parametrize("name", ["yes", "null", "0x10", "2001-01-01", "1.5", "car"])
def test_the_name_option_loads_back(ffplan, tmp_path, name):
    out = tmp_path / f"{name}.yaml"
    assert ffplan("vehicles", "import", str(AUTOWARE), "--name", name, "-o", str(out)).code == 0
    assert _profile_name(ffplan, out) == name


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


# --------------------------------------------------------------------------- inputs that cannot be read


def _car_profile(path: Path, name: str = "secret") -> Path:
    path.write_text(f"name: {name}\nwidth: 1.6\nfront_overhang: 0.6\nwheelbase: 2.4\nrear_overhang: 0.8\n"
                    "max_steer_deg: 40\noffset: 2.4\n")
    return path


def _refuse(monkeypatch, blocked: Path, *, on: str) -> None:
    """Make the system refuse ``blocked`` as an unreadable file (``on='open'``) or an unsearchable directory
    on the way to it (``on='stat'``): EACCES, as for a user without the permission (root has them all)."""
    import builtins
    import errno as errno_

    target = str(blocked)

    def denied(path):
        return PermissionError(errno_.EACCES, os.strerror(errno_.EACCES), os.fspath(path))

    if on == "stat":
        real_stat = os.stat

        def stat(path, *args, **kwargs):
            if isinstance(path, (str, os.PathLike)) and os.fspath(path).endswith(target):
                raise denied(path)
            return real_stat(path, *args, **kwargs)

        monkeypatch.setattr(os, "stat", stat)
    else:
        real_open = builtins.open

        def open_(file, mode="r", *args, **kwargs):
            if isinstance(file, (str, os.PathLike)) and os.fspath(file).endswith(target) and "r" in mode:
                raise denied(file)
            return real_open(file, mode, *args, **kwargs)

        monkeypatch.setattr(builtins, "open", open_)


@pytest.mark.parametrize("on", ["open", "stat"])
def test_a_profile_that_cannot_be_read_says_cannot_read(ffplan, tmp_path, monkeypatch, on):
    shelf = tmp_path / "shelf"
    shelf.mkdir()
    profile = _car_profile(shelf / "secret.yaml")
    _refuse(monkeypatch, profile, on=on)
    for args in (["xmin", "--vehicle", str(profile)], ["xmin", "--vehicles-dir", str(shelf), "--vehicle", "secret"],
                 ["park", "--gap", "6.2", "--parked-vehicle", str(profile)], ["vehicles", "show", str(profile)],
                 ["vehicles", "import", str(profile)], ["vehicles", "--vehicles-dir", str(shelf)]):
        run = ffplan(*args)
        assert_input_error(run, "cannot read", "Permission denied")
        assert "cannot write" not in run.err, (args, run.err)
    monkeypatch.setenv("FFPLAN_VEHICLES", str(shelf))
    assert_input_error(ffplan("xmin", "--vehicle", "secret"), "secret.yaml", "cannot read")


def test_a_batch_row_whose_profile_cannot_be_read_says_cannot_read(ffplan, tmp_path, monkeypatch):
    import csv

    profile = _car_profile(tmp_path / "secret.yaml")
    jobs = tmp_path / "jobs.csv"
    jobs.write_text(f"command,vehicle,gap\npark,{profile},6.2\npark,car,6.2\n")
    _refuse(monkeypatch, profile, on="stat")
    run = ffplan("batch", str(jobs), "-o", str(tmp_path / "out.csv"), "--jobs", "1")
    assert run.code == 1, run.err
    rows = list(csv.DictReader((tmp_path / "out.csv").open()))
    assert [r["status"] for r in rows] == ["error", "ok"]
    assert "cannot read" in rows[0]["error"] and "Permission denied" in rows[0]["error"]


def _unreadable_even_for_root() -> Path | None:
    """A real file the system refuses to open for reading whoever asks (EACCES): a write-only kernel control.

    Only ever opened for reading here; never given as an output.
    """
    path = Path("/proc/sys/vm/drop_caches")
    try:
        with open(path, "rb"):
            return None
    except PermissionError:
        return path
    except OSError:
        return None


_WRITE_ONLY = _unreadable_even_for_root()


@pytest.mark.skipif(_WRITE_ONLY is None, reason="needs a file no one may read (Linux /proc/sys/vm/drop_caches)")
def test_a_real_file_that_may_not_be_read_says_cannot_read(ffplan):
    for args in (["batch", str(_WRITE_ONLY)], ["xmin", "--vehicle", str(_WRITE_ONLY)],
                 ["vehicles", "show", str(_WRITE_ONLY)], ["vehicles", "import", str(_WRITE_ONLY)]):
        run = ffplan(*args)
        assert_input_error(run, "cannot read", "drop_caches", "Permission denied")
        assert "write" not in run.err, (args, run.err)


def test_a_directory_where_an_input_file_is_expected_is_named_a_directory(ffplan, tmp_path):
    (tmp_path / "dir.yaml").mkdir()
    assert_input_error(ffplan("batch", str(tmp_path / "dir.yaml")), "is a directory")
    assert_input_error(ffplan("vehicles", "import", str(tmp_path / "dir.yaml")), "is a directory")
    assert_input_error(ffplan("vehicles", "show", str(tmp_path / "dir.yaml")), "is a directory")
    assert_input_error(ffplan("xmin", "--vehicle", str(tmp_path / "dir.yaml")), "is a directory")


_MEM = Path("/proc/self/mem")  # a regular file whose first byte no process can read: EIO, even for root


@pytest.mark.skipif(not _MEM.is_file(), reason="needs Linux /proc")
def test_a_real_read_error_is_cannot_read_not_cannot_write(ffplan):
    for args in (["batch", str(_MEM)], ["xmin", "--vehicle", str(_MEM)], ["vehicles", "show", str(_MEM)],
                 ["vehicles", "import", str(_MEM)]):
        run = ffplan(*args)
        assert_input_error(run, "cannot read", "/proc/self/mem", "Input/output error")
        assert "write" not in run.err, (args, run.err)


def test_a_jobs_file_name_the_system_cannot_have_is_bad_input_about_the_name(ffplan):
    assert_input_error(ffplan("batch", "n" * 300), "argument FILE", "file name too long")


# --------------------------------------------------------------------------- outputs that cannot be read back


def _path_parameters():
    from hostile import cli_commands

    return [(" ".join(path), param) for path, command in cli_commands() for param in command.params
            if getattr(param.type, "name", None) == "path"]  # click's Path type (typer vendors click)


def test_no_file_option_or_argument_asks_the_system_whether_it_may_read_the_file():
    """ffplan's own checks say what is wrong with a file; click's "Path 'x' is not readable" refused an
    output of mode 0222, which ffplan only writes."""
    found = _path_parameters()
    assert len(found) > 20  # --csv, --png, --gif, --trajectory, -o of every command, vehicles import FILE
    assert [(where, p.name) for where, p in found if p.type.readable] == []


def test_an_output_that_may_be_written_but_not_read_is_written(ffplan, tmp_path, monkeypatch):
    """A file of mode 0222 (write-only): as its owner without root, os.access says it may not be read."""
    outputs = {name: tmp_path / name for name in ("p.csv", "t.csv", "p.png", "profile.yaml", "path.csv")}
    for path in outputs.values():
        path.write_text("previous\n")
        path.chmod(0o222)
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda path, mode, *a, **k: (
        False if mode & os.R_OK and Path(path).name in outputs else real_access(path, mode, *a, **k)))
    assert ffplan("park", "--gap", "6.2", "--csv", str(outputs["p.csv"]), "--trajectory", str(outputs["t.csv"]),
                  "--png", str(outputs["p.png"])).code == 0
    assert ffplan("path", "-o", str(outputs["path.csv"])).code == 0
    assert ffplan("vehicles", "import", str(AUTOWARE), "-o", str(outputs["profile.yaml"])).code == 0
    for path in outputs.values():
        assert path.stat().st_mode & 0o777 == 0o222  # the file keeps its permissions
        path.chmod(0o644)
        assert path.read_bytes() != b"previous\n"


def _as_nobody() -> list[str] | None:
    """A command prefix running ffplan as the unprivileged user ``nobody`` (None where that cannot be done)."""
    from conftest import _ffplan_command

    setpriv = shutil.which("setpriv")
    if os.name != "posix" or os.geteuid() != 0 or setpriv is None:
        return None
    import pwd
    import subprocess

    try:
        user = pwd.getpwnam("nobody")
    except KeyError:
        return None
    prefix = [setpriv, f"--reuid={user.pw_uid}", f"--regid={user.pw_gid}", "--clear-groups", *_ffplan_command()]
    try:  # the installed program must be readable by nobody
        ok = subprocess.run([*prefix, "--version"], capture_output=True, timeout=120).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return None
    return prefix if ok else None


@pytest.mark.hostile
@pytest.mark.slow
def test_as_a_user_without_permissions_reads_say_cannot_read_and_write_only_outputs_are_written():
    """The real thing, where root can drop its privileges: a profile of mode 000, a profile directory that
    may not be searched, a batch file of mode 000, outputs of mode 0222."""
    import subprocess
    import tempfile

    prefix = _as_nobody()
    if prefix is None:
        pytest.skip("needs root, setpriv and a user nobody who can run the installed ffplan")
    import pwd

    nobody = pwd.getpwnam("nobody")
    scene = Path(tempfile.mkdtemp(prefix="ffplan-nobody-"))
    try:
        scene.chmod(0o755)
        locked = scene / "locked"
        locked.mkdir()
        _car_profile(locked / "inside.yaml", "inside")
        _car_profile(scene / "secret.yaml")
        (scene / "jobs.csv").write_text("command,gap\npark,6.2\n")
        for name in ("out.csv", "out.png", "traj.csv"):
            (scene / name).write_text("previous\n")
        (scene / "fixed").mkdir()  # a directory nobody may not write in, holding a file nobody may write
        (scene / "fixed" / "out.csv").write_text("previous\n")
        for path in [scene, *scene.rglob("*")]:
            os.chown(path, nobody.pw_uid, nobody.pw_gid)
        os.chown(scene / "fixed", 0, 0)
        (scene / "secret.yaml").chmod(0o000)
        (scene / "jobs.csv").chmod(0o000)
        locked.chmod(0o600)  # readable, not searchable: the names are listed, the files cannot be looked at
        for name in ("out.csv", "out.png", "traj.csv"):
            (scene / name).chmod(0o222)

        def run(*args):
            proc = subprocess.run([*prefix, *args], cwd=scene, capture_output=True, text=True, timeout=120)
            return proc.returncode, proc.stderr

        for args in (["xmin", "--vehicle", "secret.yaml"], ["vehicles", "show", "secret.yaml"],
                     ["vehicles", "import", "secret.yaml"], ["batch", "jobs.csv"],
                     ["xmin", "--vehicles-dir", "locked", "--vehicle", "inside"], ["xmin", "--vehicle", "locked/inside.yaml"]):
            code, err = run(*args)
            assert code == 2 and "cannot read" in err and "Permission denied" in err, (args, code, err)
            assert "write" not in err and len(err.strip().splitlines()) == 1, (args, err)
        code, err = run("park", "--gap", "6.2", "--csv", "out.csv", "--png", "out.png", "--trajectory", "traj.csv")
        assert code == 0, err
        for name in ("out.csv", "out.png", "traj.csv"):
            assert (scene / name).stat().st_mode & 0o777 == 0o222
            assert (scene / name).read_bytes() != b"previous\n"  # root reads it back
        code, err = run("path", "-o", "fixed/out.csv")
        assert code == 2 and "its directory 'fixed' may not be written" in err, err
        assert (scene / "fixed" / "out.csv").read_text() == "previous\n"
    finally:
        locked.chmod(0o755)
        shutil.rmtree(scene)


# --------------------------------------------------------------------------- options that belong together


def _commands_with(*names):
    from hostile import cli_commands

    return [" ".join(path) for path, command in cli_commands() if {p.name for p in command.params} >= set(names)]


_NEEDS = {"park": ["--gap", "6.2"], "turn": ["--road-width", "8"], "lanechange": ["--speed", "5"],
          "overtake": ["--obstacle-length", "4.5"], "shift": ["--offset", "1.5", "--space-ahead", "4"],
          "connect": ["--from", "0,0,0", "--to", "8,2,0"]}


def test_playback_without_gif_is_bad_input_naming_both(ffplan, tmp_path):
    commands = _commands_with("gif", "playback")
    assert {"park", "moveoff", "turn", "lanechange", "overtake", "shift", "connect"} <= set(commands)
    for name in commands:
        for given in (["--playback", "2"], ["--playback=0.5"]):
            run = ffplan(name, *_NEEDS.get(name, []), *given)
            assert_input_error(run, "'--playback'", "only with --gif")
    assert os.listdir(tmp_path) == []  # refused before anything was planned or written


@pytest.mark.parametrize("order", ["gif first", "playback first"])
def test_playback_with_gif_is_taken_in_either_order(ffplan, tmp_path, order):
    gif = ["--gif", str(tmp_path / "a.gif")]
    playback = ["--playback", "50"]
    run = ffplan("turn", "--road-width", "8", *(gif + playback if order == "gif first" else playback + gif))
    assert run.code == 0, run.err
    assert (tmp_path / "a.gif").read_bytes()[:6] == b"GIF89a"


def test_a_vehicle_file_given_with_a_trailing_slash_is_refused_as_outputs_are(ffplan, tmp_path):
    profile = _car_profile(tmp_path / "mine.yaml", "mine")
    for args in (["xmin", "--vehicle", f"{profile}/"], ["park", "--gap", "6.2", "--parked-vehicle", f"{profile}/"],
                 ["vehicles", "show", f"{profile}/"], ["xmin", "--vehicle", f"{tmp_path}/nothing.yaml/"]):
        assert_input_error(ffplan(*args), "ends with '/', which names a directory; give a file name")
    assert_input_error(ffplan("park", "--gap", "6.2", "--csv", f"{profile}/"), "ends with '/'")  # as outputs are
    assert ffplan("xmin", "--vehicle", str(profile)).code == 0
    assert_input_error(ffplan("xmin", "--vehicle", f"{tmp_path}/"), "is a directory")

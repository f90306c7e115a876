"""Writing outputs (issue 10, classes 6 and 7, single commands): atomic, never destroying a file, link or device.

Device nodes are made by the tests themselves (``os.mknod`` in a temporary
directory, with the numbers of null (1, 3) and full (1, 7)); the real /dev
entries are never touched.
"""

from __future__ import annotations

import errno
import os
import signal
import stat
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from conftest import assert_input_error
from hostile import judge

_SETTINGS = settings(max_examples=30, suppress_health_check=[HealthCheck.function_scoped_fixture])


def _snapshot(directory):
    """Every entry of ``directory``: name → (type, size, bytes of regular files, link target)."""
    out = {}
    for name in sorted(os.listdir(directory)):
        path = os.path.join(directory, name)
        st_ = os.lstat(path)
        content = None
        if stat.S_ISREG(st_.st_mode):
            with open(path, "rb") as handle:
                content = handle.read()
        out[name] = (stat.S_IFMT(st_.st_mode), st_.st_mode & 0o777, content,
                     os.readlink(path) if stat.S_ISLNK(st_.st_mode) else None)
    return out


def _mknod(path, minor):
    try:
        os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, minor))
    except PermissionError:
        pytest.skip("making a device node needs root")


names = st.one_of(
    st.sampled_from(["out.csv", "a" * 255 + ".csv", "a" * 256, "b" * 300 + ".csv", "d/" * 3000 + "x.csv",
                     "nodir/x.csv", ".", "..", "sub", "sub/", "link.csv", "dangling.csv", "ro.csv", "fifo", "null",
                     "full", "-", "x\x1b[2J.csv", "x\ny.csv", " .csv", "ü.csv", "sub/../out.csv"]),
    st.text(alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"), min_size=1,
            max_size=40),
)


@pytest.fixture
def scene(tmp_path):
    """A directory with a regular file, a read-only file, a symlink, a dangling link, a subdirectory and devices."""
    (tmp_path / "keep.csv").write_text("previous\n")
    (tmp_path / "ro.csv").write_text("read-only\n")
    os.chmod(tmp_path / "ro.csv", 0o444)
    os.symlink("keep.csv", tmp_path / "link.csv")
    os.symlink("nowhere/x.csv", tmp_path / "dangling.csv")
    (tmp_path / "sub").mkdir()
    _mknod(tmp_path / "null", 3)
    _mknod(tmp_path / "full", 7)
    return tmp_path


@pytest.mark.slow
@_SETTINGS
@given(name=names, option=st.sampled_from(["-o", "-o", "--csv", "--trajectory", "--png"]))
@example(name="null", option="-o")
@example(name="full", option="-o")
@example(name="link.csv", option="--csv")
@example(name="ro.csv", option="-o")
@example(name="b" * 300 + ".csv", option="--trajectory")
def test_a_hostile_output_path_is_written_or_refused_in_one_line_and_nothing_else_changes(ffplan, scene, name,
                                                                                          option):
    before = _snapshot(scene)
    if option == "-o":
        args = ["path", "-o", name]
    elif option == "--png":
        args = ["lanechange", "--speed", "10", "--png", name if name.endswith(".png") else name + ".png"]
    else:
        args = ["lanechange", "--speed", "10", "--json", option, name]
    run = ffplan(*args)
    after = _snapshot(scene)
    extra = None
    if run.code == 2:
        if before != after:
            extra = "a failed command changed a file"
    elif run.code == 0:
        for entry, (kind, _mode, _content, link) in before.items():
            if entry not in after:
                extra = f"{entry} was removed"
            elif after[entry][0] != kind or after[entry][3] != link:
                extra = f"{entry} was replaced by another kind of file"
        if name == "ro.csv" and after["ro.csv"] != before["ro.csv"]:
            extra = "a read-only file was replaced"
    if any(entry.endswith(".tmp") for entry in after):
        extra = "a temporary file was left behind"
    judge(f"outputs: {option}", run, extra)


def test_a_character_device_is_written_directly_and_a_full_one_is_bad_input(ffplan, scene):
    assert ffplan("path", "-o", "null").code == 0
    assert stat.S_ISCHR(os.lstat(scene / "null").st_mode)
    run = ffplan("path", "-o", "full")
    assert_input_error(run, "no space left on 'full'")
    assert stat.S_ISCHR(os.lstat(scene / "full").st_mode)
    assert_input_error(ffplan("lanechange", "--speed", "10", "--png", "full"), "--png")
    assert [p for p in os.listdir(scene) if p.endswith(".tmp")] == []


def test_a_fifo_is_written_directly(ffplan, tmp_path):
    import threading

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(open(fifo, "rb").read()))
    reader.start()
    run = ffplan("path", "-o", str(fifo))
    reader.join(30)
    assert run.code == 0, run.err
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert received and received[0].startswith(b"x,y,heading_deg")


def test_a_symlink_is_written_through_and_kept(ffplan, scene):
    assert ffplan("path", "-o", "link.csv").code == 0
    assert os.path.islink(scene / "link.csv") and os.readlink(scene / "link.csv") == "keep.csv"
    assert (scene / "keep.csv").read_text().startswith("x,y,heading_deg")


def test_a_read_only_file_is_refused_and_kept(ffplan, scene):
    assert_input_error(ffplan("path", "-o", "ro.csv"), "'ro.csv'", "read-only")
    assert (scene / "ro.csv").read_text() == "read-only\n"


@pytest.mark.parametrize("first,second", [("--csv", "--trajectory"), ("--trajectory", "--csv")])
def test_the_same_file_for_two_outputs_is_refused_under_any_spelling(ffplan, scene, first, second):
    before = _snapshot(scene)
    for a, b in (("x.csv", "x.csv"), ("x.csv", "./sub/../x.csv"), ("keep.csv", "link.csv"), ("-", "-")):
        assert_input_error(ffplan("lanechange", "--speed", "10", first, a, second, b), "each output needs a file")
    assert_input_error(ffplan("lanechange", "--speed", "10", "--csv", "x.png", "--png", "x.png"), "--png")
    assert _snapshot(scene) == before


def test_a_full_disk_keeps_the_previous_file_and_leaves_no_temporary(ffplan, scene, monkeypatch):
    """ENOSPC at the flush to disk (as a full file system or a quota gives it): exit 2 naming the path."""
    def full(_fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "fsync", full)
    assert_input_error(ffplan("path", "-o", "keep.csv"), "no space left on 'keep.csv'", "untouched")
    assert (scene / "keep.csv").read_text() == "previous\n"
    assert [p for p in os.listdir(scene) if p.endswith(".tmp")] == []


def test_names_longer_than_the_system_allows_are_bad_input(ffplan, tmp_path, monkeypatch):
    long = "n" * 300
    for args in (["xmin", "--vehicle", long + ".yaml"], ["xmin", "--vehicles-dir", long],
                 ["park", "--gap", "6.2", "--parked-vehicle", long], ["path", "-o", long],
                 ["lanechange", "--speed", "10", "--csv", long], ["lanechange", "--speed", "10", "--png", long + ".png"],
                 ["lanechange", "--speed", "10", "--trajectory", long]):
        run = ffplan(*args)
        assert_input_error(run, "file name too long")
        assert len(run.err) < 400
    monkeypatch.setenv("FFPLAN_VEHICLES", long)
    assert_input_error(ffplan("xmin", "--vehicle", "bus"), "FFPLAN_VEHICLES", "file name too long")


def test_a_closed_stdout_is_bad_input(ffplan_sub, tmp_path):
    from conftest import _ffplan_command

    proc = subprocess.run([*_ffplan_command(), "table"], stdout=subprocess.DEVNULL, capture_output=False,
                          stderr=subprocess.PIPE, cwd=tmp_path, text=True, timeout=120,
                          preexec_fn=lambda: os.close(1))
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip().splitlines() == [
        "ffplan: error: standard output is closed; give it a file or a pipe (or write the answer with --csv FILE)"]


@pytest.mark.parametrize("signame", ["SIGTERM", "SIGHUP"])
def test_sigterm_while_writing_leaves_the_previous_file_and_no_temporary(tmp_path, signame):
    """The signal arrives between the last write and the rename (at the fsync): a clean exit 128 + signal."""
    signum = getattr(signal, signame)
    (tmp_path / "x.csv").write_text("previous\n")
    code = ("import os, signal, sys\n"
            "real = os.fsync\n"
            f"os.fsync = lambda fd: (os.kill(os.getpid(), signal.{signame}), real(fd))\n"
            "sys.argv = ['ffplan', 'path', '-o', 'x.csv']\n"
            "from ffplan.cli import main\n"
            "main()\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 128 + signum, proc.stderr
    assert proc.stderr.strip() == f"ffplan: terminated by signal {int(signum)}"
    assert sorted(os.listdir(tmp_path)) == ["x.csv"]
    assert (tmp_path / "x.csv").read_text() == "previous\n"


@pytest.mark.skipif(not hasattr(os, "O_TMPFILE"), reason="needs Linux O_TMPFILE")
def test_a_write_killed_by_sigkill_leaves_no_file_behind(tmp_path):
    # the file being written has no name until it is complete, so even SIGKILL (which no handler sees)
    # leaves neither a partial output nor a temporary file
    target = tmp_path / "answer.csv"
    target.write_text("previous\n")
    code = (
        "import sys, time\n"
        "from ffplan.output import atomic_writer\n"
        f"with atomic_writer({str(target)!r}) as f:\n"
        "    f.write('x' * 100000); f.flush()\n"
        "    print('ready', flush=True); time.sleep(60)\n"
    )
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "ready"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=60)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["answer.csv"]
    assert target.read_text() == "previous\n"


def test_without_anonymous_files_the_named_temporary_is_used_and_removed(tmp_path, monkeypatch):
    from ffplan import output

    monkeypatch.setattr(output, "_anonymous_file", lambda directory: None)
    target = tmp_path / "a.csv"
    with output.atomic_writer(target) as f:
        f.write("new\n")
        assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")], "a named temporary while writing"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.csv"] and target.read_text() == "new\n"

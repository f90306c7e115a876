"""A single command ended by a real signal: SIGINT (Ctrl-C) is ``ffplan: interrupted`` and exit 130, SIGTERM
and SIGHUP one line and exit 128 + the signal (docs/conventions.md#exit-codes); a signal the parent ignores
stays ignored (``nohup``).

No sleeps: each test waits until the command is answering — its first bytes have reached the test's end of
the pipe — and signals it while it is blocked writing the rest (the pipe is full, the test not reading).
"""

from __future__ import annotations

import os
import select
import signal
import subprocess

import pytest

from conftest import _ffplan_command

# ~4 MB of CSV on stdout: far more than a pipe holds, so that the command blocks writing until read
_LONG_ANSWER = ["path", "--curve", "quintic", "--length", "6.5", "--step", "0.0001"]


def _answering(tmp_path, dispositions: dict[int, object]) -> subprocess.Popen:
    """The command, started with the given signal dispositions, once its answer has begun to arrive."""

    def prepare() -> None:
        for sig, disposition in dispositions.items():
            signal.signal(sig, disposition)

    proc = subprocess.Popen([*_ffplan_command(), *_LONG_ANSWER], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, preexec_fn=prepare)
    ready, _, _ = select.select([proc.stdout], [], [], 120)
    if not ready:
        proc.kill()
        pytest.fail("the command wrote nothing within 120 s")
    first = os.read(proc.stdout.fileno(), 64)
    assert first.startswith(b"x,y,heading_deg"), first
    return proc


@pytest.mark.hostile
@pytest.mark.parametrize("signame, code, line", [
    ("SIGINT", 130, "ffplan: interrupted"),
    ("SIGTERM", 143, "ffplan: terminated by signal 15"),
    ("SIGHUP", 129, "ffplan: terminated by signal 1"),
])
def test_a_signal_during_a_single_command_is_one_line_and_128_plus_the_signal(tmp_path, signame, code, line):
    sig = getattr(signal, signame)
    proc = _answering(tmp_path, {sig: signal.SIG_DFL})
    try:
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)  # reads the rest, so that nothing waits on the pipe
    finally:
        proc.kill()
    assert proc.returncode == code, err
    assert err.decode().splitlines() == [line]  # no traceback, no blank line before it
    assert os.listdir(tmp_path) == []  # nothing left behind


@pytest.mark.hostile
def test_a_hangup_the_parent_ignores_stays_ignored(tmp_path):
    """``nohup ffplan ...``: SIGHUP is ignored when ffplan starts, and the command answers in full."""
    proc = _answering(tmp_path, {signal.SIGHUP: signal.SIG_IGN})
    try:
        proc.send_signal(signal.SIGHUP)
        out, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    assert err == b""
    assert out.endswith(b"\n") and out.count(b"\n") == 65_001  # the header was read before: every sample row


@pytest.mark.hostile
def test_python_m_ffplan_handles_them_too(tmp_path):
    """``python -m ffplan`` is the same program as the console script."""
    import sys

    proc = subprocess.Popen([sys.executable, "-m", "ffplan", *_LONG_ANSWER], cwd=tmp_path, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        assert select.select([proc.stdout], [], [], 120)[0]
        os.read(proc.stdout.fileno(), 64)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert err.decode().splitlines() == ["ffplan: interrupted"]


_DURING_IMPORTS = """
import importlib.abc, os, signal, sys

class SignalWhileImporting(importlib.abc.MetaPathFinder):
    # the signal arrives while the command line's modules are being imported, before any command runs
    def find_spec(self, name, path, target=None):
        if name == "ffplan.cli":
            os.kill(os.getpid(), signal.{signame})
        return None

sys.meta_path.insert(0, SignalWhileImporting())
sys.argv = ["ffplan", *{args!r}]
from ffplan.__main__ import main
main()
"""


@pytest.mark.hostile
@pytest.mark.parametrize("signame, args, code, line", [
    ("SIGINT", ["xmin"], 130, "ffplan: interrupted"),
    ("SIGTERM", ["xmin"], 143, "ffplan: terminated by signal 15"),
    ("SIGTERM", ["batch", "jobs.csv"], 130, "ffplan: interrupted"),  # batch: every signal is an interruption
])
def test_a_signal_during_start_up_is_answered_as_one_during_the_command(tmp_path, signame, args, code, line):
    import sys

    proc = subprocess.run([sys.executable, "-c", _DURING_IMPORTS.format(signame=signame, args=args)], cwd=tmp_path,
                          capture_output=True, text=True, timeout=120,
                          preexec_fn=lambda: signal.signal(getattr(signal, signame), signal.SIG_DFL))
    assert proc.returncode == code, proc.stderr
    assert proc.stderr.splitlines() == [line]

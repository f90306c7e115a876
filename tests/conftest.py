"""Shared fixtures (running the CLI in-process and as a subprocess from another directory) and the markers.

Markers (registered here, so that they hold wherever the tests are run from, the source tree or a copy):

* ``golden``: the recorded answers of fixed commands (``tests/golden``);
* ``oracle``: answers checked against an independent implementation (``tests/oracle_parking.py``);
* ``hostile``: generated bad input;
* ``slow``: long property and stress tests. ``pytest tests`` leaves them out (and says how many);
  ``pytest tests -m slow`` runs them, as CI does, and so does ``pytest tests --slow`` with the rest.
  Any ``-m`` expression decides for itself.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "default",
    deadline=None,
    derandomize=True,
    max_examples=60,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))

MARKERS = {
    "golden": "recorded answers of fixed commands, compared within a tolerance (tests/golden)",
    "oracle": "answers checked against an independent implementation",
    "hostile": "generated bad input",
    "slow": "long property and stress tests: left out of a plain `pytest tests`; run with -m slow or --slow",
}


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--slow", action="store_true", help="also run the tests marked slow")


def pytest_configure(config: pytest.Config) -> None:
    for name, text in MARKERS.items():
        config.addinivalue_line("markers", f"{name}: {text}")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--slow") or config.option.markexpr:
        return
    slow = [item for item in items if item.get_closest_marker("slow") is not None]
    if slow:
        config.hook.pytest_deselected(items=slow)
        items[:] = [item for item in items if item.get_closest_marker("slow") is None]


def pytest_report_header(config: pytest.Config) -> str | None:
    if config.getoption("--slow") or config.option.markexpr:
        return None
    return "tests marked slow are left out: run them with -m slow (CI does)"


@dataclass
class Run:
    code: int
    out: str
    err: str

    @property
    def err_lines(self) -> list[str]:
        return [line for line in self.err.splitlines() if line.strip()]


def _ffplan_command() -> list[str]:
    """The installed console script if there is one (it must be, after `pip install .`)."""
    script = Path(sys.executable).with_name("ffplan")
    if script.exists():
        return [str(script)]
    found = shutil.which("ffplan")
    return [found] if found else [sys.executable, "-m", "ffplan"]


@pytest.fixture
def ffplan_sub(tmp_path):
    """Run ffplan as a subprocess with the working directory in a fresh temporary directory."""

    def run(*args: str, env: dict[str, str] | None = None, cwd: Path | None = None, stdin: str | None = None) -> Run:
        full_env = {**os.environ, "COLUMNS": "200", **(env or {})}
        proc = subprocess.run(
            [*_ffplan_command(), *args],
            cwd=cwd or tmp_path,
            env=full_env,
            capture_output=True,
            text=True,
            input=stdin,
            timeout=120,
        )
        return Run(proc.returncode, proc.stdout, proc.stderr)

    return run


@pytest.fixture
def ffplan(capsys, monkeypatch, tmp_path):
    """Run ffplan in-process (fast), with the working directory in a temporary directory."""
    from ffplan.cli import main

    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("COLUMNS", "200")

    def run(*args: str) -> Run:
        capsys.readouterr()
        try:
            main(list(args))
            code = 0
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        captured = capsys.readouterr()
        return Run(code, captured.out, captured.err)

    return run


def assert_input_error(run: Run, *needles: str) -> None:
    """Exit 2, exactly one line on stderr naming what was wrong, nothing on stdout, no traceback."""
    assert run.code == 2, (run.code, run.out, run.err)
    assert "Traceback" not in run.err
    assert len(run.err_lines) == 1, run.err
    assert run.err_lines[0].startswith("ffplan: error: "), run.err
    for needle in needles:
        assert needle in run.err, (needle, run.err)
    assert run.out == ""


def dense_steering_bounds(curve, length: float, offset: float, wheelbase: float) -> tuple[float, float]:
    """|φ| and |dφ/ds| on 40001 points, dφ/ds by finite differences of φ over the arc length (not y''')."""
    import numpy as np

    from ffplan.curves import ParallelTransfer

    t = ParallelTransfer(curve, length, offset)
    x = np.linspace(0.0, length, 40001)
    phi = np.arctan(wheelbase * t.d2y(x) / (1.0 + t.dy(x) ** 2) ** 1.5)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(t.y(x))))])
    return np.abs(phi).max(), np.abs(np.diff(phi) / np.diff(s)).max()

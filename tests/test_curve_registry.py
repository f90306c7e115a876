"""The curve registry: one registration makes a curve known everywhere; the numeric X_min route."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from ffplan.curves import COSINE, CUBIC, CURVES, QUINTIC, curve_names, get_curve

# A curve from outside the package: the septic smoothstep, y, y', y'', y''' zero at both ends.
DUMMY = '''
import numpy as np
from ffplan.curves import Curve, register

class Septic(Curve):
    name = "septic"
    aliases = ("smooth7",)
    continuous_steering = True

    def g(self, u, ratio=None):
        u = np.asarray(u, dtype=float)
        return u**4 * (35 - 84 * u + 70 * u**2 - 20 * u**3)

    def g1(self, u, ratio=None):
        u = np.asarray(u, dtype=float)
        return 140 * u**3 * (1 - u) ** 3

    def g2(self, u, ratio=None):
        u = np.asarray(u, dtype=float)
        return 420 * u**2 * (1 - u) ** 2 * (1 - 2 * u)

    def g3(self, u, ratio=None):
        u = np.asarray(u, dtype=float)
        return 840 * u * (1 - u) * (1 - 5 * u + 5 * u**2)

register(Septic())
'''


def _run_with_dummy(body: str) -> str:
    script = DUMMY + textwrap.dedent(body)
    env = {**os.environ, "COLUMNS": "400"}  # the help's list of choices on one line
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_a_registered_curve_appears_in_every_listing():
    out = _run_with_dummy('''
        import json
        from typer.testing import CliRunner
        from ffplan.cli import app
        from ffplan.batch.registry import parse_cell
        from ffplan.batch import commands
        from ffplan.curves import curve_colour
        runner = CliRunner()
        report = {}
        report["help"] = runner.invoke(app, ["park", "--help"], terminal_width=400).output
        from ffplan.cli.parking import ParkCurve
        from ffplan.cli.options import CurveName
        report["choices"] = [m.value for m in ParkCurve] + [m.value for m in CurveName]
        every = runner.invoke(app, ["xmin", "--curve", "all", "--json"])
        report["all"] = [r["curve"] for r in json.loads(every.output)]
        park = runner.invoke(app, ["park", "--gap", "9", "--curve", "smooth7", "--json"])
        report["park_code"] = park.exit_code
        report["park_curve"] = json.loads(park.output)["curve"]
        option = next(o for o in commands.XMIN.options if o.name == "curve")
        report["batch_code"] = int(parse_cell(option, "Septic"))
        report["colour"] = curve_colour("septic")
        bad = runner.invoke(app, ["xmin", "--curve", "nothing"])
        report["bad"] = bad.output
        print(json.dumps(report))
    ''')
    report = json.loads(out)
    assert "septic" in report["help"] and "smooth7" in report["help"]
    assert {"septic", "smooth7", "auto"} <= set(report["choices"])
    assert report["all"] == ["quintic", "cubic", "cosine", *[n for n in curve_names(in_all=True)
                                                            if n not in ("quintic", "cubic", "cosine")], "septic"]
    assert report["park_code"] == 0 and report["park_curve"] == "septic"
    assert report["batch_code"] == len(CURVES)  # the next code after the built-in curves
    assert report["colour"].startswith("tab:")
    assert "septic" in report["bad"]


def test_table_stays_the_papers_three():
    assert curve_names(paper=True) == ["quintic", "cubic", "cosine"]
    assert get_curve("triangular") is COSINE


@pytest.mark.parametrize("curve", [QUINTIC, CUBIC, COSINE])
def test_numeric_route_agrees_with_the_closed_forms(curve):
    """The numeric X_min (peak of eq. 19 along the path, then the ratio at the limit) against eq. 20, 22, 23."""
    t = np.geomspace(0.02, 20.0, 25)
    k2_exact, k1_exact = curve.k2_at_limit(t)
    k2_num, k1_num = curve.numeric_k2_at_limit(t)
    np.testing.assert_allclose(k2_num, k2_exact, rtol=1e-12)
    np.testing.assert_allclose(k1_num, k1_exact, atol=1e-9)
    # the steering at the numeric X_min equals the limit to 1e-9 rad (L = 1, so tan φmax = t/Y with Y = 1)
    steer = np.arctan(curve.peak_curvature_scaled(1.0 / k2_num))
    np.testing.assert_allclose(steer, np.arctan(t), atol=1e-9)

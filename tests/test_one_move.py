"""The one-move limit against a brute-force two-arc park (the tests' oracle, written independently)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from ffplan.cli import app
from ffplan.manoeuvres.one_move import one_move_gap, one_move_sides
from ffplan.manoeuvres.parking import one_move_limit
from ffplan.profiles import resolve_vehicle
from oracle_parking import two_arc_gap

pytestmark = pytest.mark.oracle


def _brute(W, TF, L, TB, phi, Wp, c, turns):
    """Brute-force gaps of the two-arc park at each turn whose lane pose is beside the parked cars."""
    R = L / math.tan(phi)
    out = []
    for turn in turns:
        if 2 * R * (1 - math.cos(turn)) < Wp + c:  # the start must lie beside car 1, clear of its band
            continue
        d, e = two_arc_gap((W, TF, L, TB), R, turn, c, Wp)
        out.append(d + e)
    return out


def _old(W, TF, L, TB, phi, Wp, c):
    R = L / math.tan(phi)
    r_p = math.hypot(R + W / 2, L + TF)
    return TB + c + math.sqrt(max((r_p + c) ** 2 - (R + W / 2 - Wp) ** 2, 0.0))


CORNER_CASES = {
    # (W, TF, L, TB, max_steer, Wp, c)
    "robot beside trucks (parked car wider than R + W/2)": (1.5, 0.2, 1.1, 0.2, math.radians(40), 2.5, 0.05),
    "wide vehicle with a tight turn (R < W/2)": (2.0, 0.3, 0.5, 0.6, math.radians(45), 1.2, 0.05),
    "both at once": (2.0, 0.3, 0.5, 0.6, math.radians(45), 1.6, 0.0),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", list(CORNER_CASES), ids=list(CORNER_CASES))
def test_corner_cases_are_the_brute_force_minimum(case):
    W, TF, L, TB, phi, Wp, c = CORNER_CASES[case]
    limit = float(one_move_gap(L, TF, TB, W, phi, Wp, c))
    gaps = _brute(W, TF, L, TB, phi, Wp, c, np.linspace(0.6, 3.0, 25))
    assert gaps, "no turn puts the start beside car 1"
    assert min(gaps) >= limit - 1e-9  # no two-arc park does better
    assert min(gaps) == pytest.approx(limit, abs=1e-9)  # and one attains it
    assert abs(_old(W, TF, L, TB, phi, Wp, c) - limit) > 0.01  # the unclamped formula was wrong here


def test_the_rear_corner_swing_is_on_the_car2_side():
    W, TF, L, TB, phi, Wp, c = CORNER_CASES["wide vehicle with a tight turn (R < W/2)"]
    d, e = one_move_sides(L, TF, TB, W, phi, Wp, c)
    R = L / math.tan(phi)
    h = R + W / 2 - Wp
    rho = math.hypot(TB, W / 2 - R)
    assert float(e) == pytest.approx(math.sqrt((rho + c) ** 2 - h**2))
    assert float(e) > TB + c + 0.1


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(12))
def test_random_vehicles_no_two_arc_park_beats_the_limit(seed):
    rng = np.random.default_rng(seed)
    W, TF, L, TB = rng.uniform(0.8, 2.5), rng.uniform(0.05, 1.5), rng.uniform(0.4, 4.0), rng.uniform(0.05, 2.0)
    phi = math.radians(rng.uniform(20, 60))
    Wp, c = rng.uniform(0.5, 3.0), float(rng.choice([0.0, 0.05]))
    limit = float(one_move_gap(L, TF, TB, W, phi, Wp, c))
    gaps = _brute(W, TF, L, TB, phi, Wp, c, np.linspace(0.5, 3.0, 6))
    for gap in gaps:
        assert gap >= limit - 1e-9


@pytest.mark.parametrize("profile", ["car", "truck", "robot"])
def test_built_in_vehicles_attain_the_limit(profile):
    v = resolve_vehicle(profile)
    for c in (0.0, 0.05):
        limit = float(one_move_limit(v, clearance=c))
        gaps = _brute(v.width, v.front_overhang, v.wheelbase, v.rear_overhang, v.max_steer, v.width, c, [1.6, 2.2])
        assert min(gaps) == pytest.approx(limit, abs=1e-9)


def test_cli_prints_the_corrected_limit_for_the_robot_beside_trucks():
    import json

    result = CliRunner().invoke(app, ["park", "--vehicle", "robot", "--parked-vehicle", "truck", "--offset", "2.6",
                                      "--gap", "20", "--json"])
    assert result.exit_code == 0
    assert round(json.loads(result.stdout)["one_move_limit"], 3) == 2.737

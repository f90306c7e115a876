"""The faster fitted curve in motion gives the same answers: the short cuts are exact, not approximations.

Issue 9: a lane change with ``--curve fitted`` is fitted to its own limits. The
fit now runs its own Nelder-Mead (scipy's steps, without importing
scipy.optimize), evaluates g' and g'' together, skips the quintic's exact X
where the fit is clearly shorter, and stops X_min's regula falsi at an exact
root. Each is checked here against the long way round.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ffplan.curves.fitted import FITTED, Fitted
from ffplan.manoeuvres import fitting
from ffplan.manoeuvres.lanechange import fit_in_motion, transfer_length_in_motion
from ffplan.profiles import resolve_vehicle

RATE = math.radians(30.0)


def _rosenbrock(x: np.ndarray) -> float:
    return float(sum(100.0 * (x[1:] - x[:-1] ** 2) ** 2 + (1.0 - x[:-1]) ** 2))


@pytest.mark.parametrize(("n", "maxfev", "xatol", "fatol"), [(4, 180, 1e-6, 1e-9), (5, 150, 1e-7, 1e-10),
                                                             (2, 400, 1e-8, 1e-12), (3, 7, 1e-6, 1e-9)])
def test_the_nelder_mead_takes_scipys_steps_to_the_bit(n, maxfev, xatol, fatol):
    from scipy.optimize import minimize

    start = np.vstack([np.zeros(n), np.diag(np.linspace(0.6, 0.1, n))])
    ours = fitting._nelder_mead(_rosenbrock, start, maxfev, xatol=xatol, fatol=fatol)
    theirs = minimize(_rosenbrock, np.zeros(n), method="Nelder-Mead",
                      options={"maxfev": maxfev, "initial_simplex": start, "xatol": xatol, "fatol": fatol})
    assert ours[1] == float(theirs.fun)
    assert np.array_equal(ours[0], theirs.x)


@settings(max_examples=60)
@given(st.floats(-11.0, 3.0), st.floats(1e-12, 14.0))
def test_the_candidate_ratios_are_np_geomspace_to_the_bit(log_lo, log_span):
    lo = 10.0**log_lo
    hi = lo * 10.0**log_span
    if not hi > lo:
        return
    assert np.array_equal(fitting._geomspace(lo, hi), np.geomspace(lo, hi, fitting._CANDIDATES))


@settings(max_examples=40)
@given(st.lists(st.floats(-0.5, 0.5), min_size=0, max_size=4), st.floats(0.05, 3.0))
def test_the_curvature_from_one_evaluation_is_g1_and_g2_apart_to_the_bit(c, ratio):
    curve = Fitted(c)
    u = np.linspace(0.0, 1.0, 97)
    r2 = ratio * ratio
    apart = r2 * np.abs(curve.g2(u)) / (1.0 + r2 * curve.g1(u) ** 2) ** 1.5
    assert np.array_equal(curve.scaled_curvature(u, ratio), apart)


@pytest.mark.slow
@pytest.mark.parametrize(("profile", "speed", "lane", "lat"), [("car", 10.0, 3.5, 2.0), ("car", 5.0, 3.0, None),
                                                               ("robot", 2.0, 2.0, 1.0), ("truck", 15.0, 3.5, 2.0)])
def test_skipping_the_quintics_exact_length_picks_what_comparing_it_picks(profile, speed, lane, lat):
    v = resolve_vehicle(profile)
    limits = dict(offset=lane, speed=speed, max_lat_accel=lat, max_steer_deg=15.0, steer_rate=RATE)
    quintic_shape = transfer_length_in_motion(FITTED, v, **limits)
    compared = fit_in_motion(FITTED, quintic_shape, v, **limits)
    lazy = fit_in_motion(FITTED, None, v, **limits)
    assert lazy[0] == compared[0] and lazy[1] == compared[1]
    assert lazy[1].length <= quintic_shape.length


def test_the_grid_length_is_within_its_margin_of_the_exact_length():
    """The skip relies on the search grid's X agreeing with the exact X far inside _SURE_MARGIN."""
    from ffplan.manoeuvres.lanechange import _SURE_MARGIN

    v = resolve_vehicle("car")
    for speed, lat in ((10.0, 2.0), (25.0, 3.0), (1.0, 2.0)):
        limit = min(math.radians(15.0), math.atan(v.wheelbase * lat / speed**2))
        sigma = RATE / speed
        member = fitting.fit_transfer(wheelbase=v.wheelbase, offset=3.5, max_steer=limit, sigma=sigma)
        for curve in (member, FITTED):
            grid = fitting.grid_length(curve, wheelbase=v.wheelbase, offset=3.5, max_steer=limit, sigma=sigma)
            exact = transfer_length_in_motion(curve, v, offset=3.5, speed=speed, max_lat_accel=lat,
                                              max_steer_deg=15.0, steer_rate=RATE).length
            assert abs(exact / grid - 1.0) < 0.05 * _SURE_MARGIN


def test_x_min_at_an_exact_root_is_that_root():
    """The regula falsi stops where the peak steering equals the limit exactly; X_min still meets the limit."""
    v = resolve_vehicle("car")
    member = fitting.fit_transfer(wheelbase=v.wheelbase, offset=3.5, max_steer=math.atan(v.wheelbase * 0.02),
                                  sigma=RATE / 10.0)
    t = np.array([3.5 * math.tan(math.radians(15.0)) / v.wheelbase, 3.5 * 0.02])
    k2, _ = member.k2_at_limit(t)
    peak = member.peak_curvature_scaled(1.0 / k2)
    assert np.allclose(peak, t, rtol=1e-13, atol=0.0)

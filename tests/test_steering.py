"""Steering along a path and X_min (§4.2): closed forms against an independent numeric threshold."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.optimize import brentq, minimize_scalar

from ffplan.curves import QUINTIC, ParallelTransfer, paper_curves, quintic_k2_of_k1

CURVES = {c.name: c for c in paper_curves()}  # every registered curve: tests/test_curve_family.py
from ffplan.profiles import resolve_vehicle
from ffplan.steering import curvature, heading, peak_steer, sample_path, steer_angle, x_min, x_min_array

wheelbases = st.floats(0.3, 10.0)
offsets = st.floats(0.2, 8.0)
limits = st.floats(5.0, 75.0)


def numeric_peak_steer(transfer: ParallelTransfer, wheelbase: float) -> float:
    """Independent oracle: dense grid, then a bounded 1-D maximisation around the best sample."""
    x = np.linspace(0, transfer.length, 4001)
    phi = np.abs(np.arctan(wheelbase * curvature(transfer, x)))
    i = int(np.argmax(phi))
    lo, hi = x[max(i - 1, 0)], x[min(i + 1, len(x) - 1)]
    res = minimize_scalar(
        lambda s: -abs(math.atan(wheelbase * float(curvature(transfer, s)))),
        bounds=(lo, hi),
        method="bounded",
        options={"xatol": 1e-12},
    )
    return max(phi[i], -res.fun)


def numeric_x_min(curve, wheelbase, offset, limit_deg) -> float:
    """Independent oracle: the X where the numerically found peak steering crosses the limit."""
    limit = math.radians(limit_deg)

    def excess(length):
        return numeric_peak_steer(ParallelTransfer(curve, length, offset), wheelbase) - limit

    lo, hi = 1e-3 * offset, 1.0
    while excess(hi) > 0:
        hi *= 2
    return brentq(excess, lo, hi, xtol=1e-13, rtol=1e-13)


def test_heading_and_steering_formulas():
    t = ParallelTransfer(QUINTIC, 6.0, 2.4)
    x = np.linspace(0, 6, 7)
    assert np.allclose(heading(t, x), np.arctan(t.dy(x)))  # eq. 2
    assert np.allclose(np.tan(steer_angle(t, x, 2.4)), 2.4 * t.d2y(x) / (1 + t.dy(x) ** 2) ** 1.5)  # eq. 5


@pytest.mark.parametrize("name", list(CURVES))
@given(length=st.floats(1.0, 30.0), offset=offsets, wheelbase=wheelbases)
def test_peak_steer_is_exact_not_sampled(name, length, offset, wheelbase):
    t = ParallelTransfer(CURVES[name], length, offset)
    exact = peak_steer(t, wheelbase)
    assert exact.steer == pytest.approx(numeric_peak_steer(t, wheelbase), abs=1e-9)
    samples = sample_path(t, wheelbase, length / 200)
    assert np.max(np.abs(samples.steer)) <= exact.steer + 1e-12


@pytest.mark.parametrize("name", list(CURVES))
@pytest.mark.parametrize("profile", ["truck", "car", "robot"])
def test_x_min_equals_the_numeric_threshold(name, profile):
    v = resolve_vehicle(profile)
    exact = x_min(name, wheelbase=v.wheelbase, offset=v.offset, max_steer_deg=v.max_steer_deg)
    assert exact.x_min == pytest.approx(numeric_x_min(CURVES[name], v.wheelbase, v.offset, v.max_steer_deg), rel=1e-8)


@pytest.mark.parametrize("name", list(CURVES))
@given(wheelbase=wheelbases, offset=offsets, limit=limits)
def test_steering_at_x_min_equals_the_limit_and_exceeds_it_below(name, wheelbase, offset, limit):
    result = x_min(name, wheelbase=wheelbase, offset=offset, max_steer_deg=limit)
    at_limit = peak_steer(result.transfer, wheelbase)
    assert abs(at_limit.steer - math.radians(limit)) < 1e-9
    shorter = peak_steer(ParallelTransfer(CURVES[name], 0.99 * result.x_min, offset), wheelbase)
    assert shorter.steer > math.radians(limit) + 1e-6
    longer = peak_steer(ParallelTransfer(CURVES[name], 1.01 * result.x_min, offset), wheelbase)
    assert longer.steer < math.radians(limit) - 1e-6


@pytest.mark.parametrize("name", list(CURVES))
@given(wheelbase=wheelbases, offset=offsets, limit=limits, factor=st.floats(1.05, 3.0))
def test_x_min_grows_with_offset_and_wheelbase_and_shrinks_with_the_limit(name, wheelbase, offset, limit, factor):
    base = x_min(name, wheelbase=wheelbase, offset=offset, max_steer_deg=limit).x_min
    assert x_min(name, wheelbase=wheelbase, offset=offset * factor, max_steer_deg=limit).x_min > base
    assert x_min(name, wheelbase=wheelbase * factor, offset=offset, max_steer_deg=limit).x_min > base
    bigger = min(limit * factor, 89.0)
    assume(bigger > limit + 0.1)
    assert x_min(name, wheelbase=wheelbase, offset=offset, max_steer_deg=bigger).x_min < base


@pytest.mark.parametrize("profile", ["truck", "car", "robot"])
def test_table_one_closed_forms(profile):
    """Eq. 22 and 23, written out here from the paper, for the Table I vehicles."""
    v = resolve_vehicle(profile)
    L, Y, tan = v.wheelbase, v.offset, math.tan(math.radians(v.max_steer_deg))
    assert x_min("cubic", wheelbase=L, offset=Y, max_steer_deg=40).x_min == pytest.approx(math.sqrt(6 * L * Y / tan), rel=1e-14)
    assert x_min("cosine", wheelbase=L, offset=Y, max_steer_deg=40).x_min == pytest.approx(math.pi * math.sqrt(L * Y / (2 * tan)), rel=1e-14)
    assert v.r_min == pytest.approx(L / tan)


@pytest.mark.parametrize("profile", ["truck", "car", "robot"])
def test_cosine_always_beats_cubic(profile):
    """§4.2: for given Y, L and φmax the cosine's X_min is always smaller (π/√2 < √6)."""
    v = resolve_vehicle(profile)
    args = dict(wheelbase=v.wheelbase, offset=v.offset, max_steer_deg=v.max_steer_deg)
    assert x_min("cosine", **args).x_min < x_min("cubic", **args).x_min


def test_quintic_peak_sits_where_eq_20_says():
    """Eq. 20 returns k2 for the k1 at which the peak sits (recomputed: k2 = 2.4732 ↔ k1 = 0.17167)."""
    for k2 in (0.5, 1.0, 2.4732, 4.0, 10.0):
        k1 = float(QUINTIC.peak_u(1.0 / k2))
        assert 0 < k1 < 0.2114
        assert float(quintic_k2_of_k1(k1)) == pytest.approx(k2, rel=1e-10)
    assert float(QUINTIC.peak_u(1 / 2.4732)) == pytest.approx(0.17167, abs=5e-5)


def test_quintic_k1_and_k2_reported_at_x_min():
    car = resolve_vehicle("car")
    result = x_min("quintic", wheelbase=car.wheelbase, offset=car.offset, max_steer_deg=car.max_steer_deg)
    assert result.k2 == pytest.approx(result.x_min / car.offset)
    assert result.k1 == pytest.approx(peak_steer(result.transfer, car.wheelbase).k1, abs=1e-12)
    assert float(quintic_k2_of_k1(result.k1)) == pytest.approx(result.k2, rel=1e-9)


@pytest.mark.parametrize("name", list(CURVES))
def test_vectorised_x_min_matches_the_scalar_one(name):
    rng = np.random.default_rng(7)
    L = rng.uniform(0.5, 8, 200)
    Y = rng.uniform(0.3, 6, 200)
    phi = np.radians(rng.uniform(10, 70, 200))
    xm, k1, k2 = x_min_array(name, L, Y, phi)
    for i in range(0, 200, 37):
        one = x_min(name, wheelbase=L[i], offset=Y[i], max_steer_deg=math.degrees(phi[i]))
        assert xm[i] == pytest.approx(one.x_min, rel=1e-13)
        assert k1[i] == pytest.approx(one.k1, abs=1e-13)

"""The fitted curve's steering-profile members: the steering ramped at σ in arc length, a hold, and back (issue 9).

A smoothstep ramp of the steering must be ~1.9× longer than a linear one for
the same peak gradient; these members ramp linearly in arc length at σ, the
physically shortest way under |dφ/ds| ≤ σ. Checked here: the end conditions,
the kinematics they were built from (integrated independently by the oracle),
the exact derivatives against finite differences, both bounds on a dense
independent sample, the gain over the smoothstep family as a regression floor,
and determinism.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import oracle_parking as oracle
from conftest import dense_steering_bounds
from ffplan.curves import ParallelTransfer
from ffplan.curves.fitted import Fitted, steering_profile_path
from ffplan.manoeuvres import fitting
from ffplan.manoeuvres.fitting import DEFAULT_MAX_STEER_GRADIENT_DEG_M, fitted_for
from ffplan.manoeuvres.parking import curve_limits
from ffplan.profiles import resolve_vehicle

pytestmark = pytest.mark.oracle

SIGMA = math.radians(DEFAULT_MAX_STEER_GRADIENT_DEG_M)

profiles = st.tuples(st.floats(10.0, 40.0), st.floats(10.0, 200.0), st.floats(1.0, 6.5), st.floats(1.0, 4.0))


def _member(phi_deg: float, sigma_deg: float, wheelbase: float, offset: float) -> Fitted:
    profile = (math.radians(phi_deg), math.radians(sigma_deg), wheelbase, offset)
    assume(steering_profile_path(*profile) is not None)  # the hold fits the offset
    return Fitted(sigma=math.radians(sigma_deg), profile=profile)


def _built_length(member: Fitted) -> float:
    return member.profile[3] / member.profile_ratio


@settings(max_examples=15)
@given(profiles)
def test_a_profile_member_meets_the_end_conditions_and_is_the_kinematics_it_was_built_from(p):
    member = _member(*p)
    offset = p[3]
    X = _built_length(member)
    t = ParallelTransfer(member, X, offset)
    assert float(t.y(0.0)) == 0.0 and float(t.dy(0.0)) == 0.0 and float(t.d2y(0.0)) == 0.0
    assert float(t.y(X)) == pytest.approx(offset, rel=1e-14)
    assert float(t.dy(X)) == 0.0 and abs(float(t.d2y(X))) == 0.0  # straight wheels at both ends: y'' = 0
    # the oracle integrates θ' = tan φ / L, x' = cos θ, y' = sin θ for the same steering profile itself
    x = np.linspace(0.0, X, 61)
    f, df = oracle.path(member, X, offset, x)
    np.testing.assert_allclose(t.y(x), f, atol=2e-6 * offset)
    assert np.all(np.abs(t.dy(x) - df) <= 2e-5 * (1.0 + np.abs(df)))


@settings(max_examples=10)
@given(profiles)
def test_its_steering_along_the_arc_length_is_the_ramp_hold_and_reversal_at_sigma(p):
    member = _member(*p)
    phi_h, sigma, L, offset = member.profile
    X = _built_length(member)
    t = ParallelTransfer(member, X, offset)
    x = np.linspace(0.0, X, 40001)
    phi = np.arctan(L * t.d2y(x) / (1.0 + t.dy(x) ** 2) ** 1.5)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(t.y(x))))])
    ramp = phi_h / sigma
    hold = 0.5 * s[-1] - 2.0 * ramp
    assert hold >= -1e-6
    knots = np.cumsum([0.0, ramp, hold, 2.0 * ramp, hold, ramp])
    expected = np.interp(s, knots, [0.0, phi_h, phi_h, -phi_h, -phi_h, 0.0])
    assert np.abs(phi - expected).max() < 1e-4 * phi_h
    assert np.abs(np.diff(phi) / np.diff(s)).max() <= sigma * (1.0 + 1e-3)  # finite differences, not y'''
    assert np.abs(phi).max() <= phi_h * (1.0 + 1e-5)


def test_its_exact_derivatives_agree_with_finite_differences():
    member = Fitted(sigma=SIGMA, profile=(math.radians(40.0), SIGMA, 2.4, 2.4))
    knots = np.array((0.0, *member.breakpoints, 0.5))
    knots = np.concatenate([knots, 1.0 - knots])
    h = 1e-6
    u = np.linspace(0.001, 0.999, 4001)
    u = u[np.min(np.abs(u[:, None] - knots[None, :]), axis=1) > 4 * h]  # g''' jumps where the ramps start and end
    for lower, upper in (("g", "g1"), ("g1", "g2"), ("g2", "g3")):
        fd = (getattr(member, lower)(u + h) - getattr(member, lower)(u - h)) / (2.0 * h)
        exact = getattr(member, upper)(u)
        np.testing.assert_allclose(fd, exact, atol=1e-6 * np.abs(exact).max())


@pytest.mark.slow
@pytest.mark.parametrize(("profile", "sigma_deg"), [("truck", 30.0), ("car", 10.0), ("car", 95.0), ("robot", 200.0)])
def test_the_fitted_profile_member_respects_both_bounds_on_a_dense_sample(profile, sigma_deg):
    v = resolve_vehicle(profile)
    sigma = math.radians(sigma_deg)
    fit = fitted_for(v, clearance=0.05, sigma=sigma)
    assert fit.curve.profile is not None
    steer, gradient = dense_steering_bounds(fit.curve, fit.length, v.offset, v.wheelbase)
    assert steer <= v.max_steer + 1e-9
    assert 0.99 * sigma <= gradient <= sigma * (1 + 1e-6)  # the gradient bound is what limits it


#: The fitted gap at the default σ = 30 °/m, m: at most this (measured 5.7735, 5.8792, 12.8740, 3.3814, 3.4883;
#: the smoothstep family's were 5.9107, 6.0182, 13.0019, 3.4647, 3.5685; an independent search over the steering
#: profiles ramped at σ found 5.7727, 5.8789, 12.8711, 3.3797, 3.4877).
FLOORS = [("car", 0.0, 5.780), ("car", 0.05, 5.885), ("truck", 0.0, 12.880), ("robot", 0.0, 3.387),
          ("robot", 0.05, 3.494)]


@pytest.mark.slow
@pytest.mark.parametrize(("profile", "clearance", "floor"), FLOORS)
def test_at_the_default_gradient_the_fitted_gap_is_near_the_profile_bound(profile, clearance, floor):
    v = resolve_vehicle(profile)
    fit = fitted_for(v, clearance=clearance, sigma=SIGMA)
    (lim,) = curve_limits(v, fit.curve, clearance=clearance, length=fit.length)
    assert lim.one_move_limit < lim.gap_min <= floor


@pytest.mark.slow
def test_a_steep_transfer_keeps_the_length_its_profile_was_built_for():
    """The robot at 200 °/m heads up to 70° at the middle, where the peaks are not monotone in X."""
    robot = resolve_vehicle("robot")
    fit = fitted_for(robot, clearance=0.0, sigma=math.radians(200.0))
    assert fit.curve.profile is not None
    assert abs(fit.length / _built_length(fit.curve) - 1.0) < fitting._PROFILE_SPAN
    (lim,) = curve_limits(robot, fit.curve, clearance=0.0, length=fit.length)
    assert lim.gap_min < 2.70  # the polynomial members needed 2.728 m


def test_the_fit_at_a_bounded_gradient_is_deterministic():
    car = resolve_vehicle("car")
    first = fitted_for(car, clearance=0.05)
    fitting._fit.cache_clear()
    second = fitted_for(car, clearance=0.05)
    assert first is not second
    assert first.curve == second.curve and first.length == second.length and first.gap_min == second.gap_min
    assert repr(first.curve) == repr(second.curve)


def test_a_member_with_both_a_ramp_and_a_profile_or_an_impossible_hold_is_refused():
    with pytest.raises(ValueError):
        Fitted(ramp=(0.1, 0.1, 0.0, 0.0, 0.0), profile=(0.5, 0.5, 2.4, 2.4))
    with pytest.raises(ValueError):  # ramps at 1 °/m to 40° turn the car far past the middle of a 2.4 m offset
        Fitted(profile=(math.radians(40.0), math.radians(1.0), 2.4, 2.4))

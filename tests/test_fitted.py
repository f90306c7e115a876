"""The fitted curve: its family, the optimiser's bounds checked independently, its park against the oracle, the CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import oracle_parking as oracle
from conftest import dense_steering_bounds
from ffplan.cli import motion
from ffplan.curves import QUINTIC, ParallelTransfer
from ffplan.curves.fitted import TERMS, Fitted
from ffplan.manoeuvres.fitting import DEFAULT_MAX_STEER_GRADIENT_DEG_M, fitted_for, steer_bounds_length
from ffplan.manoeuvres.parking import curve_limits, plan_park
from ffplan.profiles import resolve_vehicle

pytestmark = pytest.mark.oracle

SIGMA = math.radians(DEFAULT_MAX_STEER_GRADIENT_DEG_M)


def test_the_default_bound_is_the_trajectory_steering_rate_over_its_speed():
    assert DEFAULT_MAX_STEER_GRADIENT_DEG_M == pytest.approx(motion.DEFAULT_STEER_RATE_DEG_S / motion.DEFAULT_SPEED)


@settings(max_examples=20)
@given(c=st.lists(st.floats(-1.0, 1.0), min_size=TERMS, max_size=TERMS), length=st.floats(1.0, 20.0),
       ratio=st.floats(0.05, 1.0))
def test_every_member_meets_y_y1_y2_at_both_ends_exactly(c, length, ratio):
    t = ParallelTransfer(Fitted(c), length, ratio * length)
    assert float(t.y(0.0)) == 0.0 and float(t.y(length)) == pytest.approx(ratio * length, rel=1e-15)
    assert float(t.dy(0.0)) == 0.0 and float(t.dy(length)) == 0.0
    assert float(t.d2y(0.0)) == 0.0 and float(t.d2y(length)) == 0.0
    # exact derivatives against the oracle's independent construction of the family (numpy.polynomial)
    x = np.linspace(0.0, length, 41)
    f, df = oracle.path(Fitted(c), length, ratio * length, x)
    np.testing.assert_allclose(t.y(x), f, atol=1e-12 * length)
    np.testing.assert_allclose(t.dy(x), df, atol=1e-11)


@settings(max_examples=20)
@given(a=st.floats(0.005, 0.2), b=st.floats(0.005, 0.2), d=st.lists(st.floats(-0.4, 2.0), min_size=3, max_size=3),
       length=st.floats(1.0, 20.0), ratio=st.floats(0.05, 1.0))
def test_every_ramp_member_meets_the_end_conditions_and_its_derivatives_are_exact(a, b, d, length, ratio):
    curve = Fitted(ramp=(a, b, *d))
    t = ParallelTransfer(curve, length, ratio * length)
    assert float(t.y(0.0)) == 0.0 and float(t.y(length)) == pytest.approx(ratio * length, rel=1e-12)
    assert float(t.dy(0.0)) == 0.0 and abs(float(t.dy(length))) < 1e-12
    assert float(t.d2y(0.0)) == 0.0 and abs(float(t.d2y(length))) < 1e-12
    x = np.linspace(0.0, length, 41)
    f, df = oracle.path(curve, length, ratio * length, x)  # the oracle integrates g'' numerically
    np.testing.assert_allclose(t.y(x), f, atol=1e-9 * length)
    np.testing.assert_allclose(t.dy(x), df, atol=1e-8)
    # the third derivative against finite differences of the second (g'' is C2 across the pieces)
    u = np.linspace(0.0, 1.0, 200001)
    np.testing.assert_allclose(np.gradient(curve.g2(u), u)[2:-2], curve.g3(u)[2:-2],
                               atol=2e-4 * np.abs(curve.g3(u)).max())


def test_the_member_with_no_terms_is_the_quintic():
    u = np.linspace(0.0, 1.0, 101)
    for name in ("g", "g1", "g2", "g3"):
        np.testing.assert_allclose(getattr(Fitted(), name)(u), getattr(QUINTIC, name)(u), atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("profile", ["car", "robot"])
@pytest.mark.parametrize("sigma", [SIGMA, math.inf])
def test_the_fitted_answer_respects_both_bounds_on_a_dense_sample(profile, sigma):
    v = resolve_vehicle(profile)
    fit = fitted_for(v, clearance=0.0, sigma=sigma)
    steer, gradient = dense_steering_bounds(fit.curve, fit.length, v.offset, v.wheelbase)
    assert steer <= v.max_steer + 1e-9
    if math.isfinite(sigma):
        assert gradient <= sigma * (1 + 1e-6)
        assert gradient >= 0.99 * sigma or steer >= v.max_steer - 1e-6  # a bound is active: no length wasted


@pytest.mark.slow
@pytest.mark.parametrize("profile", ["car", "robot"])
@pytest.mark.parametrize("clearance", [0.0, 0.05])
@pytest.mark.parametrize("sigma", [SIGMA, math.inf])
def test_fitted_never_needs_more_gap_than_the_quintic_under_the_same_bounds(profile, clearance, sigma):
    v = resolve_vehicle(profile)
    fit = fitted_for(v, clearance=clearance, sigma=sigma)
    (fitted,) = curve_limits(v, fit.curve, clearance=clearance, length=fit.length)
    x_quintic = steer_bounds_length(QUINTIC, v.offset, v.wheelbase, v.max_steer, sigma)
    (quintic,) = curve_limits(v, "quintic", clearance=clearance, length=x_quintic)
    assert fitted.gap_min <= quintic.gap_min + 1e-9
    assert fitted.gap_min >= fitted.one_move_limit - 1e-6  # one move cannot beat the one-move limit


@pytest.mark.slow
def test_the_fitted_park_is_verified_by_the_oracle_and_touches_at_its_limit():
    car = resolve_vehicle("car")
    plan = plan_park(car, 6.5, curve="fitted", clearance=0.05)
    assert plan.feasible and plan.curve.name == "fitted" and plan.curve != Fitted()
    d = (car.width, car.front_overhang, car.wheelbase, car.rear_overhang)
    lim = plan.chosen
    a = oracle.start_offset_max(d, plan.curve, lim.length, car.offset, 0.05, n=4001)
    p = oracle.car2_front_min(d, plan.curve, lim.length, car.offset, 0.05, n=4001)
    assert lim.start_offset_max == pytest.approx(a, abs=1e-6)
    assert lim.car2_front_min == pytest.approx(p, abs=1e-6)
    got = oracle.clearances(d, plan.curve, lim.length, car.offset, plan.start_offset, 6.5, n=4001)
    assert got["car1"] >= 0.05 - 1e-6 and got["car2"] >= 0.05 - 1e-6
    assert oracle.collides(d, plan.curve, lim.length, car.offset, a + 0.01, lim.gap_min, clearance=0.05, n=4001)


@pytest.mark.parametrize(("profile", "target"), [("car", 0.01), ("robot", 0.03)])
@pytest.mark.parametrize("clearance", [0.0, 0.05])
def test_with_no_gradient_bound_the_fitted_gap_is_within_the_target_of_the_one_move_limit(profile, target, clearance):
    v = resolve_vehicle(profile)
    fit = fitted_for(v, clearance=clearance, sigma=math.inf)
    (fitted,) = curve_limits(v, fit.curve, clearance=clearance, length=fit.length)
    assert fitted.one_move_limit - 1e-6 <= fitted.gap_min <= (1.0 + target) * fitted.one_move_limit


@pytest.mark.slow
def test_the_oracle_verifies_a_ramp_member_park():
    car = resolve_vehicle("car")
    fit = fitted_for(car, clearance=0.05, sigma=math.inf)
    assert fit.curve.ramp is not None
    (lim,) = curve_limits(car, fit.curve, clearance=0.05, length=fit.length)
    d = (car.width, car.front_overhang, car.wheelbase, car.rear_overhang)
    assert lim.start_offset_max == pytest.approx(oracle.start_offset_max(d, fit.curve, fit.length, car.offset, 0.05,
                                                                         n=8001), abs=1e-5)
    assert lim.car2_front_min == pytest.approx(oracle.car2_front_min(d, fit.curve, fit.length, car.offset, 0.05,
                                                                     n=8001), abs=1e-5)


@pytest.mark.slow
def test_fitted_park_is_deterministic_and_says_what_it_used(ffplan):
    first = ffplan("park", "--gap", "6.2", "--curve", "fitted", "--json")
    second = ffplan("park", "--gap", "6.2", "--curve", "fitted", "--json")
    assert first.code == 0 and first.out == second.out
    answer = json.loads(first.out)
    assert answer["curve"] == "fitted" and answer["standstill_phases"] == 2  # at rest at both ends, no change
    assert answer["peak_steer_rate_deg_s"] <= 30.0 + 1e-6  # never slowed down for the steering rate
    assert answer["slowed_for_steer_rate"] is False


def test_max_steer_gradient_rejects_a_bad_value_in_one_line(ffplan):
    run = ffplan("park", "--gap", "6", "--curve", "fitted", "--max-steer-gradient", "0")
    assert run.code == 2
    assert len(run.err.strip().splitlines()) == 1 and "--max-steer-gradient" in run.err


def test_curves_command_lists_every_curve_and_the_arcs_reach_the_limit(ffplan, tmp_path):
    run = ffplan("curves", "--clearance", "0", "--json", "--png", "c.png")
    assert run.code == 0, run.err
    rows = {r["curve"]: r for r in json.loads(run.out)}
    assert list(rows) == ["quintic", "cubic", "cosine", "arcs", "fitted"]
    assert rows["arcs"]["gap_min"] == pytest.approx(rows["arcs"]["one_move_limit"], abs=1e-3)
    assert rows["arcs"]["standstill_phases"] == 3 and rows["arcs"]["continuous_in_motion"] is False
    assert rows["fitted"]["continuous_in_motion"] is True
    assert rows["fitted"]["peak_steer_gradient_deg_m"] <= 30.0 + 1e-6
    assert rows["fitted"]["gap_min"] < rows["quintic"]["gap_at_sigma"]
    assert (tmp_path / "c.png").stat().st_size > 10_000
    table = ffplan("curves", "--vehicle", "robot")
    assert table.code == 0 and "one-move limit" in table.out and "fitted" in table.out


def test_the_fit_without_a_gradient_bound_is_deterministic():
    from ffplan.manoeuvres import fitting

    robot = resolve_vehicle("robot")
    first = fitting.fitted_for(robot, clearance=0.05, sigma=math.inf)
    fitting._fit.cache_clear()
    second = fitting.fitted_for(robot, clearance=0.05, sigma=math.inf)
    assert first is not second and first.curve.ramp == second.curve.ramp and first.length == second.length


def test_the_curves_picture_shows_what_smoothness_costs_and_which_curves_steer_at_standstill():
    """The gap panel: a dashed outline up to gap_at_sigma where the bound σ lengthens a curve (the quintic at
    30 °/m), hatched bars for the curves that steer at standstill, and a legend naming both."""
    import matplotlib

    matplotlib.use("Agg")
    from ffplan.curve_report import compare_curves
    from ffplan.plotting.curves import plot_curve_comparison

    car = resolve_vehicle("car")
    rows = compare_curves(car, offset=car.offset, clearance=0.05, kerb=None, sigma=None)
    figure = plot_curve_comparison(rows, car, car.offset, 0.05, "30 °/m")
    gaps = figure.axes[2]
    by_name = {row.curve.name: row for row in rows}
    filled = [p for p in gaps.patches if p.get_fill()]
    outlines = [p for p in gaps.patches if not p.get_fill()]
    assert [bool(p.get_hatch()) for p in filled] == [row.standstill_phases > 0 for row in rows]
    assert [p.get_height() for p in filled] == pytest.approx([row.gap_min for row in rows])
    quintic = by_name["quintic"]
    assert quintic.gap_at_sigma > quintic.gap_min + 0.5  # its 95 °/m peak gradient needs a much longer transfer
    lengthened = [row for row in rows if row.gap_at_sigma > row.gap_min + 1e-3]
    assert len(outlines) == len(lengthened) >= 1
    for patch, row in zip(outlines, lengthened):
        assert patch.get_y() == pytest.approx(row.gap_min)
        assert patch.get_y() + patch.get_height() == pytest.approx(row.gap_at_sigma)
    labels = [t.get_text() for t in gaps.get_legend().get_texts()]
    assert "steers at standstill" in labels
    assert "lengthened until |dφ/ds| ≤ σ = 30 °/m" in labels
    assert gaps.get_ylim()[1] >= max(row.gap_at_sigma for row in rows)

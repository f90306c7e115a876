"""Reverse parking and moving off (§4.3): the exact limits against an independent brute-force oracle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import oracle_parking as oracle
from ffplan.curves import curve_names

CURVES = curve_names(paper=True)  # the paper's three; arcs and fitted: tests/test_curve_family.py
from ffplan.manoeuvres.parking import curve_limits, limits_arrays, one_move_limit, plan_moveoff, plan_park
from ffplan.profiles import resolve_vehicle
from ffplan.steering import x_min_for
from ffplan.vehicle import Vehicle

pytestmark = pytest.mark.oracle

TOL = 1e-6  # m: the engine against the oracle (both claim ~1e-8)


def dims(v: Vehicle) -> tuple[float, float, float, float]:
    return (v.width, v.front_overhang, v.wheelbase, v.rear_overhang)


def limits_of(v: Vehicle, curve: str, clearance: float, **kw):
    (lim,) = curve_limits(v, curve, clearance=clearance, **kw)
    return lim


CASES = [("car", "quintic"), ("car", "cubic"), ("car", "cosine"), ("truck", "cosine"), ("robot", "cubic")]


@pytest.mark.parametrize("profile,curve", CASES)
@pytest.mark.parametrize("clearance", [0.0, 0.05])
def test_limits_match_the_oracle(profile, curve, clearance):
    v = resolve_vehicle(profile)
    lim = limits_of(v, curve, clearance)
    assert lim.length == pytest.approx(x_min_for(v, curve).x_min, rel=1e-12)
    d = dims(v)
    assert lim.start_offset_max == pytest.approx(oracle.start_offset_max(d, curve, lim.length, v.offset, clearance), abs=TOL)
    assert lim.car2_front_min == pytest.approx(oracle.car2_front_min(d, curve, lim.length, v.offset, clearance), abs=TOL)
    assert lim.gap_min == pytest.approx(lim.car2_front_min - lim.start_offset_max, abs=1e-12)


@pytest.mark.parametrize("profile", ["truck", "car", "robot"])
def test_paper_corner_test_is_computed_as_eq_27_28(profile):
    v = resolve_vehicle(profile)
    for curve in CURVES:
        lim = limits_of(v, curve, 0.0)
        assert lim.start_offset_max_corner == pytest.approx(oracle.corner_test(dims(v), curve, lim.length, v.offset), abs=1e-7)
        # for the paper's three vehicles corner P against corner Q is what binds
        assert lim.corner_test_binding is True


def test_corner_test_is_not_binding_for_a_short_wheelbase_wide_body():
    """A shape where the body's side reaches Q before P does: the paper's test is too optimistic."""
    v = Vehicle("stubby", width=2.0, front_overhang=0.1, wheelbase=0.4, rear_overhang=0.2, max_steer_deg=40, offset=2.0)
    parked = Vehicle("narrow", width=1.8, front_overhang=0.1, wheelbase=0.4, rear_overhang=0.2, max_steer_deg=40, offset=2.0)
    lim = limits_of(v, "cubic", 0.0, length=3.0, parked=parked)
    exact = oracle.start_offset_max(dims(v), "cubic", 3.0, 2.0, 0.0, parked=(1.8, None))
    corner = oracle.corner_test(dims(v), "cubic", 3.0, 2.0, parked=(1.8, None))
    assert lim.start_offset_max_contact == pytest.approx(exact, abs=TOL)
    assert lim.start_offset_max_corner == pytest.approx(corner, abs=1e-7)
    assert lim.start_offset_max_corner > lim.start_offset_max_contact + 0.01
    assert lim.corner_test_binding is False


vehicles = st.builds(
    lambda W, TF, L, TB, phi, Y: Vehicle("random", W, TF, L, TB, phi, Y),
    W=st.floats(0.6, 2.8),
    TF=st.floats(0.05, 1.8),
    L=st.floats(0.4, 7.0),
    TB=st.floats(0.05, 4.0),  # long rear overhangs included
    phi=st.floats(8.0, 60.0),  # small steering limits included: long, flat transfers
    Y=st.floats(0.5, 4.5),
)


@pytest.mark.slow
@settings(max_examples=12)
@given(v=vehicles, curve=st.sampled_from(list(CURVES)), clearance=st.sampled_from([0.0, 0.05, 0.2]),
       parked_scale=st.floats(0.6, 1.3))
def test_limits_match_the_oracle_for_random_vehicles(v, curve, clearance, parked_scale):
    parked = Vehicle("p", v.width * parked_scale, 0.5, 2.0, 0.5, 40, 1.0)
    lim = limits_of(v, curve, clearance, length=x_min_for(v, curve).x_min, parked=parked)
    d, pk = dims(v), (parked.width, None)
    assert lim.start_offset_max == pytest.approx(oracle.start_offset_max(d, curve, lim.length, v.offset, clearance, parked=pk), abs=TOL)
    assert lim.car2_front_min == pytest.approx(oracle.car2_front_min(d, curve, lim.length, v.offset, clearance, parked=pk), abs=TOL)
    # the whole footprint is never more permissive than the paper's corner P against corner Q
    assert lim.start_offset_max_contact <= lim.start_offset_max_corner + 1e-7
    assert lim.start_offset_max <= lim.start_offset_max_contact - clearance + 1e-7  # c costs at least c


@pytest.mark.parametrize("curve", list(CURVES))
def test_start_at_the_limit_touches_and_a_centimetre_past_collides(curve):
    car = resolve_vehicle("car")
    c = 0.05
    lim = limits_of(car, curve, c)
    d, X, Y = dims(car), lim.length, car.offset
    gap = lim.gap_min + 1.0  # car 2 far enough not to matter
    at = oracle.clearances(d, curve, X, Y, lim.start_offset_max, gap)["car1"]
    assert at == pytest.approx(c, abs=1e-6)
    assert oracle.collides(d, curve, X, Y, lim.start_offset_max + 0.01, gap, clearance=c)  # closer than c
    assert not oracle.collides(d, curve, X, Y, lim.start_offset_max - 0.01, gap, clearance=c)
    # without clearance: the limit grazes and a centimetre further is a collision
    grazing = lim.start_offset_max_contact
    assert oracle.clearances(d, curve, X, Y, grazing, gap)["car1"] == pytest.approx(0.0, abs=1e-6)
    assert oracle.clearances(d, curve, X, Y, grazing + 0.01, gap)["car1"] < 0
    assert oracle.clearances(d, curve, X, Y, grazing - 0.01, gap)["car1"] > 0


def test_clearance_is_a_distance_not_a_shift_back():
    """Eq. 29 starts 0.05 m further back; near a grazing contact that leaves less than 0.05 m."""
    car = resolve_vehicle("car")
    lim = limits_of(car, "cosine", 0.05)
    shifted = lim.start_offset_max_contact - 0.05
    assert lim.start_offset_max < shifted - 0.005
    got = oracle.clearances(dims(car), "cosine", lim.length, car.offset, shifted, 10.0)["car1"]
    assert got < 0.05 - 0.005


@pytest.mark.parametrize("profile", ["car", "truck", "robot"])
def test_park_just_short_and_just_long_enough(profile):
    v = resolve_vehicle(profile)
    best = plan_park(v, 100.0)  # any gap: gives the shortest gap of the chosen curve
    need = best.chosen.gap_min
    assert not plan_park(v, need - 0.01).feasible
    plan = plan_park(v, need + 0.01)
    assert plan.feasible and plan.curve is best.curve


@pytest.mark.parametrize("profile,gap,clearance,kerb", [("car", 6.2, 0.05, 0.3), ("truck", 14.0, 0.1, None), ("robot", 3.2, 0.02, 0.25)])
def test_a_feasible_plan_is_collision_free_when_checked_independently(profile, gap, clearance, kerb):
    v = resolve_vehicle(profile)
    plan = plan_park(v, gap, clearance=clearance, kerb=kerb)
    assert plan.feasible, plan.reason
    got = oracle.clearances(dims(v), plan.curve.name, plan.length, plan.offset, plan.start_offset, gap, kerb=kerb)
    assert got["car1"] >= clearance - 1e-9 and got["car2"] >= clearance - 1e-9
    assert plan.clearances.by_name["car1"] == pytest.approx(got["car1"], abs=1e-6)
    assert plan.clearances.by_name["car2"] == pytest.approx(got["car2"], abs=1e-6)
    if kerb is not None:
        assert got["kerb"] >= clearance - 1e-9
        assert plan.clearances.by_name["kerb"] == pytest.approx(got["kerb"], abs=1e-6)
    assert plan.chosen.road_sweep == pytest.approx(got["road_sweep"], abs=1e-6)
    assert plan.chosen.kerb_swing == pytest.approx(got["kerb_swing"], abs=1e-6)
    # the start sits mid-window and the window's ends are the two limits
    low, high = plan.start_window
    assert plan.start_offset == pytest.approx((low + high) / 2)
    assert high == pytest.approx(plan.chosen.start_offset_max)
    assert low == pytest.approx(plan.chosen.car2_front_min - gap)


def test_auto_picks_the_curve_with_the_shortest_gap():
    car = resolve_vehicle("car")
    plan = plan_park(car, 6.2)
    gaps = {lim.curve.name: lim.gap_min for lim in plan.limits}
    assert plan.curve.name == min(gaps, key=gaps.get)
    # a gap only the cosine fits
    between = (gaps["cosine"] + min(gaps["quintic"], gaps["cubic"])) / 2
    assert plan_park(car, between).curve.name == "cosine"
    assert not plan_park(car, between, curve="quintic").feasible


def test_ties_prefer_continuous_steering():
    from ffplan.manoeuvres.parking import TIE_TOLERANCE, _select

    rows = np.array([0, 0, 0, 1, 1, 1])
    g = 5.37
    continuous = np.array([True, False, False] * 2)
    usable = np.ones(6, dtype=bool)
    key = np.array([g + TIE_TOLERANCE / 2, g + 0.1, g, g + 2 * TIE_TOLERANCE, g + 0.1, g])
    assert list(_select(rows, 2, usable, key, continuous)) == [0, 5]  # a tie goes to the quintic
    usable[[0, 2]] = False  # row 0: only the cubic fits
    assert list(_select(rows, 2, usable, key, continuous)) == [1, 5]
    usable[:3] = False  # row 0: nothing fits: the smallest of all (no preference), for the reason and shortfall
    assert _select(rows, 2, usable, key, continuous)[0] == 2


@pytest.mark.parametrize("profile", ["car", "truck", "robot"])
def test_gap_min_is_the_smallest_any_allowed_curve_needs_whatever_the_gap(profile):
    v = resolve_vehicle(profile)
    plan = plan_park(v, 30.0)
    best = min(lim.gap_min for lim in plan.limits if lim.steer_ok and lim.kerb_ok)
    for gap in (best - 0.2, best - 0.0005, best + 0.0005, best + 1.0, 30.0):
        answer = plan_park(v, gap)
        assert answer.gap_min == pytest.approx(best, abs=1e-12)
        assert answer.feasible == (gap >= best)
        if not answer.feasible and gap > best - 0.1:  # the shortfall is against that smallest gap
            assert answer.chosen.gap_min == pytest.approx(best, abs=1e-12)


def test_start_outside_the_window_is_infeasible_with_the_numbers():
    car = resolve_vehicle("car")
    plan = plan_park(car, 6.2)
    high = plan.start_window[1]
    late = plan_park(car, 6.2, start=high + 0.05)
    assert not late.feasible and f"{high:.2f} m" in late.reason and "car 1" in late.reason
    early = plan_park(car, 6.2, start=plan.start_window[0] - 0.05)
    assert not early.feasible and "car 2" in early.reason


def test_a_length_below_x_min_is_infeasible_for_the_steering():
    car = resolve_vehicle("car")
    plan = plan_park(car, 8.0, curve="cosine", length=5.0)
    assert not plan.feasible
    assert "needs" in plan.reason and "the limit is 40°" in plan.reason


@pytest.mark.parametrize("profile", ["car", "truck", "robot"])
def test_one_move_limit_is_the_formula_and_below_every_curve(profile):
    v = resolve_vehicle(profile)
    R = v.wheelbase / math.tan(v.max_steer)
    expected = v.rear_overhang + math.sqrt((v.wheelbase + v.front_overhang) ** 2 + 2 * R * v.width)
    assert float(one_move_limit(v)) == pytest.approx(expected, rel=1e-12)
    for lim in curve_limits(v, list(CURVES), clearance=0.0):
        assert lim.gap_min > lim.one_move_limit
    assert float(one_move_limit(v, clearance=0.05)) > expected + 0.05


@pytest.mark.parametrize("curve", list(CURVES))
def test_moving_off_is_the_park_run_backwards(curve):
    car = resolve_vehicle("car")
    lim = limits_of(car, curve, 0.0)
    # eq. 32 without clearance
    assert lim.exit_gap_min == pytest.approx(lim.gap_min - car.length, abs=1e-9)
    plan = plan_moveoff(car, curve=curve, clearance=0.0)
    need = plan.chosen.exit_gap_min
    assert plan_moveoff(car, curve=curve, space_ahead=need + 0.01, clearance=0.0).feasible
    assert not plan_moveoff(car, curve=curve, space_ahead=need - 0.01, clearance=0.0).feasible


def test_moveoff_clearance_to_the_car_ahead_matches_the_parking_frame():
    car = resolve_vehicle("car")
    plan = plan_moveoff(car, space_ahead=2.0, clearance=0.05)
    assert plan.feasible and plan.curve.name == "quintic"
    # in the parking frame the car ahead is car 1 with Δx1 = X − L − TF − D
    start = plan.length - car.front_reach - 2.0
    got = oracle.clearances(dims(car), "quintic", plan.length, car.offset, start, 50.0)["car1"]
    assert plan.clearances.by_name["car_ahead"] == pytest.approx(got, abs=1e-6)
    assert got >= 0.05


def test_kerb_clearance_and_the_kerb_that_is_too_close():
    car = resolve_vehicle("car")
    lim = limits_of(car, "cosine", 0.05)
    assert lim.kerb_swing > 0  # the kerb-side rear corner swings beyond the parked line
    plan = plan_park(car, 7.0, curve="cosine", kerb=0.3)
    assert plan.clearances.by_name["kerb"] == pytest.approx(0.3 - plan.chosen.kerb_swing, abs=1e-9)
    tight = plan_park(car, 7.0, curve="cosine", kerb=lim.kerb_swing + 0.04, length=lim.length)
    assert not tight.feasible and "kerb" in tight.reason


def test_a_kerb_close_to_the_swing_asks_for_a_longer_transfer():
    car = resolve_vehicle("car")
    base = limits_of(car, "cosine", 0.05)
    kerb = base.kerb_swing + 0.05 - 0.02  # 2 cm too close at X_min
    lim = limits_of(car, "cosine", 0.05, kerb=kerb)
    assert lim.length > base.length and lim.kerb_ok
    assert lim.kerb_clearance == pytest.approx(0.05, abs=1e-6)


def test_a_longer_transfer_is_chosen_when_it_needs_a_shorter_gap():
    """Rare shapes (tiny wheelbase, long overhangs) park in less space with a flatter transfer."""
    v = Vehicle("odd", width=2.088, front_overhang=1.882, wheelbase=0.421, rear_overhang=0.176, max_steer_deg=45.88, offset=3.675)
    parked = Vehicle("p", 2.581, 0.5, 2.0, 0.5, 40, 1.0)
    auto = limits_of(v, "quintic", 0.127, parked=parked)
    at_min = limits_of(v, "quintic", 0.127, parked=parked, length=auto.x_min)
    assert auto.length > auto.x_min * 1.001
    assert auto.gap_min < at_min.gap_min - 0.005
    rows = limits_arrays("quintic", wheelbase=[0.421, 2.4], front_overhang=[1.882, 0.6], rear_overhang=[0.176, 0.8],
                         width=[2.088, 1.6], max_steer=np.radians([45.88, 40.0]), parked_width=[2.581, 1.6],
                         offset=[3.675, 2.4], clearance=[0.127, 0.05])
    assert rows["gap_min"][0] == pytest.approx(auto.gap_min, abs=1e-9)
    assert rows["length"][1] == pytest.approx(x_min_for(resolve_vehicle("car"), "quintic").x_min)


def test_mixed_curve_rows_equal_single_curve_runs():
    car = resolve_vehicle("car")
    names = ["quintic", "cosine", "cubic", "cosine"]
    rows = limits_arrays(names, wheelbase=2.4, front_overhang=0.6, rear_overhang=0.8, width=1.6,
                         max_steer=math.radians(40), parked_width=1.6, offset=[2.4, 2.4, 3.0, 2.0], clearance=0.05)
    for i, name in enumerate(names):
        one = limits_of(car, name, 0.05, offset=[2.4, 2.4, 3.0, 2.0][i])
        assert rows["gap_min"][i] == pytest.approx(one.gap_min, abs=1e-12)
        assert rows["start_offset_max_corner"][i] == pytest.approx(one.start_offset_max_corner, abs=1e-12)


def test_table_one_computed_and_compared():
    from ffplan.paper import TABLE_ONE
    from ffplan.table import table_one

    rows = table_one()
    assert len(rows) == 9
    for r in rows:
        v = resolve_vehicle(r.vehicle)
        tan = math.tan(math.radians(40))
        if r.curve == "cubic":
            assert r.computed["x_min"] == pytest.approx(math.sqrt(6 * v.wheelbase * v.offset / tan))
        if r.curve == "cosine":
            assert r.computed["x_min"] == pytest.approx(math.pi * math.sqrt(v.wheelbase * v.offset / (2 * tan)))
        assert r.printed["x_min"] == TABLE_ONE[r.vehicle]["x_min"][r.curve]
        for key, diff in r.difference.items():
            assert diff == pytest.approx(r.computed[key] - r.printed[key])
            assert (key in r.flagged) == (abs(diff) > 0.005 + 1e-9)
        assert r.computed["exit_gap_min"] == pytest.approx(r.computed["gap_min"] - v.length, abs=1e-9)  # eq. 32
    car_cosine = next(r for r in rows if (r.vehicle, r.curve) == ("car", "cosine"))
    assert "r_min" in car_cosine.flagged  # printed 2.38 against L / tan 40°
    truck_cosine = next(r for r in rows if (r.vehicle, r.curve) == ("truck", "cosine"))
    assert "x_min" in truck_cosine.flagged
    for r in rows[:3]:  # Δx1_max of the truck against the oracle, without clearance
        v = resolve_vehicle(r.vehicle)
        assert r.computed["start_offset_max"] == pytest.approx(
            oracle.start_offset_max(dims(v), r.curve, r.computed["x_min"], v.offset), abs=TOL)


@pytest.mark.slow
@settings(max_examples=10)
@given(v=vehicles, extra=st.floats(0.0, 1.5), clearance=st.sampled_from([0.0, 0.05, 0.2]), kerb=st.floats(0.05, 0.6))
def test_plan_clearances_match_the_oracle_for_random_vehicles(v, extra, clearance, kerb):
    best = plan_park(v, 1e3, clearance=clearance)
    gap = best.chosen.gap_min + extra
    plan = plan_park(v, gap, clearance=clearance, kerb=kerb)
    got = oracle.clearances(dims(v), plan.curve.name, plan.length, plan.offset, plan.start_offset, gap, kerb=kerb)
    assert plan.clearances.by_name["car1"] == pytest.approx(got["car1"], abs=1e-6)
    assert plan.clearances.by_name["car2"] == pytest.approx(got["car2"], abs=1e-6)
    assert plan.clearances.by_name["kerb"] == pytest.approx(got["kerb"], abs=1e-6)
    if plan.feasible:
        assert min(got["car1"], got["car2"], got["kerb"]) >= clearance - 1e-9


def test_the_start_must_be_beside_the_parked_cars_not_in_their_line():
    """The scene starts beside car 1: an offset smaller than the parked width plus c is infeasible."""
    car, truck = resolve_vehicle("car"), resolve_vehicle("truck")
    plan = plan_park(car, 12.0, parked=truck)  # Y = 2.4 < 2.5 + 0.05
    assert not plan.feasible
    assert plan.reason == ("the offset 2.40 m leaves the start 0.10 m inside the parked line: beside parked cars "
                           "2.50 m wide the offset must be at least 2.55 m")
    assert plan_park(car, 12.0, parked=truck, offset=2.55).feasible
    assert not plan_park(car, 12.0, parked=truck, offset=2.54).feasible
    assert "less than the clearance" in plan_park(car, 12.0, offset=1.62).reason
    assert not plan_moveoff(car, offset=1.62).feasible

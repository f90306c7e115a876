"""Every registered curve: boundary conditions, the steering limit at X_min, exact dφ/ds; the two arcs' park."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import oracle_parking as oracle
from ffplan.curves import CURVES, ParallelTransfer
from ffplan.curves.arcs import arcs_length, arcs_turn
from ffplan.manoeuvres.parking import curve_limits, limits_arrays, plan_park
from ffplan.profiles import resolve_vehicle
from ffplan.route import Leg
from ffplan.steering import peak_steer, x_min_for
from ffplan.trajectory import plan_trajectory
from ffplan.vehicle import Vehicle

pytestmark = pytest.mark.oracle

NAMES = list(CURVES)


def transfers(name: str, length: float, offset: float) -> ParallelTransfer:
    return ParallelTransfer(CURVES[name], length, offset)


@pytest.mark.parametrize("name", NAMES)
@settings(max_examples=20)
@given(length=st.floats(0.5, 40.0), ratio=st.floats(0.02, 0.95))
def test_boundary_conditions_are_met_exactly(name, length, ratio):
    """y(0) = 0, y(X) = Y, y'(0) = y'(X) = 0 (eq. 13, 15); y'' = 0 at both ends when the steering is continuous (eq. 6)."""
    offset = ratio * length
    t = transfers(name, length, offset)
    assert abs(float(t.y(0.0))) <= 1e-12 * offset
    assert float(t.y(length)) == pytest.approx(offset, rel=1e-12)
    assert abs(float(t.dy(0.0))) <= 1e-12 and abs(float(t.dy(length))) <= 1e-12
    ends = abs(float(t.d2y(0.0))) + abs(float(t.d2y(length)))
    if CURVES[name].continuous_steering:
        assert ends <= 1e-12 / length
    else:
        assert ends > 0.0


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("profile", ["car", "truck", "robot"])
def test_steering_at_x_min_equals_the_limit(name, profile):
    v = resolve_vehicle(profile)
    limit = x_min_for(v, name)
    transfer = ParallelTransfer(CURVES[name], limit.x_min, v.offset)
    assert peak_steer(transfer, v.wheelbase).steer == pytest.approx(v.max_steer, abs=1e-9)
    # a dense independent sample never exceeds it, and 1 % shorter does
    x = np.linspace(0.0, limit.x_min, 20001)
    kappa = transfer.d2y(x) / (1 + transfer.dy(x) ** 2) ** 1.5
    assert np.abs(np.arctan(v.wheelbase * kappa)).max() <= v.max_steer + 1e-9
    shorter = ParallelTransfer(CURVES[name], 0.99 * limit.x_min, v.offset)
    assert peak_steer(shorter, v.wheelbase).steer > v.max_steer + 1e-6


@pytest.mark.parametrize("name", NAMES)
def test_dsteer_ds_from_exact_derivatives_matches_finite_differences(name):
    transfer = transfers(name, 5.0, 2.0)
    wheelbase = 2.4
    leg = Leg(transfer)
    x = np.concatenate([np.linspace(0.05, 2.45, 25), np.linspace(2.55, 4.95, 25)])  # off the arcs' middle step
    exact = leg.sample(wheelbase, x_frame=x)
    h = 1e-6
    ahead, behind = leg.sample(wheelbase, x_frame=x + h), leg.sample(wheelbase, x_frame=x - h)
    ds = np.sqrt(1 + transfer.dy(x) ** 2) * 2 * h
    numeric = (ahead.steer - behind.steer) / ds
    np.testing.assert_allclose(exact.dsteer_ds, numeric, atol=1e-5 * max(1.0, np.abs(numeric).max()))


# ---------------------------------------------------------------------- two arcs


@settings(max_examples=25)
@given(radius=st.floats(0.5, 20.0), fraction=st.floats(0.02, 0.98))
def test_arcs_are_two_circles_of_radius_r(radius, fraction):
    """2R(1 − cos α) = Y, X = 2R sin α; |κ| = 1/R everywhere, reversed at the middle."""
    offset = fraction * 2 * radius
    length = float(arcs_length(radius, offset))
    alpha = float(arcs_turn(radius, offset))
    assert length == pytest.approx(2 * radius * math.sin(alpha), rel=1e-12)
    assert offset == pytest.approx(2 * radius * (1 - math.cos(alpha)), rel=1e-9)
    t = transfers("arcs", length, offset)
    x = np.linspace(0.0, length, 101)
    kappa = t.d2y(x) / (1 + t.dy(x) ** 2) ** 1.5
    np.testing.assert_allclose(np.abs(kappa), 1 / radius, rtol=1e-9)
    assert np.all(kappa[x < length / 2] > 0) and np.all(kappa[x > length / 2] < 0)
    assert float(t.y(length / 2)) == pytest.approx(offset / 2, rel=1e-12)
    assert float(t.dy(length / 2)) == pytest.approx(math.tan(alpha), rel=1e-9)


def test_arcs_x_min_is_the_closed_form_and_needs_y_below_2r():
    car = resolve_vehicle("car")
    limit = x_min_for(car, "arcs")
    assert limit.x_min == pytest.approx(math.sqrt(4 * car.r_min * car.offset - car.offset**2), rel=1e-12)
    far = Vehicle("far", car.width, car.front_overhang, car.wheelbase, car.rear_overhang, car.max_steer_deg,
                  2.0 * car.r_min + 0.1)
    assert math.isnan(x_min_for(far, "arcs").x_min)


@pytest.mark.parametrize("profile", ["car", "truck", "robot"])
@pytest.mark.parametrize("clearance", [0.0, 0.05])
def test_arcs_park_reaches_the_one_move_limit(profile, clearance):
    v = resolve_vehicle(profile)
    (lim,) = curve_limits(v, "arcs", clearance=clearance)
    assert lim.gap_min == pytest.approx(lim.one_move_limit, abs=1e-3)
    # the independent polygon oracle agrees with the engine on both limits
    d = (v.width, v.front_overhang, v.wheelbase, v.rear_overhang)
    assert lim.start_offset_max == pytest.approx(oracle.start_offset_max(d, "arcs", lim.length, v.offset, clearance, n=4001), abs=1e-6)
    assert lim.car2_front_min == pytest.approx(oracle.car2_front_min(d, "arcs", lim.length, v.offset, clearance, n=4001), abs=1e-6)


def test_arcs_park_at_its_limit_touches_and_a_centimetre_past_collides():
    car = resolve_vehicle("car")
    plan = plan_park(car, 5.2, curve="arcs", clearance=0.0)
    d = (car.width, car.front_overhang, car.wheelbase, car.rear_overhang)
    lim = plan.chosen
    gap = lim.gap_min
    start = lim.start_offset_max
    got = oracle.clearances(d, "arcs", lim.length, car.offset, start, gap, n=4001)
    assert got["car1"] == pytest.approx(0.0, abs=1e-6) and got["car2"] == pytest.approx(0.0, abs=1e-6)
    assert oracle.collides(d, "arcs", lim.length, car.offset, start, gap - 0.01, n=4001)


def test_arcs_against_the_closed_form_limit_over_random_vehicles():
    """Where the closed form's assumptions hold (R ≥ W/2, Wp ≤ R + W/2) and the offset is well clear of the
    parked line (the first arc long enough), the two-arc gap is the one-move limit."""
    rng = np.random.default_rng(7)
    n = 80
    L, TF, TB = rng.uniform(0.5, 6.0, n), rng.uniform(0.1, 1.5, n), rng.uniform(0.1, 2.0, n)
    W, phi = rng.uniform(0.5, 2.6, n), np.radians(rng.uniform(25.0, 50.0, n))
    Wp, c = W * rng.uniform(0.5, 1.5, n), rng.choice([0.0, 0.05, 0.2], n)
    R = L / np.tan(phi)
    Y = np.maximum(Wp + c + 0.3 * (2 * R - Wp - c), 1.6 * R)  # well past the first arc's contact
    keep = (R >= W / 2) & (Wp <= R + W / 2) & (Y < 1.95 * R) & (Y > Wp + c)
    assert keep.sum() > 30
    out = limits_arrays("arcs", wheelbase=L[keep], front_overhang=TF[keep], rear_overhang=TB[keep], width=W[keep],
                        max_steer=phi[keep], parked_width=Wp[keep], offset=Y[keep], clearance=c[keep])
    np.testing.assert_allclose(out["gap_min"], out["one_move_limit"], atol=1e-3)


def test_arcs_too_small_an_offset_says_so_and_gives_the_offset_that_reaches_the_limit():
    v = Vehicle("long", 1.586, 0.286, 2.3656, 0.488, 29.55, 2.4)
    parked = Vehicle("wide", 2.327, 0.6, 2.4, 0.8, 40, 2.4)
    plan = plan_park(v, 7.0, curve="arcs", clearance=0.05, parked=parked)
    assert plan.chosen.gap_min > plan.chosen.one_move_limit + 0.1
    assert "too small for the first arc to clear car 1" in plan.reason
    needed = float(plan.reason.split("an offset of ")[1].split(" m")[0])
    assert needed > 2.4
    (at,) = curve_limits(v, "arcs", clearance=0.05, parked=parked, offset=needed + 0.002)
    assert at.gap_min == pytest.approx(at.one_move_limit, abs=1e-3)
    (below,) = curve_limits(v, "arcs", clearance=0.05, parked=parked, offset=needed - 0.02)
    assert below.gap_min > below.one_move_limit + 1e-3


def test_arcs_trajectory_has_three_standstill_phases_and_reverses_the_steering_in_the_middle():
    car = resolve_vehicle("car")
    plan = plan_park(car, 5.3, curve="arcs", clearance=0.0)
    traj = plan_trajectory(plan.route, car, speed=1.0, accel=0.5, steer_rate=math.radians(30))
    assert traj.standstill_phases == 3
    still = traj.gear == 0
    steer = np.degrees(traj.steer[still])
    # set at the start, reversed at the inflection, straightened at the end
    np.testing.assert_allclose(steer, [0.0, -40.0, -40.0, 40.0, 40.0, 0.0], atol=1e-6)
    middle = np.nonzero(still)[0][2]
    assert traj.x[middle] == pytest.approx(plan.length / 2, abs=1e-9)
    assert not traj.steer_jumps  # nothing changes while moving
    moving = traj.gear != 0
    assert np.abs(np.degrees(traj.steer[moving])).max() == pytest.approx(40.0, abs=1e-6)


@pytest.mark.parametrize("argv,word", [
    (["path", "--curve", "arcs", "--length", "2"], "2.400 m"),
    (["park", "--gap", "6", "--curve", "arcs", "--length", "2"], "2.400 m"),
    (["park", "--gap", "6", "--curve", "arcs", "--offset", "6"], "5.720 m"),
    (["moveoff", "--curve", "arcs", "--offset", "6"], "5.720 m"),
    (["path", "--curve", "arcs", "--offset", "6"], "5.720 m"),
])
def test_arcs_outside_their_family_is_bad_input_in_one_line(ffplan, argv, word):
    """Two arcs exist only for X > Y (each turning less than 90°) and Y < 2 R_min."""
    run = ffplan(*argv)
    assert run.code == 2
    assert len(run.err.strip().splitlines()) == 1 and word in run.err and "arcs" in run.err


def test_batch_rows_of_arcs_outside_their_family_are_error_rows_like_the_cli(ffplan, tmp_path):
    (tmp_path / "jobs.csv").write_text("command,vehicle,curve,gap,offset,length\npark,car,arcs,6,6,\n"
                                       "moveoff,car,arcs,,6,\npark,car,arcs,6,2.4,\npark,car,arcs,6,2.4,2\n")
    run = ffplan("batch", "jobs.csv", "--jobs", "1")
    assert "Warning" not in run.err
    header = run.out.splitlines()[0].split(",")
    import csv
    import io

    rows = list(csv.DictReader(io.StringIO(run.out)))
    assert [r["status"] for r in rows] == ["error", "error", "ok", "error"]
    assert "column 'offset'" in rows[0]["error"] and "2·R_min = 5.720 m" in rows[0]["error"]
    assert "column 'offset'" in rows[1]["error"]
    assert "column 'length'" in rows[3]["error"]
    assert "status" in header
    # the same message as the command line's exit 2
    cli = ffplan("park", "--gap", "6", "--curve", "arcs", "--offset", "6")
    assert cli.code == 2 and "2·R_min = 5.720 m" in cli.err

"""Lane change (§4.4): X from the speed, the limits met exactly at X and broken just below it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ffplan.curves import ParallelTransfer, get_curve
from ffplan.manoeuvres.lanechange import plan_lanechange, transfer_length_in_motion
from ffplan.profiles import resolve_vehicle
from ffplan.vehicle import Vehicle
from test_trajectory import integrate

CAR = resolve_vehicle("car")
RATE = math.radians(30.0)


def dense_peaks(curve: str, length: float, offset: float, wheelbase: float) -> tuple[float, float]:
    """(max |κ|, max |dφ/ds|) by brute force on a fine grid, from y', y'' of the curve, in its own frame."""
    transfer = ParallelTransfer(get_curve(curve), length, offset)
    x = np.linspace(0.0, length, 200_001)
    d1, d2 = transfer.dy(x), transfer.d2y(x)
    kappa = d2 / (1 + d1**2) ** 1.5
    # dφ/ds by finite differences of φ = atan(Lκ) over arc length: independent of the route's formula
    phi = np.arctan(wheelbase * kappa)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(transfer.y(x))))])
    return float(np.abs(kappa).max()), float(np.abs(np.diff(phi) / np.diff(s)).max())


def test_at_high_speed_the_lateral_acceleration_sets_x_and_is_exactly_at_the_limit():
    speed, a = 25.0, 2.0
    plan = plan_lanechange(CAR, speed=speed, max_lat_accel=a)
    x = plan.choice.length
    assert plan.choice.governed_by == "lateral acceleration"
    kappa, _ = dense_peaks("quintic", x, 3.5, CAR.wheelbase)
    assert speed**2 * kappa == pytest.approx(a, rel=1e-6)
    shorter, _ = dense_peaks("quintic", 0.99 * x, 3.5, CAR.wheelbase)
    assert speed**2 * shorter > a * 1.01
    assert plan.trajectory.summary()["peak_lateral_accel"] == pytest.approx(a, rel=1e-4)
    assert plan.feasible and plan.reason == ""


def test_at_low_speed_the_steering_limit_sets_x():
    plan = plan_lanechange(CAR, speed=2.0)
    x = plan.choice.length
    assert plan.choice.governed_by == "steering limit"
    kappa, _ = dense_peaks("quintic", x, 3.5, CAR.wheelbase)
    assert math.degrees(math.atan(CAR.wheelbase * kappa)) == pytest.approx(15.0, rel=1e-6)
    shorter, _ = dense_peaks("quintic", 0.99 * x, 3.5, CAR.wheelbase)
    assert math.degrees(math.atan(CAR.wheelbase * shorter)) > 15.0
    assert plan.peak_steer_deg == pytest.approx(15.0, rel=1e-9)


def test_the_steering_rate_limit_can_set_x_and_then_is_met_without_slowing():
    plan = plan_lanechange(CAR, speed=5.0, steer_rate=RATE)
    choice = plan.choice
    assert choice.governed_by == "steering rate"
    _, rate = dense_peaks("quintic", choice.length, 3.5, CAR.wheelbase)
    assert 5.0 * rate == pytest.approx(RATE, rel=1e-4)  # finite differences at the peak (the start)
    _, faster = dense_peaks("quintic", 0.99 * choice.length, 3.5, CAR.wheelbase)
    assert 5.0 * faster > RATE
    summary = plan.trajectory.summary()
    assert not summary["slowed_for_steer_rate"]
    assert summary["peak_steer_rate_deg_s"] == pytest.approx(30.0, rel=1e-6)
    assert summary["duration"] == pytest.approx(plan.route.length / 5.0, rel=1e-9)


def test_x_grows_with_speed_in_proportion_once_the_lateral_limit_governs():
    lengths = [plan_lanechange(CAR, speed=v).choice.length for v in (5.0, 10.0, 20.0, 40.0)]
    assert all(b > a for a, b in zip(lengths, lengths[1:]))  # the paper's "smaller X at higher speed" is backwards
    assert lengths[3] / lengths[2] == pytest.approx(2.0, rel=2e-3)  # κ ≤ a/v² and κ ∝ 1/X² for a flat curve


def test_boundary_conditions_and_the_speed_are_kept():
    plan = plan_lanechange(CAR, speed=20.0, lane_width=3.75)
    tr = plan.trajectory
    assert (tr.x[0], tr.y[0], tr.heading[0], tr.steer[0]) == (0.0, 0.0, 0.0, 0.0)
    assert tr.x[-1] == pytest.approx(plan.choice.length) and tr.y[-1] == pytest.approx(3.75)
    assert tr.heading[-1] == pytest.approx(0.0, abs=1e-12) and tr.steer[-1] == pytest.approx(0.0, abs=1e-12)
    assert np.all(tr.speed == 20.0) and tr.standstill_phases == 0
    assert plan.as_dict()["duration"] == pytest.approx(plan.route.length / 20.0)


@pytest.mark.parametrize("name", ["car", "truck", "robot"])
def test_integrating_the_inputs_of_a_lane_change_in_motion(name):
    vehicle = resolve_vehicle(name)
    plan = plan_lanechange(vehicle, speed=20.0, accel=0.5, steer_rate=RATE)
    states = integrate(plan.trajectory, vehicle.wheelbase)
    end = plan.route.end_pose
    assert math.hypot(states[-1, 0] - end.x, states[-1, 1] - end.y) < 0.01


@pytest.mark.parametrize("curve,g2_at_0", [("cubic", 6.0), ("cosine", math.pi**2 / 2)])
def test_curves_with_a_steering_jump_cannot_be_driven_in_motion(curve, g2_at_0):
    plan = plan_lanechange(CAR, speed=25.0, curve=curve)
    x = plan.choice.length
    jump = math.degrees(math.atan(CAR.wheelbase * 3.5 * g2_at_0 / x**2))  # φ = atan(L·y''(0)), y' = 0 there
    assert not plan.feasible
    assert f"{jump:.2f}°" in plan.reason and "standstill" in plan.reason and "quintic" in plan.reason
    assert plan.end_steer_jump_deg == pytest.approx(jump)
    assert plan.trajectory.summary()["steer_jump_in_motion_deg"] == pytest.approx(jump)


def test_the_steering_limit_is_capped_by_the_vehicles_own():
    stiff = Vehicle("stiff", 1.8, 0.7, 2.6, 0.8, 10.0, 3.5)
    choice = transfer_length_in_motion("quintic", stiff, offset=3.5, speed=2.0, max_lat_accel=None, max_steer_deg=15.0)
    assert choice.steer_limit_deg == 10.0
    kappa, _ = dense_peaks("quintic", choice.length, 3.5, stiff.wheelbase)
    assert math.degrees(math.atan(stiff.wheelbase * kappa)) == pytest.approx(10.0, rel=1e-6)


def test_no_lateral_limit_gives_the_steering_x_min():
    from ffplan.steering import x_min

    plan = plan_lanechange(CAR, speed=30.0, max_lat_accel=None)
    assert plan.choice.x_lat_accel is None
    assert plan.choice.length == pytest.approx(x_min("quintic", wheelbase=2.4, offset=3.5, max_steer_deg=15).x_min)

"""Lateral shift in a parking lot (§4.4, Fig. 14): the split, the space it needs, the shortfall."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ffplan.errors import FieldError
from ffplan.footprint import body_corners
from ffplan.manoeuvres.shift import plan_shift
from ffplan.profiles import resolve_vehicle
from ffplan.steering import x_min
from test_trajectory import integrate

CAR = resolve_vehicle("car")


def dense_reach(plan) -> tuple[float, float]:
    """How far the body goes beyond the front and rear bumpers at location 1, from dense route samples."""
    samples = plan.route.sample(plan.vehicle.wheelbase, step=0.0005)
    xs = body_corners(plan.vehicle, samples.x, samples.y, samples.heading)[..., 0]
    return xs.max() - plan.vehicle.front_reach, -plan.vehicle.rear_overhang - xs.min()


def peak_steer_dense(leg, wheelbase) -> float:
    samples = leg.sample(wheelbase, count=200_001)
    return math.degrees(np.abs(samples.steer).max())


def test_without_advance_the_offset_is_split_in_half_and_both_legs_are_at_the_limit():
    plan = plan_shift(CAR, offset=1.2, space_ahead=5.0)
    assert plan.feasible and plan.chosen.strategy == "forward-reverse"
    half = x_min("quintic", wheelbase=2.4, offset=0.6, max_steer_deg=40).x_min
    x3, y3 = plan.chosen.intermediate
    assert (x3, y3) == (pytest.approx(half, rel=1e-9), pytest.approx(0.6, rel=1e-9))
    for leg in plan.route.legs:
        assert peak_steer_dense(leg, CAR.wheelbase) == pytest.approx(40.0, abs=1e-6)
    a, b = plan.route.start_pose, plan.route.end_pose
    assert (a.x, a.y, a.heading_deg) == (0.0, 0.0, 0.0)
    assert (b.x, b.y, b.heading_deg) == (pytest.approx(0.0, abs=1e-12), pytest.approx(1.2), pytest.approx(0.0, abs=1e-9))
    assert [leg.reverse for leg in plan.route.legs] == [False, True]


def test_the_space_needed_is_the_footprints_reach_and_the_threshold_is_exact():
    plan = plan_shift(CAR, offset=1.2, space_ahead=10.0, curve="cosine")
    ahead, behind = dense_reach(plan)
    assert plan.chosen.needed_ahead == pytest.approx(ahead, abs=1e-6)
    assert plan.chosen.needed_behind == pytest.approx(max(behind, 0.0), abs=1e-6)
    need = plan.chosen.needed_ahead
    assert plan_shift(CAR, offset=1.2, space_ahead=need, curve="cosine").feasible
    short = plan_shift(CAR, offset=1.2, space_ahead=need - 0.01, curve="cosine")
    assert not short.feasible
    assert f"space ahead {need - 0.01:.2f} m is 0.01 m short of the {need:.2f} m needed" in short.reason
    assert "space behind 0.00 m is" in short.reason  # the other order does not fit either


def test_reverse_first_where_the_space_is_behind():
    plan = plan_shift(CAR, offset=-1.0, space_ahead=0.3, space_behind=4.0)
    assert plan.feasible and plan.chosen.strategy == "reverse-forward"
    x3, y3 = plan.chosen.intermediate
    assert x3 < 0 and y3 == pytest.approx(-0.5)
    ahead, behind = dense_reach(plan)
    assert behind == pytest.approx(plan.chosen.needed_behind, abs=1e-6) and behind <= 4.0
    assert ahead <= 0.3 + 1e-9


def test_an_advance_makes_the_legs_asymmetric_both_at_the_limit():
    advance = 2.0
    plan = plan_shift(CAR, offset=2.4, space_ahead=10.0, advance=advance)
    first, second = plan.route.legs
    assert first.shape.length - second.shape.length == pytest.approx(advance, rel=1e-9)
    assert first.shape.offset != pytest.approx(second.shape.offset)
    for leg in (first, second):
        assert peak_steer_dense(leg, CAR.wheelbase) == pytest.approx(40.0, abs=1e-5)
    end = plan.route.end_pose
    assert (end.x, end.y) == (pytest.approx(advance), pytest.approx(2.4))
    # an advance longer than one transfer's X_min needs no reverse at all
    single = plan_shift(CAR, offset=2.4, space_ahead=10.0, advance=7.0)
    assert single.chosen.strategy == "forward" and len(single.route.legs) == 1
    assert single.route.legs[0].shape.length == pytest.approx(7.0)


def test_a_shift_to_the_right_is_the_mirror_image():
    left = plan_shift(CAR, offset=1.5, space_ahead=6.0)
    right = plan_shift(CAR, offset=-1.5, space_ahead=6.0)
    a = left.route.sample(CAR.wheelbase, step=0.1)
    b = right.route.sample(CAR.wheelbase, step=0.1)
    assert np.allclose(a.x, b.x) and np.allclose(a.y, -b.y) and np.allclose(a.steer, -b.steer)
    assert left.chosen.needed_ahead == pytest.approx(right.chosen.needed_ahead)


@pytest.mark.parametrize("name", ["car", "truck", "robot"])
def test_the_inputs_drive_the_shift_with_a_stop_at_location_3(name):
    vehicle = resolve_vehicle(name)
    plan = plan_shift(vehicle, offset=1.0, space_ahead=20.0, accel=0.5, steer_rate=math.radians(30))
    tr = plan.trajectory
    assert tr.gear_changes == 1
    states = integrate(tr, vehicle.wheelbase)
    end = plan.route.end_pose
    assert math.hypot(states[-1, 0] - end.x, states[-1, 1] - end.y) < 0.01


def test_bad_offset_is_a_field_error():
    with pytest.raises(FieldError):
        plan_shift(CAR, offset=0.0, space_ahead=3.0)
    with pytest.raises(FieldError):
        plan_shift(CAR, offset=1.0, space_ahead=-1.0)

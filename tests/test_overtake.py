"""Obstacle avoidance and overtaking (§4.4, Fig. 13): mirror symmetry, clearance, start, straight."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from ffplan.footprint import Rect, body_corners, signed_distance
from ffplan.manoeuvres.overtake import plan_overtake
from ffplan.profiles import resolve_vehicle
from ffplan.steering import x_min

CAR = resolve_vehicle("car")
TRUCK = resolve_vehicle("truck")


def clearance_rows(plan, start_distance=None):
    """Signed distance between the body at each moving row and the obstacle where it is at that row's time."""
    tr = plan.trajectory
    d = plan.start_distance if start_distance is None else start_distance
    moving = tr.gear != 0
    t, x, y, h = tr.t[moving], tr.x[moving], tr.y[moving], tr.heading[moving]
    half = 0.5 * plan.obstacle_width
    obstacle = Rect("o", 0.0, plan.obstacle_length, -half, half)
    return signed_distance(body_corners(plan.vehicle, x - (d + plan.obstacle_speed * t), y, h), obstacle), t, x


def test_the_return_is_the_mirror_image_of_the_pull_out():
    plan = plan_overtake(CAR, obstacle_length=12.0, obstacle_speed=0.0, gap_ahead=10.0)
    out, back = plan.route.legs[0], plan.route.legs[-1]
    assert [leg.label for leg in plan.route.legs] == ["pull-out", "straight", "return"]
    x = plan.choice.length
    sigma = np.linspace(0.0, x, 101)
    a = out.sample(CAR.wheelbase, x_frame=sigma)
    b = back.sample(CAR.wheelbase, x_frame=sigma)
    y = plan.offset
    # the same distance along each: reflected in y = Y/2, heading and steering negated
    assert np.allclose(b.x - b.x[0], a.x - a.x[0], atol=1e-12)
    assert np.allclose(b.y, y - a.y, atol=1e-12)
    assert np.allclose(b.heading, -a.heading, atol=1e-12)
    assert np.allclose(b.steer, -a.steer, atol=1e-12)
    # and, as a path, the reflection of the pull-out in the vertical line through the middle of the straight
    middle = x + 0.5 * plan.straight_length
    mirrored = back.sample(CAR.wheelbase, x_frame=x - sigma)
    assert np.allclose(mirrored.x, 2 * middle - a.x, atol=1e-9)
    assert np.allclose(mirrored.y, a.y, atol=1e-12)
    # the steering inputs in time: the return replays the pull-out's with the sign changed
    tr = plan.trajectory
    leg1, leg3 = tr.leg == 0, tr.leg == 2
    assert np.all(tr.gear[leg1 | leg3] == 1)
    t1, t3 = tr.t[leg1] - tr.t[leg1][0], tr.t[leg3] - tr.t[leg3][0]
    assert np.allclose(np.interp(t1, t3, tr.steer_rate[leg3]), -tr.steer_rate[leg1], atol=1e-9)


@pytest.mark.parametrize("vehicle", [CAR, TRUCK], ids=["car", "truck"])
def test_the_clearance_is_kept_throughout_and_is_tight_at_the_start(vehicle):
    plan = plan_overtake(vehicle, obstacle_length=6.0, speed=8.0, clearance=0.5)
    assert plan.feasible
    clearance, _, _ = clearance_rows(plan)
    assert clearance.min() >= 0.5 - 1e-6
    assert clearance.min() <= 0.5 + 5e-3  # the start is the latest possible: the margin is touched
    assert plan.min_clearance == pytest.approx(0.5, abs=1e-6)
    # one centimetre later a start breaks the margin
    closer, _, _ = clearance_rows(plan, plan.start_distance - 0.01)
    assert closer.min() < 0.5 - 1e-3
    assert plan.as_dict()["start_gap"] == pytest.approx(plan.start_distance - vehicle.front_reach)


def test_a_stationary_obstacle_is_passed_and_the_return_waits_for_the_gap():
    gap = 3.0
    plan = plan_overtake(CAR, obstacle_length=4.5, speed=5.0, max_lat_accel=None, gap_ahead=gap)
    tr = plan.trajectory
    back = plan.route.legs[-1]
    i = int(np.argmax(tr.s >= tr.s[-1] - back.arc_length() - 1e-9))  # first row of the return
    rear_bumper = tr.x[i] - CAR.rear_overhang
    front_edge = plan.start_distance + plan.obstacle_length
    assert rear_bumper - front_edge >= gap - 1e-9
    assert plan.total_length == pytest.approx(2 * plan.choice.length + plan.straight_length)
    assert tr.x[-1] == pytest.approx(plan.total_length) and tr.y[-1] == pytest.approx(0.0, abs=1e-12)


def test_a_moving_obstacle_lengthens_the_straight_by_its_own_travel():
    v, vo, gap = 25.0, 20.0, 1.0
    moving = plan_overtake(TRUCK, obstacle_length=12.0, speed=v, obstacle_speed=vo, gap_ahead=gap)
    still = plan_overtake(TRUCK, obstacle_length=12.0, speed=v, obstacle_speed=0.0, gap_ahead=gap)
    assert moving.feasible and moving.straight_length > still.straight_length
    tr = moving.trajectory
    out, back = moving.route.legs[0], moving.route.legs[-1]
    i_end_out = int(np.argmax(tr.s >= out.arc_length() - 1e-9))
    i_return = int(np.argmax(tr.s >= tr.s[-1] - back.arc_length() - 1e-9))
    # the vehicle returns when its rear bumper is G past the obstacle's front, where the obstacle is then
    front_then = moving.start_distance + vo * tr.t[i_return] + moving.obstacle_length
    assert tr.x[i_return] - TRUCK.rear_overhang - front_then == pytest.approx(gap, abs=1e-6)
    # on the straight the vehicle gains only v − vo: the straight is its relative length plus the obstacle's travel
    time_on_straight = tr.t[i_return] - tr.t[i_end_out]
    assert moving.straight_length - moving.straight_relative == pytest.approx(vo * time_on_straight, rel=1e-6)
    assert moving.straight_relative == pytest.approx(moving.straight_length * (1 - vo / v), rel=1e-12)
    # the clearance, in the obstacle's frame, holds throughout
    clearance, _, _ = clearance_rows(moving)
    assert clearance.min() >= moving.clearance - 1e-6
    assert moving.as_dict()["obstacle_travel"] == pytest.approx(vo * tr.duration)


def test_the_paper_x_from_the_steering_limit_alone():
    plan = plan_overtake(CAR, obstacle_length=4.5, speed=3.0, max_lat_accel=None, max_steer_deg=15.0)
    assert plan.choice.length == pytest.approx(x_min("quintic", wheelbase=2.4, offset=3.5, max_steer_deg=15).x_min)
    assert plan.peak_steer_deg == pytest.approx(15.0, rel=1e-9)


def test_an_obstacle_not_slower_than_the_vehicle_is_infeasible():
    plan = plan_overtake(CAR, obstacle_length=4.5, speed=10.0, obstacle_speed=10.0)
    assert not plan.feasible
    assert "10 m/s is not below the vehicle's 10 m/s" in plan.reason
    assert plan.straight_length is None and plan.as_dict()["total_length"] is None


def test_an_offset_too_small_for_the_clearance_is_infeasible_with_the_offset_needed():
    plan = plan_overtake(CAR, obstacle_length=4.5, offset=2.0, clearance=0.5)
    gap = 2.0 - 1.6  # Y − (W + Wo)/2 with Wo = W
    assert not plan.feasible
    assert f"{gap:.2f} m beside the obstacle" in plan.reason and "at least 2.10 m" in plan.reason
    assert plan.min_clearance == pytest.approx(gap, abs=1e-6)  # laid out as close as it can get


def test_a_body_clear_of_the_obstacles_band_at_its_centre_is_still_checked_at_its_corners():
    # found by random testing: near the end of the pull-out the truck's rear corner, not its centre,
    # comes nearest to a short obstacle; the start must account for it
    plan = plan_overtake(TRUCK, obstacle_length=3.4771, offset=4.0476, speed=14.5113, clearance=1.00269,
                         gap_ahead=8.94)
    clearance, _, _ = clearance_rows(plan)
    assert clearance.min() >= 1.00269 - 1e-6
    assert plan.min_clearance == pytest.approx(1.00269, abs=1e-6)


@settings(max_examples=12)
@given(
    name=st.sampled_from(["car", "truck", "robot"]),
    length=st.floats(0.5, 20.0),
    width=st.floats(0.5, 3.0),
    offset=st.floats(3.0, 6.0),
    speed=st.floats(2.0, 40.0),
    share=st.sampled_from([0.0, 0.3, 0.9]),
    margin=st.floats(0.0, 0.5),
)
@pytest.mark.slow
def test_random_overtakes_keep_exactly_the_clearance(name, length, width, offset, speed, share, margin):
    vehicle = resolve_vehicle(name)
    plan = plan_overtake(vehicle, obstacle_length=length, obstacle_width=width, offset=offset, speed=speed,
                         obstacle_speed=share * speed, clearance=margin)
    assume(plan.feasible)
    clearance, _, _ = clearance_rows(plan)
    assert clearance.min() >= margin - 1e-6
    assert plan.min_clearance == pytest.approx(margin, abs=1e-6)  # tight: the latest start touches it


def test_the_return_keeps_the_clearance_when_the_obstacle_nearly_keeps_pace():
    # found by random testing: at 0.2 m/s relative speed the obstacle catches up during the return,
    # which then, not the gap ahead, decides where the return may begin
    robot = resolve_vehicle("robot")
    plan = plan_overtake(robot, obstacle_length=1.0, obstacle_width=1.0, offset=6.0, speed=2.0,
                         obstacle_speed=1.8, clearance=0.3)
    assert plan.feasible
    assert plan.return_gap > plan.gap_ahead  # the gap alone would have let it return earlier
    clearance, _, _ = clearance_rows(plan)
    tr = plan.trajectory
    on_return = tr.leg[tr.gear != 0] == len(plan.route.legs) - 1
    assert clearance.min() >= 0.3 - 1e-6
    assert clearance[on_return].min() == pytest.approx(0.3, abs=2e-3)  # touched on the return itself (rows 5 cm apart)

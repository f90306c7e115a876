"""Trajectories (eq. 7): speed profiles, standstill phases, and the inputs reproducing the path.

The central check integrates the kinematic model
    ẋ = u1 cos θ,  ẏ = u1 sin θ,  θ̇ = u1 tan φ / L,  φ̇ = u2
from the start configuration with the computed inputs (u1 = signed speed,
u2 = steering rate, both read from the rows and interpolated linearly in
time), by RK4, and compares the result with the planned path.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ffplan.curves import ParallelTransfer, get_curve
from ffplan.errors import FieldError
from ffplan.output import csv_text
from ffplan.profiles import resolve_vehicle
from ffplan.route import Leg, Route, Straight
from ffplan.steering import x_min_for
from ffplan.trajectory import COLUMNS, plan_trajectory
from ffplan.vehicle import Vehicle

VEHICLES = ("car", "truck", "robot")
RATE = math.radians(30.0)


def integrate(trajectory, wheelbase: float, substeps: int = 2) -> np.ndarray:
    """RK4 of (x, y, θ, φ) driven by the rows' u1 and u2, linear in t between rows; states at each row, (n, 4).

    Rows at the same time are instantaneous: an infinite rate there is a
    steering step, applied as the difference of the two rows' steering.
    """
    t, u1, u2, steer = trajectory.t, trajectory.speed, trajectory.steer_rate, trajectory.steer
    state = np.array([trajectory.x[0], trajectory.y[0], trajectory.heading[0], steer[0]])
    out = np.empty((t.size, 4))
    out[0] = state

    def f(q, a, b):
        return np.array([a * math.cos(q[2]), a * math.sin(q[2]), a * math.tan(q[3]) / wheelbase, b])

    for i in range(t.size - 1):
        dt = t[i + 1] - t[i]
        if dt <= 0.0:
            state = state.copy()
            state[3] += steer[i + 1] - steer[i]  # an instantaneous change (none with a finite rate limit)
        else:
            a0, a1 = u1[i], u1[i + 1]
            b0, b1 = (0.0, 0.0) if not np.isfinite(u2[i]) else (u2[i], u2[i + 1])
            h = dt / substeps
            for k in range(substeps):
                fa, fm, fb = k / substeps, (k + 0.5) / substeps, (k + 1) / substeps
                ua = (a0 + (a1 - a0) * fa, b0 + (b1 - b0) * fa)
                um = (a0 + (a1 - a0) * fm, b0 + (b1 - b0) * fm)
                ub = (a0 + (a1 - a0) * fb, b0 + (b1 - b0) * fb)
                k1 = f(state, *ua)
                k2 = f(state + 0.5 * h * k1, *um)
                k3 = f(state + 0.5 * h * k2, *um)
                k4 = f(state + h * k3, *ub)
                state = state + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        out[i + 1] = state
    return out


def _routes(vehicle: Vehicle) -> dict[str, Route]:
    """Routes exercising every kind of phase, for one vehicle."""
    y = vehicle.offset
    cubic = ParallelTransfer(get_curve("cubic"), x_min_for(vehicle, "cubic").x_min, y)
    quintic = ParallelTransfer(get_curve("quintic"), x_min_for(vehicle, "quintic").x_min, y)
    return {
        # reverse parking along the cubic at X_min: standstill steering at both ends (eq. 8)
        "cubic in reverse": Route([Leg(cubic, reverse=True)]),
        # forward quintic, gear change, reverse back along a cosine: Fig. 14 style
        "forward then reverse": Route(
            [
                Leg(quintic),
                Leg(ParallelTransfer(get_curve("cosine"), 1.2 * x_min_for(vehicle, "cosine").x_min, -0.5 * y),
                    origin=(quintic.length, y), angle=math.pi, reverse=True),
            ]
        ),
        # a transfer followed by a straight in the same gear (a join inside one segment)
        "transfer and straight": Route([Leg(quintic), Leg(Straight(2.0), origin=(quintic.length, y))]),
    }


@pytest.mark.parametrize("name", VEHICLES)
def test_integrating_the_inputs_reproduces_the_path(name):
    vehicle = resolve_vehicle(name)
    for label, route in _routes(vehicle).items():
        for accel, rate in ((0.5, RATE), (None, math.radians(10.0))):
            tr = plan_trajectory(route, vehicle, speed=1.0, accel=accel, steer_rate=rate)
            states = integrate(tr, vehicle.wheelbase)
            deviation = np.hypot(states[:, 0] - tr.x, states[:, 1] - tr.y)
            end = route.end_pose
            assert math.hypot(states[-1, 0] - end.x, states[-1, 1] - end.y) < 0.01, (name, label, accel)
            assert deviation.max() < 0.01, (name, label, accel, deviation.max())
            assert abs(states[-1, 2] - tr.heading[-1]) < 1e-3, (name, label)
            assert abs(states[-1, 3] - tr.steer[-1]) < math.radians(0.05), (name, label)
            assert tr.steer[-1] == 0.0 and tr.steer[0] == 0.0  # wheels straight before and after


def test_standstill_phases_turn_the_wheels_at_the_rate_limit():
    car = resolve_vehicle("car")
    x = 6.5
    route = Route([Leg(ParallelTransfer(get_curve("cubic"), x, car.offset), reverse=True)])
    tr = plan_trajectory(route, car, speed=1.0, accel=0.5, steer_rate=RATE)
    # eq. 22 read backwards: the cubic needs tan φ = 6LY/X² at both ends
    phi0 = math.atan(6 * car.wheelbase * car.offset / x**2)
    assert tr.standstill_phases == 2
    assert tr.standstill_time == pytest.approx(2 * phi0 / RATE, rel=1e-12)
    standstill = tr.gear == 0
    assert np.all(tr.speed[standstill] == 0.0)
    assert np.all(np.abs(tr.steer_rate[standstill][np.abs(tr.steer_rate[standstill]) > 0]) == pytest.approx(RATE))
    # reversing with the rear going left needs steering to the right first: φ = −atan(Lκ)
    assert tr.steer[standstill][1] == pytest.approx(-phi0)
    first_motion = int(np.argmax(tr.gear != 0))
    assert tr.t[first_motion] == pytest.approx(phi0 / RATE)
    # without a rate limit the same changes take no time
    instant = plan_trajectory(route, car, speed=1.0, accel=0.5, steer_rate=None)
    assert instant.standstill_time == 0.0 and instant.standstill_phases == 2
    assert tr.duration - instant.duration == pytest.approx(2 * phi0 / RATE, rel=1e-9)


def test_no_standstill_phase_is_timed_where_the_steering_is_continuous():
    car = resolve_vehicle("car")
    route = Route([Leg(ParallelTransfer(get_curve("quintic"), 7.0, car.offset))])
    tr = plan_trajectory(route, car, speed=1.0, accel=0.5, steer_rate=RATE)
    assert tr.standstill_time == 0.0
    assert tr.steer[0] == 0.0 and tr.steer[-1] == pytest.approx(0.0, abs=1e-12)


def test_trapezoidal_profile_on_a_straight_matches_the_closed_form():
    car = resolve_vehicle("car")
    v, a = 2.0, 0.5
    long, short = 20.0, 4.0
    for length in (long, short):
        tr = plan_trajectory(Route([Leg(Straight(length))]), car, speed=v, accel=a, step=0.01)
        if length >= v * v / a:  # trapezoid: accelerate, cruise, brake
            expected, peak = length / v + v / a, v
        else:  # triangle: never reaches the limit
            expected, peak = 2.0 * math.sqrt(length / a), math.sqrt(a * length)
        assert tr.duration == pytest.approx(expected, rel=1e-9)
        assert tr.summary()["peak_speed"] == pytest.approx(peak, rel=1e-4)
        assert tr.summary()["peak_accel"] == pytest.approx(a, rel=1e-6)
    # no acceleration limit: the speed limit throughout
    flat = plan_trajectory(Route([Leg(Straight(long))]), car, speed=v, accel=None)
    assert flat.duration == pytest.approx(long / v, rel=1e-12)


def test_limits_hold_on_every_row():
    car = resolve_vehicle("car")
    for route in _routes(car).values():
        tr = plan_trajectory(route, car, speed=1.5, accel=0.4, steer_rate=RATE)
        assert np.all(np.abs(tr.speed) <= 1.5 + 1e-12)
        finite = np.isfinite(tr.steer_rate)
        assert np.all(np.abs(tr.steer_rate[finite]) <= RATE * (1 + 1e-9))
        dt = np.diff(tr.t)
        moving = (tr.gear[1:] != 0) & (tr.gear[:-1] != 0) & (dt > 0)
        accel = np.abs(np.diff(np.abs(tr.speed)))[moving] / dt[moving]
        assert np.all(accel <= 0.4 * (1 + 1e-6))
        assert np.all(np.diff(tr.t) >= 0.0) and np.all(np.diff(tr.s) >= 0.0)


def test_the_vehicle_slows_only_past_the_steering_rate_threshold():
    car = resolve_vehicle("car")
    route = Route([Leg(ParallelTransfer(get_curve("quintic"), 7.0, car.offset))])
    free = plan_trajectory(route, car, speed=1.0, accel=None, steer_rate=None)
    needed = float(np.max(np.abs(free.steer_rate)))  # the steering rate at full speed
    above = plan_trajectory(route, car, speed=1.0, accel=None, steer_rate=needed * (1 + 1e-6))
    below = plan_trajectory(route, car, speed=1.0, accel=None, steer_rate=needed * 0.99)
    assert not above.slowed_for_steer_rate and above.time_added_for_steer_rate == 0.0
    assert above.duration == pytest.approx(free.duration, rel=1e-12)
    assert below.slowed_for_steer_rate and below.time_added_for_steer_rate > 0.0
    assert below.summary()["peak_steer_rate_deg_s"] == pytest.approx(math.degrees(needed * 0.99), rel=1e-9)
    assert below.summary()["peak_speed"] == 1.0  # slowed only where the steering changes fastest


def test_gear_change_passes_through_rest_and_signs_the_speed():
    car = resolve_vehicle("car")
    route = _routes(car)["forward then reverse"]
    tr = plan_trajectory(route, car, speed=1.0, accel=0.5, steer_rate=RATE)
    assert tr.gear_changes == 1
    names = tr.columns()["gear"]
    forward, reverse = np.flatnonzero(names == "forward"), np.flatnonzero(names == "reverse")
    assert forward.max() < reverse.min()
    between = names[forward.max() + 1 : reverse.min()]
    assert set(between) == {"standstill"}
    assert set(tr.leg[forward]) == {0} and set(tr.leg[reverse]) == {1}  # rows know their leg
    assert np.all(tr.speed[forward] >= 0) and np.all(tr.speed[reverse] <= 0) and tr.speed[reverse].min() < 0
    # the front keeps pointing +x while reversing along −x: heading is the front's, not the travel direction
    assert np.all(np.abs(np.degrees(tr.heading[reverse])) < 90.0)


def test_in_motion_ends_keep_their_speed_and_a_steering_jump_is_recorded():
    car = resolve_vehicle("car")
    x = 60.0
    cubic = Route([Leg(ParallelTransfer(get_curve("cubic"), x, 3.5))])
    tr = plan_trajectory(cubic, car, speed=20.0, start_speed=20.0, end_speed=20.0, steer_rate=RATE)
    assert tr.standstill_phases == 0
    assert tr.speed[0] == 20.0 and tr.speed[-1] == 20.0
    jump = math.degrees(math.atan(6 * car.wheelbase * 3.5 / x**2))
    assert [j.size_deg for j in tr.steer_jumps] == pytest.approx([jump, jump])
    assert tr.summary()["steer_jump_in_motion_deg"] == pytest.approx(jump)


def test_columns_and_csv_contract():
    car = resolve_vehicle("car")
    tr = plan_trajectory(_routes(car)["forward then reverse"], car, speed=1.0, accel=0.5, steer_rate=RATE)
    columns = tr.columns()
    assert tuple(columns) == COLUMNS == ("t", "s", "x", "y", "heading_deg", "steer_deg", "speed", "steer_rate_deg_s", "gear",
                                         "leg")
    assert set(columns["gear"]) == {"forward", "reverse", "standstill"}
    # the leg of each row: driving rows carry the label of the leg they sample, in the route's order
    labels = [leg.label or str(i + 1) for i, leg in enumerate(_routes(car)["forward then reverse"].legs)]
    driven = [label for label, gear in zip(columns["leg"], columns["gear"]) if gear != "standstill"]
    assert list(dict.fromkeys(driven)) == list(dict.fromkeys(labels))
    header = csv_text(columns).splitlines()[0]
    assert header == ",".join(COLUMNS)
    summary = tr.summary()
    for key in ("duration", "peak_speed", "peak_steer_rate_deg_s", "peak_lateral_accel", "standstill_time",
                "slowed_for_steer_rate"):
        assert key in summary
    moving = tr.gear != 0
    assert summary["peak_lateral_accel"] == pytest.approx(float(np.max(tr.speed[moving] ** 2 * np.abs(tr.curvature[moving]))))
    assert summary["duration"] == tr.t[-1]


@pytest.mark.parametrize(
    "kwargs,field",
    [
        ({"speed": 0.0}, "speed"),
        ({"speed": float("nan")}, "speed"),
        ({"speed": 1.0, "accel": -1.0}, "accel"),
        ({"speed": 1.0, "steer_rate": 0.0}, "steer_rate"),
        ({"speed": 1.0, "start_speed": 2.0}, "start_speed"),
        ({"speed": 1.0, "end_speed": -0.1}, "end_speed"),
    ],
)
def test_bad_limits_are_field_errors(kwargs, field):
    car = resolve_vehicle("car")
    with pytest.raises(FieldError) as info:
        plan_trajectory(Route([Leg(Straight(3.0))]), car, **kwargs)
    assert info.value.field == field


@given(
    wheelbase=st.floats(0.8, 7.0),
    ratio=st.floats(1.05, 3.0),
    speed=st.floats(0.3, 5.0),
    accel=st.floats(0.1, 3.0),
    rate_deg=st.floats(5.0, 90.0),
    curve=st.sampled_from(["quintic", "cubic", "cosine"]),
    reverse=st.booleans(),
)
def test_random_vehicles_keep_the_limits_and_reach_the_end(wheelbase, ratio, speed, accel, rate_deg, curve, reverse):
    vehicle = Vehicle("v", 1.8, 0.7, wheelbase, 0.8, 35.0, 2.0)
    x = ratio * x_min_for(vehicle, curve).x_min
    route = Route([Leg(ParallelTransfer(get_curve(curve), x, 2.0), reverse=reverse)])
    tr = plan_trajectory(route, vehicle, speed=speed, accel=accel, steer_rate=math.radians(rate_deg), step=0.1)
    assert np.all(np.abs(tr.speed) <= speed * (1 + 1e-12))
    assert np.all(np.abs(tr.steer_rate[np.isfinite(tr.steer_rate)]) <= math.radians(rate_deg) * (1 + 1e-9))
    assert tr.x[-1] == pytest.approx(x) and tr.y[-1] == pytest.approx(2.0)
    assert tr.speed[0] == 0.0 and tr.speed[-1] == 0.0
    assert np.all(np.diff(tr.t) >= 0)

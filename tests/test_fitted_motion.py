"""``fitted`` in motion: lane change and overtake fitted to their own limits, never longer than the quintic."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ffplan.curves import ParallelTransfer
from ffplan.manoeuvres.lanechange import plan_lanechange
from ffplan.manoeuvres.overtake import plan_overtake
from ffplan.manoeuvres.shift import plan_shift
from ffplan.profiles import resolve_vehicle

RATE = math.radians(30.0)


def _dense_limits(plan, vehicle, lane):
    """Peak |φ| and |dφ/ds| of the plan's transfer on 40001 points, dφ/ds by finite differences over s."""
    t = ParallelTransfer(plan.curve, plan.choice.length, lane)
    x = np.linspace(0.0, plan.choice.length, 40001)
    phi = np.arctan(vehicle.wheelbase * t.d2y(x) / (1.0 + t.dy(x) ** 2) ** 1.5)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(t.y(x))))])
    return np.abs(phi).max(), np.abs(np.diff(phi) / np.diff(s)).max()


@pytest.mark.slow
@pytest.mark.parametrize(("profile", "speed", "lane", "lat"), [("car", 10.0, 3.5, 2.0), ("car", 5.0, 3.0, None),
                                                               ("robot", 2.0, 2.0, 1.0), ("car", 25.0, 3.5, 3.0)])
def test_fitted_lane_change_is_never_longer_than_the_quintic_and_keeps_every_limit(profile, speed, lane, lat):
    v = resolve_vehicle(profile)
    args = dict(speed=speed, lane_width=lane, max_lat_accel=lat, steer_rate=RATE)
    quintic = plan_lanechange(v, curve="quintic", **args)
    fitted = plan_lanechange(v, curve="fitted", **args)
    assert fitted.feasible and fitted.curve.name == "fitted"
    assert fitted.choice.length <= quintic.choice.length
    steer, gradient = _dense_limits(fitted, v, lane)
    limit = math.radians(min(15.0, v.max_steer_deg))
    if lat is not None:
        limit = min(limit, math.atan(v.wheelbase * lat / speed**2))
    assert steer <= limit * (1 + 1e-6)
    assert gradient * speed <= RATE * (1 + 1e-4)  # the steering rate at speed


def test_fitted_lane_change_is_shorter_where_the_quintic_wastes_length():
    v = resolve_vehicle("car")
    quintic = plan_lanechange(v, curve="quintic", speed=10.0, steer_rate=RATE)
    fitted = plan_lanechange(v, curve="fitted", speed=10.0, steer_rate=RATE)
    assert fitted.choice.length < 0.95 * quintic.choice.length


@pytest.mark.slow
def test_fitted_overtake_is_never_longer_than_the_quintic(ffplan):
    v = resolve_vehicle("car")
    quintic = plan_overtake(v, obstacle_length=5.0, steer_rate=RATE)
    fitted = plan_overtake(v, obstacle_length=5.0, steer_rate=RATE, curve="fitted")
    assert fitted.feasible and fitted.choice.length <= quintic.choice.length
    run = ffplan("overtake", "--obstacle-length", "5", "--curve", "fitted", "--json")
    assert run.code == 0 and json.loads(run.out)["curve"] == "fitted"
    assert ffplan("overtake", "--obstacle-length", "5", "--curve", "cubic").code == 1


@pytest.mark.slow
def test_fitted_shift_needs_no_more_space_than_the_quintic():
    v = resolve_vehicle("car")
    quintic = plan_shift(v, offset=3.0, space_ahead=20.0, curve="quintic")
    fitted = plan_shift(v, offset=3.0, space_ahead=20.0, curve="fitted")
    assert fitted.feasible and fitted.chosen.needed_ahead <= quintic.chosen.needed_ahead


def test_connect_refuses_fitted_in_one_line(ffplan):
    run = ffplan("connect", "--from", "0,0,0", "--to", "5,1,0", "--curve", "fitted")
    assert run.code == 2 and len(run.err.strip().splitlines()) == 1 and "--curve" in run.err


def test_fitted_lane_change_is_deterministic(ffplan):
    first = ffplan("lanechange", "--speed", "10", "--curve", "fitted", "--json")
    second = ffplan("lanechange", "--speed", "10", "--curve", "fitted", "--json")
    assert first.code == 0 and first.out == second.out

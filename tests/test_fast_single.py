"""One answer fast (issue 12): the few-pose evaluations give the bits of the one-candidate-at-a-time ones,
and the limits kept between calls are the limits computed afresh."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from ffplan.footprint import Rect, _rect_box_by_corner, body_corners, rect_box_signed_distance, signed_distance
from ffplan.manoeuvres.geometry import TransferGeometry
from ffplan.manoeuvres.parking import limits as limits_module
from ffplan.manoeuvres.parking import plan_moveoff, plan_park
from ffplan.profiles import resolve_vehicle


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=float).view(np.int64)


def test_body_box_distance_by_corner_and_together_agree_bit_for_bit():
    rng = np.random.default_rng(7)
    for trial in range(200):
        R, M, K = (int(v) for v in rng.integers(1, 5, 3))
        heading = rng.uniform(-math.pi, math.pi, (R, M, 1))
        args = (rng.uniform(-3, 3, (R, M, 1)), rng.uniform(-3, 3, (R, M, 1)), np.cos(heading), np.sin(heading),
                rng.uniform(1, 4, (R, 1, 1)), rng.uniform(0.2, 1.5, (R, 1, 1)), rng.uniform(0.3, 1.2, (R, 1, 1)),
                rng.uniform(-5, 0, (R, 1, K)), rng.uniform(0, 5, (R, 1, K)), rng.uniform(-2, 0, (R, 1, K)),
                rng.uniform(0, 2, (R, 1, K)))
        if trial % 4 == 0:  # scalar body dimensions, as the multi-move planners pass them
            args = args[:4] + (2.5, 0.8, 0.8) + args[7:]
        together = rect_box_signed_distance(*args)
        assert together.shape == (R, M, K)
        assert np.array_equal(_bits(together), _bits(_rect_box_by_corner(*args)))


def test_body_box_distance_is_the_polygon_distance():
    """Apart, touching and overlapping, against the general separating-axis distance and by hand."""
    car = resolve_vehicle("car")
    front = car.wheelbase + car.front_overhang
    box = Rect("car1", -4.0, 0.0, 0.0, car.width)
    # rear bumper 0.5 m from the box; front bumper 0.3 m from it (reversed); turned; inside it; beside, far
    x = np.array([0.5 + car.rear_overhang, 0.3 + front, 2.0, -1.0, 3.4])
    y = np.array([0.5 * car.width, 0.5 * car.width, -1.0, 0.8, 4.0])
    heading = np.array([0.0, math.pi, 0.4, 0.1, -2.5])
    expected = signed_distance(body_corners(car, x, y, heading), box)
    got = rect_box_signed_distance(x, y, np.cos(heading), np.sin(heading), front, car.rear_overhang,
                                   0.5 * car.width, box.x_min, box.x_max, box.y_min, box.y_max)
    assert got == pytest.approx(expected, abs=1e-12)
    assert got[:2] == pytest.approx([0.5, 0.3], abs=1e-12)
    assert got[3] < 0.0 < got[2]


@pytest.mark.parametrize("clearance", [0.0, 0.05, 0.3])
def test_contact_profiles_together_and_one_at_a_time_agree_bit_for_bit(clearance):
    rng = np.random.default_rng(int(clearance * 100))
    R = 9
    codes = np.array([0, 1, 2] * 3)  # quintic, cubic, cosine rows mixed, as one park with curve auto
    W = rng.uniform(0.6, 2.6, R)
    geometry = TransferGeometry(codes, rng.uniform(3.0, 12.0, R), W * rng.uniform(1.05, 1.8, R),
                                rng.uniform(0.8, 6.5, R), rng.uniform(0.1, 1.5, R), rng.uniform(0.1, 2.0, R), W,
                                W * rng.uniform(0.7, 1.3, R))
    c = np.full(R, clearance)
    for u in (np.broadcast_to(np.linspace(0.0, 1.0, 32), (R, 32)), rng.random((R, 4)), rng.random((R, 1))):
        for which in ((True, True), (True, False), (False, True), (False, False)):
            fused = geometry._profiles(u, c, which)
            single = geometry._profiles_by_candidate(u, c, which)
            for a, b in zip(fused, single):
                assert (a is None) == (b is None)
                if a is not None:
                    assert a.shape == u.shape
                    assert np.array_equal(_bits(a), _bits(b))


def test_kept_limits_are_the_limits_computed_afresh():
    car = resolve_vehicle("car")
    limits_module._CACHE.clear()
    fresh = [plan_park(car, gap).as_dict() for gap in (5.3, 6.2, 9.0)]
    assert len(limits_module._CACHE) == 1  # the three gaps share one set of limits
    again = []
    for gap in (5.3, 6.2, 9.0):
        limits_module._CACHE.clear()
        again.append(plan_park(car, gap).as_dict())
    assert fresh == again
    assert fresh[0]["feasible"] is False and fresh[2]["feasible"] is True  # the gaps do matter


def test_a_changed_vehicle_or_clearance_is_not_answered_from_the_kept_limits():
    car = resolve_vehicle("car")
    plan_park(car, 6.2)
    longer = replace(car, wheelbase=car.wheelbase + 0.01)
    assert plan_park(longer, 6.2).gap_min > plan_park(car, 6.2).gap_min
    # 1 cm more clearance to each car: at least 2 cm more gap (more where the body turns near a car)
    assert plan_park(car, 6.2, clearance=0.06).gap_min - plan_park(car, 6.2).gap_min == pytest.approx(0.025, abs=5e-3)
    assert plan_moveoff(car, space_ahead=1.8).exit_gap_min != plan_moveoff(car, space_ahead=1.8, clearance=0.0).exit_gap_min


def test_writing_into_an_answer_does_not_change_the_kept_limits():
    car = resolve_vehicle("car")
    first = limits_module.limits_arrays("cosine", wheelbase=car.wheelbase, front_overhang=car.front_overhang,
                                        rear_overhang=car.rear_overhang, width=car.width, max_steer=car.max_steer,
                                        parked_width=car.width, offset=car.offset, clearance=0.05)
    expected = first["gap_min"].copy()
    first["gap_min"][:] = -1.0
    second = limits_module.limits_arrays("cosine", wheelbase=car.wheelbase, front_overhang=car.front_overhang,
                                         rear_overhang=car.rear_overhang, width=car.width, max_steer=car.max_steer,
                                         parked_width=car.width, offset=car.offset, clearance=0.05)
    assert np.array_equal(second["gap_min"], expected)


@pytest.mark.slow
def test_the_kept_limits_stay_bounded():
    car = resolve_vehicle("car")
    limits_module._CACHE.clear()
    for k in range(limits_module._CACHE_SIZE + 5):
        limits_module.limits_arrays("cubic", wheelbase=car.wheelbase, front_overhang=car.front_overhang,
                                    rear_overhang=car.rear_overhang, width=car.width, max_steer=car.max_steer,
                                    parked_width=car.width, offset=1.8 + 0.001 * k, clearance=0.05)
    assert len(limits_module._CACHE) == limits_module._CACHE_SIZE


def test_gentle_quintic_transfers_take_the_newton_route_with_the_bisections_bits():
    """Y·tan φ / L well below the table's old end (a lane change at speed: k1 near u0 = (3 − √3)/6)."""
    from ffplan.curves.paper import QUINTIC

    t = np.concatenate([np.geomspace(1e-7, 0.03, 3000), [0.0112]])  # 0.0112: the car at 25 m/s, 3.5 m
    newton = QUINTIC._k1_by_newton(t)
    vouched = ~np.isnan(newton)
    assert vouched.mean() > 0.9 and vouched[-1]
    assert np.array_equal(_bits(newton[vouched]), _bits(QUINTIC._k1_by_bisection(t[vouched])))


def test_golden_sections_looking_ahead_take_the_same_steps_bit_for_bit():
    """The lookahead evaluates each tree of k steps in one call; the points, values and answer are unchanged,
    with ties, NaN, flat stretches and any number of steps (including fewer than k)."""
    from ffplan.minimise import golden_minimise

    rng = np.random.default_rng(11)
    for trial in range(150):
        n = int(rng.integers(1, 12))
        centre, wobble = rng.normal(size=n), rng.uniform(0.5, 9.0, n)

        def func(u, trial=trial, centre=centre, wobble=wobble):
            col = (slice(None),) + (None,) * (u.ndim - 1)
            value = np.sin(wobble[col] * u) + (u - centre[col]) ** 2
            if trial % 5 == 0:
                value = np.round(value, 2)  # flat stretches: ties decide the steps
            if trial % 7 == 0:
                value = np.where(np.abs(u - 0.2) < 0.05, np.nan, value)
            return value

        lo = rng.uniform(-1.0, 0.0, n)
        hi = lo + rng.uniform(0.0, 2.0, n)
        steps = int(rng.integers(0, 35))
        plain = golden_minimise(func, lo, hi, steps)
        for depth in (1, 2, 3, 4, 5):
            ahead = golden_minimise(func, lo, hi, steps, lookahead=depth)
            for a, b in zip(plain, ahead):
                assert np.array_equal(_bits(a), _bits(b)), (trial, depth)


def test_the_clearance_search_looking_ahead_keeps_every_answer(monkeypatch):
    from ffplan.manoeuvres.parking import rows as rows_module

    car = resolve_vehicle("car")
    cases = [dict(gap=g, clearance=c) for g in (5.6, 6.2, 7.5) for c in (0.0, 0.05)]
    ahead = [plan_park(car, **case).as_dict() for case in cases]
    ahead += [plan_moveoff(car, space_ahead=s, curve="auto").as_dict() for s in (1.2, 1.8)]
    monkeypatch.setattr(rows_module, "lookahead_depth", lambda size: 0)
    limits_module._CACHE.clear()
    plain = [plan_park(car, **case).as_dict() for case in cases]
    plain += [plan_moveoff(car, space_ahead=s, curve="auto").as_dict() for s in (1.2, 1.8)]
    assert repr(ahead) == repr(plain)


def test_searches_along_a_leg_looking_ahead_keep_every_answer(monkeypatch):
    """minimize_along (lane change, overtake, shift, connect) with and without the lookahead: the same plans."""
    import ffplan
    from ffplan import minimise

    def answers():
        return repr([
            ffplan.lanechange("car", speed=25.0).as_dict(),
            ffplan.lanechange("truck", speed=12.0, curve="cosine").as_dict(),
            ffplan.overtake("car", obstacle_length=4.5).as_dict(),
            ffplan.shift("car", offset=0.5, space_ahead=1.0, space_behind=1.0).as_dict(),
            ffplan.connect("car", start=(0.0, 0.0, 0.0), goal=(6.0, 2.0, 0.0)).as_dict(),
        ])

    ahead = answers()
    monkeypatch.setattr(minimise, "lookahead_depth", lambda size: 0)
    assert answers() == ahead

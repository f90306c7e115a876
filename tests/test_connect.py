"""Between any two configurations (§3.1-3.2): boundary conditions in the scene, the chord frame, the limits."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ffplan.errors import FieldError
from ffplan.manoeuvres.connect import Configuration, cubic_through, plan_connect, quintic_through
from ffplan.profiles import resolve_vehicle
from test_trajectory import integrate

CAR = resolve_vehicle("car")
C = Configuration.parse


def ends_by_finite_differences(leg, wheelbase: float, h: float = 1e-4):
    """Scene (x, y, travel direction, steering) at both ends, from the path's points alone (three-point circles)."""
    shape = leg.shape
    out = []
    for x0, sign in ((shape.x_start, 1.0), (shape.x_end, -1.0)):
        xf = np.array([x0, x0 + sign * h, x0 + 2 * sign * h])
        px, py = leg.to_scene(xf, shape.y(xf))
        p = np.stack([px, py], axis=1)
        d1 = (-3 * p[0] + 4 * p[1] - p[2]) / (2 * h) * sign  # one-sided derivative along the travel direction
        d2 = (p[0] - 2 * p[1] + p[2]) / h**2
        travel = math.atan2(d1[1], d1[0])
        kappa = (d1[0] * d2[1] - d1[1] * d2[0]) / np.hypot(*d1) ** 3  # eq. 4, parametric form
        out.append((px[0], py[0], travel, math.atan(wheelbase * kappa)))
    return out


def wrapped(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


@pytest.mark.parametrize(
    "start,goal,reverse",
    [
        ("1,2,30,5", "13,6,-10,-3", False),
        ("1,2,30,5", "-9,-2,-10,-3", True),
        ("3,4,100,-4", "3,14,80,6", False),  # x_i = x_f in the scene: the singularity of §3.1, gone in the chord frame
        ("0,0,-170,10", "-12,-1,175,0", False),
    ],
)
def test_quintic_meets_position_heading_and_steering_in_the_scene(start, goal, reverse):
    a, b = C(start), C(goal)
    plan = plan_connect(CAR, start=a, goal=b, reverse=reverse)
    assert plan.curve == "quintic" and len(plan.legs) == 1
    leg = plan.legs[0].leg
    first, last = ends_by_finite_differences(leg, CAR.wheelbase)
    for (x, y, travel, steer), config in ((first, a), (last, b)):
        assert (x, y) == (pytest.approx(config.x, abs=1e-9), pytest.approx(config.y, abs=1e-9))
        heading = travel + (math.pi if reverse else 0.0)  # the front points against the travel in reverse
        assert wrapped(heading - config.heading) == pytest.approx(0.0, abs=1e-6)
        # φ = ±atan(Lκ): κ here is w.r.t. the direction of travel; reversing flips the sign (route docstring)
        assert (-steer if reverse else steer) == pytest.approx(config.steer, abs=1e-4)
    tr = plan.trajectory
    assert tr.steer[0] == pytest.approx(a.steer) and tr.steer[-1] == pytest.approx(b.steer)
    assert tr.standstill_time == pytest.approx(0.0, abs=1e-9)  # continuous steering: nothing to set at rest


def test_cubic_meets_position_and_heading_and_sets_the_steering_at_standstill():
    a, b = C("0,0,0"), C("10,2,15")
    plan = plan_connect(CAR, start=a, goal=b, steer_rate=math.radians(30))
    assert plan.curve == "cubic"
    leg = plan.legs[0].leg
    first, last = ends_by_finite_differences(leg, CAR.wheelbase)
    for (x, y, travel, _), config in ((first, a), (last, b)):
        assert (x, y) == (pytest.approx(config.x, abs=1e-9), pytest.approx(config.y, abs=1e-9))
        assert wrapped(travel - config.heading) == pytest.approx(0.0, abs=1e-6)
    tr = plan.trajectory
    needed = abs(plan.legs[0].start_steer) + abs(plan.legs[0].end_steer)
    assert tr.standstill_time == pytest.approx(needed / math.radians(30), rel=1e-9)
    assert tr.steer[0] == 0.0 and tr.steer[-1] == 0.0  # from and back to straight wheels


def test_the_fits_are_the_papers_equations():
    # eq. 9-10 in metres: y = Σ c_j x^j with C = T⁻¹A, here checked against its own conditions
    q = quintic_through(7.0, 0.3, -0.2, 0.1, -0.4, 0.05, -0.02)
    x = np.array([0.0, 7.0])
    c = q.coefficients
    poly = np.polynomial.polynomial
    assert np.allclose(poly.polyval(x, c), [0.3, -0.2])
    assert np.allclose(poly.polyval(x, poly.polyder(c)), [0.1, -0.4])
    assert np.allclose(poly.polyval(x, poly.polyder(c, 2)), [0.05, -0.02])
    # eq. 11, evaluated as printed with c = 1/(x_f − x_i)
    xi, xf = 0.0, 5.0
    k = 1.0 / (xf - xi)
    yi, yf, si, sf = 0.4, 1.1, 0.3, -0.2
    xs = np.linspace(xi, xf, 11)
    printed = (yi * k**2 * (xs - xf) ** 2 * (1 + 2 * k * (xs - xi)) + yf * k**2 * (xs - xi) ** 2 * (1 - 2 * k * (xs - xf))
               + si * k**2 * (xs - xi) * (xs - xf) ** 2 + sf * k**2 * (xs - xi) ** 2 * (xs - xf))
    assert np.allclose(cubic_through(xf, yi, yf, si, sf).y(xs), printed, atol=1e-12)


def test_a_heading_at_90_degrees_or_more_from_the_chord_has_no_path_y_of_x():
    just_below = plan_connect(CAR, start=C("0,0,89.9"), goal=C("10,0,0"))
    assert just_below.legs  # representable (whether the steering suffices is another matter)
    at = plan_connect(CAR, start=C("0,0,90"), goal=C("10,0,0"))
    beyond = plan_connect(CAR, start=C("0,0,0"), goal=C("-10,-2,0"))
    for plan in (at, beyond):
        assert not plan.feasible and not plan.legs and plan.trajectory is None
        assert "cannot turn through 90° or more" in plan.reason
    assert "168.7° from the chord" in beyond.reason and "--reverse" in beyond.reason
    assert plan_connect(CAR, start=C("0,0,0"), goal=C("-10,-2,0"), reverse=True).feasible


def test_too_much_steering_is_reported_in_numbers():
    plan = plan_connect(CAR, start=C("0,0,0"), goal=C("3,0,80"))
    assert not plan.feasible and plan.legs
    leg = plan.legs[0].leg
    dense = leg.sample(CAR.wheelbase, count=200_001)
    peak = math.degrees(np.abs(dense.steer).max())
    assert plan.legs[0].peak_steer == pytest.approx(math.radians(peak), rel=1e-6)
    assert f"needs {peak:.2f}° of steering" in plan.reason and "limit of car is 40°" in plan.reason
    # not drivable at any speed: no trajectory, and its figures are null
    assert plan.trajectory is None and plan.as_dict()["duration"] is None


def test_near_a_half_turn_on_the_spot_two_legs_are_refused_rather_than_absurd():
    plan = plan_connect(CAR, start=C("0.6,1.08,5.6,20.5"), goal=C("0.6,1.08,-165,-2"))
    assert not plan.feasible and not plan.legs
    assert "plan it in more legs" in plan.reason and "85.3° from its chord" in plan.reason


@pytest.mark.parametrize("reverse", [False, True])
def test_coinciding_positions_go_through_a_transitional_configuration(reverse):
    a = C("2,1,10")
    b = C("2,1,70")
    plan = plan_connect(CAR, start=a, goal=b, reverse=reverse, steer_rate=math.radians(30))
    assert plan.feasible and plan.transitional is not None and len(plan.legs) == 2
    t = plan.transitional
    assert t.heading_deg == pytest.approx(40.0)  # on the bisector of the two headings
    first, second = (c.leg for c in plan.legs)
    assert first.reverse == reverse and second.reverse == (not reverse)
    end = plan.route.end_pose
    assert (end.x, end.y, end.heading_deg) == (pytest.approx(2.0, abs=1e-9), pytest.approx(1.0, abs=1e-9),
                                               pytest.approx(70.0))
    # the shortest excursion: the steering limit is reached, and is not exceeded
    assert max(c.peak_steer for c in plan.legs) == pytest.approx(CAR.max_steer, rel=1e-6)
    assert plan.trajectory.gear_changes == 1
    half_turn = plan_connect(CAR, start=C("0,0,0"), goal=C("0,0,180"))
    assert not half_turn.feasible and "180" in half_turn.reason


def test_nothing_to_drive_when_start_and_goal_are_the_same():
    plan = plan_connect(CAR, start=C("1,1,30,0"), goal=C("1,1,30,20"), steer_rate=math.radians(20))
    assert plan.feasible and not plan.legs
    assert plan.summary["duration"] == pytest.approx(1.0)  # 20° at 20°/s, at standstill
    assert plan.as_dict()["driven_distance"] == 0.0


@pytest.mark.parametrize("name", ["car", "truck", "robot"])
def test_the_inputs_drive_from_start_to_goal(name):
    vehicle = resolve_vehicle(name)
    span = 3 * vehicle.length
    plan = plan_connect(vehicle, start=C("0,0,20,5"), goal=C(f"{span},{0.2 * span},-15,-5"),
                        accel=0.5, steer_rate=math.radians(30))
    assert plan.feasible
    states = integrate(plan.trajectory, vehicle.wheelbase)
    end = plan.route.end_pose
    assert math.hypot(states[-1, 0] - end.x, states[-1, 1] - end.y) < 0.01
    assert states[-1, 3] == pytest.approx(math.radians(-5), abs=math.radians(0.05))


def test_input_errors():
    with pytest.raises(FieldError, match="for both configurations"):
        plan_connect(CAR, start=C("0,0,0,5"), goal=C("10,0,0"))
    with pytest.raises(FieldError, match="exceeds the car's steering limit 40"):
        plan_connect(CAR, start=C("0,0,0,45"), goal=C("10,0,0,0"))
    for text, needle in (("1,2", "expected X,Y,HEADING_DEG"), ("1,a,3", "Y must be a number"),
                         ("1,2,nan", "HEADING_DEG must be finite"), ("1,2,3,95", "between -90 and 90"),
                         ("1,2,3,4,5", "expected")):
        with pytest.raises(FieldError, match=needle):
            C(text)

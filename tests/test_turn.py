"""Turning round between two kerbs: sound plans by an independent integration and polygon check."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from typer.testing import CliRunner

from ffplan.cli import app
from ffplan.manoeuvres.turn import plan_turn, smallest_road
from ffplan.profiles import resolve_vehicle
from test_tight import _body, _integrate


def _check(answer: dict, vehicle, clearance: float) -> None:
    dims = {"L": vehicle.wheelbase, "TF": vehicle.front_overhang, "TB": vehicle.rear_overhang, "W": vehicle.width}
    width = answer["road_width"]
    pose = None
    for leg in answer["legs"]:
        start = leg["start"] if pose is None else {"x": pose[0], "y": pose[1], "heading_deg": math.degrees(pose[2])}
        poses = _integrate(start, leg["gear"], leg["start"]["steer_deg"], leg["length"], vehicle.wheelbase,
                           max(20, int(leg["length"] / 0.002)))
        y = _body(dims, poses)[..., 1]
        assert float(y.min()) >= clearance - 1e-6 and float(y.max()) <= width - clearance + 1e-6
        pose = poses[-1]
    assert abs((math.degrees(pose[2]) % 360.0) - 180.0) < 0.5  # turned round


@pytest.mark.parametrize(("width", "moves"), [(9.0, 1), (6.0, 3), (5.0, 5)])
def test_turns_are_sound_and_take_the_expected_moves(width, moves):
    car = resolve_vehicle("car")
    plan = plan_turn(car, width)
    assert plan.feasible and plan.moves == moves
    _check(plan.as_dict(), car, 0.0)


def test_narrowest_roads_meet_the_targets():
    car = resolve_vehicle("car")
    one, three = smallest_road(car, 1, tol=1e-2), smallest_road(car, 3, tol=1e-2)
    assert one <= 8.50 and three <= 5.45 and three < one
    assert not plan_turn(car, one - 0.02, max_moves=1).feasible


def test_turn_with_clearance_keeps_it():
    car = resolve_vehicle("car")
    plan = plan_turn(car, 6.0, clearance=0.1)
    assert plan.feasible
    _check(plan.as_dict(), car, 0.1)


def test_cli_turn_exit_codes():
    runner = CliRunner()
    ok = runner.invoke(app, ["turn", "--road-width", "6", "--json"])
    assert ok.exit_code == 0 and json.loads(ok.stdout)["moves"] == 3
    no = runner.invoke(app, ["turn", "--road-width", "4", "--max-moves", "3"])
    assert no.exit_code == 1 and "tried 3 moves" in no.stderr
    bad = runner.invoke(app, ["turn", "--road-width", "-1"])
    assert bad.exit_code == 2 and "--road-width" in bad.stderr


def test_turn_is_a_manoeuvre_of_the_library_like_the_others():
    import ffplan
    from ffplan.manoeuvres.registry import for_plan

    plan = ffplan.turn("car", road_width=8.6)
    assert repr(plan) == "TurnPlan(car, road 8.60 m: feasible, 1 move, 3 legs, 8.99 m driven)"
    # a U-turn at full lock drives half a circle of R_min: π·L/tan φmax
    assert plan.driven_distance == pytest.approx(math.pi * 2.4 / math.tan(math.radians(40.0)), abs=1e-6)
    assert for_plan(plan).name == "turn" and plan.as_dict()["moves"] == 1
    narrow = ffplan.turn("car", road_width=3.0)
    assert not narrow.feasible and "\n" not in repr(narrow) and repr(narrow).startswith("TurnPlan(car, road 3.00 m: infeasible")

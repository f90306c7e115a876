"""Hostile scenes: random polygons, poses and vehicles never raise anything but the named error, and every
plan reported feasible passes the independent oracle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ffplan.errors import FieldError
from ffplan.scenes import Scene, SceneError, plan_scene, read_scene
from ffplan.vehicle import Vehicle

import oracle

pytestmark = [pytest.mark.hostile, pytest.mark.oracle]
finite = st.floats(-30.0, 30.0, allow_nan=False)
angle = st.floats(-7.0, 7.0, allow_nan=False)


@st.composite
def polygon(draw):
    """A box, a turned rectangle or a star-shaped (often concave) polygon somewhere in the lot."""
    cx, cy = draw(finite), draw(finite)
    kind = draw(st.sampled_from(["box", "turned", "star"]))
    if kind == "star":
        n = draw(st.integers(3, 9))
        radii = draw(st.lists(st.floats(0.3, 3.0), min_size=n, max_size=n))
        turns = np.sort(np.array(draw(st.lists(st.floats(0.0, 2 * math.pi), min_size=n, max_size=n, unique=True))))
        if np.min(np.diff(np.concatenate([turns, [turns[0] + 2 * math.pi]]))) < 0.05:
            turns = np.linspace(0, 2 * math.pi, n, endpoint=False)
        return [[cx + r * math.cos(t), cy + r * math.sin(t)] for r, t in zip(radii, turns)]
    w, h = draw(st.floats(0.2, 6.0)), draw(st.floats(0.2, 6.0))
    a = draw(st.floats(0.0, math.pi)) if kind == "turned" else 0.0
    c, s = math.cos(a), math.sin(a)
    return [[cx + c * u - s * v, cy + s * u + c * v] for u, v in ((w / 2, h / 2), (-w / 2, h / 2), (-w / 2, -h / 2), (w / 2, -h / 2))]


vehicles = st.builds(
    lambda w, tf, l, tb, phi: Vehicle("random", w, tf, l, tb, phi, 2.0),
    st.floats(0.8, 2.6), st.floats(0.1, 1.5), st.floats(1.0, 4.0), st.floats(0.1, 1.5), st.floats(25.0, 50.0))


def _plan_and_check(scene, vehicle, clearance, time_limit):
    plan = plan_scene(scene, vehicle, clearance=clearance, time_limit=time_limit)
    if plan.feasible:
        oracle.check_plan(plan)
    else:
        assert plan.reason and "\n" not in plan.reason
    return plan


def _scene_or_refusal(polys, start, goal, vehicle, c, time_limit):
    """Plan a generated scene, which is either planned (and checked) or refused by name."""
    try:
        scene = Scene(start, goal, polys)
    except SceneError:  # a star whose edges cross: refused by name, which is the other allowed answer
        return
    _plan_and_check(scene, vehicle, c, time_limit=time_limit)


scenes = st.tuples(st.tuples(finite, finite, angle), st.tuples(finite, finite, angle), vehicles,
                   st.sampled_from([0.0, 0.05, 0.2]))


@settings(max_examples=12, suppress_health_check=list(HealthCheck))
@given(st.lists(polygon(), max_size=6), scenes)
def test_random_scenes_answer_and_feasible_plans_pass_the_oracle(polys, rest):
    _scene_or_refusal(polys, *rest, time_limit=1.5)


@pytest.mark.slow
@settings(max_examples=40, suppress_health_check=list(HealthCheck))
@given(st.lists(polygon(), max_size=12), scenes)
def test_many_random_scenes(polys, rest):
    _scene_or_refusal(polys, *rest, time_limit=4.0)


junk = st.one_of(st.none(), st.booleans(), st.integers(-10**30, 10**30), st.floats(), st.text(max_size=8),
                 st.lists(st.floats(), max_size=3), st.dictionaries(st.text(max_size=4), st.integers(), max_size=2))


@settings(max_examples=150)
@given(st.dictionaries(st.sampled_from(["start", "goal", "obstacles", "boundary", "vehicle", "clearance", "x", "Start"]),
                       st.one_of(junk, st.lists(st.lists(st.lists(st.floats(), max_size=3), max_size=4), max_size=3),
                                 st.fixed_dictionaries({"x": junk, "y": junk, "heading_deg": junk})), max_size=6))
def test_hostile_mappings_give_a_scene_or_one_named_error(data):
    try:
        scene = read_scene(data)
    except FieldError as exc:  # SceneError is one
        assert "\n" not in str(exc) and str(exc)
        return
    assert isinstance(scene, Scene)


@settings(max_examples=150)
@given(st.lists(st.one_of(st.floats(), st.integers(-5, 40).map(float), st.sampled_from(["", "x", "1e999", "-4.1"])),
                max_size=40), st.booleans())
def test_hostile_vector_files_give_a_scene_or_one_named_error(tmp_path_factory, values, column):
    path = tmp_path_factory.mktemp("csv") / "case.csv"
    path.write_text(("\n" if column else ",").join(str(v) for v in values))
    try:
        scene = read_scene(path)
    except FieldError as exc:
        assert "\n" not in str(exc) and str(exc).startswith(str(path))
        return
    assert isinstance(scene, Scene)


def _random_lot(seed: int):
    """A lot with random boxes and stars kept 4 m from the start and the goal (so that most are plannable)."""
    rng = np.random.default_rng(seed)
    start = (rng.uniform(-15, -5), rng.uniform(-8, 8), rng.uniform(-math.pi, math.pi))
    goal = (rng.uniform(5, 15), rng.uniform(-8, 8), rng.uniform(-math.pi, math.pi))
    polys = []
    while len(polys) < rng.integers(3, 9):
        cx, cy = rng.uniform(-16, 16), rng.uniform(-12, 12)
        if min(math.hypot(cx - p[0], cy - p[1]) for p in (start, goal)) < 7.0:
            continue
        w, h, a = rng.uniform(0.3, 3.0), rng.uniform(0.3, 3.0), rng.uniform(0, math.pi)
        c, s = math.cos(a), math.sin(a)
        polys.append([[cx + c * u - s * v, cy + s * u + c * v] for u, v in ((w, h), (-w, h), (-w, -h), (w, -h))])
    return Scene(start, goal, polys)


def test_random_lots_are_mostly_planned_and_every_plan_passes_the_oracle():
    from ffplan.profiles import resolve_vehicle

    car = resolve_vehicle("benchmark-car")
    plans = [_plan_and_check(_random_lot(seed), car, 0.05, time_limit=5.0) for seed in range(8)]
    feasible = [p for p in plans if p.feasible]
    assert len(feasible) >= 7, [p.reason for p in plans if not p.feasible]

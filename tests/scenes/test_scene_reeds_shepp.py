"""Reeds–Shepp paths: they end on the goal, are as short as the closed forms say, and agree with the peers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from ffplan.scenes.reeds_shepp import candidates, candidates_many, drive, shortest, shortest_lengths

R = 3.006
coordinate = st.floats(-25.0, 25.0, allow_nan=False)
angle = st.floats(-math.pi, math.pi, allow_nan=False)


def end_of(path, start):
    """Drive a path's pieces from ``start`` (metres, own closed forms of each piece)."""
    x, y, h = start
    for letter, s in path.pieces:
        k = {"L": 1.0, "S": 0.0, "R": -1.0}[letter] / path.radius
        if k == 0.0:
            x, y = x + s * math.cos(h), y + s * math.sin(h)
        else:
            nh = h + k * s
            x, y, h = x + (math.sin(nh) - math.sin(h)) / k, y - (math.cos(nh) - math.cos(h)) / k, nh
    return x, y, h


@given(coordinate, coordinate, angle, coordinate, coordinate, angle)
def test_every_candidate_ends_on_the_goal(x0, y0, h0, x1, y1, h1):
    for path in candidates((x0, y0, h0), (x1, y1, h1), R):
        x, y, h = end_of(path, (x0, y0, h0))
        assert math.hypot(x - x1, y - y1) < 1e-7 and abs(math.remainder(h - h1, 2 * math.pi)) < 1e-9
        assert len(path.pieces) <= 5 and all(letter in "LSR" for letter, _ in path.pieces)


@given(coordinate, coordinate, angle, coordinate, coordinate, angle)
def test_shortest_is_symmetric_and_bounded(x0, y0, h0, x1, y1, h1):
    there = shortest((x0, y0, h0), (x1, y1, h1), R).length
    back = shortest((x1, y1, h1), (x0, y0, h0), R).length
    assert there == pytest.approx(back, rel=1e-9, abs=1e-9)  # reversed in time, the same path
    assert there >= math.hypot(x1 - x0, y1 - y0) - 1e-9
    assert there >= R * abs(math.remainder(h1 - h0, 2 * math.pi)) - 1e-9  # arcs turn at most 1/R per metre


def test_closed_forms():
    assert shortest((0, 0, 0), (7.5, 0, 0), R).length == pytest.approx(7.5, rel=1e-12)
    assert shortest((0, 0, 0), (-4.0, 0, 0), R).length == pytest.approx(4.0, rel=1e-12)
    quarter = shortest((0, 0, 0), (R, R, math.pi / 2), R)
    assert quarter.length == pytest.approx(R * math.pi / 2, rel=1e-12) and quarter.moves == 1
    # a half turn in place needs cusps: never shorter than the heading change alone allows
    turn = shortest((0, 0, 0), (0, 0, math.pi), R)
    assert turn.length > R * math.pi / 2 and turn.moves >= 2


def test_vectorised_lengths_and_many_starts_agree_with_one_at_a_time():
    rng = np.random.default_rng(5)
    gx, gy, gh = rng.uniform(-15, 15, 300), rng.uniform(-15, 15, 300), rng.uniform(-4, 4, 300)
    lengths = shortest_lengths((0.0, 0.0, 0.0), (gx, gy, gh), R)
    one = np.array([shortest((0, 0, 0), (a, b, c), R).length for a, b, c in zip(gx, gy, gh)])
    np.testing.assert_allclose(lengths, one, rtol=1e-12)
    fast = shortest_lengths((0.0, 0.0, 0.0), (gx, gy, gh), R, verify=False)
    np.testing.assert_allclose(fast, one, rtol=1e-12)
    many = candidates_many((gx[:20], gy[:20], gh[:20]), (1.0, 2.0, 0.5), R, best=3)
    for i, paths in enumerate(many):
        alone = candidates((gx[i], gy[i], gh[i]), (1.0, 2.0, 0.5), R)[:3]
        assert [p.length for p in paths] == pytest.approx([p.length for p in alone], rel=1e-12)


def test_drive_unit_pieces():
    x, y, h = drive("LSR", np.array([math.pi / 2, 1.0, math.pi / 2]))
    assert (float(x), float(y), float(h)) == pytest.approx((2.0, 3.0, 0.0), abs=1e-12)


def test_radius_must_be_positive():
    with pytest.raises(ValueError):
        candidates((0, 0, 0), (1, 0, 0), 0.0)


def test_shortest_equals_ompl_reeds_shepp_distance():
    ob = pytest.importorskip("ompl.base")
    space = ob.ReedsSheppStateSpace(R)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(-100)
    bounds.setHigh(100)
    space.setBounds(bounds)
    a, b = space.allocState(), space.allocState()
    rng = np.random.default_rng(11)
    for _ in range(2000):
        scale = rng.choice([1.0, 4.0, 20.0])
        g = (rng.uniform(-scale, scale), rng.uniform(-scale, scale), rng.uniform(-math.pi, math.pi))
        a.setX(0.0), a.setY(0.0), a.setYaw(0.0)
        b.setX(g[0]), b.setY(g[1]), b.setYaw(g[2])
        assert shortest((0, 0, 0), g, R).length == pytest.approx(space.distance(a, b), rel=1e-9, abs=1e-9)

"""The body in a scene: the fast check never calls a colliding pose free, and leg clearances are certified."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

import ffplan
from ffplan.manoeuvres.connect import quintic_through
from ffplan.route import Leg, Straight
from ffplan.scenes import Scene
from ffplan.scenes.collision import BOUNDARY, Collision, LegSet

import oracle

CAR = ffplan.vehicle("benchmark-car")
OBSTACLES = [[[3, 1.2], [7, 1.2], [7, 3], [3, 3]], [[-2, -4], [1, -1.5], [-3, -2]], [[8, -3], [12, -3], [12, -1], [10, -2], [8, -1]]]


def scene():
    return Scene((0.0, 0.0, 0.0), (10.0, 0.0, 0.0), OBSTACLES)


def exact(sc, x, y, h, c):
    """The oracle's own verdict: no body within c of an obstacle, and the body c inside the boundary."""
    bodies = shapely.polygons(oracle.body_corners(CAR, x, y, h))
    ok = shapely.covers(shapely.Polygon(sc.local_boundary).buffer(-c) if c > 0 else shapely.Polygon(sc.local_boundary), bodies)
    for poly in sc.local_obstacles:
        ok &= shapely.distance(bodies, shapely.Polygon(poly)) > c if c > 0 else ~shapely.intersects(bodies, shapely.Polygon(poly))
    return ok


@pytest.mark.parametrize("c", [0.0, 0.05, 0.4])
def test_free_agrees_with_the_oracle(c):
    sc = scene()
    model = Collision(sc.polygons, sc.area, CAR, c)
    rng = np.random.default_rng(3)
    x, y, h = rng.uniform(-9, 18, 6000), rng.uniform(-9, 9, 6000), rng.uniform(-4, 4, 6000)
    mine = model.free(x, y, h)  # GEOS alone first
    model.build_grid()
    fast = model.free(x, y, h)  # with the distance grid
    truth = exact(sc, x, y, h, c)
    # both exact (the grid only decides what it can decide surely); a pose exactly at distance c may differ
    assert np.count_nonzero(mine != truth) <= 2 and np.count_nonzero(fast != truth) <= 2
    assert not np.any(fast & ~truth & (np.abs(shapely.distance(shapely.polygons(oracle.body_corners(CAR, x, y, h)),
                                                               shapely.union_all(sc.polygons)) - c) > 1e-9))
    assert 500 < np.count_nonzero(truth) < 5900


def test_leg_clearances_are_certified_and_match_a_dense_oracle():
    sc = scene()
    model = Collision(sc.polygons, sc.area, CAR, 0.05)
    legs = [Leg(Straight(9.0), origin=(-1.0, -0.2), angle=0.1),
            Leg(quintic_through(8.0, 0.0, 0.3, 0.0, -0.2, 0.05, -0.03), origin=(1.0, -0.3), angle=-0.05, reverse=True),
            Leg(quintic_through(6.0, 0.0, -0.5, 0.2, 0.0, 0.0, 0.1), origin=(0.0, 0.0), angle=0.0)]
    kappa = []
    for leg in legs:
        s = leg.sample(CAR.wheelbase, count=2001)
        kappa.append(float(np.abs(s.curvature).max()))
    found = model.clearances(legs, kappa_max=kappa)
    polys = [shapely.Polygon(v) for v in sc.local_obstacles]
    for leg, f in zip(legs, found):
        s = leg.sample(CAR.wheelbase, count=20001)
        bodies = shapely.polygons(oracle.body_corners(CAR, s.x, s.y, s.heading))
        d = np.min([shapely.distance(bodies, p) for p in polys] + [shapely.distance(bodies, sc.area.exterior)], axis=0)
        dense = float(d.min())
        assert f.lower_bound <= dense + 1e-12  # the certificate is never above the truth
        assert f.value == pytest.approx(dense, abs=2e-5)  # refined, not read off the samples
        assert f.value >= f.lower_bound
        names = [0, 1, 2, BOUNDARY]
        j = int(np.argmin([np.min(shapely.distance(bodies, p)) for p in polys] + [np.min(shapely.distance(bodies, sc.area.exterior))]))
        assert f.closest == names[j]


def test_legset_evaluates_as_the_legs_do():
    from ffplan.manoeuvres.tight import Arc

    legs = [Leg(Straight(3.0), origin=(1.0, 2.0), angle=0.4, reverse=True),
            Leg(Arc(3.0, 0.7, -1), origin=(0.0, 1.0), angle=-2.0),
            Leg(quintic_through(4.0, 0.0, 0.2, 0.1, -0.1, 0.02, 0.01), origin=(5.0, -1.0), angle=3.0, reverse=True)]
    batch = LegSet(legs)
    which = np.repeat(np.arange(3), 50)
    xf = np.concatenate([np.linspace(l.shape.x_start, l.shape.x_end, 50) for l in legs])
    x, y, h = batch.poses(which, xf)
    for i, leg in enumerate(legs):
        ex, ey, eh = leg.poses(xf[which == i])
        np.testing.assert_allclose(x[which == i], ex, atol=1e-12)
        np.testing.assert_allclose(y[which == i], ey, atol=1e-12)
        np.testing.assert_allclose(h[which == i], eh, atol=1e-12)


def test_lipschitz_bound_of_the_body():
    model = Collision(scene().polygons, scene().area, CAR, 0.0)
    reach = math.hypot(CAR.wheelbase + CAR.front_overhang, CAR.width / 2)
    assert model.lipschitz(CAR.kappa_max) == pytest.approx(1 + CAR.kappa_max * reach)

"""Tests of the brute-force parking oracle itself (tests/oracle_parking.py).

Everything here is checked against hand-derived values or against a second,
independent construction written in this file (pose written with θ = atan f'
as in the paper's eq. 24, and the limits found by clipping the body to the
parked cars' band instead of by distances).  Nothing comes from ffplan, and no
value of the paper's Table I is used as a truth.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import oracle_parking as o

pytestmark = pytest.mark.oracle

CURVES = ("quintic", "cubic", "cosine")
CAR = {"W": 1.6, "TF": 0.6, "L": 2.4, "TB": 0.8}  # Table I (b)
CAR_Y = 2.4
PHI = math.radians(40.0)
#: Eq. 23, cosine X_min of the car: 5.8202...
CAR_X_COS = math.pi * math.sqrt(CAR["L"] * CAR_Y / (2.0 * math.tan(PHI)))
#: A wide vehicle with a very short wheelbase against wide parked cars: P reaches
#: the parked line in the first half of the path, and the body's right side
#: edge hits corner Q before P does (the paper's corner test is then optimistic).
STUBBY = {"W": 2.0, "TF": 0.1, "L": 0.4, "TB": 0.2}
STUBBY_SCENE = dict(X=3.0, Y=2.0, parked=(1.8, None))
#: A wide car on a very tight path: its rear-left corner swings beyond X + TB.
WIDE = (2.0, 0.6, 2.4, 0.8)


# --------------------------------------------------------------------------
# a second, independent construction of the scene (θ form, eq. 24)
# --------------------------------------------------------------------------
def f_and_slope(curve, X, Y, x):
    x = np.asarray(x, dtype=float)
    u = x / X
    if curve == "quintic":
        return Y * (10 * u**3 - 15 * u**4 + 6 * u**5), Y / X * (30 * u**2 - 60 * u**3 + 30 * u**4)
    if curve == "cubic":
        return Y * (3 * u**2 - 2 * u**3), Y / X * (6 * u - 6 * u**2)
    return Y / 2 * (1 - np.cos(np.pi * u)), Y / 2 * np.pi / X * np.sin(np.pi * u)


def theta_points(curve, X, Y, x, a, l):
    """Scene points of body points (a, l) at poses x, written as the paper does (θ = atan f')."""
    y, fp = f_and_slope(curve, X, Y, x)
    th = np.arctan(fp)[..., None]
    x = np.asarray(x, dtype=float)[..., None]
    return x - a * np.cos(th) + l * np.sin(th), y[..., None] - a * np.sin(th) - l * np.cos(th)


def outline(dims, c, per_arc=32, outer=False):
    """Body outline (a, l) grown by c with rounded corners, or the 4 corners if c = 0.

    The arcs are polygons with vertices on the circle (inscribed: the outline
    lies inside the grown body) or pushed out by 1/cos(half step) so that
    their edges are tangent to it (outer: the outline contains the grown body).
    """
    W, TF, L, TB = o.vehicle_dims(dims)
    corners = [(L + TF, -W / 2, -math.pi / 2), (L + TF, W / 2, 0.0), (-TB, W / 2, math.pi / 2), (-TB, -W / 2, math.pi)]
    if c == 0:
        return np.array([p[0] for p in corners]), np.array([p[1] for p in corners])
    t = np.linspace(0.0, math.pi / 2, per_arc + 1)
    r = c / math.cos(math.pi / 4 / per_arc) if outer else c
    a = np.concatenate([ca + r * np.cos(start + t) for ca, _, start in corners])
    l = np.concatenate([cl + r * np.sin(start + t) for _, cl, start in corners])
    return a, l


def golden_min(fn, lo, hi, tol=1e-13):
    """Golden-section search for the minimum of a unimodal scalar function on [lo, hi]."""
    g = (math.sqrt(5) - 1) / 2
    c, d = hi - g * (hi - lo), lo + g * (hi - lo)
    fc, fd = fn(c), fn(d)
    while hi - lo > tol:
        if fc < fd:
            hi, d, fd = d, c, fc
            c = hi - g * (hi - lo)
            fc = fn(c)
        else:
            lo, c, fc = c, d, fd
            d = lo + g * (hi - lo)
            fd = fn(d)
    return min(fc, fd)


def extreme_x_in_band(px, py, y0, y1, side):
    """Per pose, the smallest (side=-1) or largest (side=+1) x of the convex polygon (px, py) within y0 ≤ y ≤ y1."""
    qx, qy = np.roll(px, -1, axis=-1), np.roll(py, -1, axis=-1)
    fill = math.inf if side < 0 else -math.inf
    cands = [np.where((py >= y0) & (py <= y1), px, fill)]
    for yl in (y0, y1):
        cross = (py - yl) * (qy - yl) <= 0.0
        dy = np.where(qy == py, 1.0, qy - py)
        t = np.clip((yl - py) / dy, 0.0, 1.0)
        cands.append(np.where(cross & (qy != py), px + t * (qx - px), fill))
    stack = np.concatenate(cands, axis=-1)
    return stack.min(-1) if side < 0 else stack.max(-1)


def clip_limit(dims, curve, X, Y, c, parked=None, side=-1, n=4001, outer=False):
    """Δx1_max (side −1) or car2_front_min (side +1) from the body (grown by c) clipped to the band.

    Car 1, x ≤ Δx1 within the band, stays at least c from the body as long as
    Δx1 stays below the leftmost point, inside the band, of the body grown by
    c, at every pose; car 2 likewise with the rightmost point.  Exact for
    c = 0; for c > 0 the inscribed and the outer outline bracket the truth.
    """
    W, TF, L, TB = o.vehicle_dims(dims)
    Wp = W if parked is None or parked[0] is None else parked[0]
    y1 = Y + W / 2
    y0 = y1 - Wp
    a, l = outline(dims, c, outer=outer)

    def g(x):
        px, py = theta_points(curve, X, Y, x, a, l)
        v = extreme_x_in_band(px, py, y0, y1, side)
        v = np.where(np.isfinite(v), v, -side * 1e9)  # nothing in the band: no constraint
        return -side * v  # minimise x for car 1, maximise it for car 2

    xs = np.linspace(0.0, X, n)
    v = g(xs)
    i = int(np.argmin(v))
    refined = golden_min(lambda t: float(g(np.array([t]))[0]), xs[max(i - 2, 0)], xs[min(i + 2, n - 1)])
    return -side * min(float(v[i]), refined)


# --------------------------------------------------------------------------
# curves and poses
# --------------------------------------------------------------------------
@pytest.mark.parametrize("curve", CURVES)
def test_curve_ends_middle_and_slope(curve):
    X, Y = 5.0, 2.0
    f, fp = o.path(curve, X, Y, np.array([0.0, X / 2, X]))
    assert f == pytest.approx([0.0, Y / 2, Y], abs=1e-14)
    assert fp[[0, 2]] == pytest.approx([0.0, 0.0], abs=1e-14)
    x = np.linspace(0.3, 4.7, 9)
    h = 1e-6
    numeric = (o.path(curve, X, Y, x + h)[0] - o.path(curve, X, Y, x - h)[0]) / (2 * h)
    assert o.path(curve, X, Y, x)[1] == pytest.approx(numeric, abs=1e-8)
    # point symmetry about the middle of the transfer: f(X − x) = Y − f(x)
    assert o.path(curve, X, Y, X - x)[0] == pytest.approx(Y - o.path(curve, X, Y, x)[0], abs=1e-13)
    assert o.path(curve, X, Y, x)[0] == pytest.approx(f_and_slope(curve, X, Y, x)[0], abs=1e-13)


@pytest.mark.parametrize("curve", CURVES)
def test_start_and_end_pose_outlines(curve):
    W, TF, L, TB = 1.6, 0.6, 2.4, 0.8
    X, Y = 6.0, 2.4
    start, end = o.body_corners(CAR, curve, X, Y, np.array([0.0, X]))
    assert start[:, 0].min() == pytest.approx(-(L + TF)) and start[:, 0].max() == pytest.approx(TB)
    assert start[:, 1].min() == pytest.approx(-W / 2) and start[:, 1].max() == pytest.approx(W / 2)
    assert end[:, 0].min() == pytest.approx(X - L - TF) and end[:, 0].max() == pytest.approx(X + TB)
    assert end[:, 1].min() == pytest.approx(Y - W / 2) and end[:, 1].max() == pytest.approx(Y + W / 2)
    # P (corner 0, front right) is at the front (−x) on the kerb side (+y)
    assert start[0] == pytest.approx([-(L + TF), W / 2])
    assert end[0] == pytest.approx([X - L - TF, Y + W / 2])


@pytest.mark.parametrize("curve", CURVES)
def test_corner_P_follows_eq_24(curve):
    W, TF, L, TB = 1.6, 0.6, 2.4, 0.8
    X, Y = 6.0, 2.4
    x = np.linspace(0.0, X, 101)
    y, fp = f_and_slope(curve, X, Y, x)
    th = np.arctan(fp)
    xp = -(TF + L) * np.cos(th) - 0.5 * W * np.sin(th) + x
    yp = -(TF + L) * np.sin(th) + 0.5 * W * np.cos(th) + y
    P = o.body_corners(CAR, curve, X, Y, x)[:, 0]
    assert P[:, 0] == pytest.approx(xp, abs=1e-13)
    assert P[:, 1] == pytest.approx(yp, abs=1e-13)
    # and the whole outline agrees with the θ form
    a, l = outline(CAR, 0.0)
    px, py = theta_points(curve, X, Y, x, a, l)
    C = o.body_corners(CAR, curve, X, Y, x)
    assert C[..., 0] == pytest.approx(px, abs=1e-13) and C[..., 1] == pytest.approx(py, abs=1e-13)


def test_dims_and_parked_forms():
    class V:  # ffplan-like attribute names
        width, front_overhang, wheelbase, rear_overhang = 1.6, 0.6, 2.4, 0.8

    assert o.vehicle_dims(V()) == o.vehicle_dims(CAR) == o.vehicle_dims((1.6, 0.6, 2.4, 0.8))
    assert o.vehicle_dims({"width": 1.6, "front_overhang": 0.6, "wheelbase": 2.4, "rear_overhang": 0.8}) == (
        1.6,
        0.6,
        2.4,
        0.8,
    )
    assert o.parked_dims(None, 1.6, 3.8) == (1.6, 3.8)
    assert o.parked_dims((2.0, None), 1.6, 3.8) == (2.0, 3.8)
    assert o.parked_dims({"width": 1.8, "length": 4.5}, 1.6, 3.8) == (1.8, 4.5)
    assert o.parked_dims({"TLp": 5.0}, 1.6, 3.8) == (1.6, 5.0)
    with pytest.raises(ValueError):
        o.path("spline", 1.0, 1.0, 0.0)


# --------------------------------------------------------------------------
# polygon geometry
# --------------------------------------------------------------------------
def box(x0, x1, y0, y1):
    return o.box_corners(x0, x1, y0, y1)


def sd(A, B):
    return float(o.convex_signed_distance(np.asarray(A)[None], B)[0])


DIAMOND = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])


@pytest.mark.parametrize(
    "A, B, expected",
    [
        (box(0, 1, 0, 1), box(4, 5, 5, 6), 5.0),  # corner to corner, 3-4-5
        (box(0, 1, 0, 1), box(2.5, 3.5, 0.2, 0.7), 1.5),  # side by side
        (box(0, 1, 0, 1), box(1, 2, 0.5, 3), 0.0),  # touching along an edge
        (box(0, 1, 0, 1), box(1, 2, 1, 2), 0.0),  # touching at a corner
        (box(0, 2, 0, 1), box(1.7, 3, -1, 2), -0.3),  # overlap: shortest way out is 0.3 along x
        (box(0, 4, 0, 4), box(1, 2, 1.5, 2), -2.0),  # inside: out through the nearest side
        (DIAMOND, box(1.5, 3, -1, 1), 0.5),  # vertex of A to edge of B
        (DIAMOND, box(1, 2, 1, 2), 1 / math.sqrt(2)),  # vertex of B to edge of A
        (DIAMOND, box(0.8, 3, -5, 5), -0.2),  # penetration by a vertex
        (DIAMOND, box(0.5, 3, 0.5, 3), -0.0),  # box corner touches the edge x + y = 1
    ],
)
def test_signed_distance_hand_cases(A, B, expected):
    assert sd(A, B) == pytest.approx(expected, abs=1e-12)
    assert sd(B, A) == pytest.approx(expected, abs=1e-12)


def random_rect(rng):
    cx, cy = rng.uniform(-3, 3, 2)
    w, h = rng.uniform(0.2, 3, 2)
    t = rng.uniform(0, math.pi)
    u, v = np.array([math.cos(t), math.sin(t)]), np.array([-math.sin(t), math.cos(t)])
    return np.array([[cx, cy] + sx * w / 2 * u + sy * h / 2 * v for sx, sy in ((1, -1), (1, 1), (-1, 1), (-1, -1))])


def boundary_samples(R, k=100):
    t = np.linspace(0, 1, k, endpoint=False)[:, None]
    return np.concatenate([R[i] + t * (R[(i + 1) % 4] - R[i]) for i in range(4)])


def inside(points, R):
    """Points strictly inside the convex polygon R (either orientation)."""
    e = np.roll(R, -1, axis=0) - R
    cross = e[None, :, 0] * (points[:, None, 1] - R[None, :, 1]) - e[None, :, 1] * (points[:, None, 0] - R[None, :, 0])
    return (cross > 1e-12).all(1) | (cross < -1e-12).all(1)


@pytest.mark.slow
def test_signed_distance_against_sampling_random_rectangles():
    rng = np.random.default_rng(7)
    for _ in range(200):
        A, B = random_rect(rng), random_rect(rng)
        d = sd(A, B)
        assert d == pytest.approx(sd(B, A), abs=1e-12)
        sa, sb = boundary_samples(A), boundary_samples(B)
        overlapping = inside(sa, B).any() or inside(sb, A).any()
        if d > 1e-9:
            assert not overlapping
            brute = np.linalg.norm(sa[:, None] - sb[None], axis=-1).min()
            assert d <= brute + 1e-12
            assert brute - d < 0.04  # sampling step is below 0.03 on each side
        elif d < -1e-9:
            assert overlapping
            # the penetration depth: no translation shorter than it separates them,
            # and moving B by |d| along the right axis makes them just touch
            axes = [n for R in (A, B) for n in o._edge_normals(R[None])[0]]
            moved = [sd(A, B + s * abs(d) * n) for n in axes for s in (1, -1)]
            assert max(moved) == pytest.approx(0.0, abs=1e-9)
            assert sd(A, B + 0.999 * abs(d) * axes[0]) < 0 and sd(A, B - 0.999 * abs(d) * axes[0]) < 0


def test_separation_is_a_lower_bound_and_exact_inside():
    rng = np.random.default_rng(3)
    As = np.array([random_rect(rng) for _ in range(300)])
    B = random_rect(rng)
    sep = o.separation(As, B)
    d = o.convex_signed_distance(As, B)
    assert (sep <= d + 1e-12).all()
    assert np.allclose(sep[d <= 0], d[d <= 0])


# --------------------------------------------------------------------------
# the limits on hand cases
# --------------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("curve", CURVES)
@pytest.mark.parametrize("Y", [0.0, 0.01])
@pytest.mark.parametrize("c", [0.0, 0.1])
def test_limits_on_a_straight_or_almost_straight_path(curve, Y, c):
    """Y ≈ 0: the body barely moves sideways; the start pose decides for car 1, the end pose for car 2.

    Both parked cars overlap the body's y-range at the start and end, so the
    clearances are plain x differences: Δx1_max = −(L+TF) − c, p_min = X + TB + c.
    """
    X, W, TF, L, TB = 6.0, 1.6, 0.6, 2.4, 0.8
    a = o.start_offset_max(CAR, curve, X, Y, clearance=c, n=2001)
    p = o.car2_front_min(CAR, curve, X, Y, clearance=c, n=2001)
    assert a == pytest.approx(-(L + TF) - c, abs=1e-9)
    assert p == pytest.approx(X + TB + c, abs=1e-9)
    if curve == "cosine":
        assert o.gap_min(CAR, curve, X, Y, clearance=c, n=2001) == pytest.approx(X + TF + L + TB + 2 * c, abs=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("curve", CURVES)
def test_clearance_moves_the_limits_the_right_way(curve):
    """The clearance is 1-Lipschitz in the obstacle's position, so a clearance c costs at least c."""
    X = 6.42
    a0, a1, a2 = (o.start_offset_max(CAR, curve, X, CAR_Y, clearance=c, n=4001) for c in (0.0, 0.05, 0.2))
    assert a2 < a1 < a0
    assert a1 <= a0 - 0.05 + 1e-9 and a2 <= a1 - 0.15 + 1e-9
    p0, p1 = (o.car2_front_min(CAR, curve, X, CAR_Y, clearance=c, n=4001) for c in (0.0, 0.05))
    assert p0 >= X + CAR["TB"] - 1e-9
    assert p1 >= p0 + 0.05 - 1e-9


def test_car_cosine_corner_test_against_eq_27_root():
    """The car on the cosine curve at X_min (eq. 23): eq. 27 solved directly, then eq. 28."""
    W, TF, L = 1.6, 0.6, 2.4
    X, Y = CAR_X_COS, CAR_Y
    assert X == pytest.approx(5.8202, abs=1e-4)

    def eq27(x):
        y = Y / 2 * (1 - math.cos(math.pi * x / X))
        th = math.atan(Y / 2 * math.pi / X * math.sin(math.pi * x / X))
        return -(TF + L) * math.sin(th) + 0.5 * W * math.cos(th) + y - (Y - 0.5 * W)

    # y_P starts at W/2 below the line, dips, then rises through it once
    xs = np.linspace(0, X, 1001)
    s = np.array([eq27(x) for x in xs])
    i = int(np.flatnonzero(s >= 0)[0])
    assert (s[i:] >= 0).all()
    x = brentq(eq27, xs[i - 1], xs[i], xtol=1e-15)
    th = math.atan(Y / 2 * math.pi / X * math.sin(math.pi * x / X))
    dx1 = -(TF + L) * math.cos(th) - 0.5 * W * math.sin(th) + x  # eq. 28
    assert o.corner_test(CAR, "cosine", X, Y) == pytest.approx(dx1, abs=1e-10)
    # for this car P is the critical point: the full footprint gives the same limit
    assert o.start_offset_max(CAR, "cosine", X, Y) == pytest.approx(dx1, abs=1e-8)
    # and nothing but the end pose's rear edge limits car 2
    assert o.car2_front_min(CAR, "cosine", X, Y) == pytest.approx(X + 0.8, abs=1e-8)


def test_corner_test_when_P_starts_inside_the_band():
    """Parked cars wider than Y + W/2 − W/2 reach down to P at the start: x_P(0) = −(L+TF)."""
    assert o.corner_test(CAR, "cosine", CAR_X_COS, CAR_Y, parked=(2.5, None)) == pytest.approx(-3.0)


# --------------------------------------------------------------------------
# the limits against the independent band-clipping construction
# --------------------------------------------------------------------------
CASES = [
    pytest.param(CAR, curve, X, CAR_Y, None, id=f"car-{curve}-{X}")
    for curve, X in (("quintic", 6.0), ("cubic", 6.42), ("cosine", CAR_X_COS))
] + [
    pytest.param((2.5, 1.3, 6.2, 2.5), "cosine", 11.3, 3.5, None, id="truck-cosine"),
    pytest.param((1.5, 0.2, 1.1, 0.2), "quintic", 3.58, 2.0, None, id="robot-quintic"),
    pytest.param(STUBBY, "cubic", STUBBY_SCENE["X"], STUBBY_SCENE["Y"], STUBBY_SCENE["parked"], id="stubby-cubic"),
    pytest.param(WIDE, "cosine", 2.5, 2.4, None, id="wide-tight-cosine"),
    pytest.param(CAR, "quintic", 6.0, 2.4, (1.2, 5.0), id="car-narrow-parked"),
]


@pytest.mark.slow
@pytest.mark.parametrize("dims, curve, X, Y, parked", CASES)
def test_limits_match_band_clipping(dims, curve, X, Y, parked):
    tol = 1e-9
    a = o.start_offset_max(dims, curve, X, Y, parked=parked, n=4001)
    assert a == pytest.approx(clip_limit(dims, curve, X, Y, 0.0, parked, side=-1), abs=tol)
    p = o.car2_front_min(dims, curve, X, Y, parked=parked, n=4001)
    assert p == pytest.approx(clip_limit(dims, curve, X, Y, 0.0, parked, side=+1), abs=tol)
    c = 0.05
    a = o.start_offset_max(dims, curve, X, Y, clearance=c, parked=parked, n=4001)
    inner, outer = (clip_limit(dims, curve, X, Y, c, parked, side=-1, outer=k) for k in (False, True))
    assert outer - tol <= a <= inner + tol and inner - outer < 3e-5
    p = o.car2_front_min(dims, curve, X, Y, clearance=c, parked=parked, n=4001)
    inner, outer = (clip_limit(dims, curve, X, Y, c, parked, side=+1, outer=k) for k in (False, True))
    assert inner - tol <= p <= outer + tol and outer - inner < 3e-5


def test_corner_test_is_optimistic_when_P_is_not_critical():
    """P reaches the parked line in the first half (θ' > 0): the right side edge meets Q first."""
    corner = o.corner_test(STUBBY, "cubic", **STUBBY_SCENE)
    full = o.start_offset_max(STUBBY, "cubic", **STUBBY_SCENE)
    assert full < corner - 0.01
    # ... while for the car P is critical on all three curves
    for curve, X in (("quintic", 6.0), ("cubic", 6.42)):
        assert o.start_offset_max(CAR, curve, X, CAR_Y) == pytest.approx(o.corner_test(CAR, curve, X, CAR_Y), abs=1e-8)


def test_rear_swing_pushes_car2_beyond_X_plus_TB():
    p = o.car2_front_min(WIDE, "cosine", 2.5, 2.4)
    assert p > 2.5 + 0.8 + 0.05


def test_mirror_in_y():
    """With Wp = W the scene for −Y is the mirror image (y → −y) of the scene for Y."""
    for fn in (o.start_offset_max, o.car2_front_min):
        assert fn(CAR, "cubic", 6.42, -CAR_Y, n=4001) == pytest.approx(fn(CAR, "cubic", 6.42, CAR_Y, n=4001), abs=1e-9)


@pytest.mark.slow
def test_sampling_density_does_not_matter():
    """Refinement makes the result independent of n: 2001 poses against 20001 (the default) and 60001."""
    for fn in (o.start_offset_max, o.car2_front_min):
        ref = fn(WIDE, "cosine", 2.5, 2.4, clearance=0.05)
        for n in (2001, 60001):
            assert fn(WIDE, "cosine", 2.5, 2.4, clearance=0.05, n=n) == pytest.approx(ref, abs=1e-8)


# --------------------------------------------------------------------------
# clearances()
# --------------------------------------------------------------------------
def test_clearances_straight_path_are_coordinate_differences():
    X, W, TF, L, TB = 6.0, 1.6, 0.6, 2.4, 0.8
    dx1 = -(L + TF) - 0.3
    gap = X + TB + 0.2 - dx1
    c = o.clearances(CAR, "cosine", X, 0.0, dx1, gap, kerb=0.25, n=2001)
    assert c["car1"] == pytest.approx(0.3, abs=1e-12)
    assert c["car2"] == pytest.approx(0.2, abs=1e-12)
    assert c["kerb"] == pytest.approx(0.25, abs=1e-12)
    assert c["road_sweep"] == pytest.approx(0.0, abs=1e-12) and c["kerb_swing"] == pytest.approx(0.0, abs=1e-12)
    assert not o.collides(CAR, "cosine", X, 0.0, dx1, gap, kerb=0.25, n=2001)
    assert o.collides(CAR, "cosine", X, 0.0, dx1, gap, kerb=0.25, clearance=0.21, n=2001)
    # overlapping at the start by 0.1: minus the penetration depth
    c = o.clearances(CAR, "cosine", X, 0.0, -(L + TF) + 0.1, 50.0, n=2001)
    assert c["car1"] == pytest.approx(-0.1, abs=1e-12)
    assert c["kerb"] is None
    assert o.collides(CAR, "cosine", X, 0.0, -(L + TF) + 0.1, 50.0, n=2001)


@pytest.mark.parametrize("curve", CURVES)
def test_sweeps_against_corner_traces(curve):
    """road_sweep from the front left corner's lowest y, kerb_swing from the rear right corner's highest y."""
    W, TF, L, TB = 1.6, 0.6, 2.4, 0.8
    X, Y = 6.0, 2.4
    x = np.linspace(0, X, 200001)
    _, fl_y = theta_points(curve, X, Y, x, np.array([L + TF]), np.array([W / 2]))
    _, rr_y = theta_points(curve, X, Y, x, np.array([-TB]), np.array([-W / 2]))
    c = o.clearances(CAR, curve, X, Y, 1.0, 6.0, kerb=0.3)
    assert c["road_sweep"] == pytest.approx(-W / 2 - fl_y.min(), abs=1e-8)
    assert c["kerb_swing"] == pytest.approx(rr_y.max() - (Y + W / 2), abs=1e-8)
    assert c["road_sweep"] > 0.3 and c["kerb_swing"] > 0.0
    assert c["kerb"] == pytest.approx(0.3 - c["kerb_swing"], abs=1e-12)


def test_road_sweep_is_the_reflected_kerb_swing():
    """Point reflection about (X/2, Y/2) maps the path onto itself, front reach onto rear reach."""
    X, Y = 6.0, 2.4
    a = o.clearances((1.6, 0.6, 2.4, 0.8), "quintic", X, Y, -50.0, 100.0, n=4001)
    b = o.clearances((1.6, 0.0, 0.8, 3.0), "quintic", X, Y, -50.0, 100.0, n=4001)  # reach 0.8 ahead, 3.0 behind
    assert a["road_sweep"] == pytest.approx(b["kerb_swing"], abs=1e-10)
    assert a["kerb_swing"] == pytest.approx(b["road_sweep"], abs=1e-10)


@pytest.mark.slow
@pytest.mark.parametrize("curve", CURVES)
def test_clearances_at_the_limits(curve):
    """At (start_offset_max(c), gap_min(c)) both real-length cars are exactly c away."""
    X = {"quintic": 6.0, "cubic": 6.42, "cosine": CAR_X_COS}[curve]
    c = 0.05
    a = o.start_offset_max(CAR, curve, X, CAR_Y, clearance=c)
    p = o.car2_front_min(CAR, curve, X, CAR_Y, clearance=c)
    got = o.clearances(CAR, curve, X, CAR_Y, a, p - a)
    assert got["car1"] == pytest.approx(c, abs=1e-8)
    assert got["car2"] == pytest.approx(c, abs=1e-8)
    assert not o.collides(CAR, curve, X, CAR_Y, a - 1e-6, p - a + 2e-6, clearance=c)
    assert o.collides(CAR, curve, X, CAR_Y, a + 1e-6, p - a - 1e-6, clearance=c)


# --------------------------------------------------------------------------
# random scenes, and independence
# --------------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("seed", range(6))
def test_random_scenes_match_band_clipping(seed):
    rng = np.random.default_rng(1000 + seed)
    dims = tuple(rng.uniform(lo, hi) for lo, hi in ((1.0, 2.6), (0.1, 1.5), (0.5, 6.0), (0.1, 2.5)))
    Y, X = rng.uniform(0.5, 4.0), rng.uniform(2.0, 14.0)
    curve = CURVES[seed % 3]
    parked = (rng.uniform(0.8, 2.6), None)
    a = o.start_offset_max(dims, curve, X, Y, parked=parked, n=2001)
    p = o.car2_front_min(dims, curve, X, Y, parked=parked, n=2001)
    assert a == pytest.approx(clip_limit(dims, curve, X, Y, 0.0, parked, side=-1), abs=1e-9)
    assert p == pytest.approx(clip_limit(dims, curve, X, Y, 0.0, parked, side=+1), abs=1e-9)
    assert p >= X + dims[3] - 1e-9
    corner = o.corner_test(dims, curve, X, Y, parked=parked)
    assert corner is not None and a <= corner + 1e-9  # the corner test can only be optimistic


def test_oracle_imports_nothing_from_ffplan():
    import ast
    import pathlib

    tree = ast.parse(pathlib.Path(o.__file__).read_text(encoding="utf-8"))
    names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    names += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    assert not [m for m in names if m.split(".")[0] == "ffplan"]
    assert set(m.split(".")[0] for m in names) <= {"__future__", "math", "collections", "numpy", "scipy"}

"""Independent brute-force oracle for the reverse-parking geometry (paper §4.3).

This module is a *test oracle*: it re-derives the parking limits of ffplan by
the most obvious, slow route, and deliberately imports nothing from ffplan
(its curve formulas, pose transform and polygon geometry are all written out
again here). Use it only from tests.

The scene (the project's contract)
----------------------------------
Metres; radians inside.  Vehicle: width W, front overhang TF, wheelbase L,
rear overhang TB.  The middle of the rear axle follows y = f(x), a parallel
transfer from (0, 0) to (X, Y), u = x/X:

* quintic (eq. 14): f = Y(10u³ − 15u⁴ + 6u⁵)
* cubic   (eq. 16): f = Y(3u² − 2u³)
* cosine  (eq. 17): f = (Y/2)(1 − cos πu)   ("triangular" in the paper)
* arcs: two circles of radius R = (X² + Y²)/(4Y), centred at (0, R) and
  (X, Y − R), meeting at (X/2, Y/2): f = R − √(R² − x²) for x ≤ X/2,
  f = Y − R + √(R² − (X − x)²) beyond
* fitted: a curve object with ``coefficients`` c_k; with s = 1 − 2u,
  f = Y(½ − ½p(s)), p(s) = (15s − 10s³ + 3s⁵)/8 + s(1 − s²)³ Σ c_k T_2k(s)
  (Chebyshev T), built here with numpy.polynomial; or, a curve object with
  ``ramp`` = (a, b, d1, d2, d3): on u ≤ ½, f'' ∝ S(u/a)·P(2u)·S((½ − u)/b),
  S(t) = 10t³ − 15t⁴ + 6t⁵ clipped to [0, 1], P(v) = 1 + d1 v + d2 v² + d3 v³,
  point-reflected beyond ½; integrated here numerically on a fine grid

The vehicle reverses along it: it travels towards +x with its front towards
−x, front heading ψ = atan f'(x) + π.  A body point (a forward, l to the
vehicle's left) is at (x + a cos ψ − l sin ψ, y + a sin ψ + l cos ψ); the body
is −TB ≤ a ≤ L + TF, −W/2 ≤ l ≤ W/2.  The front right corner P is (L+TF, −W/2)
(paper eq. 24); the right side faces +y, the kerb.

Parked cars (width Wp, length TLp; by default the moving vehicle's W and TL)
occupy the band y ∈ [Y + W/2 − Wp, Y + W/2]; car 1 is x ∈ [Δx1 − TLp, Δx1],
car 2 is x ∈ [Δx1 + gap, Δx1 + gap + TLp].  The optional kerb is the half-plane
y ≥ Y + W/2 + D.

Clearance to an obstacle = min over the poses x ∈ [0, X] (both ends included)
of the *signed* distance between the body rectangle and the obstacle: the
Euclidean distance when they are apart, 0 when touching, and minus the
penetration depth (the shortest translation that separates them) when they
overlap.

Method
------
Every pose is sampled (``n`` poses, 20001 by default, x = 0 and x = X
included).  At each, the exact rectangle–rectangle signed distance is computed
(separating axis theorem for overlap and penetration depth; the smallest
vertex–edge distance, both ways, when apart; the separating-axis value, a
lower bound of the distance, spares the vertex–edge work at poses that cannot
matter).  Every sampled local minimum within a safety margin (twice the
largest move of any body point between neighbouring samples) of the smallest
sample is then refined by zooming into its two neighbouring intervals until
the bracket is under 1e-13 m.  The limits on Δx1 and on car 2's front edge
are found by plain bisection (to 1e-10 m) on that clearance, which is
monotone in either (the semi-infinite obstacle only grows as it is pushed into
the path).

Accuracy, measured (tests/test_oracle_parking.py and by hand): the limits
agree to < 1e-10 m with 2001 and with 200001 poses instead of 20001, and to
< 1e-9 m with an independent construction (the body clipped to the parked
cars' band, θ-form poses) at clearance 0; at clearance 0.05 they lie inside
that construction's inscribed/circumscribed bracket (3e-5 m wide).  Claimed
accuracy: 1e-8 m on every returned length.  A limit call takes 0.2–0.4 s,
``clearances`` about 0.03 s, ``corner_test`` a few ms.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np
from scipy.optimize import brentq

__all__ = [
    "N_SAMPLES",
    "SEMI_INFINITE",
    "vehicle_dims",
    "parked_dims",
    "path",
    "body_corners",
    "box_corners",
    "separation",
    "convex_signed_distance",
    "clearance_to_box",
    "start_offset_max",
    "car2_front_min",
    "gap_min",
    "corner_test",
    "clearances",
    "collides",
    "two_arc_poses",
    "two_arc_gap",
]

#: Poses sampled along the path before local refinement.
N_SAMPLES = 20001
#: Length standing in for "semi-infinite" parked cars in the limit searches, m.
#: Any scene smaller than a few kilometres cannot tell it from infinity.
SEMI_INFINITE = 1.0e4
#: Bisection stops when the bracket on Δx1 (or p) is shorter than this, m.
BISECT_TOL = 1.0e-10

_CURVE_NAMES = {"quintic": "quintic", "cubic": "cubic", "cosine": "cosine", "triangular": "cosine", "arcs": "arcs",
               "fitted": "fitted"}


# --------------------------------------------------------------------------
# inputs
# --------------------------------------------------------------------------
def _pick(obj: object, names: Sequence[str]) -> float | None:
    for name in names:
        if isinstance(obj, Mapping):
            if name in obj:
                return float(obj[name])
        elif hasattr(obj, name):
            return float(getattr(obj, name))
    return None


def vehicle_dims(dims: object) -> tuple[float, float, float, float]:
    """(W, TF, L, TB) from a tuple/list in that order, a mapping or an object.

    Mappings/objects may use the short names ``W, TF, L, TB`` or the long ones
    ``width, front_overhang, wheelbase, rear_overhang`` (ffplan's ``Vehicle``).
    """
    if isinstance(dims, Sequence) and not isinstance(dims, str):
        w, tf, wb, tb = (float(v) for v in dims)
        return w, tf, wb, tb
    out = []
    for short, long in (("W", "width"), ("TF", "front_overhang"), ("L", "wheelbase"), ("TB", "rear_overhang")):
        value = _pick(dims, (short, long))
        if value is None:
            raise ValueError(f"dims has no {short!r} / {long!r}")
        out.append(value)
    return out[0], out[1], out[2], out[3]


def parked_dims(parked: object, W: float, TL: float) -> tuple[float, float]:
    """(Wp, TLp): the parked cars' width and length, defaulting to the moving car's W and TL.

    ``parked`` may be None, a pair (Wp, TLp), a mapping or an object with
    ``Wp``/``width`` and ``TLp``/``length`` (either may be missing).
    """
    if parked is None:
        return W, TL
    if isinstance(parked, Sequence) and not isinstance(parked, str):
        wp, tlp = parked
        return (W if wp is None else float(wp)), (TL if tlp is None else float(tlp))
    wp = _pick(parked, ("Wp", "width"))
    tlp = _pick(parked, ("TLp", "length"))
    return (W if wp is None else wp), (TL if tlp is None else tlp)


def _curve_name(curve: object) -> str:
    name = curve if isinstance(curve, str) else getattr(curve, "name", None)
    key = str(name).strip().lower()
    if key not in _CURVE_NAMES:
        raise ValueError(f"unknown curve {curve!r}")
    return _CURVE_NAMES[key]


# --------------------------------------------------------------------------
# path and poses
# --------------------------------------------------------------------------
def path(curve: object, X: float, Y: float, x: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """(f(x), f'(x)) of the parallel transfer from (0, 0) to (X, Y)."""
    name = _curve_name(curve)
    x = np.asarray(x, dtype=float)
    u = x / X
    if name == "quintic":
        f = Y * u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
        df = (Y / X) * 30.0 * u**2 * (1.0 - u) ** 2
    elif name == "cubic":
        f = Y * u**2 * (3.0 - 2.0 * u)
        df = (Y / X) * 6.0 * u * (1.0 - u)
    elif name == "fitted" and getattr(curve, "profile", None) is not None:
        w_k, g_k, g1_k = _profile_shape(tuple(curve.profile))
        w = np.where(u > 0.5, 1.0 - u, u)
        half_g, half_g1 = np.interp(w, w_k, g_k), np.interp(w, w_k, g1_k)
        f = Y * np.where(u > 0.5, 1.0 - half_g, half_g)
        df = (Y / X) * half_g1
    elif name == "fitted" and getattr(curve, "ramp", None) is not None:
        g, g1 = _ramp_shape(tuple(curve.ramp))
        w = np.where(u > 0.5, 1.0 - u, u)
        half_g, half_g1 = np.interp(w, _RAMP_W, g), np.interp(w, _RAMP_W, g1)
        f = Y * np.where(u > 0.5, 1.0 - half_g, half_g)
        df = (Y / X) * half_g1
    elif name == "fitted":
        from numpy.polynomial import Chebyshev, Polynomial

        coefficients = list(getattr(curve, "coefficients", ())) or [0.0]
        even = np.zeros(2 * len(coefficients) - 1)
        even[0::2] = coefficients  # c_k multiplies T_2k
        series = Chebyshev(even).convert(kind=Polynomial)
        p = Polynomial([0.0, 15.0 / 8.0, 0.0, -10.0 / 8.0, 0.0, 3.0 / 8.0]) + Polynomial([0.0, 1.0]) * Polynomial([1.0, 0.0, -1.0]) ** 3 * series
        s = 1.0 - 2.0 * u
        f = Y * (0.5 - 0.5 * p(s))
        df = (Y / X) * p.deriv()(s)  # d/dx = (ds/dx)·(−½Y)·p' = (Y/X)·p'
    elif name == "arcs":
        R = (X * X + Y * Y) / (4.0 * Y)
        near = np.where(x <= 0.5 * X, x, X - x)  # distance along x from the nearer end
        root = np.sqrt(R * R - near * near)
        f = np.where(x <= 0.5 * X, R - root, Y - R + root)
        df = near / root
    else:
        f = 0.5 * Y * (1.0 - np.cos(np.pi * u))
        df = 0.5 * Y * (np.pi / X) * np.sin(np.pi * u)
    return f, df


_RAMP_W = np.linspace(0.0, 0.5, 400001)


def _ramp_shape(ramp: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    """g and g' of a ramp member on _RAMP_W (trapezoidal integration of g'', normalised to g(½) = ½)."""
    a, b, d1, d2, d3 = ramp
    smooth = lambda t: (lambda c: c**3 * (10.0 - 15.0 * c + 6.0 * c * c))(np.clip(t, 0.0, 1.0))  # noqa: E731
    v = 2.0 * _RAMP_W
    h = smooth(_RAMP_W / a) * (1.0 + d1 * v + d2 * v**2 + d3 * v**3) * smooth((0.5 - _RAMP_W) / b)
    step = _RAMP_W[1] - _RAMP_W[0]
    g1 = np.concatenate([[0.0], np.cumsum(0.5 * step * (h[1:] + h[:-1]))])
    g = np.concatenate([[0.0], np.cumsum(0.5 * step * (g1[1:] + g1[:-1]))])
    return 0.5 * g / g[-1], 0.5 * g1 / g[-1]


def _profile_half(phi_h: float, sigma: float, L: float, h: float, n: int = 20001):
    """x, y, θ along the first half of a steering profile: φ = σs up to φ*, held for h, back to 0 at slope −σ.

    The kinematics of the rear-axle midpoint (θ' = tan φ / L, x' = cos θ, y' = sin θ) by the trapezoidal rule
    on n points per piece.
    """
    s1 = phi_h / sigma
    s = np.concatenate([np.linspace(0.0, s1, n), s1 + np.linspace(0.0, h, n)[1:], s1 + h + np.linspace(0.0, s1, n)[1:]])
    phi = np.interp(s, [0.0, s1, s1 + h, 2.0 * s1 + h], [0.0, phi_h, phi_h, 0.0])
    ds = np.diff(s)
    k = np.tan(phi) / L
    theta = np.concatenate([[0.0], np.cumsum(0.5 * ds * (k[1:] + k[:-1]))])
    x = np.concatenate([[0.0], np.cumsum(0.5 * ds * (np.cos(theta[1:]) + np.cos(theta[:-1])))])
    y = np.concatenate([[0.0], np.cumsum(0.5 * ds * (np.sin(theta[1:]) + np.sin(theta[:-1])))])
    return x, y, theta


def _profile_shape(profile: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(u, g, g') on the first half of a steering-profile member, from its kinematics integrated here.

    ``profile`` = (φ*, σ, L, Y): the hold length is the root that puts the inflection at y = Y/2
    (brentq on the integrated path); u = x/X with X twice the inflection's x, g = y/Y, g' = tan θ·X/Y.
    """
    phi_h, sigma, L, Y = profile
    hi = 1.0
    while _profile_half(phi_h, sigma, L, hi, 2001)[1][-1] < 0.5 * Y:
        hi *= 2.0
    h = brentq(lambda v: _profile_half(phi_h, sigma, L, v, 2001)[1][-1] - 0.5 * Y, 0.0, hi, xtol=1e-13)
    h = brentq(lambda v: _profile_half(phi_h, sigma, L, v)[1][-1] - 0.5 * Y, max(h - 1e-3, 0.0), h + 1e-3,
               xtol=1e-13) if h > 1e-3 else h
    x, y, theta = _profile_half(phi_h, sigma, L, h)
    X = 2.0 * x[-1]
    return x / X, y / Y, np.tan(theta) * X / Y


def _body_frame(dims: object) -> np.ndarray:
    """Body corners (a, l) in the order P = front right, front left, rear left, rear right."""
    W, TF, L, TB = vehicle_dims(dims)
    front, half = L + TF, 0.5 * W
    return np.array([[front, -half], [front, half], [-TB, half], [-TB, -half]])


def body_corners(dims: object, curve: object, X: float, Y: float, x: np.ndarray | float) -> np.ndarray:
    """Scene coordinates of the body corners at the poses ``x``: shape (..., 4, 2).

    Corner order: front right (P), front left, rear left, rear right.
    """
    x = np.asarray(x, dtype=float)
    y, dy = path(curve, X, Y, x)
    psi = np.arctan(dy) + np.pi
    c, s = np.cos(psi)[..., None], np.sin(psi)[..., None]
    ab = _body_frame(dims)
    a, l = ab[:, 0], ab[:, 1]
    px = x[..., None] + a * c - l * s
    py = y[..., None] + a * s + l * c
    return np.stack([px, py], axis=-1)


def box_corners(x0: float, x1: float, y0: float, y1: float) -> np.ndarray:
    """Corners of the axis-aligned box [x0, x1] × [y0, y1], counter-clockwise."""
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


# --------------------------------------------------------------------------
# convex polygon geometry
# --------------------------------------------------------------------------
def _edge_normals(poly: np.ndarray) -> np.ndarray:
    edges = np.roll(poly, -1, axis=-2) - poly
    normals = np.stack([edges[..., 1], -edges[..., 0]], axis=-1)
    return normals / np.linalg.norm(normals, axis=-1, keepdims=True)


def _points_to_edges(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Smallest distance from each point set (N, k, 2) to the edges of polygons (N, m, 2): (N,)."""
    a = poly[..., None, :, :]  # (N, 1, m, 2)
    b = np.roll(poly, -1, axis=-2)[..., None, :, :]
    p = points[..., :, None, :]  # (N, k, 1, 2)
    ab = b - a
    t = np.einsum("...d,...d->...", p - a, ab) / np.einsum("...d,...d->...", ab, ab)
    t = np.clip(t, 0.0, 1.0)
    closest = a + t[..., None] * ab
    return np.linalg.norm(p - closest, axis=-1).min(axis=(-1, -2))


def _project(poly: np.ndarray, axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(min, max) of the projections of polygons (N, k, 2) onto axes (N, a, 2): two (N, a) arrays."""
    ax, ay = axes[..., 0], axes[..., 1]
    lo = hi = None
    for k in range(poly.shape[-2]):
        p = poly[..., k, None, 0] * ax + poly[..., k, None, 1] * ay
        lo = p if lo is None else np.minimum(lo, p)
        hi = p if hi is None else np.maximum(hi, p)
    return lo, hi


def separation(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Separating-axis value of convex polygons A (N, k, 2) and B (m, 2) or (N, m, 2): (N,).

    The largest gap between their projections over all edge normals of both.
    Positive: they are apart, and the value is a lower bound of their
    distance.  Zero or negative: they touch or overlap, and the value is
    minus the penetration depth (exact for convex polygons).
    """
    A = np.asarray(A, dtype=float)
    B = np.broadcast_to(np.asarray(B, dtype=float), A.shape[:-2] + np.shape(B)[-2:])
    axes = np.concatenate([_edge_normals(A), _edge_normals(B)], axis=-2)
    amin, amax = _project(A, axes)
    bmin, bmax = _project(B, axes)
    return np.maximum(bmin - amax, amin - bmax).max(-1)


def convex_signed_distance(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Signed distance between convex polygons: A (N, k, 2) against B (m, 2) or (N, m, 2).

    Positive: the Euclidean distance between the two (closed) polygons (the
    smallest vertex-to-edge distance either way).  Zero: touching.
    Negative: minus the penetration depth, i.e. minus the length of the
    shortest translation that separates them (for convex polygons that
    translation lies along one of the edge normals, so the separating-axis
    test gives it exactly).
    """
    A = np.asarray(A, dtype=float)
    B = np.broadcast_to(np.asarray(B, dtype=float), A.shape[:-2] + np.shape(B)[-2:])
    sep = separation(A, B)
    apart = np.minimum(_points_to_edges(A, B), _points_to_edges(B, A))
    return np.where(sep > 0.0, apart, sep)


# --------------------------------------------------------------------------
# minimum over the path
# --------------------------------------------------------------------------
class _Sweep:
    """The body sampled at ``n`` poses x ∈ [0, X] (both ends included)."""

    def __init__(self, dims: object, curve: object, X: float, Y: float, n: int = N_SAMPLES) -> None:
        if n < 3:
            raise ValueError("need at least 3 poses")
        self.dims, self.curve, self.X, self.Y = dims, curve, float(X), float(Y)
        self.xs = np.linspace(0.0, self.X, n)
        self.C = body_corners(dims, curve, X, Y, self.xs)  # (n, 4, 2)
        # The largest move of any body point between neighbouring samples is the
        # largest corner move (a rigid motion's displacement is affine in the point,
        # so its norm peaks at a vertex).  Every quantity minimised here (signed
        # distance, extent) changes by at most that much, so twice it is a safe
        # margin for "could hide a lower minimum between samples".
        step = np.linalg.norm(np.diff(self.C, axis=0), axis=-1).max()
        self.margin = 2.0 * float(step) + 1e-12
        self.xmin = self.C[..., 0].min(-1)
        self.xmax = self.C[..., 0].max(-1)
        self.ymin = self.C[..., 1].min(-1)
        self.ymax = self.C[..., 1].max(-1)
        # Separating axes against any axis-aligned box: the body's two edge
        # directions (a rectangle's opposite edges give the same axis) and x, y.
        # The body's projections onto them do not depend on the box.
        body_axes = _edge_normals(self.C)[:, :2, :]
        xy = np.broadcast_to(np.eye(2), (n, 2, 2))
        self.axes = np.concatenate([body_axes, xy], axis=1)  # (n, 4, 2)
        self.amin, self.amax = _project(self.C, self.axes)

    def corners(self, x: np.ndarray) -> np.ndarray:
        return body_corners(self.dims, self.curve, self.X, self.Y, x)

    def minimum(
        self,
        fn: Callable[[np.ndarray], np.ndarray],
        lower: np.ndarray | None = None,
        decide: float | None = None,
        max_refine: int = 64,
        zoom: int = 65,
        iterations: int = 12,
    ) -> float:
        """min over the path of fn(corners), fn mapping (..., 4, 2) corners to (...) values.

        ``lower``, if given, is a lower bound of fn at every sample; samples
        whose bound cannot come within the margin of the best value are not
        evaluated.  Sampled local minima within the margin of the smallest
        sample are refined together over their two neighbouring intervals by
        repeated zooming: ``zoom`` evenly spaced poses over the bracket, then
        the bracket narrowed to the best one's two neighbours (a factor 32 a
        step), until it is shorter than 1e-13 m.

        With ``decide`` = c, only the comparison "minimum ≥ c" is wanted: the
        unrefined sampled minimum is returned as soon as it settles that
        (below c, or at least one margin above it).
        """
        n = self.xs.size
        if lower is None:
            v = fn(self.C)
        else:
            # An upper bound of the minimum from every 50th sample (the end pose
            # too) and the sample with the smallest bound; then evaluate only the
            # samples whose bound does not rule them out.
            v = np.array(lower, dtype=float)
            probe = np.zeros(n, dtype=bool)
            probe[::50] = True
            probe[-1] = True
            probe[int(np.argmin(v))] = True
            exact = fn(self.C[probe])
            upper = float(exact.min())
            need = (v < upper + self.margin) & ~probe
            v[probe] = exact
            v[need] = fn(self.C[need])
        best = float(v.min())
        if decide is not None and (best < decide or best >= decide + self.margin):
            return best
        left = np.r_[True, v[1:] <= v[:-1]]
        right = np.r_[v[:-1] <= v[1:], True]
        cand = np.flatnonzero(left & right & (v <= best + self.margin))
        cand = cand[np.argsort(v[cand], kind="stable")][:max_refine]
        a = self.xs[np.maximum(cand - 1, 0)]
        b = self.xs[np.minimum(cand + 1, n - 1)]
        rows = np.arange(cand.size)
        for _ in range(iterations):
            # a grid of `zoom` points over each bracket; keep the best point's two neighbours
            t = a[:, None] + (b - a)[:, None] * np.linspace(0.0, 1.0, zoom)
            f = fn(self.corners(t)).reshape(t.shape)
            j = np.argmin(f, axis=1)
            best = min(best, float(f[rows, j].min()))
            a = t[rows, np.maximum(j - 1, 0)]
            b = t[rows, np.minimum(j + 1, zoom - 1)]
            if float((b - a).max()) < 1e-13:
                break
        return best

    def clearance_to_box(self, box: tuple[float, float, float, float], decide: float | None = None) -> float:
        """Min signed distance over the path between the body and the box (x0, x1, y0, y1)."""
        quad = box_corners(*box)
        bmin, bmax = _project(np.broadcast_to(quad, self.C.shape), self.axes)
        lower = np.maximum(bmin - self.amax, self.amin - bmax).max(-1)  # = separation(self.C, quad)
        return self.minimum(lambda C: convex_signed_distance(C, quad), lower, decide)


def clearance_to_box(
    dims: object, curve: object, X: float, Y: float, box: tuple[float, float, float, float], n: int = N_SAMPLES
) -> float:
    """Clearance (min signed distance over the manoeuvre) between the body and box (x0, x1, y0, y1)."""
    return _Sweep(dims, curve, X, Y, n).clearance_to_box(box)


def _band(dims: object, Y: float, parked: object) -> tuple[float, float, float]:
    W, TF, L, TB = vehicle_dims(dims)
    Wp, TLp = parked_dims(parked, W, TF + L + TB)
    top = Y + 0.5 * W
    return top - Wp, top, TLp


def _bisect(pred: Callable[[float], bool], good: float, bad: float) -> float:
    """The boundary between ``good`` (pred True) and ``bad`` (pred False), to BISECT_TOL."""
    if not pred(good) or pred(bad):
        raise AssertionError("bisection bracket is wrong")
    while abs(bad - good) > BISECT_TOL:
        mid = 0.5 * (good + bad)
        if pred(mid):
            good = mid
        else:
            bad = mid
    return 0.5 * (good + bad)


# --------------------------------------------------------------------------
# the parking limits
# --------------------------------------------------------------------------
def start_offset_max(
    dims: object, curve: object, X: float, Y: float, clearance: float = 0.0, parked: object = None, n: int = N_SAMPLES
) -> float:
    """Largest Δx1 (car 1's rear edge, relative to the start of the rear axle) with clearance ≥ ``clearance``.

    Car 1 is taken as semi-infinite towards −x (x ∈ [Δx1 − 10 km, Δx1]), so
    its far end never matters and the clearance is monotone in Δx1; only the
    parked cars' width Wp is used from ``parked``.  With clearance 0 the
    result is the offset at which the body just touches car 1.
    """
    if clearance < 0:
        raise ValueError("clearance must be >= 0")
    y0, y1, _ = _band(dims, Y, parked)
    sweep = _Sweep(dims, curve, X, Y, n)

    def ok(dx1: float) -> bool:
        box = (dx1 - SEMI_INFINITE, dx1, y0, y1)
        return sweep.clearance_to_box(box, decide=clearance) >= clearance

    c = clearance
    return _bisect(ok, float(sweep.xmin.min()) - c - 1.0, float(sweep.xmax.max()) + c + 1.0)


def car2_front_min(
    dims: object, curve: object, X: float, Y: float, clearance: float = 0.0, parked: object = None, n: int = N_SAMPLES
) -> float:
    """Smallest x = p of car 2's front edge with clearance ≥ ``clearance`` to the body.

    Car 2 is taken as semi-infinite towards +x (x ∈ [p, p + 10 km]); only
    the parked cars' width Wp is used from ``parked``.  Always ≥ X + TB +
    clearance when Wp > 0 (the end pose's rear edge).
    """
    if clearance < 0:
        raise ValueError("clearance must be >= 0")
    y0, y1, _ = _band(dims, Y, parked)
    sweep = _Sweep(dims, curve, X, Y, n)

    def ok(p: float) -> bool:
        box = (p, p + SEMI_INFINITE, y0, y1)
        return sweep.clearance_to_box(box, decide=clearance) >= clearance

    c = clearance
    return _bisect(ok, float(sweep.xmax.max()) + c + 1.0, float(sweep.xmin.min()) - c - 1.0)


def gap_min(
    dims: object, curve: object, X: float, Y: float, clearance: float = 0.0, parked: object = None, n: int = N_SAMPLES
) -> float:
    """Smallest gap Δx2 (car 1's rear edge to car 2's front edge) admitting the park with ``clearance`` to both.

    = car2_front_min − start_offset_max, the start placed as far forward
    (towards car 2) as car 1 allows.
    """
    return car2_front_min(dims, curve, X, Y, clearance, parked, n) - start_offset_max(
        dims, curve, X, Y, clearance, parked, n
    )


def corner_test(
    dims: object, curve: object, X: float, Y: float, parked: object = None, n: int = N_SAMPLES
) -> float | None:
    """The paper's Δx1_max (eq. 27–28): x_P where the front right corner P first reaches y = Y + W/2 − Wp.

    The first x along the path at which y_P(x) ≥ Y + W/2 − Wp (found on the
    samples, then by Brent's method between the two samples around it);
    returns x_P there.  If P is already at or beyond that line at the start
    (Y + W/2 − Wp ≤ W/2) the answer is x_P at x = 0, i.e. −(L + TF).  None if
    P never reaches the line.
    """
    y0, _, _ = _band(dims, Y, parked)
    xs = np.linspace(0.0, X, n)
    s = body_corners(dims, curve, X, Y, xs)[..., 0, 1] - y0
    hit = np.flatnonzero(s >= 0.0)
    if hit.size == 0:
        return None
    i = int(hit[0])
    if i == 0:
        root = 0.0
    else:
        root = brentq(lambda t: float(body_corners(dims, curve, X, Y, t)[0, 1]) - y0, xs[i - 1], xs[i], xtol=1e-14)
    return float(body_corners(dims, curve, X, Y, root)[0, 0])


def clearances(
    dims: object,
    curve: object,
    X: float,
    Y: float,
    start_offset: float,
    gap: float,
    kerb: float | None = None,
    parked: object = None,
    n: int = N_SAMPLES,
) -> dict[str, float | None]:
    """Clearances over the whole manoeuvre, with the parked cars at their real length TLp.

    Keys: ``car1``, ``car2`` (signed distances, < 0 when overlapping at some
    pose), ``kerb`` (kerb distance D beyond the parked line minus the body's
    highest reach above Y + W/2; None without a kerb), ``road_sweep`` =
    max(0, −W/2 − lowest y of the body), ``kerb_swing`` = max(0, highest y of
    the body − (Y + W/2)).
    """
    W = vehicle_dims(dims)[0]
    y0, y1, TLp = _band(dims, Y, parked)
    sweep = _Sweep(dims, curve, X, Y, n)
    car1 = sweep.clearance_to_box((start_offset - TLp, start_offset, y0, y1))
    p = start_offset + gap
    car2 = sweep.clearance_to_box((p, p + TLp, y0, y1))
    lowest = sweep.minimum(lambda C: C[..., 1].min(-1))
    highest = -sweep.minimum(lambda C: -C[..., 1].max(-1))
    line = Y + 0.5 * W
    return {
        "car1": car1,
        "car2": car2,
        "kerb": None if kerb is None else line + float(kerb) - highest,
        "road_sweep": max(0.0, -0.5 * W - lowest),
        "kerb_swing": max(0.0, highest - line),
    }


def collides(
    dims: object,
    curve: object,
    X: float,
    Y: float,
    start_offset: float,
    gap: float,
    kerb: float | None = None,
    parked: object = None,
    clearance: float = 0.0,
    n: int = N_SAMPLES,
) -> bool:
    """True if the clearance to car 1, car 2 or the kerb (if any) is below ``clearance``.

    Touching (clearance exactly 0) is not a collision at ``clearance=0``.
    """
    c = clearances(dims, curve, X, Y, start_offset, gap, kerb, parked, n)
    values = [c["car1"], c["car2"]] + ([] if c["kerb"] is None else [c["kerb"]])
    return any(v < clearance for v in values)


# --------------------------------------------------------------------------
# the one-move limit by brute force: two arcs of the minimum radius
# --------------------------------------------------------------------------
def two_arc_poses(R: float, turn: float, n: int = 4001) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Poses (x, y, heading) of the two-arc S-curve park, in the parked frame, from the lane to the parked pose.

    Parked frame: the rear-axle midpoint parked at the origin, the front towards
    +x (car 1), the road towards +y.  The final arc turns about (0, R) by
    ``turn`` radians, the first (steering reversed at the inflection) about the
    mirror centre by the same angle; the lane pose is at (2R sin turn, 2R(1 − cos turn)),
    heading 0.  Written out here independently of ffplan.
    """
    t = np.linspace(0.0, turn, n)
    # final arc, going back in time from the parked pose: rotation t about (0, R)
    x2, y2, h2 = R * np.sin(t), R - R * np.cos(t), t
    xm, ym = R * np.sin(turn), R * (1.0 - np.cos(turn))
    cx, cy = xm + R * np.sin(turn), ym - R * np.cos(turn)
    x1, y1, h1 = cx - R * np.sin(turn - t), cy + R * np.cos(turn - t), turn - t
    x = np.concatenate([x1[::-1], x2[::-1]])
    y = np.concatenate([y1[::-1], y2[::-1]])
    h = np.concatenate([h1[::-1], h2[::-1]])
    return x, y, h


def _reach_in_band(P: np.ndarray, y0: float, y1: float) -> np.ndarray:
    """Largest x of convex polygons P (N, k, 2) within the band y0 ≤ y ≤ y1 (−inf where they miss it): (N,)."""
    x, y = P[..., 0], P[..., 1]
    inside = (y >= y0) & (y <= y1)
    best = np.where(inside, x, -np.inf).max(-1)
    xn, yn = np.roll(x, -1, axis=-1), np.roll(y, -1, axis=-1)
    for line in (y0, y1):
        dy = yn - y
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (line - y) / dy
        ok = (dy != 0) & (t >= 0) & (t <= 1)
        best = np.maximum(best, np.where(ok, x + np.where(ok, t, 0.0) * (xn - x), -np.inf).max(-1))
    return best


def _reach(C: np.ndarray, c: float, y0: float, y1: float) -> np.ndarray:
    """Largest x of the body C (N, 4, 2) grown by the distance c (a rounded rectangle) within the band: (N,).

    A parked car occupying x ≥ d in the band keeps the clearance c exactly when d ≥ this.
    """
    best = _reach_in_band(C, y0, y1)
    if c > 0:
        nxt = np.roll(C, -1, axis=-2)
        edge = nxt - C
        normal = np.stack([edge[..., 1], -edge[..., 0]], axis=-1)  # outward for counter-clockwise corners
        normal = normal / np.linalg.norm(normal, axis=-1, keepdims=True) * c
        for k in range(4):
            quad = np.stack([C[:, k], nxt[:, k], nxt[:, k] + normal[:, k], C[:, k] + normal[:, k]], axis=1)
            best = np.maximum(best, _reach_in_band(quad, y0, y1))
        # discs of radius c about the corners
        dy = np.maximum(np.maximum(y0 - C[..., 1], C[..., 1] - y1), 0.0)
        disc = np.where(dy <= c, C[..., 0] + np.sqrt(np.maximum(c * c - dy * dy, 0.0)), -np.inf)
        best = np.maximum(best, disc.max(-1))
    return best


def two_arc_gap(dims: object, R: float, turn: float, clearance: float = 0.0, parked_width: float | None = None,
                n: int = 2001) -> tuple[float, float]:
    """(d, e) of the two-arc park: the nearest car 1's rear edge (x = d) and car 2's front edge (x = −e) may be.

    For each pose the body rectangle grown by the clearance (corners rounded) is
    cut by the parked cars' band −W/2 ≤ y ≤ Wp − W/2 of the parked frame
    (:func:`two_arc_poses`); d is its largest x over the poses, e its largest −x.
    The maximum over the sampled poses is refined by zooming into the
    neighbouring intervals of the best samples (to 1e-12 rad).
    """
    W, TF, L, TB = vehicle_dims(dims)
    Wp = W if parked_width is None else float(parked_width)
    ab = np.array([[L + TF, -0.5 * W], [L + TF, 0.5 * W], [-TB, 0.5 * W], [-TB, -0.5 * W]])
    y0, y1 = -0.5 * W, Wp - 0.5 * W

    def corners(x: np.ndarray, y: np.ndarray, h: np.ndarray, sign: float) -> np.ndarray:
        c, s = np.cos(h)[:, None], np.sin(h)[:, None]
        px = x[:, None] + ab[:, 0] * c - ab[:, 1] * s
        py = y[:, None] + ab[:, 0] * s + ab[:, 1] * c
        if sign < 0:  # mirror x: keep the corners counter-clockwise
            return np.stack([-px, py], axis=-1)[:, ::-1]
        return np.stack([px, py], axis=-1)

    def pose(u: np.ndarray):
        # u in [0, 2]: 0..1 along the first arc (from the lane), 1..2 along the final arc
        u = np.asarray(u, dtype=float)
        xm, ym = R * np.sin(turn), R * (1.0 - np.cos(turn))
        cx, cy = xm + R * np.sin(turn), ym - R * np.cos(turn)
        t1 = turn * np.clip(u, 0.0, 1.0)
        t2 = turn * (1.0 - np.clip(u - 1.0, 0.0, 1.0))
        first = u <= 1.0
        x = np.where(first, cx - R * np.sin(t1), R * np.sin(t2))
        y = np.where(first, cy + R * np.cos(t1), R - R * np.cos(t2))
        h = np.where(first, t1, t2)
        return x, y, h

    out = []
    for sign in (1.0, -1.0):
        def g(u: np.ndarray) -> np.ndarray:
            return _reach(corners(*pose(u), sign), clearance, y0, y1)

        grid = np.linspace(0.0, 2.0, n)
        v = g(grid)
        best = float(v.max())
        order = np.argsort(-v)[:6]
        for i in order:
            a, b = grid[max(i - 1, 0)], grid[min(i + 1, n - 1)]
            for _ in range(12):
                t = np.linspace(a, b, 33)
                f = g(t)
                j = int(np.argmax(f))
                best = max(best, float(f[j]))
                a, b = t[max(j - 1, 0)], t[min(j + 1, 32)]
                if b - a < 1e-12:
                    break
        out.append(best)
    return out[0], out[1]


# --------------------------------------------------------------------------
# `python tests/oracle_parking.py`: the oracle beside the paper's Table I
# --------------------------------------------------------------------------
_TABLE_I = {
    # name: ((W, TF, L, TB), Y, {curve: (printed X, printed Δx1_max, printed Δx2_min)})
    "truck": (
        (2.5, 1.3, 6.2, 2.5),
        3.5,
        {"quintic": (11.86, 1.41, 12.95), "cubic": (12.46, 2.14, 12.82), "cosine": (11.37, 1.32, 12.55)},
    ),
    "car": (
        (1.6, 0.6, 2.4, 0.8),
        2.4,
        {"quintic": (6.00, 1.27, 5.53), "cubic": (6.42, 1.72, 5.50), "cosine": (5.82, 1.31, 5.31)},
    ),
    "robot": (
        (1.5, 0.2, 1.1, 0.2),
        2.0,
        {"quintic": (3.58, 0.80, 2.98), "cubic": (3.97, 0.96, 3.21), "cosine": (3.60, 0.79, 3.01)},
    ),
}


def _print_table_i() -> None:  # pragma: no cover - a report, not a test
    print("At the printed X. corner = eq. 27-28; full = whole footprint, clearance 0 / 0.05;")
    print("gap = car2_front_min - start_offset_max. Printed values are the paper's, for comparison only.")
    print(
        f"{'':14s}{'X':>7s} | {'dx1 printed':>11s} {'corner':>8s} {'full':>8s} {'full.05':>8s} |"
        f" {'dx2 printed':>11s} {'gap':>8s} {'gap.05':>8s}"
    )
    for name, (dims, Y, cols) in _TABLE_I.items():
        for curve, (X, dx1, dx2) in cols.items():
            corner = corner_test(dims, curve, X, Y)
            full0 = start_offset_max(dims, curve, X, Y)
            full5 = start_offset_max(dims, curve, X, Y, 0.05)
            gap0 = car2_front_min(dims, curve, X, Y) - full0
            gap5 = car2_front_min(dims, curve, X, Y, 0.05) - full5
            print(
                f"{name + ' ' + curve:14s}{X:7.2f} | {dx1:11.2f} {corner:8.4f} {full0:8.4f} {full5:8.4f} |"
                f" {dx2:11.2f} {gap0:8.4f} {gap5:8.4f}"
            )


if __name__ == "__main__":  # pragma: no cover
    _print_table_i()

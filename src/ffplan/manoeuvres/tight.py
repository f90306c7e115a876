"""Tight spaces: parallel parking and moving off in several moves (forward and reverse inside the gap).

Scheme
------
Below the one-move limit (:mod:`ffplan.manoeuvres.one_move`) a park takes
several moves. ffplan plans the *escape* — leaving the parked pose forwards
into the lane — and the park is that escape reversed in time (every leg driven
backwards in the opposite gear with the same steering), so that ``moveoff`` and
``park`` agree by construction.

The escape, in the parked frame (the rear-axle midpoint parked at the origin, the
front towards car 1 at +x, the road towards +y; the parked cars occupy the band
−W/2 ≤ y ≤ Wp − W/2, car 1 from x = d1 on, car 2 up to x = −e2):

1. From the parked pose, either reverse at full lock to the right (the heading
   grows, the rear swings towards the kerb) until the body comes within the
   clearance c of car 2 or the kerb — the parked pose then has its front c from
   car 1 —, or start forwards with the rear c from car 2.
2. Forward at full left lock until the body comes within c of car 1, reverse at
   full right lock until within c of car 2 or the kerb, and so on;
3. until a forward move clears car 1: left lock up to a heading θa, a straight,
   and right lock back to heading 0, arriving on the lane line at the offset Y
   exactly (the smallest θa whose whole move keeps c).

Every leg is an arc of the minimum radius R = L / tan φmax (eq. 3-5 with
|φ| = φmax) or a straight. Each leg ends at the exact first contact: the signed
distance from the whole body rectangle to car 1, car 2 and the kerb
(:func:`ffplan.footprint.rect_box_signed_distance`, exact for the rectangle)
is evaluated on a grid of the distance travelled fine enough that no body point
moves more than 1 cm between samples, local minima near c are refined, and the
contact is located by Brent's method to 1e-10 m. The grid is screened first: a
body point moves at most lip = √((R + W/2)² + max(L + TF, TB)²) / R metres per
metre driven at full lock, so every 16th sample and this bound prove most cells
far from contact, and only the others are evaluated. The steering is changed at
standstill between legs (eq. 8).

Arcs are placed as :class:`~ffplan.route.Leg` shapes y = f(x) (:class:`Arc`),
at most 60° each, so clearance, CSV, trajectory and pictures work on them as on
any leg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ffplan import defaults
from ffplan.footprint import Rect, rect_box_signed_distance
from ffplan.records import record
from ffplan.route import Leg, Route, Straight
from ffplan.vehicle import Vehicle

# The park and moveoff answers live in ffplan.manoeuvres.moves (a one-move answer does not import this
# module); their names are kept here too.
from ffplan.manoeuvres.moves import (  # noqa: E402,F401
    MOVES_KEYS,
    MultiMoveOffPlan,
    MultiMoveParkPlan,
    _count,
    _extend,
    _leg_min,
    _pose_dict,
    moves_keys,
    plan_moveoff_moves,
    plan_park_moves,
    worst_clearance,
)

__all__ = ["Arc", "Motion", "MultiMovePlan", "plan_escape", "escape_legs", "smallest_gap", "DEFAULT_MAX_MOVES"]

FloatArray = NDArray[np.float64]

#: Default largest number of moves for a park or a move-off.
DEFAULT_MAX_MOVES = defaults.MAX_MOVES
#: Largest heading (from the parked line) a move may reach, radians.
_MAX_HEADING = math.radians(85.0)
#: Largest arc in one leg (y = f(x) needs less than 90°), radians.
_MAX_ARC = math.radians(60.0)
#: Largest movement of any body point between two samples of a contact search, m.
_SAMPLE_MOVE = 0.01
#: Far away, for semi-infinite obstacles, m.
_FAR = 1.0e4
#: Step of the heading θa searched for the final move, radians.
_FINISH_STEP = math.radians(2.0)
#: Bisections of θa after the scan (2° / 2⁹ ≈ 0.004°).
_FINISH_BISECTIONS = 9
#: Cells of each zoom of a local minimum (each zoom narrows it 32-fold), and at most this many zooms.
_ZOOM = 64
_ZOOM_ROUNDS = 7
#: Fine samples per cell of the first, coarse pass of a contact search (see :meth:`_Scene.screened_distances`).
_SCREEN = 16
#: A straight back before leaving (:func:`straight_back_escape`) goes at most this many vehicle lengths, and
#: its length is bisected this many times (to ~1e-7 of that span).
_STRAIGHT_BACK_LENGTHS = 3.0
_STRAIGHT_BACK_BISECTIONS = 24


@record(slots=True)
class Arc:
    """A circular arc of radius ``radius`` from the origin along +x, turning left (``sign`` +1) or right (−1).

    y = sign·(R − √(R² − x²)) for 0 ≤ x ≤ R sin(sweep); sweep < 90°. Exact derivatives.
    """

    radius: float
    sweep: float
    sign: int = 1

    @property
    def x_start(self) -> float:
        return 0.0

    @property
    def x_end(self) -> float:
        return self.radius * math.sin(self.sweep)

    def _root(self, x: ArrayLike) -> FloatArray:
        x = np.asarray(x, dtype=float)
        return np.sqrt(np.maximum(self.radius**2 - x * x, 1e-300))

    def y(self, x: ArrayLike) -> FloatArray:
        return self.sign * (self.radius - self._root(x))

    def dy(self, x: ArrayLike) -> FloatArray:
        return self.sign * np.asarray(x, dtype=float) / self._root(x)

    def d2y(self, x: ArrayLike) -> FloatArray:
        return self.sign * self.radius**2 / self._root(x) ** 3

    def d3y(self, x: ArrayLike) -> FloatArray:
        return self.sign * 3.0 * self.radius**2 * np.asarray(x, dtype=float) / self._root(x) ** 5


@record(slots=True)
class Motion:
    """One leg of constant steering: ``gear`` +1 forwards / −1 reverse, ``steer`` −1, 0, +1 (of full lock), m."""

    gear: int
    steer: int
    length: float
    move: int


def _advance(pose: tuple[float, float, float], gear: int, k: float, t: ArrayLike):
    """Poses after driving a distance t ≥ 0 in ``gear`` with curvature k = tan φ / L (1/m, + left)."""
    x0, y0, h0 = pose
    t = np.asarray(t, dtype=float)
    u = gear * t
    if k == 0.0:
        return x0 + u * math.cos(h0), y0 + u * math.sin(h0), np.full_like(u, h0)
    h = h0 + k * u
    return x0 + (np.sin(h) - math.sin(h0)) / k, y0 - (np.cos(h) - math.cos(h0)) / k, h


def _brent_root(f, a: float, b: float, xtol: float = 1e-12, maxiter: int = 200) -> float:
    """A root of f in [a, b] with f(a), f(b) of opposite signs (or one zero), by Brent's method (zeroin).

    Bisection, secant and inverse quadratic steps, the bracket kept; plain floats, so the contact searches
    need no scipy import (a cold ``ffplan park`` of several moves starts faster).
    """
    fa, fb = f(a), f(b)
    if fa == 0.0:
        return a
    if fb == 0.0:
        return b
    if fa * fb > 0.0:
        raise ValueError("f(a) and f(b) must have opposite signs")
    c, fc = a, fa
    d = e = b - a
    for _ in range(maxiter):
        if fb * fc > 0.0:
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol = 2.0 * 2.2e-16 * abs(b) + 0.5 * xtol
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0:
            return b
        if abs(e) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:  # secant
                p, q = 2.0 * m * s, 1.0 - s
            else:  # inverse quadratic interpolation
                q, r = fa / fc, fb / fc
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            else:
                p = -p
            if 2.0 * p < min(3.0 * m * q - abs(tol * q), abs(e * q)):
                e, d = d, p / q
            else:
                d = e = m
        else:
            d = e = m
        a, fa = b, fb
        b += d if abs(d) > tol else (tol if m > 0 else -tol)
        fb = f(b)
    return b


def _fminbound(f, lo: float, hi: float, xatol: float = 1e-12, maxfun: int = 500) -> tuple[float, float]:
    """The minimum of f on [lo, hi] (its abscissa and value) by Brent's bounded method (golden section and
    parabolic steps, as scipy's ``minimize_scalar(method="bounded")``), in plain floats."""
    sqrt_eps = math.sqrt(2.2e-16)
    golden = 0.5 * (3.0 - math.sqrt(5.0))
    a, b = lo, hi
    fulc = nfc = xf = a + golden * (b - a)
    rat = e = 0.0
    fx = f(xf)
    num = 1
    ffulc = fnfc = fx
    xm = 0.5 * (a + b)
    tol1 = sqrt_eps * abs(xf) + xatol / 3.0
    tol2 = 2.0 * tol1
    while abs(xf - xm) > (tol2 - 0.5 * (b - a)):
        use_golden = True
        if abs(e) > tol1:
            use_golden = False
            r = (xf - nfc) * (fx - ffulc)
            q = (xf - fulc) * (fx - fnfc)
            p = (xf - fulc) * q - (xf - nfc) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            r, e = e, rat
            if abs(p) < abs(0.5 * q * r) and q * (a - xf) < p < q * (b - xf):
                rat = p / q
                x = xf + rat
                if (x - a) < tol2 or (b - x) < tol2:
                    rat = tol1 if xm >= xf else -tol1
            else:
                use_golden = True
        if use_golden:
            e = (a - xf) if xf >= xm else (b - xf)
            rat = golden * e
        x = xf + (1.0 if rat >= 0 else -1.0) * max(abs(rat), tol1)
        fu = f(x)
        num += 1
        if fu <= fx:
            if x >= xf:
                a = xf
            else:
                b = xf
            fulc, ffulc = nfc, fnfc
            nfc, fnfc = xf, fx
            xf, fx = x, fu
        else:
            if x < xf:
                a = x
            else:
                b = x
            if fu <= fnfc or nfc == xf:
                fulc, ffulc = nfc, fnfc
                nfc, fnfc = x, fu
            elif fu <= ffulc or fulc == xf or fulc == nfc:
                fulc, ffulc = x, fu
        xm = 0.5 * (a + b)
        tol1 = sqrt_eps * abs(xf) + xatol / 3.0
        tol2 = 2.0 * tol1
        if num >= maxfun:
            break
    return xf, fx


def _rect_box_distance(x: float, y: float, h: float, front: float, rear: float, half: float,
                       box: tuple[float, float, float, float]) -> float:
    """:func:`ffplan.footprint.rect_box_signed_distance` for one pose, in plain floats (for root finding), m.

    The body −rear ≤ a ≤ front, |l| ≤ half about (x, y) at heading h (rad); the box (x_min, x_max, y_min, y_max).
    Apart: the smallest vertex-to-polygon distance either way; overlapping: minus the smallest overlap on the
    four separating axes.
    """
    x0, x1, y0, y1 = box
    c, s = math.cos(h), math.sin(h)
    apart = math.inf
    bx, by = [], []
    for a, l in ((front, -half), (front, half), (-rear, half), (-rear, -half)):
        px, py = x + a * c - l * s, y + a * s + l * c
        bx.append(px)
        by.append(py)
        dx = max(x0 - px, px - x1, 0.0)
        dy = max(y0 - py, py - y1, 0.0)
        apart = min(apart, math.hypot(dx, dy))
    along, across = [], []
    for qx, qy in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
        a = (qx - x) * c + (qy - y) * s
        l = -(qx - x) * s + (qy - y) * c
        along.append(a)
        across.append(l)
        da = max(-rear - a, a - front, 0.0)
        dl = max(-half - l, l - half, 0.0)
        apart = min(apart, math.hypot(da, dl))
    overlap = min(max(bx) - x0, x1 - min(bx), max(by) - y0, y1 - min(by),
                  front - min(along), max(along) + rear, half - min(across), max(across) + half)
    return -overlap if overlap > 0.0 else apart


@dataclass
class _Scene:
    """The obstacles of the parked frame and the body, for distances."""

    vehicle: Vehicle
    boxes: dict[str, tuple[float, float, float, float]]
    clearance: float
    #: Contacts already found, by (pose, gear, steer, limit): the final move and the next forward move of an
    #: escape start with the same left-lock search.
    _contacts: dict = field(default_factory=dict, repr=False)

    @property
    def R(self) -> float:
        return self.vehicle.r_min

    def distance_at(self, name: str, pose, gear: int, k: float, s: float) -> float:
        """Signed distance to obstacle ``name`` after driving s m from ``pose`` (plain floats), m."""
        x0, y0, h0 = pose
        u = gear * s
        if k == 0.0:
            x, y, h = x0 + u * math.cos(h0), y0 + u * math.sin(h0), h0
        else:
            h = h0 + k * u
            x, y = x0 + (math.sin(h) - math.sin(h0)) / k, y0 - (math.cos(h) - math.cos(h0)) / k
        v = self.vehicle
        return _rect_box_distance(x, y, h, v.wheelbase + v.front_overhang, v.rear_overhang, 0.5 * v.width,
                                  self.boxes[name])

    def distances(self, x, y, h) -> dict[str, FloatArray]:
        """Signed distance to each obstacle at the poses (arrays of shape (n,)), one broadcast evaluation, m."""
        v = self.vehicle
        names = list(self.boxes)
        box = np.array([self.boxes[n] for n in names], dtype=float)[:, :, None]  # (K, 4, 1)
        x, y, h = (np.asarray(a, dtype=float)[None, :] for a in (x, y, h))
        d = rect_box_signed_distance(x, y, np.cos(h), np.sin(h), v.wheelbase + v.front_overhang, v.rear_overhang,
                                     0.5 * v.width, box[:, 0], box[:, 1], box[:, 2], box[:, 3])
        return {name: d[i] for i, name in enumerate(names)}

    def screened_distances(self, x, y, h, legs: list[tuple[int, float]],
                           reject_below: float | None = None,
                           stop_below: float | None = None) -> dict[str, FloatArray] | None:
        """:meth:`distances` at the fine samples that can matter, ``inf`` at those that provably cannot, m.

        ``legs``: (number of samples, sample spacing in metres driven) of each leg, whose samples lie end to end
        in ``x``, ``y``, ``h`` (arrays of shape (n,)). Every ``_SCREEN``-th sample of each leg (and its last) is
        evaluated first. Between two of them, t apart, the distance can fall at most lip·t/2 below their mean
        (a body point moves at most ``lip`` m per metre driven, :meth:`lipschitz`), so a cell whose lower bound
        (g_i + g_j − lip·t) / 2 exceeds c + ``_SAMPLE_MOVE`` holds no sample below c and no local minimum the
        contact searches would refine: its inner samples are not evaluated. Exact where it matters, and an
        order of magnitude fewer evaluations away from the obstacles. With ``reject_below``: None as soon as
        a coarse sample is below it (the caller only asks whether every sample stays above). With
        ``stop_below`` (a first-contact search): nothing after the first coarse sample below it, for any
        obstacle, is evaluated (``inf`` there): the first contact lies before it.
        """
        n = int(np.size(x))
        if n <= 2 * _SCREEN:
            return self.distances(x, y, h)
        starts = np.cumsum([0] + [m for m, _ in legs])
        coarse = np.unique(np.concatenate([np.r_[np.arange(o, o + m, _SCREEN), o + m - 1]
                                           for o, (m, _) in zip(starts[:-1], legs) if m > 0]))
        spacing = np.concatenate([np.full(m, ds) for m, ds in legs])
        leg_of = np.repeat(np.arange(len(legs)), [m for m, _ in legs])
        xc, yc, hc = (np.asarray(a, dtype=float)[coarse] for a in (x, y, h))
        dc = self.distances(xc, yc, hc)
        if reject_below is not None and any(float(v.min()) < reject_below for v in dc.values()):
            return None
        i, j = coarse[:-1], coarse[1:]
        same = leg_of[i] == leg_of[j]
        width = (j - i) * spacing[i]
        bound = self.clearance + _SAMPLE_MOVE
        lip = self.lipschitz()
        far = np.ones(i.size, dtype=bool)
        for values in dc.values():
            far &= 0.5 * (values[:-1] + values[1:] - lip * width) > bound
        far |= ~same
        if stop_below is not None:
            hits = [np.flatnonzero(v[1:] < stop_below) for v in dc.values()]  # the start may touch
            hits = [int(h[0]) + 1 for h in hits if h.size]
            if hits:
                cut = min(hits)
                far[cut:] = True
                for values in dc.values():
                    values[cut + 1:] = np.inf
        # the inner samples of the cells that are not far: +1 after each such cell's start, −1 at its end
        mark = np.zeros(n + 1, dtype=int)
        np.add.at(mark, i[~far] + 1, 1)
        np.add.at(mark, j[~far], -1)
        need = np.cumsum(mark)[:n] > 0
        need[coarse] = False
        out = {name: np.full(n, np.inf) for name in dc}
        for name, values in dc.items():
            out[name][coarse] = values
        if need.any():
            fine = np.flatnonzero(need)
            df = self.distances(*(np.asarray(a, dtype=float)[fine] for a in (x, y, h)))
            for name, values in df.items():
                out[name][fine] = values
        return out

    def distance_to(self, name: str, x, y, h) -> FloatArray:
        v = self.vehicle
        return rect_box_signed_distance(x, y, np.cos(h), np.sin(h), v.wheelbase + v.front_overhang, v.rear_overhang,
                                        0.5 * v.width, *self.boxes[name])

    def refined_minimum(self, name: str, pose, gear: int, k: float, t: FloatArray, values: FloatArray,
                        near: float, decide: float | None = None) -> tuple[float, float]:
        """The true minimum over the samples' local minima below ``near`` (vectorised zoom), (value, at).

        With ``decide`` (a clearance c), the zoom stops as soon as the answer to "is the minimum below c?"
        is certain: a value below c − 1e-10 is found, or every zoomed cell's lower bound (its smallest
        sample less the largest body movement over the cell spacing) is above c.
        """
        n = t.size
        left = np.r_[True, values[1:] <= values[:-1]]
        right = np.r_[values[:-1] <= values[1:], True]
        cand = np.flatnonzero(left & right & (values < near))
        i = int(np.argmin(values))
        if cand.size == 0:
            return float(values[i]), float(t[i])
        if k == 0.0:
            # a straight translates the body: its signed distance to a box is convex in t (the distance of a point
            # moving on a line to the convex Minkowski difference), so the true minimum lies beside the sampled
            # one; the other "minima" are rounding noise on a plateau (an edge sliding past a corner)
            cand = np.array([i])
        if decide is not None and cand[0] == 0 and n > 1 and self.start_clear(name, pose, gear, k, float(t[1]),
                                                                              decide):
            cand = cand[1:]
            if cand.size == 0:
                return float(values[i]), float(t[i])
        a = t[np.maximum(cand - 1, 0)]
        b = t[np.minimum(cand + 1, n - 1)]
        best, at = float(values[i]), float(t[i])
        rows = np.arange(cand.size)
        lip = self.lipschitz()
        for _ in range(_ZOOM_ROUNDS):
            grid = a[:, None] + (b - a)[:, None] * np.linspace(0.0, 1.0, _ZOOM + 1)
            f = self.distance_to(name, *_advance(pose, gear, k, grid))
            j = np.argmin(f, axis=1)
            m = int(np.argmin(f[rows, j]))
            if f[m, j[m]] < best:
                best, at = float(f[m, j[m]]), float(grid[m, j[m]])
            if decide is not None:
                if best < decide - 1e-10:
                    break
                # between two grid points the distance falls at most lip·spacing/2 below the lower of them
                if float((f[rows, j] - lip * (b - a) / (2 * _ZOOM)).min()) > decide + 1e-10:
                    break
            a = grid[rows, np.maximum(j - 1, 0)]
            b = grid[rows, np.minimum(j + 1, _ZOOM)]
            if float((b - a).max()) < 1e-11:
                break
        return best, at

    def lipschitz(self) -> float:
        """Largest movement of a body point per metre driven at full lock (bounds the distance's slope), m/m.

        At full lock the body turns about the centre C = (0, ±R) of the body frame, each point at |p − C| / R
        per metre (≥ 1, the rear axle's, so straights are covered too); the largest is a corner's, the one of
        the front or rear edge on the side away from C: √((R + W/2)² + max(L + TF, TB)²) / R. The distance from
        the body to a fixed box changes no faster than the body's fastest point.
        """
        v = self.vehicle
        return math.hypot(self.R + 0.5 * v.width, max(v.wheelbase + v.front_overhang, v.rear_overhang)) / self.R

    def start_clear(self, name: str, pose, gear: int, k: float, first: float, decide: float) -> bool:
        """Whether the distance to ``name`` provably stays at or above ``decide`` − 1e-10 on (0, first] (m driven).

        A leg that starts where the last one touched begins at the clearance: the zoom of
        :meth:`refined_minimum` cannot settle that start. Samples at first·2⁻⁴⁰, ..., first/2, first and the
        Lipschitz bound on each cell [a, 2a] ((g(a) + g(2a) − lip·a) / 2) settle it when the distance grows
        fast enough from the start (False: undecided, the zoom decides).
        """
        a = first * 2.0 ** -np.arange(40, -1, -1)
        g = self.distance_to(name, *_advance(pose, gear, k, a))
        lower = 0.5 * (g[:-1] + g[1:] - self.lipschitz() * np.diff(a))
        return bool(g.min() >= decide - 1e-10 and lower.min() > decide - 1e-10)

    def step(self) -> float:
        v = self.vehicle
        reach = math.hypot(v.wheelbase + v.front_overhang, 0.5 * v.width) + v.rear_overhang
        return _SAMPLE_MOVE / (1.0 + reach / self.R)

    def contact(self, pose, gear: int, steer: int, limit: float) -> tuple[float, str | None]:
        """The distance driven to the first contact (clearance c) within ``limit``, and the obstacle; (limit, None)."""
        key = (tuple(pose), gear, steer, limit)
        if key not in self._contacts:
            self._contacts[key] = self._contact(pose, gear, steer, limit)
        return self._contacts[key]

    def _contact(self, pose, gear: int, steer: int, limit: float) -> tuple[float, str | None]:
        k = steer / self.R
        n = max(2, int(math.ceil(limit / self.step())) + 1)
        t = np.linspace(0.0, limit, n)
        d = self.screened_distances(*_advance(pose, gear, k, t), [(n, t[1] - t[0])], stop_below=self.clearance)
        c = self.clearance
        best_t, best_name = limit, None
        dt = t[1] - t[0]
        for name, values in d.items():
            f = values - c
            below = np.flatnonzero(f[1:] < 0.0) + 1
            end = int(below[0]) if below.size else n - 1
            # a dip below c between samples: the refined local minima close to c before the first sample below
            lo_i = None
            if end > 1:
                value, at = self.refined_minimum(name, pose, gear, k, t[:end], values[:end], c + _SAMPLE_MOVE,
                                                 decide=c)
                if value < c - 1e-10 and at > 1e-9:
                    lo_i = (float(t[max(int(np.searchsorted(t, at)) - 1, 0)]), at)
            if lo_i is None and not below.size:
                continue
            g = lambda s, name=name: self.distance_at(name, pose, gear, k, s) - c  # noqa: E731
            a, b = lo_i if lo_i is not None else (t[end - 1], t[end])
            if g(a) < 0.0:  # already in contact, moving in
                hit = a
            else:
                hit = _brent_root(g, a, b, xtol=1e-12)
            # stay on the safe side of the root
            while g(hit) < -1e-10 and hit > 0:
                hit = max(0.0, hit - 1e-11)
            if hit < best_t:
                best_t, best_name = hit, name
        del dt
        return best_t, best_name

    def keeps_clearance(self, pose, motions: list[tuple[int, int, float]]) -> bool:
        """Whether legs (gear, steer, length) from ``pose`` keep the clearance c throughout (exact near c).

        All legs are sampled first, in one distance evaluation per obstacle, and any sample below c rejects;
        only then are the local minima within 1 cm of c refined (:meth:`refined_minimum`).
        """
        c = self.clearance
        legs = []
        for gear, steer, length in motions:
            k = steer / self.R
            if length > 0:
                n = max(2, int(math.ceil(length / self.step())) + 1)
                legs.append((pose, gear, k, np.linspace(0.0, length, n)))
            x, y, h = _advance(pose, gear, k, length)
            pose = (float(x), float(y), float(h))
        if not legs:
            return True
        parts = [_advance(p, g, k, t) for p, g, k, t in legs]
        x, y, h = (np.concatenate([part[i] for part in parts]) for i in range(3))
        d = self.screened_distances(x, y, h, [(t.size, t[1] - t[0]) for _, _, _, t in legs], reject_below=c - 1e-10)
        if d is None or any(float(values.min()) < c - 1e-10 for values in d.values()):
            return False
        bounds = np.cumsum([0] + [leg[3].size for leg in legs])
        for name, values in d.items():
            for (p, g, k, t), lo, hi in zip(legs, bounds[:-1], bounds[1:]):
                part = values[lo:hi]
                if float(part.min()) > c + _SAMPLE_MOVE:
                    continue
                value, _ = self.refined_minimum(name, p, g, k, t, part, c + _SAMPLE_MOVE, decide=c)
                if value < c - 1e-10:
                    return False
        return True

    def coarse_fails(self, attempts: list[tuple[tuple[float, float, float], list[tuple[int, int, float]]]]) -> list[bool]:
        """For each (pose, legs) of ``attempts``: whether a sample :meth:`keeps_clearance` evaluates first (every
        ``_SCREEN``-th of each leg's, and its last) is already below c (then it would reject), in one evaluation."""
        if not attempts:
            return []
        c = self.clearance
        parts, sizes = [], []
        for pose, motions in attempts:
            size = 0
            for gear, steer, length in motions:
                k = steer / self.R
                if length > 0:
                    n = max(2, int(math.ceil(length / self.step())) + 1)
                    t = np.linspace(0.0, length, n)
                    t = t[np.unique(np.r_[np.arange(0, n, _SCREEN), n - 1])]
                    parts.append(_advance(pose, gear, k, t))
                    size += t.size
                x, y, h = _advance(pose, gear, k, length)
                pose = (float(x), float(y), float(h))
            sizes.append(size)
        if not parts:
            return [False] * len(attempts)
        x, y, h = (np.concatenate([part[i] for part in parts]) for i in range(3))
        low = np.minimum.reduce(list(self.distances(x, y, h).values()))
        bounds = np.cumsum([0] + sizes)
        return [bool(hi > lo and float(low[lo:hi].min()) < c - 1e-10) for lo, hi in zip(bounds[:-1], bounds[1:])]

    def min_clearance(self, pose, motions: list[tuple[int, int, float]]) -> tuple[float, str]:
        """The smallest clearance along legs (gear, steer, length) from ``pose``, refined near its minimum."""
        best, where = math.inf, ""
        for gear, steer, length in motions:
            k = steer / self.R
            if length > 0:
                n = max(2, int(math.ceil(length / self.step())) + 1)
                t = np.linspace(0.0, length, n)
                d = self.distances(*_advance(pose, gear, k, t))
                for name, values in d.items():
                    value, _ = self.refined_minimum(name, pose, gear, k, t, values, float(values.min()) + _SAMPLE_MOVE)
                    if value < best:
                        best, where = value, name
            x, y, h = _advance(pose, gear, k, length)
            pose = (float(x), float(y), float(h))
        return best, where


def _boxes(vehicle: Vehicle, parked: Vehicle, gap: float, car1_at: float, kerb: float | None,
           far: float = _FAR) -> dict[str, tuple[float, float, float, float]]:
    """Car 1 from x = car1_at, car 2 up to car1_at − gap, the kerb beyond −W/2 − kerb (parked frame)."""
    low, high = -0.5 * vehicle.width, parked.width - 0.5 * vehicle.width
    boxes = {
        "car1": (car1_at, car1_at + parked.length, low, high),
        "car2": (car1_at - gap - parked.length, car1_at - gap, low, high),
    }
    if kerb is not None:
        boxes["kerb"] = (-far, far, low - kerb - far, low - kerb)
    return boxes


@dataclass
class Escape:
    """An escape found: the parked pose's car 1 distance, the legs in order, the lane pose reached."""

    feasible: bool
    moves: int
    car1_at: float
    motions: list[Motion] = field(default_factory=list)
    contacts: list[str | None] = field(default_factory=list)
    reason: str = ""

    @property
    def driven(self) -> float:
        return sum(m.length for m in self.motions)


def _finish(scene: _Scene, pose, offset: float, move: int) -> list[Motion] | None:
    """The final forward move: left lock to θa, straight, right lock to heading 0 on y = offset; None if none fits."""
    R = scene.R
    x, y, h = pose
    # the left arc may not go past its first contact
    reach, _ = scene.contact(pose, 1, 1, max(R * (_MAX_HEADING - h), 0.0))
    top = h + reach / R
    def shape(theta: float) -> list[tuple[int, int, float]] | None | bool:
        """The legs for θa (not checked), None when they cannot do, False when steeper θa overshoot too."""
        if theta < 1e-9:
            return None
        rise = R * (math.cos(h) - math.cos(theta)) + R * (1.0 - math.cos(theta))
        straight = (offset - y - rise) / math.sin(theta)
        if straight < 0.0:
            return False  # too steep: the lane line is overshot
        if straight > 4.0 * scene.vehicle.length:  # so shallow it runs along car 1: steeper first
            return None
        return [(1, 1, R * (theta - h)), (1, 0, straight), (1, -1, R * theta)]

    def after_left(legs) -> tuple[float, float, float]:
        ax, ay, ah = _advance(pose, 1, 1.0 / R, legs[0][2])
        return float(ax), float(ay), float(ah)

    def attempt(theta: float) -> list[tuple[int, int, float]] | None | bool:
        legs = shape(theta)
        if not legs:
            return legs
        # the left arc stops before its first contact (theta <= top): only the straight and the right arc are checked
        return legs if scene.keeps_clearance(after_left(legs), legs[1:]) else None

    # a coarse scan of θa from the current heading up to the contact, then bisection back to the smallest that fits
    grid = np.arange(max(h, 1e-6), top + 1e-12, _FINISH_STEP)
    if grid.size == 0 or grid[-1] < top - 1e-9:
        grid = np.append(grid, top)
    scan = []
    for theta in grid:
        legs = shape(float(theta))
        if legs is False:
            break
        scan.append((float(theta), legs))
    # every θa of the scan at once on the samples keeps_clearance looks at first: those below c cannot fit
    shaped = [i for i, (_, legs) in enumerate(scan) if legs]
    fails = dict(zip(shaped, scene.coarse_fails([(after_left(scan[i][1]), scan[i][1][1:]) for i in shaped])))
    previous = None
    for i, (theta, legs) in enumerate(scan):
        if legs and not fails[i] and scene.keeps_clearance(after_left(legs), legs[1:]):
            if previous is not None:
                lo, hi = previous, theta
                for _ in range(_FINISH_BISECTIONS):
                    mid = 0.5 * (lo + hi)
                    trial = attempt(mid)
                    if trial:
                        hi, legs = mid, trial
                    else:
                        lo = mid
            return [Motion(g, s, length, move) for g, s, length in legs if length > 1e-12]
        previous = theta
    return None


def plan_escape(vehicle: Vehicle, gap: float, *, offset: float, clearance: float = 0.05, kerb: float | None = None,
                parked: Vehicle | None = None, max_moves: int = DEFAULT_MAX_MOVES,
                car1_at: float | None = None, any_feasible: bool = False) -> Escape:
    """Leave the parked pose forwards into the lane at ``offset`` in the fewest moves (see the module docstring).

    ``any_feasible``: return the first opening that fits (enough to know whether the gap is feasible).

    Both openings are tried (reverse first from the front c from car 1; forward first from the rear c from
    car 2); the fewest moves win, then the shortest distance driven.
    """
    parked = vehicle if parked is None else parked
    front = vehicle.wheelbase + vehicle.front_overhang
    best: Escape | None = None
    tried = []
    given = car1_at
    for first in (1, -1):
        if given is not None:
            car1_at = given
        else:
            car1_at = (gap - vehicle.rear_overhang - clearance) if first > 0 else front + clearance
        if car1_at < front + clearance - 1e-12 or gap - car1_at < vehicle.rear_overhang + clearance - 1e-12:
            tried.append(Escape(False, 0, car1_at, reason="the vehicle does not fit in the gap"))
            continue
        # an opening after a feasible one need not try more moves than that one took
        cap = max_moves if best is None else best.moves
        escape = _escape_from(vehicle, parked, gap, car1_at, offset, clearance, kerb, cap, first)
        tried.append(escape)
        if escape.feasible and (best is None or (escape.moves, escape.driven) < (best.moves, best.driven)):
            best = escape
        if best is not None and any_feasible:
            return best
    if best is not None:
        return best
    return max(tried, key=lambda e: e.moves)


def _escape_from(vehicle, parked, gap, car1_at, offset, clearance, kerb, max_moves, first) -> Escape:
    scene = _Scene(vehicle, _boxes(vehicle, parked, gap, car1_at, kerb), clearance)
    pose = (0.0, 0.0, 0.0)
    motions: list[Motion] = []
    contacts: list[str | None] = []
    gear = first
    for move in range(1, max_moves + 1):
        if gear > 0:
            done = _finish(scene, pose, offset, move)
            if done is not None:
                motions += done
                contacts += [None] * len(done)
                return Escape(True, move, car1_at, motions, contacts)
            if move == max_moves:
                break
            room = scene.R * (_MAX_HEADING - pose[2])
            t, name = scene.contact(pose, 1, 1, max(room, 0.0))
        else:
            room = scene.R * (_MAX_HEADING - pose[2])
            t, name = scene.contact(pose, -1, -1, max(room, 0.0))
        if t < 1e-4 or name is None:
            return Escape(False, move, car1_at, motions, contacts,
                          reason=f"stuck after {move - 1} moves" if t < 1e-4 else "heading limit reached")
        motions.append(Motion(gear, 1 if gear > 0 else -1, t, move))
        contacts.append(name)
        x, y, h = _advance(pose, gear, (1 if gear > 0 else -1) / scene.R, t)
        pose = (float(x), float(y), float(h))
        gear = -gear
    return Escape(False, max_moves, car1_at, motions, contacts, reason=f"no exit within {max_moves} moves")


def straight_back_escape(vehicle: Vehicle, gap: float, *, offset: float, clearance: float, kerb: float | None,
                         parked: Vehicle, car1_at: float) -> Escape:
    """Back up straight, then leave forwards in one move: two moves, with the shortest straight that lets out.

    With room behind, that is what a driver does. The moves of :func:`plan_escape` all turn at full lock, and
    reversing at full lock swings the rear towards the kerb: the truck 0.4 m from a kerb with 0.5 m ahead
    found no way out however much room there was behind. The straight stops c from car 2 at the latest (and
    after :data:`_STRAIGHT_BACK_LENGTHS` vehicle lengths); the forward move is the escape's last, found by
    :func:`_finish` (left lock, a straight, right lock onto the lane line). Every trial is checked against
    every obstacle, so the answer keeps c even where "more room ahead, easier exit" did not hold.
    """
    scene = _Scene(vehicle, _boxes(vehicle, parked, gap, car1_at, kerb), clearance)
    room, _ = scene.contact((0.0, 0.0, 0.0), -1, 0, _STRAIGHT_BACK_LENGTHS * vehicle.length)

    def leave(back: float) -> list[Motion] | None:
        return _finish(scene, (-back, 0.0, 0.0), offset, 2)

    done = leave(room) if room > 1e-9 else None
    if done is None:
        return Escape(False, 2, car1_at, reason="backing up straight does not make room enough")
    lo, hi = 0.0, room
    for _ in range(_STRAIGHT_BACK_BISECTIONS):
        mid = 0.5 * (lo + hi)
        trial = leave(mid)
        if trial is None:
            lo = mid
        else:
            hi, done = mid, trial
    return Escape(True, 2, car1_at, [Motion(-1, 0, hi, 1), *done], [None] * (1 + len(done)))


def escape_poses(vehicle: Vehicle, motions: list[Motion]) -> list[tuple[float, float, float]]:
    """The pose at the start of each motion and at the end, parked frame."""
    pose = (0.0, 0.0, 0.0)
    out = [pose]
    for m in motions:
        x, y, h = _advance(pose, m.gear, m.steer / vehicle.r_min, m.length)
        pose = (float(x), float(y), float(h))
        out.append(pose)
    return out


def _leg_pieces(vehicle: Vehicle, start, gear: int, steer: int, length: float, label: str,
                transform) -> list[Leg]:
    """Legs (≤ 60° arcs, or a straight) for driving ``length`` from ``start`` (scene frame after ``transform``)."""
    R = vehicle.r_min
    legs = []
    if steer == 0:
        x, y, h = transform(start)
        travel = h if gear > 0 else h + math.pi
        return [Leg(Straight(length), origin=(x, y), angle=travel, reverse=gear < 0, label=label)]
    total = length / R
    pieces = max(1, int(math.ceil(total / _MAX_ARC - 1e-12)))
    pose = start
    for i in range(pieces):
        sweep = total / pieces
        x, y, h = transform(pose)
        travel = h if gear > 0 else h + math.pi
        # the curvature relative to the travel: steer·gear (see route's conventions), in the scene's handedness
        sign = steer * gear * transform.handedness
        legs.append(Leg(Arc(R, sweep, int(sign)), origin=(x, y), angle=travel, reverse=gear < 0, label=label))
        nx, ny, nh = _advance(pose, gear, steer / R, sweep * R)
        pose = (float(nx), float(ny), float(nh))
    return legs


class _Frame:
    """Parked frame → scene frame: (x, y, θ) ↦ (x0 + s·x, y0 + s·y, θ + a) for a half-turn (s = −1) or identity."""

    def __init__(self, x0: float, y0: float, half_turn: bool) -> None:
        self.x0, self.y0, self.half_turn = x0, y0, half_turn
        self.handedness = 1

    def __call__(self, pose):
        x, y, h = pose
        if self.half_turn:
            return self.x0 - x, self.y0 - y, h + math.pi
        return self.x0 + x, self.y0 + y, h


def escape_legs(vehicle: Vehicle, escape: Escape, frame: _Frame, *, reverse_in_time: bool) -> list[tuple[int, Leg]]:
    """(move number, leg) in driving order: the escape itself, or (a park) reversed in time."""
    poses = escape_poses(vehicle, escape.motions)
    out: list[tuple[int, Leg]] = []
    total = escape.moves
    items = list(enumerate(escape.motions))
    if reverse_in_time:
        items = items[::-1]
    for i, m in items:
        if reverse_in_time:
            start, gear, move = poses[i + 1], -m.gear, total + 1 - m.move
        else:
            start, gear, move = poses[i], m.gear, m.move
        kind = "arc" if m.steer else "straight"
        label = f"move {move} {'forward' if gear > 0 else 'reverse'} {kind}"
        for leg in _leg_pieces(vehicle, start, gear, m.steer, m.length, label, frame):
            out.append((move, leg))
    return out


@record
class MultiMovePlan:
    """A park (or move-off) in several moves: the legs in the scene frame, obstacles, and the numbers."""

    vehicle: Vehicle
    parked: Vehicle
    feasible: bool
    reason: str
    moves: int
    route: Route | None
    leg_moves: tuple[int, ...]
    obstacles: tuple[Rect, ...]
    clearance: float
    legs_info: tuple[dict[str, object], ...]
    final_lateral_error: float
    final_heading_error_deg: float
    start_offset: float
    driven_distance: float
    #: Per leg, the smallest clearance to each obstacle by name, m (what ``legs_info`` reports the least of).
    leg_clearances: tuple[dict[str, float], ...] = ()

    def as_dict(self) -> dict[str, object]:
        return {
            "moves": self.moves,
            "legs": list(self.legs_info),
            "final_lateral_error": self.final_lateral_error,
            "final_heading_error_deg": self.final_heading_error_deg,
            "multi_move_start_offset": self.start_offset,
            "multi_move_driven_distance": self.driven_distance,
        }


def _leg_clearance(vehicle: Vehicle, leg: Leg, obstacles: tuple[Rect, ...], clearance: float) -> tuple[float, str]:
    """Smallest signed distance from the body to each obstacle along a leg (dense, refined), and which."""
    best, name = math.inf, ""
    for rect, value in zip(obstacles, _leg_clearances(vehicle, leg, obstacles)):
        if value < best:
            best, name = value, rect.name
    return best, name


def _leg_clearances(vehicle: Vehicle, leg: Leg, obstacles: tuple[Rect, ...]) -> list[float]:
    """Smallest signed distance from the body to each of ``obstacles`` along a leg (801 samples, then Brent's
    bounded minimisation about the smallest), m, in the order of ``obstacles``."""
    xs = np.linspace(leg.shape.x_start, leg.shape.x_end, 801)
    x, y, h = leg.poses(xs)
    out = []
    for rect in obstacles:
        def dist(x, y, h, rect=rect):
            return rect_box_signed_distance(x, y, np.cos(h), np.sin(h), vehicle.wheelbase + vehicle.front_overhang,
                                            vehicle.rear_overhang, 0.5 * vehicle.width, rect.x_min, rect.x_max,
                                            rect.y_min, rect.y_max)
        d = dist(x, y, h)
        i = int(np.argmin(d))
        value = float(d[i])
        lo, hi = xs[max(i - 1, 0)], xs[min(i + 1, xs.size - 1)]
        box = (rect.x_min, rect.x_max, rect.y_min, rect.y_max)

        def at(s: float, box=box) -> float:
            px, py, ph = leg.poses(s)
            return _rect_box_distance(float(px), float(py), float(ph), vehicle.wheelbase + vehicle.front_overhang,
                                      vehicle.rear_overhang, 0.5 * vehicle.width, box)
        _, low = _fminbound(at, float(lo), float(hi), xatol=1e-12)
        out.append(min(value, float(low)))
    return out


def build_plan(vehicle: Vehicle, parked: Vehicle, escape: Escape, *, gap: float, offset: float, clearance: float,
               kerb: float | None, reverse_in_time: bool, scene: str) -> MultiMovePlan:
    """Place an escape in the park scene (the one-move park's frame) or the move-off scene, as legs."""
    poses = escape_poses(vehicle, escape.motions)
    lane = poses[-1]
    if scene == "park":
        # the one-move park's frame: the lane pose at the origin, the front towards −x, the road towards −y
        frame = _Frame(lane[0], offset, half_turn=True)
    else:
        # the move-off frame: the parked rear-axle midpoint at the origin, the front towards +x, the road +y
        frame = _Frame(0.0, 0.0, half_turn=False)
    items = escape_legs(vehicle, escape, frame, reverse_in_time=reverse_in_time)
    obstacles = []
    names = {"car1": "car_ahead", "car2": "car_behind"} if scene == "moveoff" else {}
    for name, box in _boxes(vehicle, parked, gap, escape.car1_at, kerb, far=20.0).items():
        corners = [frame((box[0], box[2], 0.0)), frame((box[1], box[3], 0.0))]
        xs, ys = sorted([corners[0][0], corners[1][0]]), sorted([corners[0][1], corners[1][1]])
        if name == "kerb":
            top = ys[0] if scene == "park" else ys[1]
            ys = [top, top + 0.3] if scene == "park" else [top - 0.3, top]
        obstacles.append(Rect(names.get(name, name), xs[0], xs[1], ys[0], ys[1]))
    obstacles = tuple(obstacles)
    info = []
    per_leg: list[dict[str, float]] = []
    for move, leg in items:
        s = leg.sample(vehicle.wheelbase, count=2)
        each = _leg_clearances(vehicle, leg, obstacles)
        per_leg.append(dict(zip((r.name for r in obstacles), each)))
        value, name = math.inf, ""
        for rect, v in zip(obstacles, each):
            if v < value:
                value, name = v, rect.name
        start, end = leg.start_pose, leg.end_pose
        info.append({
            "move": move,
            "gear": "forward" if leg.direction > 0 else "reverse",
            "shape": "arc" if isinstance(leg.shape, Arc) else "straight",
            "length": leg.arc_length(),
            "start": _pose_dict((start.x, start.y, start.heading), float(s.steer[0])),
            "end": _pose_dict((end.x, end.y, end.heading), float(s.steer[-1])),
            "clearance": value,
            "closest": name,
        })
    route = Route([leg for _, leg in items])
    end = route.end_pose
    if scene == "park":
        target = frame((0.0, 0.0, 0.0))
    else:
        target = (lane[0], offset, 0.0)
    lateral = abs(end.y - target[1])
    heading = abs((math.degrees(end.heading - target[2]) + 180.0) % 360.0 - 180.0)
    start_offset = frame((escape.car1_at, 0.0, 0.0))[0]
    return MultiMovePlan(vehicle, parked, True, "", escape.moves, route, tuple(m for m, _ in items), obstacles,
                         clearance, tuple(info), lateral, heading, start_offset, route.length, tuple(per_leg))


def smallest_gap(vehicle: Vehicle, moves: int, *, offset: float, clearance: float = 0.05, kerb: float | None = None,
                 parked: Vehicle | None = None, low: float | None = None, high: float | None = None,
                 tol: float = 1e-3, guess: float | None = None) -> float:
    """The smallest gap the scheme parks in with at most ``moves`` moves, by bisection to ``tol``, m (inf: none).

    ``guess``: a gap likely just below the answer (tried first to narrow the bracket; any value is safe).
    """
    parked = vehicle if parked is None else parked
    lo = vehicle.length + 2 * clearance if low is None else low
    if high is None:
        from ffplan.manoeuvres.one_move import one_move_gap

        high = float(one_move_gap(vehicle.wheelbase, vehicle.front_overhang, vehicle.rear_overhang, vehicle.width,
                                  vehicle.max_steer, parked.width, clearance)) + 1.0
    ok = lambda g: plan_escape(vehicle, g, offset=offset, clearance=clearance, kerb=kerb, parked=parked,  # noqa: E731
                               max_moves=moves, any_feasible=True).feasible
    if not ok(high):
        return math.inf
    if guess is not None and guess > lo:  # a lower bound to try first: narrower brackets, fewer bisections
        if not ok(guess):
            lo = guess
        else:
            high = guess
    if ok(lo):
        return lo
    while high - lo > tol:
        mid = 0.5 * (lo + high)
        if ok(mid):
            high = mid
        else:
            lo = mid
    return high


def gap_table(vehicle: Vehicle, max_moves: int, *, clearance: float = 0.05, kerb: float | None = None,
              parked: Vehicle | None = None, offset: float | None = None) -> tuple[list[dict[str, object]], float]:
    """Rows (``moves``, ``gap_min``, ``ratio_to_length``, ``driven_distance``) for 1..max_moves, and the one-move limit.

    n moves: the smallest gap that ``park`` (default moves) parks in with at most n moves, by bisection to
    1 mm, never above the row before. One move: that is the full-lock escape's one move (arcs of R_min and a
    straight), which reaches the one-move limit (:func:`ffplan.manoeuvres.one_move.one_move_gap`) to 1 µm for
    the built-in vehicles, or the fitted curves' ``gap_min`` where that is smaller. See :func:`gaps_answer`
    for the fitted curves' own one-move gap.
    """
    rows, limit, _ = _gap_table(vehicle, max_moves, clearance=clearance, kerb=kerb, parked=parked, offset=offset)
    return rows, limit


def _gap_table(vehicle: Vehicle, max_moves: int, *, clearance: float, kerb: float | None, parked: Vehicle | None,
               offset: float | None):
    """:func:`gap_table`'s rows and limit, and the one-move ``park`` answer of the fitted curves (a ParkPlan)."""
    from ffplan.manoeuvres.one_move import one_move_gap
    from ffplan.manoeuvres.parking import plan_park

    parked = vehicle if parked is None else parked
    offset = vehicle.offset if offset is None else offset
    one = plan_park(vehicle, 100.0, offset=offset, clearance=clearance, kerb=kerb, parked=parked)
    if float(one.gap_min) >= 100.0:  # a vehicle that needs more: its one-move answer at a gap it fits
        one = plan_park(vehicle, float(one.gap_min) + 1.0, offset=offset, clearance=clearance, kerb=kerb,
                        parked=parked)
    limit = float(one_move_gap(vehicle.wheelbase, vehicle.front_overhang, vehicle.rear_overhang, vehicle.width,
                               vehicle.max_steer, parked.width, clearance))
    # one escape per gap tried, with the most moves: it tells every move count at once (an escape that
    # needs m moves is the answer for any cap n >= m, see plan_escape), so each evaluation narrows the
    # brackets of all the rows
    escapes: dict[float, Escape] = {}

    def needed(g: float) -> float:
        if g not in escapes:
            escapes[g] = plan_escape(vehicle, g, offset=offset, clearance=clearance, kerb=kerb, parked=parked,
                                     max_moves=max_moves)
        e = escapes[g]
        return e.moves if e.feasible else math.inf

    tol = 1e-3
    floor = vehicle.length + 2 * clearance
    # one move: the smaller of the fitted curves' gap_min and the full-lock escape's one-move gap, which
    # cannot beat the limit and for the usual vehicles reaches it (a probe 1 µm above it settles that)
    # the fitted curves' gap_min is a gap only where they park at all: at a gap longer than it they may still not
    # (the kerb too close for their swing, a clearance the offset cannot keep beside car 1): then no gap is theirs
    fitted_parks = bool(one.feasible)
    paper = float(one.gap_min) if fitted_parks else math.inf
    first = paper
    first_driven = float(one.route.length) if one.route is not None and fitted_parks else math.nan
    top = paper if math.isfinite(paper) else limit + 1.0
    probe = limit + 1e-6
    if probe < top and needed(probe) <= 1:
        first = probe
    elif needed(top) <= 1 and top <= paper:
        lo, hi = max(limit - tol, floor), top
        if needed(lo) <= 1:
            hi = lo
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            if needed(mid) <= 1:
                hi = mid
            else:
                lo = mid
        first = hi
    if first < paper:
        first_driven = escapes[first].driven
    rows = [{"moves": 1, "gap_min": first, "ratio_to_length": first / vehicle.length,
             "driven_distance": first_driven}]
    high = first
    step = None
    for n in range(2, max_moves + 1):
        fits = [g for g in escapes if needed(g) <= n and g <= high + tol]
        hi = min(fits) if fits else high + tol
        if not fits and (not math.isfinite(hi) or needed(hi) > n):
            g = math.inf
        else:
            lo = max([g for g in escapes if needed(g) > n and g < hi] + [floor])
            # the gaps shrink by less each move: the last decrease below the previous gap is tried first
            if step is not None and lo < high - step < hi:
                if needed(high - step) <= n:
                    hi = high - step
                else:
                    lo = high - step
            if lo == floor and needed(lo) <= n:
                hi = lo
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                if needed(mid) <= n:
                    hi = mid
                else:
                    lo = mid
            g = hi
        g = min(g, high)
        step = high - g if math.isfinite(g) and g < high else None
        escape = escapes.get(g)
        if math.isfinite(g) and (escape is None or not escape.feasible or escape.moves > n):
            escape = plan_escape(vehicle, g, offset=offset, clearance=clearance, kerb=kerb, parked=parked,
                                 max_moves=n)
        if escape is not None and escape.feasible:
            driven = escape.driven
        else:
            driven = first_driven if g == first else math.nan
        rows.append({"moves": n, "gap_min": g, "ratio_to_length": g / vehicle.length, "driven_distance": driven})
        high = g
    return rows, limit, one


def gaps_answer(vehicle: Vehicle, max_moves: int, *, clearance: float = 0.05, kerb: float | None = None,
                parked: Vehicle | None = None) -> dict[str, object]:
    """The ``gaps --json`` object: the table of :func:`gap_table` and its last row's figures as scalars.

    Keys: ``vehicle``, ``clearance``, ``kerb``, ``max_moves``; ``moves``, ``gap_min`` (m), ``ratio_to_length``
    and ``driven_distance`` (m) of the smallest gap with at most ``max_moves`` moves (the last row);
    ``one_move_limit`` (m, any single reverse move), ``vehicle_length`` (m, the limit as the moves grow);
    ``rows``: one object per move count 1..max_moves (row 1: the smallest one-move gap of ``park`` with its
    default moves, full-lock arcs and a straight); ``paper_curve`` and ``paper_curve_gap_min`` (m): the fitted
    curve (eq. 14, 16, 17) that parks in the shortest gap in one move, and that gap (``park --max-moves 1``).
    A gap no plan reaches (none of the curves parks at any gap: a kerb closer than their swing, a clearance
    the offset cannot keep beside car 1) is ``inf`` (null in the JSON), and ``paper_curve`` None.
    """
    rows, limit, one = _gap_table(vehicle, max_moves, clearance=clearance, kerb=kerb, parked=parked, offset=None)
    last = rows[-1]
    return {"vehicle": vehicle.name, "clearance": clearance, "kerb": kerb, "max_moves": max_moves,
            "moves": last["moves"], "gap_min": last["gap_min"], "ratio_to_length": last["ratio_to_length"],
            "driven_distance": last["driven_distance"], "one_move_limit": limit, "vehicle_length": vehicle.length,
            "rows": rows, "paper_curve": one.curve.name if one.curve is not None and one.feasible else None,
            "paper_curve_gap_min": float(one.gap_min) if one.feasible else math.inf}

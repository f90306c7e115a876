"""The exact collision geometry of a parallel transfer among parked cars, vectorised over rows.

This is the engine behind reverse parking and moving off (paper §4.3) and the
batch runner: every function takes arrays of shape (R,) — one row per case —
and returns arrays of shape (R,), so that many cases cost a few numpy calls.

Scene (the paper's Fig. 8; the frame of every CSV and JSON of ``ffplan park``):
the origin is the rear-axle midpoint at the start, x points the way the
vehicle reverses, y towards the kerb. The rear-axle midpoint follows the
transfer y = f(x) from (0, 0) to (X, Y) while the front points towards −x
(heading θ + π, θ = atan f'). A body point (a forward, l left) is then at

    (x − a·cos θ + l·sin θ,  y − a·sin θ − l·cos θ)                      (eq. 24)

so that the front right corner P (a = L + TF, l = −W/2) is the paper's eq. 24.
Parked cars have their kerb-side edge on the moving vehicle's final kerb-side
edge, y = Y + W/2, and span y ∈ [Y + W/2 − Wp, Y + W/2] (the *parked strip*).
Car 1 ends at x = Δx1 (its rear edge), car 2 begins at x = Δx1 + Δx2.

Limits with a clearance c ≥ 0 kept to both cars (the shortest distance between
the body and a car at any moment, as a driver means it):

* Δx1_max(c): car 1, slid towards +x, first comes within c of the body at
  Δx1 = min over the manoeuvre of ``reach(u)``, the smallest x of the body
  inflated by c within the parked strip. Exact: the first contact of a
  rectangle inflated by a disc (a rounded rectangle) sliding along x with a
  convex polygon is a body vertex against the rounded front of the car, or a
  body edge tangent to the disc around one of the car's two rear corners;
  ``reach`` is the least of those closed-form candidates.
* the front of car 2 must lie at or beyond p2_min(c) = max over the manoeuvre of
  the largest x of the inflated body within the strip (the mirror image);
* Δx2_min(c) = p2_min(c) − Δx1_max(c), the smallest gap: the start offset is
  the largest allowed and car 2 is as close as allowed (eq. 30-31, with the
  clearance applied consistently; eq. 31's "− 0.05" is a sign slip: the documented correction).

The minimum over the manoeuvre is found on a grid of the path parameter
u = x/X, then refined by golden-section search between the neighbouring grid
points, to ~1e-9 m.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ffplan.curves import CURVE_CODES, Curve, get_curve
from ffplan.minimise import golden_minimise
from ffplan.records import record

__all__ = ["TransferGeometry", "Limits", "golden_minimise", "CURVE_CODES", "curve_codes", "distinct", "run_starts"]


def curve_codes(curves: object, rows: int) -> NDArray[np.int_]:
    """Integer codes (index in :data:`CURVE_CODES`) of a curve, or of one curve (name, Curve or code) per row."""
    if isinstance(curves, (str, Curve)):
        return np.full(rows, CURVE_CODES.index(get_curve(curves)), dtype=np.int_)
    values = np.asarray(curves)
    if values.dtype.kind in "iu":
        return np.broadcast_to(values.astype(np.int_), (rows,)).copy()
    return np.array([CURVE_CODES.index(get_curve(v)) for v in np.broadcast_to(values, (rows,))], dtype=np.int_)


def distinct(values: NDArray[np.int_]) -> NDArray[np.int_]:
    """The sorted distinct values of a small-valued int array (np.unique imports numpy.ma: 10 ms a start)."""
    return np.array(sorted(set(values.tolist())), dtype=np.int_)


def run_starts(ordered: NDArray[np.int_]) -> NDArray[np.int_]:
    """Indices where a sorted array starts a new value (np.unique(..., return_index=True)[1])."""
    if ordered.size == 0:
        return np.zeros(0, dtype=np.int_)
    return np.flatnonzero(np.concatenate([[True], ordered[1:] != ordered[:-1]]))


class _Shapes:
    """g and g' of one curve, or of a curve chosen per row (rows of a mixed batch), for any registered curve.

    ``ratio`` (shape (R,)) is each row's slope ratio |Y|/X, passed to shapes
    that change with it (the paper's three ignore it, and stay one numpy
    expression over all rows).
    """

    def __init__(self, codes: NDArray[np.int_], ratio: FloatArray) -> None:
        self.codes = codes
        self.ratio = ratio
        present = distinct(codes)
        self.single = CURVE_CODES[int(present[0])] if present.size == 1 else None
        self.present = [int(k) for k in present]
        self._curves = [CURVE_CODES[k] for k in self.present]
        self._by_ndim: dict[int, tuple[FloatArray, NDArray[np.int_] | None]] = {}

    def _column(self, ndim: int) -> tuple[FloatArray, NDArray[np.int_] | None]:
        """The ratio and each row's position in ``present`` (None for one curve), shaped (R, 1, ...) to
        broadcast against u of ``ndim``."""
        cached = self._by_ndim.get(ndim)
        if cached is None:
            shape = (-1,) + (1,) * (ndim - 1)
            which = None if self.single is not None else np.searchsorted(self.present, self.codes).reshape(shape)
            cached = (self.ratio.reshape(shape), which)
            self._by_ndim[ndim] = cached
        return cached

    def _pick(self, method: str, u: FloatArray) -> FloatArray:
        ratio, which = self._column(u.ndim)
        if which is None:
            return getattr(self.single, method)(u, ratio)
        # every present curve over all of u, each row taking its own curve's value
        return np.choose(which, [getattr(curve, method)(u, ratio) for curve in self._curves])

    def g(self, u: FloatArray) -> FloatArray:
        return self._pick("g", u)

    def g1(self, u: FloatArray) -> FloatArray:
        return self._pick("g1", u)

FloatArray = NDArray[np.float64]
_INF = np.inf
#: Grid over u = x/X on which the extremes are bracketed, and golden-section steps after it:
#: the bracket (2 grid cells) shrinks to ~1e-8 of u, i.e. well under a micrometre of length.
SAMPLES = 32
ITERATIONS = 30
#: Below this many rows a vectorised step costs its numpy call overhead, not its arithmetic.
_FEW_ROWS = 64
#: Up to this many poses, the contact candidates are evaluated together (few numpy calls); beyond, one at a
#: time (fewer operations on large arrays). Both give the same bits.
_FUSED_POSES = 512
#: The corners (of front_right, front_left, rear_left, rear_right) that car 1's two candidate edges start
#: from, each against the car's two corners (the front edge from FR, the kerb-side edge from RR), and car 2's
#: (the rear edge from RR, the road-side edge from RL); see :meth:`TransferGeometry._profiles`.
_CAR1_EDGES = np.array([0, 0, 3, 3])
_CAR2_EDGES = np.array([3, 3, 2, 2])


@dataclass(eq=False, repr=False)  # private: only __init__ generated (each generated method costs start-up)
class _Frame:
    """Per-row constants of :meth:`TransferGeometry._profiles`, shaped (4, R, 1, ...) or (1, R, 1, ...).

    ``a``, ``b``: corner k is at (x + a_k·cos + b_k·sin, y + a_k·sin − b_k·cos), a = (−F, −F, B, B),
    b = (−h, h, h, −h) (F = L + TF, B = TB, h = W/2). ``ya``, ``yb``: the parked strip's edges; ``yq``:
    (ya, yb, ya, yb), the car corner each edge slot is tested against; ``length``: the edge in that slot
    (2h, 2h, F + B, F + B); ``pairs``: True in the first two slots; ``col``: rows as (R, 1, ...).
    """

    col: tuple
    a: FloatArray
    b: FloatArray
    ya: FloatArray
    yb: FloatArray
    yq: FloatArray
    length: FloatArray
    pairs: NDArray[np.bool_]


def _vertex_reach(vx: FloatArray, vy: FloatArray, ya: FloatArray, yb: FloatArray, c: FloatArray, side: float) -> FloatArray:
    """Where the rounded end of a box over the strip [ya, yb], inflated by c, meets the vertex (vx, vy).

    ``side`` −1: the box lies towards −x and its end is at the returned x;
    +1: towards +x. ±inf when the vertex lies outside the inflated strip.
    """
    delta = np.maximum(np.maximum(ya - vy, vy - yb), 0.0)
    return np.where(delta <= c, vx + side * np.sqrt(np.maximum(c * c - delta * delta, 0.0)), -side * _INF)


def _edge_reach(px, py, nx, ny, ex, ey, lo, hi, yq, c, side):
    """Where a box end whose corner slides along y = yq comes within c of an edge (first contact).

    The edge is the points p + t·(ex, ey), lo ≤ t ≤ hi (a unit direction), with
    unit outward normal (nx, ny) facing the box (side·nx > 0: towards −x for car 1). The
    corner (x, yq) is then at distance c from the edge's line on the outer side,
    and the foot of the perpendicular must lie on the edge.
    """
    usable = side * nx > 1e-12
    safe = np.where(usable, nx, -side)
    x = px + (c - (yq - py) * ny) / safe
    t = (x - c * nx - px) * ex + (yq - c * ny - py) * ey
    ok = usable & (t >= lo) & (t <= hi)
    return np.where(ok, x, -side * _INF)


@record
class Limits:
    """Limits of a transfer among parked cars, arrays of shape (R,), metres (see module docstring).

    Attributes
    ----------
    start_offset_max : Δx1_max(c), the largest start offset that clears car 1 by c.
    car2_front_min : the nearest the front of car 2 may be, p2_min(c).
    gap_min : Δx2_min(c) = p2_min(c) − Δx1_max(c).
    body_y_max, body_y_min : the highest and lowest y the body reaches (kerb side, road side).
    corner_offset : the paper's Δx1_max from corner P grazing corner Q (eq. 27-28), NaN
        when P never reaches the parked strip.
    u_car1, u_car2 : where along the path (x/X) the car-1 and car-2 limits bind.
    """

    start_offset_max: FloatArray
    car2_front_min: FloatArray
    gap_min: FloatArray
    body_y_max: FloatArray
    body_y_min: FloatArray
    corner_offset: FloatArray
    u_car1: FloatArray
    u_car2: FloatArray


class TransferGeometry:
    """Rows of (vehicle, parked car, transfer); see the module docstring.

    Parameters
    ----------
    curve : Curve, str, or array_like of curve codes/names, shape (R,)
        One curve for all rows, or one per row.
    length, offset : array_like, shape (R,)
        X and Y, m.
    wheelbase, front_overhang, rear_overhang, width : array_like, shape (R,)
        L, TF, TB, W of the moving vehicle, m.
    parked_width : array_like, shape (R,)
        Wp, width of the parked cars, m.
    """

    def __init__(self, curve: object, length: ArrayLike, offset: ArrayLike, wheelbase: ArrayLike,
                 front_overhang: ArrayLike, rear_overhang: ArrayLike, width: ArrayLike, parked_width: ArrayLike) -> None:
        arrays = np.broadcast_arrays(*(np.atleast_1d(np.asarray(v, dtype=float)) for v in
                                       (length, offset, wheelbase, front_overhang, rear_overhang, width, parked_width)))
        self.X, self.Y, self.L, self.TF, self.TB, self.W, self.Wp = arrays
        self.codes = curve_codes(curve, self.X.shape[0])
        if np.any(self.Y <= 0.0) or np.any(self.X <= 0.0):
            raise ValueError("TransferGeometry needs X > 0 and Y > 0 (heading in [0, π/2))")
        self.curve = _Shapes(self.codes, self.Y / self.X)
        self.strip_low = self.Y + 0.5 * self.W - self.Wp  # y of the parked cars' road-side edge
        self.strip_high = self.Y + 0.5 * self.W  # y of the parked line (kerb-side edge)
        self._frames: dict[int, _Frame] = {}
        self._pose_columns: dict[int, tuple[FloatArray, FloatArray, FloatArray]] = {}

    @property
    def rows(self) -> int:
        return self.X.shape[0]

    def pose(self, u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Rear-axle midpoint (x, y) and cos θ, sin θ of the path heading at u = x/X, shape (R, k).

        θ = atan f' lies in [0, π/2) for every transfer here (Y > 0, f monotone).
        """
        X, Y, ratio = self._columns(u.ndim)
        slope = ratio * self.curve.g1(u)
        cos = 1.0 / np.sqrt(1.0 + slope * slope)
        return X * u, Y * self.curve.g(u), cos, slope * cos

    def _columns(self, ndim: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """X, Y and Y/X shaped (R, 1, ...) to broadcast against u of ``ndim`` (kept)."""
        cached = self._pose_columns.get(ndim)
        if cached is None:
            col = (slice(None),) + (None,) * (ndim - 1)
            X, Y = self.X[col], self.Y[col]
            cached = self._pose_columns[ndim] = (X, Y, Y / X)
        return cached

    def corners(self, u: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Body corners at path parameters u, shape (R, k) → x, y of shape (R, k, 4).

        Order: front_right, front_left, rear_left, rear_right (counter-clockwise).
        """
        col = (slice(None),) + (None,) * (u.ndim - 1)
        x, y, cos, sin = (v[..., None] for v in self.pose(u))
        front = (self.L + self.TF)[col][..., None]
        rear = -self.TB[col][..., None]
        half = 0.5 * self.W[col][..., None]
        a = np.concatenate(np.broadcast_arrays(front, front, rear, rear), axis=-1)
        l = np.concatenate(np.broadcast_arrays(-half, half, half, -half), axis=-1)
        return x - a * cos + l * sin, y - a * sin - l * cos

    def vertices(self, u: FloatArray, pose: tuple[FloatArray, ...] | None = None) -> dict[str, tuple[FloatArray, FloatArray]]:
        """The corners (x, y) at path parameters u, shape (R, k), by name: p(a, l) = (x − a·cos + l·sin, y − a·sin − l·cos).

        ``pose``: :meth:`pose` of u, where the caller has it already.
        """
        col = (slice(None),) + (None,) * (u.ndim - 1)
        x, y, cos, sin = self.pose(u) if pose is None else pose
        F, B, h = (self.L + self.TF)[col], self.TB[col], 0.5 * self.W[col]
        return {
            "front_right": (x - F * cos - h * sin, y - F * sin + h * cos),
            "front_left": (x - F * cos + h * sin, y - F * sin - h * cos),
            "rear_left": (x + B * cos + h * sin, y + B * sin - h * cos),
            "rear_right": (x + B * cos - h * sin, y + B * sin + h * cos),
        }

    def take(self, rows: NDArray[np.int_]) -> "TransferGeometry":
        """The sub-problem of the given rows."""
        return TransferGeometry(self.codes[rows], self.X[rows], self.Y[rows], self.L[rows], self.TF[rows],
                                self.TB[rows], self.W[rows], self.Wp[rows])

    def _profiles(self, u: FloatArray, clearance: FloatArray, which: tuple[bool, bool] = (True, True)):
        """car1(u), car2(u), body y max(u), body y min(u) at path parameters u (R, k).

        car1: the x at which car 1's rear edge first comes within c of the body
        in this pose (only the body's −x-facing features can be touched first:
        the front edge, the kerb-side edge and their three vertices; θ ∈ [0, π/2)).
        car2: the same for the front edge of car 2 from +x (rear edge, road-side edge).

        The candidates — a vertex against the car's rounded end (:func:`_vertex_reach`), an edge
        tangent to the disc around one of the car's corners (:func:`_edge_reach`) — are evaluated
        together along a leading axis: the same arithmetic, in few numpy calls.
        """
        if self.rows * (u.size // max(u.shape[0], 1)) > _FUSED_POSES:
            return self._profiles_by_candidate(u, clearance, which)
        x, y, cos, sin = self.pose(u)
        frame = self._frame(u.ndim)
        # the corners front_right, front_left, rear_left, rear_right: (x + a·cos + b·sin, y + a·sin − b·cos)
        vx = x + frame.a * cos + frame.b * sin
        vy = y + frame.a * sin - frame.b * cos
        car1 = car2 = None
        if which[0] or which[1]:
            c = clearance[frame.col]
            delta = np.maximum(np.maximum(frame.ya - vy, vy - frame.yb), 0.0)
            touch = delta <= c
            root = np.sqrt(np.maximum(c * c - delta * delta, 0.0))
            neg_cos, neg_sin = -cos, -sin
            # the edges' directions (one edge in the first two slots, the other in the last two)
            ex, ey = np.where(frame.pairs, sin, neg_cos), np.where(frame.pairs, neg_cos, neg_sin)
        if which[0]:
            # vertices FR, FL, RR against car 1's rounded rear end; the front edge (from FR, normal −cos, −sin)
            # and the kerb-side edge (from RR, normal −sin, cos) against the discs around its corners
            vertex = np.where(touch, vx - root, _INF)
            vertex = np.minimum(np.minimum(vertex[0], vertex[1]), vertex[3])
            px, py = vx[_CAR1_EDGES], vy[_CAR1_EDGES]
            nx, ny = np.where(frame.pairs, neg_cos, neg_sin), np.where(frame.pairs, neg_sin, cos)
            usable = -nx > 1e-12
            safe = np.where(usable, nx, 1.0)
            at = px + (c - (frame.yq - py) * ny) / safe
            t = (at - c * nx - px) * ex + (frame.yq - c * ny - py) * ey
            ok = usable & (t >= 0.0) & (t <= frame.length)
            car1 = np.minimum(vertex, np.where(ok, at, _INF).min(axis=0))
        if which[1]:
            # vertices RL, RR, FL against car 2's rounded front end; the rear edge (from RR, normal cos, sin)
            # and the road-side edge (from RL, normal sin, −cos)
            vertex = np.where(touch, vx + root, -_INF)
            vertex = np.maximum(np.maximum(vertex[2], vertex[3]), vertex[1])
            px, py = vx[_CAR2_EDGES], vy[_CAR2_EDGES]
            nx, ny = np.where(frame.pairs, cos, sin), np.where(frame.pairs, sin, neg_cos)
            usable = nx > 1e-12
            safe = np.where(usable, nx, -1.0)
            at = px + (c - (frame.yq - py) * ny) / safe
            t = (at - c * nx - px) * ex + (frame.yq - c * ny - py) * ey
            ok = usable & (t >= 0.0) & (t <= frame.length)
            car2 = np.maximum(vertex, np.where(ok, at, -_INF).max(axis=0))
        return car1, car2, vy[3], vy[1]

    def _profiles_by_candidate(self, u: FloatArray, clearance: FloatArray, which: tuple[bool, bool] = (True, True)):
        """:meth:`_profiles` one candidate at a time: fewer operations, for many poses (the same bits)."""
        col = (slice(None),) + (None,) * (u.ndim - 1)
        pose = x, y, cos, sin = self.pose(u)
        F, B, h = (self.L + self.TF)[col], self.TB[col], 0.5 * self.W[col]
        ya, yb, c = self.strip_low[col], self.strip_high[col], clearance[col]
        corners = self.vertices(u, pose)
        (fr_x, fr_y), (fl_x, fl_y) = corners["front_right"], corners["front_left"]
        (rl_x, rl_y), (rr_x, rr_y) = corners["rear_left"], corners["rear_right"]
        car1 = car2 = None
        if which[0]:
            car1 = np.minimum(
                np.minimum(_vertex_reach(fr_x, fr_y, ya, yb, c, -1.0), _vertex_reach(fl_x, fl_y, ya, yb, c, -1.0)),
                _vertex_reach(rr_x, rr_y, ya, yb, c, -1.0),
            )
            for yq in (ya, yb):
                # front edge: from FR along +l, normal (−cos, −sin); kerb-side edge: from RR along +a, normal (−sin, cos)
                car1 = np.minimum(car1, _edge_reach(fr_x, fr_y, -cos, -sin, sin, -cos, 0.0, 2.0 * h, yq, c, -1.0))
                car1 = np.minimum(car1, _edge_reach(rr_x, rr_y, -sin, cos, -cos, -sin, 0.0, F + B, yq, c, -1.0))
        if which[1]:
            car2 = np.maximum(
                np.maximum(_vertex_reach(rl_x, rl_y, ya, yb, c, 1.0), _vertex_reach(rr_x, rr_y, ya, yb, c, 1.0)),
                _vertex_reach(fl_x, fl_y, ya, yb, c, 1.0),
            )
            for yq in (ya, yb):
                # rear edge: from RR along +l, normal (cos, sin); road-side edge: from RL along +a, normal (sin, −cos)
                car2 = np.maximum(car2, _edge_reach(rr_x, rr_y, cos, sin, sin, -cos, 0.0, 2.0 * h, yq, c, 1.0))
                car2 = np.maximum(car2, _edge_reach(rl_x, rl_y, sin, -cos, -cos, -sin, 0.0, F + B, yq, c, 1.0))
        return car1, car2, rr_y, fl_y

    def _frame(self, ndim: int) -> "_Frame":
        """The per-row constants of :meth:`_profiles`, shaped to broadcast against u of ``ndim`` (kept)."""
        frame = self._frames.get(ndim)
        if frame is None:
            F, B, h = self.L + self.TF, self.TB, 0.5 * self.W
            col = (slice(None),) + (None,) * (ndim - 1)
            four = (None,) + col  # (1, R, 1, ...)

            def stacked(*values: FloatArray) -> FloatArray:
                return np.stack(values)[(slice(None),) + col]

            ya, yb = self.strip_low, self.strip_high
            frame = self._frames[ndim] = _Frame(
                col=col, a=stacked(-F, -F, B, B), b=stacked(-h, h, h, -h), ya=ya[four], yb=yb[four],
                yq=stacked(ya, yb, ya, yb), length=stacked(2.0 * h, 2.0 * h, F + B, F + B),
                pairs=np.array([True, True, False, False]).reshape((4,) + (1,) * ndim))
        return frame

    def start_offset_max(self, clearance: ArrayLike = 0.0, *, samples: int = SAMPLES,
                         iterations: int = ITERATIONS) -> tuple[FloatArray, FloatArray]:
        """Δx1_max(c) alone, and where it binds (u = x/X): cheaper than :meth:`limits`."""
        c = np.broadcast_to(np.asarray(clearance, dtype=float), self.X.shape)
        grid = np.linspace(0.0, 1.0, samples)
        car1 = self._profiles(np.broadcast_to(grid, (self.rows, samples)), c, (True, False))[0]
        idx = np.argmin(car1, axis=1)
        lo, hi = grid[np.maximum(idx - 1, 0)], grid[np.minimum(idx + 1, samples - 1)]
        best_u, best = golden_minimise(lambda u: self._profiles(u[:, None], c, (True, False))[0][:, 0], lo, hi, iterations)
        best, best_u = best.copy(), best_u.copy()
        self._narrow_windows(c, grid, best, best_u, car=1, iterations=iterations)
        return best, best_u

    def body_y_max(self, *, samples: int = SAMPLES, iterations: int = ITERATIONS) -> FloatArray:
        """The highest y the body reaches over the path (its kerb-side rear corner), per row: the kerb's concern."""
        grid = np.linspace(0.0, 1.0, samples)

        def lowest_minus(u: FloatArray) -> FloatArray:
            return -self.vertices(u)["rear_right"][1]

        values = lowest_minus(np.broadcast_to(grid, (self.rows, samples)))
        i = np.argmin(values, axis=1)
        _, best = golden_minimise(lowest_minus, grid[np.maximum(i - 1, 0)], grid[np.minimum(i + 1, samples - 1)],
                                  iterations)
        return -best

    def profiles_at(self, u: ArrayLike, clearance: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """car1(u) and car2(u) of every row at one path parameter per row (shape (R,))."""
        c = np.broadcast_to(np.asarray(clearance, dtype=float), self.X.shape)
        car1, car2, _, _ = self._profiles(np.asarray(u, dtype=float)[:, None], c)
        return car1[:, 0], car2[:, 0]

    def limits(self, clearance: ArrayLike = 0.0, *, samples: int = SAMPLES, iterations: int = ITERATIONS) -> Limits:
        """Δx1_max, p2_min, Δx2_min, body y extremes and the paper's corner test for every row."""
        c = np.broadcast_to(np.asarray(clearance, dtype=float), self.X.shape)
        grid = np.linspace(0.0, 1.0, samples)
        u = np.broadcast_to(grid, (self.rows, samples))
        car1, car2, ymax, ymin = self._profiles(u, c)
        # one golden-section search for each of the four extremes, all rows at once
        signs = np.array([1.0, -1.0, -1.0, 1.0])  # minimise car1 and ymin; maximise car2 and ymax
        idx = np.stack([np.argmin(car1, 1), np.argmax(car2, 1), np.argmax(ymax, 1), np.argmin(ymin, 1)], axis=1)
        lo = grid[np.maximum(idx - 1, 0)]
        hi = grid[np.minimum(idx + 1, samples - 1)]

        def objective(points: FloatArray) -> FloatArray:
            if self.rows <= _FEW_ROWS:  # few rows: numpy's per-call cost dominates, so compute all at once
                values = self._profiles(points, c)
                return signs * np.stack([values[k][:, k] for k in range(4)], axis=1)
            car1, _, _, _ = self._profiles(points[:, :1], c, (True, False))
            _, car2, _, _ = self._profiles(points[:, 1:2], c, (False, True))
            _, _, ymax, ymin = self._profiles(points[:, 2:], c, (False, False))
            return signs * np.concatenate([car1, car2, ymax[:, :1], ymin[:, 1:]], axis=1)

        best_u, best = golden_minimise(objective, lo, hi, iterations)
        best *= signs
        start_max, car2_min = best[:, 0].copy(), best[:, 1].copy()
        u1, u2 = best_u[:, 0].copy(), best_u[:, 1].copy()
        self._narrow_windows(c, grid, start_max, u1, car=1, iterations=iterations)
        self._narrow_windows(c, grid, car2_min, u2, car=2, iterations=iterations)
        return Limits(
            start_offset_max=start_max,
            car2_front_min=car2_min,
            gap_min=car2_min - start_max,
            body_y_max=best[:, 2],
            body_y_min=best[:, 3],
            corner_offset=self.corner_offset(),
            u_car1=u1,
            u_car2=u2,
        )

    def _narrow_windows(self, c: FloatArray, grid: FloatArray, best: FloatArray, best_u: FloatArray, *,
                        car: int, iterations: int) -> None:
        """Catch contacts too short-lived for the grid (updates ``best`` and ``best_u`` in place).

        While a corner crosses the band of width c along the strip's edge, its
        contact with a car's rounded corner, x_v ∓ √(c² − δ²), dips sharply
        (δ: the corner's distance from the strip); the dip can fall between
        two grid points. Every grid cell in which a candidate corner may be
        within the band (its y, smooth and monotone or with one extremum per
        cell, brackets a band level) is searched with golden sections on that
        corner's contact, made continuous outside the band by a steep penalty.
        """
        names = ("front_right", "front_left", "rear_right") if car == 1 else ("rear_left", "rear_right", "front_left")
        sign = 1.0 if car == 1 else -1.0  # car 1: the least contact x; car 2: the greatest
        corners = self.vertices(np.broadcast_to(grid, (self.rows, grid.size)))
        zones = ((self.strip_low - c, self.strip_low), (self.strip_high, self.strip_high + c))
        # body-frame (a, l) of the candidate corners
        front, rear, half = self.L + self.TF, -self.TB, 0.5 * self.W
        frame = {"front_right": (front, -half), "front_left": (front, half),
                 "rear_left": (rear, half), "rear_right": (rear, -half)}
        pair_rows, pair_cells, pair_a, pair_l = [], [], [], []
        for name in names:
            vy = corners[name][1]
            y0, y1 = vy[:, :-1], vy[:, 1:]
            slope = np.diff(vy, axis=1)
            turning = np.zeros_like(y0, dtype=bool)
            turning[:, 1:] |= np.sign(slope[:, 1:]) != np.sign(slope[:, :-1])
            turning[:, :-1] |= np.sign(slope[:, :-1]) != np.sign(slope[:, 1:])
            low, high = np.minimum(y0, y1), np.maximum(y0, y1)
            spread = np.abs(slope)  # a generous bound on how far a smooth y overshoots its cell's ends
            near = np.zeros_like(y0, dtype=bool)
            for zone_low, zone_high in zones:
                zl, zh = zone_low[:, None], zone_high[:, None]
                # the corner crosses a level of the band within the cell, or turns near the band
                near |= ((low <= zl) & (high >= zl)) | ((low <= zh) & (high >= zh))
                near |= turning & (high + spread >= zl) & (low - spread <= zh)
            # a window can only matter if its contact can beat the best found so far:
            # within a cell the contact lies within c (plus the cell's x change) of x at its ends
            vx = corners[name][0]
            x0, x1 = vx[:, :-1], vx[:, 1:]
            slack = np.abs(x1 - x0) + c[:, None]
            if sign > 0:
                near &= np.minimum(x0, x1) - slack < best[:, None]
            else:
                near &= np.maximum(x0, x1) + slack > best[:, None]
            rows, cells = np.nonzero(near)
            a, l = frame[name]
            pair_rows.append(rows)
            pair_cells.append(cells)
            pair_a.append(a[rows])
            pair_l.append(l[rows])
        rows = np.concatenate(pair_rows)
        if rows.size == 0:
            return
        cells = np.concatenate(pair_cells)
        lo, hi = grid[cells], grid[cells + 1]
        a, l = np.concatenate(pair_a), np.concatenate(pair_l)
        X, Y, ya, yb, cs = self.X[rows], self.Y[rows], self.strip_low[rows], self.strip_high[rows], c[rows]
        curve = _Shapes(self.codes[rows], Y / X)

        def contact(points: FloatArray) -> FloatArray:
            slope = Y / X * curve.g1(points)
            cos = 1.0 / np.sqrt(1.0 + slope * slope)
            sin = slope * cos
            vx = X * points - a * cos + l * sin
            vy = Y * curve.g(points) - a * sin - l * cos
            delta = np.maximum(np.maximum(ya - vy, vy - yb), 0.0)
            inside = vx - sign * np.sqrt(np.maximum(cs * cs - delta * delta, 0.0))
            return sign * np.where(delta <= cs, inside, vx + sign * 1e6 * (delta - cs))

        u_win, value = golden_minimise(contact, lo, hi, iterations - 4)  # a bracket of one cell, not two
        value = sign * value
        found = np.abs(value) < 1e5  # the penalty did not win: the corner is within the band
        rows, value, u_win = rows[found], value[found], u_win[found]
        if rows.size == 0:
            return
        # per row, the best of the window searches; then keep it where it beats the grid search
        order = np.lexsort((sign * value, rows))
        first = run_starts(rows[order])
        pick = order[first]
        r, v, uw = rows[pick], value[pick], u_win[pick]
        better = sign * v < sign * best[r]
        best[r[better]] = v[better]
        best_u[r[better]] = uw[better]

    def corner_offset(self, samples: int = 48, iterations: int = 44) -> FloatArray:
        """The paper's Δx1_max (eq. 27-28): x_P where P first reaches the parked strip's road-side edge."""
        grid = np.linspace(0.0, 1.0, samples)

        col = (slice(None), None)
        F, h = (self.L + self.TF)[col], 0.5 * self.W[col]

        def p_of(u: FloatArray) -> tuple[FloatArray, FloatArray]:
            x, y, cos, sin = self.pose(u)
            return x - F * cos - h * sin, y - F * sin + h * cos  # eq. 24

        _, py = p_of(np.broadcast_to(grid, (self.rows, samples)))
        above = py >= self.strip_low[:, None]
        reached = above.any(axis=1)
        first = np.where(reached, np.argmax(above, axis=1), 1)
        lo = grid[np.maximum(first - 1, 0)]
        hi = grid[first]
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            _, y_mid = p_of(mid[:, None])
            up = y_mid[:, 0] >= self.strip_low
            hi = np.where(up, mid, hi)
            lo = np.where(up, lo, mid)
        x_at, _ = p_of(hi[:, None])
        return np.where(reached, x_at[:, 0], np.nan)

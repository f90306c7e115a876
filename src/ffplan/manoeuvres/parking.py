"""Reverse parking between two parked cars, and moving off from behind one (paper §4.3).

The geometry (frames, limits, exactness) is in :mod:`ffplan.manoeuvres.geometry`;
this module chooses curves and lengths, places the start, and reports.

Terms (the paper's symbols in brackets; metres):

* ``gap`` [Δx2]: from car 1's rear edge to car 2's front edge.
* ``start_offset`` [Δx1]: where car 1's rear edge lies ahead of the start
  position of the rear-axle midpoint, along x.
* ``start_offset_max`` [Δx1_max]: the largest start offset that keeps the
  clearance c to car 1 along the whole manoeuvre (exact, the whole body).
* ``start_offset_max_corner``: the paper's own test (eq. 24-28), corner P
  grazing corner Q, no clearance.
* ``gap_min`` [Δx2_min]: the smallest gap that admits the park with the
  clearance c to both cars (eq. 30-31, with the sign of eq. 31's clearance
  term corrected, NOTES.md).
* ``exit_gap_min`` [Δx3_min]: the smallest space ahead of a parked vehicle
  (from its front to the next car's rear) for moving off with the same curve
  and clearance; eq. 32 (Δx2_min − TL) when the clearance is zero.
* ``one_move_limit``: the shortest gap any single reverse manoeuvre with the
  same steering limit can use (arcs of radius R_min; Choi, Boussard and
  d'Andréa-Novel 2011; NOTES.md), with the same clearance:
  TB + c + √((r_P + c)² − h²), r_P = √((R_min + W/2)² + (L + TF)²), h = max(R_min + W/2 − Wp, 0),
  which is TB + √((L + TF)² + 2·R_min·W) for c = 0 and parked cars as wide as the vehicle; when
  R_min < W/2 the car-2 side includes the rear corner's swing (:mod:`ffplan.manoeuvres.one_move`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ffplan.curves import Curve, ParallelTransfer, get_curve
from ffplan.errors import FieldError
from ffplan.footprint import Rect, body_corners, rect_box_signed_distance
from ffplan.manoeuvres.geometry import CURVE_CODES, TransferGeometry, curve_codes, distinct, run_starts
from ffplan.minimise import golden_minimise
from ffplan.route import Leg, Route
from ffplan.steering import x_min_array
from ffplan.vehicle import Vehicle

__all__ = [
    "CurveLimits",
    "ParkPlan",
    "MoveOffPlan",
    "limits_arrays",
    "curve_limits",
    "one_move_limit",
    "plan_park",
    "plan_moveoff",
    "KERB_DEPTH",
    "TIE_TOLERANCE",
]

FloatArray = NDArray[np.float64]

#: Depth of the pavement drawn (and reported as a rectangle) beyond the kerb line, m.
KERB_DEPTH = 0.3
#: Gaps within this of each other count as a tie; the curve with continuous steering is preferred, m.
TIE_TOLERANCE = 1e-3
#: How much the exact (c = 0) and the paper's corner limits may differ before it is flagged, m.
CORNER_TOLERANCE = 1e-3
#: Above this many rows, rows of different curves are computed curve by curve.
_GROUP_ROWS = 64
#: A longer X is searched for up to this multiple of the shortest allowed one.
_LONGEST = 2.0


def one_move_limit(vehicle: Vehicle, parked_width: ArrayLike | None = None, clearance: ArrayLike = 0.0) -> FloatArray:
    """The shortest gap for one reverse move with the steering limit (see the module docstring), m."""
    return _one_move(vehicle.wheelbase, vehicle.front_overhang, vehicle.rear_overhang, vehicle.width,
                     vehicle.max_steer, vehicle.width if parked_width is None else parked_width, clearance)


def _one_move(L, TF, TB, W, max_steer, Wp, c):
    from ffplan.manoeuvres.one_move import one_move_gap

    return one_move_gap(L, TF, TB, W, max_steer, Wp, c)


def _digits(difference: float) -> int:
    """Decimals that show a shortfall: centimetres, or finer when it is smaller than that."""
    size = abs(difference)
    return 2 if size >= 0.01 else 3 if size >= 0.001 else 4


def _m(value: float, digits: int | bool = 2) -> str:
    """A length for a sentence, with ``digits`` decimals (True: 3)."""
    digits = 3 if digits is True else 2 if digits is False else digits
    return f"{value:.{digits}f}"


def _per_curve(codes: NDArray[np.int_], func, *arrays: FloatArray) -> FloatArray:
    """Apply ``func(curve, *rows_of_arrays)`` group by group of rows sharing a curve."""
    out = np.empty(codes.shape)
    for k in distinct(codes):
        rows = codes == k
        out[rows] = func(CURVE_CODES[int(k)], *(a[rows] for a in arrays))
    return out


def limits_arrays(
    curve: object,
    *,
    wheelbase: ArrayLike,
    front_overhang: ArrayLike,
    rear_overhang: ArrayLike,
    width: ArrayLike,
    max_steer: ArrayLike,
    parked_width: ArrayLike,
    offset: ArrayLike,
    clearance: ArrayLike,
    kerb: ArrayLike = np.nan,
    length: ArrayLike = np.nan,
    contact: bool = True,
) -> dict[str, FloatArray]:
    """Every parking limit of one curve for rows of cases (arrays of shape (R,), broadcast).

    ``kerb`` NaN: no kerb; ``length`` NaN: choose X — X_min, or longer where
    the kerb needs it or a longer transfer needs a shorter gap. ``max_steer``
    in radians. Returns arrays keyed ``x_min``, ``length``, ``peak_steer``,
    ``steer_ok``, ``start_offset_max``, ``start_offset_max_contact`` (c = 0),
    ``start_offset_max_corner``, ``car2_front_min``, ``gap_min``,
    ``exit_gap_min``, ``space_behind_min``, ``one_move_limit``, ``body_y_max``,
    ``body_y_min``, ``road_sweep``, ``kerb_swing``, ``kerb_clearance``
    (NaN without a kerb), ``kerb_ok``. With ``contact=False`` the limit
    without clearance is not computed (``start_offset_max_contact`` is NaN
    where the clearance is positive): see :func:`contact_limits`.
    """
    curve_rows = () if isinstance(curve, (str, Curve)) else np.shape(curve)
    values = [np.atleast_1d(np.asarray(v, dtype=float)) for v in
              (wheelbase, front_overhang, rear_overhang, width, max_steer, parked_width, offset, clearance, kerb, length)]
    shape = np.broadcast_shapes(curve_rows, *(v.shape for v in values))
    L, TF, TB, W, phi, Wp, Y, c, kerb, length = (np.array(np.broadcast_to(v, shape)) for v in values)
    codes = curve_codes(curve, shape[0])
    present = distinct(codes)
    if present.size > 1 and shape[0] > _GROUP_ROWS:
        # many rows of several curves: one pass per curve is cheaper than evaluating every curve everywhere
        out: dict[str, FloatArray] = {}
        for k in present:
            rows = np.nonzero(codes == k)[0]
            part = limits_arrays(int(k), wheelbase=L[rows], front_overhang=TF[rows], rear_overhang=TB[rows],
                                 width=W[rows], max_steer=phi[rows], parked_width=Wp[rows], offset=Y[rows],
                                 clearance=c[rows], kerb=kerb[rows], length=length[rows], contact=contact)
            for key, values in part.items():
                if key not in out:
                    out[key] = np.empty(shape, dtype=values.dtype)
                out[key][rows] = values
        return out
    x_min = _per_curve(codes, lambda cv, l, y, p: x_min_array(cv, l, y, p)[0], L, Y, phi)
    auto = np.isnan(length)
    X = np.where(auto, x_min, length)

    def geometry(rows: NDArray[np.int_] | slice, X_rows: FloatArray) -> TransferGeometry:
        return TransferGeometry(codes[rows], X_rows, Y[rows], L[rows], TF[rows], TB[rows], W[rows], Wp[rows])

    everything = slice(None)
    rows_in = L.shape[0]
    want_contact, contact = contact, None
    if contact and rows_in <= 32 and np.any(c > 0):
        # few rows: the limits without clearance (for the corner comparison) ride along as extra rows
        both = np.concatenate([np.arange(rows_in), np.arange(rows_in)])
        lim = geometry(both, np.concatenate([X, X])).limits(np.concatenate([c, np.zeros_like(c)]))
        contact = lim.start_offset_max[rows_in:].copy()
        out = {k: v[:rows_in].copy() for k, v in _limits_dict(lim).items()}
    else:
        out = _limits_dict(geometry(everything, X).limits(c))
    X_first = X.copy()
    kerb_line = Y + 0.5 * W + kerb
    has_kerb = ~np.isnan(kerb)

    # the kerb: if the body comes too close at X_min, a longer (gentler) transfer may clear it
    short_of_kerb = auto & has_kerb & (kerb_line - out["body_y_max"] < c)
    if short_of_kerb.any():
        rows = np.nonzero(short_of_kerb)[0]
        X[rows] = _kerb_length(geometry, rows, X[rows], kerb_line[rows], c[rows])
        _merge(out, rows, _limits_dict(geometry(rows, X[rows]).limits(c[rows])))

    # is X the best length for the gap? A lower bound of the gap at X(1 + ε), from the poses that bind
    # at X, certifies that it is not decreasing; only rows without that certificate are searched.
    rows = np.nonzero(auto)[0]
    if rows.size:
        eps = 1e-3
        ahead = geometry(rows, X[rows] * (1 + eps))
        car1, _ = ahead.profiles_at(out["u_car1"][rows], c[rows])
        _, car2 = ahead.profiles_at(out["u_car2"][rows], c[rows])
        bound = car2 - car1
        doubt = rows[bound < out["gap_min"][rows] - 1e-12]
        if doubt.size:
            better_X = _shortest_gap_length(geometry, doubt, X[doubt], c[doubt])
            trial = _limits_dict(geometry(doubt, better_X).limits(c[doubt]))
            kerb_fine = ~has_kerb[doubt] | (kerb_line[doubt] - trial["body_y_max"] >= c[doubt])
            improved = kerb_fine & (trial["gap_min"] < out["gap_min"][doubt] - 1e-9)
            if improved.any():
                sel = np.nonzero(improved)[0]
                X[doubt[sel]] = better_X[sel]
                _merge(out, doubt[sel], {k: v[sel] for k, v in trial.items()})

    # the exact limit without clearance, to compare with the paper's corner test
    positive = np.nonzero(c > 0)[0]
    redo = positive if contact is None else positive[X[positive] != X_first[positive]]
    if contact is None:
        contact = out["start_offset_max"].copy()
    else:
        contact = np.where(c > 0, contact, out["start_offset_max"])
    if redo.size:
        contact[redo] = geometry(redo, X[redo]).start_offset_max(0.0)[0] if want_contact else np.nan

    peak = np.arctan(L * _per_curve(codes, lambda cv, r: cv.peak_curvature_scaled(r), Y / X) / Y)
    out.update(
        x_min=x_min,
        length=X,
        peak_steer=peak,
        steer_ok=(X >= x_min * (1 - 1e-12)) | (peak <= phi * (1 + 1e-12)),
        start_offset_max_contact=contact,
        exit_gap_min=X - L - TF - out["start_offset_max"],
        space_behind_min=out["car2_front_min"] - X - TB,
        one_move_limit=_one_move(L, TF, TB, W, phi, Wp, c),
        road_sweep=np.maximum(0.0, -0.5 * W - out["body_y_min"]),
        kerb_swing=np.maximum(0.0, out["body_y_max"] - (Y + 0.5 * W)),
        kerb_clearance=np.where(has_kerb, kerb_line - out["body_y_max"], np.nan),
    )
    out["kerb_ok"] = ~has_kerb | (out["kerb_clearance"] >= c - 1e-12)
    return out


def contact_limits(codes: ArrayLike, length: ArrayLike, offset: ArrayLike, wheelbase: ArrayLike,
                   front_overhang: ArrayLike, rear_overhang: ArrayLike, width: ArrayLike,
                   parked_width: ArrayLike) -> FloatArray:
    """Δx1_max without clearance (the exact counterpart of the paper's corner test), for rows."""
    return TransferGeometry(codes, length, offset, wheelbase, front_overhang, rear_overhang, width,
                            parked_width).start_offset_max(0.0)[0]


def _limits_dict(lim) -> dict[str, FloatArray]:
    return {
        "start_offset_max": lim.start_offset_max,
        "start_offset_max_corner": lim.corner_offset,
        "car2_front_min": lim.car2_front_min,
        "gap_min": lim.gap_min,
        "body_y_max": lim.body_y_max,
        "body_y_min": lim.body_y_min,
        "u_car1": lim.u_car1,
        "u_car2": lim.u_car2,
    }


def _merge(out: dict[str, FloatArray], rows: NDArray[np.int_], part: dict[str, FloatArray]) -> None:
    for key, values in part.items():
        out[key][rows] = values


def _kerb_length(geometry, rows, X0: FloatArray, kerb_line: FloatArray, c: FloatArray) -> FloatArray:
    """Smallest X in [X0, 4·X0] whose footprint keeps c from the kerb (X0 where even 4·X0 does not)."""
    lo, hi = X0.copy(), 4.0 * X0
    clear_hi = kerb_line - geometry(rows, hi).body_y_max() >= c
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        ok = kerb_line - geometry(rows, mid).body_y_max() >= c
        hi = np.where(ok, mid, hi)
        lo = np.where(ok, lo, mid)
    return np.where(clear_hi, hi, X0)


def _shortest_gap_length(geometry, rows, X0: FloatArray, c: FloatArray) -> FloatArray:
    """The X in [X0, 2·X0] with the shortest gap: a coarse scan, then golden sections."""
    factors = np.linspace(1.0, _LONGEST, 11)
    gaps = np.stack([geometry(rows, X0 * f).limits(c).gap_min for f in factors], axis=1)
    i = np.argmin(gaps, axis=1)
    lo = X0 * factors[np.maximum(i - 1, 0)]
    hi = X0 * factors[np.minimum(i + 1, factors.size - 1)]
    best, _ = golden_minimise(lambda X: geometry(rows, X).limits(c).gap_min, lo, hi, 24)
    return best


# --------------------------------------------------------------------------- one case


@dataclass(frozen=True)
class CurveLimits:
    """The limits of one curve for one vehicle, parked car, offset and clearance (m, radians).

    ``length`` is the X used: X_min, longer if the kerb or a shorter gap asks for it, or as given.
    """

    curve: Curve
    length: float
    x_min: float
    peak_steer: float
    steer_ok: bool
    start_offset_max: float
    start_offset_max_contact: float
    start_offset_max_corner: float | None
    car2_front_min: float
    gap_min: float
    exit_gap_min: float
    space_behind_min: float
    one_move_limit: float
    road_sweep: float
    kerb_swing: float
    kerb_clearance: float | None
    kerb_ok: bool
    body_y_max: float
    body_y_min: float

    @property
    def feasible_somewhere(self) -> bool:
        """True when some gap admits this curve (steering and kerb permitting)."""
        return self.steer_ok and self.kerb_ok

    @property
    def corner_test_binding(self) -> bool | None:
        """Whether the paper's corner test gives the exact limit (c = 0) within 1 mm."""
        if self.start_offset_max_corner is None:
            return None
        return abs(self.start_offset_max_corner - self.start_offset_max_contact) <= CORNER_TOLERANCE

    def as_dict(self) -> dict[str, object]:
        return {
            "curve": self.curve.name,
            "length": self.length,
            "x_min": self.x_min,
            "peak_steer_deg": math.degrees(self.peak_steer),
            "steer_ok": self.steer_ok,
            "start_offset_max": self.start_offset_max,
            "start_offset_max_contact": self.start_offset_max_contact,
            "start_offset_max_corner": self.start_offset_max_corner,
            "corner_test_binding": self.corner_test_binding,
            "gap_min": self.gap_min,
            "exit_gap_min": self.exit_gap_min,
            "one_move_limit": self.one_move_limit,
            "road_sweep": self.road_sweep,
            "kerb_swing": self.kerb_swing,
            "kerb_clearance": self.kerb_clearance,
            "kerb_ok": self.kerb_ok,
        }


def curve_limits(
    vehicle: Vehicle,
    curves: Curve | str | list[Curve | str],
    *,
    offset: float | None = None,
    clearance: float = 0.0,
    kerb: float | None = None,
    length: float | None = None,
    parked: Vehicle | None = None,
) -> list[CurveLimits]:
    """The limits of each of ``curves`` for one case, computed together (see :func:`limits_arrays`)."""
    names = [curves] if isinstance(curves, (str, Curve)) else list(curves)
    chosen = [get_curve(c) for c in names]
    parked = vehicle if parked is None else parked
    arrays = limits_arrays(
        [CURVE_CODES.index(c) for c in chosen],
        wheelbase=vehicle.wheelbase,
        front_overhang=vehicle.front_overhang,
        rear_overhang=vehicle.rear_overhang,
        width=vehicle.width,
        max_steer=vehicle.max_steer,
        parked_width=parked.width,
        offset=vehicle.offset if offset is None else offset,
        clearance=clearance,
        kerb=np.nan if kerb is None else kerb,
        length=np.nan if length is None else length,
    )
    return [_curve_limits_row(curve, arrays, i) for i, curve in enumerate(chosen)]


def _curve_limits_row(curve: Curve, arrays: dict[str, FloatArray], i: int) -> CurveLimits:
    v = {k: (None if np.isnan(a[i]) else float(a[i])) for k, a in arrays.items() if a.dtype.kind == "f"}
    return CurveLimits(
        curve=curve,
        length=v["length"],
        x_min=v["x_min"],
        peak_steer=v["peak_steer"],
        steer_ok=bool(arrays["steer_ok"][i]),
        start_offset_max=v["start_offset_max"],
        start_offset_max_contact=v["start_offset_max_contact"],
        start_offset_max_corner=v["start_offset_max_corner"],
        car2_front_min=v["car2_front_min"],
        gap_min=v["gap_min"],
        exit_gap_min=v["exit_gap_min"],
        space_behind_min=v["space_behind_min"],
        one_move_limit=v["one_move_limit"],
        road_sweep=v["road_sweep"],
        kerb_swing=v["kerb_swing"],
        kerb_clearance=v["kerb_clearance"],
        kerb_ok=bool(arrays["kerb_ok"][i]),
        body_y_max=v["body_y_max"],
        body_y_min=v["body_y_min"],
    )


# --------------------------------------------------------------------------- many cases at once

#: Curve code meaning "choose the best" (``--curve auto``).
AUTO = -1


def _pairs(codes: NDArray[np.int_]) -> tuple[NDArray[np.int_], NDArray[np.int_]]:
    """(row, curve) pairs to evaluate: all three curves for AUTO rows, the given one otherwise."""
    counts = np.where(codes == AUTO, len(CURVE_CODES), 1)
    pair_row = np.repeat(np.arange(codes.size), counts)
    first = np.cumsum(counts) - counts
    within = np.arange(pair_row.size) - first[pair_row]
    pair_code = np.where(codes[pair_row] == AUTO, within, codes[pair_row])
    return pair_row, pair_code


def _select(pair_row: NDArray[np.int_], rows: int, usable: NDArray[np.bool_], key: FloatArray,
            continuous: NDArray[np.bool_]) -> NDArray[np.int_]:
    """Per row, the pair to use: among the usable ones (all, if none is) the smallest key;
    within TIE_TOLERANCE of it, continuous steering first."""
    any_usable = np.zeros(rows, dtype=bool)
    np.logical_or.at(any_usable, pair_row, usable)
    pool = usable | ~any_usable[pair_row]
    best = np.full(rows, np.inf)
    np.minimum.at(best, pair_row[pool], key[pool])
    # the preference for continuous steering chooses only among pairs that fit: with none usable, the smallest key
    tied = usable & (key <= best[pair_row] + TIE_TOLERANCE)
    group = np.where(tied, np.where(continuous, 0, 1), 2)
    order = np.lexsort((key, group, pair_row))
    return order[run_starts(pair_row[order])]


def _smallest_allowed(pair_row: NDArray[np.int_], rows: int, lim: dict[str, FloatArray], key: str,
                      fallback: FloatArray) -> FloatArray:
    """Per row, the smallest ``key`` over the allowed curves (steering and kerb permitting; ``fallback`` if none).

    ``gap_min`` is the smallest gap any allowed curve needs, whichever curve the tie rule then prefers.
    """
    allowed = lim["steer_ok"] & lim["kerb_ok"]
    best = np.full(rows, np.inf)
    np.minimum.at(best, pair_row[allowed], lim[key][allowed])
    return np.where(np.isfinite(best), best, fallback)


def _clearance_rows(geometry: TransferGeometry, boxes: FloatArray, samples: int = 25,
                    iterations: int = 30) -> tuple[FloatArray, FloatArray]:
    """Signed distance from the body to boxes (R, K, 4: x_min, x_max, y_min, y_max), minimised over the path.

    Returns (distance, u) of shape (R, K). The distance is continuous along
    the path: the lowest grid point is refined by golden sections, and the
    next-lowest local minimum too where it could dip below the first.
    """
    front, rear, half = geometry.L + geometry.TF, geometry.TB, 0.5 * geometry.W

    def distance(u: FloatArray, bounds: FloatArray) -> FloatArray:
        x, y, cos, sin = geometry.pose(u)
        col = (slice(None),) + (None,) * (u.ndim - 1)
        return rect_box_signed_distance(
            x, y, -cos, -sin, front[col], rear[col], half[col],  # the front points against the travel: θ + π
            bounds[..., 0], bounds[..., 1], bounds[..., 2], bounds[..., 3])

    present = distinct(geometry.codes)
    if present.size > 1 and geometry.rows > _GROUP_ROWS:  # one curve at a time: see limits_arrays
        values = np.empty(boxes.shape[:2])
        where = np.empty(boxes.shape[:2])
        for k in present:
            rows = np.nonzero(geometry.codes == k)[0]
            values[rows], where[rows] = _clearance_rows(geometry.take(rows), boxes[rows], samples, iterations)
        return values, where
    grid = np.linspace(0.0, 1.0, samples)
    R, K = geometry.rows, boxes.shape[1]
    u = np.broadcast_to(grid[None, :, None], (R, samples, K))
    values = distance(u, boxes[:, None, :, :])  # (R, M, K)
    first = np.argmin(values, axis=1)  # (R, K)
    u_best, v_best = golden_minimise(lambda t: distance(t, boxes), grid[np.maximum(first - 1, 0)],
                                     grid[np.minimum(first + 1, samples - 1)], iterations)
    r, k = np.arange(R)[:, None], np.arange(K)[None, :]
    sampled = values[r, first, k]
    u_best = np.where(sampled < v_best, grid[first], u_best)
    v_best = np.minimum(sampled, v_best)
    # another local minimum matters only if it could dip below the first: within its cells the distance
    # falls at most about as much as it changes across them (twice that, to be safe)
    masked = values.copy()
    masked[np.abs(np.arange(samples)[None, :, None] - first[:, None, :]) <= 2] = np.inf
    second = np.argmin(masked, axis=1)
    step = np.abs(np.diff(values, axis=1))  # (R, M-1, K): change over each cell
    near = np.maximum(step[r, np.maximum(second - 1, 0), k], step[r, np.minimum(second, samples - 2), k])
    doubt_r, doubt_k = np.nonzero(values[r, second, k] - 2.0 * near < v_best)
    if doubt_r.size:
        sub = geometry.take(doubt_r)
        bounds = boxes[doubt_r, doubt_k]

        def again(t: FloatArray) -> FloatArray:
            x, y, cos, sin = sub.pose(t)
            return rect_box_signed_distance(x, y, -cos, -sin, sub.L + sub.TF, sub.TB, 0.5 * sub.W, bounds[:, 0],
                                            bounds[:, 1], bounds[:, 2], bounds[:, 3])

        pick = second[doubt_r, doubt_k]
        u2, v2 = golden_minimise(again, grid[np.maximum(pick - 1, 0)], grid[np.minimum(pick + 1, samples - 1)],
                                 iterations)
        s2 = values[doubt_r, pick, doubt_k]
        u2, v2 = np.where(s2 < v2, grid[pick], u2), np.minimum(s2, v2)
        better = v2 < v_best[doubt_r, doubt_k]
        v_best[doubt_r[better], doubt_k[better]] = v2[better]
        u_best[doubt_r[better], doubt_k[better]] = u2[better]
    return v_best, u_best


@dataclass(frozen=True)
class Rows:
    """Answers for R cases as columns, with every (row, curve) pair's limits behind them.

    ``columns``: arrays of shape (R,), one per scalar JSON field of the command.
    ``pair_row``, ``pair_code``, ``pair_limits``: the curves evaluated for each
    row and their limits (from :func:`limits_arrays`); ``chosen``: the pair
    each row uses; ``worst_obstacle``, ``worst_u``: where the smallest
    clearance occurs (obstacle index in the command's order, u = x/X in the
    command's frame).
    """

    columns: dict[str, np.ndarray]
    pair_row: NDArray[np.int_]
    pair_code: NDArray[np.int_]
    pair_limits: dict[str, np.ndarray]
    chosen: NDArray[np.int_]
    worst_obstacle: NDArray[np.int_]
    worst_u: FloatArray

    def limits_of(self, row: int) -> list[CurveLimits]:
        return [_curve_limits_row(CURVE_CODES[int(self.pair_code[p])], self.pair_limits, int(p))
                for p in np.nonzero(self.pair_row == row)[0]]


def _as_rows(**values: ArrayLike) -> dict[str, FloatArray]:
    arrays = [np.atleast_1d(np.asarray(v, dtype=float)) for v in values.values()]
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    return {k: np.array(np.broadcast_to(a, shape)) for k, a in zip(values, arrays)}


def _pair_limits(v: dict[str, FloatArray]):
    """The (row, curve) pairs of the rows ``v`` and their limits (see :func:`limits_arrays`).

    With many rows, the limit without clearance is left for the chosen pairs (:func:`_choose_pairs`).
    """
    pair_row, pair_code = _pairs(v["curve"].astype(np.int_))
    lim = limits_arrays(pair_code, wheelbase=v["L"][pair_row], front_overhang=v["TF"][pair_row],
                        rear_overhang=v["TB"][pair_row], width=v["W"][pair_row], max_steer=v["phi"][pair_row],
                        parked_width=v["Wp"][pair_row], offset=v["Y"][pair_row], clearance=v["c"][pair_row],
                        kerb=v["kerb"][pair_row], length=v["length"][pair_row],
                        contact=v["L"].size <= _GROUP_ROWS)
    return pair_row, pair_code, lim


def _choose_pairs(v, pair_row, pair_code, lim, fits, key: str):
    """Per row, the pair to use (see :func:`_select`) and its limits."""
    continuous = np.array([CURVE_CODES[k].continuous_steering for k in pair_code], dtype=bool)
    chosen = _select(pair_row, v["L"].size, fits, lim[key], continuous)
    _fill_contact(lim, chosen, pair_code, v, pair_row)
    return chosen, {k: a[chosen] for k, a in lim.items()}


def _fill_contact(lim: dict[str, FloatArray], chosen: NDArray[np.int_], pair_code: NDArray[np.int_],
                  v: dict[str, FloatArray], pair_row: NDArray[np.int_]) -> None:
    """The limit without clearance for the chosen pairs only (many rows: the others are not reported)."""
    need = chosen[np.isnan(lim["start_offset_max_contact"][chosen])]
    if need.size:
        rows = pair_row[need]
        lim["start_offset_max_contact"][need] = contact_limits(
            pair_code[need], lim["length"][need], v["Y"][rows], v["L"][rows], v["TF"][rows], v["TB"][rows],
            v["W"][rows], v["Wp"][rows])


def _beside(v: dict[str, FloatArray]) -> NDArray[np.bool_]:
    """Whether the pose in the road (the start of a park, the end of a move-off) is clear of the parked line.

    That pose lies beside the parked cars at the offset Y from the final pose in the line: the gap
    between the two is Y − Wp, and it must be at least the clearance c.
    """
    return v["Y"] - v["Wp"] >= v["c"] - 1e-9


def _beside_words(v: dict[str, FloatArray], i: int, which: str) -> str:
    gap, c, wp = v["Y"][i] - v["Wp"][i], v["c"][i], v["Wp"][i]
    where = (f"{-gap:.2f} m inside the parked line" if gap < 0 else
             f"only {gap:.2f} m from the parked line, less than the clearance {c:.2f} m")
    return (f"the offset {v['Y'][i]:.2f} m leaves the {which} {where}: beside parked cars {wp:.2f} m wide the "
            f"offset must be at least {wp + c:.2f} m")


def _steer_reason(name: str, length: float, peak: float, limit: float, x_min: float) -> str:
    return (f"the {name} transfer of length {length:.2f} m needs {math.degrees(peak):.1f}° of steering; "
            f"the limit is {math.degrees(limit):g}° (X_min = {x_min:.2f} m)")


def _kerb_words(name: str, length: float, swing: float, kerb: float, clearance: float) -> str:
    return (f"the {name} transfer ({length:.2f} m) swings {swing:.3f} m beyond the parked line; with a clearance "
            f"of {clearance:.2f} m the kerb must be at least {swing + clearance:.3f} m beyond it, not {kerb:.3f} m")


def park_rows(
    *,
    wheelbase: ArrayLike,
    front_overhang: ArrayLike,
    rear_overhang: ArrayLike,
    width: ArrayLike,
    max_steer: ArrayLike,
    parked_width: ArrayLike,
    parked_length: ArrayLike,
    offset: ArrayLike,
    gap: ArrayLike,
    clearance: ArrayLike,
    kerb: ArrayLike = np.nan,
    start: ArrayLike = np.nan,
    length: ArrayLike = np.nan,
    curve: ArrayLike = AUTO,
) -> Rows:
    """Reverse parking for R cases at once (arrays of shape (R,), broadcast); the core of ``park``.

    ``curve``: codes of :data:`~ffplan.manoeuvres.geometry.CURVE_CODES`, or
    AUTO; ``kerb``, ``start``, ``length``: NaN when not given; ``max_steer`` in
    radians. Columns: the scalar fields of ``park --json`` (see the README).
    """
    v = _as_rows(L=wheelbase, TF=front_overhang, TB=rear_overhang, W=width, phi=max_steer, Wp=parked_width,
                 TLp=parked_length, Y=offset, gap=gap, c=clearance, kerb=kerb, start=start, length=length,
                 curve=curve)
    R = v["L"].size
    pair_row, pair_code, lim = _pair_limits(v)
    fits = lim["steer_ok"] & lim["kerb_ok"] & (v["gap"][pair_row] >= lim["gap_min"] - 1e-9)
    chosen, pick = _choose_pairs(v, pair_row, pair_code, lim, fits, "gap_min")
    gap, c, start = v["gap"], v["c"], v["start"]
    low, high = pick["car2_front_min"] - gap, pick["start_offset_max"]
    beside = _beside(v)
    feasible = beside & pick["steer_ok"] & pick["kerb_ok"] & (gap >= pick["gap_min"] - 1e-9)
    given = ~np.isnan(start)
    start_at = np.where(given, start, np.where(feasible, 0.5 * (low + high), high))
    outside = given & feasible & ~((start >= low - 1e-9) & (start <= high + 1e-9))
    codes_chosen = pair_code[chosen]
    names = [CURVE_CODES[k].name for k in codes_chosen]
    # clearances of the plan: to car 1 and car 2 exactly; to the kerb line from the body's highest point
    geometry = TransferGeometry(codes_chosen, pick["length"], v["Y"], v["L"], v["TF"], v["TB"], v["W"], v["Wp"])
    ya, yb = geometry.strip_low, geometry.strip_high
    boxes = np.stack([
        np.stack([start_at - v["TLp"], start_at, ya, yb], axis=-1),
        np.stack([start_at + gap, start_at + gap + v["TLp"], ya, yb], axis=-1),
    ], axis=1)
    dist, where = _clearance_rows(geometry, boxes)
    kerb_clear = pick["kerb_clearance"]
    reasons = []
    for i in range(R):
        name = names[i]
        if not beside[i]:
            reasons.append(_beside_words(v, i, "start"))
        elif not pick["steer_ok"][i]:
            reasons.append(_steer_reason(name, pick["length"][i], pick["peak_steer"][i], v["phi"][i], pick["x_min"][i]))
        elif not pick["kerb_ok"][i]:
            reasons.append(_kerb_words(name, pick["length"][i], pick["kerb_swing"][i], v["kerb"][i], c[i]))
        elif not feasible[i]:
            d = _digits(pick["gap_min"][i] - gap[i])
            reasons.append(f"gap {_m(gap[i], d)} m is {_m(pick['gap_min'][i] - gap[i], d)} m short of the "
                           f"{_m(pick['gap_min'][i], d)} m the {name} curve needs")
        elif outside[i] and start[i] > high[i]:
            reasons.append(f"start offset {start[i]:.2f} m is beyond the {high[i]:.2f} m at which the body clears "
                           f"car 1 by {c[i]:.2f} m")
        elif outside[i]:
            reasons.append(f"start offset {start[i]:.2f} m is below the {low[i]:.2f} m needed to clear car 2 by "
                           f"{c[i]:.2f} m in a {gap[i]:.2f} m gap")
        else:
            reasons.append(f"{name} transfer of {pick['length'][i]:.2f} m from a start offset of {start_at[i]:.2f} m "
                           f"(feasible {low[i]:.2f} to {high[i]:.2f} m)")
    corner = pick["start_offset_max_corner"]
    binding = np.where(np.isnan(corner), None, np.abs(corner - pick["start_offset_max_contact"]) <= CORNER_TOLERANCE)
    columns = {
        "feasible": feasible & ~outside,
        "reason": np.array(reasons, dtype=object),
        "curve": np.array(names, dtype=object),
        "offset": v["Y"],
        "gap": gap,
        "clearance": c,
        "kerb": v["kerb"],
        "length": pick["length"],
        "x_min": pick["x_min"],
        "peak_steer_deg": np.degrees(pick["peak_steer"]),
        "max_steer_deg": np.degrees(v["phi"]),
        "start_offset": start_at,
        "start_offset_min": low,
        "start_offset_max": high,
        "start_offset_max_contact": pick["start_offset_max_contact"],
        "start_offset_max_corner": corner,
        "corner_test_binding": binding,
        "gap_min": _smallest_allowed(pair_row, R, lim, "gap_min", pick["gap_min"]),
        "one_move_limit": pick["one_move_limit"],
        "clearance_car1": dist[:, 0],
        "clearance_car2": dist[:, 1],
        "clearance_kerb": kerb_clear,
        "road_sweep": pick["road_sweep"],
        "kerb_swing": pick["kerb_swing"],
    }
    # where the smallest clearance is, for the picture: car 1, car 2, then the kerb (at the body's highest point)
    worst = np.argmin(dist, axis=1)
    worst_u = where[np.arange(R), worst]
    worst_value = dist[np.arange(R), worst]
    kerb_worse = ~np.isnan(kerb_clear) & (kerb_clear < worst_value)
    worst = np.where(kerb_worse, 2, worst)
    return Rows(columns, pair_row, pair_code, lim, chosen, worst, worst_u)


def moveoff_rows(
    *,
    wheelbase: ArrayLike,
    front_overhang: ArrayLike,
    rear_overhang: ArrayLike,
    width: ArrayLike,
    max_steer: ArrayLike,
    parked_width: ArrayLike,
    parked_length: ArrayLike,
    offset: ArrayLike,
    clearance: ArrayLike,
    space_ahead: ArrayLike = np.nan,
    space_behind: ArrayLike = np.nan,
    kerb: ArrayLike = np.nan,
    length: ArrayLike = np.nan,
    curve: ArrayLike = 0,
) -> Rows:
    """Moving off for R cases at once; the core of ``moveoff`` (quintic, code 0, by default).

    Computed in the parking frame (the car ahead is car 1 with Δx1 = X − L − TF − D,
    the car behind is car 2 with its front at X + TB + B); distances are the
    same in the move-off frame, a half-turn of it.
    """
    v = _as_rows(L=wheelbase, TF=front_overhang, TB=rear_overhang, W=width, phi=max_steer, Wp=parked_width,
                 TLp=parked_length, Y=offset, c=clearance, D=space_ahead, B=space_behind, kerb=kerb,
                 length=length, curve=curve)
    R = v["L"].size
    pair_row, pair_code, lim = _pair_limits(v)
    D, B = v["D"][pair_row], v["B"][pair_row]
    fits = (lim["steer_ok"] & lim["kerb_ok"] & (np.isnan(D) | (D >= lim["exit_gap_min"] - 1e-9))
            & (np.isnan(B) | (B >= lim["space_behind_min"] - 1e-9)))
    chosen, pick = _choose_pairs(v, pair_row, pair_code, lim, fits, "exit_gap_min")
    D, B, c = v["D"], v["B"], v["c"]
    ok_ahead = np.isnan(D) | (D >= pick["exit_gap_min"] - 1e-9)
    ok_behind = np.isnan(B) | (B >= pick["space_behind_min"] - 1e-9)
    beside = _beside(v)
    feasible = beside & pick["steer_ok"] & pick["kerb_ok"] & ok_ahead & ok_behind
    codes_chosen = pair_code[chosen]
    names = [CURVE_CODES[k].name for k in codes_chosen]
    X = pick["length"]
    geometry = TransferGeometry(codes_chosen, X, v["Y"], v["L"], v["TF"], v["TB"], v["W"], v["Wp"])
    ya, yb = geometry.strip_low, geometry.strip_high
    ahead_used = np.where(np.isnan(D), pick["exit_gap_min"], D)
    car1_rear = X - v["L"] - v["TF"] - ahead_used
    behind_used = np.where(np.isnan(B), 1e6, B)  # no car behind: far away
    car2_front = X + v["TB"] + behind_used
    boxes = np.stack([
        np.stack([car1_rear - v["TLp"], car1_rear, ya, yb], axis=-1),
        np.stack([car2_front, car2_front + v["TLp"], ya, yb], axis=-1),
    ], axis=1)
    dist, where = _clearance_rows(geometry, boxes)
    dist[:, 1] = np.where(np.isnan(B), np.nan, dist[:, 1])
    reasons = []
    for i in range(R):
        name = names[i]
        if not beside[i]:
            reasons.append(_beside_words(v, i, "end"))
        elif not pick["steer_ok"][i]:
            reasons.append(_steer_reason(name, X[i], pick["peak_steer"][i], v["phi"][i], pick["x_min"][i]))
        elif not pick["kerb_ok"][i]:
            reasons.append(_kerb_words(name, X[i], pick["kerb_swing"][i], v["kerb"][i], c[i]))
        elif not ok_ahead[i]:
            d = _digits(pick["exit_gap_min"][i] - D[i])
            reasons.append(f"space ahead {_m(D[i], d)} m is {_m(pick['exit_gap_min'][i] - D[i], d)} m short of the "
                           f"{_m(pick['exit_gap_min'][i], d)} m the {name} curve needs")
        elif not ok_behind[i]:
            reasons.append(f"space behind {B[i]:.2f} m is short of the {pick['space_behind_min'][i]:.2f} m the "
                           f"{name} curve needs to clear the car behind by {c[i]:.2f} m")
        elif np.isnan(D[i]):
            reasons.append(f"the {name} curve needs {pick['exit_gap_min'][i]:.2f} m of space ahead "
                           f"({X[i]:.2f} m transfer)")
        else:
            reasons.append(f"{name} transfer of {X[i]:.2f} m; {pick['exit_gap_min'][i]:.2f} m of space ahead needed")
    corner = pick["start_offset_max_corner"]
    columns = {
        "feasible": feasible,
        "reason": np.array(reasons, dtype=object),
        "curve": np.array(names, dtype=object),
        "offset": v["Y"],
        "space_ahead": D,
        "space_behind": B,
        "clearance": c,
        "kerb": v["kerb"],
        "length": X,
        "x_min": pick["x_min"],
        "peak_steer_deg": np.degrees(pick["peak_steer"]),
        "max_steer_deg": np.degrees(v["phi"]),
        "exit_gap_min": pick["exit_gap_min"],
        "exit_gap_min_corner": X - v["L"] - v["TF"] - corner,
        "space_behind_min": pick["space_behind_min"],
        "gap_min": pick["gap_min"],
        "clearance_ahead": dist[:, 0],
        "clearance_behind": dist[:, 1],
        "clearance_kerb": pick["kerb_clearance"],
        "road_sweep": pick["road_sweep"],
        "kerb_swing": pick["kerb_swing"],
    }
    present = np.where(np.isnan(dist), np.inf, dist)
    worst = np.argmin(present, axis=1)
    worst_value = present[np.arange(R), worst]
    worst_u = 1.0 - where[np.arange(R), worst]  # the move-off leg runs the parking path backwards
    kerb_clear = pick["kerb_clearance"]
    worst = np.where(~np.isnan(kerb_clear) & (kerb_clear < worst_value), 2, worst)
    return Rows(columns, pair_row, pair_code, lim, chosen, worst, worst_u)


# --------------------------------------------------------------------------- one case, as objects


def _json_value(value: object) -> object:
    if isinstance(value, (np.floating, float)):
        number = float(value)
        return None if math.isnan(number) else number
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def _row(rows: Rows, i: int = 0) -> dict[str, object]:
    return {k: _json_value(a[i]) for k, a in rows.columns.items()}


@dataclass(frozen=True)
class Clearances:
    """Shortest distances from the body to each obstacle over the manoeuvre, m (negative: overlap)."""

    by_name: dict[str, float]
    worst_name: str | None
    worst_u: float | None  # where along the leg (0 start, 1 end) the smallest clearance occurs


@dataclass(frozen=True)
class _Plan:
    """Common to the plans: the row of answers, the curves' limits, the route and the obstacles."""

    vehicle: Vehicle
    parked: Vehicle
    values: dict[str, object]
    limits: tuple[CurveLimits, ...]
    route: Route
    obstacles: tuple[Rect, ...]
    clearances: Clearances
    motion: dict[str, object] = field(default_factory=dict)

    @property
    def feasible(self) -> bool:
        return bool(self.values["feasible"])

    @property
    def reason(self) -> str:
        return str(self.values["reason"])

    @property
    def curve(self) -> Curve:
        return get_curve(str(self.values["curve"]))

    @property
    def chosen(self) -> CurveLimits:
        return next(lim for lim in self.limits if lim.curve is self.curve)

    @property
    def length(self) -> float:
        return float(self.values["length"])

    @property
    def offset(self) -> float:
        return float(self.values["offset"])

    @property
    def clearance(self) -> float:
        return float(self.values["clearance"])

    def as_dict(self) -> dict[str, object]:
        return {
            "feasible": self.feasible,
            "reason": self.reason,
            "vehicle": self.vehicle.name,
            "parked_vehicle": self.parked.name,
            **{k: v for k, v in self.values.items() if k not in ("feasible", "reason")},
            "obstacles": [r.as_dict() for r in self.obstacles],
            "curves": [lim.as_dict() for lim in self.limits],
            **self.motion,
        }


class ParkPlan(_Plan):
    """The answer to "can this vehicle park in this gap, and how" (see the module docstring for terms).

    ``route`` is the reverse transfer in the scene frame; ``obstacles`` the
    parked cars (and kerb) in that frame; ``limits`` every curve considered.
    """

    @property
    def gap(self) -> float:
        return float(self.values["gap"])

    @property
    def start_offset(self) -> float:
        return float(self.values["start_offset"])

    @property
    def start_window(self) -> tuple[float, float]:
        return float(self.values["start_offset_min"]), float(self.values["start_offset_max"])


class MoveOffPlan(_Plan):
    """Moving off forwards from behind a parked car (Fig. 12), the time reverse of a park.

    Frame: the origin at the start position of the rear-axle midpoint, x
    forwards, y towards the road; the transfer goes from (0, 0) to (X, Y).
    The car ahead spans x ≥ L + TF + space_ahead; the kerb is on the right (−y).
    """


def _vehicle_rows(vehicle: Vehicle, parked: Vehicle) -> dict[str, float]:
    return dict(wheelbase=vehicle.wheelbase, front_overhang=vehicle.front_overhang,
                rear_overhang=vehicle.rear_overhang, width=vehicle.width, max_steer=vehicle.max_steer,
                parked_width=parked.width, parked_length=parked.length)


def _curve_code(curve: str | Curve) -> int:
    if not isinstance(curve, Curve) and str(curve).lower() == "auto":
        return AUTO
    return CURVE_CODES.index(get_curve(curve))


def _nan(value: float | None) -> float:
    return np.nan if value is None else value


def _check_inputs(**values: float | None) -> None:
    positive = ("gap", "offset", "length", "space_ahead")
    non_negative = ("clearance", "kerb", "space_behind")
    for name, value in values.items():
        if value is None:
            continue
        if not math.isfinite(value):
            raise FieldError(name, f"must be a finite number of metres, got {value!r}")
        if name in positive and value <= 0:
            raise FieldError(name, f"must be a positive number of metres, got {value!r}")
        if name in non_negative and value < 0:
            raise FieldError(name, f"must be a number of metres >= 0, got {value!r}")


def _worst(rows: Rows, names: list[str]) -> tuple[str | None, float | None]:
    k = int(rows.worst_obstacle[0])
    return (names[k], float(rows.worst_u[0])) if k < len(names) else (None, None)


def plan_park(
    vehicle: Vehicle,
    gap: float,
    *,
    curve: str | Curve = "auto",
    offset: float | None = None,
    start: float | None = None,
    length: float | None = None,
    clearance: float = 0.05,
    kerb: float | None = None,
    parked: Vehicle | None = None,
) -> ParkPlan:
    """Plan a reverse park into ``gap`` (Fig. 8): curve, length, start, clearances, or why not.

    Parameters
    ----------
    vehicle : Vehicle
    gap : float
        Δx2, from car 1's rear edge to car 2's front edge, m.
    curve : str or Curve
        ``auto`` (the usable curve with the shortest gap_min; continuous
        steering on ties), or a curve name.
    offset : float, optional
        Y, m (default: the vehicle's).
    start : float, optional
        Δx1, m (default: the middle of the feasible window).
    length : float, optional
        X, m (default: X_min, or longer where that is better).
    clearance : float
        c, kept to car 1, car 2 and the kerb, m (eq. 29's 0.05 by default).
    kerb : float, optional
        Distance of the kerb beyond the parked cars' kerb-side edge, m.
    parked : Vehicle, optional
        The parked cars (default: the same as ``vehicle``).
    """
    parked = vehicle if parked is None else parked
    offset = vehicle.offset if offset is None else offset
    _check_inputs(gap=gap, offset=offset, start=start, length=length, clearance=clearance, kerb=kerb)
    rows = park_rows(**_vehicle_rows(vehicle, parked), offset=offset, gap=gap, clearance=clearance, kerb=_nan(kerb),
                     start=_nan(start), length=_nan(length), curve=_curve_code(curve))
    values = _row(rows)
    limits = tuple(rows.limits_of(0))
    chosen = get_curve(str(values["curve"]))
    X, at = float(values["length"]), float(values["start_offset"])
    route = Route([Leg(ParallelTransfer(chosen, X, offset), reverse=True, label="reverse transfer")])
    extent = (at - parked.length - vehicle.length, at + gap + parked.length + vehicle.length)
    obstacles = _parked_rects(vehicle, parked, offset, at, gap, kerb, extent)
    names = [r.name for r in obstacles]
    by_name = {"car1": values["clearance_car1"], "car2": values["clearance_car2"]}
    if kerb is not None:
        by_name["kerb"] = values["clearance_kerb"]
    worst_name, worst_u = _worst(rows, names)
    if worst_name == "kerb":
        worst_u = _highest_point_u(route.legs[0], vehicle)
    return ParkPlan(vehicle, parked, values, limits, route, tuple(obstacles), Clearances(by_name, worst_name, worst_u))


def _highest_point_u(leg: Leg, vehicle: Vehicle) -> float:
    """Where along the leg the body reaches highest (towards the kerb of a park), u in [0, 1]."""
    u = np.linspace(0.0, 1.0, 2001)
    x, y, heading = leg.poses(leg.shape.x_start + (leg.shape.x_end - leg.shape.x_start) * u)
    top = body_corners(vehicle, x, y, heading)[..., 1].max(axis=-1)
    return float(u[int(np.argmax(top))])


def _parked_rects(vehicle: Vehicle, parked: Vehicle, offset: float, car1_rear: float, gap: float,
                  kerb: float | None, extent: tuple[float, float]) -> list[Rect]:
    top = offset + 0.5 * vehicle.width
    bottom = top - parked.width
    rects = [
        Rect("car1", car1_rear - parked.length, car1_rear, bottom, top),
        Rect("car2", car1_rear + gap, car1_rear + gap + parked.length, bottom, top),
    ]
    if kerb is not None:
        rects.append(Rect("kerb", extent[0], extent[1], top + kerb, top + kerb + KERB_DEPTH))
    return rects


def plan_moveoff(
    vehicle: Vehicle,
    *,
    space_ahead: float | None = None,
    space_behind: float | None = None,
    curve: str | Curve = "quintic",
    offset: float | None = None,
    length: float | None = None,
    clearance: float = 0.05,
    kerb: float | None = None,
    parked: Vehicle | None = None,
) -> MoveOffPlan:
    """Plan moving off from behind a parked car (Fig. 12); quintic by default, as the paper advises.

    Without ``space_ahead``, the answer is the space needed (``exit_gap_min``).
    ``space_behind`` places a car behind (none when not given).
    """
    parked = vehicle if parked is None else parked
    offset = vehicle.offset if offset is None else offset
    _check_inputs(space_ahead=space_ahead, space_behind=space_behind, offset=offset, length=length,
                  clearance=clearance, kerb=kerb)
    rows = moveoff_rows(**_vehicle_rows(vehicle, parked), offset=offset, clearance=clearance,
                        space_ahead=_nan(space_ahead), space_behind=_nan(space_behind), kerb=_nan(kerb),
                        length=_nan(length), curve=_curve_code(curve))
    values = _row(rows)
    limits = tuple(rows.limits_of(0))
    chosen = get_curve(str(values["curve"]))
    X = float(values["length"])
    route = Route([Leg(ParallelTransfer(chosen, X, offset), label="forward transfer")])
    ahead = float(values["exit_gap_min"]) if space_ahead is None else space_ahead
    front = vehicle.front_reach + ahead
    kerb_side = -0.5 * vehicle.width
    obstacles = [Rect("car_ahead", front, front + parked.length, kerb_side, kerb_side + parked.width)]
    by_name = {"car_ahead": values["clearance_ahead"]}
    names = ["car_ahead", "car_behind", "kerb"]
    if space_behind is not None:
        rear = -vehicle.rear_overhang - space_behind
        obstacles.append(Rect("car_behind", rear - parked.length, rear, kerb_side, kerb_side + parked.width))
        by_name["car_behind"] = values["clearance_behind"]
    if kerb is not None:
        obstacles.append(Rect("kerb", -vehicle.length - parked.length, front + parked.length + vehicle.length,
                              kerb_side - kerb - KERB_DEPTH, kerb_side - kerb))
        by_name["kerb"] = values["clearance_kerb"]
    worst_name, worst_u = _worst(rows, names)
    if worst_name == "kerb":
        worst_u = 1.0 - _highest_point_u(Leg(ParallelTransfer(chosen, X, offset), reverse=True), vehicle)
    return MoveOffPlan(vehicle, parked, values, limits, route, tuple(obstacles),
                       Clearances(by_name, worst_name, worst_u))

"""Parking limits: the one-move limit and every limit of a curve, for rows of cases or one case.

The terms are those of :mod:`ffplan.manoeuvres.parking`; the geometry is in
:mod:`ffplan.manoeuvres.geometry`.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ffplan.curves import Curve, get_curve
from ffplan.manoeuvres.geometry import CURVE_CODES, TransferGeometry, curve_codes, distinct
from ffplan.minimise import golden_minimise
from ffplan.records import record
from ffplan.steering import x_min_array
from ffplan.vehicle import Vehicle

FloatArray = NDArray[np.float64]

#: Gaps within this of each other count as a tie; the curve with continuous steering is preferred, m.
TIE_TOLERANCE = 1e-3
#: How much the exact (c = 0) and the paper's corner limits may differ before it is flagged, m.
CORNER_TOLERANCE = 1e-3
#: Above this many rows, rows of different curves are computed curve by curve.
_GROUP_ROWS = 64
#: A longer X is searched for up to this multiple of the shortest allowed one.
_LONGEST = 2.0
#: Up to this many rows (one answer and its curves), :func:`limits_arrays` keeps its answers for the
#: last _CACHE_SIZE distinct inputs.
_CACHED_ROWS = 32
_CACHE_SIZE = 256
_CACHE: dict[tuple, dict[str, FloatArray]] = {}


def one_move_limit(vehicle: Vehicle, parked_width: ArrayLike | None = None, clearance: ArrayLike = 0.0) -> FloatArray:
    """The shortest gap for one reverse move with the steering limit (see the module docstring), m."""
    return _one_move(vehicle.wheelbase, vehicle.front_overhang, vehicle.rear_overhang, vehicle.width,
                     vehicle.max_steer, vehicle.width if parked_width is None else parked_width, clearance)


def _one_move(L, TF, TB, W, max_steer, Wp, c):
    from ffplan.manoeuvres.one_move import one_move_gap

    return one_move_gap(L, TF, TB, W, max_steer, Wp, c)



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
    if shape[0] > _CACHED_ROWS:
        return _limits_rows(codes, L, TF, TB, W, phi, Wp, Y, c, kerb, length, contact)
    # a few rows (one answer): the limits do not depend on the gap, so a script asking about many gaps for
    # one vehicle computes them once; the key is every input bit and the curve objects themselves
    key = (tuple(CURVE_CODES[int(k)] for k in codes), contact,
           *(a.tobytes() for a in (L, TF, TB, W, phi, Wp, Y, c, kerb, length)))
    found = _CACHE.get(key)
    if found is None:
        found = _limits_rows(codes, L, TF, TB, W, phi, Wp, Y, c, kerb, length, contact)
        if len(_CACHE) >= _CACHE_SIZE:
            try:
                _CACHE.pop(next(iter(_CACHE)), None)  # the oldest entry
            except (RuntimeError, StopIteration):  # another thread changed it meanwhile: it stays bounded anyway
                pass
        _CACHE[key] = found
    return {k: v.copy() for k, v in found.items()}  # callers may write into theirs


def _limits_rows(codes, L, TF, TB, W, phi, Wp, Y, c, kerb, length, contact: bool) -> dict[str, FloatArray]:
    """:func:`limits_arrays` on rows already broadcast to one shape (R,), curve codes given."""
    shape = L.shape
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
    if want_contact and rows_in <= 32 and np.any(c > 0):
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


@record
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

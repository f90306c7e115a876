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
  TB + c + √((r_P + c)² − (R_min + W/2 − Wp)²), r_P = √((R_min + W/2)² + (L + TF)²),
  which is TB + √((L + TF)² + 2·R_min·W) for c = 0 and parked cars as wide as the vehicle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ffplan.curves import CURVES, Curve, ParallelTransfer, get_curve
from ffplan.errors import FieldError
from ffplan.footprint import Rect, body_corners, signed_distance_to_box
from ffplan.manoeuvres.geometry import CURVE_CODES, TransferGeometry, curve_codes, golden_minimise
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
#: A longer X is searched for up to this multiple of the shortest allowed one.
_LONGEST = 2.0


def one_move_limit(vehicle: Vehicle, parked_width: ArrayLike | None = None, clearance: ArrayLike = 0.0) -> FloatArray:
    """The shortest gap for one reverse move with the steering limit (see the module docstring), m."""
    return _one_move(vehicle.wheelbase, vehicle.front_overhang, vehicle.rear_overhang, vehicle.width,
                     vehicle.max_steer, vehicle.width if parked_width is None else parked_width, clearance)


def _one_move(L, TF, TB, W, max_steer, Wp, c):
    R = np.asarray(L) / np.tan(max_steer)
    r_p = np.hypot(R + 0.5 * np.asarray(W), np.asarray(L) + TF)
    return np.asarray(TB) + c + np.sqrt(np.maximum((r_p + c) ** 2 - (R + 0.5 * np.asarray(W) - Wp) ** 2, 0.0))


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
    for k in np.unique(codes):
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
) -> dict[str, FloatArray]:
    """Every parking limit of one curve for rows of cases (arrays of shape (R,), broadcast).

    ``kerb`` NaN: no kerb; ``length`` NaN: choose X — X_min, or longer where
    the kerb needs it or a longer transfer needs a shorter gap. ``max_steer``
    in radians. Returns arrays keyed ``x_min``, ``length``, ``peak_steer``,
    ``steer_ok``, ``start_offset_max``, ``start_offset_max_contact`` (c = 0),
    ``start_offset_max_corner``, ``car2_front_min``, ``gap_min``,
    ``exit_gap_min``, ``space_behind_min``, ``one_move_limit``, ``body_y_max``,
    ``body_y_min``, ``road_sweep``, ``kerb_swing``, ``kerb_clearance``
    (NaN without a kerb), ``kerb_ok``.
    """
    curve_rows = () if isinstance(curve, (str, Curve)) else np.shape(curve)
    values = [np.atleast_1d(np.asarray(v, dtype=float)) for v in
              (wheelbase, front_overhang, rear_overhang, width, max_steer, parked_width, offset, clearance, kerb, length)]
    shape = np.broadcast_shapes(curve_rows, *(v.shape for v in values))
    L, TF, TB, W, phi, Wp, Y, c, kerb, length = (np.array(np.broadcast_to(v, shape)) for v in values)
    codes = curve_codes(curve, shape[0])
    x_min = _per_curve(codes, lambda cv, l, y, p: x_min_array(cv, l, y, p)[0], L, Y, phi)
    auto = np.isnan(length)
    X = np.where(auto, x_min, length)

    def geometry(rows: NDArray[np.int_] | slice, X_rows: FloatArray) -> TransferGeometry:
        return TransferGeometry(codes[rows], X_rows, Y[rows], L[rows], TF[rows], TB[rows], W[rows], Wp[rows])

    everything = slice(None)
    rows_in = L.shape[0]
    contact = None
    if rows_in <= 32 and np.any(c > 0):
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
        contact[redo] = geometry(redo, X[redo]).start_offset_max(0.0)[0]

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
    clear_hi = kerb_line - geometry(rows, hi).limits(c).body_y_max >= c
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        ok = kerb_line - geometry(rows, mid).limits(c).body_y_max >= c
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


def _choose(limits: list[CurveLimits], usable: list[bool]) -> CurveLimits:
    """The usable curve with the shortest gap; within TIE_TOLERANCE, continuous steering first."""
    pool = [lim for lim, ok in zip(limits, usable) if ok] or limits
    shortest = min(lim.gap_min for lim in pool)
    tied = [lim for lim in pool if lim.gap_min <= shortest + TIE_TOLERANCE]
    return min(tied, key=lambda lim: (not lim.curve.continuous_steering, lim.gap_min))


@dataclass(frozen=True)
class Clearances:
    """Shortest distances from the body to each obstacle over the manoeuvre, m (negative: overlap)."""

    by_name: dict[str, float]
    worst_name: str | None
    worst_u: float | None  # where the smallest clearance occurs (x/X along the transfer)


def _clearances(leg: Leg, vehicle: Vehicle, obstacles: list[Rect], samples: int = 97, iterations: int = 40) -> Clearances:
    """Exact minimum over the leg of the signed distance to each obstacle (grid, then golden sections).

    The signed distance is continuous along the path, so the grid brackets
    each obstacle's closest approach and the golden sections refine it; all
    obstacles are searched together.
    """
    if not obstacles:
        return Clearances({}, None, None)
    shape = leg.shape
    span = shape.x_end - shape.x_start
    bounds = np.array([[r.x_min, r.x_max, r.y_min, r.y_max] for r in obstacles])  # (K, 4)

    def distance(u: FloatArray) -> FloatArray:  # u: (k, K) → (k, K)
        x, y, heading = leg.poses(shape.x_start + span * u)
        quads = body_corners(vehicle, x.reshape(-1), y.reshape(-1), heading.reshape(-1)).reshape(u.shape + (4, 2))
        return signed_distance_to_box(quads, bounds[:, 0], bounds[:, 1], bounds[:, 2], bounds[:, 3])

    grid = np.linspace(0.0, 1.0, samples)
    values = distance(np.repeat(grid[:, None], len(obstacles), axis=1))  # (samples, K)
    i = np.argmin(values, axis=0)
    lo = grid[np.maximum(i - 1, 0)][None, :]
    hi = grid[np.minimum(i + 1, samples - 1)][None, :]
    u_best, v_best = golden_minimise(distance, lo, hi, iterations)
    best = np.minimum(v_best[0], values[i, np.arange(len(obstacles))])
    where = np.where(v_best[0] <= values[i, np.arange(len(obstacles))], u_best[0], grid[i])
    k = int(np.argmin(best))
    return Clearances({r.name: float(v) for r, v in zip(obstacles, best)}, obstacles[k].name, float(where[k]))


@dataclass(frozen=True)
class ParkPlan:
    """The answer to "can this vehicle park in this gap, and how" (see the module docstring for terms).

    ``route`` is the reverse transfer in the scene frame; ``obstacles`` the
    parked cars (and kerb) in that frame; ``limits`` every curve considered.
    """

    feasible: bool
    reason: str
    vehicle: Vehicle
    parked: Vehicle
    curve: Curve
    offset: float
    gap: float
    clearance: float
    kerb: float | None
    chosen: CurveLimits
    limits: tuple[CurveLimits, ...]
    start_offset: float
    start_window: tuple[float, float]
    route: Route
    obstacles: tuple[Rect, ...]
    clearances: Clearances
    motion: dict[str, object] = field(default_factory=dict)

    @property
    def length(self) -> float:
        return self.chosen.length

    def as_dict(self) -> dict[str, object]:
        c = self.clearances.by_name
        return {
            "feasible": self.feasible,
            "reason": self.reason,
            "vehicle": self.vehicle.name,
            "parked_vehicle": self.parked.name,
            "curve": self.curve.name,
            "offset": self.offset,
            "gap": self.gap,
            "clearance": self.clearance,
            "kerb": self.kerb,
            "length": self.chosen.length,
            "x_min": self.chosen.x_min,
            "peak_steer_deg": math.degrees(self.chosen.peak_steer),
            "max_steer_deg": self.vehicle.max_steer_deg,
            "start_offset": self.start_offset,
            "start_offset_min": self.start_window[0],
            "start_offset_max": self.chosen.start_offset_max,
            "start_offset_max_contact": self.chosen.start_offset_max_contact,
            "start_offset_max_corner": self.chosen.start_offset_max_corner,
            "corner_test_binding": self.chosen.corner_test_binding,
            "gap_min": self.chosen.gap_min,
            "one_move_limit": self.chosen.one_move_limit,
            "clearance_car1": c.get("car1"),
            "clearance_car2": c.get("car2"),
            "clearance_kerb": c.get("kerb"),
            "road_sweep": self.chosen.road_sweep,
            "kerb_swing": self.chosen.kerb_swing,
            "obstacles": [r.as_dict() for r in self.obstacles],
            "curves": [lim.as_dict() for lim in self.limits],
            **self.motion,
        }


def _kerb_reason(chosen: CurveLimits, kerb: float, clearance: float) -> str:
    return (f"the {chosen.curve.name} transfer ({chosen.length:.2f} m) swings {chosen.kerb_swing:.3f} m beyond the "
            f"parked line; with a clearance of {clearance:.2f} m the kerb must be at least "
            f"{chosen.kerb_swing + clearance:.3f} m beyond it, not {kerb:.3f} m")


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


def _curves_to_consider(curve: str | Curve) -> list[Curve]:
    if isinstance(curve, Curve):
        return [curve]
    if str(curve).lower() == "auto":
        return list(CURVES.values())
    return [get_curve(curve)]


def _check_inputs(**values: float | None) -> None:
    for name, value in values.items():
        if value is None:
            continue
        if not math.isfinite(value):
            raise FieldError(name, f"must be a finite number of metres, got {value!r}")
        if name in ("gap", "offset", "length", "space_ahead", "space_behind") and value <= 0 and name != "space_behind":
            raise FieldError(name, f"must be a positive number of metres, got {value!r}")
        if name in ("clearance", "kerb", "space_behind") and value < 0:
            raise FieldError(name, f"must be a number of metres >= 0, got {value!r}")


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
        ``auto`` (the feasible curve with the shortest gap_min; continuous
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
    limits = curve_limits(vehicle, _curves_to_consider(curve), offset=offset, clearance=clearance, kerb=kerb,
                          length=length, parked=parked)
    fits = [lim.feasible_somewhere and gap >= lim.gap_min - 1e-9 for lim in limits]
    chosen = _choose(limits, fits)
    window = (chosen.car2_front_min - gap, chosen.start_offset_max)
    feasible = chosen.feasible_somewhere and gap >= chosen.gap_min - 1e-9
    reason = ""
    if start is None:
        start_at = 0.5 * (window[0] + window[1]) if feasible else chosen.start_offset_max
    else:
        start_at = start
    name = chosen.curve.name
    if not chosen.steer_ok:
        reason = (f"the {name} transfer of length {chosen.length:.2f} m needs {math.degrees(chosen.peak_steer):.1f}° of "
                  f"steering; {vehicle.name} allows {vehicle.max_steer_deg:g}° (X_min = {chosen.x_min:.2f} m)")
    elif not chosen.kerb_ok:
        reason = _kerb_reason(chosen, kerb, clearance)
    elif not feasible:
        fine = _digits(chosen.gap_min - gap)
        reason = (f"gap {_m(gap, fine)} m is {_m(chosen.gap_min - gap, fine)} m short of the "
                  f"{_m(chosen.gap_min, fine)} m the {name} curve needs")
    elif start is not None and not (window[0] - 1e-9 <= start <= window[1] + 1e-9):
        feasible = False
        if start > window[1]:
            reason = (f"start offset {start:.2f} m is beyond the {window[1]:.2f} m at which the body clears "
                      f"car 1 by {clearance:.2f} m")
        else:
            reason = (f"start offset {start:.2f} m is below the {window[0]:.2f} m needed to clear car 2 by "
                      f"{clearance:.2f} m in a {gap:.2f} m gap")
    else:
        reason = (f"{name} transfer of {chosen.length:.2f} m from a start offset of {start_at:.2f} m "
                  f"(feasible {window[0]:.2f} to {window[1]:.2f} m)")
    transfer = ParallelTransfer(chosen.curve, chosen.length, offset)
    route = Route([Leg(transfer, reverse=True, label="reverse transfer")])
    extent = (start_at - parked.length - vehicle.length, start_at + gap + parked.length + vehicle.length)
    obstacles = _parked_rects(vehicle, parked, offset, start_at, gap, kerb, extent)
    clearances = _clearances(route.legs[0], vehicle, obstacles)
    return ParkPlan(
        feasible=feasible,
        reason=reason,
        vehicle=vehicle,
        parked=parked,
        curve=chosen.curve,
        offset=offset,
        gap=gap,
        clearance=clearance,
        kerb=kerb,
        chosen=chosen,
        limits=tuple(limits),
        start_offset=start_at,
        start_window=window,
        route=route,
        obstacles=tuple(obstacles),
        clearances=clearances,
    )


@dataclass(frozen=True)
class MoveOffPlan:
    """Moving off forwards from behind a parked car (Fig. 12), the time reverse of a park.

    Frame: the origin at the start position of the rear-axle midpoint, x
    forwards, y towards the road; the transfer goes from (0, 0) to (X, Y).
    The car ahead spans x ≥ L + TF + space_ahead; the kerb is on the right (−y).
    """

    feasible: bool
    reason: str
    vehicle: Vehicle
    parked: Vehicle
    curve: Curve
    offset: float
    clearance: float
    space_ahead: float | None
    space_behind: float | None
    kerb: float | None
    chosen: CurveLimits
    limits: tuple[CurveLimits, ...]
    route: Route
    obstacles: tuple[Rect, ...]
    clearances: Clearances
    motion: dict[str, object] = field(default_factory=dict)

    @property
    def length(self) -> float:
        return self.chosen.length

    def as_dict(self) -> dict[str, object]:
        c = self.clearances.by_name
        return {
            "feasible": self.feasible,
            "reason": self.reason,
            "vehicle": self.vehicle.name,
            "parked_vehicle": self.parked.name,
            "curve": self.curve.name,
            "offset": self.offset,
            "space_ahead": self.space_ahead,
            "space_behind": self.space_behind,
            "clearance": self.clearance,
            "kerb": self.kerb,
            "length": self.chosen.length,
            "x_min": self.chosen.x_min,
            "peak_steer_deg": math.degrees(self.chosen.peak_steer),
            "max_steer_deg": self.vehicle.max_steer_deg,
            "exit_gap_min": self.chosen.exit_gap_min,
            "exit_gap_min_corner": (None if self.chosen.start_offset_max_corner is None else
                                    self.chosen.length - self.vehicle.front_reach - self.chosen.start_offset_max_corner),
            "space_behind_min": self.chosen.space_behind_min,
            "gap_min": self.chosen.gap_min,
            "clearance_ahead": c.get("car_ahead"),
            "clearance_behind": c.get("car_behind"),
            "clearance_kerb": c.get("kerb"),
            "road_sweep": self.chosen.road_sweep,
            "kerb_swing": self.chosen.kerb_swing,
            "obstacles": [r.as_dict() for r in self.obstacles],
            "curves": [lim.as_dict() for lim in self.limits],
            **self.motion,
        }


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
    limits = curve_limits(vehicle, _curves_to_consider(curve), offset=offset, clearance=clearance, kerb=kerb,
                          length=length, parked=parked)
    fits = [lim.feasible_somewhere and (space_ahead is None or space_ahead >= lim.exit_gap_min - 1e-9)
            and (space_behind is None or space_behind >= lim.space_behind_min - 1e-9) for lim in limits]
    pool = [lim for lim, ok in zip(limits, fits) if ok] or limits
    shortest = min(lim.exit_gap_min for lim in pool)
    chosen = min((lim for lim in pool if lim.exit_gap_min <= shortest + TIE_TOLERANCE),
                 key=lambda lim: (not lim.curve.continuous_steering, lim.exit_gap_min))
    name = chosen.curve.name
    feasible = chosen.feasible_somewhere
    if not chosen.steer_ok:
        reason = (f"the {name} transfer of length {chosen.length:.2f} m needs {math.degrees(chosen.peak_steer):.1f}° of "
                  f"steering; {vehicle.name} allows {vehicle.max_steer_deg:g}° (X_min = {chosen.x_min:.2f} m)")
    elif not chosen.kerb_ok:
        reason = _kerb_reason(chosen, kerb, clearance)
    elif space_ahead is not None and space_ahead < chosen.exit_gap_min - 1e-9:
        feasible = False
        fine = _digits(chosen.exit_gap_min - space_ahead)
        reason = (f"space ahead {_m(space_ahead, fine)} m is {_m(chosen.exit_gap_min - space_ahead, fine)} m short "
                  f"of the {_m(chosen.exit_gap_min, fine)} m the {name} curve needs")
    elif space_behind is not None and space_behind < chosen.space_behind_min - 1e-9:
        feasible = False
        reason = (f"space behind {space_behind:.2f} m is short of the {chosen.space_behind_min:.2f} m the "
                  f"{name} curve needs to clear the car behind by {clearance:.2f} m")
    elif space_ahead is None:
        reason = f"the {name} curve needs {chosen.exit_gap_min:.2f} m of space ahead ({chosen.length:.2f} m transfer)"
    else:
        reason = f"{name} transfer of {chosen.length:.2f} m; {chosen.exit_gap_min:.2f} m of space ahead needed"
    ahead = chosen.exit_gap_min if space_ahead is None else space_ahead
    transfer = ParallelTransfer(chosen.curve, chosen.length, offset)
    route = Route([Leg(transfer, label="forward transfer")])
    front = vehicle.front_reach + ahead
    kerb_side = -0.5 * vehicle.width
    obstacles = [Rect("car_ahead", front, front + parked.length, kerb_side, kerb_side + parked.width)]
    if space_behind is not None:
        rear = -vehicle.rear_overhang - space_behind
        obstacles.append(Rect("car_behind", rear - parked.length, rear, kerb_side, kerb_side + parked.width))
    if kerb is not None:
        obstacles.append(Rect("kerb", -vehicle.length - parked.length, front + parked.length + vehicle.length,
                              kerb_side - kerb - KERB_DEPTH, kerb_side - kerb))
    clearances = _clearances(route.legs[0], vehicle, obstacles)
    return MoveOffPlan(
        feasible=feasible,
        reason=reason,
        vehicle=vehicle,
        parked=parked,
        curve=chosen.curve,
        offset=offset,
        clearance=clearance,
        space_ahead=space_ahead,
        space_behind=space_behind,
        kerb=kerb,
        chosen=chosen,
        limits=tuple(limits),
        route=route,
        obstacles=tuple(obstacles),
        clearances=clearances,
    )

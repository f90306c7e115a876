"""The vectorised engine of ``park`` and ``moveoff``: R cases at once, arrays in, columns out."""

from __future__ import annotations


import numpy as np
from numpy.typing import ArrayLike, NDArray

from ffplan.curves import CURVES
from ffplan.footprint import BodyBoxDistance, rect_box_signed_distance
from ffplan.manoeuvres.geometry import CURVE_CODES, TransferGeometry, distinct, run_starts
from ffplan.manoeuvres.parking.limits import (
    _GROUP_ROWS,
    CORNER_TOLERANCE,
    TIE_TOLERANCE,
    CurveLimits,
    _curve_limits_row,
    contact_limits,
    limits_arrays,
)
from ffplan.manoeuvres.parking.reasons import _beside_words, _digits, _kerb_words, _m, _steer_reason
from ffplan.minimise import golden_minimise, lookahead_depth
from ffplan.records import record

FloatArray = NDArray[np.float64]

#: Curve code meaning "choose the best" (``--curve auto``).
AUTO = -1


def _pairs(codes: NDArray[np.int_]) -> tuple[NDArray[np.int_], NDArray[np.int_]]:
    """(row, curve) pairs to evaluate: the ``in_auto`` curves (the paper's three) for AUTO rows, the given one otherwise."""
    candidates = np.array([k for k, c in enumerate(CURVE_CODES) if c.in_auto], dtype=np.int_)
    counts = np.where(codes == AUTO, candidates.size, 1)
    pair_row = np.repeat(np.arange(codes.size), counts)
    first = np.cumsum(counts) - counts
    within = np.arange(pair_row.size) - first[pair_row]
    pair_code = np.where(codes[pair_row] == AUTO, candidates[np.minimum(within, candidates.size - 1)], codes[pair_row])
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
    bodies: dict[int, BodyBoxDistance] = {}  # by the poses' dimensions: the grid's (R, M, K), the searches' (R, K)

    def distance(u: FloatArray, bounds: FloatArray) -> FloatArray:
        x, y, cos, sin = geometry.pose(u)
        body = bodies.get(u.ndim)
        if body is None:
            col = (slice(None),) + (None,) * (u.ndim - 1)
            body = bodies[u.ndim] = BodyBoxDistance(front[col], rear[col], half[col], bounds[..., 0], bounds[..., 1],
                                                    bounds[..., 2], bounds[..., 3], ndim=u.ndim)
        return body(x, y, -cos, -sin)  # the front points against the travel: θ + π

    def searched(t: FloatArray) -> FloatArray:
        """The distance at u of shape (R, K), or (R, K, m) when the golden sections look ahead."""
        if t.ndim == 2:
            return distance(t, boxes)
        body = bodies.get(4)  # the grid's poses are (R, M, K); these (R, K, m): kept under another key
        if body is None:
            col = (slice(None), None, None)
            bounds = boxes[:, :, None, :]
            body = bodies[4] = BodyBoxDistance(front[col], rear[col], half[col], bounds[..., 0], bounds[..., 1],
                                               bounds[..., 2], bounds[..., 3], ndim=3)
        x, y, cos, sin = geometry.pose(t)
        return body(x, y, -cos, -sin)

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
    u_best, v_best = golden_minimise(searched, grid[np.maximum(first - 1, 0)],
                                     grid[np.minimum(first + 1, samples - 1)], iterations, lookahead_depth(first.size))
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


@record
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


def _has_fitted(pair_code: NDArray[np.int_]) -> bool:
    """Whether any (row, curve) pair is of the registered ``fitted`` curve (else its module is not imported)."""
    from ffplan.curves import CURVE_CODES

    return bool(np.any(pair_code == CURVE_CODES.index(CURVES["fitted"])))


def _pair_limits(v: dict[str, FloatArray]):
    """The (row, curve) pairs of the rows ``v`` and their limits (see :func:`limits_arrays`).

    With many rows, the limit without clearance is left for the chosen pairs (:func:`_choose_pairs`).
    """
    pair_row, pair_code = _pairs(v["curve"].astype(np.int_))
    length = v["length"][pair_row]
    if "fitted" in CURVES and _has_fitted(pair_code):  # rows of the fitted curve: fit each case first (fitting.py)
        from ffplan.manoeuvres.fitting import fit_rows

        pair_code, length = fit_rows(pair_code, length, v, pair_row)
    lim = limits_arrays(pair_code, wheelbase=v["L"][pair_row], front_overhang=v["TF"][pair_row],
                        rear_overhang=v["TB"][pair_row], width=v["W"][pair_row], max_steer=v["phi"][pair_row],
                        parked_width=v["Wp"][pair_row], offset=v["Y"][pair_row], clearance=v["c"][pair_row],
                        kerb=v["kerb"][pair_row], length=length,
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


def _scene(v: dict[str, FloatArray], pick: dict[str, FloatArray], codes_chosen: NDArray[np.int_],
           car1_rear: FloatArray, car2_front: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Clearances of the chosen transfers to the parked cars: car 1 ending at ``car1_rear``, car 2 starting at
    ``car2_front`` (parking frame, m). Returns (distance, u), shape (R, 2)."""
    geometry = TransferGeometry(codes_chosen, pick["length"], v["Y"], v["L"], v["TF"], v["TB"], v["W"], v["Wp"])
    ya, yb = geometry.strip_low, geometry.strip_high
    boxes = np.stack([
        np.stack([car1_rear - v["TLp"], car1_rear, ya, yb], axis=-1),
        np.stack([car2_front, car2_front + v["TLp"], ya, yb], axis=-1),
    ], axis=1)
    return _clearance_rows(geometry, boxes)


def _first_reason(v: dict[str, FloatArray], pick: dict[str, FloatArray], beside: NDArray[np.bool_], i: int,
                  name: str, which: str) -> str | None:
    """The reason shared by park and moveoff when row ``i`` fails before its spaces matter: the pose
    beside the parked line, the steering limit, the kerb (None when none of them fails)."""
    if not beside[i]:
        return _beside_words(v, i, which)
    if not pick["steer_ok"][i]:
        return _steer_reason(name, pick["length"][i], pick["peak_steer"][i], v["phi"][i], pick["x_min"][i])
    if not pick["kerb_ok"][i]:
        return _kerb_words(name, pick["length"][i], pick["kerb_swing"][i], v["kerb"][i], v["c"][i])
    return None


def _worst_obstacle(dist: FloatArray, where: FloatArray, kerb_clear: FloatArray,
                    backwards: bool) -> tuple[NDArray[np.int_], FloatArray]:
    """Where the smallest clearance is, for the picture: car 1 (0), car 2 (1), then the kerb (2, at the body's
    highest point); u along the command's leg (``backwards``: it runs the parking path backwards)."""
    R = dist.shape[0]
    present = np.where(np.isnan(dist), np.inf, dist)
    worst = np.argmin(present, axis=1)
    worst_value = present[np.arange(R), worst]
    worst_u = where[np.arange(R), worst]
    if backwards:
        worst_u = 1.0 - worst_u
    worst = np.where(~np.isnan(kerb_clear) & (kerb_clear < worst_value), 2, worst)
    return worst, worst_u


def _arcs_short_of_limit(v: dict[str, FloatArray], pick: dict[str, FloatArray], i: int) -> str:
    """For the two arcs above the one-move limit: the first arc is too short to clear car 1; the offset that is not."""
    from ffplan.manoeuvres.arcs_limit import LIMIT_TOLERANCE, arcs_limit_offset

    excess = pick["gap_min"][i] - pick["one_move_limit"][i]
    if not excess > LIMIT_TOLERANCE:
        return ""
    needed = arcs_limit_offset(wheelbase=v["L"][i], front_overhang=v["TF"][i], rear_overhang=v["TB"][i],
                               width=v["W"][i], max_steer=v["phi"][i], parked_width=v["Wp"][i], clearance=v["c"][i])
    where = "no offset below 2·R_min does" if np.isnan(needed) else f"an offset of {needed:.3f} m reaches it"
    return (f"; the offset {v['Y'][i]:.3f} m is too small for the first arc to clear car 1: the arcs need "
            f"{pick['gap_min'][i]:.3f} m, {excess:.3f} m above the one-move limit {pick['one_move_limit'][i]:.3f} m; "
            f"{where}")


def _nan_rows_quietly(planner):
    """Rows outside a curve's family (two arcs at Y ≥ 2 R_min) are NaN throughout: no numpy warnings for them."""
    import functools

    @functools.wraps(planner)
    def quiet(*args, **kwargs):
        with np.errstate(invalid="ignore"):
            return planner(*args, **kwargs)

    return quiet


@_nan_rows_quietly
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
    max_steer_gradient: ArrayLike = np.nan,
) -> Rows:
    """Reverse parking for R cases at once (arrays of shape (R,), broadcast); the core of ``park``.

    ``curve``: codes of :data:`~ffplan.manoeuvres.geometry.CURVE_CODES`, or
    AUTO; ``kerb``, ``start``, ``length``: NaN when not given; ``max_steer`` in
    radians. Columns: the scalar fields of ``park --json`` (see the README).
    """
    v = _as_rows(L=wheelbase, TF=front_overhang, TB=rear_overhang, W=width, phi=max_steer, Wp=parked_width,
                 TLp=parked_length, Y=offset, gap=gap, c=clearance, kerb=kerb, start=start, length=length,
                 curve=curve, sigma=max_steer_gradient)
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
    dist, where = _scene(v, pick, codes_chosen, start_at, start_at + gap)
    kerb_clear = pick["kerb_clearance"]
    reasons = []
    for i in range(R):
        name = names[i]
        first = _first_reason(v, pick, beside, i, name, "start")
        if first is not None:
            reasons.append(first)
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
        if beside[i] and name == "arcs":
            reasons[-1] += _arcs_short_of_limit(v, pick, i)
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
    worst, worst_u = _worst_obstacle(dist, where, kerb_clear, backwards=False)
    return Rows(columns, pair_row, pair_code, lim, chosen, worst, worst_u)


@_nan_rows_quietly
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
    max_steer_gradient: ArrayLike = np.nan,
) -> Rows:
    """Moving off for R cases at once; the core of ``moveoff`` (quintic, code 0, by default).

    Computed in the parking frame (the car ahead is car 1 with Δx1 = X − L − TF − D,
    the car behind is car 2 with its front at X + TB + B); distances are the
    same in the move-off frame, a half-turn of it.
    """
    v = _as_rows(L=wheelbase, TF=front_overhang, TB=rear_overhang, W=width, phi=max_steer, Wp=parked_width,
                 TLp=parked_length, Y=offset, c=clearance, D=space_ahead, B=space_behind, kerb=kerb,
                 length=length, curve=curve, sigma=max_steer_gradient)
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
    ahead_used = np.where(np.isnan(D), pick["exit_gap_min"], D)
    behind_used = np.where(np.isnan(B), 1e6, B)  # no car behind: far away
    dist, where = _scene(v, pick, codes_chosen, X - v["L"] - v["TF"] - ahead_used, X + v["TB"] + behind_used)
    dist[:, 1] = np.where(np.isnan(B), np.nan, dist[:, 1])
    reasons = []
    for i in range(R):
        name = names[i]
        first = _first_reason(v, pick, beside, i, name, "end")
        if first is not None:
            reasons.append(first)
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
        # the tie rule (issue 10 class 10) as for park's gap_min: the smallest space any allowed curve needs
        "exit_gap_min": _smallest_allowed(pair_row, R, lim, "exit_gap_min", pick["exit_gap_min"]),
        "exit_gap_min_corner": X - v["L"] - v["TF"] - corner,
        "space_behind_min": pick["space_behind_min"],
        "gap_min": pick["gap_min"],
        "clearance_ahead": dist[:, 0],
        "clearance_behind": dist[:, 1],
        "clearance_kerb": pick["kerb_clearance"],
        "road_sweep": pick["road_sweep"],
        "kerb_swing": pick["kerb_swing"],
    }
    worst, worst_u = _worst_obstacle(dist, where, pick["kerb_clearance"], backwards=True)
    return Rows(columns, pair_row, pair_code, lim, chosen, worst, worst_u)

"""Fit the ``fitted`` curve to one park: the shape and length with the shortest gap under the steering bounds.

The family is :class:`ffplan.curves.fitted.Fitted` (the quintic plus K odd
terms that keep y, y', y'' at both ends). For coefficients c:

1. the length is the shortest X at which both bounds hold along the whole
   path: |φ| ≤ φmax (eq. 3-5) and |dφ/ds| ≤ σ, where, with r = Y/X,

       κ = (r²/Y)·g''/(1 + r²g'²)^{3/2},
       dκ/ds = (r³/Y²)·[g'''(1 + r²g'²) − 3r²g'g''²]/(1 + r²g'²)³,
       dφ/ds = L·(dκ/ds)/(1 + L²κ²);

   both peaks grow with r, so the largest r meeting both is found by
   bisection (on a grid of u during the search, exactly at the end);
2. the gap is the exact park gap at that X (:class:`TransferGeometry`, the
   whole footprint against both parked cars with the clearance; a kerb that
   the body would come within c of is a penalty).

The parameters minimise that gap (Nelder-Mead as scipy.optimize's, step
for step, a fixed number of evaluations from fixed starts: deterministic). With a finite σ the
polynomial members are searched from the quintic (c = 0), the ramp members
from wide ramps (where σ exceeds the quintic's own peak gradient) and the
steering-profile members over their hold angle φ* (a grid, then golden
sections: :func:`_profile_candidates`; their steering ramps at σ·(1 − 2e-3),
room for the Hermite pieces' error, and their length is sought next to the
length they were built for: :func:`_profile_length`); with σ = inf only the
ramp members, from short ramps (each
ramp at least :data:`_MIN_RAMP` of X: the steering rises from straight over
at least 1 % of the transfer). The answer is never worse than the quintic
under the same bounds: the quintic is a candidate and is kept if nothing
beats it.

How a curve with standstill steering "meets σ": its steering jumps (cubic,
cosine, arcs at their ends; arcs at the middle) happen at rest, so only the
in-motion gradient counts; the cubic's and cosine's are small (14 and 16 °/m
for the car at X_min), so they meet the default 30 °/m at X_min, with two
standstill phases. A curve driven without standstill steering (y'' = 0 at
the ends) has to ramp its steering from 0 to φmax within σ, so at the default
σ the fitted gap is shorter than the lengthened quintic's but longer than the
cubic's and cosine's at X_min: the price of steering only in motion, which
``ffplan curves`` reports.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ffplan import defaults

from ffplan.curves.fitted import TERMS, Fitted
from ffplan.records import record

__all__ = ["FitResult", "fit_park", "steer_bounds_length", "peak_steer_gradient"]

#: u grid on which the bounds are checked during the search (the final length is exact).
_GRID = np.linspace(0.0, 1.0, 401)
#: Geometric grids of candidate slope ratios, refined this many times.
_CANDIDATES, _PASSES = 24, 7
#: Nelder-Mead evaluations of the gap.
_EVALUATIONS = 180
#: Poses (u = x/X) at which the contacts are evaluated during the search (the answer is computed exactly).
_POSES = np.linspace(0.0, 1.0, 601)
#: A body that comes within the clearance of the kerb: this much gap per metre short.
_KERB_PENALTY = 100.0


@record
class FitResult:
    """The fitted member and its length for one park.

    Attributes
    ----------
    curve : Fitted
    length : float
        X, m: the shortest length meeting both bounds.
    gap_min : float
        The gap at that length during the search, m (the planner recomputes it exactly).
    quintic_gap : float
        The quintic's gap under the same bounds (the starting point), m.
    evaluations : int
    """

    curve: Fitted
    length: float
    gap_min: float
    quintic_gap: float
    evaluations: int


def _bounded_ratio(g1, g2, g3, offset, wheelbase, max_steer, sigma):
    """The largest r = Y/X with max |φ| ≤ φmax and max |dφ/ds| ≤ σ over the samples (arrays of u).

    Both peaks grow with r: candidates on a geometric grid bracket the largest
    feasible r, and the bracket is gridded again (5 passes: ~1e-9 relative).
    """
    ok = _ratio_test(g1, g2, g3, offset, wheelbase, max_steer, sigma)
    lo, hi = 1e-4, 50.0
    for _ in range(_PASSES):
        r = _geomspace(lo, hi)
        good = ok(r)
        if good.all():
            return float(r[-1])
        first_bad = int(np.argmin(good))
        if first_bad == 0:
            return float(r[0])
        lo, hi = float(r[first_bad - 1]), float(r[first_bad])
    return lo


def _ratio_test(g1, g2, g3, offset, wheelbase, max_steer, sigma):
    """ok(r) -> bool array: max |φ| ≤ φmax and max |dφ/ds| ≤ σ over the samples at each slope ratio r (ascending).

    For ascending r the answer is read up to its first False only: the gradient is computed only
    for the rows within the steering bound up to the first failure.
    """
    t = offset * math.tan(max_steer) / wheelbase
    g1, g2, g3 = g1[None, :], np.abs(g2)[None, :], g3[None, :]
    g1sq, g1g2sq = g1 * g1, g1 * g2 * g2

    def ok(r: np.ndarray) -> np.ndarray:
        r = r[:, None]
        r2 = r * r
        grow = 1.0 + r2 * g1sq
        scaled = r2 * g2 / (grow * np.sqrt(grow))  # Y·|κ|
        fine = scaled.max(axis=1) <= t
        if math.isfinite(sigma) and fine.any():
            # the gradient only of the rows within the steering bound up to its first failure: the caller
            # reads the first False only (``all`` and ``argmin``), which cannot lie beyond it
            first = int(np.argmin(fine)) if not fine.all() else fine.size
            rows = np.nonzero(fine[:first])[0]
            r, r2, grow, scaled = r[rows], r2[rows], grow[rows], scaled[rows]
            kappa = scaled / offset
            dk = (r * r2 / offset**2) * np.abs(g3 * grow - 3.0 * r2 * g1g2sq) / (grow * grow * grow)
            fine[rows] = (wheelbase * dk / (1.0 + (wheelbase * kappa) ** 2)).max(axis=1) <= sigma
        return fine

    return ok


#: A steering-profile member's length is sought within this fraction below the length it was built for.
_PROFILE_SPAN = 0.01
#: Bisection steps of that length: exact (relative bracket 0.01 / 2**36 ~ 1.5e-13) and during the search
#: (0.01 / 2**24 ~ 6e-10, far below the search grid's own error).
_PROFILE_BISECTIONS, _PROFILE_SEARCH_BISECTIONS = 36, 24
#: Where the built length itself misses a bound, lengths up to (1 + _PROFILE_SPAN)·X_b in this many steps.
_PROFILE_STEPS_UP = 4


def _profile_length(curve, offset: float, feasible, bisections: int = _PROFILE_BISECTIONS) -> float | None:
    """The shortest X next to X_b with ``feasible(X)``, X_b = Y/r_b the length ``curve`` was built for, m.

    A steering-profile member's bounds need not be monotone in X: stretched
    past X_b, a member with a short hold can exceed σ again at the top of its
    ramp, and on a steep transfer (headings above 54.7°, where
    (1 + y'²)^{-3/2} grows faster than y'' falls) its peak steering can grow
    again. Its length is therefore sought next to X_b, where its steering
    ramps at σ·(1 − margin) and peaks at φ* ≤ φmax: the shortest feasible X in
    [(1 − _PROFILE_SPAN)·X_b, X_b] by bisection (the gradient at the start of
    the first ramp falls as X grows); where X_b misses a bound, the first
    feasible of a few lengths up to (1 + _PROFILE_SPAN)·X_b, then bisection
    below it. None where none is feasible (the caller takes the general route).

    Parameters
    ----------
    curve : Fitted
        A steering-profile member.
    offset : float
        Y, m.
    feasible : callable
        feasible(X) -> bool: both bounds hold at length X, m.
    """
    built = abs(offset) / curve.profile_ratio
    if feasible(built):
        lo, hi = (1.0 - _PROFILE_SPAN) * built, built
        if feasible(lo):
            return lo
    else:  # the first feasible of a few lengths above it (the pieces' error beyond the margin)
        lo = built
        for k in range(1, _PROFILE_STEPS_UP + 1):
            hi = built * (1.0 + _PROFILE_SPAN * k / _PROFILE_STEPS_UP)
            if feasible(hi):
                break
            lo = hi
        else:
            return None
    for _ in range(bisections):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if feasible(mid) else (mid, hi)
    return hi


def _search_length(curve, g1, g2, g3, offset, wheelbase, max_steer, sigma) -> float:
    """X, m, meeting both bounds on the samples g1, g2, g3 of ``curve`` (the search's length)."""
    if getattr(curve, "profile", None) is not None:
        ok = _ratio_test(g1, g2, g3, offset, wheelbase, max_steer, sigma)
        X = _profile_length(curve, offset, lambda x: bool(ok(np.array([offset / x]))[0]), _PROFILE_SEARCH_BISECTIONS)
        if X is not None:
            return X
    return offset / _bounded_ratio(g1, g2, g3, offset, wheelbase, max_steer, sigma)


#: 0, 1, ..., _CANDIDATES - 1, for :func:`_geomspace`.
_STEPS = np.arange(0, _CANDIDATES, dtype=float)


def _geomspace(lo: float, hi: float) -> np.ndarray:
    """``np.geomspace(lo, hi, _CANDIDATES)`` for 0 < lo < hi, with the same operations (the same bits), less overhead."""
    start, stop = np.log10(np.float64(lo)), np.log10(np.float64(hi))
    y = _STEPS * ((stop - start) / (_CANDIDATES - 1))
    y += start
    y[-1] = stop
    out = np.power(10.0, y)
    out[0], out[-1] = lo, hi
    return out


def _search_grid(curve) -> np.ndarray:
    """The u at which the bounds are checked during the search: a uniform grid, dense on short ramps."""
    points = getattr(curve, "breakpoints", ())
    if not points:
        return _GRID
    if getattr(curve, "profile", None) is not None:  # a steering-profile member: 9 points across each piece
        half = curve.piece_grid(9)
        return np.unique(np.concatenate([_GRID, half, 1.0 - half]))
    a, m = points[0], points[1]
    extra = np.concatenate([a * _DENSE, m + (0.5 - m) * _DENSE])
    extra = np.concatenate([extra, 1.0 - extra])
    return np.unique(np.concatenate([_GRID, extra]))


#: Relative positions of the extra samples on each ramp.
_DENSE = np.linspace(0.0, 1.0, 41)


def peak_steer_gradient(curve, length: float, offset: float, wheelbase: float, samples: int = 801) -> tuple[float, float]:
    """max |dφ/ds| (rad/m) along a transfer and where (u = x/X): a grid, then golden sections (exact derivatives)."""
    from ffplan.minimise import golden_minimise

    r = abs(offset) / length

    def rate(u):
        g1, g2, g3 = curve.g1(u, r), curve.g2(u, r), curve.g3(u, r)
        grow = 1.0 + r * r * g1 * g1
        kappa = (r * r / abs(offset)) * g2 / grow**1.5
        dk = (r**3 / offset**2) * (g3 * grow - 3.0 * r * r * g1 * g2 * g2) / grow**3
        return np.abs(wheelbase * dk / (1.0 + (wheelbase * kappa) ** 2))

    u = np.linspace(0.0, 1.0, samples)
    if getattr(curve, "breakpoints", ()):  # short ramps: sample them densely too
        u = np.unique(np.concatenate([u, _search_grid(curve)]))
    values = rate(u)
    i = int(np.argmax(values))
    lo, hi = np.array([u[max(i - 1, 0)]]), np.array([u[min(i + 1, u.size - 1)]])
    at, best = golden_minimise(lambda x: -rate(x), lo, hi, 40)
    return max(float(-best[0]), float(values[i])), float(at[0])


def steer_bounds_length(curve, offset: float, wheelbase: float, max_steer: float, sigma: float) -> float:
    """The shortest X meeting |φ| ≤ φmax (numeric X_min, eq. 19) and |dφ/ds| ≤ σ (bisection on the exact peak).

    A steering-profile member's X is sought next to the length it was built for (:func:`_profile_length`),
    with both peaks evaluated at each trial length.
    """
    from ffplan.steering import x_min_array

    from scipy.optimize import brentq

    def excess(length: float) -> float:
        return peak_steer_gradient(curve, length, offset, wheelbase)[0] - sigma

    if getattr(curve, "profile", None) is not None and math.isfinite(sigma):
        limit = abs(offset) * math.tan(max_steer) / wheelbase  # Y·|κ| at φmax

        def steer_ok(length: float) -> bool:  # the peak steering at this length (eq. 19), not X_min's root
            r = np.array([abs(offset) / length])
            return float(curve.scaled_curvature(curve.numeric_peak_u(r), r)[0]) <= limit

        X = _profile_length(curve, offset, lambda x: steer_ok(x) and excess(x) <= 0.0)
        if X is not None:
            return X
    x_steer = float(x_min_array(curve, wheelbase, offset, max_steer)[0])
    if not math.isfinite(sigma) or excess(x_steer) <= 0.0:
        return x_steer
    hi = 2.0 * x_steer
    while excess(hi) > 0.0:
        hi *= 2.0
    root = brentq(excess, x_steer, hi, xtol=1e-12 * hi, rtol=1e-14, maxiter=200)
    while excess(root) > 0.0:  # on the feasible side of the root
        root *= 1.0 + 1e-13
    return root


def fit_park(*, wheelbase: float, front_overhang: float, rear_overhang: float, width: float, max_steer: float,
             parked_width: float, offset: float, clearance: float, kerb: float = math.nan,
             sigma: float = math.inf) -> FitResult:
    """The fitted member with the shortest park gap for one case (see the module docstring).

    Parameters
    ----------
    wheelbase, front_overhang, rear_overhang, width : float
        L, TF, TB, W of the vehicle, m.
    max_steer : float
        φmax, radians.
    parked_width, offset, clearance : float
        Wp, Y and c, m.
    kerb : float
        Distance of the kerb beyond the parked line, m (NaN: none).
    sigma : float
        Bound on |dφ/ds|, rad/m (inf: none).
    """
    key = tuple(float(v) for v in (wheelbase, front_overhang, rear_overhang, width, max_steer, parked_width, offset,
                                   clearance, kerb, sigma))
    return _fit(key)


@lru_cache(maxsize=256)
def _fit(key: tuple[float, ...]) -> FitResult:
    from ffplan.manoeuvres.geometry import TransferGeometry

    L, TF, TB, W, phi, Wp, Y, c, kerb, sigma = key
    kerb_line = Y + 0.5 * W + kerb
    clearance = np.array([c])
    evaluations = 0

    def gap_of(coefficients) -> tuple[float, float, Fitted]:
        nonlocal evaluations
        evaluations += 1
        curve = coefficients if isinstance(coefficients, Fitted) else Fitted(tuple(float(v) for v in coefficients))
        grid = _search_grid(curve)
        g1, g2, g3 = curve.g1(grid), curve.g2(grid), curve.g3(grid)
        if np.any(g1 < 0.0):  # not monotone: the transfer would wander back
            return math.inf, math.nan, curve
        X = _search_length(curve, g1, g2, g3, Y, L, phi, sigma)
        # the contacts of every pose of a dense grid, in closed form (the search's gap; exact at the end)
        car1, car2, y_top, _ = TransferGeometry(curve, X, Y, L, TF, TB, W, Wp)._profiles(_POSES[None, :], clearance)
        gap = float(car2.max() - car1.min())
        if math.isfinite(kerb):
            short = c - (kerb_line - float(y_top.max()))
            if short > 0.0:
                gap += _KERB_PENALTY * short
        return gap, X, curve

    start = np.zeros(TERMS)
    quintic_gap, _, _ = gap_of(start)
    candidates = [(quintic_gap, Fitted((), sigma))]
    if math.isfinite(sigma):  # the polynomial members: a bounded gradient wants long, gentle ramps
        x, fun = _nelder_mead(lambda v: gap_of(v)[0], _simplex(), _EVALUATIONS, xatol=1e-6, fatol=1e-7)
        if fun < quintic_gap:
            candidates.append((fun, Fitted(tuple(float(v) for v in x), sigma)))

    def ramp_gap(p: np.ndarray) -> float:
        try:
            member = Fitted(sigma=sigma, ramp=_ramp_params(p))
        except ValueError:
            return math.inf
        return gap_of(member)[0]

    # the ramp members pay off where the gradient bound leaves room: none, or above the quintic's own peak
    # gradient at its steering X_min (the car's 95 °/m, the robot's 169 °/m); below it the polynomials win
    ramps = not math.isfinite(sigma) or sigma > _quintic_gradient(L, Y, phi)
    for start_ramp in _RAMP_STARTS[math.isfinite(sigma)] if ramps else ():
        p0 = _ramp_vector(*start_ramp)
        x, fun = _nelder_mead(ramp_gap, _ramp_simplex(p0), _RAMP_EVALUATIONS, xatol=1e-7, fatol=1e-8)
        if math.isfinite(fun):
            candidates.append((fun, Fitted(sigma=sigma, ramp=_ramp_params(x))))
    exact: dict[Fitted, float] = {}
    if math.isfinite(sigma):  # the steering-profile members: the steering ramped at σ all along its ramps
        for found in _profile_candidates(lambda member: gap_of(member)[0], L, Y, phi, sigma):
            # kept where the exact length is the search's (both sought next to the built length: a safeguard
            # against a bound the search's samples missed)
            searched = gap_of(found[1])[1]
            exact[found[1]] = steer_bounds_length(found[1], Y, L, phi, sigma)
            if abs(exact[found[1]] / searched - 1.0) <= _PROFILE_AGREE:
                candidates.append(found)
    # the exact length and the search's gap of each candidate; the shortest gap wins (ties: the first)
    best_gap, fitted = min(candidates, key=lambda item: item[0])
    X = exact[fitted] if fitted in exact else steer_bounds_length(fitted, Y, L, phi, sigma)
    X *= 1.0 + 1e-12
    return FitResult(fitted, X, best_gap, quintic_gap, evaluations)


#: The steering-profile members ramp at σ·(1 − this): room for the Hermite pieces' error in dφ/ds
#: (~1e-3 relative), so that the member meets σ at the length it was built for.
_PROFILE_MARGIN = 2e-3
#: How far (relative) the exact length of a steering-profile member may lie from the search's.
_PROFILE_AGREE = 1e-4
#: Hold angles tried on the steering-profile members' first pass (fractions of the largest that fits),
#: and golden-section steps around the best of them.
_PROFILE_FRACTIONS, _PROFILE_STEPS = np.linspace(0.5, 1.0, 9), 18


def _profile_candidates(gap, wheelbase: float, offset: float, max_steer: float,
                        sigma: float) -> list[tuple[float, Fitted]]:
    """The steering-profile member (:class:`ffplan.curves.fitted._SteeringShape`) with the smallest ``gap``.

    One parameter, the hold angle φ* ∈ (0, φ_top]: φ_top is φmax, or below it
    the largest φ* whose ramps at σ alone do not pass the middle of the offset
    (bisection). ``gap(member) -> float`` is tried at the fractions
    :data:`_PROFILE_FRACTIONS` of φ_top, then refined by golden sections
    between the best one's neighbours; a fixed sequence of evaluations
    (deterministic). Returns ``[(gap, member)]``, or ``[]`` where no φ* fits.
    """
    from ffplan.curves.fitted import steering_profile_path

    ramp_rate = sigma * (1.0 - _PROFILE_MARGIN)

    def fits(phi_h: float) -> bool:
        return steering_profile_path(phi_h, ramp_rate, wheelbase, offset) is not None

    top = float(max_steer)
    if not fits(top):
        lo, hi = 0.0, top
        for _ in range(48):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if mid > 0.0 and fits(mid) else (lo, mid)
        top = lo
        if top <= 0.0:
            return []

    def member(phi_h: float) -> Fitted:
        return Fitted(sigma=sigma, profile=(phi_h, ramp_rate, wheelbase, offset))

    def value(phi_h: float) -> float:
        try:
            return gap(member(phi_h))
        except ValueError:
            return math.inf

    angles = top * _PROFILE_FRACTIONS
    values = [value(a) for a in angles]
    i = int(np.argmin(values))
    best_angle, best = float(angles[i]), values[i]
    lo, hi = float(angles[max(i - 1, 0)]), float(angles[min(i + 1, angles.size - 1)])
    ratio = 0.5 * (math.sqrt(5.0) - 1.0)
    a, b = hi - ratio * (hi - lo), lo + ratio * (hi - lo)
    fa, fb = value(a), value(b)
    for _ in range(_PROFILE_STEPS):
        if fa <= fb:
            hi, b, fb = b, a, fa
            a = hi - ratio * (hi - lo)
            fa = value(a)
        else:
            lo, a, fa = a, b, fb
            b = lo + ratio * (hi - lo)
            fb = value(b)
    for angle, f in ((a, fa), (b, fb)):
        if f < best:
            best_angle, best = angle, f
    if not math.isfinite(best):
        return []
    return [(best, member(best_angle))]


class _Exhausted(Exception):
    """Raised by :func:`_nelder_mead`'s counter when the evaluations are used up."""


def _nelder_mead(func, initial_simplex: np.ndarray, maxfev: int, xatol: float, fatol: float) -> tuple[np.ndarray, float]:
    """Minimise ``func`` by the Nelder-Mead simplex from ``initial_simplex``: (x, f(x)).

    The same steps, in the same order, as ``scipy.optimize.minimize(method="Nelder-Mead")`` with
    these options (reflection 1, expansion 2, contraction ½, shrink ½, not adaptive; stop after
    ``maxfev`` evaluations or when the simplex is within ``xatol`` and its values within
    ``fatol``), so that the answers are the same to the bit; written out here because importing
    scipy.optimize costs more than a lane change's whole fit.

    Parameters
    ----------
    func : callable
        f(x) -> float, x of shape (n,).
    initial_simplex : ndarray, shape (n + 1, n)
    maxfev : int
    xatol, fatol : float
    """
    sim = np.array(initial_simplex, dtype=float)
    n = sim.shape[1]
    calls = 0

    def f(x: np.ndarray) -> float:
        nonlocal calls
        if calls >= maxfev:
            raise _Exhausted
        calls += 1
        return float(func(np.copy(x)))

    fsim = np.full((n + 1,), np.inf, dtype=float)
    try:
        for k in range(n + 1):
            fsim[k] = f(sim[k])
    except _Exhausted:
        pass
    ind = np.argsort(fsim)
    sim, fsim = np.take(sim, ind, 0), np.take(fsim, ind, 0)
    ind = np.argsort(fsim)
    fsim, sim = np.take(fsim, ind, 0), np.take(sim, ind, 0)
    while calls < maxfev:
        try:
            if np.max(np.ravel(np.abs(sim[1:] - sim[0]))) <= xatol and np.max(np.abs(fsim[0] - fsim[1:])) <= fatol:
                break
            xbar = np.add.reduce(sim[:-1], 0) / n
            xr = 2 * xbar - sim[-1]
            fxr = f(xr)
            if fxr < fsim[0]:
                xe = 3 * xbar - 2 * sim[-1]
                fxe = f(xe)
                if fxe < fxr:
                    sim[-1], fsim[-1] = xe, fxe
                else:
                    sim[-1], fsim[-1] = xr, fxr
            elif fxr < fsim[-2]:
                sim[-1], fsim[-1] = xr, fxr
            else:
                shrink = False
                if fxr < fsim[-1]:  # outside contraction
                    xc = 1.5 * xbar - 0.5 * sim[-1]
                    fxc = f(xc)
                    if fxc <= fxr:
                        sim[-1], fsim[-1] = xc, fxc
                    else:
                        shrink = True
                else:  # inside contraction
                    xcc = 0.5 * xbar + 0.5 * sim[-1]
                    fxcc = f(xcc)
                    if fxcc < fsim[-1]:
                        sim[-1], fsim[-1] = xcc, fxcc
                    else:
                        shrink = True
                if shrink:
                    for j in range(1, n + 1):
                        sim[j] = sim[0] + 0.5 * (sim[j] - sim[0])
                        fsim[j] = f(sim[j])
        except _Exhausted:
            pass
        ind = np.argsort(fsim)
        sim, fsim = np.take(sim, ind, 0), np.take(fsim, ind, 0)
    return sim[0], float(np.min(fsim))


def _quintic_gradient(wheelbase: float, offset: float, max_steer: float) -> float:
    """The quintic's peak |dφ/ds| at its steering X_min, rad/m."""
    from ffplan.curves import QUINTIC

    return peak_steer_gradient(QUINTIC, steer_bounds_length(QUINTIC, offset, wheelbase, max_steer, math.inf),
                               offset, wheelbase)[0]


#: Starting ramp members (a, b, d1, d2, d3): short ramps for a free gradient ([0]), wide ones for a bounded one ([1]).
_RAMP_STARTS = (((0.03, 0.03, 0.5, 0.0, 0.0),), ((0.22, 0.22, 0.0, 0.0, 0.0),))
#: The shortest ramp, as a fraction of X: the steering rises from straight over at least this much of the path.
_MIN_RAMP = 0.01
#: Nelder-Mead evaluations of each ramp start.
_RAMP_EVALUATIONS = 150


def _ramp_params(p: np.ndarray) -> tuple[float, ...]:
    """(a, b, d1, d2, d3) from the unconstrained vector (softmax widths: a, b > 0, a + b < ½)."""
    e0, e1 = math.exp(min(float(p[0]), 50.0)), math.exp(min(float(p[1]), 50.0))
    total, free = 1.0 + e0 + e1, 0.5 - 2.0 * _MIN_RAMP
    return (_MIN_RAMP + free * e0 / total, _MIN_RAMP + free * e1 / total, float(p[2]), float(p[3]), float(p[4]))


def _ramp_vector(a: float, b: float, d1: float, d2: float, d3: float) -> np.ndarray:
    """The inverse of :func:`_ramp_params`."""
    a, b = a - _MIN_RAMP, b - _MIN_RAMP
    rest = 0.5 - 2.0 * _MIN_RAMP - a - b
    return np.array([math.log(a / rest), math.log(b / rest), d1, d2, d3])


def _ramp_simplex(p0: np.ndarray) -> np.ndarray:
    steps = np.array([0.7, 0.7, 0.3, 0.3, 0.3])
    return np.vstack([p0, p0 + np.diag(steps)])


def _simplex() -> np.ndarray:
    """The starting simplex: the quintic and a step of each coefficient (sized for the terms' scale)."""
    steps = np.array([0.6, 0.3, 0.15, 0.08][:TERMS])
    return np.vstack([np.zeros(TERMS), np.diag(steps)])


#: The default bound on |dφ/ds|, °/m: the trajectory's default steering-rate limit (30 °/s) over its
#: default speed limit (1 m/s), so that the vehicle never has to slow down for the steering rate.
DEFAULT_MAX_STEER_GRADIENT_DEG_M = defaults.STEER_RATE_DEG_S / defaults.SPEED


def default_sigma(value: float | None = None) -> float:
    """σ in rad/m: ``value`` (rad/m; inf: no bound), or the default when None or NaN."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return math.radians(DEFAULT_MAX_STEER_GRADIENT_DEG_M)
    return float(value)


def fit_rows(pair_code: np.ndarray, length: np.ndarray, v: dict[str, np.ndarray],
             pair_row: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Replace the registered ``fitted`` curve in (row, curve) pairs by the member fitted to each row's case.

    ``v``: the planner's row arrays (L, TF, TB, W, phi, Wp, Y, c, kerb and, optionally, sigma in rad/m).
    Returns the pair codes (fitted members get codes of their own) and lengths (the fitted X where
    none was given).
    """
    from ffplan.curves import CURVE_CODES, CURVES

    code = CURVE_CODES.index(CURVES["fitted"])
    pairs = np.nonzero(pair_code == code)[0]
    if pairs.size == 0:
        return pair_code, length
    pair_code, length = pair_code.copy(), np.array(length, dtype=float)
    sigma = v.get("sigma")
    for p in pairs:
        i = int(pair_row[p])
        result = fit_park(wheelbase=v["L"][i], front_overhang=v["TF"][i], rear_overhang=v["TB"][i], width=v["W"][i],
                          max_steer=v["phi"][i], parked_width=v["Wp"][i], offset=v["Y"][i], clearance=v["c"][i],
                          kerb=v["kerb"][i], sigma=default_sigma(None if sigma is None else float(sigma[i])))
        pair_code[p] = CURVE_CODES.index(result.curve)
        if math.isnan(length[p]):
            length[p] = result.length
    return pair_code, length


def fitted_for(vehicle, *, offset: float | None = None, clearance: float = 0.05, kerb: float | None = None,
               parked=None, sigma: float | None = None) -> FitResult:
    """The ``fitted`` member for a vehicle's park (default: its offset, parked cars like it, c = 0.05, no kerb).

    What ``path``, ``xmin`` and ``curves`` use for ``fitted`` (park and moveoff fit to their own case).
    """
    parked = vehicle if parked is None else parked
    return fit_park(wheelbase=vehicle.wheelbase, front_overhang=vehicle.front_overhang,
                    rear_overhang=vehicle.rear_overhang, width=vehicle.width, max_steer=vehicle.max_steer,
                    parked_width=parked.width, offset=vehicle.offset if offset is None else offset,
                    clearance=clearance, kerb=math.nan if kerb is None else kerb, sigma=default_sigma(sigma))


def grid_length(curve, *, wheelbase: float, offset: float, max_steer: float, sigma: float = math.inf) -> float:
    """X, m, of ``curve`` under |φ| ≤ φmax and |dφ/ds| ≤ σ on the fit's search grid (within ~3e-5 of the exact X).

    The objective of :func:`fit_transfer`; inf where g' < 0 somewhere (not a monotone transfer).
    """
    grid = _search_grid(curve)
    g1 = curve.g1(grid)
    if np.any(g1 < 0.0):
        return math.inf
    Y = abs(float(offset))
    return _search_length(curve, g1, curve.g2(grid), curve.g3(grid), Y, float(wheelbase), float(max_steer),
                          float(sigma))


def fit_transfer(*, wheelbase: float, offset: float, max_steer: float, sigma: float = math.inf) -> Fitted:
    """The fitted member with the shortest transfer X under |φ| ≤ φmax and |dφ/ds| ≤ σ (a transfer in motion).

    In motion the space is the length of the transfer itself (a lane change,
    an overtake), so the objective is X: the largest slope ratio r = Y/X that
    meets both bounds (the same bounds as the park's search, on the same
    grids). Nelder-Mead from the quintic over the polynomial members, and,
    without a gradient bound, from short ramps over the ramp members; the
    quintic (no terms) is returned if nothing beats it.

    Parameters
    ----------
    wheelbase, offset : float
        L and Y, m.
    max_steer : float
        The steering limit of the manoeuvre, radians (the lateral-acceleration limit included).
    sigma : float
        Bound on |dφ/ds|, rad/m (a steering rate over the speed; inf: none).
    """
    return _fit_transfer(float(wheelbase), abs(float(offset)), float(max_steer), float(sigma))


@lru_cache(maxsize=256)
def _fit_transfer(L: float, Y: float, phi: float, sigma: float) -> Fitted:
    def ratio_of(curve: Fitted) -> float:
        grid = _search_grid(curve)
        g1 = curve.g1(grid)
        if np.any(g1 < 0.0):
            return 0.0
        return _bounded_ratio(g1, curve.g2(grid), curve.g3(grid), Y, L, phi, sigma)

    quintic = Fitted((), sigma)
    candidates = [(-ratio_of(quintic), quintic)]
    x, fun = _nelder_mead(lambda v: -ratio_of(Fitted(tuple(float(c) for c in v))), _simplex(), _EVALUATIONS,
                          xatol=1e-6, fatol=1e-9)
    candidates.append((fun, Fitted(tuple(float(c) for c in x), sigma)))
    if not math.isfinite(sigma):
        def ramp_objective(p: np.ndarray) -> float:
            try:
                return -ratio_of(Fitted(ramp=_ramp_params(p)))
            except ValueError:
                return 0.0

        p0 = _ramp_vector(*_RAMP_STARTS[0][0])
        x, fun = _nelder_mead(ramp_objective, _ramp_simplex(p0), _RAMP_EVALUATIONS, xatol=1e-7, fatol=1e-10)
        candidates.append((fun, Fitted(sigma=sigma, ramp=_ramp_params(x))))
    return min(candidates, key=lambda item: item[0])[1]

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

The coefficients minimise that gap (scipy.optimize, Nelder-Mead from the
quintic, c = 0, a fixed number of evaluations: deterministic). The answer is
never worse than the quintic under the same bounds: the quintic is the
starting point and is kept if nothing beats it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ffplan.curves.fitted import TERMS, Fitted

__all__ = ["FitResult", "fit_park", "steer_bounds_length", "peak_steer_gradient"]

#: u grid on which the bounds are checked during the search (the final length is exact).
_GRID = np.linspace(0.0, 1.0, 1201)
#: Bisection steps on log r.
_STEPS = 60
#: Nelder-Mead evaluations of the gap.
_EVALUATIONS = 140
#: Lower-accuracy geometry during the search (the answer is computed at full accuracy).
_SAMPLES, _ITERATIONS = 24, 18
#: A body that comes within the clearance of the kerb: this much gap per metre short.
_KERB_PENALTY = 100.0


@dataclass(frozen=True)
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
    """The largest r = Y/X with max |φ| ≤ φmax and max |dφ/ds| ≤ σ over the samples (arrays of u)."""
    t = offset * math.tan(max_steer) / wheelbase

    def ok(r: float) -> bool:
        r2 = r * r
        grow = 1.0 + r2 * g1 * g1
        scaled = r2 * np.abs(g2) / grow**1.5  # Y·|κ|
        if scaled.max() > t:
            return False
        if not math.isfinite(sigma):
            return True
        kappa = scaled / offset
        dk = (r**3 / offset**2) * np.abs(g3 * grow - 3.0 * r2 * g1 * g2 * g2) / grow**3
        return float((wheelbase * dk / (1.0 + (wheelbase * kappa) ** 2)).max()) <= sigma

    lo, hi = math.log(1e-6), math.log(50.0)
    if ok(math.exp(hi)):
        return math.exp(hi)
    for _ in range(_STEPS):
        mid = 0.5 * (lo + hi)
        if ok(math.exp(mid)):
            lo = mid
        else:
            hi = mid
    return math.exp(lo)


def peak_steer_gradient(curve, length: float, offset: float, wheelbase: float, samples: int = 4001) -> tuple[float, float]:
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
    values = rate(u)
    i = int(np.argmax(values))
    lo, hi = np.array([u[max(i - 1, 0)]]), np.array([u[min(i + 1, samples - 1)]])
    at, best = golden_minimise(lambda x: -rate(x), lo, hi, 50)
    return max(float(-best[0]), float(values[i])), float(at[0])


def steer_bounds_length(curve, offset: float, wheelbase: float, max_steer: float, sigma: float) -> float:
    """The shortest X meeting |φ| ≤ φmax (numeric X_min, eq. 19) and |dφ/ds| ≤ σ (bisection on the exact peak)."""
    from ffplan.steering import x_min_array

    x_steer = float(x_min_array(curve, wheelbase, offset, max_steer)[0])
    if not math.isfinite(sigma) or peak_steer_gradient(curve, x_steer, offset, wheelbase)[0] <= sigma:
        return x_steer
    lo, hi = x_steer, 2.0 * x_steer
    while peak_steer_gradient(curve, hi, offset, wheelbase)[0] > sigma:
        lo, hi = hi, 2.0 * hi
    for _ in range(48):
        mid = 0.5 * (lo + hi)
        if peak_steer_gradient(curve, mid, offset, wheelbase)[0] > sigma:
            lo = mid
        else:
            hi = mid
    return hi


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
    from scipy.optimize import minimize

    from ffplan.manoeuvres.geometry import TransferGeometry

    L, TF, TB, W, phi, Wp, Y, c, kerb, sigma = key
    kerb_line = Y + 0.5 * W + kerb
    evaluations = 0

    def gap_of(coefficients: np.ndarray) -> tuple[float, float, Fitted]:
        nonlocal evaluations
        evaluations += 1
        curve = Fitted(tuple(float(v) for v in coefficients))
        g1, g2, g3 = curve.g1(_GRID), curve.g2(_GRID), curve.g3(_GRID)
        if np.any(g1 < 0.0):  # not monotone: the transfer would wander back
            return math.inf, math.nan, curve
        X = Y / _bounded_ratio(g1, g2, g3, Y, L, phi, sigma)
        lim = TransferGeometry(curve, X, Y, L, TF, TB, W, Wp).limits(c, samples=_SAMPLES, iterations=_ITERATIONS)
        gap = float(lim.gap_min[0])
        if math.isfinite(kerb):
            short = c - (kerb_line - float(lim.body_y_max[0]))
            if short > 0.0:
                gap += _KERB_PENALTY * short
        return gap, X, curve

    start = np.zeros(TERMS)
    quintic_gap, _, _ = gap_of(start)
    result = minimize(lambda v: gap_of(v)[0], start, method="Nelder-Mead",
                      options={"maxfev": _EVALUATIONS, "initial_simplex": _simplex(), "xatol": 1e-6, "fatol": 1e-7})
    best = result.x if result.fun < quintic_gap else start
    gap, _, curve = gap_of(best)
    fitted = Fitted(curve.coefficients, sigma)
    X = steer_bounds_length(fitted, Y, L, phi, sigma) * (1.0 + 1e-12)
    return FitResult(fitted, X, gap, quintic_gap, evaluations)


def _simplex() -> np.ndarray:
    """The starting simplex: the quintic and a step of each coefficient (sized for the terms' scale)."""
    steps = np.array([0.6, 0.3, 0.15, 0.08][:TERMS])
    return np.vstack([np.zeros(TERMS), np.diag(steps)])

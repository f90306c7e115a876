"""One-dimensional minimisation: golden-section search, vectorised, and a grid-bracketed search along a path.

Every extreme ffplan reports along a path (a parking limit, a clearance, a
peak steering rate) is found the same way: a grid brackets the smallest
value, golden sections refine it between the neighbouring grid points.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

__all__ = ["golden_minimise", "minimize_along"]

FloatArray = NDArray[np.float64]
_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


def golden_minimise(func, lo: FloatArray, hi: FloatArray, iterations: int) -> tuple[FloatArray, FloatArray]:
    """Golden-section search, vectorised: minimise ``func`` over [lo, hi] elementwise.

    ``func`` takes an array of parameters shaped like ``lo`` and returns values
    of the same shape. Returns (argmin, min) after ``iterations`` steps (the
    bracket shrinks by 0.618 per step); the bracket's ends are candidates too.
    """
    a, b = lo.copy(), hi.copy()
    c = b - _GOLDEN * (b - a)
    d = a + _GOLDEN * (b - a)
    fc, fd = func(c), func(d)
    for _ in range(iterations):
        left = fc < fd  # the minimum lies in [a, d]
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        step = _GOLDEN * (b - a)
        new = np.where(left, b - step, a + step)
        fnew = func(new)
        # the surviving interior point (c on the left, d on the right) and the new one, in order
        c, d = np.where(left, new, d), np.where(left, c, new)
        fc, fd = np.where(left, fnew, fd), np.where(left, fc, fnew)
    best_u = np.where(fc < fd, c, d)
    best_f = np.minimum(fc, fd)
    for end in (lo, hi):
        f_end = func(end)
        better = f_end < best_f
        best_u = np.where(better, end, best_u)
        best_f = np.where(better, f_end, best_f)
    return best_u, best_f


def minimize_along(
    func: Callable[[FloatArray], FloatArray], lo: float, hi: float, samples: int = 401, iterations: int = 60
) -> tuple[float, float]:
    """Minimum of a piecewise-smooth ``func`` over [lo, hi]: (argmin, min).

    ``func`` maps an array of parameters to an array of values. A uniform grid
    of ``samples`` brackets the smallest value; :func:`golden_minimise` refines
    it within the neighbouring grid cells.
    """
    grid = np.linspace(lo, hi, samples)
    values = func(grid)
    i = int(np.argmin(values))
    t, v = golden_minimise(func, np.array([grid[max(i - 1, 0)]]), np.array([grid[min(i + 1, samples - 1)]]),
                           iterations)
    if float(values[i]) <= float(v[0]):
        return float(grid[i]), float(values[i])
    return float(t[0]), float(v[0])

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

__all__ = ["golden_minimise", "lookahead_depth", "minimize_along"]

FloatArray = NDArray[np.float64]
_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


#: Few elements: below this many, :func:`lookahead_depth` asks for a search tree of 4 steps, and up to
#: :data:`_LOOKAHEAD_MOST`, of 3; above, one step at a time (the arithmetic, not the numpy calls, dominates).
_LOOKAHEAD_FEW = 32
_LOOKAHEAD_MOST = 128


def lookahead_depth(size: int) -> int:
    """The lookahead for :func:`golden_minimise` on ``size`` elements: 0 (none) when there are many."""
    return 4 if size <= _LOOKAHEAD_FEW else 3 if size <= _LOOKAHEAD_MOST else 0


def golden_minimise(func, lo: FloatArray, hi: FloatArray, iterations: int,
                    lookahead: int = 0) -> tuple[FloatArray, FloatArray]:
    """Golden-section search, vectorised: minimise ``func`` over [lo, hi] elementwise.

    ``func`` takes an array of parameters shaped like ``lo`` and returns values
    of the same shape. Returns (argmin, min) after ``iterations`` steps (the
    bracket shrinks by 0.618 per step); the bracket's ends are candidates too.

    ``lookahead`` k > 0: ``func`` also accepts parameters with one more,
    trailing axis (shape ``lo.shape + (m,)``, values the same shape). The points
    of the next k steps depend only on which way each step goes, so all
    2^(k+1) − 2 of them are evaluated in one call and the steps then replayed
    on those values: the same points, values and answer, bit for bit, in k
    times fewer calls. For few elements, where a call costs its numpy overhead
    rather than its arithmetic (see :func:`lookahead_depth`).
    """
    if lookahead > 0:
        return _golden_lookahead(func, lo, hi, iterations, lookahead)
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


def _interleave(left: FloatArray, right: FloatArray) -> FloatArray:
    """Children of a search tree's level along the last axis: node i's left child at 2i, right at 2i + 1."""
    out = np.empty(left.shape[:-1] + (2 * left.shape[-1],))
    out[..., 0::2] = left
    out[..., 1::2] = right
    return out


def _golden_lookahead(func, lo: FloatArray, hi: FloatArray, iterations: int,
                      depth: int) -> tuple[FloatArray, FloatArray]:
    """:func:`golden_minimise` evaluating ``depth`` steps' candidate points per call (the same bits)."""
    a, b = lo.copy(), hi.copy()
    c = b - _GOLDEN * (b - a)
    d = a + _GOLDEN * (b - a)
    both = func(np.stack([c, d], axis=-1))
    fc, fd = both[..., 0], both[..., 1]
    done = 0
    while done < iterations:
        k = min(depth, iterations - done)
        # every bracket the next k steps can reach: the new point of each step, the arithmetic of the loop
        # in golden_minimise (left: b ← d, new = b − G(b − a); right: a ← c, new = a + G(b − a))
        ta, tb, tc, td = a[..., None], b[..., None], c[..., None], d[..., None]
        levels = []
        for _ in range(k):
            new_left = td - _GOLDEN * (td - ta)
            new_right = tc + _GOLDEN * (tb - tc)
            ta, tb, tc, td = (_interleave(ta, tc), _interleave(td, tb), _interleave(new_left, td),
                              _interleave(tc, new_right))
            levels.append(_interleave(new_left, new_right))
        values = func(np.concatenate(levels, axis=-1))
        # the k steps again, taking each new point's value from the tree
        node = np.zeros(a.shape, dtype=np.intp)
        offset = 0
        for level in levels:
            left = fc < fd
            b = np.where(left, d, b)
            a = np.where(left, a, c)
            step = _GOLDEN * (b - a)
            new = np.where(left, b - step, a + step)
            node = 2 * node + ~left
            fnew = np.take_along_axis(values, (node + offset)[..., None], axis=-1)[..., 0]
            offset += level.shape[-1]
            c, d = np.where(left, new, d), np.where(left, c, new)
            fc, fd = np.where(left, fnew, fd), np.where(left, fc, fnew)
        done += k
    best_u = np.where(fc < fd, c, d)
    best_f = np.minimum(fc, fd)
    ends = func(np.stack([lo, hi], axis=-1))
    for i, end in enumerate((lo, hi)):
        f_end = ends[..., i]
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
    # one element: the lookahead's points (1, m) are passed to func as one row of m parameters
    t, v = golden_minimise(lambda u: func(u.reshape(-1)).reshape(u.shape), np.array([grid[max(i - 1, 0)]]),
                           np.array([grid[min(i + 1, samples - 1)]]), iterations, lookahead_depth(1))
    if float(values[i]) <= float(v[0]):
        return float(grid[i]), float(values[i])
    return float(t[0]), float(v[0])

"""The paper's three fitting curves of the parallel transfer manoeuvre (paper §3, §4.1).

Each is y = Y·g(u), u = x/X, with a fixed g (the slope ratio argument of
:class:`~ffplan.curves.base.Curve` is ignored):

=========  ===========================  ======  ==================================
curve      g(u)                         eq.     boundary conditions met exactly
=========  ===========================  ======  ==================================
quintic    10u³ − 15u⁴ + 6u⁵            14      y, y', y'' at both ends (eq. 6, 13)
cubic      3u² − 2u³                    16      y, y' at both ends (eq. 8, 15)
cosine     (1 − cos πu)/2               17      y, y' at both ends (eq. 8, 15)
=========  ===========================  ======  ==================================

The paper calls the cosine curve "triangular"; both names are accepted. Each
knows where its curvature peaks and the ratio at which the peak steering
equals a limit exactly: in closed form for the cubic and cosine (eq. 22, 23),
by bisection on eq. 19/20 for the quintic; these override the numeric route
of the base class.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ffplan.curves.base import Curve, FloatArray

__all__ = ["Quintic", "Cubic", "Cosine", "QUINTIC", "CUBIC", "COSINE", "quintic_k2_of_k1"]

#: Bisection steps for the quintic: the bracket (0, 0.2113) shrinks below one ulp.
_BISECTION_STEPS = 64
#: Where the quintic's g''' vanishes: u0 = (3 − √3)/6 ≈ 0.2113 (also the peak of g'').
_QUINTIC_U0 = (3.0 - math.sqrt(3.0)) / 6.0


class Quintic(Curve):
    """y = Y·[10(x/X)³ − 15(x/X)⁴ + 6(x/X)⁵] (eq. 14): y, y', y'' zero at both ends.

    Its |curvature| peaks inside the path, at the stationary point of the radius
    (eq. 19), which for this curve reads (eq. 20)

        k2² = (3·g'·g''² − g'''·g'²) / g'''   at u = k1,   0 < k1 < u0 = (3 − √3)/6,

    k2 growing monotonically from 0 to ∞ as k1 runs over (0, u0).
    """

    name = "quintic"
    equation = "14"
    x_min_equation = "19-20 (exact threshold; eq. 21 is garbled)"
    continuous_steering = True
    paper = True
    in_auto = True
    colour = "tab:blue"
    summary = "the paper's quintic: continuous steering, straight wheels at both ends (eq. 6)"

    def g(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        u = np.asarray(u, dtype=float)
        return u**3 * (10.0 + u * (-15.0 + 6.0 * u))

    def g1(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        u = np.asarray(u, dtype=float)
        return 30.0 * (u * (1.0 - u)) ** 2

    def g2(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        u = np.asarray(u, dtype=float)
        return 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u)

    def g3(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        u = np.asarray(u, dtype=float)
        return 60.0 + u * (-360.0 + 360.0 * u)

    def peak_u(self, ratio: ArrayLike) -> FloatArray:
        """Root in (0, u0) of g'''·(1 + r²g'²) − 3r²·g'·g''² = 0 (eq. 19 in u), by bisection.

        The left side is 60 > 0 at u = 0 and −3r²g'g''² < 0 at u0, and has one
        root between (eq. 20 is monotonic), which bisection finds to one ulp.
        """
        r2 = np.asarray(ratio, dtype=float) ** 2
        lo = np.zeros_like(r2)
        hi = np.full_like(r2, _QUINTIC_U0)
        for _ in range(_BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            d1 = self.g1(mid)
            d2 = self.g2(mid)
            positive = self.g3(mid) * (1.0 + r2 * d1 * d1) - 3.0 * r2 * d1 * d2 * d2 > 0.0
            lo = np.where(positive, mid, lo)
            hi = np.where(positive, hi, mid)
        return 0.5 * (lo + hi)

    def k2_at_limit(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Solve eq. 19 and eq. 3 together, as the paper's procedure (§4.2) does.

        Along the stationary points of eq. 20, r² = 1/k2² is a closed form of k1,
        and Y·κmax = r²g''/(1 + r²g'²)^{3/2} falls monotonically from ∞ to 0 as k1
        runs over (0, u0); the k1 where it equals t = Y·tan φmax/L is found by
        bisection, then k2 = 1/r. The bisection's bits are reached without its 64
        evaluations where that is certain (:meth:`_k1_by_newton`, then
        :meth:`_k1_by_replay`); only the rest run it.
        """
        t = np.asarray(t, dtype=float)
        shape = t.shape
        t = t.reshape(-1)
        if t.size <= _BLOCK:
            k1 = self._k1(t)
        else:  # a block's (n, 9) windows stay in the cache: ~20 % less time per row than one pass, the same bits
            k1 = np.concatenate([self._k1(t[start:start + _BLOCK]) for start in range(0, t.size, _BLOCK)])
        k1 = k1.reshape(shape)[()]  # a scalar for a scalar t, as the bisection gave
        return quintic_k2_of_k1(k1), k1

    def _k1(self, t: FloatArray) -> FloatArray:
        """k1 of :meth:`k2_at_limit` for a 1-D t: Newton where it vouches for the bits, else the replay, else the bisection."""
        k1 = self._k1_by_newton(t)
        bad = np.flatnonzero(np.isnan(k1))
        if bad.size:
            k1[bad] = self._k1_by_replay(t[bad])
            bad = bad[np.isnan(k1[bad])]
        if bad.size:
            k1[bad] = self._k1_by_bisection(t[bad])
        return k1

    def _k1_by_bisection(self, t: FloatArray) -> FloatArray:
        """The bisection of :meth:`k2_at_limit`, 64 steps from (0, u0): the reference answer, shape of t."""
        lo = np.zeros_like(t)
        hi = np.full_like(t, _QUINTIC_U0)
        for _ in range(_BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            above = self._scaled_peak_on_ridge(mid) > t
            lo = np.where(above, mid, lo)
            hi = np.where(above, hi, mid)
        return 0.5 * (lo + hi)

    def _k1_newton_guess(self, t: FloatArray) -> tuple[FloatArray, np.ndarray]:
        """Newton's root of eq. 20 from the interpolated ridge table (two steps), and where it can be used.

        Returns k1 (0.1 where unusable) and a mask: inside the table and 2^-10 < k1 < u0.
        The caller sets ``np.errstate``.
        """
        table_k, table_h, slope = _quintic_ridge_table(self)
        i = np.searchsorted(-table_h, -t) - 1
        ok = (i >= 0) & (i < table_k.size - 1)
        i = np.clip(i, 0, table_k.size - 2)
        k = table_k[i] + (t - table_h[i]) * slope[i]
        k = _quintic_ridge_newton(_quintic_ridge_newton(k, t), t)
        ok &= (k > 2.0**-10) & (k < _QUINTIC_U0)
        return np.where(ok, k, 0.1), ok

    def _k1_by_newton(self, t: FloatArray) -> FloatArray:
        """The bisection's k1 without its 64 steps, shape (n,) like t; NaN where it cannot vouch for the bits.

        An interpolated first guess (a table of Y·κmax along the ridge of eq. 20)
        and two Newton steps on the same equation land within a few ulps of the
        root; the bisection's predicate, Y·κmax(k1) > t, is then evaluated on the
        9 floats around it. Where it switches exactly once inside that window
        (the predicate is monotone there) the bisection, whose decisions away
        from the root are certain, ends on the same adjacent pair of floats, and
        its last midpoint is returned: the same bits. Elsewhere (outside the
        table, k1 < 2^-10 where 64 halvings do not reach one ulp, or a predicate
        that wobbles at the ulp level) NaN: those rows take :meth:`_k1_by_replay` (the wobbling ones) or,
        where it cannot vouch either, the bisection.
        """
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            k, ok = self._k1_newton_guess(t)
            ints = k.view(np.int64)[:, None] + _WINDOW
            above = self._scaled_peak_on_ridge(ints.view(np.float64)) > t[:, None]
        ok &= above[:, 0] & ~above[:, -1] & np.all(above[:, :-1] >= above[:, 1:], axis=1)
        j = np.clip(np.count_nonzero(above, axis=1) - 1, 0, _WINDOW.size - 2)[:, None]
        lo = np.take_along_axis(ints, j, axis=1)[:, 0].view(np.float64)
        hi = np.take_along_axis(ints, j + 1, axis=1)[:, 0].view(np.float64)
        return np.where(ok, 0.5 * (lo + hi), np.nan)

    def _k1_by_replay(self, t: FloatArray) -> FloatArray:
        """The bisection's k1 where its predicate wobbles at the ulp level, shape (n,) like t; NaN where unsure.

        Near the root, Y·κmax(k1) > t (the predicate of :meth:`_k1_by_bisection`)
        can change its answer more than once between adjacent floats, so the
        bisection's result depends on which midpoints it happens to test and
        :meth:`_k1_by_newton` cannot name it. Here the predicate is evaluated
        once on the 17 floats around Newton's root; where the 3 lowest say
        "above" and the 3 highest "below" (the wobble lies well inside), the
        bisection's 64 steps are replayed on the same midpoints, 0.5·(lo + hi),
        taking each decision from that window, or, for a midpoint outside it,
        the side it lies on (certain there, as in :meth:`_k1_by_newton`). The
        replay does the bisection's arithmetic, so its answer has the same bits,
        and costs comparisons instead of 64 evaluations of eq. 20 and eq. 3.
        """
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            k, ok = self._k1_newton_guess(t)
            first = k.view(np.int64) + _REPLAY_WINDOW[0]
            ints = first[:, None] + (_REPLAY_WINDOW - _REPLAY_WINDOW[0])
            above = self._scaled_peak_on_ridge(ints.view(np.float64)) > t[:, None]
        ok &= np.all(above[:, :3], axis=1) & ~np.any(above[:, -3:], axis=1)
        # bit j + 1 of mask: the predicate at the j-th float of the window; bit 0 (any float below the window)
        # is 1, "above"; the bits past the window are 0, "below"
        mask = 1 + above.astype(np.int64) @ (np.int64(2) << np.arange(_REPLAY_WINDOW.size, dtype=np.int64))
        below_first = first - 1
        lo = np.zeros_like(t)
        hi = np.full_like(t, _QUINTIC_U0)
        mid = np.empty_like(t)
        j = np.empty_like(first)
        for _ in range(_BISECTION_STEPS):
            np.add(lo, hi, out=mid)
            mid *= 0.5
            np.subtract(mid.view(np.int64), below_first, out=j)
            np.maximum(j, 0, out=j)  # two ufuncs: np.clip on integers costs a Python-level call per step
            np.minimum(j, 63, out=j)
            np.right_shift(mask, j, out=j)
            go_up = (j & 1).astype(bool)
            np.copyto(lo, mid, where=go_up)
            np.copyto(hi, mid, where=~go_up)
        return np.where(ok, 0.5 * (lo + hi), np.nan)

    def _scaled_peak_on_ridge(self, k1: FloatArray) -> FloatArray:
        with np.errstate(divide="ignore", invalid="ignore"):
            r2 = 1.0 / quintic_k2_of_k1(k1) ** 2
            d1 = self.g1(k1)
            return r2 * self.g2(k1) / (1.0 + r2 * d1 * d1) ** 1.5


#: Rows of t solved together by :meth:`Quintic.k2_at_limit` (8192 and 16384 were fastest on a 2-core VM).
_BLOCK = 8192
#: Offsets, in ulps, of the floats around Newton's root on which the bisection's predicate is checked.
_WINDOW = np.arange(-4, 5, dtype=np.int64)
#: The wider window of :meth:`Quintic._k1_by_replay`, in ulps around Newton's root.
_REPLAY_WINDOW = np.arange(-8, 9, dtype=np.int64)
_RIDGE_TABLE: list[tuple[FloatArray, FloatArray, FloatArray]] = []


def _quintic_ridge_table(quintic: "Quintic") -> tuple[FloatArray, FloatArray, FloatArray]:
    """k1 on a geometric grid over (u0/1024, u0), then approaching u0 geometrically to within 1e-9 of the last
    step (long, gentle transfers: a lane change at speed), shape (1204,); Y·κmax there (decreasing);
    dk1/d(Y·κmax), shape (1203,)."""
    if not _RIDGE_TABLE:
        k = np.geomspace(_QUINTIC_U0 / 1024.0, _QUINTIC_U0, 1025)[:-1]
        k = np.concatenate([k, _QUINTIC_U0 - (_QUINTIC_U0 - k[-1]) * np.geomspace(1.0, 1e-9, 181)[1:]])
        h = quintic._scaled_peak_on_ridge(k)
        _RIDGE_TABLE.append((k, h, np.diff(k) / np.diff(h)))
    return _RIDGE_TABLE[0]


def _quintic_ridge_newton(k: FloatArray, t: FloatArray) -> FloatArray:
    """One Newton step on h(k1) = Y·κmax = t along the ridge of eq. 20 (its derivative in closed form).

    h = r²g''/(1 + r²g'²)^(3/2) with r² = 1/k2(k1)² (eq. 20); d ln h/dk1 = d ln r² + g'''/g''
    - (3/2)·r²g'(g'·d ln r² + 2g'')/(1 + r²g'²), where d ln r² = -2·d ln k2.
    """
    d1 = 30.0 * (k * (1.0 - k)) ** 2
    d2 = 60.0 * k * (1.0 - k) * (1.0 - 2.0 * k)
    d3 = 60.0 + k * (-360.0 + 360.0 * k)
    a = 18.0 * k * k - 18.0 * k + 5.0
    b = 6.0 * k * k - 6.0 * k + 1.0
    k2 = 30.0 * (1.0 - k) ** 2 * k**2 * np.sqrt(a) / np.sqrt(b)
    r2 = 1.0 / k2**2
    q = 1.0 + r2 * d1 * d1
    h = r2 * d2 / q**1.5
    dlr2 = -2.0 * (2.0 / k - 2.0 / (1.0 - k) + (18.0 * k - 9.0) / a - (6.0 * k - 3.0) / b)
    dlh = dlr2 + d3 / d2 - 1.5 * (r2 * d1 * (dlr2 * d1 + 2.0 * d2)) / q
    return k - (h - t) / (h * dlh)


def quintic_k2_of_k1(k1: ArrayLike) -> FloatArray:
    """Eq. 20: k2 = X/Y for which the quintic's radius is stationary at x/X = k1.

    k2 = 30(1 − k1)²k1²·√(18k1² − 18k1 + 5) / √(6k1² − 6k1 + 1), defined for
    k1 in [0, 0.2113) and (0.7887, 1].
    """
    k1 = np.asarray(k1, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return (
            30.0
            * (1.0 - k1) ** 2
            * k1**2
            * np.sqrt(18.0 * k1 * k1 - 18.0 * k1 + 5.0)
            / np.sqrt(6.0 * k1 * k1 - 6.0 * k1 + 1.0)
        )


class Cubic(Curve):
    """y = Y·[3(x/X)² − 2(x/X)³] (eq. 16): y, y' at both ends; y'' = ±6Y/X² there.

    |curvature| is largest at both ends, where y' = 0 and |y''| is largest, so
    tan φmax = 6LY/X² and X_min = √(6LY / tan φmax) (eq. 22).
    """

    name = "cubic"
    equation = "16"
    x_min_equation = "22"
    continuous_steering = False
    paper = True
    in_auto = True
    colour = "tab:orange"
    summary = "the paper's cubic: steering set at standstill at both ends (eq. 8)"

    def g(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        u = np.asarray(u, dtype=float)
        return u * u * (3.0 - 2.0 * u)

    def g1(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        u = np.asarray(u, dtype=float)
        return 6.0 * u * (1.0 - u)

    def g2(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        u = np.asarray(u, dtype=float)
        return 6.0 - 12.0 * u

    def g3(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        u = np.asarray(u, dtype=float)
        return np.full_like(u, -12.0)

    def peak_u(self, ratio: ArrayLike) -> FloatArray:
        return np.zeros_like(np.asarray(ratio, dtype=float))

    def k2_at_limit(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        t = np.asarray(t, dtype=float)
        return np.sqrt(6.0 / t), np.zeros_like(t)


class Cosine(Curve):
    """y = (Y/2)·[1 − cos(πx/X)] (eq. 17), the paper's "triangular function".

    y, y' at both ends; y'' = ±π²Y/(2X²) there, where |curvature| is largest,
    so X_min = π·√(LY / (2 tan φmax)) (eq. 23).
    """

    name = "cosine"
    aliases = ("triangular",)
    equation = "17"
    x_min_equation = "23"
    continuous_steering = False
    paper = True
    in_auto = True
    colour = "tab:green"
    summary = "the paper's cosine (\"triangular\"): steering set at standstill at both ends (eq. 8)"

    def g(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        return 0.5 * (1.0 - np.cos(np.pi * np.asarray(u, dtype=float)))

    def g1(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        return 0.5 * np.pi * np.sin(np.pi * np.asarray(u, dtype=float))

    def g2(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        return 0.5 * np.pi**2 * np.cos(np.pi * np.asarray(u, dtype=float))

    def g3(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        return -0.5 * np.pi**3 * np.sin(np.pi * np.asarray(u, dtype=float))

    def peak_u(self, ratio: ArrayLike) -> FloatArray:
        return np.zeros_like(np.asarray(ratio, dtype=float))

    def k2_at_limit(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        t = np.asarray(t, dtype=float)
        return np.pi * np.sqrt(0.5 / t), np.zeros_like(t)


QUINTIC = Quintic()
CUBIC = Cubic()
COSINE = Cosine()

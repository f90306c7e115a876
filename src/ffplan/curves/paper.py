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
        bisection, then k2 = 1/r.
        """
        t = np.asarray(t, dtype=float)
        lo = np.zeros_like(t)
        hi = np.full_like(t, _QUINTIC_U0)
        for _ in range(_BISECTION_STEPS):
            mid = 0.5 * (lo + hi)
            above = self._scaled_peak_on_ridge(mid) > t
            lo = np.where(above, mid, lo)
            hi = np.where(above, hi, mid)
        k1 = 0.5 * (lo + hi)
        return quintic_k2_of_k1(k1), k1

    def _scaled_peak_on_ridge(self, k1: FloatArray) -> FloatArray:
        with np.errstate(divide="ignore", invalid="ignore"):
            r2 = 1.0 / quintic_k2_of_k1(k1) ** 2
            d1 = self.g1(k1)
            return r2 * self.g2(k1) / (1.0 + r2 * d1 * d1) ** 1.5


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

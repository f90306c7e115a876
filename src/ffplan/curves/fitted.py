"""``fitted``: a smooth curve whose shape and length are optimised for the park gap.

The family (a documented choice): with s = 1 − 2u (u = x/X), y = Y·g(u),

    g(u) = ½ − ½·p(s),   p(s) = (15s − 10s³ + 3s⁵)/8  +  (1 − s²)³ · s · Σ_k c_k·T_2k(s),   k = 0 … K−1,

the quintic (eq. 14; all c_k = 0) plus odd polynomial terms that vanish to the
third order at both ends (T_2k: Chebyshev polynomials, for conditioning). Every
member therefore meets y, y', y'' at both ends exactly (eq. 6, 13): the
steering is continuous and straight at both ends, so it can be driven without
standstill steering, like the quintic. It is point-symmetric about the middle.

Derivatives (d/du): g' = p'(s), g'' = −2p''(s), g''' = 4p'''(s).

:func:`ffplan.manoeuvres.fitting.fit_park` chooses the coefficients c and the
length X for one park (vehicle, parked cars, clearance, kerb) that minimise
the gap, subject to |φ| ≤ φmax and |dφ/ds| ≤ σ along the whole path. The
registered ``fitted`` curve (all c = 0, the quintic) stands for "fit it to
the case": ``park``, ``moveoff`` and batch rows of them replace it with the
member fitted to each case; ``path``, ``xmin`` and ``curves`` fit it to the
vehicle's park (clearance 0.05 m unless given, default σ).

In motion (``lanechange``, ``shift``) the fit is not done yet: ``fitted``
there is the registered member with no terms, i.e. exactly the quintic, so
it is never worse than the quintic but no better either. ``overtake`` (the
quintic only) and ``connect`` (its own quintic/cubic meaning) do not take it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from ffplan.curves.base import Curve, FloatArray

__all__ = ["Fitted", "FITTED", "TERMS", "fitted_member"]

#: Number of free coefficients c_k.
TERMS = 4


def _cheb(k: int) -> np.ndarray:
    """Ascending power coefficients of T_2k(s), by T_{n+1} = 2s·T_n − T_{n−1}."""
    a, b = np.array([1.0]), np.array([0.0, 1.0])
    if k == 0:
        return a
    for _ in range(2 * k - 1):
        nxt = np.zeros(b.size + 1)
        nxt[1:] += 2.0 * b
        nxt[: a.size] -= a
        a, b = b, nxt
    return b


def _derivative(coeffs: np.ndarray) -> np.ndarray:
    if coeffs.size <= 1:
        return np.zeros(1)
    return coeffs[1:] * np.arange(1, coeffs.size)


def _horner(coeffs: np.ndarray, s: np.ndarray) -> np.ndarray:
    out = np.zeros_like(s)
    for a in coeffs[::-1]:
        out = out * s + a
    return out


class Fitted(Curve):
    """A member of the fitted family, by its coefficients c_k (see the module docstring)."""

    name = "fitted"
    x_min_equation = "19 (numeric); shape and length optimised for the gap"
    continuous_steering = True
    in_all = False  # `--curve all` and `auto` keep the paper's curves (their recorded answers)
    in_auto = False
    colour = "tab:purple"
    summary = ("quintic plus odd terms vanishing to y'' at both ends, optimised for the gap under "
               "|φ| ≤ φmax and |dφ/ds| ≤ σ; continuous steering")

    def __init__(self, coefficients: Sequence[float] = (), sigma: float = math.inf) -> None:
        self.coefficients = tuple(float(c) for c in coefficients)
        #: The steering-gradient bound it was fitted for, rad/m (inf: none).
        self.sigma = float(sigma)
        q = np.zeros(1)
        for k, ck in enumerate(self.coefficients):
            term = ck * _cheb(k)
            q = np.pad(q, (0, max(term.size - q.size, 0)))
            q[: term.size] += term
        self._q = [q]
        for _ in range(3):
            self._q.append(_derivative(self._q[-1]))

    def _p(self, u: ArrayLike, order: int) -> np.ndarray:
        """d^order p / ds^order at s = 1 − 2u, in factored form so that the ends are exact zeros.

        p = Q5 + B·q with Q5 = (15s − 10s³ + 3s⁵)/8 and B = s(1 − s²)³; the
        factors (1 − s²) make B, B', B'' and Q5', Q5'' vanish exactly at s = ±1.
        """
        s = 1.0 - 2.0 * np.asarray(u, dtype=float)
        w = 1.0 - s * s
        q = [_horner(c, s) for c in self._q[: order + 1]]
        if order == 0:
            return (15.0 * s - 10.0 * s**3 + 3.0 * s**5) / 8.0 + s * w**3 * q[0]
        B = (s * w**3, w * w * (1.0 - 7.0 * s * s), w * s * (42.0 * s * s - 18.0),
             -210.0 * s**4 + 180.0 * s * s - 18.0)
        if order == 1:
            return 15.0 * w * w / 8.0 + B[1] * q[0] + B[0] * q[1]
        if order == 2:
            return -7.5 * s * w + B[2] * q[0] + 2.0 * B[1] * q[1] + B[0] * q[2]
        return -7.5 * (1.0 - 3.0 * s * s) + B[3] * q[0] + 3.0 * B[2] * q[1] + 3.0 * B[1] * q[2] + B[0] * q[3]

    def g(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        return 0.5 - 0.5 * self._p(u, 0)

    def g1(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        return self._p(u, 1)

    def g2(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        return -2.0 * self._p(u, 2)

    def g3(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        return 4.0 * self._p(u, 3)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Fitted) and other.coefficients == self.coefficients and other.sigma == self.sigma

    def __hash__(self) -> int:
        return hash((self.name, self.coefficients, self.sigma))

    def __repr__(self) -> str:
        if not any(self.coefficients):
            return "<curve fitted (not fitted yet: the quintic)>"
        return f"<curve fitted c={list(self.coefficients)}>"


def fitted_member(coefficients: Sequence[float], sigma: float = math.inf) -> Fitted:
    """The member of the family with these coefficients."""
    return Fitted(coefficients, sigma)


FITTED = Fitted()

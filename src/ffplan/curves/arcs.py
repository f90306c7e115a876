"""Two circular arcs of one radius turning opposite ways: the limit of function fitting.

A parallel transfer from (0, 0) to (X, Y) made of two arcs of radius R that
meet, with a common tangent, at the middle (X/2, Y/2). Each arc turns the
heading by α, and

    2R(1 − cos α) = Y,   2R·sin α = X   ⇒   tan(α/2) = Y/X = r,   R = (X² + Y²) / (4Y).

The first arc is centred at (0, R), the second at (X, Y − R):

    y = R − √(R² − x²)                  0 ≤ x ≤ X/2
    y = Y − R + √(R² − (X − x)²)        X/2 ≤ x ≤ X

so in the normalised form y = Y·g(u; r) (u = x/X, ρ = R/X = (1 + r²)/(4r))

    g(u; r) = (ρ − √(ρ² − u²)) / r        on [0, ½], and g(u) = 1 − g(1 − u) on [½, 1].

It is a function y = f(x) only while α < 90°, i.e. r < 1 (Y < X), and the
family changes shape with X/Y, unlike the paper's Y·g(x/X). The curvature is
±1/R everywhere (eq. 4), so the steering is constant on each arc: it is set
at standstill at the start, reversed at standstill at the inflection and
straightened at the end (eq. 8 at the ends and at u = ½).

The steering limit makes R = R_min = L / tan φmax, hence in closed form

    X_min = √(4·R_min·Y − Y²) = 2√(R_min·Y − Y²/4),   for Y < 2R_min

(t = Y·tan φmax/L = Y/R_min: k2 = X_min/Y = √((4 − t)/t)). With R_min, this is
the S-curve of the one-move limit of reverse parking (the shortest gap any
single reverse move with the steering limit can use), whenever the offset
lets the second arc turn past the rotation at which the front kerb-side
corner passes car 1.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ffplan.curves.base import Curve, FloatArray

__all__ = ["Arcs", "ARCS", "arcs_length", "arcs_turn"]


def arcs_length(radius: ArrayLike, offset: ArrayLike) -> FloatArray:
    """X of the two-arc transfer of radius R and offset Y: √(4RY − Y²), m (NaN where Y ≥ 2R)."""
    R = np.asarray(radius, dtype=float)
    Y = np.abs(np.asarray(offset, dtype=float))
    with np.errstate(invalid="ignore"):
        return np.where(Y < 2.0 * R, np.sqrt(np.maximum(4.0 * R * Y - Y * Y, 0.0)), np.nan)


def arcs_turn(radius: ArrayLike, offset: ArrayLike) -> FloatArray:
    """α, the heading change of each arc: cos α = 1 − Y/(2R), radians."""
    R = np.asarray(radius, dtype=float)
    Y = np.abs(np.asarray(offset, dtype=float))
    with np.errstate(invalid="ignore"):
        return np.arccos(np.clip(1.0 - Y / (2.0 * R), -1.0, 1.0))


class Arcs(Curve):
    """Two arcs of radius R = (X² + Y²)/(4Y) turning opposite ways, meeting at (X/2, Y/2); see the module docstring."""

    name = "arcs"
    equation = ""
    x_min_equation = "X = sqrt(4 R_min Y - Y^2) (two arcs of R_min)"
    continuous_steering = False
    standstill_points = (0.5,)
    max_ratio = 1.0
    in_all = False  # `--curve all` and `auto` keep the paper's curves (their recorded answers)
    in_auto = False
    colour = "tab:red"
    summary = "two arcs of R_min: the one-move limit; steering set at standstill at the start, middle and end"

    @staticmethod
    def _parts(u: ArrayLike, ratio: ArrayLike | None):
        if ratio is None:
            raise TypeError("the arcs curve changes shape with Y/X: pass the slope ratio")
        u = np.asarray(u, dtype=float)
        r = np.asarray(ratio, dtype=float)
        first = u <= 0.5
        w = np.where(first, u, 1.0 - u)  # distance along x from the arc's own straight end
        rho = (1.0 + r * r) / (4.0 * r)
        # outside the family (r ≥ 1: an arc would turn 90° or more, not a function y = f(x)): NaN, quietly
        s = np.where(r < 1.0, np.sqrt(np.maximum(rho * rho - w * w, 0.0)), np.nan)
        return first, w, r, rho, s

    def g(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        first, _, r, rho, s = self._parts(u, ratio)
        half = (rho - s) / r
        return np.where(first, half, 1.0 - half)

    def g1(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        _, w, r, _, s = self._parts(u, ratio)
        return w / (r * s)

    def g2(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        first, _, r, rho, s = self._parts(u, ratio)
        value = rho * rho / (r * s**3)
        return np.where(first, value, -value)

    def g3(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        _, w, r, rho, s = self._parts(u, ratio)
        return 3.0 * rho * rho * w / (r * s**5)

    def peak_u(self, ratio: ArrayLike) -> FloatArray:
        """|κ| = 1/R everywhere: the first point, u = 0."""
        return np.zeros_like(np.asarray(ratio, dtype=float))

    def k2_at_limit(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Y·κ = Y/R = 4r²/(1 + r²) = t ⇒ k2 = 1/r = √((4 − t)/t); NaN for t ≥ 2 (Y ≥ 2R_min)."""
        t = np.asarray(t, dtype=float)
        with np.errstate(invalid="ignore", divide="ignore"):
            k2 = np.where((t > 0.0) & (t < 2.0), np.sqrt(np.maximum(4.0 - t, 0.0) / t), np.nan)
        return k2, np.zeros_like(t)


ARCS = Arcs()

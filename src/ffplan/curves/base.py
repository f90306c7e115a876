"""The curve interface: a family y = f(x; X, Y) of parallel transfers, and its steering limit.

A parallel transfer of length X and lateral offset Y runs from (0, 0) to
(X, Y) with zero heading at both ends (eq. 13, 15). Every curve here is
written in the normalised form

    y = Y·g(u; r),   u = x/X,   r = |Y|/X (the slope ratio, 1/k2),

so that y' = (Y/X)·g'(u; r), y'' = (Y/X²)·g''(u; r), y''' = (Y/X³)·g'''(u; r)
(primes on g: d/du). The paper's three curves ignore r (g is fixed); a curve
whose shape changes with X/Y (two circular arcs, :mod:`ffplan.curves.arcs`)
uses it. A negative Y is the mirror image of |Y|.

Everything the steering analysis needs then depends on r alone: the
curvature along the path is κ(u) = (r²/Y)·g''/(1 + r²g'²)^{3/2} (eq. 4), and
the X_min for a vehicle depends on L, φmax and Y only through the load
t = Y·tan φmax / L (§4.2): X_min = Y·k2(t).

The numeric route (:meth:`Curve.numeric_peak_u`, :meth:`Curve.numeric_k2_at_limit`)
serves every curve without a closed form: the largest |κ| along the path, at
a stationary point of the radius (eq. 19: dR/dx = 0) or at an end, then the
ratio r at which it equals tan φmax / L, by bisection to well under 1e-9 rad of
steering. Closed forms (eq. 22, 23; the quintic's eq. 20 route) override it.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ffplan.records import record

__all__ = ["Curve", "ParallelTransfer", "FloatArray"]

FloatArray = NDArray[np.float64]

#: Grid over u ∈ [0, ½] that brackets the peak of |curvature| (numeric route).
_PEAK_GRID = 129
#: Golden-section steps after it: the bracket (2/128) shrinks below 1e-11 of u.
_PEAK_ITERATIONS = 48
#: Bisection steps on log r with the grid's peak: a bracket of ~1e-7 relative.
_RATIO_STEPS = 60
_RATIO_LOW = 1e-9
#: Regula falsi steps on the refined peak after the bracket (superlinear: ~10 reach one ulp).
_REFINE_STEPS = 40


class Curve(ABC):
    """A normalised parallel-transfer shape g(u; r), u ∈ [0, 1]: g(0) = 0, g(1) = 1, g'(0) = g'(1) = 0.

    Shapes are point-symmetric about u = ½ (g(1−u) = 1 − g(u)), so the peak
    of |curvature| found on [0, ½] repeats mirrored on [½, 1].

    Subclasses give :meth:`g` to :meth:`g3`; they may override :meth:`peak_u`
    and :meth:`k2_at_limit` with closed forms. Register an instance with
    :func:`ffplan.curves.register` and every command, batch, plot and
    ``--curve all`` knows it.
    """

    #: Canonical name, as accepted by ``--curve``.
    name: ClassVar[str]
    #: Other accepted names.
    aliases: ClassVar[tuple[str, ...]] = ()
    #: The paper's equation number of the curve ("" for an extension).
    equation: ClassVar[str] = ""
    #: How X_min is found.
    x_min_equation: ClassVar[str] = "19 (numeric: peak of |curvature| where dR/dx = 0, then X at the limit)"
    #: True when y'' = 0 at both ends, so that the steering is continuous (eq. 6);
    #: False when the steering must be set at standstill (eq. 8).
    continuous_steering: ClassVar[bool]
    #: Interior points u where the steering jumps and must change at standstill.
    standstill_points: ClassVar[tuple[float, ...]] = ()
    #: The largest slope ratio r = Y/X for which the family exists (inf: any).
    max_ratio: ClassVar[float] = math.inf
    #: One of the paper's curves (Table I, ``table``).
    paper: ClassVar[bool] = False
    #: Listed by ``--curve all``.
    in_all: ClassVar[bool] = True
    #: A candidate of ``--curve auto`` (park, moveoff).
    in_auto: ClassVar[bool] = False
    #: Colour in pictures (None: one of a palette, by registration order).
    colour: ClassVar[str | None] = None
    #: One line for ``--help`` and ``ffplan curves``.
    summary: ClassVar[str] = ""

    @abstractmethod
    def g(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        """The shape g(u; r)."""

    @abstractmethod
    def g1(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        """dg/du."""

    @abstractmethod
    def g2(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        """d²g/du²."""

    @abstractmethod
    def g3(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        """d³g/du³."""

    @property
    def standstill_phases(self) -> int:
        """Standstill steering phases of one transfer driven from and to straight wheels at rest."""
        ends = 0 if self.continuous_steering else 2
        return ends + len(self.standstill_points)

    @property
    def steering_continuous_in_motion(self) -> bool:
        """True when the steering never changes at standstill inside the transfer or at its ends."""
        return self.continuous_steering and not self.standstill_points

    # ------------------------------------------------------------------ steering limit

    def scaled_curvature(self, u: ArrayLike, ratio: ArrayLike) -> FloatArray:
        """Y·|κ| at u for slope ratio r: r²·|g''| / (1 + r²·g'²)^{3/2} (eq. 4), broadcast."""
        r = np.asarray(ratio, dtype=float)
        r2 = r * r
        return r2 * np.abs(self.g2(u, r)) / (1.0 + r2 * self.g1(u, r) ** 2) ** 1.5

    def peak_u(self, ratio: ArrayLike) -> FloatArray:
        """u ∈ [0, ½] where |curvature| is largest, for slope ratio ``ratio`` = Y/X > 0."""
        return self.numeric_peak_u(ratio)

    def k2_at_limit(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(k2, k1) at which the peak steering equals the limit.

        Parameters
        ----------
        t : array_like
            The dimensionless load ``t = Y·tan φmax / L`` (> 0).

        Returns
        -------
        k2 : ndarray
            X_min / Y (NaN where even the steepest member of the family, r →
            :attr:`max_ratio`, stays within the limit: no X_min in the family).
        k1 : ndarray
            x/X at which the peak steering sits, in [0, ½].
        """
        return self.numeric_k2_at_limit(t)

    def peak_curvature_scaled(self, ratio: ArrayLike) -> FloatArray:
        """Y·|κ|max for slope ratio r (eq. 4 at the peak)."""
        r = np.asarray(ratio, dtype=float)
        return self.scaled_curvature(self.peak_u(r), r)

    def peak_grid(self) -> FloatArray:
        """The u ∈ [0, ½] that bracket the peak of |κ| (a uniform grid; a shape with short pieces adds points)."""
        return np.linspace(0.0, 0.5, _PEAK_GRID)

    def numeric_peak_u(self, ratio: ArrayLike) -> FloatArray:
        """The peak of |κ| on u ∈ [0, ½], numerically (eq. 19).

        A grid of :data:`_PEAK_GRID` points brackets the largest Y·|κ|; golden
        sections refine it between the neighbouring grid points to the
        stationary point of the radius (dR/dx = 0, eq. 19), or stop at an end
        (u = 0 for the cubic and cosine, where |y''| is largest).
        """
        from ffplan.minimise import golden_minimise

        r = np.asarray(ratio, dtype=float)
        flat = np.atleast_1d(r).reshape(-1)
        grid = self.peak_grid()
        values = self.scaled_curvature(grid[None, :], flat[:, None])
        i = np.argmax(values, axis=1)
        lo = grid[np.maximum(i - 1, 0)]
        hi = grid[np.minimum(i + 1, grid.size - 1)]
        best, _ = golden_minimise(lambda u: -self.scaled_curvature(u, flat), lo, hi, _PEAK_ITERATIONS)
        return best.reshape(r.shape)

    def numeric_k2_at_limit(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The ratio r at which Y·|κ|max = t; k2 = 1/r.

        Y·|κ|max grows with the slope ratio for every curve here (a steeper
        transfer turns harder). A bisection on log r with the peak read off the
        grid brackets r; regula falsi (Illinois) with the refined peak of
        :meth:`numeric_peak_u` then converges to it, a bisection step
        whenever it would stall. NaN where even the steepest member of the
        family (r → :attr:`max_ratio`) stays below t.
        """
        t = np.asarray(t, dtype=float)
        flat = np.atleast_1d(t).reshape(-1)
        top = min(self.max_ratio, 1e6)
        grid = self.peak_grid()

        def coarse(r: FloatArray) -> FloatArray:
            return self.scaled_curvature(grid[None, :], r[:, None]).max(axis=1)

        lo = np.full(flat.shape, math.log(_RATIO_LOW))
        hi = np.full(flat.shape, math.log(top))
        reachable = self.peak_curvature_scaled(np.full(flat.shape, top)) >= flat
        for _ in range(_RATIO_STEPS):
            mid = 0.5 * (lo + hi)
            above = coarse(np.exp(mid)) > flat
            hi = np.where(above, mid, hi)
            lo = np.where(above, lo, mid)
        # the grid under-reads the peak by O(cell²): widen the bracket until the refined peak brackets t
        a = np.exp(lo) * (1.0 - 1e-2)
        b = np.minimum(np.exp(hi) * (1.0 + 1e-2), top)
        fa = self.peak_curvature_scaled(a) - flat
        fb = self.peak_curvature_scaled(b) - flat
        for _ in range(8):
            bad = (fa > 0.0) | (fb < 0.0)
            if not bad.any():
                break
            a = np.where(fa > 0.0, a * 0.5, a)
            b = np.where(fb < 0.0, np.minimum(b * 2.0, top), b)
            fa = self.peak_curvature_scaled(a) - flat
            fb = self.peak_curvature_scaled(b) - flat
        side = np.zeros(flat.shape)
        for _ in range(_REFINE_STEPS):
            width = b - a
            if np.all((width <= 4e-16 * b) | (fa == 0.0) | (fb == 0.0)):  # bracketed to the last bits, or hit
                break
            with np.errstate(invalid="ignore", divide="ignore"):
                r = (a * fb - b * fa) / (fb - fa)
            r = np.where(np.isfinite(r) & (r > a) & (r < b), r, 0.5 * (a + b))
            fr = self.peak_curvature_scaled(r) - flat
            left = fr > 0.0  # the root lies in [a, r]
            b, fb, a, fa = np.where(left, r, b), np.where(left, fr, fb), np.where(left, a, r), np.where(left, fa, fr)
            # Illinois: halve the value at the end that stayed, so that it cannot stay for ever
            fa = np.where(left & (side == -1), 0.5 * fa, fa)
            fb = np.where(~left & (side == 1), 0.5 * fb, fb)
            side = np.where(left, -1, 1)
        r = np.where(np.abs(fa) < np.abs(fb), a, b)
        k1 = self.peak_u(r)
        k2 = np.where(reachable, 1.0 / r, np.nan)
        return k2.reshape(t.shape), np.asarray(k1).reshape(t.shape)

    def __repr__(self) -> str:
        eq = f" (eq. {self.equation})" if self.equation else ""
        return f"<curve {self.name}{eq}>"

    def __reduce_ex__(self, protocol):
        """A registered curve pickles by name and unpickles as the registered object (curves compare by identity).

        Otherwise a plan sent to another process, or read back from a file, would hold a copy of its curve
        that compares unequal to the curve it was planned with.
        """
        from ffplan.curves import CURVES, get_curve

        if CURVES.get(self.name) is self:
            return get_curve, (self.name,)
        return super().__reduce_ex__(protocol)


@record(slots=True)
class ParallelTransfer:
    """A parallel transfer from (0, 0) to (X, Y), zero heading at both ends (eq. 13/15).

    Parameters
    ----------
    curve : Curve
        The fitting curve.
    length : float
        X, the manoeuvre length along x, m (> 0).
    offset : float
        Y, the lateral offset, m (> 0; a negative offset is the mirror image).
    """

    curve: Curve
    length: float
    offset: float

    def __post_init__(self) -> None:
        if math.isfinite(self.curve.max_ratio) and not abs(self.offset) / self.length < self.curve.max_ratio:
            from ffplan.errors import FieldError

            raise FieldError("length", f"the {self.curve.name} curve needs X > {abs(self.offset) / self.curve.max_ratio:.3f} m "
                                       f"(|Y|/X < {self.curve.max_ratio:g}) at the offset {abs(self.offset):g} m, "
                                       f"got X = {self.length:g} m")

    @property
    def ratio(self) -> float:
        """Slope ratio r = Y/X = 1/k2."""
        return self.offset / self.length

    @property
    def shape_ratio(self) -> float:
        """|Y|/X, the parameter of a shape that changes with X/Y."""
        return abs(self.offset) / self.length

    @property
    def x_start(self) -> float:
        """Where the curve starts along its own x axis (0)."""
        return 0.0

    @property
    def x_end(self) -> float:
        """Where the curve ends along its own x axis (X)."""
        return self.length

    @property
    def standstill_x(self) -> tuple[float, ...]:
        """Frame x of the interior points where the steering changes at standstill."""
        return tuple(u * self.length for u in self.curve.standstill_points)

    def _u(self, x: ArrayLike) -> FloatArray:
        return np.asarray(x, dtype=float) / self.length

    def y(self, x: ArrayLike) -> FloatArray:
        """y(x), m."""
        return self.offset * self.curve.g(self._u(x), self.shape_ratio)

    def dy(self, x: ArrayLike) -> FloatArray:
        """y'(x) = tan θ (eq. 2)."""
        return self.ratio * self.curve.g1(self._u(x), self.shape_ratio)

    def d2y(self, x: ArrayLike) -> FloatArray:
        """y''(x), 1/m."""
        return self.offset / self.length**2 * self.curve.g2(self._u(x), self.shape_ratio)

    def d3y(self, x: ArrayLike) -> FloatArray:
        """y'''(x), 1/m²."""
        return self.offset / self.length**3 * self.curve.g3(self._u(x), self.shape_ratio)

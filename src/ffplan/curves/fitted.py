"""``fitted``: a smooth curve whose shape and length are optimised for the park gap.

Three families (documented choices), all y = Y·g(u), u = x/X, point-symmetric
about the middle, with y, y', y'' met exactly at both ends (eq. 6, 13: y'' = 0,
so the steering is continuous and straight at both ends and the transfer can
be driven without standstill steering, like the quintic):

* polynomial members, by coefficients c_k (for a bounded steering gradient):
  with s = 1 − 2u,

      g(u) = ½ − ½·p(s),   p(s) = (15s − 10s³ + 3s⁵)/8  +  (1 − s²)³ · s · Σ_k c_k·T_2k(s),   k = 0 … K−1,

  the quintic (eq. 14; all c_k = 0) plus odd polynomial terms that vanish to
  the third order at both ends (T_2k: Chebyshev polynomials, for conditioning).
  Derivatives (d/du): g' = p'(s), g'' = −2p''(s), g''' = 4p'''(s).
* ramp-and-plateau members, by (a, b, d1, d2, d3) (for a free or large
  gradient: they approach the two-arc limit): on u ≤ ½,
  g'' = A·S(u/a)·P(u)·S((½ − u)/b) with the quintic smoothstep S and a cubic
  plateau P (see :class:`_RampShape`): the steering rises from straight over
  u ∈ [0, a], holds near full lock, and falls back through straight at the
  middle over [½ − b, ½]. Piecewise polynomials, integrated exactly: every
  derivative is exact.
* steering-profile members, by (φ*, σ, L, Y) (for a bounded gradient: the
  physically shortest way to steer under |dφ/ds| ≤ σ): the steering ramps
  linearly in arc length at σ from straight to φ*, holds it, ramps at σ
  through straight at the middle to −φ*, holds, and ramps back; the path
  follows from the kinematics (:func:`steering_profile_path`), with g'' as
  cubic Hermite pieces through it (:class:`_SteeringShape`). A smoothstep
  ramp must be ~1.9× longer than such a ramp for the same peak gradient (its
  steepest point is 1.875× its mean slope): at the default σ = 30 °/m these
  members need ~0.14 m less gap for the car. g''' (the steering gradient)
  jumps where the ramps start and end; the steering is continuous.

:func:`ffplan.manoeuvres.fitting.fit_park` chooses the member and the length
X for one park (vehicle, parked cars, clearance, kerb) that minimise the gap,
subject to |φ| ≤ φmax and |dφ/ds| ≤ σ along the whole path. The registered
``fitted`` curve (no terms: the quintic) stands for "fit it to the case":
``park``, ``moveoff`` and batch rows of them replace it with the member fitted
to each case; ``path``, ``xmin`` and ``curves`` fit it to the vehicle's park
(clearance 0.05 m unless given, default σ).

In motion (``lanechange``, ``overtake``)
:func:`ffplan.manoeuvres.fitting.fit_transfer` fits it to the manoeuvre's own
limits for the shortest X (steering limit and lateral acceleration as one
steering bound, σ = steering rate / speed), and the quintic's X is kept when
the fit is not shorter. ``shift`` fits it for the shortest legs under the
steering limit. ``connect`` (a fit between two arbitrary configurations, eq.
9-11) refuses it: it is a parallel transfer.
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
    """Σ coeffs[k]·s^k by Horner's rule (from the leading coefficient: 0·s + a = a exactly)."""
    out = np.full(np.shape(s), coeffs[-1], dtype=float)
    for a in coeffs[-2::-1]:
        out = out * s + a
    return out


def _horner_rows(rows: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Each row of ascending coefficients (shape (m, n)) evaluated at s by Horner's rule: shape (m, *s.shape).

    Row by row the same operations as :func:`_horner` (a row's leading zeros give 0·s + 0 = 0 exactly).
    """
    s = np.asarray(s, dtype=float)
    lead = rows[:, -1].reshape((-1,) + (1,) * s.ndim)
    out = np.broadcast_to(lead, (rows.shape[0],) + s.shape).astype(float)
    for k in range(rows.shape[1] - 2, -1, -1):
        out = out * s + rows[:, k].reshape(lead.shape)
    return out


class Fitted(Curve):
    """A member of the fitted family, by its coefficients c_k (see the module docstring)."""

    name = "fitted"
    x_min_equation = "19 (numeric); shape and length optimised for the gap"
    continuous_steering = True
    in_all = False  # `--curve all` and `auto` keep the paper's curves (their recorded answers)
    in_auto = False
    colour = "tab:purple"
    summary = ("y'' = 0 at both ends (quintic plus odd terms, a steering ramp, plateau and reversal, or the "
               "steering ramped at σ to a hold and through straight), "
               "shape and length optimised for the gap under |φ| ≤ φmax and |dφ/ds| ≤ σ; continuous steering")

    def __init__(self, coefficients: Sequence[float] = (), sigma: float = math.inf,
                 ramp: Sequence[float] | None = None, profile: Sequence[float] | None = None) -> None:
        self.coefficients = tuple(float(c) for c in coefficients)
        #: The steering-gradient bound it was fitted for, rad/m (inf: none).
        self.sigma = float(sigma)
        #: The ramp-and-plateau member's parameters (a, b, d1, d2, d3), or None (the polynomial member).
        self.ramp = None if ramp is None else tuple(float(v) for v in ramp)
        #: The steering-profile member's (φ* rad, σ rad/m, L m, Y m) (:class:`_SteeringShape`), or None.
        self.profile = None if profile is None else tuple(float(v) for v in profile)
        if self.ramp is not None and self.profile is not None:
            raise ValueError("a fitted member has ramp parameters or a steering profile, not both")
        self._ramp: _RampShape | _SteeringShape | None = None
        if self.ramp is not None:
            self._ramp = _RampShape(*self.ramp)
        elif self.profile is not None:
            self._ramp = _SteeringShape(*self.profile)
        q = np.zeros(1)
        for k, ck in enumerate(self.coefficients):
            term = ck * _cheb(k)
            q = np.pad(q, (0, max(term.size - q.size, 0)))
            q[: term.size] += term
        self._q = [q]
        for _ in range(3):
            self._q.append(_derivative(self._q[-1]))
        # q, q', q'' as the rows of one matrix, padded with leading zeros (0·s + a = a: the same bits)
        self._q012 = np.zeros((3, q.size))
        for k in range(3):
            self._q012[k, : self._q[k].size] = self._q[k]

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
        if order == 1:
            return self._p1(s, w, q)
        if order == 2:
            return self._p2(s, w, q)
        B = (s * w**3, w * w * (1.0 - 7.0 * s * s), w * s * (42.0 * s * s - 18.0),
             -210.0 * s**4 + 180.0 * s * s - 18.0)
        return -7.5 * (1.0 - 3.0 * s * s) + B[3] * q[0] + 3.0 * B[2] * q[1] + 3.0 * B[1] * q[2] + B[0] * q[3]

    @staticmethod
    def _p1(s: np.ndarray, w: np.ndarray, q: list[np.ndarray]) -> np.ndarray:
        """dp/ds from s, w = 1 − s² and q, q' at s (B = s·w³, B' = w²·(1 − 7s²))."""
        return 15.0 * w * w / 8.0 + w * w * (1.0 - 7.0 * s * s) * q[0] + s * w**3 * q[1]

    @staticmethod
    def _p2(s: np.ndarray, w: np.ndarray, q: list[np.ndarray]) -> np.ndarray:
        """d²p/ds² from s, w and q, q', q'' at s (B'' = w·s·(42s² − 18))."""
        return (-7.5 * s * w + w * s * (42.0 * s * s - 18.0) * q[0] + 2.0 * (w * w * (1.0 - 7.0 * s * s)) * q[1]
                + s * w**3 * q[2])

    def scaled_curvature(self, u: ArrayLike, ratio: ArrayLike) -> FloatArray:
        """Y·|κ| at u for slope ratio r (eq. 4), as :meth:`Curve.scaled_curvature`, g' and g'' from one evaluation.

        The same arithmetic as g1 and g2 called apart (the same bits), with s, 1 − s² and the
        polynomial q evaluated once: the numeric X_min (eq. 19) calls this thousands of times.
        """
        if self._ramp is not None:
            return super().scaled_curvature(u, ratio)
        r = np.asarray(ratio, dtype=float)
        r2 = r * r
        s = 1.0 - 2.0 * np.asarray(u, dtype=float)
        w = 1.0 - s * s
        q = _horner_rows(self._q012, s)
        g1 = self._p1(s, w, q)
        g2 = -2.0 * self._p2(s, w, q)
        return r2 * np.abs(g2) / (1.0 + r2 * g1**2) ** 1.5

    def g(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        if self._ramp is not None:
            return self._ramp(u, 0)
        return 0.5 - 0.5 * self._p(u, 0)

    def g1(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        if self._ramp is not None:
            return self._ramp(u, 1)
        return self._p(u, 1)

    def g2(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        if self._ramp is not None:
            return self._ramp(u, 2)
        return -2.0 * self._p(u, 2)

    def g3(self, u: ArrayLike, ratio: ArrayLike | None = None) -> FloatArray:
        if self._ramp is not None:
            return self._ramp(u, 3)
        return 4.0 * self._p(u, 3)

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """u where the ramp-and-plateau member's pieces meet (dense sampling goes there); () for a polynomial."""
        return () if self._ramp is None else self._ramp.breakpoints

    def peak_grid(self) -> FloatArray:
        """The uniform grid, and 33 points across each short ramp (so that no ramp falls between two)."""
        grid = super().peak_grid()
        if self._ramp is None:
            return grid
        if self.profile is not None:  # 17 points across each Hermite piece
            return np.unique(np.concatenate([grid, self.piece_grid(17), np.linspace(0.0, 0.5, 513)]))
        a, m = self._ramp.breakpoints
        dense = np.linspace(0.0, 1.0, 33)
        return np.unique(np.concatenate([grid, a * dense, m + (0.5 - m) * dense, np.linspace(0.0, 0.5, 513)]))

    def numeric_peak_u(self, ratio: ArrayLike) -> FloatArray:
        """The peak of |κ| on u ∈ [0, ½] (eq. 19): golden sections from each of the grid's 4 highest local maxima.

        A ramp member's curvature can have a near-tie between the top of a ramp
        and the plateau; refining only the grid's highest point could pick the
        lower one.
        """
        if self._ramp is None:
            return super().numeric_peak_u(ratio)
        from ffplan.minimise import golden_minimise

        r = np.asarray(ratio, dtype=float)
        flat = np.atleast_1d(r).reshape(-1)
        grid = self.peak_grid()
        values = self.scaled_curvature(grid[None, :], flat[:, None])
        padded = np.pad(values, ((0, 0), (1, 1)), constant_values=-np.inf)
        local = (values >= padded[:, :-2]) & (values >= padded[:, 2:])
        order = np.argsort(np.where(local, -values, np.inf), axis=1, kind="stable")[:, :4]
        lo = grid[np.maximum(order - 1, 0)].reshape(-1)
        hi = grid[np.minimum(order + 1, grid.size - 1)].reshape(-1)
        rr = np.repeat(flat, order.shape[1])
        at, best = golden_minimise(lambda u: -self.scaled_curvature(u, rr), lo, hi, 48)
        pick = np.argmin(best.reshape(flat.size, -1), axis=1)
        return at.reshape(flat.size, -1)[np.arange(flat.size), pick].reshape(r.shape)

    @property
    def profile_ratio(self) -> float | None:
        """Y/X of the transfer a steering-profile member was built for (its steering ramps at σ there); None for others."""
        return None if self.profile is None else self.profile[3] / self._ramp.length

    def piece_grid(self, per_piece: int) -> FloatArray:
        """u ∈ [0, ½]: ``per_piece`` evenly spaced points across each piece of a steering-profile member, ends included."""
        edges = self._ramp._edges
        t = np.linspace(0.0, 1.0, per_piece)
        return (edges[:-1, None] + np.diff(edges)[:, None] * t).reshape(-1)

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, Fitted) and other.coefficients == self.coefficients and other.sigma == self.sigma
                and other.ramp == self.ramp and other.profile == self.profile)

    def __hash__(self) -> int:
        return hash((self.name, self.coefficients, self.sigma, self.ramp, self.profile))

    def __repr__(self) -> str:
        if self.profile is not None:
            phi, sigma, L, Y = self.profile
            return (f"<curve fitted steering ramped at {math.degrees(sigma):g} °/m to a hold at "
                    f"{math.degrees(phi):.4g}° (L = {L:g} m, Y = {Y:g} m)>")
        if self.ramp is not None:
            return f"<curve fitted ramp={list(self.ramp)}>"
        if not any(self.coefficients):
            return "<curve fitted (not fitted yet: the quintic)>"
        return f"<curve fitted c={list(self.coefficients)}>"


class _RampShape:
    """g(u) of a ramp-and-plateau member, exactly (piecewise polynomials, integrated exactly).

    On the first half, u ∈ [0, ½], g'' = A·S(u/a)·P(u) · S((½ − u)/b) with the quintic
    smoothstep S(t) = 10t³ − 15t⁴ + 6t⁵ (S = 1 for t ≥ 1) and the plateau shape
    P(u) = 1 + d1·v + d2·v² + d3·v³, v = 2u: a rise from straight wheels over
    u ∈ [0, a], a plateau, and a fall to zero over [½ − b, ½]; the second half is
    the point reflection (g(1 − u) = 1 − g(u)), so g'' is odd about ½ and the
    steering reverses smoothly through straight at the middle. g''(0) = g''(1) = 0,
    g'(0) = g'(1) = 0 and g(0) = 0, g(1) = 1 exactly (A normalises g(½) = ½); g''
    is C² (S' = S'' = 0 at both ends of the ramps).
    """

    def __init__(self, a: float, b: float, d1: float, d2: float, d3: float) -> None:
        if not (a > 0.0 and b > 0.0 and a + b <= 0.5):
            raise ValueError(f"ramp widths a = {a}, b = {b} must be positive with a + b <= 1/2")
        self.breakpoints = (a, 0.5 - b)
        self._edges = np.array([0.0, a, 0.5 - b, 0.5])
        plateau = np.array([1.0, 2.0 * d1, 4.0 * d2, 8.0 * d3])
        # each piece in its local variable t = u − edge (well conditioned for short ramps)
        rise = np.array([0.0, 0.0, 0.0, 10.0 / a**3, -15.0 / a**4, 6.0 / a**5])  # S(t/a)
        fall = _compose_shift(np.array([0.0, 0.0, 0.0, 10.0, -15.0, 6.0]), 1.0, -1.0 / b)  # S(1 − t/b)
        pieces = [np.convolve(rise, _compose_shift(plateau, 0.0, 1.0)),
                  _compose_shift(plateau, a, 1.0),
                  np.convolve(fall, _compose_shift(plateau, 0.5 - b, 1.0))]
        self._levels = _integrate_half(self._edges, pieces)

    def __call__(self, u: ArrayLike, order: int) -> np.ndarray:
        return _evaluate_half(self._edges, self._levels, u, order)


def _integrate_half(edges: np.ndarray, pieces: list[np.ndarray]) -> list[list[np.ndarray]]:
    """g, g', g'', g''' on u ∈ [0, ½] from g'' as polynomial pieces, integrated exactly.

    Parameters
    ----------
    edges : ndarray, shape (n + 1,)
        The pieces' ends in u, from 0 to ½.
    pieces : list of n ndarrays
        g'' on each piece, ascending coefficients in the local variable t = u − edges[k].

    Returns
    -------
    levels : list of 4 lists of n coefficient arrays
        g, g', g'' and g''' on each piece: g' and g continuous at the edges and zero at
        u = 0, all scaled so that g(½) = ½.
    """
    widths = np.diff(edges)
    levels = [pieces]
    for _ in range(2):  # g'' -> g' -> g, continuous at the edges, zero at u = 0
        out, value = [], 0.0
        for k, piece in enumerate(levels[-1]):
            integral = np.concatenate([[value], piece / np.arange(1, piece.size + 1)])
            value = float(_horner(integral, np.array(widths[k])))
            out.append(integral)
        levels.append(out)
    scale = 0.5 / value
    return [[scale * c for c in levels[2]], [scale * c for c in levels[1]],
            [scale * c for c in levels[0]], [scale * _derivative(c) for c in levels[0]]]


def _evaluate_half(edges: np.ndarray, levels: list[list[np.ndarray]], u: ArrayLike, order: int) -> np.ndarray:
    """The order-th derivative of g at u ∈ [0, 1] from its first half (the point reflection g(1 − u) = 1 − g(u))."""
    u = np.asarray(u, dtype=float)
    second = u > 0.5
    w = np.where(second, 1.0 - u, u)
    piece = np.clip(np.searchsorted(edges, w, side="right") - 1, 0, edges.size - 2)
    t = w - edges[piece]
    out = np.empty_like(w)
    for k, coeffs in enumerate(levels[order]):
        mask = piece == k
        out[mask] = _horner(coeffs, t[mask])
    if order == 0:
        return np.where(second, 1.0 - out, out)
    return np.where(second, -out, out) if order == 2 else out


#: Hermite pieces of g'' on each steering ramp and on the hold of a steering-profile member (at least), and
#: the largest heading change of one piece, rad (steep transfers, the robot's at 70°, get more pieces).
_RAMP_PIECES, _HOLD_PIECES, _PIECE_TURN = 16, 8, math.radians(1.0)
_GAUSS: list[tuple[np.ndarray, np.ndarray]] = []


def _gauss_legendre() -> tuple[np.ndarray, np.ndarray]:
    """16-point Gauss-Legendre nodes and weights on [0, 1], for the positions along each piece (computed on
    first use: numpy.polynomial's import pulls in numpy.ma, ~15 ms of every start)."""
    if not _GAUSS:
        t, w = np.polynomial.legendre.leggauss(16)
        _GAUSS.append((0.5 * (t + 1.0), 0.5 * w))
    return _GAUSS[0]


def steering_profile_path(hold_steer: float, sigma: float, wheelbase: float, offset: float):
    """The first half of a transfer whose steering ramps at exactly σ, and its knots: ``(s, phi, dphi, x, y, theta)``.

    The steering angle along the arc length s of the rear-axle midpoint is
    φ(s) = σ·s up to the hold angle φ* (s1 = φ*/σ), held for a length h, and
    φ* − σ·(s − s1 − h) back to straight at the inflection (the middle of the
    transfer; the second half is its point reflection). The heading follows in
    closed form, θ' = tan φ / L (eq. 3-5: κ = tan φ / L); the positions by
    16-point Gauss-Legendre quadrature on each piece. h is the one length
    that puts the inflection at y = Y/2 (closed form: the hold is an arc of
    radius L / tan φ*).

    Parameters
    ----------
    hold_steer : float
        φ*, radians, > 0.
    sigma : float
        |dφ/ds| on the ramps, rad/m, finite and > 0.
    wheelbase, offset : float
        L and Y, m.

    Returns
    -------
    tuple of six ndarrays, shape (n,), or None
        At the knots (the ramps' and the hold's ends and points between them),
        from the start to the inflection: s, m; φ, rad; dφ/ds, rad/m (one-sided:
        the value on the piece that starts there, at the last knot the one that
        ends there); x, y, m; θ, rad. None where φ* cannot be held for a length
        h ≥ 0 (the ramps alone already pass y = Y/2) or the heading would reach
        90°.
    """
    phi_h, L = float(hold_steer), float(wheelbase)
    s1 = phi_h / sigma
    lc = math.log(math.cos(phi_h))
    radius = L / math.tan(phi_h)
    theta1 = -lc / (sigma * L)  # the heading at the end of the first ramp
    turn2 = -lc / (sigma * L)  # the heading gained on the second ramp
    ramp_pieces = max(_RAMP_PIECES, math.ceil(turn2 / _PIECE_TURN))
    tr = np.linspace(0.0, 1.0, ramp_pieces + 1)

    def ramp(t):  # the first ramp's heading and steering at local arc lengths t
        return -np.log(np.cos(sigma * t)) / (sigma * L), sigma * t

    def down(t):  # the second ramp's, in its own frame (heading 0 at its start)
        return (np.log(np.cos(phi_h - sigma * t)) - lc) / (sigma * L), phi_h - sigma * t

    gl_t, gl_w = _gauss_legendre()

    def sweep(heading, t):  # the displacement along each piece [t_k, t_k+1] of a local heading function
        lo, hi = t[:-1, None], t[1:, None]
        nodes = lo + (hi - lo) * gl_t
        th = heading(nodes)[0]
        w = (hi - lo)[:, 0]
        return (np.cos(th) @ gl_w) * w, (np.sin(th) @ gl_w) * w

    dx1, dy1 = sweep(ramp, s1 * tr)
    ddx, ddy = sweep(down, s1 * tr)
    Dx, Dy = float(ddx.sum()), float(ddy.sum())
    y1, x1 = float(dy1.sum()), float(dx1.sum())
    # the inflection at y = Y/2: y1 + R(cos θ1 − cos θ2) + sin θ2·Dx + cos θ2·Dy = Y/2, θ2 = θ1 + h/R
    if y1 + math.sin(theta1) * Dx + math.cos(theta1) * Dy > 0.5 * offset:
        return None  # the ramps alone pass the middle: φ* is too large for this offset
    # as ρ·sin(θ2 + β) = rhs: the smallest θ2 ≥ θ1 (y grows with the hold while the heading is below 90°)
    rho, beta = math.hypot(Dx, Dy - radius), math.atan2(Dy - radius, Dx)
    rhs = 0.5 * offset - y1 - radius * math.cos(theta1)
    if abs(rhs) > rho:
        return None
    root = math.asin(rhs / rho)
    candidates = [a - beta + 2.0 * math.pi * k for a in (root, math.pi - root) for k in (-1, 0, 1, 2)]
    theta2 = min((t for t in candidates if t >= theta1 - 1e-12), default=math.inf)
    if theta2 + turn2 >= 0.5 * math.pi:
        return None
    h = max(theta2 - theta1, 0.0) * radius
    theta2 = theta1 + h / radius
    hold_pieces = max(_HOLD_PIECES, math.ceil(h / radius / _PIECE_TURN)) if h > 1e-9 * s1 else 0
    th_hold = np.linspace(0.0, 1.0, hold_pieces + 1)
    s_hold = h * th_hold
    hx = np.concatenate([[0.0], np.cumsum(sweep(lambda t: (theta1 + t / radius, None), s_hold)[0])])
    hy = np.concatenate([[0.0], np.cumsum(sweep(lambda t: (theta1 + t / radius, None), s_hold)[1])])
    c2, s2 = math.cos(theta2), math.sin(theta2)
    kx = np.concatenate([[0.0], np.cumsum(ddx)])
    ky = np.concatenate([[0.0], np.cumsum(ddy)])
    ramp_th, ramp_phi = ramp(s1 * tr)
    down_th, down_phi = down(s1 * tr)
    down_phi[-1] = 0.0  # straight at the inflection, exactly
    s = np.concatenate([s1 * tr, s1 + s_hold[1:], s1 + h + s1 * tr[1:]])
    holds = th_hold.size - 1
    phi = np.concatenate([ramp_phi, np.full(holds, phi_h), down_phi[1:]])
    dphi = np.concatenate([np.full(ramp_pieces, sigma), np.zeros(holds), np.full(ramp_pieces + 1, -sigma)])
    x = np.concatenate([np.concatenate([[0.0], np.cumsum(dx1)]), x1 + hx[1:],
                        x1 + hx[-1] + c2 * kx[1:] - s2 * ky[1:]])
    y = np.concatenate([np.concatenate([[0.0], np.cumsum(dy1)]), y1 + hy[1:],
                        y1 + hy[-1] + s2 * kx[1:] + c2 * ky[1:]])
    theta = np.concatenate([ramp_th, theta1 + s_hold[1:] / radius, theta2 + down_th[1:]])
    return s, phi, dphi, x, y, theta


class _SteeringShape:
    """g(u) of a steering-profile member: g'' in cubic Hermite pieces through a steering that ramps at σ.

    From :func:`steering_profile_path`: at each knot, y'' = κ·sec³θ and
    y''' = (κ'·sec³θ + 3κ²·sec³θ·tanθ)·secθ with κ = tan φ / L and
    κ' = sec²φ·(dφ/ds) / L (y''' one-sided where the ramps start and end: the
    steering gradient jumps there, the steering does not), scaled to
    g'' = y''·X²/Y, g''' = y'''·X³/Y with X twice the inflection's x. g'' is a
    cubic on each piece matching both (continuous g''; g''' may jump only at
    the ramps' ends), integrated exactly (:func:`_integrate_half`), so that
    g(0) = g'(0) = g''(0) = 0, g(½) = ½, g''(½) = 0 and, by the point
    reflection, g(1) = 1, g'(1) = g''(1) = 0 exactly.
    """

    def __init__(self, hold_steer: float, sigma: float, wheelbase: float, offset: float) -> None:
        if not (0.0 < hold_steer < 0.5 * math.pi and 0.0 < sigma < math.inf and wheelbase > 0.0 and offset > 0.0):
            raise ValueError(f"steering profile ({hold_steer}, {sigma}, {wheelbase}, {offset}) out of range")
        knots = steering_profile_path(hold_steer, sigma, wheelbase, offset)
        if knots is None:
            raise ValueError(f"a hold at {math.degrees(hold_steer)}° does not fit an offset of {offset} m")
        s, phi, dphi, x, y, theta = knots
        X = 2.0 * x[-1]
        kappa = np.tan(phi) / wheelbase
        sec = 1.0 / np.cos(theta)
        y2 = kappa * sec**3
        y2[0] = y2[-1] = 0.0
        # g''' at the start of each piece (its own gradient) and at its end (the gradient of the piece ending there)
        kp_start = dphi[:-1] / np.cos(phi[:-1]) ** 2 / wheelbase
        kp_end = dphi[:-1] / np.cos(phi[1:]) ** 2 / wheelbase

        def y3(kp, k, sc, th):
            return (kp * sc**3 + 3.0 * k * k * sc**3 * np.tan(th)) * sc

        m0 = y3(kp_start, kappa[:-1], sec[:-1], theta[:-1]) * X**3 / offset
        m1 = y3(kp_end, kappa[1:], sec[1:], theta[1:]) * X**3 / offset
        p = y2 * X * X / offset
        edges = x / X
        edges[-1] = 0.5
        w = np.diff(edges)
        dp = np.diff(p) / w
        c2 = (3.0 * dp - 2.0 * m0 - m1) / w
        c3 = (m0 + m1 - 2.0 * dp) / (w * w)
        pieces = [np.array([p[k], m0[k], c2[k], c3[k]]) for k in range(w.size)]
        self.breakpoints = tuple(float(v) for v in edges[1:-1])
        #: X, m: the length the steering profile was built for (at it the steering ramps at σ).
        self.length = float(X)
        self._edges = edges
        levels = _integrate_half(edges, pieces)
        # each level's pieces as the rows of one matrix (padded with trailing zeros: Horner from the top)
        self._rows = []
        for level in levels:
            rows = np.zeros((len(level), max(c.size for c in level)))
            for k, c in enumerate(level):
                rows[k, : c.size] = c
            self._rows.append(rows)

    def __call__(self, u: ArrayLike, order: int) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        second = u > 0.5
        w = np.where(second, 1.0 - u, u)
        piece = np.clip(np.searchsorted(self._edges, w, side="right") - 1, 0, self._edges.size - 2)
        t = w - self._edges[piece]
        rows = self._rows[order][piece]
        out = rows[..., -1]
        for k in range(rows.shape[-1] - 2, -1, -1):
            out = out * t + rows[..., k]
        if order == 0:
            return np.where(second, 1.0 - out, out)
        return np.where(second, -out, out) if order == 2 else out


def _compose_shift(coeffs: np.ndarray, shift: float, factor: float) -> np.ndarray:
    """Ascending coefficients in t of c(shift + factor·t)."""
    out = np.zeros(1)
    for a in coeffs[::-1]:
        out = np.convolve(out, np.array([shift, factor]))
        out[0] += a
    return out


def fitted_member(coefficients: Sequence[float], sigma: float = math.inf) -> Fitted:
    """The member of the family with these coefficients."""
    return Fitted(coefficients, sigma)


FITTED = Fitted()

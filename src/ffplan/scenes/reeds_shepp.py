"""Reeds–Shepp paths: the shortest paths of a car that drives forwards and in reverse.

After J. A. Reeds and L. A. Shepp, "Optimal paths for a car that goes both
forwards and backwards", Pacific J. Math. 145 (1990) 367-393. For a turning
radius R (the vehicle's R_min = L / tan φmax, paper eq. 3) the shortest path
between two poses is one of 48 words of at most five pieces, each a left arc
``L``, a right arc ``R`` or a straight ``S`` driven forwards or in reverse
(their §8 lists them as nine families). Every word is a base word of one of
the families, solved in closed form (§8.1-8.11, in the unit-radius frame of
the start), or one of its images under three symmetries of the problem:

* *time-flip* (x, y, φ) ↦ (−x, y, −φ): every piece driven in the other gear;
* *reflection* (x, y, φ) ↦ (x, −y, −φ): left and right exchanged;
* *backwards* (x, y, φ) ↦ (x cos φ + y sin φ, x sin φ − y cos φ, φ): the
  pieces in the opposite order.

Each candidate is driven from the start by the closed-form motion of its
pieces and kept only if it ends on the goal (to 1e-9 of R), so a slip in a
formula can cost optimality but never give a path that misses. Lengths are
signed: positive forwards, negative in reverse; arcs in radians of the unit
circle (metres once multiplied by R). Everything is vectorised over many
goals at once, which is what the search's heuristic needs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["ReedsSheppPath", "candidates", "candidates_many", "shortest", "shortest_lengths", "drive", "LETTERS"]

FloatArray = NDArray[np.float64]

#: The letters of the pieces: a left arc, a straight, a right arc.
LETTERS = "LSR"
_HALF_PI = 0.5 * math.pi
#: A candidate must end within this of the goal (unit-radius frame) to be kept.
_ENDS_ON_GOAL = 1e-9
_SWAP = str.maketrans("LR", "RL")


def _wrap(angle: FloatArray) -> FloatArray:
    """An arc's signed length (radians of the unit circle) as its representative in (−π, π]: the same end pose."""
    wrapped = np.remainder(angle + math.pi, 2.0 * math.pi) - math.pi
    return np.where(wrapped == -math.pi, math.pi, wrapped)


def _tau_omega(u, v, xi, eta, phi):
    """The first and last arcs (τ, ω) of the four-arc words given the middle two (u, v) (Reeds–Shepp §8.7)."""
    delta = _wrap(u - v)
    a = np.sin(u) - np.sin(delta)
    b = np.cos(u) - np.cos(delta) - 1.0
    t1 = np.arctan2(eta * a - xi * b, xi * a + eta * b)
    t2 = 2.0 * (np.cos(delta) - np.cos(v) - np.cos(u)) + 3.0
    tau = np.where(t2 < 0.0, _wrap(t1 + math.pi), _wrap(t1))
    return tau, _wrap(tau - u + v - phi)


# Base words. Each takes goals (x, y, φ) in the unit-radius frame of the start (arrays of one shape) and
# returns (valid mask, tuple of signed piece lengths); values where the mask is False are arbitrary.

def _csc_same(x, y, phi):
    """L S L (§8.1): both arcs on left circles; the straight joins their centres."""
    u, t = np.hypot(x - np.sin(phi), y - 1.0 + np.cos(phi)), np.arctan2(y - 1.0 + np.cos(phi), x - np.sin(phi))
    return np.ones_like(x, dtype=bool), (t, u, _wrap(phi - t))


def _csc_opposite(x, y, phi):
    """L S R (§8.2): a left and a right circle joined by their inner tangent (centres ≥ 2 apart)."""
    px, py = x + np.sin(phi), y - 1.0 - np.cos(phi)
    d2 = px * px + py * py
    ok = d2 >= 4.0
    u = np.sqrt(np.maximum(d2 - 4.0, 0.0))
    t = _wrap(np.arctan2(py, px) + np.arctan2(2.0, u))
    return ok, (t, u, _wrap(t - phi))


def _ccc(x, y, phi):
    """L R L with a cusp before and after the middle arc (§8.3-8.4): three circles in a chain (centres ≤ 4 apart)."""
    xi, eta = x - np.sin(phi), y - 1.0 + np.cos(phi)
    d = np.hypot(xi, eta)
    ok = d <= 4.0
    u = -2.0 * np.arcsin(np.minimum(0.25 * d, 1.0))
    t = _wrap(np.arctan2(eta, xi) + 0.5 * u + math.pi)
    return ok, (t, u, _wrap(phi - t + u))


def _cccc_a(x, y, phi):
    """L R | L R with equal middle arcs (§8.7)."""
    xi, eta = x + np.sin(phi), y - 1.0 - np.cos(phi)
    rho = 0.25 * (2.0 + np.hypot(xi, eta))
    ok = rho <= 1.0
    u = np.arccos(np.minimum(rho, 1.0))
    t, v = _tau_omega(u, -u, xi, eta, phi)
    return ok, (t, u, -u, v)


def _cccc_b(x, y, phi):
    """L | R L | R with equal middle arcs (§8.8)."""
    xi, eta = x + np.sin(phi), y - 1.0 - np.cos(phi)
    rho = (20.0 - xi * xi - eta * eta) / 16.0
    ok = (rho >= 0.0) & (rho <= 1.0)
    u = -np.arccos(np.clip(rho, 0.0, 1.0))
    ok &= u >= -_HALF_PI
    t, v = _tau_omega(u, u, xi, eta, phi)
    return ok, (t, u, u, v)


def _ccsc_same(x, y, phi):
    """L | R(π/2) S L (§8.9): a quarter arc between the first arc and the straight."""
    xi, eta = x - np.sin(phi), y - 1.0 + np.cos(phi)
    rho = np.hypot(xi, eta)
    ok = rho >= 2.0
    r = np.sqrt(np.maximum(rho * rho - 4.0, 0.0))
    t = _wrap(np.arctan2(eta, xi) + np.arctan2(r, -2.0))
    return ok, (t, np.full_like(x, -_HALF_PI), 2.0 - r, _wrap(phi - _HALF_PI - t))


def _ccsc_opposite(x, y, phi):
    """L | R(π/2) S R (§8.10)."""
    xi, eta = x + np.sin(phi), y - 1.0 - np.cos(phi)
    rho = np.hypot(-eta, xi)
    ok = rho >= 2.0
    t = np.arctan2(xi, -eta)
    return ok, (t, np.full_like(x, -_HALF_PI), 2.0 - rho, _wrap(t + _HALF_PI - phi))


def _ccscc(x, y, phi):
    """L | R(π/2) S L(π/2) | R (§8.11)."""
    xi, eta = x + np.sin(phi), y - 1.0 - np.cos(phi)
    rho = np.hypot(xi, eta)
    ok = rho >= 2.0
    # the centre of the goal's right circle seen from the start's left one is
    # (4 − u)(sin t, −cos t) − 2(cos t, sin t); solved for u (the root with 4 − u ≥ 0) and t
    a = np.sqrt(np.maximum(rho * rho - 4.0, 0.0))
    u = 4.0 - a
    t = _wrap(np.arctan2(a * xi - 2.0 * eta, -2.0 * xi - a * eta))
    quarter = np.full_like(x, -_HALF_PI)
    return ok, (t, quarter, u, quarter, _wrap(t - phi))


#: (base word, letters, whether its backwards image is another word of the 48)
_BASE_WORDS = (
    (_csc_same, "LSL", False), (_csc_opposite, "LSR", False), (_ccc, "LRL", True),
    (_cccc_a, "LRLR", False), (_cccc_b, "LRLR", False), (_ccsc_same, "LRSL", True),
    (_ccsc_opposite, "LRSR", True), (_ccscc, "LRSLR", False),
)


#: The symmetry images of a base word: (backwards, time-flipped, reflected).
_IMAGES = tuple((b, f, r) for b in (False, True) for f in (False, True) for r in (False, True))


def drive(letters: str, lengths: ArrayLike, x=0.0, y=0.0, heading=0.0):
    """End pose after driving the pieces ``letters`` with signed ``lengths`` (unit radius, shape (..., k)).

    The closed-form motion of each piece: an arc of signed length t turns the heading by ±t about its
    circle's centre; a straight moves t along the heading.
    """
    lengths = np.asarray(lengths, dtype=float)
    x = np.zeros(lengths.shape[:-1]) + x
    y = np.zeros(lengths.shape[:-1]) + y
    h = np.zeros(lengths.shape[:-1]) + heading
    for i, letter in enumerate(letters):
        t = lengths[..., i]
        if letter == "S":
            x, y = x + t * np.cos(h), y + t * np.sin(h)
        elif letter == "L":
            x, y, h = x + np.sin(h + t) - np.sin(h), y - np.cos(h + t) + np.cos(h), h + t
        else:
            x, y, h = x - np.sin(h - t) + np.sin(h), y + np.cos(h - t) - np.cos(h), h - t
    return x, y, h


def _all_words(x: FloatArray, y: FloatArray, phi: FloatArray, verify: bool = True):
    """Every word's signed lengths for goals (x, y, φ) (unit radius, 1-D arrays), only those that end on the goal.

    Each base word is solved once for all its images at once: the goals are mapped by the symmetries
    (stacked on a first axis), solved and checked in the base word's own frame (the symmetries are exact,
    so a base solution that reaches the mapped goal is an image that reaches the goal), then mapped back.
    Yields (images, letters of each image, lengths of shape (images, n, k), mask of shape (images, n)).
    """
    c, s = np.cos(phi), np.sin(phi)
    xb, yb = x * c + y * s, x * s - y * c
    for base, letters, has_backwards in _BASE_WORDS:
        images = [im for im in _IMAGES if has_backwards or not im[0]]
        qx = np.stack([(-1.0 if f else 1.0) * (xb if b else x) for b, f, r in images])
        qy = np.stack([(-1.0 if r else 1.0) * (yb if b else y) for b, f, r in images])
        qphi = np.stack([-phi if f != r else phi for b, f, r in images])
        ok, pieces = base(qx, qy, qphi)
        lengths = np.stack(pieces, axis=-1)
        if verify:
            ex, ey, eh = drive(letters, lengths)
            miss = np.maximum(np.hypot(ex - qx, ey - qy), np.abs(_wrap(eh - qphi)))
            ok = ok & (miss <= _ENDS_ON_GOAL * np.maximum(1.0, np.hypot(qx, qy)))
        words = []
        for i, (b, f, r) in enumerate(images):
            if f:
                lengths[i] = -lengths[i]
            if b:
                lengths[i] = lengths[i][..., ::-1]
            word = letters.translate(_SWAP) if r else letters
            words.append(word[::-1] if b else word)
        yield words, lengths, ok


def _relative(start, goal, radius: float):
    """Goals in the unit-radius frame of the starts: arrays (x, y, φ)."""
    sx, sy, sh = (np.asarray(v, dtype=float) for v in start)
    gx, gy, gh = (np.asarray(v, dtype=float) for v in goal)
    dx, dy = gx - sx, gy - sy
    c, s = np.cos(sh), np.sin(sh)
    return (c * dx + s * dy) / radius, (-s * dx + c * dy) / radius, _wrap(gh - sh)


def shortest_lengths(start, goal, radius: float, *, verify: bool = True) -> FloatArray:
    """The length of the shortest Reeds–Shepp path from each start to each goal (broadcast arrays of x, y, heading), m.

    Parameters
    ----------
    start, goal : tuple of array_like
        (x, y, heading) of the rear-axle midpoint, m and radians; broadcast together.
    radius : float
        Turning radius R > 0, m.
    verify : bool
        Drive every candidate to check that it ends on the goal (False: trust the formulae, about a third
        faster; for a search heuristic, where a slip would only mislead).
    """
    x, y, phi = np.broadcast_arrays(*_relative(start, goal, radius))
    shape = x.shape
    x, y, phi = (np.array(a, dtype=float).ravel() for a in (x, y, phi))
    best = np.full(x.shape, np.inf)
    for _, lengths, ok in _all_words(x, y, phi, verify):
        total = np.where(ok, np.abs(lengths).sum(axis=-1), np.inf).min(axis=0)
        best = np.minimum(best, total)
    best = best.reshape(shape)
    return best * radius


@dataclass(frozen=True)
class ReedsSheppPath:
    """One Reeds–Shepp path: its pieces as (letter, signed length in metres), in driving order.

    Attributes
    ----------
    pieces : tuple of (str, float)
        ``L``/``S``/``R`` and the signed length (positive forwards, negative in reverse), m.
    radius : float
        The turning radius of the arcs, m.
    """

    pieces: tuple[tuple[str, float], ...]
    radius: float

    @property
    def length(self) -> float:
        """The distance driven, m."""
        return float(sum(abs(s) for _, s in self.pieces))

    @property
    def gears(self) -> tuple[int, ...]:
        """+1/−1 for each piece driven (pieces of zero length left out)."""
        return tuple(1 if s > 0 else -1 for _, s in self.pieces if s != 0.0)

    @property
    def moves(self) -> int:
        """Drives between changes of gear (1 for a path without a cusp)."""
        g = self.gears
        return 0 if not g else 1 + sum(1 for a, b in zip(g, g[1:]) if a != b)

    def curvatures(self) -> tuple[float, ...]:
        """dθ/ds per unit of signed distance of each piece, 1/m: +1/R for ``L``, −1/R for ``R``, 0 for ``S``."""
        return tuple({"L": 1.0, "S": 0.0, "R": -1.0}[letter] / self.radius for letter, _ in self.pieces)


def candidates(start: tuple[float, float, float], goal: tuple[float, float, float], radius: float,
               *, min_piece: float = 1e-9) -> list[ReedsSheppPath]:
    """Every Reeds–Shepp word that joins ``start`` to ``goal`` (poses (x, y, heading), m and radians), shortest first.

    Pieces shorter than ``min_piece`` (m) are dropped. Duplicate paths (the same pieces from two words) are
    kept once.
    """
    if not radius > 0.0 or not math.isfinite(radius):
        raise ValueError(f"radius must be a positive finite number, got {radius!r}")
    x, y, phi = (np.atleast_1d(np.asarray(a, dtype=float)).ravel()[:1] for a in _relative(start, goal, radius))
    found: dict[tuple, ReedsSheppPath] = {}
    for words, lengths, ok in _all_words(x, y, phi):
        for letters, row, good in zip(words, lengths[:, 0], ok[:, 0]):
            if not good:
                continue
            pieces = tuple((letter, float(t) * radius) for letter, t in zip(letters, row)
                           if abs(float(t)) * radius > min_piece)
            key = tuple((letter, round(t, 9)) for letter, t in pieces)
            if key not in found:
                found[key] = ReedsSheppPath(pieces, float(radius))
    return sorted(found.values(), key=lambda p: p.length)


def candidates_many(starts, goal: tuple[float, float, float], radius, *, min_piece: float = 1e-9,
                    best: int = 8, split: int | None = None) -> list[list[ReedsSheppPath]]:
    """:func:`candidates` from each of many starts (arrays x, y, heading) to one goal, the ``best`` shortest of
    each, shortest first: all the words solved in one vectorised pass, only the chosen made into paths.

    ``radius`` may be two radii with ``split``: the first ``split`` starts use the first, the rest the second
    (one pass for both).
    """
    radii = np.atleast_1d(np.asarray(radius, dtype=float))
    if not np.all(radii > 0.0) or not np.all(np.isfinite(radii)):
        raise ValueError(f"radius must be a positive finite number, got {radius!r}")
    n = np.size(np.atleast_1d(np.asarray(starts[0])))
    per = np.full(n, radii[0]) if radii.size == 1 else np.where(np.arange(n) < split, radii[0], radii[1])
    x, y, phi = (np.atleast_1d(np.asarray(a, dtype=float)).ravel() for a in _relative(starts, goal, per))
    words: list[str] = []
    pieces: list[FloatArray] = []
    totals: list[FloatArray] = []
    for image_words, lengths, ok in _all_words(x, y, phi):
        for k, letters in enumerate(image_words):
            words.append(letters)
            pieces.append(lengths[k])
            totals.append(np.where(ok[k], np.abs(lengths[k]).sum(axis=-1), np.inf))
    table = np.stack(totals, axis=1)  # (n, words)
    order = np.argsort(table, axis=1, kind="stable")
    out: list[list[ReedsSheppPath]] = []
    for i in range(x.size):
        found: dict[tuple, ReedsSheppPath] = {}
        for w in order[i]:
            if not np.isfinite(table[i, w]) or len(found) >= best:
                break
            r = float(per[i])
            made = tuple((letter, float(t) * r) for letter, t in zip(words[w], pieces[w][i]) if abs(float(t)) * r > min_piece)
            key = tuple((letter, round(t, 9)) for letter, t in made)
            if key not in found:
                found[key] = ReedsSheppPath(made, r)
        out.append(list(found.values()))
    return out


def shortest(start: tuple[float, float, float], goal: tuple[float, float, float], radius: float) -> ReedsSheppPath:
    """The shortest Reeds–Shepp path from ``start`` to ``goal`` (see :func:`candidates`)."""
    return candidates(start, goal, radius)[0]

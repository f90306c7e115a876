"""Continuous steering within every move: the searched path made drivable without stopping to steer.

A searched path (:mod:`ffplan.scenes.search`) is a chain of arcs whose steering
φ jumps where two of them meet; the vehicle could drive it only by stopping at
every joint. Only a change of gear stops the vehicle anyway (the speed passes
through zero), so within each *move* (the driving between two changes of gear)
the steering must be continuous. Per move, from its start pose A to its end
pose B:

1. The steering profile φ(s) along the distance driven s is the searched
   one, a step function, averaged over a window of length w (a moving
   average: |φ| stays within φmax, as every average of values within it does,
   and |dφ/ds| ≤ Δφ/w, so w = Δφ/σ keeps the bound σ of the fitted curves
   wherever that is possible).
2. The path of that profile (the kinematic model, θ' = tan φ / L per metre of
   signed travel) ends near but not on B: a correction δφ(s) = h(s)·p(s/S),
   h the headroom φmax − |φ| left by the average and p a quartic, is solved
   by Gauss–Newton so that it ends on B (position and heading).
3. The profile becomes legs (:class:`~ffplan.route.Leg`): where it is
   constant, exact arcs (:class:`~ffplan.manoeuvres.tight.Arc`) and straights;
   where it varies, pieces of at most ``piece`` m, each the quintic of
   eq. 9-10 in its chord frame (:func:`~ffplan.manoeuvres.connect.quintic_through`)
   matching position, heading and curvature at both ends (eq. 6), so the
   path is C² and the steering continuous. Every leg has exact derivatives,
   so trajectory, CSV and pictures work as for the street manoeuvres.

Whether the legs keep |φ| ≤ φmax and the clearance is checked afterwards
(:mod:`ffplan.scenes.plan`); a move that fails is smoothed again over a
shorter window (a smaller departure from the searched path), down to
:data:`SHORTEST_WINDOW`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ffplan.manoeuvres.connect import quintic_through
from ffplan.manoeuvres.tight import Arc
from ffplan.route import Leg, Straight, wrap_angle
from ffplan.scenes.search import Segment, advance

__all__ = ["Move", "moves_of", "smooth_move", "SHORTEST_SHRINK"]

FloatArray = NDArray[np.float64]

#: The shortest ramps tried, as a fraction of those σ allows.
SHORTEST_SHRINK = 1.0 / 64.0
#: Spacing of the steering profile's samples, m.
_DS = 0.005
#: The largest sweep of one arc leg (tight.Arc needs < 90°).
_MAX_SWEEP = math.radians(60.0)


@dataclass(frozen=True)
class Move:
    """One move of a searched path: its segments (one gear), start pose and end pose (x, y, heading)."""

    gear: int
    segments: tuple[Segment, ...]
    start: tuple[float, float, float]
    end: tuple[float, float, float]

    @property
    def length(self) -> float:
        return float(sum(s.length for s in self.segments))


def _end_of(pose, seg: Segment):
    if seg.constant:
        x, y, h = advance(pose[0], pose[1], pose[2], seg.gear, float(seg.k), seg.length)
        return float(x), float(y), float(h)
    from ffplan.scenes.search import segment_poses

    _, _, _, end = segment_poses(pose[0], pose[1], pose[2], [seg], seg.length)
    return end


def moves_of(segments: list[Segment], start, goal) -> list[Move]:
    """The moves of a searched path (consecutive segments in one gear), with exact end poses; the last ends on
    ``goal``."""
    moves: list[Move] = []
    pose = tuple(float(v) for v in start)
    group: list[Segment] = []
    first = pose
    for seg in segments:
        if seg.length <= 0.0:
            continue
        if group and seg.gear != group[0].gear:
            moves.append(Move(group[0].gear, tuple(group), first, pose))
            group, first = [], pose
        group.append(seg)
        pose = _end_of(pose, seg)
    if group:
        moves.append(Move(group[0].gear, tuple(group), first, pose))
    if moves:
        last = moves[-1]
        moves[-1] = Move(last.gear, last.segments, last.start, tuple(float(v) for v in goal))
    return moves


def _profile(move: Move, wheelbase: float) -> tuple[FloatArray, FloatArray]:
    """The searched steering φ(s) of a move on a uniform grid of about :data:`_DS`: (s, φ)."""
    total = move.length
    n = max(2, int(math.ceil(total / _DS)) + 1)
    s = np.linspace(0.0, total, n)
    phi = np.empty(n)
    start = 0.0
    for seg in move.segments:
        end = start + seg.length
        inside = (s >= start - 1e-12) & (s <= end + 1e-12)
        if seg.constant:
            phi[inside] = math.atan(wheelbase * float(seg.k))
        else:
            k = np.asarray(seg.k, dtype=float)
            phi[inside] = np.arctan(wheelbase * np.interp(s[inside] - start, np.linspace(0.0, seg.length, k.size), k))
        start = end
    return s, phi


def _ramps(s: FloatArray, phi: FloatArray, move: Move, sigma: float, shrink: float) -> FloatArray:
    """The profile with each steering jump replaced by a linear ramp centred on it.

    At the joint of two segments with steering φa and φb the ramp is |φb − φa|/σ long (the steering then
    changes at the gradient bound σ), but no longer than either segment (two ramps never overlap), times
    ``shrink``; inside it φ runs linearly between the profile's values at its ends.
    """
    out = phi.copy()
    lengths = [seg.length for seg in move.segments]
    joints = np.cumsum(lengths)[:-1]
    ds = s[1] - s[0] if s.size > 1 else 1.0
    for j, at in enumerate(joints):
        i = int(round(at / ds))
        before, after = phi[max(i - 1, 0)], phi[min(i + 1, phi.size - 1)]
        jump = abs(after - before)
        if jump <= 1e-12:
            continue
        width = min(jump / sigma if sigma > 0 else math.inf, lengths[j], lengths[j + 1]) * shrink
        half = max(1, int(round(0.5 * width / ds)))
        lo, hi = max(i - half, 0), min(i + half, phi.size - 1)
        if hi - lo < 2:
            continue
        out[lo:hi + 1] = np.linspace(phi[lo], phi[hi], hi - lo + 1)
    return out


def _integrate(s: FloatArray, phi: FloatArray, pose, gear: int, wheelbase: float):
    """Poses along the profile from ``pose``: θ by the trapezoidal rule, positions by the chords of each step."""
    k = np.tan(phi) / wheelbase
    ds = np.diff(s)
    dtheta = gear * 0.5 * (k[1:] + k[:-1]) * ds
    theta = pose[2] + np.concatenate([[0.0], np.cumsum(dtheta)])
    mid = theta[:-1] + 0.5 * dtheta
    chord = gear * ds * np.sinc(0.5 * dtheta / math.pi)
    x = pose[0] + np.concatenate([[0.0], np.cumsum(chord * np.cos(mid))])
    y = pose[1] + np.concatenate([[0.0], np.cumsum(chord * np.sin(mid))])
    return x, y, theta


def _correct(s: FloatArray, phi: FloatArray, move: Move, wheelbase: float, limit: float,
             iterations: int = 24) -> tuple[FloatArray, FloatArray] | None:
    """(s, φ + δφ) ending on the move's end pose (module docstring, step 2), or None when it cannot be reached.

    The unknowns are the correction's five coefficients and a stretch 1 + λ of the whole move (cutting a
    corner shortens the path, which no change of steering alone makes up). Newton's method, the step halved
    until the miss shrinks, with the exact linearisation of the end pose in the coefficients: a change δk of
    the curvature over ds at s turns the rest of the path about (x(s), y(s)), so δθ_end = g∫δk ds,
    δx_end = −g∫δk (y_end − y) ds, δy_end = g∫δk (x_end − x) ds (g the gear), and δk = δφ / (L cos²φ);
    the stretch's column by a difference.
    """
    total = s[-1]
    if total <= 0.0:
        return None
    u = s / total
    headroom = np.maximum(limit - np.abs(phi), 0.0)
    basis = headroom[None, :] * np.stack([u**j for j in range(5)])  # (5, n)
    target = np.array(move.end, dtype=float)
    scale = max(total, 1.0)  # heading errors weighed as the lateral error they make over the move
    half_ends = np.ones(s.size)
    half_ends[0] = half_ends[-1] = 0.5

    def evaluate(a: FloatArray):
        raw = phi + a[:5] @ basis
        p = np.clip(raw, -limit, limit)
        stretched = s * (1.0 + a[5])
        x, y, th = _integrate(stretched, p, move.start, move.gear, wheelbase)
        r = np.array([x[-1] - target[0], y[-1] - target[1], float(wrap_angle(th[-1] - target[2])) * scale])
        return p, raw, stretched, x, y, r

    a = np.zeros(6)
    p, raw, stretched, x, y, r = evaluate(a)
    for _ in range(iterations):
        if abs(r[0]) < 1e-10 and abs(r[1]) < 1e-10 and abs(r[2]) < 1e-11 * scale:
            return stretched, p
        free = np.abs(raw) < limit  # where the clip holds φ, a change of the correction changes nothing
        ds = (stretched[1] - stretched[0]) * half_ends
        dk = move.gear * ds * free / (wheelbase * np.cos(p) ** 2)  # ∂(g·k·ds)/∂φ at each sample
        rows = np.stack([-(y[-1] - y), x[-1] - x, scale * np.ones_like(x)]) * dk[None, :]  # (3, n)
        jac = np.empty((3, 6))
        jac[:, :5] = rows @ basis.T
        bump = np.zeros(6)
        bump[5] = 1e-7
        jac[:, 5] = (evaluate(a + bump)[5] - r) / 1e-7
        try:
            delta = -np.linalg.lstsq(jac, r, rcond=None)[0]
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(delta)):
            return None
        norm = float(np.linalg.norm(r))
        for _ in range(12):  # halve the step until the miss shrinks
            trial = evaluate(a + delta)
            if float(np.linalg.norm(trial[5])) < norm:
                break
            delta = 0.5 * delta
        else:
            return None
        a = a + delta
        p, raw, stretched, x, y, r = trial
    if math.hypot(r[0], r[1]) > 1e-7 or abs(r[2]) > 1e-8 * scale:
        return None
    return stretched, p


def _quintic_leg(p0, p1, kappa0: float, kappa1: float, gear: int, label: str) -> Leg | None:
    """The quintic of eq. 9-10 from pose p0 to p1 (x, y, heading of the front) matching the curvatures along
    the travel at both ends (eq. 6: y'' = κ / cos³ψ), in the chord frame; None if a travel direction is 80°
    or more from the chord."""
    dx, dy = p1[0] - p0[0], p1[1] - p0[1]
    chord = math.hypot(dx, dy)
    if chord < 1e-9:
        return None
    angle = math.atan2(dy, dx)
    turn = 0.0 if gear > 0 else math.pi
    psi0 = float(wrap_angle(p0[2] + turn - angle))
    psi1 = float(wrap_angle(p1[2] + turn - angle))
    if max(abs(psi0), abs(psi1)) > math.radians(80.0):
        return None
    shape = quintic_through(chord, 0.0, 0.0, math.tan(psi0), math.tan(psi1), kappa0 / math.cos(psi0) ** 3,
                            kappa1 / math.cos(psi1) ** 3)
    return Leg(shape, origin=(float(p0[0]), float(p0[1])), angle=angle, reverse=gear < 0, label=label)


def _constant_legs(pose, gear: int, kappa: float, length: float, label: str) -> list[Leg]:
    """Exact legs for driving ``length`` at constant curvature ``kappa`` along the travel: a straight, or arcs."""
    x, y, h = pose
    travel = h + (0.0 if gear > 0 else math.pi)
    if abs(kappa) < 1e-12:
        return [Leg(Straight(length), origin=(x, y), angle=travel, reverse=gear < 0, label=label)]
    radius = 1.0 / abs(kappa)
    total = length / radius
    pieces = max(1, int(math.ceil(total / _MAX_SWEEP - 1e-12)))
    legs = []
    for _ in range(pieces):
        leg = Leg(Arc(radius, total / pieces, 1 if kappa > 0 else -1), origin=(x, y), angle=travel,
                  reverse=gear < 0, label=label)
        legs.append(leg)
        end = leg.end_pose
        x, y = end.x, end.y
        travel = end.heading + (0.0 if gear > 0 else math.pi)
    return legs


def smooth_move(move: Move, wheelbase: float, max_steer: float, sigma: float, shrink: float = 1.0, *, label: str,
                piece: float = 1.0) -> list[Leg] | None:
    """The legs of one move with continuous steering (module docstring); None when the move cannot be made so.

    Parameters
    ----------
    move : Move
    wheelbase : float
        L, m.
    max_steer : float
        φmax, radians.
    sigma : float
        The steering-gradient bound σ the ramps keep where the segments are long enough, rad/m.
    shrink : float
        The ramps' length as a fraction of that (the smoothing tried again with less departure from the
        searched path).
    label : str
        The legs' label ("move 2 reverse").
    piece : float
        The longest quintic piece, m.
    """
    segs = move.segments
    if all(s.constant for s in segs) and len({float(s.k) for s in segs}) == 1:
        kappa = move.gear * float(segs[0].k)
        legs = _constant_legs(move.start, move.gear, kappa, move.length, label)
        return _close_on(legs, move, wheelbase, label)
    s, phi = _profile(move, wheelbase)
    phi = np.clip(phi, -max_steer, max_steer)
    averaged = _ramps(s, phi, move, sigma, shrink)
    found = _correct(s, averaged, move, wheelbase, max_steer)
    if found is None:
        return None
    s, corrected = found
    x, y, theta = _integrate(s, corrected, move.start, move.gear, wheelbase)
    kappa = move.gear * np.tan(corrected) / wheelbase  # along the travel
    return _legs_along(s, corrected, x, y, theta, kappa, move, wheelbase, max_steer, label, piece)


def _peak_kappa(leg: Leg) -> float:
    """The largest |curvature| of a leg's shape over 65 samples, 1/m."""
    xf = np.linspace(leg.shape.x_start, leg.shape.x_end, 65)
    d1, d2 = leg.shape.dy(xf), leg.shape.d2y(xf)
    return float(np.max(np.abs(d2) / (1.0 + d1 * d1) ** 1.5))


def _legs_along(s, phi, x, y, theta, kappa, move: Move, wheelbase: float, max_steer: float, label: str,
                piece: float) -> list[Leg] | None:
    """Legs following the profile: exact arcs where φ is constant over at least 5 cm, quintic pieces elsewhere
    (halved where one would steer beyond φmax)."""
    n = s.size
    flat = np.abs(np.diff(phi)) <= 1e-12
    runs: list[tuple[int, int, str]] = []
    i = 0
    while i < n - 1:
        j = i
        while j < n - 1 and flat[j] == flat[i]:
            j += 1
        kind = "flat" if flat[i] and s[j] - s[i] >= 0.05 else "vary"
        if runs and runs[-1][2] == kind:
            runs[-1] = (runs[-1][0], j, kind)
        else:
            runs.append((i, j, kind))
        i = j
    kappa_max = math.tan(max_steer) / wheelbase * (1.0 + 1e-9)
    legs: list[Leg] = []
    pose = move.start

    def fit(m0: int, m1: int, last: bool, depth: int = 0) -> bool:
        nonlocal pose
        p1 = move.end if last else (x[m1], y[m1], theta[m1])
        leg = _quintic_leg(pose, p1, float(kappa[m0]), float(kappa[m1]), move.gear, label)
        if leg is not None and _peak_kappa(leg) <= kappa_max:
            legs.append(leg)
            end = leg.end_pose
            pose = (end.x, end.y, end.heading)
            return True
        if m1 - m0 < 4 or depth > 8:
            return False
        mid = (m0 + m1) // 2
        return fit(m0, mid, False, depth + 1) and fit(mid, m1, last, depth + 1)

    for number, (a, b, kind) in enumerate(runs):
        last = number == len(runs) - 1
        if kind == "flat":
            part = _constant_legs(pose, move.gear, float(kappa[a]), float(s[b] - s[a]), label)
            legs.extend(part)
            end = part[-1].end_pose
            pose = (end.x, end.y, end.heading)
            continue
        count = max(1, int(math.ceil((s[b] - s[a]) / piece - 1e-9)))
        marks = np.unique(np.linspace(a, b, count + 1).round().astype(int))
        for m0, m1 in zip(marks[:-1], marks[1:]):
            if not fit(int(m0), int(m1), last and m1 == b):
                return None
    return _close_on(legs, move, wheelbase, label)


def _close_on(legs: list[Leg], move: Move, wheelbase: float, label: str) -> list[Leg] | None:
    """The legs, checked to end on the move's end pose (to 1e-6 m and 1e-6 rad); None if they do not."""
    if not legs:
        return None
    end = legs[-1].end_pose
    miss = math.hypot(end.x - move.end[0], end.y - move.end[1])
    turn = abs(float(wrap_angle(end.heading - move.end[2])))
    if miss > 1e-6 or turn > 1e-6:
        return None
    return legs

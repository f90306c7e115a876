"""Continuous steering within every move: the searched path made drivable without stopping to steer.

A searched path (:mod:`ffplan.scenes.search`) is a chain of arcs whose steering
φ jumps where two of them meet; the vehicle could drive it only by stopping at
every joint. Only a change of gear stops the vehicle anyway (the speed passes
through zero), so within each *move* (the driving between two changes of gear)
the steering must be continuous. Per move, from its start pose A to its end
pose B:

1. The steering profile φ(s) along the distance driven s is the searched
   one, a step function, with every jump replaced by a linear ramp centred
   on the joint: a blend of the two pieces' steering, so |φ| stays within
   φmax, and |dφ/ds| = Δφ/w, so a ramp w = Δφ/σ long keeps the bound σ of
   the fitted curves wherever the pieces are long enough (and the room the
   search kept allows: a ramp moves the path sideways by about Δκ·w²/24).
2. The path of that profile (the kinematic model, θ' = tan φ / L per metre of
   signed travel) ends near but not on B. Newton's method moves it onto B
   (position and heading): the unknowns are the pieces' lengths (the joints
   slide along the path, the ramps with them) and, where those are not
   enough, a correction δφ(s) = h(s)·p(s/S), h the headroom φmax − |φ| and p
   a quadratic.
3. The profile becomes legs (:class:`~ffplan.route.Leg`): where it is
   constant, exact arcs (:class:`~ffplan.manoeuvres.tight.Arc`) and straights;
   where it varies, pieces of at most ``piece`` m, each the quintic of
   eq. 9-10 in its chord frame (:func:`~ffplan.manoeuvres.connect.quintic_through`)
   matching position, heading and curvature at both ends (eq. 6), so the
   path is C² and the steering continuous. Every leg has exact derivatives,
   so trajectory, CSV and pictures work as for the street manoeuvres.

Whether the legs keep |φ| ≤ φmax and the clearance is checked afterwards
(:mod:`ffplan.scenes.plan`); a move that fails is smoothed again with shorter
ramps (a smaller departure from the searched path), :data:`SHRINKS`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ffplan.manoeuvres.connect import quintic_through
from ffplan.manoeuvres.tight import Arc
from ffplan.route import Leg, Straight, wrap_angle
from ffplan.scenes.search import Segment

__all__ = ["Move", "moves_of", "smooth_move", "SHRINKS"]

FloatArray = NDArray[np.float64]

#: The ramps tried, as fractions of the longest allowed: a failed smoothing is tried again closer to the search.
SHRINKS = (1.0, 0.35, 0.12, 0.04)
#: Spacing of the steering profile's samples, m.
_DS = 0.01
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
        pose = seg.end_from(*pose)
    if group:
        moves.append(Move(group[0].gear, tuple(group), first, pose))
    if moves:
        last = moves[-1]
        moves[-1] = Move(last.gear, last.segments, last.start, tuple(float(v) for v in goal))
    return moves


def _merged(move: Move) -> list[Segment]:
    """The move's segments with neighbours of the same constant steering joined."""
    out: list[Segment] = []
    for seg in move.segments:
        if out and out[-1].constant and seg.constant and float(out[-1].k) == float(seg.k):
            out[-1] = Segment(seg.gear, out[-1].length + seg.length, seg.k)
        else:
            out.append(seg)
    return out


class _Profile:
    """The ramped steering profile of a move as a function of its pieces' lengths (module docstring, step 1).

    φ(s) = φ_0(s) + Σ_j r_j(s)·(φ_{j+1}(s − S_j) − φ_j(s − S_{j−1})), where φ_i is piece i's steering along
    it (held beyond its ends), S_j the joints and r_j the unit ramp of width w_j centred on S_j; between the
    ramps it telescopes to the piece's own steering.
    """

    def __init__(self, segments: list[Segment], wheelbase: float, widths: list[float], samples: int) -> None:
        self.wheelbase = wheelbase
        self.widths = np.asarray(widths, dtype=float)
        self.samples = samples
        self.pieces = []
        for seg in segments:
            if seg.constant:
                self.pieces.append((None, math.atan(wheelbase * float(seg.k))))
            else:
                k = np.asarray(seg.k, dtype=float)
                self.pieces.append((seg.length, np.arctan(wheelbase * k)))

    def _piece(self, i: int, local: FloatArray) -> FloatArray:
        span, values = self.pieces[i]
        if span is None:
            return np.full(local.size, values)
        return np.interp(local, np.linspace(0.0, span, values.size), values)

    def __call__(self, lengths: FloatArray, widths: FloatArray | None = None) -> tuple[FloatArray, FloatArray]:
        """(s, φ) for pieces of the given lengths (and ramps of the given widths), on :attr:`samples` points."""
        widths = self.widths if widths is None else widths
        joints = np.cumsum(lengths)
        s = np.linspace(0.0, joints[-1], self.samples)
        starts = np.concatenate([[0.0], joints[:-1]])
        phi = self._piece(0, s - starts[0])
        for j in range(len(lengths) - 1):
            w = max(widths[j], 1e-9)
            r = np.clip((s - (joints[j] - 0.5 * w)) / w, 0.0, 1.0)
            phi = phi + r * (self._piece(j + 1, s - starts[j + 1]) - self._piece(j, s - starts[j]))
        return s, phi


    def width_derivatives(self, lengths: FloatArray, widths: FloatArray, s: FloatArray,
                          joints_wanted: NDArray[np.int_]) -> list[FloatArray]:
        """∂φ/∂w_j along s for each wanted joint j: −(s − S_j)/w² · (φ_{j+1} − φ_j) inside its ramp, 0 outside."""
        joints = np.cumsum(lengths)
        starts = np.concatenate([[0.0], joints[:-1]])
        out = []
        for j in joints_wanted:
            w = max(widths[j], 1e-9)
            t = s - joints[j]
            inside = np.abs(t) < 0.5 * w
            d = np.zeros(s.size)
            if inside.any():
                diff = self._piece(j + 1, s[inside] - starts[j + 1]) - self._piece(j, s[inside] - starts[j])
                d[inside] = -t[inside] / (w * w) * diff
            out.append(d)
        return out


def _widths(segments: list[Segment], wheelbase: float, sigma: float, shrink: float, deviation: float) -> list[float]:
    """Each joint's ramp: |Δφ|/σ, no longer than either piece nor than √(24·deviation/Δκ), times ``shrink``."""
    out = []
    for a, b in zip(segments, segments[1:]):
        ka = float(np.atleast_1d(np.asarray(a.k, dtype=float))[-1])
        kb = float(np.atleast_1d(np.asarray(b.k, dtype=float))[0])
        jump = abs(math.atan(wheelbase * kb) - math.atan(wheelbase * ka))
        dk = abs(kb - ka)
        fits = math.sqrt(24.0 * deviation / dk) if dk > 0 and deviation > 0 else math.inf
        width = min(jump / sigma if sigma > 0 else math.inf, a.length, b.length, fits) * shrink
        out.append(width if jump > 1e-12 else 0.0)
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


def _correct(profile: _Profile, lengths0: FloatArray, move: Move, limit: float,
             iterations: int = 30) -> tuple[FloatArray, FloatArray] | None:
    """(s, φ) of a profile that ends on the move's end pose (module docstring, step 2), or None.

    The unknowns: the pieces' lengths and the ramps' widths (a wider ramp cuts its corner more), then
    (tried only when those cannot) three coefficients of the headroom correction. Newton's method, the step
    halved until the miss shrinks; the miss is position and heading (weighed as the sideways error it makes
    over the move). The Jacobian is the linearisation of the end pose: a change δφ of the steering over ds
    at s turns the rest of the path about (x(s), y(s)) by δθ = g·δφ·ds / (L cos²φ) (g the gear); a piece
    lengthened by δ inserts δ of its own steering at its middle, moving the rest by g·δ along the heading
    there and turning it by g·k·δ.
    """
    target = np.array(move.end, dtype=float)
    wheelbase = profile.wheelbase
    gear = move.gear
    total = float(lengths0.sum())
    scale = max(total, 1.0)
    sliding = np.array([i for i, (span, _) in enumerate(profile.pieces) if span is None], dtype=np.int64)
    n_len = sliding.size  # the constant pieces' lengths are unknowns (a curve keeps its own)
    widths0 = profile.widths
    ramped = np.flatnonzero(widths0 > 0.0)  # joints with a jump: their widths are unknowns
    n_wid = ramped.size

    def evaluate(unknowns: FloatArray, with_basis: bool):
        lengths = lengths0.copy()
        lengths[sliding] += unknowns[:n_len]
        widths = widths0.copy()
        widths[ramped] += unknowns[n_len:n_len + n_wid]
        if np.any(lengths <= 1e-4) or np.any(widths[ramped] <= 1e-4):
            return None
        s, phi = profile(lengths, widths)
        head = basis = None
        free = np.ones(s.size, dtype=bool)
        if with_basis:
            u = s / s[-1]
            head = np.maximum(limit - np.abs(phi), 0.0)
            a = unknowns[n_len + n_wid:]
            raw = phi + head * (a[0] + a[1] * u + a[2] * u * u)
            free = np.abs(raw) < limit
            phi = np.clip(raw, -limit, limit)
            basis = head[None, :] * np.stack([np.ones_like(u), u, u * u])
        x, y, th = _integrate(s, phi, move.start, gear, wheelbase)
        r = np.array([x[-1] - target[0], y[-1] - target[1], float(wrap_angle(th[-1] - target[2])) * scale])
        return dict(r=r, s=s, phi=phi, x=x, y=y, th=th, lengths=lengths, widths=widths, basis=basis, free=free)

    def jacobian(e, with_basis: bool) -> FloatArray:
        s, phi, x, y, th = e["s"], e["phi"], e["x"], e["y"], e["th"]
        ds = s[1] - s[0]
        weights = np.full(s.size, ds)
        weights[0] = weights[-1] = 0.5 * ds
        rows = np.stack([-(y[-1] - y), x[-1] - x, np.full(s.size, scale)]) * (gear * weights * e["free"]
                                                                              / (wheelbase * np.cos(phi) ** 2))
        cols = []
        lengths = e["lengths"]
        middles = (np.cumsum(lengths) - 0.5 * lengths)[sliding]
        for m in np.clip(np.rint(middles / ds).astype(int), 0, s.size - 1):
            k = math.tan(phi[m]) / wheelbase
            cols.append([gear * math.cos(th[m]) - gear * k * (y[-1] - y[m]),
                         gear * math.sin(th[m]) + gear * k * (x[-1] - x[m]), scale * gear * k])
        for d in profile.width_derivatives(lengths, e["widths"], s, ramped):
            cols.append(rows @ d)
        if with_basis:
            for b in e["basis"]:
                cols.append(rows @ b)
        return np.array(cols, dtype=float).T

    for with_basis in (False, True):
        unknowns = np.zeros(n_len + n_wid + (3 if with_basis else 0))
        e = evaluate(unknowns, with_basis)
        if e is None:
            continue
        damping = 1e-9
        slow = 0
        for _ in range(iterations):
            r = e["r"]
            if abs(r[0]) < 1e-9 and abs(r[1]) < 1e-9 and abs(r[2]) < 1e-9 * scale:
                return e["s"], e["phi"]
            jac = jacobian(e, with_basis)
            normal = jac.T @ jac
            norm = float(np.linalg.norm(r))
            trial = None
            for _ in range(10):  # Levenberg–Marquardt: damp the step until the miss shrinks
                try:
                    delta = -np.linalg.solve(normal + damping * (np.trace(normal) + 1e-12) * np.eye(unknowns.size),
                                             jac.T @ r)
                except np.linalg.LinAlgError:
                    delta = None
                if delta is not None and np.all(np.isfinite(delta)):
                    trial = evaluate(unknowns + delta, with_basis)
                    if trial is not None and float(np.linalg.norm(trial["r"])) < norm:
                        break
                trial = None
                damping *= 10.0
            if trial is None:
                break
            damping = max(damping / 10.0, 1e-12)
            slow = slow + 1 if float(np.linalg.norm(trial["r"])) > 0.5 * norm else 0
            unknowns = unknowns + delta
            e = trial
            if slow >= 4:
                break
        r = e["r"]
        if math.hypot(r[0], r[1]) <= 1e-6 and abs(r[2]) <= 1e-7 * scale:
            return e["s"], e["phi"]
    return None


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
                deviation: float = math.inf, piece: float = 1.0) -> list[Leg] | None:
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
    deviation : float
        How far the ramps may move the path sideways, m (the room the search kept beyond the clearance).
    label : str
        The legs' label ("move 2 reverse").
    piece : float
        The longest quintic piece, m.
    """
    segs = _merged(move)
    if len(segs) == 1 and segs[0].constant:
        kappa = move.gear * float(segs[0].k)
        legs = _constant_legs(move.start, move.gear, kappa, move.length, label)
        return _close_on(legs, move, wheelbase, label)
    widths = _widths(segs, wheelbase, sigma, shrink, deviation)
    samples = max(2, int(math.ceil(move.length / _DS)) + 1)
    profile = _Profile(segs, wheelbase, widths, samples)
    found = _correct(profile, np.array([seg.length for seg in segs]), move, max_steer)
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

"""A pure-Python Reeds–Shepp shortest path, as the baseline of the batch benchmark (issue 5).

Issue 5 asks that a ``park`` row cost no more than one Reeds–Shepp path
computation in a pure-Python planner. To measure that on the same machine in
the same run, this is such a computation: the shortest path between two
poses for a car of minimum turning radius R that may reverse (Reeds and
Shepp 1990), over the CSC, CCC, CCCC, CCSC and CCSCC families with their
time-flip, reflection and backwards symmetries (the formulas of OMPL's
ReedsSheppStateSpace, written in plain ``math``), returning the length and
the word. No sampling of the path. Not part of ffplan.

:func:`check` integrates the chosen word from the start and confirms that it
ends on the goal, so the baseline is a correct planner, not a cheap imitation.
"""

from __future__ import annotations

import math
import random

PI = math.pi
TWO_PI = 2 * PI
ZERO = 10 * 2.220446049250313e-16


def _mod2pi(x: float) -> float:
    v = math.fmod(x, TWO_PI)
    if v < -PI:
        v += TWO_PI
    elif v > PI:
        v -= TWO_PI
    return v


def _polar(x: float, y: float) -> tuple[float, float]:
    return math.hypot(x, y), math.atan2(y, x)


def _tau_omega(u: float, v: float, xi: float, eta: float, phi: float) -> tuple[float, float]:
    delta = _mod2pi(u - v)
    a = math.sin(u) - math.sin(delta)
    b = math.cos(u) - math.cos(delta) - 1.0
    t1 = math.atan2(eta * a - xi * b, xi * a + eta * b)
    t2 = 2.0 * (math.cos(delta) - math.cos(v) - math.cos(u)) + 3.0
    tau = _mod2pi(t1 + PI) if t2 < 0 else _mod2pi(t1)
    return tau, _mod2pi(tau - u + v - phi)


# each base word: (x, y, phi) -> segment lengths or None; the letters of the word
def _lsl(x, y, phi):
    u, t = _polar(x - math.sin(phi), y - 1.0 + math.cos(phi))
    if t >= -ZERO:
        v = _mod2pi(phi - t)
        if v >= -ZERO:
            return (t, u, v)
    return None


def _lsr(x, y, phi):
    u1, t1 = _polar(x + math.sin(phi), y - 1.0 - math.cos(phi))
    u1 *= u1
    if u1 >= 4.0:
        u = math.sqrt(u1 - 4.0)
        theta = math.atan2(2.0, u)
        t = _mod2pi(t1 + theta)
        v = _mod2pi(t - phi)
        if t >= -ZERO and v >= -ZERO:
            return (t, u, v)
    return None


def _lrl(x, y, phi):
    xi, eta = x - math.sin(phi), y - 1.0 + math.cos(phi)
    u1, theta = _polar(xi, eta)
    if u1 <= 4.0:
        u = -2.0 * math.asin(0.25 * u1)
        t = _mod2pi(theta + 0.5 * u + PI)
        v = _mod2pi(phi - t + u)
        if t >= -ZERO and u <= ZERO:
            return (t, u, v)
    return None


def _lrlr_a(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho = 0.25 * (2.0 + math.sqrt(xi * xi + eta * eta))
    if rho <= 1.0:
        u = math.acos(rho)
        t, v = _tau_omega(u, -u, xi, eta, phi)
        if t >= -ZERO and v <= ZERO:
            return (t, u, -u, v)
    return None


def _lrlr_b(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho = (20.0 - xi * xi - eta * eta) / 16.0
    if 0.0 <= rho <= 1.0:
        u = -math.acos(rho)
        if u >= -0.5 * PI:
            t, v = _tau_omega(u, u, xi, eta, phi)
            if t >= -ZERO and v >= -ZERO:
                return (t, u, u, v)
    return None


def _lrsl(x, y, phi):
    xi, eta = x - math.sin(phi), y - 1.0 + math.cos(phi)
    rho, theta = _polar(xi, eta)
    if rho >= 2.0:
        r = math.sqrt(rho * rho - 4.0)
        u = 2.0 - r
        t = _mod2pi(theta + math.atan2(r, -2.0))
        v = _mod2pi(phi - 0.5 * PI - t)
        if t >= -ZERO and u <= ZERO and v <= ZERO:
            return (t, -0.5 * PI, u, v)
    return None


def _lrsr(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho, theta = _polar(-eta, xi)
    if rho >= 2.0:
        t = theta
        u = 2.0 - rho
        v = _mod2pi(t + 0.5 * PI - phi)
        if t >= -ZERO and u <= ZERO and v <= ZERO:
            return (t, -0.5 * PI, u, v)
    return None


def _lrslr(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1.0 - math.cos(phi)
    rho, _ = _polar(xi, eta)
    if rho >= 2.0:
        u = 4.0 - math.sqrt(rho * rho - 4.0)
        if u <= ZERO:
            t = _mod2pi(math.atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta))
            v = _mod2pi(t - phi)
            if t >= -ZERO and v >= -ZERO:
                return (t, -0.5 * PI, u, -0.5 * PI, v)
    return None


_BASE = [  # word function, letters, and whether the backwards (reversed) variant is a distinct family
    (_lsl, "LSL", False), (_lsr, "LSR", False), (_lrl, "LRL", True), (_lrlr_a, "LRLR", False),
    (_lrlr_b, "LRLR", False), (_lrsl, "LRSL", True), (_lrsr, "LRSR", True), (_lrslr, "LRSLR", False),
]
_SWAP = str.maketrans("LR", "RL")


def shortest_unit(x: float, y: float, phi: float) -> tuple[float, str, tuple[float, ...]]:
    """Shortest path from (0, 0, 0) to (x, y, phi) with unit radius: (length, letters, signed lengths)."""
    best = (math.inf, "", ())
    cos_p, sin_p = math.cos(phi), math.sin(phi)
    xb, yb = x * cos_p + y * sin_p, x * sin_p - y * cos_p
    for word, letters, backwards in _BASE:
        for reverse in ((False, True) if backwards else (False,)):
            bx, by = (xb, yb) if reverse else (x, y)
            for flip, reflect in ((False, False), (True, False), (False, True), (True, True)):
                qx = -bx if flip else bx
                qy = -by if reflect else by
                qphi = -phi if flip != reflect else phi
                found = word(qx, qy, qphi)
                if found is None:
                    continue
                length = sum(abs(s) for s in found)
                if length < best[0]:
                    lengths = tuple(-s for s in found) if flip else found
                    names = letters.translate(_SWAP) if reflect else letters
                    if reverse:
                        lengths, names = lengths[::-1], names[::-1]
                    best = (length, names, lengths)
    return best


def shortest(start: tuple[float, float, float], goal: tuple[float, float, float], radius: float):
    """Shortest Reeds–Shepp path between poses (x, y, heading) for turning radius ``radius``: (length, word)."""
    dx, dy = goal[0] - start[0], goal[1] - start[1]
    c, s = math.cos(start[2]), math.sin(start[2])
    x, y = (c * dx + s * dy) / radius, (-s * dx + c * dy) / radius
    length, word, _ = shortest_unit(x, y, goal[2] - start[2])
    return length * radius, word


def _drive(letters: str, lengths: tuple[float, ...]) -> tuple[float, float, float]:
    x = y = theta = 0.0
    for letter, s in zip(letters, lengths):
        if letter == "S":
            x, y = x + s * math.cos(theta), y + s * math.sin(theta)
        elif letter == "L":
            x, y, theta = x + math.sin(theta + s) - math.sin(theta), y - math.cos(theta + s) + math.cos(theta), theta + s
        else:
            x, y, theta = x - math.sin(theta - s) + math.sin(theta), y + math.cos(theta - s) - math.cos(theta), theta - s
    return x, y, theta


def check(samples: int = 2000, seed: int = 1) -> float:
    """Largest distance between the goal and the end of the chosen word, over random goals (≈ 1e-12 if right)."""
    rng = random.Random(seed)
    worst = 0.0
    for _ in range(samples):
        x, y, phi = rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-PI, PI)
        length, letters, lengths = shortest_unit(x, y, phi)
        if not letters:
            return math.inf
        ex, ey, etheta = _drive(letters, lengths)
        worst = max(worst, math.hypot(ex - x, ey - y), abs(_mod2pi(etheta - phi)))
    return worst

"""Hybrid A* over (x, y, heading): the search that finds a drivable way through a scene.

Nodes are poses of the rear-axle midpoint reached by *primitives*: arcs of one
length at a few steering values (straight, half and full lock to either side)
in both gears, driven by the kinematic model ẋ = u cos θ, ẏ = u sin θ,
θ̇ = u tan φ / L (paper eq. 1-3) in closed form. A node is kept when every
sample of its primitive is free (:meth:`~ffplan.scenes.collision.Collision.free`,
exact) and it is the cheapest yet in its cell of (x, y, heading).

* Cost: the distance driven, reverse weighted by ``reverse_cost``, plus
  ``gear_cost`` per change of gear and small terms for steering and for
  changing it (smoother paths need less smoothing).
* Heuristic: the larger of the obstacle-free Reeds–Shepp length to the goal
  (:mod:`ffplan.scenes.reeds_shepp`) and a 2-D distance around the obstacles
  (Dijkstra over a grid of the places the rear-axle midpoint can be, from the
  goal), weighted by ``greed`` (weighted A*: faster, at most that factor from
  the cheapest path the primitives can make).
* Analytic expansion: from promising nodes, the Reeds–Shepp paths to the goal
  and the fitted connect curve (the quintic of eq. 9-10 in the chord frame),
  checked for collisions; the first free one within the move limit ends the
  search.
* Batches: a few of the best nodes are expanded at once, all their primitives
  and samples in one numpy call (vectorised expansion and collision checks).

The search is complete only up to its resolution (cell sizes, primitive
length, steering values); :func:`search_schedule` runs several resolutions,
from coarse to fine, and both directions (from the start, and from the goal
with the kinematics reversed in time, which is exact for this model: the
path driven backwards with every gear flipped), interleaved, until one
answers or the time runs out.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass
from typing import Any, Callable

import numpy as np
from numpy.typing import NDArray

from ffplan.route import wrap_angle
from ffplan.scenes import reeds_shepp
from ffplan.scenes.collision import Collision

__all__ = ["Resolution", "Segment", "Solution", "Search", "resolutions", "search_schedule"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Resolution:
    """The resolution of one search.

    Attributes
    ----------
    cell : float
        Side of a position cell, m.
    headings : int
        Heading cells in a full turn.
    step : float
        Arc length of a primitive, m.
    steers : int
        Steering values on each side of straight (2: half and full lock).
    margin : float
        Kept beyond the clearance c while searching, m (room for the smoothing).
    check : float
        Collision samples along a primitive at most this far apart, m.
    """

    cell: float
    headings: int
    step: float
    steers: int
    margin: float
    check: float


def resolutions(vehicle_length: float) -> tuple[Resolution, ...]:
    """The schedule's resolutions, coarse to fine, scaled to the vehicle (a car of 4.7 m: 0.5 m cells first)."""
    k = min(3.0, max(0.3, vehicle_length / 4.7))
    return (
        Resolution(0.5 * k, 72, 0.9 * k, 2, 0.08 * k, 0.25 * k),
        Resolution(0.3 * k, 96, 0.5 * k, 2, 0.04 * k, 0.15 * k),
        Resolution(0.15 * k, 144, 0.25 * k, 3, 0.01, 0.08 * k),
    )


@dataclass(frozen=True)
class Segment:
    """A piece of a searched path: a constant-curvature arc (or straight), or a sampled curve.

    Attributes
    ----------
    gear : int
        +1 forwards, −1 in reverse.
    length : float
        Distance driven, m (> 0).
    k : float or ndarray
        dθ/ds per metre of signed travel (tan φ / L, + left), 1/m: a constant, or samples at equal
        spacing over the piece (first and last at its ends) for a curve.
    shift : (float, float, float) or None
        A curve's exact end pose in the frame of its start pose (forward, left, turn), where the samples
        of ``k`` only approximate it; None for an arc (its closed form is exact).
    """

    gear: int
    length: float
    k: Any
    shift: tuple[float, float, float] | None = None

    @property
    def constant(self) -> bool:
        return np.ndim(self.k) == 0

    def reversed(self) -> "Segment":
        """The same piece driven backwards in time: the other gear, the same curvature, in the reverse order."""
        if self.constant:
            return Segment(-self.gear, self.length, self.k)
        shift = None
        if self.shift is not None:
            a, b, turn = self.shift
            c, s = math.cos(turn), math.sin(turn)
            shift = (-a * c - b * s, a * s - b * c, -turn)
        return Segment(-self.gear, self.length, np.asarray(self.k)[::-1].copy(), shift)

    def end_from(self, x: float, y: float, h: float) -> tuple[float, float, float]:
        """The pose at the end of the piece driven from (x, y, h): closed form, or the exact shift of a curve."""
        if self.constant:
            ex, ey, eh = advance(x, y, h, self.gear, float(self.k), self.length)
            return float(ex), float(ey), float(eh)
        if self.shift is not None:
            a, b, turn = self.shift
            c, s = math.cos(h), math.sin(h)
            return x + c * a - s * b, y + s * a + c * b, h + turn
        _, _, _, end = segment_poses(x, y, h, [self], self.length)
        return end


@dataclass
class Solution:
    """A searched path from the start to the goal: its segments in driving order, and how it was found."""

    segments: list[Segment]
    expansions: int
    resolution: Resolution
    direction: str  # "forward" (searched from the start) or "backward" (from the goal)
    analytic: str  # "reeds-shepp" or "connect"


def advance(x, y, h, gear, k, t):
    """Poses after driving distance t ≥ 0 in ``gear`` at curvature k from (x, y, h): broadcast arrays.

    The chord of an arc: the midpoint moves u·sinc(ku/2) along h + ku/2 (u = gear·t), exact for k = 0 too.
    """
    u = gear * t
    half = 0.5 * k * u
    chord = u * np.sinc(half / math.pi)
    mid = h + half
    return x + chord * np.cos(mid), y + chord * np.sin(mid), h + 2.0 * half


def rs_segments(path: reeds_shepp.ReedsSheppPath) -> list[Segment]:
    """A Reeds–Shepp path's pieces as :class:`Segment` objects."""
    out = []
    for (letter, s), k in zip(path.pieces, path.curvatures()):
        if s != 0.0:
            out.append(Segment(1 if s > 0 else -1, abs(s), k))
    return out


def _arcs_meet(segments: list[Segment]) -> bool:
    """Whether two arcs of opposite turn follow each other in one gear."""
    return any(a.gear == b.gear and a.constant and b.constant and float(a.k) * float(b.k) < 0.0
               for a, b in zip(segments, segments[1:]))


def segment_poses(x: float, y: float, h: float, segments: list[Segment], spacing: float, *,
                  distances: bool = False):
    """Poses along segments from (x, y, h), at most ``spacing`` apart, and the end pose: (xs, ys, hs, end), and
    with ``distances`` the distance driven to each pose as a fifth item."""
    xs, ys, hs, ds = [], [], [], []
    driven = 0.0
    for seg in segments:
        n = max(1, int(math.ceil(seg.length / spacing)))
        t = seg.length * np.arange(1, n + 1) / n
        ds.append(driven + t)
        driven += seg.length
        if seg.constant:
            px, py, ph = advance(x, y, h, seg.gear, seg.k, t)
        else:
            px, py, ph = _integrate_curve(x, y, h, seg, t)
        if seg.shift is not None:
            x, y, h = seg.end_from(x, y, h)
            px[-1], py[-1], ph[-1] = x, y, h
        else:
            x, y, h = float(px[-1]), float(py[-1]), float(ph[-1])
        xs.append(px)
        ys.append(py)
        hs.append(ph)
    if not xs:
        out = (np.zeros(0), np.zeros(0), np.zeros(0), (x, y, h))
        return out + (np.zeros(0),) if distances else out
    out = (np.concatenate(xs), np.concatenate(ys), np.concatenate(hs), (x, y, h))
    return out + (np.concatenate(ds),) if distances else out


def _integrate_curve(x: float, y: float, h: float, seg: Segment, t: FloatArray):
    """Poses along a sampled-curvature segment at distances t (trapezoidal in θ, midpoint chords)."""
    k = np.asarray(seg.k, dtype=float)
    s = np.linspace(0.0, seg.length, k.size)
    fine = np.linspace(0.0, seg.length, max(k.size, int(math.ceil(seg.length / 0.005)) + 1))
    kf = np.interp(fine, s, k)
    ds = np.diff(fine)
    theta = h + seg.gear * np.concatenate([[0.0], np.cumsum(0.5 * (kf[1:] + kf[:-1]) * ds)])
    mid = 0.5 * (theta[1:] + theta[:-1])
    step_len = seg.gear * ds * np.sinc(0.5 * np.diff(theta) / math.pi)
    px = x + np.concatenate([[0.0], np.cumsum(step_len * np.cos(mid))])
    py = y + np.concatenate([[0.0], np.cumsum(step_len * np.sin(mid))])
    return np.interp(t, fine, px), np.interp(t, fine, py), np.interp(t, fine, theta)


#: The heuristic uses the Reeds–Shepp length within this many turning radii of the target.
_RS_NEAR = 3.0
_TURN = 2.0 * math.pi
#: A node whose primitives are free in fewer than this share is in a tight spot (contact arcs are added).
_TIGHT = 0.6
#: When each finer resolution joins the searches already running: after this many seconds, or this share of
#: the time limit, whichever comes first (or as soon as the coarser ones run out of nodes).
_LEVEL_STARTS = (0.0, 0.25, 0.8)
_LEVEL_SHARES = (0.0, 0.05, 0.15)
#: The analytic expansion's Reeds–Shepp paths of R_min times this (a steering 11 % below the limit).
_ROOMY = 1.12


class Heuristic:
    """max(obstacle-free Reeds–Shepp length, 2-D distance around the obstacles) to one target pose."""

    def __init__(self, collision: Collision, target: tuple[float, float, float], radius: float,
                 clearance: float) -> None:
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import dijkstra

        self.target = target
        self.radius = radius
        area = collision.area
        x0, y0, x1, y1 = area.bounds
        n_target = 40_000.0
        cell = max(0.25, math.sqrt(max((x1 - x0) * (y1 - y0), 1e-9) / n_target))
        nx = int(math.ceil((x1 - x0) / cell)) + 1
        ny = int(math.ceil((y1 - y0) / cell)) + 1
        xs = x0 + cell * np.arange(nx)
        ys = y0 + cell * np.arange(ny)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        body = collision.body
        # The rear-axle midpoint carries a disc of radius `inner` inside the body, so it is never nearer than
        # inner + c to a blocker. A cell is blocked when its centre is nearer than inner + c − cell/√2: a cell
        # that a feasible midpoint passes through has its centre no nearer than that, so no feasible way is
        # cut, and a goal that no chain of open cells reaches is truly enclosed.
        inner = min(body.half_width, body.rear, body.front)
        # the cells surely within `reach`: near_blockers marks some up to reach / cos 22.5° too, so it is asked
        # for reach·cos 22.5°
        reach = (inner + clearance - cell / math.sqrt(2.0) - 1e-9) * math.cos(math.pi / 8.0)
        blocked = np.zeros(gx.shape, dtype=bool)
        if reach > 0.0:
            blocked = collision.near_blockers(x0, y0, cell, (nx, ny), reach)
        ti = int(np.clip(round((target[0] - x0) / cell), 0, nx - 1))
        tj = int(np.clip(round((target[1] - y0) / cell), 0, ny - 1))
        blocked[ti, tj] = False
        idx = np.arange(nx * ny).reshape(nx, ny)
        rows, cols, weights = [], [], []
        for di, dj in ((1, 0), (0, 1), (1, 1), (1, -1)):
            a_sl = (slice(0, nx - di) if di >= 0 else slice(-di, nx), slice(0, ny - dj) if dj >= 0 else slice(-dj, ny))
            b_sl = (slice(di, nx) if di >= 0 else slice(0, nx + di), slice(dj, ny) if dj >= 0 else slice(0, ny + dj))
            a = idx[a_sl].ravel()
            b = idx[b_sl].ravel()
            ok = ~blocked.ravel()[a] & ~blocked.ravel()[b]
            w = cell * math.hypot(di, dj)
            rows.append(a[ok])
            cols.append(b[ok])
            weights.append(np.full(int(ok.sum()), w))
        r = np.concatenate(rows)
        c = np.concatenate(cols)
        w = np.concatenate(weights)
        graph = coo_matrix((np.concatenate([w, w]), (np.concatenate([r, c]), np.concatenate([c, r]))),
                           shape=(nx * ny, nx * ny)).tocsr()
        dist = dijkstra(graph, directed=False, indices=int(idx[ti, tj]))
        self.grid = dist.reshape(nx, ny)
        self.origin = (x0, y0)
        self.cell = cell
        self.shape = (nx, ny)

    def grid_value(self, x: FloatArray, y: FloatArray) -> FloatArray:
        i = np.clip(np.rint((x - self.origin[0]) / self.cell).astype(np.int64), 0, self.shape[0] - 1)
        j = np.clip(np.rint((y - self.origin[1]) / self.cell).astype(np.int64), 0, self.shape[1] - 1)
        return self.grid[i, j]

    def __call__(self, x: FloatArray, y: FloatArray, h: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(heuristic, a lower bound of the Reeds–Shepp length) at poses (1-D arrays), m.

        The Reeds–Shepp length itself is computed near the target (within :data:`_RS_NEAR` turning radii),
        where the heading matters; farther away its lower bound max(distance, R·|Δθ|) (an arc turns the
        heading by its length over R) stands in for it, the grid distance dominating there anyway.
        """
        tx, ty, th = self.target
        euclid = np.hypot(x - tx, y - ty)
        rs = np.maximum(euclid, self.radius * np.abs(wrap_angle(h - th)))
        near = np.flatnonzero(euclid < _RS_NEAR * self.radius)
        if near.size:
            rs[near] = reeds_shepp.shortest_lengths((x[near], y[near], h[near]), self.target, self.radius,
                                                    verify=False)
        grid = self.grid_value(x, y)
        grid = np.where(np.isfinite(grid), np.maximum(grid - 1.5 * self.cell, 0.0), rs + 1e3)
        return np.maximum(rs, grid), rs


@dataclass
class _Costs:
    reverse: float = 1.2
    gear: float = 4.0
    steer: float = 0.05
    steer_change: float = 0.3
    greed: float = 1.6


class Search:
    """One Hybrid A* from ``start`` to ``goal`` at one resolution; :meth:`run` advances it a little at a time.

    Parameters
    ----------
    collision : Collision
        The blockers, with the clearance to keep while searching (c + the resolution's margin).
    start, goal : tuple of float
        Poses (x, y, heading), local coordinates.
    resolution : Resolution
    max_moves : int
    reverse_gear : int
        The gear whose driving costs ``reverse_cost`` more: −1 searching forwards in time, +1 searching
        backwards (the gears of a backward search are flipped in the answer).
    heuristic : Heuristic
        To ``goal``.
    """

    def __init__(self, collision: Collision, start, goal, resolution: Resolution, *, max_moves: int,
                 reverse_gear: int, heuristic: Heuristic, direction: str, costs: _Costs | None = None,
                 batch: int = 12) -> None:
        self.collision = collision
        self.c0 = collision.clearance
        self.margin = resolution.margin
        self.taper = resolution.step  # the margin grows from 0 at the ends to its full size over this
        self.goal = tuple(float(v) for v in goal)
        self.start = tuple(float(v) for v in start)
        self.res = resolution
        self.max_moves = int(max_moves)
        self.reverse_gear = reverse_gear
        self.heuristic = heuristic
        self.direction = direction
        self.costs = costs or _Costs()
        self.batch = batch
        vehicle = collision.vehicle
        self.kappa = vehicle.kappa_max
        self.radius = vehicle.r_min
        n = resolution.steers
        levels = np.linspace(-1.0, 1.0, 2 * n + 1) * self.kappa
        gears = np.repeat([1, -1], levels.size)
        self.prim_gear = gears.astype(float)
        self.prim_k = np.tile(levels, 2)
        m = max(1, int(math.ceil(resolution.step / resolution.check)))
        self.prim_t = resolution.step * np.arange(1, m + 1) / m
        # nodes
        self.x: list[float] = []
        self.y: list[float] = []
        self.h: list[float] = []
        self.g: list[float] = []
        self.parent: list[int] = []
        self.gear: list[int] = []
        self.k: list[float] = []
        self.moves: list[int] = []
        self.rs: list[float] = []
        self.driven: list[float] = []
        self.length: list[float] = []
        self.best: dict[tuple[int, int, int], float] = {}
        self.closed: set[tuple[int, int, int]] = set()
        self.open: list[tuple[float, int, int]] = []
        self.expansions = 0
        self.exhausted = False
        self._counter = 0
        self._since_analytic = 0
        self._nearest_tried = math.inf
        hs, rs = heuristic(np.array([self.start[0]]), np.array([self.start[1]]), np.array([self.start[2]]))
        self._add(self.start[0], self.start[1], self.start[2], 0.0, -1, 0, 0.0, 0, float(hs[0]), float(rs[0]))

    # -- bookkeeping ----------------------------------------------------------
    def _cell(self, x: float, y: float, h: float) -> tuple[int, int, int]:
        r = self.res
        return (int(math.floor(x / r.cell)), int(math.floor(y / r.cell)),
                int(math.floor((h % _TURN) / _TURN * r.headings)) % r.headings)

    def _add(self, x, y, h, g, parent, gear, k, moves, hval, rs, length: float = 0.0) -> int:
        i = len(self.x)
        self.driven.append(0.0 if parent < 0 else self.driven[parent] + length)
        self.length.append(length)
        self.x.append(x)
        self.y.append(y)
        self.h.append(h)
        self.g.append(g)
        self.parent.append(parent)
        self.gear.append(gear)
        self.k.append(k)
        self.moves.append(moves)
        self.rs.append(rs)
        self._counter += 1
        heapq.heappush(self.open, (g + self.costs.greed * hval, self._counter, i))
        return i

    def path_to(self, i: int) -> list[Segment]:
        """The segments from the search's start to node ``i``."""
        out = []
        while self.parent[i] >= 0:
            out.append(Segment(self.gear[i], self.length[i], self.k[i]))
            i = self.parent[i]
        return out[::-1]

    def _contact_children(self, nodes: NDArray[np.int_]) -> list[tuple]:
        """Arcs at full lock, each gear and side, from each node until the body would come nearer than its
        clearance to a blocker (or a quarter turn): (parent, gear, k, length, x, y, heading) of those longer
        than 1.5 primitives."""
        gears = np.array([1.0, 1.0, -1.0, -1.0])
        ks = np.array([1.0, -1.0, 1.0, -1.0]) * self.kappa
        longest = 0.5 * math.pi * self.radius
        t = np.arange(1, int(math.ceil(longest / self.res.check)) + 1) * self.res.check
        bx = np.array([self.x[j] for j in nodes])[:, None, None]
        by = np.array([self.y[j] for j in nodes])[:, None, None]
        bh = np.array([self.h[j] for j in nodes])[:, None, None]
        px, py, ph = advance(bx, by, bh, gears[None, :, None], ks[None, :, None], t[None, None, :])
        room = self._clearance(np.array([self.driven[j] for j in nodes])[:, None, None] + t[None, None, :])
        ok = self.collision.free(px, py, ph, clearance=np.broadcast_to(room, px.shape))
        first_blocked = np.where(ok.all(axis=2), t.size, np.argmin(ok, axis=2))  # samples free before a contact
        out = []
        for a, b in np.argwhere(first_blocked * self.res.check > 1.5 * self.res.step):
            m = int(first_blocked[a, b]) - 1
            out.append((int(nodes[a]), int(gears[b]), float(ks[b]), float(t[m]),
                        float(px[a, b, m]), float(py[a, b, m]), float(ph[a, b, m])))
        return out

    # -- analytic expansion ---------------------------------------------------
    def _analytic(self, nodes: list[int]) -> tuple[int, list[Segment], str] | None:
        """A free Reeds–Shepp path (or connect curve) to the goal from one of ``nodes`` within the move limit:
        the cheapest completions first (the node's cost plus the path's), the first free one; or None."""
        starts = (np.array([self.x[i] for i in nodes]), np.array([self.y[i] for i in nodes]),
                  np.array([self.h[i] for i in nodes]))
        options: list[tuple[float, int, list[Segment], str]] = []
        # Paths of a radius a little larger than R_min leave the smoothing headroom; R_min's own are kept
        # where no move of theirs joins two arcs directly (full lock one way, then the other: a joint that no
        # continuous steering within the limit can round off nearby).
        radii = (self.radius * _ROOMY, self.radius)
        both = reeds_shepp.candidates_many(tuple(np.concatenate([v, v]) for v in starts), self.goal, radii,
                                           best=6, split=len(nodes))
        by_radius = [(radii[0], both[:len(nodes)]), (radii[1], both[len(nodes):])]
        for n, i in enumerate(nodes):
            gear, moves = self.gear[i], self.moves[i]
            for radius, found in by_radius:
                for path in found[n]:
                    segs = rs_segments(path)
                    if not segs or (radius == self.radius and _arcs_meet(segs)):
                        continue
                    total = moves + path.moves - (1 if gear != 0 and segs[0].gear == gear else 0)
                    if total > self.max_moves:
                        continue
                    options.append((self.g[i] + self._cost(segs, gear), i, segs, "reeds-shepp"))
            connect = self._connect(i)
            if connect is not None and moves + (0 if gear == connect.gear else 1) <= self.max_moves:
                options.append((self.g[i] + self._cost([connect], gear), i, [connect], "connect"))
        options.sort(key=lambda o: o[0])
        spacing = self.res.check
        for _, i, segs, kind in options[:6]:
            # a sparse look first (most paths that collide do so at several places), then every sample
            xs, ys, hs, _, ds = segment_poses(self.x[i], self.y[i], self.h[i], segs, spacing, distances=True)
            if not xs.size:
                continue
            room = self._clearance(self.driven[i] + ds, ds[-1] - ds)
            sparse = slice(None, None, 4)
            if not bool(np.all(self.collision.free(xs[sparse], ys[sparse], hs[sparse], clearance=room[sparse]))):
                continue
            if bool(np.all(self.collision.free(xs, ys, hs, clearance=room))):
                return i, segs, kind
        return None

    def _clearance(self, from_start: FloatArray, to_end: FloatArray | None = None) -> FloatArray:
        """The clearance asked of poses this far (m driven) from the search's start and from the goal: c plus
        the resolution's margin (room for the smoothing), the margin tapering to 0 at both ends, where the
        start and goal may themselves be at c."""
        near = np.minimum(1.0, np.asarray(from_start, dtype=float) / self.taper)
        if to_end is not None:
            near = np.minimum(near, np.asarray(to_end, dtype=float) / self.taper)
        return self.c0 + self.margin * np.maximum(near, 0.0)

    def _cost(self, segs: list[Segment], gear: int) -> float:
        c = self.costs
        total, last = 0.0, gear
        for s in segs:
            total += s.length * (c.reverse if s.gear == self.reverse_gear else 1.0)
            if last != 0 and s.gear != last:
                total += c.gear
            last = s.gear
        return total

    def _connect(self, i: int) -> Segment | None:
        """The quintic of eq. 9-10 from node ``i`` to the goal in the node's gear, in the chord frame: its
        curvature continues the node's at the start and is 0 at the goal; None where it does not fit."""
        x, y, h = self.x[i], self.y[i], self.h[i]
        gear = self.gear[i] or 1
        gx, gy, gh = self.goal
        dx, dy = gx - x, gy - y
        chord = math.hypot(dx, dy)
        if chord < 1e-3:
            return None
        angle = math.atan2(dy, dx)
        travel0 = h if gear > 0 else h + math.pi
        travel1 = gh if gear > 0 else gh + math.pi
        psi0 = float(wrap_angle(travel0 - angle))
        psi1 = float(wrap_angle(travel1 - angle))
        if abs(psi0) > 1.0 or abs(psi1) > 1.0:
            return None
        from ffplan.manoeuvres.connect import quintic_through

        k0 = self.k[i] if self.gear[i] else 0.0
        # curvature along the travel: κ = gear·k (k is dθ per metre of signed travel)
        kt0 = gear * k0
        shape = quintic_through(chord, 0.0, 0.0, math.tan(psi0), math.tan(psi1), kt0 / math.cos(psi0) ** 3, 0.0)
        xf = np.linspace(0.0, chord, 129)
        d1, d2 = shape.dy(xf), shape.d2y(xf)
        kappa = d2 / (1.0 + d1 * d1) ** 1.5
        if np.abs(kappa).max() > self.kappa * (1.0 - 1e-6):
            return None
        speed = np.sqrt(1.0 + d1 * d1)
        s = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(xf))])
        uniform = np.linspace(0.0, s[-1], 129)
        # the exact end (the goal) in the node's frame
        c, s_ = math.cos(h), math.sin(h)
        shift = (c * dx + s_ * dy, -s_ * dx + c * dy, float(wrap_angle(gh - h)))
        return Segment(gear, float(s[-1]), gear * np.interp(uniform, s, kappa), shift)

    # -- expansion ------------------------------------------------------------
    def run(self, deadline: float, accept: Callable[[list[Segment], str], bool], batches: int = 4) -> list[Segment] | None:
        """Advance by up to ``batches`` batches (stopping at ``deadline``, a perf_counter time).

        Returns the whole path when an analytic expansion is accepted by ``accept`` (which smooths and
        checks it), else None; :attr:`exhausted` tells that the open set ran out.
        """
        c = self.costs
        for _ in range(batches):
            if time.perf_counter() > deadline:
                return None
            popped: list[int] = []
            while self.open and len(popped) < self.batch:
                _, _, i = heapq.heappop(self.open)
                cell = self._cell(self.x[i], self.y[i], self.h[i])
                if cell in self.closed or self.best.get(cell, math.inf) < self.g[i] - 1e-12:
                    if i != 0:
                        continue
                self.closed.add(cell)
                popped.append(i)
            if not popped:
                self.exhausted = True
                return None
            # analytic expansion from the most promising of the batch: every batch near the goal, every few
            # batches farther away (one every batch per two turning radii of distance)
            # analytic expansion: when the batch comes nearer the goal than any tried yet (by 2 %), and every
            # few batches in any case (more often near the goal)
            self._since_analytic += 1
            best = min(popped, key=lambda j: self.rs[j])
            nearer = self.rs[best] < 0.98 * self._nearest_tried
            if nearer or self._since_analytic > min(6, 2 + int(self.rs[best] / (2.0 * self.radius))):
                self._since_analytic = 0
                self._nearest_tried = min(self._nearest_tried, self.rs[best])
                found = self._analytic(sorted(popped, key=lambda j: self.rs[j])[:3])
                if found is not None:
                    node, segs, kind = found
                    path = self.path_to(node) + segs
                    if accept(path, kind):
                        return path
            self.expansions += len(popped)
            idx = np.array(popped)
            bx = np.array([self.x[j] for j in idx])
            by = np.array([self.y[j] for j in idx])
            bh = np.array([self.h[j] for j in idx])
            G = self.prim_gear[None, :, None]
            K = self.prim_k[None, :, None]
            T = self.prim_t[None, None, :]
            px, py, ph = advance(bx[:, None, None], by[:, None, None], bh[:, None, None], G, K, T)
            room = self._clearance(np.array([self.driven[j] for j in idx])[:, None, None] + T)
            ok = self.collision.free(px, py, ph, clearance=np.broadcast_to(room, px.shape)).all(axis=2)
            sel = np.argwhere(ok)
            step = self.res.step
            children = [(int(idx[a]), int(self.prim_gear[p]), float(self.prim_k[p]), step,
                         float(px[a, p, -1]), float(py[a, p, -1]), float(ph[a, p, -1])) for a, p in sel]
            # where most primitives are blocked (a tight spot), also drive at full lock until the body comes
            # near a blocker: the moves people make to get out of a slot
            tight = idx[ok.mean(axis=1) < _TIGHT]
            if tight.size:
                children += self._contact_children(tight)
            if not children:
                continue
            cx = np.array([ch[4] for ch in children])
            cy = np.array([ch[5] for ch in children])
            chh = np.array([ch[6] for ch in children])
            hv, rv = self.heuristic(cx, cy, chh)
            for n, (j, gear, k, length, x, y, h) in enumerate(children):
                moves = self.moves[j] + (1 if gear != self.gear[j] else 0)
                if moves > self.max_moves:
                    continue
                g = self.g[j] + length * (c.reverse if gear == self.reverse_gear else 1.0)
                g += c.steer * length * abs(k) / self.kappa
                if self.gear[j] != 0:
                    if gear != self.gear[j]:
                        g += c.gear
                    else:
                        g += c.steer_change * abs(k - self.k[j]) / self.kappa
                cell = self._cell(x, y, h)
                if cell in self.closed:
                    continue
                if self.best.get(cell, math.inf) <= g:
                    continue
                self.best[cell] = g
                self._add(x, y, h, g, j, gear, k, moves, float(hv[n]), float(rv[n]), length)
        return None


def search_schedule(collision: Collision, start, goal, *, max_moves: int, deadline: float,
                    accept: Callable[[list[Segment], str, Resolution, str], bool], vehicle_length: float,
                    clearance: float, heuristics: dict[str, Heuristic],
                    tighter: str = "backward") -> tuple[Solution | None, int, str]:
    """Run the searches of :func:`resolutions` interleaved until one is accepted.

    The coarsest searches both ways, forwards from the start and backwards from the goal; the finer ones only
    from the ``tighter`` end (``"backward"``: the goal's body is the nearer to the blockers, as in a slot),
    where the fine steps are needed, with half the batches of the coarsest. ``collision`` holds the blockers
    with the clearance c (each search asks its margin more, tapered at the ends); ``heuristics`` the
    heuristic to the goal (``"forward"``) and to the start (``"backward"``). Returns (solution or None,
    expansions, why none: "exhausted" or "time").
    """
    begin = time.perf_counter()
    total = max(deadline - begin, 1e-6)
    levels = resolutions(vehicle_length)
    active: list[Search] = []
    share: dict[int, int] = {}
    started = 0
    expansions_done = 0
    ends = {"forward": (start, goal, -1), "backward": (goal, start, 1)}

    def start_level(level: int) -> None:
        res = levels[level]
        for direction in (("forward", "backward") if level == 0 else (tighter,)):
            a, b, rev = ends[direction]
            search = Search(collision, a, b, res, max_moves=max_moves, reverse_gear=rev,
                            heuristic=heuristics[direction], direction=direction)
            share[id(search)] = 2 if level == 0 else 1
            active.append(search)

    start_level(0)
    started = 1
    result: list[Solution] = []
    while True:
        now = time.perf_counter()
        if now > deadline:
            return None, expansions_done + sum(s.expansions for s in active), "time"
        running = [s for s in active if not s.exhausted]
        level_due = started < len(levels) and (not running or now - begin > min(_LEVEL_STARTS[started],
                                                                                 _LEVEL_SHARES[started] * total))
        if level_due:
            start_level(started)
            started += 1
            continue
        if not running:
            return None, sum(s.expansions for s in active), "exhausted"
        for search in running:
            def take(path: list[Segment], kind: str, search=search) -> bool:
                segs = path if search.direction == "forward" else [s.reversed() for s in path[::-1]]
                if accept(segs, kind, search.res, search.direction):
                    result.append(Solution(segs, 0, search.res, search.direction, kind))
                    return True
                return False

            found = search.run(deadline, take, batches=share[id(search)])
            if found is not None:
                solution = result[-1]
                solution.expansions = sum(s.expansions for s in active)
                return solution, solution.expansions, ""

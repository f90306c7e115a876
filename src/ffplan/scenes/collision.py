"""The vehicle's body in a scene: where it may be, and how far it stays from everything along a leg.

Body frame (as :mod:`ffplan.footprint`): ``a`` forward from the rear-axle
midpoint, ``l`` to the left; the body is the rectangle −TB ≤ a ≤ L + TF,
|l| ≤ W/2 (paper Fig. 8). A pose (x, y, θ) places it in the scene's local
frame. What the body must keep a clearance c from are the *blockers*: every
obstacle polygon and the outside of the boundary (the drivable area's
complement, named ``"boundary"``).

Three levels of answer, from fast to exact:

* :meth:`Collision.free` decides many poses at once for the search. A
  distance grid (``scipy.ndimage.distance_transform_edt`` over cells of side
  g, occupied where the centre lies within g/√2 of a blocker) gives, for any
  point p, a lower bound D − e and an upper bound D + e of its distance to the
  blockers (e ≈ 1.47 g: :attr:`Collision.grid_error`) (D: the grid distance of p's cell). The body is covered by k discs
  on its axis: a pose is certainly free when every disc's centre clears its
  radius plus c by the lower bound, certainly blocked when some blocker lies,
  by the upper bound, inside a disc inscribed in the body. The few poses left
  are decided exactly, by GEOS (a Shapely ``STRtree`` query of the body
  polygons, ``dwithin`` c). The answer is never "free" for a pose whose body
  comes within c of a blocker.
* :meth:`Collision.pose_distances` gives the exact distance from the body at
  given poses to each blocker near them (GEOS).
* :meth:`Collision.leg_clearance` gives the exact clearance of a whole leg,
  with a certificate: see its docstring.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ffplan.route import Leg
from ffplan.vehicle import Vehicle

__all__ = ["Body", "Collision", "LegClearance", "LegSet", "BOUNDARY"]

FloatArray = NDArray[np.float64]

#: The name of the drivable area's outside among the blockers.
BOUNDARY = "boundary"
#: Cells of the distance grid (its side grows with the scene): this many, and more per obstacle, up to a most.
_MAX_CELLS = 90_000
_CELLS_PER_OBSTACLE = 250
_MOST_CELLS = 500_000
#: Finest side of a grid cell, m.
_FINEST_CELL = 0.05
#: A sample this close below the target still counts as at it (a start or goal pose given at exactly c), m.
_AT_TARGET = 1e-9


@dataclass(frozen=True)
class Body:
    """The body rectangle of a vehicle: ``front`` = L + TF ahead of the rear axle, ``rear`` = TB behind, half width."""

    front: float
    rear: float
    half_width: float

    @classmethod
    def of(cls, vehicle: Vehicle) -> "Body":
        return cls(vehicle.wheelbase + vehicle.front_overhang, vehicle.rear_overhang, 0.5 * vehicle.width)

    @property
    def corners(self) -> FloatArray:
        """Body-frame corners (4, 2), counter-clockwise: front right, front left, rear left, rear right."""
        f, r, w = self.front, self.rear, self.half_width
        return np.array([[f, -w], [f, w], [-r, w], [-r, -w]])

    @property
    def reach(self) -> float:
        """The largest distance of a body point from the rear-axle midpoint, m: √(max(front, rear)² + (W/2)²)."""
        return math.hypot(max(self.front, self.rear), self.half_width)

    def place(self, x: Any, y: Any, heading: Any) -> FloatArray:
        """The corners at poses (arrays of shape s): shape s + (4, 2)."""
        x = np.asarray(x, dtype=float)[..., None]
        y = np.asarray(y, dtype=float)[..., None]
        h = np.asarray(heading, dtype=float)[..., None]
        c, s = np.cos(h), np.sin(h)
        a, l = self.corners[:, 0], self.corners[:, 1]
        return np.stack([x + c * a - s * l, y + s * a + c * l], axis=-1)

    def discs(self, count: int) -> tuple[FloatArray, float, FloatArray]:
        """``count`` discs on the axis that together cover the body: centres ``a`` (count,), their radius, and
        for each the radius of the largest disc about the same centre inside the body."""
        length = self.front + self.rear
        step = length / count
        a = -self.rear + step * (np.arange(count) + 0.5)
        radius = math.hypot(0.5 * step, self.half_width)
        inner = np.minimum(self.half_width, np.minimum(a + self.rear, self.front - a))
        return a, radius, inner


class LegSet:
    """Many legs evaluated at once: poses at (leg, frame x) pairs in a few numpy operations.

    Quintic and other polynomial shapes (:class:`~ffplan.manoeuvres.connect.PolynomialPath`), arcs
    (:class:`~ffplan.manoeuvres.tight.Arc`) and straights are evaluated from their closed forms, side by
    side; any other shape through its own methods.
    """

    def __init__(self, legs: list[Leg]) -> None:
        from ffplan.manoeuvres.connect import PolynomialPath
        from ffplan.manoeuvres.tight import Arc
        from ffplan.route import Straight

        n = len(legs)
        self.legs = legs
        self.kind = np.full(n, 3)
        self.coef = np.zeros((n, 6))
        self.length = np.ones(n)
        self.radius = np.ones(n)
        self.sign = np.zeros(n)
        for i, leg in enumerate(legs):
            shape = leg.shape
            if isinstance(shape, PolynomialPath) and np.size(shape.coefficients_u) <= 6:
                self.kind[i] = 0
                self.coef[i, : np.size(shape.coefficients_u)] = shape.coefficients_u
                self.length[i] = shape.length
            elif isinstance(shape, Arc):
                self.kind[i] = 1
                self.radius[i] = shape.radius
                self.sign[i] = shape.sign
            elif isinstance(shape, Straight):
                self.kind[i] = 2
        self.ox = np.array([leg.origin[0] for leg in legs], dtype=float)
        self.oy = np.array([leg.origin[1] for leg in legs], dtype=float)
        self.angle = np.array([leg.angle for leg in legs], dtype=float)
        self.turn = np.array([math.pi if leg.reverse else 0.0 for leg in legs])
        self.x_start = np.array([leg.shape.x_start for leg in legs], dtype=float)
        self.x_end = np.array([leg.shape.x_end for leg in legs], dtype=float)
        self._slope = self.coef[:, 1:] * np.arange(1, 6)[None, :]

    def poses(self, which: NDArray[np.int_], xf: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Rear-axle midpoint and heading of leg ``which[k]`` at frame x ``xf[k]`` (1-D arrays)."""
        which = np.asarray(which, dtype=np.int64)
        xf = np.asarray(xf, dtype=float)
        kind = self.kind[which]
        y = np.zeros(xf.size)
        dy = np.zeros(xf.size)
        q = kind == 0
        if q.any():
            d = self.length[which[q]]
            u = xf[q] / d
            c = self.coef[which[q]]
            y[q] = ((((c[:, 5] * u + c[:, 4]) * u + c[:, 3]) * u + c[:, 2]) * u + c[:, 1]) * u + c[:, 0]
            g = self._slope[which[q]]
            dy[q] = ((((g[:, 4] * u + g[:, 3]) * u + g[:, 2]) * u + g[:, 1]) * u + g[:, 0]) / d
        a = kind == 1
        if a.any():
            r = self.radius[which[a]]
            root = np.sqrt(np.maximum(r * r - xf[a] ** 2, 1e-300))
            sign = self.sign[which[a]]
            y[a] = sign * (r - root)
            dy[a] = sign * xf[a] / root
        other = np.flatnonzero(kind == 3)
        for k in other:
            shape = self.legs[int(which[k])].shape
            y[k] = float(shape.y(xf[k]))
            dy[k] = float(shape.dy(xf[k]))
        ang = self.angle[which]
        c, s = np.cos(ang), np.sin(ang)
        x_out = self.ox[which] + c * xf - s * y
        y_out = self.oy[which] + s * xf + c * y
        return x_out, y_out, ang + np.arctan(dy) + self.turn[which]


@dataclass(frozen=True)
class LegClearance:
    """The clearance of a leg: the least distance from the body to any blocker while driving it.

    Attributes
    ----------
    value : float
        The smallest distance found, m (0 where the body touches or overlaps a blocker).
    lower_bound : float
        A certified lower bound of the true minimum over the whole leg, m (see
        :meth:`Collision.leg_clearance`).
    closest : int or str
        The obstacle's index, or ``"boundary"``.
    at : float
        Where along the leg (frame x of its shape), m.
    """

    value: float
    lower_bound: float
    closest: int | str
    at: float


class Collision:
    """The blockers of a scene for one vehicle and clearance, with the grid and tree that answer fast.

    Parameters
    ----------
    polygons : sequence of shapely Polygon
        The obstacles (local coordinates), indexed as in the scene.
    area : shapely Polygon
        The drivable area (local coordinates).
    vehicle : Vehicle
    clearance : float
        c, m: the body must stay at least this far from every blocker.
    discs : int
        How many discs cover the body in the fast check.
    """

    def __init__(self, polygons, area, vehicle: Vehicle, clearance: float, *, discs: int = 10) -> None:
        import shapely

        self.vehicle = vehicle
        self.body = Body.of(vehicle)
        self.clearance = float(clearance)
        self.area = area
        bounds = np.array(area.bounds, dtype=float)
        span = max(bounds[2] - bounds[0], bounds[3] - bounds[1], 1.0)
        outer = shapely.box(*(bounds + np.array([-1, -1, 1, 1]) * (span + 10.0 * self.body.reach)))
        self.outside = outer.difference(area)
        self.polygons = tuple(polygons)
        blockers = list(self.polygons) + [self.outside]
        self.blockers = np.array(blockers, dtype=object)
        self.names: tuple[int | str, ...] = tuple(range(len(self.polygons))) + (BOUNDARY,)
        self.tree = shapely.STRtree(self.blockers)
        for geometry in blockers:
            shapely.prepare(geometry)
        self.disc_a, self.disc_radius, self.disc_inner = self.body.discs(discs)
        self._bounds = bounds
        self._shared = {"exact": 0}  # how many poses GEOS has decided; the grid, once built

    #: Poses decided by GEOS alone before the distance grid is built (it pays for itself beyond them).
    GRID_AFTER = 20_000

    @property
    def has_grid(self) -> bool:
        return "distance" in self._shared

    def build_grid(self) -> None:
        """Build the distance grid now (it is otherwise built once GEOS has decided :attr:`GRID_AFTER` poses)."""
        if not self.has_grid:
            self._grid(self._bounds)

    def _grid(self, bounds: FloatArray) -> None:
        from scipy import ndimage

        width, height = bounds[2] - bounds[0], bounds[3] - bounds[1]
        cells = min(_MAX_CELLS + _CELLS_PER_OBSTACLE * len(self.polygons), _MOST_CELLS)  # finer among clutter
        g = max(_FINEST_CELL, math.sqrt(max(width * height, 1e-9) / cells))
        pad = 2.0 * g
        x0, y0 = bounds[0] - pad, bounds[1] - pad
        nx = int(math.ceil((width + 2 * pad) / g)) + 1
        ny = int(math.ceil((height + 2 * pad) / g)) + 1
        xs = x0 + g * np.arange(nx)
        ys = y0 + g * np.arange(ny)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        occupied = self.near_blockers(x0, y0, g, (nx, ny), g / math.sqrt(2.0))
        distance = ndimage.distance_transform_edt(~occupied).astype(float) * g if (~occupied).any() \
            else np.zeros(occupied.shape)
        self._shared.update(cell=g, origin=(x0, y0), shape=(nx, ny), distance=distance)

    def near_blockers(self, x0: float, y0: float, cell: float, shape: tuple[int, int], distance: float) -> NDArray[np.bool_]:
        """Which centres (x0 + i·cell, y0 + j·cell) of a grid of ``shape`` lie within ``distance`` of a blocker
        (or outside the drivable area): at least all of those, and only ones within distance / cos 22.5°.

        Each obstacle is tested only over the cells of its bounding box grown by the distance; its buffer is
        drawn with two segments a quarter circle, which lie within the true curves by the factor cos 22.5°,
        so it is buffered by distance / cos 22.5° to cover the true buffer (the area eroded likewise).
        """
        import shapely

        widened = distance / math.cos(math.pi / 8.0)
        nx, ny = shape
        xs = x0 + cell * np.arange(nx)
        ys = y0 + cell * np.arange(ny)
        inside = shapely.buffer(self.area, -widened, quad_segs=2)
        if inside.is_empty:
            return np.ones(shape, dtype=bool)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        mask = ~shapely.contains_xy(inside, gx, gy)
        for polygon in shapely.buffer(np.array(self.polygons, dtype=object), widened, quad_segs=2) if self.polygons else ():
            bx0, by0, bx1, by1 = polygon.bounds
            i0, i1 = max(0, int(math.floor((bx0 - x0) / cell))), min(nx, int(math.ceil((bx1 - x0) / cell)) + 1)
            j0, j1 = max(0, int(math.floor((by0 - y0) / cell))), min(ny, int(math.ceil((by1 - y0) / cell)) + 1)
            if i1 <= i0 or j1 <= j0:
                continue
            wx, wy = np.meshgrid(xs[i0:i1], ys[j0:j1], indexing="ij")
            mask[i0:i1, j0:j1] |= shapely.contains_xy(polygon, wx, wy)
        return mask

    def grid_distance(self, px: Any, py: Any) -> FloatArray:
        """D at points (any shape): the grid distance of the cell containing each point (0 outside the grid), m."""
        self.build_grid()
        grid = self._shared
        i = np.floor((np.asarray(px) - grid["origin"][0]) / grid["cell"] + 0.5).astype(np.int64)
        j = np.floor((np.asarray(py) - grid["origin"][1]) / grid["cell"] + 0.5).astype(np.int64)
        ok = (i >= 0) & (i < grid["shape"][0]) & (j >= 0) & (j < grid["shape"][1])
        out = np.zeros(np.shape(i))
        out[ok] = grid["distance"][i[ok], j[ok]]
        return out

    @property
    def grid_error(self) -> float:
        """How far the grid distance D may be from a point's true distance to the blockers, m: a point lies
        within g/√2 of its cell's centre, and an occupied centre within g/√2 of a blocker (at most
        g/(√2·cos 22.5°): :meth:`near_blockers`), so the error is at most g(1 + 1/cos 22.5°)/√2 ≈ 1.47 g."""
        self.build_grid()
        return self._shared["cell"] * (1.0 + 1.0 / math.cos(math.pi / 8.0)) / math.sqrt(2.0)

    # -- poses ----------------------------------------------------------------
    def free(self, x: Any, y: Any, heading: Any, *, clearance: Any = None) -> NDArray[np.bool_]:
        """Whether the body at each pose keeps more than ``clearance`` (default: the model's c; a number or one
        per pose) from every blocker.

        Exact (module docstring): the grid decides the poses it can, GEOS the rest. Shape of the inputs.
        """
        c = self.clearance if clearance is None else clearance
        x, y, heading, c = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x, y, heading, c)))
        shape = x.shape
        x, y, h, c = x.ravel(), y.ravel(), heading.ravel(), c.ravel()
        if not self.has_grid:
            self._shared["exact"] += x.size
            if self._shared["exact"] <= self.GRID_AFTER:
                return self.exact_free(x, y, h, clearance=c).reshape(shape)
        cos, sin = np.cos(h), np.sin(h)
        cx = x[:, None] + cos[:, None] * self.disc_a[None, :]
        cy = y[:, None] + sin[:, None] * self.disc_a[None, :]
        d = self.grid_distance(cx, cy)
        err = self.grid_error
        sure_free = np.all(d - err > self.disc_radius + c[:, None], axis=1)
        sure_blocked = np.any(d + err < self.disc_inner[None, :] + c[:, None], axis=1)
        result = sure_free.copy()
        todo = np.flatnonzero(~sure_free & ~sure_blocked)
        if todo.size:
            result[todo] = self.exact_free(x[todo], y[todo], h[todo], clearance=c[todo])
        return result.reshape(shape)

    def bodies(self, x: Any, y: Any, heading: Any) -> NDArray[np.object_]:
        """The body polygons at poses (1-D arrays), Shapely."""
        import shapely

        return shapely.polygons(self.body.place(x, y, heading))

    def exact_free(self, x: Any, y: Any, heading: Any, *, clearance: Any = None) -> NDArray[np.bool_]:
        """:meth:`free` decided by GEOS alone (1-D arrays): no blocker within ``clearance`` (nor touching)."""
        import shapely

        c = np.broadcast_to(np.asarray(self.clearance if clearance is None else clearance, dtype=float),
                            np.shape(x))
        polys = self.bodies(x, y, heading)
        ok = np.ones(len(polys), dtype=bool)
        if not len(polys):
            return ok
        most = float(c.max())
        if most > 0.0:
            hits = self.tree.query(polys, predicate="dwithin", distance=most)
            if hits.shape[1] and float(c.min()) < most:  # the poses asked for less: their own distances decide
                d = shapely.distance(polys[hits[0]], self.blockers[hits[1]])
                hits = hits[:, (d <= c[hits[0]])]
        else:
            hits = self.tree.query(polys, predicate="intersects")
        ok[hits[0]] = False
        return ok

    def pose_distances(self, x: Any, y: Any, heading: Any, *, reach: float | None = None) -> tuple[FloatArray, list]:
        """Exact distances from the body at poses (1-D arrays) to the blockers within ``reach`` of any of them.

        Returns (distances of shape (n, m), the m blockers' names); m ≥ 1 (the boundary's outside is always
        among them). Distances are 0 where the body touches or overlaps a blocker.
        """
        import shapely

        x, y, heading = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, heading))
        polys = self.bodies(x, y, heading)
        reach = 1.0 if reach is None else reach
        corners = self.body.place(x, y, heading).reshape(-1, 2)
        box = shapely.box(*corners.min(axis=0), *corners.max(axis=0)).buffer(reach)
        near = np.union1d(self.tree.query(box, predicate="dwithin", distance=0.0), [len(self.blockers) - 1])
        distances = shapely.distance(polys[:, None], self.blockers[near][None, :])
        return distances, [self.names[i] for i in near]

    def pose_clearance(self, x: float, y: float, heading: float) -> tuple[float, int | str]:
        """The exact clearance of the body at one pose and the closest blocker (its index or "boundary")."""
        d, names = self.pose_distances([x], [y], [heading], reach=max(1.0, 4.0 * self.body.reach))
        j = int(np.argmin(d[0]))
        return float(d[0, j]), names[j]

    def overlapped(self, x: float, y: float, heading: float, clearance: float) -> list[int | str]:
        """The blockers (indexes, "boundary") that the body at one pose overlaps or comes within ``clearance`` of."""
        d, names = self.pose_distances([x], [y], [heading], reach=clearance + 1.0)
        return [n for n, v in zip(names, d[0]) if v < clearance or v == 0.0]

    # -- legs -----------------------------------------------------------------
    def lipschitz(self, kappa_max: float) -> float:
        """Λ = 1 + |κ|max·ρ: how fast the body's distance to anything changes per metre driven, at most.

        A body point at distance ≤ ρ (:attr:`Body.reach`) from the rear-axle midpoint moves at most
        (1 + |κ|ρ) m per metre the midpoint travels (its velocity is the midpoint's plus the rotation
        θ̇ = u·κ times its lever), and a distance between sets changes no faster than the points move.
        """
        return 1.0 + abs(kappa_max) * self.body.reach

    def nearest(self, x: Any, y: Any, heading: Any) -> tuple[FloatArray, NDArray[np.int_]]:
        """The exact distance from the body at each pose (1-D arrays) to the nearest blocker, and which (its
        position in :attr:`blockers`): GEOS's nearest-neighbour query of the tree."""
        polys = self.bodies(np.atleast_1d(x), np.atleast_1d(y), np.atleast_1d(heading))
        (i, j), d = self.tree.query_nearest(polys, return_distance=True, all_matches=False)
        out_d = np.full(len(polys), np.inf)
        out_j = np.zeros(len(polys), dtype=np.int64)
        out_d[i] = d
        out_j[i] = j
        return out_d, out_j

    def clearances(self, legs: list[Leg], *, kappa_max: Any, target: float | None = None, step: float = 0.02,
                   finest: float = 1e-7) -> list[LegClearance]:
        """The clearance of the body over each whole leg, found densely and certified.

        The distance d(s) from the body to the nearest blocker is sampled every ``step`` m of arc length
        s (at least 9 samples a leg). Between two samples s_i < s_j it is Λ-Lipschitz
        (:meth:`lipschitz`, Λ from the leg's largest curvature ``kappa_max``), so on [s_i, s_j] it is at
        least (d_i + d_j − Λ(s_j − s_i))/2. Every interval whose bound is below ``target`` (default: the
        model's c) is halved until its bound reaches the target, a sample falls below it (by more than
        1e-9 m: a start or goal may itself be given at exactly c), or it is ``finest`` long; so
        ``lower_bound`` is a guarantee over the whole leg, never a sample, within Λ·finest/2 (about
        1e-7 m) of the true minimum where the minimum is at the target. The smallest
        sample is then refined by a golden-section search between its neighbours (``value``, to about
        1e-10 m). With the default step the bound before refinement lies within Λ·1 cm of the samples
        (2.3 cm for the benchmark car). All legs are sampled and refined together (:class:`LegSet`, one
        GEOS nearest-neighbour query a round).
        """
        target = self.clearance if target is None else float(target)
        n = len(legs)
        kappa_max = np.broadcast_to(np.asarray(kappa_max, dtype=float), (n,))
        lam = 1.0 + np.abs(kappa_max) * self.body.reach
        batch = LegSet(legs)
        wheelbase = self.vehicle.wheelbase
        maps, which, frames = [], [], []
        for i, leg in enumerate(legs):
            fine = leg.sample(wheelbase, count=129)
            maps.append((fine.x_frame, fine.s))
            length = float(fine.s[-1])
            count = max(9, int(math.ceil(length / step)) + 1)
            xf = np.interp(np.linspace(0.0, length, count), fine.s, fine.x_frame)
            xf[0], xf[-1] = leg.shape.x_start, leg.shape.x_end
            frames.append(xf)
            which.append(np.full(count, i))
        leg_of = np.concatenate(which)
        xf = np.concatenate(frames)

        def evaluate(w: NDArray[np.int_], x: FloatArray) -> tuple[FloatArray, NDArray[np.int_]]:
            if not x.size:
                return np.zeros(0), np.zeros(0, dtype=np.int64)
            return self.nearest(*batch.poses(w, x))

        d, j = evaluate(leg_of, xf)
        s = np.concatenate([np.interp(f, *m) for f, m in zip(frames, maps)])
        for _ in range(60):
            order = np.lexsort((s, leg_of))
            leg_of, xf, s, d, j = leg_of[order], xf[order], s[order], d[order], j[order]
            same = leg_of[1:] == leg_of[:-1]
            ds = np.diff(s)
            bound = 0.5 * (d[:-1] + d[1:] - lam[leg_of[:-1]] * ds)
            need = np.flatnonzero(same & (bound < target) & (ds > finest)
                                  & (np.minimum(d[:-1], d[1:]) >= target - _AT_TARGET))
            if need.size == 0:
                break
            mid_leg = leg_of[need]
            mid_x = 0.5 * (xf[need] + xf[need + 1])
            mid_s = 0.5 * (s[need] + s[need + 1])
            md, mj = evaluate(mid_leg, mid_x)
            leg_of = np.concatenate([leg_of, mid_leg])
            xf = np.concatenate([xf, mid_x])
            s = np.concatenate([s, mid_s])
            d = np.concatenate([d, md])
            j = np.concatenate([j, mj])
        order = np.lexsort((s, leg_of))
        leg_of, xf, s, d, j = leg_of[order], xf[order], s[order], d[order], j[order]
        same = leg_of[1:] == leg_of[:-1]
        bound = 0.5 * (d[:-1] + d[1:] - lam[leg_of[:-1]] * np.diff(s))
        lower = np.full(n, np.inf)
        np.minimum.at(lower, leg_of[:-1][same], bound[same])
        np.minimum.at(lower, leg_of, d)
        # each leg's smallest sample, refined by golden sections between its neighbours, all legs at once
        first = np.searchsorted(leg_of, np.arange(n), side="left")
        last = np.searchsorted(leg_of, np.arange(n), side="right") - 1
        best = np.array([first[i] + int(np.argmin(d[first[i]:last[i] + 1])) for i in range(n)])
        lo = xf[np.maximum(best - 1, first)]
        hi = xf[np.minimum(best + 1, last)]
        bx, bd, bj = xf[best].copy(), d[best].copy(), j[best].copy()
        ratio = (math.sqrt(5.0) - 1.0) / 2.0
        active = np.flatnonzero((bd > 0.0) & (hi > lo))
        a, b = lo[active], hi[active]
        for _ in range(16):
            if not active.size:
                break
            c1 = b - ratio * (b - a)
            c2 = a + ratio * (b - a)
            dd, jj = evaluate(np.concatenate([active, active]), np.concatenate([c1, c2]))
            d1, d2 = dd[: active.size], dd[active.size:]
            j1, j2 = jj[: active.size], jj[active.size:]
            for cx, cd, cj in ((c1, d1, j1), (c2, d2, j2)):
                better = cd < bd[active]
                bx[active[better]] = cx[better]
                bd[active[better]] = cd[better]
                bj[active[better]] = cj[better]
            left = d1 < d2
            b = np.where(left, c2, b)
            a = np.where(left, a, c1)
        return [LegClearance(float(bd[i]), float(min(lower[i], bd[i])), self.names[int(bj[i])], float(bx[i]))
                for i in range(n)]

    def _index(self, name: int | str) -> int:
        return len(self.blockers) - 1 if name == BOUNDARY else int(name)

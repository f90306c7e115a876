"""The vehicle body, the points the paper traces, and distances between the body and obstacles.

Body frame: ``a`` forward along the body axis from the rear-axle midpoint,
``l`` to the vehicle's left. The body is the rectangle −TB ≤ a ≤ L + TF,
|l| ≤ W/2 (paper Fig. 8); its corners are kept counter-clockwise:
front_right, front_left, rear_left, rear_right. A pose (x, y, heading) places
the body frame in the scene, ``heading`` being the direction the front points.

The paper traces six points (Figs. 9-11): the rear-axle midpoint, the right
rear wheel's contact point (at l = −track/2) and the four corners. In every
scene of ffplan the kerb, where there is one, is on the vehicle's right.

Obstacles are axis-aligned rectangles (:class:`Rect`). :func:`signed_distance`
is exact for convex polygons: the Euclidean distance between body and
obstacle when they are apart, minus the penetration depth (the shortest
translation that separates them, by the separating-axis theorem) when they
overlap, so that it is continuous through contact and zero at a graze.
"""

from __future__ import annotations


import numpy as np
from numpy.typing import ArrayLike, NDArray

from ffplan.minimise import minimize_along  # noqa: F401  (re-exported: the manoeuvres search along legs)
from ffplan.records import record
from ffplan.vehicle import Vehicle

__all__ = [
    "CORNERS",
    "TRACKED_POINTS",
    "body_points",
    "tracked_points",
    "place",
    "body_corners",
    "Rect",
    "signed_distance",
    "signed_distance_to_box",
    "rect_box_signed_distance",
    "BodyBoxDistance",
    "point_rect_distance",
    "minimize_along",
]

FloatArray = NDArray[np.float64]

#: Corner names, counter-clockwise in the body frame.
CORNERS = ("front_right", "front_left", "rear_left", "rear_right")
#: The six points the paper traces, in output order.
TRACKED_POINTS = ("rear_axle", "rear_right_wheel", "front_left", "front_right", "rear_left", "rear_right")


def body_points(vehicle: Vehicle) -> FloatArray:
    """The body corners in the body frame, shape (4, 2), in the order of :data:`CORNERS`."""
    front = vehicle.wheelbase + vehicle.front_overhang
    rear = -vehicle.rear_overhang
    half = 0.5 * vehicle.width
    return np.array([[front, -half], [front, half], [rear, half], [rear, -half]])


def tracked_points(vehicle: Vehicle) -> dict[str, tuple[float, float]]:
    """The six traced points in the body frame (a, l), by name (:data:`TRACKED_POINTS`)."""
    corners = dict(zip(CORNERS, map(tuple, body_points(vehicle))))
    points = {"rear_axle": (0.0, 0.0), "rear_right_wheel": (0.0, -0.5 * vehicle.track_width)}
    return {name: points.get(name) or corners[name] for name in TRACKED_POINTS}


def place(points: ArrayLike, x: ArrayLike, y: ArrayLike, heading: ArrayLike) -> FloatArray:
    """Body-frame points (k, 2) at poses (n,) → scene coordinates, shape (n, k, 2)."""
    pts = np.asarray(points, dtype=float)
    x = np.asarray(x, dtype=float)[..., None]
    y = np.asarray(y, dtype=float)[..., None]
    heading = np.asarray(heading, dtype=float)[..., None]
    c, s = np.cos(heading), np.sin(heading)
    a, l = pts[:, 0], pts[:, 1]
    return np.stack([x + c * a - s * l, y + s * a + c * l], axis=-1)


def body_corners(vehicle: Vehicle, x: ArrayLike, y: ArrayLike, heading: ArrayLike) -> FloatArray:
    """The body's corners at poses (n,), shape (n, 4, 2), counter-clockwise."""
    return place(body_points(vehicle), x, y, heading)


@record(slots=True)
class Rect:
    """An axis-aligned rectangular obstacle (a parked car, a kerb), m."""

    name: str
    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def shifted(self, dx: float = 0.0, dy: float = 0.0) -> "Rect":
        return Rect(self.name, self.x_min + dx, self.x_max + dx, self.y_min + dy, self.y_max + dy)

    def corners(self) -> FloatArray:
        """Shape (4, 2), counter-clockwise from (x_min, y_min)."""
        return np.array(
            [[self.x_min, self.y_min], [self.x_max, self.y_min], [self.x_max, self.y_max], [self.x_min, self.y_max]]
        )

    def as_dict(self) -> dict[str, object]:
        return {"name": self.name, "x_min": self.x_min, "x_max": self.x_max, "y_min": self.y_min, "y_max": self.y_max}


def point_rect_distance(points: ArrayLike, rect: Rect) -> FloatArray:
    """Euclidean distance from points (..., 2) to the rectangle (0 inside)."""
    p = np.asarray(points, dtype=float)
    dx = np.maximum(np.maximum(rect.x_min - p[..., 0], p[..., 0] - rect.x_max), 0.0)
    dy = np.maximum(np.maximum(rect.y_min - p[..., 1], p[..., 1] - rect.y_max), 0.0)
    return np.hypot(dx, dy)


def _point_segment_distance(p: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    ab = b - a
    t = np.clip(np.sum((p - a) * ab, axis=-1) / np.maximum(np.sum(ab * ab, axis=-1), 1e-300), 0.0, 1.0)
    closest = a + t[..., None] * ab
    return np.linalg.norm(p - closest, axis=-1)


def signed_distance(quads: ArrayLike, rect: Rect) -> FloatArray:
    """Signed distance between convex quadrilaterals (..., 4, 2) and ``rect``, shape (...).

    Positive: the Euclidean gap. Negative: minus the penetration depth. Zero: touching.
    """
    return signed_distance_to_box(quads, rect.x_min, rect.x_max, rect.y_min, rect.y_max)


def signed_distance_to_box(
    quads: ArrayLike, x_min: ArrayLike, x_max: ArrayLike, y_min: ArrayLike, y_max: ArrayLike
) -> FloatArray:
    """:func:`signed_distance` to axis-aligned boxes given by bounds that broadcast with ``quads[..., 0, 0]``."""
    q = np.asarray(quads, dtype=float)
    bounds = [np.asarray(v, dtype=float) for v in (x_min, x_max, y_min, y_max)]
    lead = np.broadcast_shapes(q.shape[:-2], *(b.shape for b in bounds))
    q = np.broadcast_to(q, lead + q.shape[-2:])
    x0, x1, y0, y1 = (np.broadcast_to(b, lead) for b in bounds)
    box = np.stack(
        [np.stack([x0, y0], -1), np.stack([x1, y0], -1), np.stack([x1, y1], -1), np.stack([x0, y1], -1)], axis=-2
    )  # (..., 4, 2)
    # separating-axis test on the box's axes and the quadrilateral's two edge directions
    edges = np.roll(q, -1, axis=-2) - q
    normals = np.stack([-edges[..., :2, 1], edges[..., :2, 0]], axis=-1)
    normals = normals / np.linalg.norm(normals, axis=-1, keepdims=True)
    axes = np.concatenate([np.broadcast_to(np.eye(2), lead + (2, 2)), normals], axis=-2)  # (..., 4, 2)
    proj_q = np.einsum("...kd,...ad->...ak", q, axes)
    proj_b = np.einsum("...kd,...ad->...ak", box, axes)
    overlap = np.minimum(proj_q.max(-1) - proj_b.min(-1), proj_b.max(-1) - proj_q.min(-1))
    penetration = overlap.min(axis=-1)
    # exact distance when apart: quad vertices to the box, box vertices to the quad's edges
    dx = np.maximum(np.maximum(x0[..., None] - q[..., 0], q[..., 0] - x1[..., None]), 0.0)
    dy = np.maximum(np.maximum(y0[..., None] - q[..., 1], q[..., 1] - y1[..., None]), 0.0)
    d_q = np.hypot(dx, dy).min(axis=-1)
    a = q[..., None, :, :]
    b = np.roll(q, -1, axis=-2)[..., None, :, :]
    d_b = _point_segment_distance(box[..., :, None, :], a, b).min(axis=(-1, -2))
    return np.where(penetration > 0.0, -penetration, np.minimum(d_q, d_b))


#: Which of the four corners (along a leading axis) take the first of two values: the body's corners
#: front_right, front_left, rear_left, rear_right take a = front, front, −rear, −rear and l = −half, half,
#: half, −half; the box's corners (x0, y0), (x1, y0), (x1, y1), (x0, y1).
_FIRST_TWO = np.array([True, True, False, False])
_FIRST_LAST = np.array([True, False, False, True])
#: Up to this many poses the corners are evaluated together (few numpy calls); beyond, one at a time (fewer
#: operations on large arrays). Both give the same bits.
_FUSED_POSES = 512


def rect_box_signed_distance(
    x: ArrayLike, y: ArrayLike, cos: ArrayLike, sin: ArrayLike,
    front: ArrayLike, rear: ArrayLike, half: ArrayLike,
    x_min: ArrayLike, x_max: ArrayLike, y_min: ArrayLike, y_max: ArrayLike,
) -> FloatArray:
    """:func:`signed_distance` specialised to a rectangular body, elementwise and fast.

    The body is −rear ≤ a ≤ front, |l| ≤ half in the frame at (x, y) with the
    front along (cos, sin); the obstacle is the box [x_min, x_max] × [y_min, y_max].
    All arguments broadcast. Exact: when apart, the distance of two convex
    polygons is that of a vertex of one to the other (each a point-to-box
    distance in the box's own frame); when they overlap, minus the smallest
    overlap over the four separating axes. See :class:`BodyBoxDistance` to
    evaluate one body and box at many poses in turn.
    """
    poses = [np.asarray(v, dtype=float) for v in (x, y, cos, sin)]
    return BodyBoxDistance(front, rear, half, x_min, x_max, y_min, y_max, ndim=max(v.ndim for v in poses))(*poses)


class BodyBoxDistance:
    """:func:`rect_box_signed_distance` of one body and box (m; arrays broadcast), prepared for many calls.

    ``ndim``: the most dimensions the poses passed will have. Calling it with
    poses (x, y, cos, sin) gives the signed distance, shape of everything
    broadcast. For few poses the four corners of each polygon are evaluated
    together along a leading axis (few numpy calls); for many, one corner at a
    time (fewer operations); both give the same bits.
    """

    def __init__(self, front: ArrayLike, rear: ArrayLike, half: ArrayLike, x_min: ArrayLike, x_max: ArrayLike,
                 y_min: ArrayLike, y_max: ArrayLike, *, ndim: int) -> None:
        self.given = [np.asarray(v, dtype=float) for v in (front, rear, half, x_min, x_max, y_min, y_max)]
        self.ndim = max(ndim, *(v.ndim for v in self.given))
        self.size = max(v.size for v in self.given)
        shape = (4,) + (1,) * self.ndim
        first_two, first_last = _FIRST_TWO.reshape(shape), _FIRST_LAST.reshape(shape)
        front, rear, half, x0, x1, y0, y1 = (self._lead(v) for v in self.given)
        # the body's corners in the body frame, the box's in the scene, along the leading axis
        self.a = np.where(first_two, front, -rear)
        self.l = np.where(first_last, -half, half)
        self.bx = np.where(first_last, x0, x1)
        self.by = np.where(first_two, y0, y1)
        self.lead = (front, -rear, half, -half, x0, x1, y0, y1)
        self.ends = tuple(v[0] for v in (front, -rear, half, x0, x1, y0, y1))  # without the leading axis

    def _lead(self, v: FloatArray) -> FloatArray:
        """``v`` with a leading axis of one (and as many more as it needs to broadcast from the right)."""
        return v[(None,) * (self.ndim + 1 - v.ndim)]

    def __call__(self, x: ArrayLike, y: ArrayLike, cos: ArrayLike, sin: ArrayLike) -> FloatArray:
        poses = [np.asarray(v, dtype=float) for v in (x, y, cos, sin)]
        if max(self.size, poses[0].size, poses[1].size, poses[2].size, poses[3].size) > _FUSED_POSES:
            return _rect_box_by_corner(*poses, *self.given)
        x, y, c, s = (self._lead(v) for v in poses)
        low, high = np.minimum.reduce, np.maximum.reduce  # over the corners (what ndarray.min and .max call)
        front, neg_rear, half, neg_half, x0, x1, y0, y1 = self.lead
        a, l = self.a, self.l
        # the body's corners in the scene, and their distances to the box
        px, py = x + a * c - l * s, y + a * s + l * c
        dx = np.maximum(np.maximum(x0 - px, px - x1), 0.0)
        dy = np.maximum(np.maximum(y0 - py, py - y1), 0.0)
        apart = low(np.hypot(dx, dy))
        # the box's corners in the body frame, and their distances to the body
        rel_x, rel_y = self.bx - x, self.by - y
        along = rel_x * c + rel_y * s
        across = -rel_x * s + rel_y * c
        da = np.maximum(np.maximum(neg_rear - along, along - front), 0.0)
        dl = np.maximum(np.maximum(neg_half - across, across - half), 0.0)
        apart = np.minimum(apart, low(np.hypot(da, dl)))
        front, neg_rear, half, x0, x1, y0, y1 = self.ends
        overlap = np.minimum(
            np.minimum(np.minimum(high(px) - x0, x1 - low(px)),
                       np.minimum(high(py) - y0, y1 - low(py))),
            np.minimum(np.minimum(front - low(along), high(along) - neg_rear),
                       np.minimum(half - low(across), high(across) + half)),
        )
        return np.where(overlap > 0.0, -overlap, apart)


def _rect_box_by_corner(
    x: ArrayLike, y: ArrayLike, cos: ArrayLike, sin: ArrayLike,
    front: ArrayLike, rear: ArrayLike, half: ArrayLike,
    x_min: ArrayLike, x_max: ArrayLike, y_min: ArrayLike, y_max: ArrayLike,
) -> FloatArray:
    """:func:`rect_box_signed_distance` one corner at a time: fewer operations, for many poses (the same bits)."""
    x, y, c, s = (np.asarray(v, dtype=float) for v in (x, y, cos, sin))
    front, rear, half = (np.asarray(v, dtype=float) for v in (front, rear, half))
    x0, x1, y0, y1 = (np.asarray(v, dtype=float) for v in (x_min, x_max, y_min, y_max))
    apart = None
    body_x, body_y = [], []
    for a, l in ((front, -half), (front, half), (-rear, half), (-rear, -half)):
        px, py = x + a * c - l * s, y + a * s + l * c
        body_x.append(px)
        body_y.append(py)
        dx = np.maximum(np.maximum(x0 - px, px - x1), 0.0)
        dy = np.maximum(np.maximum(y0 - py, py - y1), 0.0)
        d = np.hypot(dx, dy)
        apart = d if apart is None else np.minimum(apart, d)
    along_lo = along_hi = across_lo = across_hi = None
    for bx, by in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
        a = (bx - x) * c + (by - y) * s  # the box corner in the body frame
        l = -(bx - x) * s + (by - y) * c
        da = np.maximum(np.maximum(-rear - a, a - front), 0.0)
        dl = np.maximum(np.maximum(-half - l, l - half), 0.0)
        apart = np.minimum(apart, np.hypot(da, dl))
        along_lo = a if along_lo is None else np.minimum(along_lo, a)
        along_hi = a if along_hi is None else np.maximum(along_hi, a)
        across_lo = l if across_lo is None else np.minimum(across_lo, l)
        across_hi = l if across_hi is None else np.maximum(across_hi, l)
    bx_lo = np.minimum(np.minimum(body_x[0], body_x[1]), np.minimum(body_x[2], body_x[3]))
    bx_hi = np.maximum(np.maximum(body_x[0], body_x[1]), np.maximum(body_x[2], body_x[3]))
    by_lo = np.minimum(np.minimum(body_y[0], body_y[1]), np.minimum(body_y[2], body_y[3]))
    by_hi = np.maximum(np.maximum(body_y[0], body_y[1]), np.maximum(body_y[2], body_y[3]))
    overlap = np.minimum(
        np.minimum(np.minimum(bx_hi - x0, x1 - bx_lo), np.minimum(by_hi - y0, y1 - by_lo)),
        np.minimum(np.minimum(front - along_lo, along_hi + rear), np.minimum(half - across_lo, across_hi + half)),
    )
    return np.where(overlap > 0.0, -overlap, apart)

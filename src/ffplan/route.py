"""Routes: fitted curves placed in a scene and driven forwards or in reverse.

A *shape* is a path y = f(x) in its own frame, over x_start ≤ x ≤ x_end, with
exact derivatives up to the third (a :class:`~ffplan.curves.ParallelTransfer`,
a :class:`Straight`, or any object with the same members). A :class:`Leg` places
a shape in the scene (a rotation ``angle`` about the scene origin followed by a
shift to ``origin``) and says whether the vehicle drives it forwards or in
reverse; the vehicle always travels towards increasing x of the shape's frame.
A :class:`Route` is a sequence of legs.

Conventions, for every sample of a leg:

* ``travel_heading`` is the direction of motion of the rear-axle midpoint,
  ``angle + atan y'`` (eq. 2, rotated into the scene);
* ``heading`` is the direction the vehicle's front points: the travel heading,
  or that plus π when reversing;
* ``curvature`` κ = y''/(1 + y'²)^{3/2} (eq. 4) is signed with respect to the
  direction of travel (positive: the path turns left as seen travelling);
* ``steer`` φ is the steering angle, positive to the vehicle's left:
  φ = atan(L·κ) forwards and φ = −atan(L·κ) in reverse (eq. 3, 5 with the
  kinematics θ̇ = u1·tan φ / L, u1 < 0 when reversing);
* ``dsteer_ds`` is dφ/ds along the distance travelled, from the exact y'''.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ffplan.records import record

__all__ = ["Shape", "Straight", "Pose", "Leg", "LegSamples", "Route", "RouteSamples", "wrap_angle"]

FloatArray = NDArray[np.float64]

# 5-point Gauss-Legendre nodes and weights on [0, 1], for arc length (closed forms on [-1, 1],
# rather than numpy.polynomial, whose import pulls in numpy.ma: 15 ms of every start).
_A, _B = math.sqrt(5.0 - 2.0 * math.sqrt(10.0 / 7.0)) / 3.0, math.sqrt(5.0 + 2.0 * math.sqrt(10.0 / 7.0)) / 3.0
_WA, _WB = (322.0 + 13.0 * math.sqrt(70.0)) / 900.0, (322.0 - 13.0 * math.sqrt(70.0)) / 900.0
_GL_NODES = 0.5 * (np.array([-_B, -_A, 0.0, _A, _B]) + 1.0)
_GL_WEIGHTS = 0.5 * np.array([_WB, _WA, 128.0 / 225.0, _WA, _WB])


class Shape(Protocol):
    """A path y = f(x) in its own frame with exact derivatives."""

    @property
    def x_start(self) -> float: ...

    @property
    def x_end(self) -> float: ...

    def y(self, x: ArrayLike) -> FloatArray: ...

    def dy(self, x: ArrayLike) -> FloatArray: ...

    def d2y(self, x: ArrayLike) -> FloatArray: ...

    def d3y(self, x: ArrayLike) -> FloatArray: ...


@record(slots=True)
class Straight:
    """A straight line y = 0 over 0 ≤ x ≤ length."""

    length: float

    @property
    def x_start(self) -> float:
        return 0.0

    @property
    def x_end(self) -> float:
        return self.length

    def y(self, x: ArrayLike) -> FloatArray:
        return np.zeros_like(np.asarray(x, dtype=float))

    dy = y
    d2y = y
    d3y = y


def wrap_angle(angle: ArrayLike) -> FloatArray:
    """An angle in radians wrapped into (−π, π]."""
    a = np.asarray(angle, dtype=float)
    wrapped = np.remainder(a + np.pi, 2.0 * np.pi) - np.pi
    return np.where(wrapped == -np.pi, np.pi, wrapped)


@record(slots=True)
class Pose:
    """A configuration: rear-axle midpoint (x, y) in metres, ``heading`` of the front in radians."""

    x: float
    y: float
    heading: float

    @property
    def heading_deg(self) -> float:
        return math.degrees(float(wrap_angle(self.heading)))


@record
class LegSamples:
    """One leg sampled along its frame's x (arrays of shape (n,)); see the module docstring."""

    x_frame: FloatArray
    x: FloatArray
    y: FloatArray
    s: FloatArray
    travel_heading: FloatArray
    heading: FloatArray
    curvature: FloatArray
    steer: FloatArray
    dsteer_ds: FloatArray
    direction: int  # +1 forwards, −1 in reverse


@record(slots=True)
class Leg:
    """A shape placed in the scene and driven forwards or in reverse.

    Parameters
    ----------
    shape : Shape
        The path in its own frame.
    origin : tuple of float
        Where the shape frame's origin lies in the scene, m.
    angle : float
        Rotation of the shape frame in the scene, radians.
    reverse : bool
        True when the vehicle drives the leg backwards (its front points
        against the direction of travel).
    label : str
        A name for tables and pictures ("transfer", "return", ...).
    """

    shape: Shape
    origin: tuple[float, float] = (0.0, 0.0)
    angle: float = 0.0
    reverse: bool = False
    label: str = ""

    @property
    def direction(self) -> int:
        return -1 if self.reverse else 1

    def to_scene(self, xf: ArrayLike, yf: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Shape-frame coordinates to scene coordinates."""
        c, s = math.cos(self.angle), math.sin(self.angle)
        xf = np.asarray(xf, dtype=float)
        yf = np.asarray(yf, dtype=float)
        return self.origin[0] + c * xf - s * yf, self.origin[1] + s * xf + c * yf

    def _pose_at(self, xf: float) -> Pose:
        x, y = self.to_scene(xf, self.shape.y(xf))
        travel = self.angle + math.atan(float(self.shape.dy(xf)))
        return Pose(float(x), float(y), travel + (math.pi if self.reverse else 0.0))

    @property
    def start_pose(self) -> Pose:
        return self._pose_at(self.shape.x_start)

    @property
    def end_pose(self) -> Pose:
        return self._pose_at(self.shape.x_end)

    def poses(self, x_frame: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Rear-axle midpoint (x, y) and front heading at frame positions ``x_frame`` (any shape), cheaply."""
        xf = np.asarray(x_frame, dtype=float)
        x, y = self.to_scene(xf, self.shape.y(xf))
        heading = self.angle + np.arctan(self.shape.dy(xf)) + (np.pi if self.reverse else 0.0)
        return x, y, heading

    def arc_length(self) -> float:
        """Length of the leg along the path, m."""
        return float(self.sample(1.0, count=257).s[-1])

    def frame_samples(self, count: int) -> FloatArray:
        return np.linspace(self.shape.x_start, self.shape.x_end, max(2, int(count)))

    def sample(self, wheelbase: float, *, count: int | None = None, step: float | None = None, x_frame: ArrayLike | None = None) -> LegSamples:
        """Sample the leg at ``count`` points, or every ``step`` m of frame x, or at given frame x values."""
        if x_frame is not None:
            xf = np.asarray(x_frame, dtype=float)
        else:
            span = self.shape.x_end - self.shape.x_start
            if count is None:
                count = max(2, math.ceil(span / (step or 0.05) - 1e-9) + 1)
            xf = self.frame_samples(count)
        shape = self.shape
        d1 = shape.dy(xf)
        d2 = shape.d2y(xf)
        d3 = shape.d3y(xf)
        grow = 1.0 + d1 * d1
        kappa = d2 / grow**1.5
        dkappa_ds = (d3 * grow - 3.0 * d1 * d2 * d2) / grow**3  # (dκ/dx)·(dx/ds)
        direction = self.direction
        steer = direction * np.arctan(wheelbase * kappa)
        dsteer_ds = direction * wheelbase * dkappa_ds / (1.0 + (wheelbase * kappa) ** 2)
        # arc length: Gauss-Legendre on each interval between samples
        if xf.size > 1:
            left = xf[:-1, None]
            width = np.diff(xf)[:, None]
            nodes = left + width * _GL_NODES[None, :]
            speed = np.sqrt(1.0 + shape.dy(nodes) ** 2)
            pieces = (speed * _GL_WEIGHTS[None, :]).sum(axis=1) * width[:, 0]
            s = np.concatenate([[0.0], np.cumsum(pieces)])
        else:
            s = np.zeros_like(xf)
        x, y = self.to_scene(xf, shape.y(xf))
        travel = self.angle + np.arctan(d1)
        heading = travel + (np.pi if self.reverse else 0.0)
        return LegSamples(xf, x, y, s, travel, heading, kappa, steer, dsteer_ds, direction)


@record
class RouteSamples:
    """A route sampled leg after leg (arrays of shape (n,)); ``s`` is the distance travelled from the start.

    Where one leg ends and the next begins the pose repeats (the steering may
    differ: it changes there at standstill).
    """

    leg: NDArray[np.int_]
    x: FloatArray
    y: FloatArray
    s: FloatArray
    heading: FloatArray
    curvature: FloatArray
    steer: FloatArray
    dsteer_ds: FloatArray
    direction: NDArray[np.int_]


@record
class Route:
    """A sequence of legs, each starting where the previous one ended."""

    legs: tuple[Leg, ...]

    def __init__(self, legs: Sequence[Leg]) -> None:
        object.__setattr__(self, "legs", tuple(legs))
        if not self.legs:
            raise ValueError("a route needs at least one leg")

    @property
    def start_pose(self) -> Pose:
        return self.legs[0].start_pose

    @property
    def end_pose(self) -> Pose:
        return self.legs[-1].end_pose

    def sample(self, wheelbase: float, step: float = 0.05) -> RouteSamples:
        """Sample every leg about every ``step`` metres of frame x."""
        parts = [leg.sample(wheelbase, step=step) for leg in self.legs]
        offsets = np.cumsum([0.0] + [p.s[-1] for p in parts[:-1]])
        return RouteSamples(
            leg=np.concatenate([np.full(p.x.size, i) for i, p in enumerate(parts)]),
            x=np.concatenate([p.x for p in parts]),
            y=np.concatenate([p.y for p in parts]),
            s=np.concatenate([p.s + o for p, o in zip(parts, offsets)]),
            heading=np.concatenate([p.heading for p in parts]),
            curvature=np.concatenate([p.curvature for p in parts]),
            steer=np.concatenate([p.steer for p in parts]),
            dsteer_ds=np.concatenate([p.dsteer_ds for p in parts]),
            direction=np.concatenate([np.full(p.x.size, p.direction) for p in parts]),
        )

    @property
    def length(self) -> float:
        """Total distance travelled, m."""
        return sum(leg.arc_length() for leg in self.legs)

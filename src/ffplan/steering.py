"""Heading, curvature and steering along a path, and the minimum length X_min.

For a path y = f(x) of the rear-axle midpoint (paper §2):

* heading            θ = atan y'                              (eq. 2)
* turning radius     R = (1 + y'²)^{3/2} / y''                (eq. 4)
* curvature          κ = 1/R = y'' / (1 + y'²)^{3/2}
* steering angle     φ = atan(L/R) = atan(L·κ)                (eq. 3, 5)

for travel in the +x direction. The steering limit |φ| ≤ φmax (eq. 18) gives
each curve a minimum transfer length X_min for a given offset Y (§4.2): the X
at which the largest |φ| along the path equals φmax. It depends on the vehicle
and offset only through t = Y·tan φmax / L, and X_min = Y·k2(t).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ffplan.curves import Curve, ParallelTransfer, get_curve
from ffplan.records import record
from ffplan.vehicle import Vehicle

__all__ = [
    "heading",
    "curvature",
    "turning_radius",
    "steer_angle",
    "PeakSteer",
    "peak_steer",
    "XMin",
    "x_min",
    "x_min_for",
    "x_min_array",
    "PathSamples",
    "sample_path",
]

FloatArray = NDArray[np.float64]


def heading(transfer: ParallelTransfer, x: ArrayLike) -> FloatArray:
    """θ(x) = atan y'(x), radians (eq. 2)."""
    return np.arctan(transfer.dy(x))


def curvature(transfer: ParallelTransfer, x: ArrayLike) -> FloatArray:
    """κ(x) = y'' / (1 + y'²)^{3/2}, 1/m, positive turning left (eq. 4)."""
    slope = transfer.dy(x)
    return transfer.d2y(x) / (1.0 + slope * slope) ** 1.5


def turning_radius(transfer: ParallelTransfer, x: ArrayLike) -> FloatArray:
    """R(x) = 1/κ, m (eq. 4); infinite where the path is straight."""
    kappa = curvature(transfer, x)
    with np.errstate(divide="ignore"):
        return np.where(kappa == 0.0, np.inf, 1.0 / kappa)


def steer_angle(transfer: ParallelTransfer, x: ArrayLike, wheelbase: float) -> FloatArray:
    """φ(x) = atan(L·κ(x)), radians, for travel in +x (eq. 3, 5)."""
    return np.arctan(wheelbase * curvature(transfer, x))


@record(slots=True)
class PeakSteer:
    """Where along a transfer the steering is largest, and how large.

    Attributes
    ----------
    x : float
        Position of the first peak, m (a second sits at X − x, mirrored).
    k1 : float
        x / X, in [0, ½].
    curvature : float
        |κ| at the peak, 1/m.
    steer : float
        |φ| at the peak, radians.
    """

    x: float
    k1: float
    curvature: float
    steer: float

    @property
    def steer_deg(self) -> float:
        return math.degrees(self.steer)


def peak_steer(transfer: ParallelTransfer, wheelbase: float) -> PeakSteer:
    """The largest |φ| along ``transfer``, computed exactly (the stationary point of eq. 19, or an end).

    Not read off a sample grid: the curve locates its peak of curvature
    (:meth:`ffplan.curves.Curve.peak_u`).
    """
    curve = transfer.curve
    k1 = float(curve.peak_u(transfer.ratio))
    kappa = abs(float(curvature(transfer, k1 * transfer.length)))
    return PeakSteer(x=k1 * transfer.length, k1=k1, curvature=kappa, steer=math.atan(wheelbase * kappa))


def x_min_array(
    curve: Curve | str, wheelbase: ArrayLike, offset: ArrayLike, max_steer: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """X_min over arrays of vehicles and offsets (broadcast), for batch work.

    Parameters
    ----------
    curve : Curve or str
    wheelbase : array_like
        L, m.
    offset : array_like
        Y, m.
    max_steer : array_like
        φmax, radians.

    Returns
    -------
    x_min, k1, k2 : ndarray
        X_min (m), the relative position x/X of the peak steering, and X_min/Y.
    """
    curve = get_curve(curve)
    offset = np.asarray(offset, dtype=float)
    t = offset * np.tan(np.asarray(max_steer, dtype=float)) / np.asarray(wheelbase, dtype=float)
    k2, k1 = curve.k2_at_limit(t)
    return offset * k2, k1, k2


@record(slots=True)
class XMin:
    """The minimum transfer length of one curve for one vehicle and offset (§4.2).

    Attributes
    ----------
    curve : Curve
    vehicle : str
    wheelbase, offset : float
        L and Y, m.
    max_steer_deg : float
        The steering limit used, degrees.
    r_min : float
        L / tan φmax, m.
    x_min : float
        X_min, m.
    k1 : float
        x/X at which the steering peaks (0 for the cubic and cosine: at the ends).
    k2 : float
        X_min / Y.
    """

    curve: Curve
    vehicle: str
    wheelbase: float
    offset: float
    max_steer_deg: float
    r_min: float
    x_min: float
    k1: float
    k2: float

    def __repr__(self) -> str:
        return (f"XMin({self.vehicle or 'vehicle'}, {self.curve.name}: X_min {self.x_min:.2f} m at Y {self.offset:.2f} m, "
                f"φmax {self.max_steer_deg:g}°)")

    def __float__(self) -> float:
        return self.x_min

    @property
    def transfer(self) -> ParallelTransfer:
        """The transfer of length X_min."""
        return ParallelTransfer(self.curve, self.x_min, self.offset)

    def as_dict(self) -> dict[str, object]:
        return {
            "vehicle": self.vehicle,
            "curve": self.curve.name,
            "offset": self.offset,
            "wheelbase": self.wheelbase,
            "max_steer_deg": self.max_steer_deg,
            "r_min": self.r_min,
            "x_min": self.x_min,
            "k1": self.k1,
            "k2": self.k2,
            "equation": self.curve.x_min_equation,
            "continuous_steering": self.curve.continuous_steering,
        }


def x_min(
    curve: Curve | str, *, wheelbase: float, offset: float, max_steer_deg: float, vehicle: str = ""
) -> XMin:
    """X_min of ``curve`` for wheelbase L, offset Y and steering limit φmax (degrees).

    Cubic: eq. 22, X_min = √(6LY / tan φmax). Cosine: eq. 23,
    X_min = π√(LY / (2 tan φmax)). Quintic: the exact X at which the peak of
    eq. 19/20 reaches φmax (eq. 21 is unusable as printed). The steering at the
    returned X_min equals the limit to rounding.
    """
    curve = get_curve(curve)
    max_steer = math.radians(max_steer_deg)
    xm, k1, k2 = x_min_array(curve, wheelbase, offset, max_steer)
    return XMin(
        curve=curve,
        vehicle=vehicle,
        wheelbase=float(wheelbase),
        offset=float(offset),
        max_steer_deg=float(max_steer_deg),
        r_min=wheelbase / math.tan(max_steer),
        x_min=float(xm),
        k1=float(k1),
        k2=float(k2),
    )


def x_min_for(vehicle: Vehicle, curve: Curve | str, offset: float | None = None) -> XMin:
    """X_min of ``curve`` for ``vehicle`` at ``offset`` (default: the vehicle's own offset)."""
    return x_min(
        curve,
        wheelbase=vehicle.wheelbase,
        offset=vehicle.offset if offset is None else offset,
        max_steer_deg=vehicle.max_steer_deg,
        vehicle=vehicle.name,
    )


@record(slots=True)
class PathSamples:
    """A path sampled along x (all arrays of shape (n,)).

    Attributes
    ----------
    x, y : ndarray
        Rear-axle midpoint, m.
    heading : ndarray
        θ, radians (eq. 2).
    curvature : ndarray
        κ, 1/m (eq. 4).
    steer : ndarray
        φ, radians (eq. 3, 5).
    """

    x: FloatArray
    y: FloatArray
    heading: FloatArray
    curvature: FloatArray
    steer: FloatArray


def sample_path(transfer: ParallelTransfer, wheelbase: float, step: float) -> PathSamples:
    """Sample ``transfer`` every ``step`` metres along x (both ends included)."""
    count = max(2, math.ceil(transfer.length / step - 1e-9) + 1)
    x = np.linspace(0.0, transfer.length, count)
    kappa = curvature(transfer, x)
    return PathSamples(
        x=x,
        y=transfer.y(x),
        heading=heading(transfer, x),
        curvature=kappa,
        steer=np.arctan(wheelbase * kappa),
    )

"""The shortest gap any single reverse move can park in: the one-move limit.

Derivation
----------
Steering limited to |φ| ≤ φmax bounds the path's radius from below by
R = L / tan φmax (eq. 3-5). The tightest one-move park is the two-arc S-curve
(arcs of radius R, the steering reversed at the inflection; Choi, Boussard and
d'Andréa-Novel, IFAC 2011; Blackburn 2009). Its gap is set by the final arc,
which ends in the parked pose.

Frame: the parked pose, the rear-axle midpoint at the origin, the front towards
car 1 (+x), the road to the left (+y), the kerb to the right. The parked cars
(width Wp, kerb-side edges aligned with the vehicle's) occupy the band
−W/2 ≤ y ≤ Wp − W/2. The final arc turns about C = (0, R); going back in time
the body rotates about C by a growing angle θ ≥ 0 (the front towards the road).

Car 1 (rear edge at x = d). The body point farthest from C is the front kerb-side
corner P = (L + TF, −W/2), at r_P = √((R + W/2)² + (L + TF)²). The whole body
stays in the disc of radius r_P about C, and the rotation sweeps P along that
circle, so the park keeps the clearance c to car 1 exactly when the point of
car 1 nearest to C is at least r_P + c away. Let h = R + W/2 − Wp, the height of
C above the band.

* h ≥ 0: the nearest point is car 1's rear road-side corner Q = (d, Wp − W/2),
  at √(d² + h²) from C: d ≥ √((r_P + c)² − h²).
* h < 0 (the parked car is wider than R + W/2: C lies within car 1's lateral
  band): the nearest point is on car 1's rear edge, straight ahead of C, at d:
  d ≥ r_P + c. Both cases: h clamped at 0.

Car 2 (front edge at x = −e). At the parked pose the rear bumper needs e ≥ TB + c.
When R < W/2 the centre C lies inside the body, and the rear road-side corner
(−TB, W/2), at ρ = √(TB² + (W/2 − R)²) from C, starts above C and passes straight
behind it (after a rotation atan((W/2 − R)/TB)): it swings behind the rear bumper
by up to ρ − TB. Against car 2 the same argument as for car 1 gives
e ≥ √((ρ + c)² − h²) (h clamped at 0 again: the nearest point of car 2 to C is its
front road-side corner when C is above the band, its front edge otherwise),
the swing being attained when the final arc turns at least that far.

The limit is gap = d + e:

    one_move_limit = √((r_P + c)² − h²) + max(TB + c, √((ρ + c)² − h²) if R < W/2),
    h = max(R + W/2 − Wp, 0),

which for c = 0, Wp = W and R ≥ W/2 is TB + √((L + TF)² + 2·R·W).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["one_move_gap", "one_move_sides"]

FloatArray = NDArray[np.float64]


def one_move_sides(
    wheelbase: ArrayLike,
    front_overhang: ArrayLike,
    rear_overhang: ArrayLike,
    width: ArrayLike,
    max_steer: ArrayLike,
    parked_width: ArrayLike,
    clearance: ArrayLike = 0.0,
) -> tuple[FloatArray, FloatArray]:
    """The two parts (d, e) of the one-move limit (see the module docstring), arrays broadcast, m.

    Parameters
    ----------
    wheelbase, front_overhang, rear_overhang, width : array_like
        L, TF, TB, W of the parking vehicle, m.
    max_steer : array_like
        φmax, radians.
    parked_width : array_like
        Wp, the parked cars' width, m.
    clearance : array_like
        c, kept to both parked cars, m.

    Returns
    -------
    d : ndarray
        Smallest distance from the parked rear-axle midpoint to car 1's rear edge, m.
    e : ndarray
        Smallest distance from the parked rear-axle midpoint to car 2's front edge, m.
    """
    L, TF, TB, W, phi, Wp, c = (np.asarray(v, dtype=float) for v in
                                (wheelbase, front_overhang, rear_overhang, width, max_steer, parked_width, clearance))
    R = L / np.tan(phi)
    half = 0.5 * W
    h = np.maximum(R + half - Wp, 0.0)
    r_p = np.hypot(R + half, L + TF)
    d = np.sqrt(np.maximum((r_p + c) ** 2 - h**2, 0.0))
    rho = np.hypot(TB, np.maximum(half - R, 0.0))
    swing = np.sqrt(np.maximum((rho + c) ** 2 - h**2, 0.0))
    e = np.where(R < half, np.maximum(TB + c, swing), TB + c)
    return d, e


def one_move_gap(
    wheelbase: ArrayLike,
    front_overhang: ArrayLike,
    rear_overhang: ArrayLike,
    width: ArrayLike,
    max_steer: ArrayLike,
    parked_width: ArrayLike,
    clearance: ArrayLike = 0.0,
) -> FloatArray:
    """The one-move limit d + e (see :func:`one_move_sides`), m."""
    d, e = one_move_sides(wheelbase, front_overhang, rear_overhang, width, max_steer, parked_width, clearance)
    return d + e

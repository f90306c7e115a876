"""When the two-arc park reaches the one-move limit, and the offset at which it does.

The two arcs of R_min (:mod:`ffplan.curves.arcs`) park in the one-move limit
gap TB + c + √((r_P + c)² − h²) when the front kerb-side corner passes car 1
during the second arc. At a small offset the first arc is too short: the body
comes closest to car 1 while still on the first arc (the park's contact sits
at u = x/X < ½), and the gap is longer. The gap falls as the offset grows
until it meets the limit; the offset where it does is found by bisection on
the exact park geometry.
"""

from __future__ import annotations

import numpy as np

from ffplan.curves.arcs import ARCS

__all__ = ["arcs_limit_offset", "LIMIT_TOLERANCE"]

#: A two-arc gap within this of the one-move limit reaches it, m.
LIMIT_TOLERANCE = 1e-4
_STEPS = 40


def arcs_limit_offset(*, wheelbase: float, front_overhang: float, rear_overhang: float, width: float,
                      max_steer: float, parked_width: float, clearance: float) -> float:
    """The smallest offset Y (m) at which the two-arc park needs no more than the one-move limit.

    Searched over (Wp + c, 2R_min): the start pose must clear the parked line
    by c, and the arcs exist for Y < 2R_min. NaN when no offset there reaches it.
    """
    from ffplan.manoeuvres.parking import limits_arrays

    radius = wheelbase / np.tan(max_steer)

    def excess(offset: np.ndarray) -> np.ndarray:
        out = limits_arrays(ARCS.name, wheelbase=wheelbase, front_overhang=front_overhang,
                            rear_overhang=rear_overhang, width=width, max_steer=max_steer,
                            parked_width=parked_width, offset=offset, clearance=clearance, contact=False)
        return out["gap_min"] - out["one_move_limit"]

    lo = parked_width + clearance
    hi = 2.0 * radius * (1.0 - 1e-9)
    if not lo < hi or excess(np.array([hi]))[0] > LIMIT_TOLERANCE:
        return float("nan")
    lo_a, hi_a = np.array([lo]), np.array([hi])
    for _ in range(_STEPS):
        mid = 0.5 * (lo_a + hi_a)
        reached = excess(mid) <= LIMIT_TOLERANCE
        hi_a = np.where(reached, mid, hi_a)
        lo_a = np.where(reached, lo_a, mid)
    return float(hi_a[0])

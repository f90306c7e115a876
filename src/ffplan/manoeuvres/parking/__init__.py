"""Reverse parking between two parked cars, and moving off from behind one (paper §4.3).

The geometry (frames, limits, exactness) is in :mod:`ffplan.manoeuvres.geometry`;
this module chooses curves and lengths, places the start, and reports.

Terms (the paper's symbols in brackets; metres):

* ``gap`` [Δx2]: from car 1's rear edge to car 2's front edge.
* ``start_offset`` [Δx1]: where car 1's rear edge lies ahead of the start
  position of the rear-axle midpoint, along x.
* ``start_offset_max`` [Δx1_max]: the largest start offset that keeps the
  clearance c to car 1 along the whole manoeuvre (exact, the whole body).
* ``start_offset_max_corner``: the paper's own test (eq. 24-28), corner P
  grazing corner Q, no clearance.
* ``gap_min`` [Δx2_min]: the smallest gap that admits the park with the
  clearance c to both cars (eq. 30-31, with the sign of eq. 31's clearance
  term corrected: the documented correction).
* ``exit_gap_min`` [Δx3_min]: the smallest space ahead of a parked vehicle
  (from its front to the next car's rear) for moving off with the same curve
  and clearance; eq. 32 (Δx2_min − TL) when the clearance is zero.
* ``one_move_limit``: the shortest gap any single reverse manoeuvre with the
  same steering limit can use (arcs of radius R_min; Choi, Boussard and
  d'Andréa-Novel, IFAC 2011), with the same clearance:
  TB + c + √((r_P + c)² − h²), r_P = √((R_min + W/2)² + (L + TF)²), h = max(R_min + W/2 − Wp, 0),
  which is TB + √((L + TF)² + 2·R_min·W) for c = 0 and parked cars as wide as the vehicle.
"""

from __future__ import annotations

from ffplan.manoeuvres.parking.limits import (
    _GROUP_ROWS,
    _LONGEST,
    CORNER_TOLERANCE,
    TIE_TOLERANCE,
    CurveLimits,
    _curve_limits_row,
    _one_move,
    contact_limits,
    curve_limits,
    limits_arrays,
    one_move_limit,
)
from ffplan.manoeuvres.parking.plans import (
    KERB_DEPTH,
    Clearances,
    MoveOffPlan,
    ParkPlan,
    _json_value,
    plan_moveoff,
    plan_park,
)
from ffplan.manoeuvres.parking.rows import AUTO, Rows, _clearance_rows, _pairs, _select, moveoff_rows, park_rows

__all__ = [
    "CurveLimits",
    "ParkPlan",
    "MoveOffPlan",
    "limits_arrays",
    "curve_limits",
    "one_move_limit",
    "plan_park",
    "plan_moveoff",
    "KERB_DEPTH",
    "TIE_TOLERANCE",
]


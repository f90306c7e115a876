"""Table I of the paper, computed exactly, beside the printed values.

For the three built-in vehicles and the three curves: R_min, Y, X_min,
Δx1_max, Δx2_min and Δx3_min at X = X_min, with a chosen clearance (default
0: the geometric limits; the paper's printed columns use none).
"""

from __future__ import annotations

import math

from ffplan.curves import curve_names
from ffplan.manoeuvres.parking import CurveLimits, curve_limits
from ffplan.paper import TABLE_ONE
from ffplan.profiles import resolve_vehicle
from ffplan.records import record

__all__ = ["TableRow", "table_one", "COLUMNS", "ROUNDING"]

#: The compared quantities, in the paper's order, with their symbols.
COLUMNS = {
    "r_min": "R_min",
    "offset": "Y",
    "x_min": "X_min",
    "start_offset_max": "Δx1_max",
    "gap_min": "Δx2_min",
    "exit_gap_min": "Δx3_min",
}
#: A printed value (two decimals) agrees when within half a unit of its last digit, plus a hair.
ROUNDING = 0.005 + 1e-9


@record
class TableRow:
    """One vehicle and curve: the computed values, the printed ones, and where they differ."""

    vehicle: str
    curve: str
    clearance: float
    computed: dict[str, float]
    printed: dict[str, float]
    limits: CurveLimits

    @property
    def difference(self) -> dict[str, float]:
        return {k: self.computed[k] - self.printed[k] for k in COLUMNS}

    @property
    def flagged(self) -> list[str]:
        """Quantities whose printed value differs from the computed one beyond rounding."""
        return [k for k, d in self.difference.items() if abs(d) > ROUNDING]

    def as_dict(self) -> dict[str, object]:
        return {
            "vehicle": self.vehicle,
            "curve": self.curve,
            "clearance": self.clearance,
            **self.computed,
            "start_offset_max_corner": self.limits.start_offset_max_corner,
            "one_move_limit": self.limits.one_move_limit,
            "paper": self.printed,
            "difference": self.difference,
            "flagged": self.flagged,
        }


def table_one(clearance: float = 0.0) -> list[TableRow]:
    """Table I recomputed: 3 vehicles × 3 curves, at X = X_min, clearance ``clearance`` to both cars."""
    rows = []
    for name, printed in TABLE_ONE.items():
        vehicle = resolve_vehicle(name)
        paper = curve_names(paper=True)  # Table I: the paper's three, whatever else is registered
        limits = curve_limits(vehicle, paper, clearance=clearance, length=None)
        for curve, lim in zip(paper, limits):
            # the table is at X_min, the paper's convention, even where a longer X would need a shorter gap
            if not math.isclose(lim.length, lim.x_min, rel_tol=1e-12):
                (lim,) = curve_limits(vehicle, curve, clearance=clearance, length=lim.x_min)
            computed = {
                "r_min": vehicle.r_min,
                "offset": vehicle.offset,
                "x_min": lim.x_min,
                "start_offset_max": lim.start_offset_max,
                "gap_min": lim.gap_min,
                "exit_gap_min": lim.exit_gap_min,
            }
            paper = {
                "r_min": printed["r_min"],
                "offset": printed["offset"],
                **{k: printed[k][curve] for k in ("x_min", "start_offset_max", "gap_min", "exit_gap_min")},
            }
            rows.append(TableRow(name, curve, clearance, computed, paper, lim))
    return rows

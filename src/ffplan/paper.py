"""The paper's printed values, kept as data for labelled comparison only (never as results).

Wang & Cartmell (1998), Table I: dimensions of the three typical vehicles and
R_min, X_min, Δx1_max, Δx2_min, Δx3_min for φmax = 40° and the given Y, per
curve (quintic, cubic, cosine = "triangular"). Known problems, found by recomputing
them: the car's R_min (2.38) is a misprint for 2.860; the quintic X_min
values are 0.5-1 % above the exact threshold; the truck's cosine X_min (11.37)
disagrees with eq. 23 (11.30); the printed Δx2_min equals X_min + TB − Δx1_max
of the same column (no clearance term).
"""

from __future__ import annotations

__all__ = ["TABLE_ONE", "TABLE_ONE_NOTES"]

#: Printed values by vehicle, then quantity, then curve (metres).
TABLE_ONE: dict[str, dict[str, object]] = {
    "truck": {
        "r_min": 7.39,
        "offset": 3.5,
        "x_min": {"quintic": 11.86, "cubic": 12.46, "cosine": 11.37},
        "start_offset_max": {"quintic": 1.41, "cubic": 2.14, "cosine": 1.32},
        "gap_min": {"quintic": 12.95, "cubic": 12.82, "cosine": 12.55},
        "exit_gap_min": {"quintic": 2.95, "cubic": 2.82, "cosine": 2.55},
    },
    "car": {
        "r_min": 2.38,
        "offset": 2.4,
        "x_min": {"quintic": 6.00, "cubic": 6.42, "cosine": 5.82},
        "start_offset_max": {"quintic": 1.27, "cubic": 1.72, "cosine": 1.31},
        "gap_min": {"quintic": 5.53, "cubic": 5.50, "cosine": 5.31},
        "exit_gap_min": {"quintic": 1.73, "cubic": 1.70, "cosine": 1.51},
    },
    "robot": {
        "r_min": 1.31,
        "offset": 2.0,
        "x_min": {"quintic": 3.58, "cubic": 3.97, "cosine": 3.60},
        "start_offset_max": {"quintic": 0.80, "cubic": 0.96, "cosine": 0.79},
        "gap_min": {"quintic": 2.98, "cubic": 3.21, "cosine": 3.01},
        "exit_gap_min": {"quintic": 1.48, "cubic": 1.71, "cosine": 1.51},
    },
}

#: What recomputing the printed columns shows, for captions.
TABLE_ONE_NOTES: dict[str, str] = {
    "r_min": "car: printed 2.38 is a misprint (L / tan 40° = 2.860)",
    "x_min": "quintic: printed values sit 0.5-1 % above the exact threshold; truck cosine: eq. 23 gives 11.30, printed 11.37",
    "start_offset_max": "printed values lie 0-0.11 m below the exact grazing offset at the printed X; the paper does not say which clearance they include",
    "gap_min": "printed = X_min + TB - Δx1_max of the same column, without a clearance term",
    "exit_gap_min": "printed = Δx2_min - TL (eq. 32)",
}

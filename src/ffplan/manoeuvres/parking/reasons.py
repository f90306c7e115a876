"""The sentences of the parking answers: why a park or a move-off is (not) feasible."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def _digits(difference: float) -> int:
    """Decimals that show a shortfall: centimetres, or finer when it is smaller than that."""
    size = abs(difference)
    return 2 if size >= 0.01 else 3 if size >= 0.001 else 4


def _m(value: float, digits: int | bool = 2) -> str:
    """A length for a sentence, with ``digits`` decimals (True: 3)."""
    digits = 3 if digits is True else 2 if digits is False else digits
    return f"{value:.{digits}f}"



def _beside_words(v: dict[str, FloatArray], i: int, which: str) -> str:
    gap, c, wp = v["Y"][i] - v["Wp"][i], v["c"][i], v["Wp"][i]
    where = (f"{-gap:.2f} m inside the parked line" if gap < 0 else
             f"only {gap:.2f} m from the parked line, less than the clearance {c:.2f} m")
    return (f"the offset {v['Y'][i]:.2f} m leaves the {which} {where}: beside parked cars {wp:.2f} m wide the "
            f"offset must be at least {wp + c:.2f} m")


def _steer_reason(name: str, length: float, peak: float, limit: float, x_min: float) -> str:
    if not math.isfinite(x_min):
        return f"the {name} curve has no transfer at this offset (two arcs need an offset below 2·R_min)"
    return (f"the {name} transfer of length {length:.2f} m needs {math.degrees(peak):.1f}° of steering; "
            f"the limit is {math.degrees(limit):g}° (X_min = {x_min:.2f} m)")


def _kerb_words(name: str, length: float, swing: float, kerb: float, clearance: float) -> str:
    return (f"the {name} transfer ({length:.2f} m) swings {swing:.3f} m beyond the parked line; with a clearance "
            f"of {clearance:.2f} m the kerb must be at least {swing + clearance:.3f} m beyond it, not {kerb:.3f} m")

"""The one conversion of ffplan's values to JSON: numpy scalars and arrays, tuples, non-finite floats.

Every ``--json`` object, every batch JSON line and every plan's ``as_dict``
goes through :func:`to_jsonable`.

>>> import numpy as np
>>> to_jsonable({"x": np.float64(1.5), "ok": np.bool_(True), "gap": float("nan"), "xs": np.arange(2)})
{'x': 1.5, 'ok': True, 'gap': None, 'xs': [0, 1]}
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["to_jsonable"]


def to_jsonable(value: Any) -> Any:
    """Convert numpy scalars and arrays, tuples and non-finite floats (to None) for JSON."""
    if isinstance(value, np.ndarray):
        if value.dtype.kind == "f" and value.ndim == 1:  # a column of floats (batch answers): non-finite to None
            isfinite = math.isfinite
            return [x if isfinite(x) else None for x in value.tolist()]
        return [to_jsonable(v) for v in value.tolist()]
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        return number if math.isfinite(number) else None
    return value

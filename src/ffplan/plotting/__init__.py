"""Figures: matplotlib drawings of result objects. Imported only by commands that draw.

Each ``plot_*`` function takes an optional ``ax`` (a new figure when None),
draws on it and returns what it drew, in the manner of python-control.

* :mod:`ffplan.plotting.paper`: the paper's Figs. 3, 4, 5 and 7.
* :mod:`ffplan.plotting.parking`: footprint sweeps of reverse parking and moving off (Figs. 9-12).
* :mod:`ffplan.plotting.manoeuvres`: lane change, overtaking, lateral shift, connect.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["pyplot", "new_figure", "save_figure", "axes_or_new"]


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def new_figure(width: float = 7.0, height: float = 4.5):
    """A new figure with one axes."""
    figure, _ = pyplot().subplots(figsize=(width, height), layout="constrained")
    return figure


def axes_or_new(ax: Any) -> Any:
    return new_figure().gca() if ax is None else ax


def save_figure(figure: Any, path: Path | str) -> None:
    """Save as PNG, SVG or PDF by the extension, atomically; close the figure."""
    from ffplan.output import atomic_writer

    path = Path(path)
    fmt = path.suffix.lower().lstrip(".")
    try:
        with atomic_writer(path, "wb") as handle:
            figure.savefig(handle, format=fmt, dpi=150)
    finally:
        pyplot().close(figure)

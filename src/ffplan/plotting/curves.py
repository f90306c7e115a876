"""``ffplan curves --png``: every curve's path, its steering along x, and the gap it needs, side by side."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ffplan.curves import ParallelTransfer, curve_colour

__all__ = ["plot_curve_comparison"]


def plot_curve_comparison(rows: list, vehicle, offset: float, clearance: float) -> Any:
    """A figure of three panels from :func:`ffplan.curve_report.compare_curves` rows; returns the figure."""
    from ffplan.plotting import pyplot

    figure, (paths, steering, gaps) = pyplot().subplots(1, 3, figsize=(14.0, 4.5), layout="constrained")
    for row in rows:
        colour = curve_colour(row.curve.name)
        transfer = ParallelTransfer(row.curve, row.length, offset)
        x = np.linspace(0.0, row.length, 801)
        paths.plot(x, transfer.y(x), color=colour, label=f"{row.curve.name} (X = {row.length:.2f} m)")
        kappa = transfer.d2y(x) / (1.0 + transfer.dy(x) ** 2) ** 1.5
        steering.plot(x, np.degrees(np.arctan(vehicle.wheelbase * kappa)), color=colour, label=row.curve.name)
    paths.set(xlabel="x [m]", ylabel="y [m]", title=f"Paths: {vehicle.name}, Y = {offset:g} m")
    paths.legend(fontsize=8)
    limit = math.degrees(vehicle.max_steer)
    for level in (limit, -limit):
        steering.axhline(level, color="0.5", linestyle=":", linewidth=1)
    steering.set(xlabel="x [m]", ylabel="steering φ [°]", title=f"Steering along x (limit ±{limit:g}°)")
    names = [row.curve.name for row in rows]
    bars = gaps.bar(names, [row.gap_min for row in rows], color=[curve_colour(n) for n in names])
    for bar, row in zip(bars, rows):
        gaps.annotate(f"{row.gap_min:.2f}", (bar.get_x() + bar.get_width() / 2, row.gap_min), ha="center",
                      va="bottom", fontsize=8)
    if rows:
        gaps.axhline(rows[0].one_move_limit, color="k", linestyle="--", linewidth=1,
                     label=f"one-move limit {rows[0].one_move_limit:.2f} m")
        low = min(min(r.gap_min for r in rows), rows[0].one_move_limit)
        gaps.set_ylim(0.9 * low, 1.05 * max(r.gap_min for r in rows))
        gaps.legend(fontsize=8, loc="upper left")
    gaps.set(ylabel="gap_min Δx2 [m]", title=f"Gap needed (clearance {clearance:g} m)")
    return figure

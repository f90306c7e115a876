"""``ffplan curves --png``: every curve's path, its steering along x, and the gap it needs, side by side."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ffplan.curves import ParallelTransfer, curve_colour

__all__ = ["plot_curve_comparison"]


def plot_curve_comparison(rows: list, vehicle, offset: float, clearance: float, sigma_label: str | None = None) -> Any:
    """A figure of three panels from :func:`ffplan.curve_report.compare_curves` rows; returns the figure.

    The gap panel shows each curve's gap_min as a bar (hatched where the curve steers at standstill), and,
    as a dashed outline above it, the gap of the curve lengthened until its |dφ/ds| meets the bound σ
    (``sigma_label``, e.g. "30 °/m") where that is longer.
    """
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
    bars = gaps.bar(names, [row.gap_min for row in rows], color=[curve_colour(n) for n in names],
                    hatch=["//" if row.standstill_phases else "" for row in rows], edgecolor="white")
    tops = []
    for bar, row in zip(bars, rows):
        middle = bar.get_x() + bar.get_width() / 2
        gaps.annotate(f"{row.gap_min:.2f}", (middle, row.gap_min), ha="center", va="bottom", fontsize=8)
        top = row.gap_min
        if math.isfinite(row.gap_at_sigma) and row.gap_at_sigma > row.gap_min + 1e-3:
            # the same curve lengthened until its steering gradient meets σ: the gap that smoothness costs
            gaps.bar(bar.get_x(), row.gap_at_sigma - row.gap_min, width=bar.get_width(), bottom=row.gap_min,
                     align="edge", fill=False, edgecolor=curve_colour(row.curve.name), linestyle="--")
            gaps.annotate(f"{row.gap_at_sigma:.2f}", (middle, row.gap_at_sigma), ha="center", va="bottom",
                          fontsize=8)
            top = row.gap_at_sigma
        tops.append(top)
    if rows:
        from matplotlib.patches import Patch

        gaps.axhline(rows[0].one_move_limit, color="k", linestyle="--", linewidth=1,
                     label=f"one-move limit {rows[0].one_move_limit:.2f} m")
        handles, _ = gaps.get_legend_handles_labels()
        if any(row.standstill_phases for row in rows):
            handles.append(Patch(facecolor="0.6", edgecolor="white", hatch="//", label="steers at standstill"))
        if any(top > row.gap_min for top, row in zip(tops, rows)):
            bound = f" = {sigma_label}" if sigma_label else ""
            handles.append(Patch(fill=False, edgecolor="0.3", linestyle="--",
                                 label=f"lengthened until |dφ/ds| ≤ σ{bound}"))
        low = min(min(r.gap_min for r in rows), rows[0].one_move_limit)
        gaps.set_ylim(0.9 * low, 1.05 * max(tops))
        gaps.legend(handles=handles, fontsize=8, loc="upper right")
    gaps.set(ylabel="gap_min Δx2 [m]", title=f"Gap needed (clearance {clearance:g} m)")
    return figure

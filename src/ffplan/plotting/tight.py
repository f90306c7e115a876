"""Multi-move manoeuvres: every move in its own colour, numbered, with the direction of travel."""

from __future__ import annotations

from typing import Any

import numpy as np

from ffplan.footprint import body_points, place
from ffplan.plotting import axes_or_new

__all__ = ["plot_moves"]



def plot_moves(plan: Any, *, title: str, ax: Any = None) -> dict[str, Any]:
    """Draw a multi-move plan: parked cars and kerb, each move's rear-axle path and end outline, arrows.

    Parameters
    ----------
    plan : MultiMovePlan
    title : str
    ax : matplotlib Axes, optional

    Returns
    -------
    dict
        The artists drawn, by role.
    """
    from ffplan.plotting.parking import draw_obstacles

    ax = axes_or_new(ax)
    vehicle = plan.vehicle
    drawn: dict[str, Any] = {"obstacles": [], "moves": [], "outlines": []}
    drawn["obstacles"] = draw_obstacles(ax, plan.obstacles)
    colours = [f"C{i % 10}" for i in range(plan.moves)]
    start = plan.route.legs[0]
    sx, sy, sh = start.poses(np.array([start.shape.x_start]))
    ax.plot(*np.vstack([place(body_points(vehicle), sx, sy, sh)[0]] * 1 + [place(body_points(vehicle), sx, sy, sh)[0][:1]]).T,
            color="black", linewidth=1.2, zorder=3)
    labelled: list[tuple[float, float]] = []  # where the move numbers went, so that close ones do not overlap
    for move in range(1, plan.moves + 1):
        legs = [leg for m, leg in zip(plan.leg_moves, plan.route.legs) if m == move]
        colour = colours[move - 1]
        xs, ys = [], []
        for leg in legs:
            x, y, _ = leg.poses(np.linspace(leg.shape.x_start, leg.shape.x_end, 60))
            xs.append(x)
            ys.append(y)
        x, y = np.concatenate(xs), np.concatenate(ys)
        gear = "forward" if legs[0].direction > 0 else "reverse"
        drawn["moves"].append(ax.plot(x, y, color=colour, linewidth=1.8, zorder=4, label=f"move {move} ({gear})")[0])
        mid = x.size // 2
        j = min(mid + 1, x.size - 1)
        ax.annotate("", (x[j], y[j]), xytext=(x[mid - 1], y[mid - 1]),
                    arrowprops=dict(arrowstyle="-|>", color=colour, lw=1.5), zorder=5)
        near = sum(1 for px, py in labelled if np.hypot(px - x[mid], py - y[mid]) < 0.4)
        labelled.append((float(x[mid]), float(y[mid])))
        ax.annotate(str(move), (x[mid], y[mid]), textcoords="offset points", xytext=(6 + 9 * near, 6), color=colour,
                    fontsize="small", fontweight="bold")
        end = legs[-1]
        ex, ey, eh = end.poses(np.array([end.shape.x_end]))
        corners = place(body_points(vehicle), ex, ey, eh)[0]
        closed = np.vstack([corners, corners[:1]])
        drawn["outlines"].append(ax.plot(closed[:, 0], closed[:, 1], color=colour, linewidth=1.0, zorder=3)[0])
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.25)
    ax.set_title(title, fontsize="medium")
    if ax.get_legend_handles_labels()[0]:  # an infeasible turn that drove no move has nothing to list
        ax.legend(fontsize="x-small", loc="best", ncol=2)
    return drawn

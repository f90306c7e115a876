"""Footprint sweeps of reverse parking and moving off, as in the paper's Figs. 9-12."""

from __future__ import annotations

from typing import Any

import numpy as np

from ffplan.footprint import TRACKED_POINTS, body_points, place, tracked_points
from ffplan.plotting import axes_or_new

__all__ = ["plot_scene"]

_POINT_STYLE = {
    "rear_axle": dict(color="black", linestyle="-", linewidth=1.4),
    "rear_right_wheel": dict(color="tab:brown", linestyle="-.", linewidth=1.0),
    "front_left": dict(color="tab:blue", linestyle="--", linewidth=1.0),
    "front_right": dict(color="tab:red", linestyle="--", linewidth=1.0),
    "rear_left": dict(color="tab:green", linestyle=":", linewidth=1.2),
    "rear_right": dict(color="tab:purple", linestyle=":", linewidth=1.2),
}


def _outline(ax: Any, corners: np.ndarray, **style: Any) -> Any:
    closed = np.vstack([corners, corners[:1]])
    return ax.plot(closed[:, 0], closed[:, 1], **style)[0]


def draw_obstacles(ax: Any, obstacles: Any, colliding: Any = ()) -> list[Any]:
    """The parked cars and kerbs as patches (kerbs hatched, those in ``colliding`` red), named; the patches."""
    from matplotlib.patches import Rectangle

    from ffplan.output import obstacle_words

    patches = []
    for rect in obstacles:
        bad = rect.name in colliding
        kerb = rect.name == "kerb" or rect.name.endswith("_kerb")  # the park's kerb, the turn's two kerbs
        patch = Rectangle(
            (rect.x_min, rect.y_min), rect.x_max - rect.x_min, rect.y_max - rect.y_min,
            facecolor="#f4c7c3" if bad else ("#e8e2d0" if kerb else "#d9d9d9"),
            edgecolor="tab:red" if bad else "dimgray", hatch="//" if kerb else None,
            linewidth=1.5 if bad else 1.0, zorder=1,
        )
        ax.add_patch(patch)
        if rect.name != "kerb":
            ax.annotate(obstacle_words(rect.name), ((rect.x_min + rect.x_max) / 2, (rect.y_min + rect.y_max) / 2),
                        ha="center", va="center", fontsize="small", color="dimgray", zorder=2)
        patches.append(patch)
    return patches


def plot_scene(plan: Any, *, title: str, ax: Any = None, outlines: int = 9) -> dict[str, Any]:
    """Draw a park or move-off plan: obstacles, the loci of the six traced points, outlines along the way.

    Parameters
    ----------
    plan : ParkPlan or MoveOffPlan
        Anything with ``route``, ``vehicle``, ``obstacles``, ``clearances``, ``feasible``, ``clearance``.
    title : str
    ax : matplotlib Axes, optional
    outlines : int
        How many body outlines to draw between the start and end (inclusive).

    Returns
    -------
    dict
        The artists drawn, by role.
    """
    ax = axes_or_new(ax)
    vehicle = plan.vehicle
    leg = plan.route.legs[0]
    shape = leg.shape
    x_frame = np.linspace(shape.x_start, shape.x_end, 241)
    x, y, heading = leg.poses(x_frame)
    drawn: dict[str, Any] = {"obstacles": [], "loci": {}, "outlines": []}
    worst = plan.clearances.worst_name
    colliding = {name for name, value in plan.clearances.by_name.items() if value < plan.clearance - 1e-9}
    drawn["obstacles"] = draw_obstacles(ax, plan.obstacles, colliding)
    points = tracked_points(vehicle)
    locus = place(np.array([points[name] for name in TRACKED_POINTS]), x, y, heading)
    for k, name in enumerate(TRACKED_POINTS):
        drawn["loci"][name] = ax.plot(locus[:, k, 0], locus[:, k, 1], label=name.replace("_", " "),
                                      zorder=4, **_POINT_STYLE[name])[0]
    outline_at = np.linspace(shape.x_start, shape.x_end, outlines)
    ox, oy, oh = leg.poses(outline_at)
    bodies = place(body_points(vehicle), ox, oy, oh)
    for k, corners in enumerate(bodies):
        ends = k in (0, len(bodies) - 1)
        drawn["outlines"].append(_outline(ax, corners, color="black" if ends else "gray",
                                          linewidth=1.3 if ends else 0.6, alpha=1.0 if ends else 0.7, zorder=3))
    ax.annotate("start", (ox[0], oy[0]), textcoords="offset points", xytext=(0, -14), ha="center", fontsize="small")
    if worst is not None and plan.clearances.worst_u is not None:
        at = shape.x_start + (shape.x_end - shape.x_start) * plan.clearances.worst_u
        wx, wy, wh = leg.poses(np.array([at]))
        corners = place(body_points(vehicle), wx, wy, wh)[0]
        value = plan.clearances.by_name[worst]
        if worst in colliding:
            drawn["collision"] = _outline(ax, corners, color="tab:red", linewidth=2.0, zorder=5,
                                          label=f"{'collision' if value < 0 else 'too close'}: {worst.replace('_', ' ')} "
                                                f"({value:+.3f} m)")
        else:
            drawn["closest"] = _outline(ax, corners, color="tab:orange", linewidth=1.2, linestyle="--", zorder=5,
                                        label=f"closest approach: {worst.replace('_', ' ')} {value:.3f} m")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m] (direction of travel at the start is along x)")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.25)
    ax.set_title(title, fontsize="medium")
    ax.legend(fontsize="x-small", loc="best", ncol=2)
    return drawn

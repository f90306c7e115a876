"""Scenes and their plans: obstacles, boundary, start and goal bodies, every move in its own colour, the sweep.

Coordinates are the scene's own; a scene far from the origin (more than 100 km) is drawn relative to its
start position, the axes saying so.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ffplan.plotting import new_figure

__all__ = ["plot_scene", "plot_scene_plan"]

#: Beyond this distance from the origin a scene is drawn relative to its start, m.
_FAR = 1e5


def _frame(scene: Any) -> tuple[float, float, tuple[str, str]]:
    """The offset added to local coordinates to draw them, and the two axis labels."""
    ox, oy = scene.origin
    if max(abs(ox), abs(oy)) > _FAR:
        return 0.0, 0.0, (f"x − {ox:.12g} [m]", f"y − {oy:.12g} [m]")
    return ox, oy, ("x [m]", "y [m]")


def _outline(ax: Any, corners: np.ndarray, **style: Any) -> Any:
    closed = np.vstack([corners, corners[:1]])
    return ax.plot(closed[:, 0], closed[:, 1], **style)[0]


def _body(vehicle: Any, x: float, y: float, h: float) -> np.ndarray:
    from ffplan.scenes.collision import Body

    return Body.of(vehicle).place(x, y, h)


def _draw_scene(ax: Any, scene: Any, vehicle: Any, dx: float, dy: float) -> dict[str, Any]:
    from matplotlib.patches import Polygon

    drawn: dict[str, Any] = {"obstacles": [], "boundary": None, "start": None, "goal": None}
    for obstacle, local in zip(scene.obstacles, scene.local_obstacles):
        pts = local + (dx, dy)
        patch = Polygon(pts, closed=True, facecolor="#d9d9d9", edgecolor="dimgray", linewidth=1.0, zorder=1)
        ax.add_patch(patch)
        cx, cy = pts.mean(axis=0)
        ax.annotate(obstacle.name or str(obstacle.index), (cx, cy), ha="center", va="center", fontsize="x-small",
                    color="dimgray", zorder=2)
        drawn["obstacles"].append(patch)
    b = scene.local_boundary + (dx, dy)
    drawn["boundary"] = _outline(ax, b, color="black", linestyle="--", linewidth=0.8, zorder=1, label="boundary")
    for key, pose, style in (("start", scene.local_start, dict(color="black", linewidth=1.4)),
                             ("goal", scene.local_goal, dict(color="tab:green", linewidth=1.4, linestyle="--"))):
        if vehicle is not None:
            drawn[key] = _outline(ax, _body(vehicle, pose.x + dx, pose.y + dy, pose.heading), zorder=4, label=key,
                                  **style)
        length = 1.0 if vehicle is None else 0.5 * vehicle.length
        ax.annotate("", (pose.x + dx + length * math.cos(pose.heading), pose.y + dy + length * math.sin(pose.heading)),
                    xytext=(pose.x + dx, pose.y + dy), arrowprops=dict(arrowstyle="-|>", color=style["color"], lw=1.2),
                    zorder=5)
        if vehicle is None:
            ax.plot([pose.x + dx], [pose.y + dy], "o", color=style["color"], label=key, zorder=5)
    return drawn


def _finish(ax: Any, labels: tuple[str, str], title: str) -> None:
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel(labels[0])
    ax.set_ylabel(labels[1])
    ax.grid(True, alpha=0.25)
    ax.set_title(title, fontsize="medium")
    ax.legend(fontsize="x-small", loc="best", ncol=2)


def plot_scene(scene: Any, ax: Any = None, vehicle: Any = None) -> Any:
    """Draw a scene: obstacles (named or numbered), the boundary, the start and goal (bodies with a vehicle).

    Returns the new Figure when ``ax`` is None, else the Axes.
    """
    figure = new_figure() if ax is None else None
    axes = figure.gca() if figure is not None else ax
    dx, dy, suffix = _frame(scene)
    _draw_scene(axes, scene, vehicle if vehicle is not None else scene.vehicle, dx, dy)
    _finish(axes, suffix, f"scene: {len(scene.obstacles)} obstacles")
    return figure if figure is not None else axes


def plot_scene_plan(plan: Any, ax: Any = None) -> Any:
    """Draw a scene plan: the scene, each move's rear-axle path in its own colour with its number and an arrow
    in the direction of travel, the swept footprint of each move, its end body. Figure, or the Axes given."""
    import shapely
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path

    figure = new_figure() if ax is None else None
    axes = figure.gca() if figure is not None else ax
    scene, vehicle = plan.scene, plan.vehicle
    dx, dy, suffix = _frame(scene)
    _draw_scene(axes, scene, vehicle, dx, dy)
    legs = list(plan.local_legs)
    for move in sorted(set(plan.leg_moves)):
        colour = f"C{(move - 1) % 10}"
        mine = [leg for leg, m in zip(legs, plan.leg_moves) if m == move]
        xs, ys, hs = [], [], []
        for leg in mine:
            count = max(2, int(math.ceil(leg.arc_length() / 0.1)) + 1)
            x, y, h = leg.poses(np.linspace(leg.shape.x_start, leg.shape.x_end, count))
            xs.append(x)
            ys.append(y)
            hs.append(h)
        x, y, h = np.concatenate(xs) + dx, np.concatenate(ys) + dy, np.concatenate(hs)
        sweep = shapely.union_all(shapely.polygons(_body(vehicle, x, y, h)))
        for part in getattr(sweep, "geoms", [sweep]):
            if part.is_empty or part.geom_type != "Polygon":
                continue
            rings = [np.asarray(part.exterior.coords)] + [np.asarray(r.coords) for r in part.interiors]
            codes = np.concatenate([[Path.MOVETO] + [Path.LINETO] * (len(r) - 2) + [Path.CLOSEPOLY] for r in rings])
            axes.add_patch(PathPatch(Path(np.concatenate(rings), codes), facecolor=colour, alpha=0.12,
                                     edgecolor="none", zorder=2))
        gear = "forward" if mine[0].direction > 0 else "reverse"
        axes.plot(x, y, color=colour, linewidth=1.8, zorder=4, label=f"move {move} ({gear})")
        mid = x.size // 2
        j = min(mid + 1, x.size - 1)
        axes.annotate("", (x[j], y[j]), xytext=(x[max(mid - 1, 0)], y[max(mid - 1, 0)]),
                      arrowprops=dict(arrowstyle="-|>", color=colour, lw=1.5), zorder=5)
        axes.annotate(str(move), (x[mid], y[mid]), textcoords="offset points", xytext=(6, 6), color=colour,
                      fontsize="small", fontweight="bold", zorder=6)
        _outline(axes, _body(vehicle, x[-1], y[-1], h[-1]), color=colour, linewidth=0.9, zorder=3)
    title = (f"{plan.vehicle.name}: {plan.moves} move{'' if plan.moves == 1 else 's'}, "
             f"{plan.driven_distance:.2f} m, clearance {plan.worst_clearance:.3f} m" if plan.feasible
             else f"{plan.vehicle.name}: infeasible")
    _finish(axes, suffix, title)
    return figure if figure is not None else axes

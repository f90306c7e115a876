"""Figures of the manoeuvres of §4.4 and §3.1: lane change, overtaking, lateral shift, connect.

Each ``*_figure(plan)`` returns a new matplotlib figure: a scene drawn to
scale (equal aspect; the rear-axle path, body outlines along it, the
obstacles and limits) and, where it helps, a profile along the path. An
infeasible plan is drawn as well, its title saying why, the offending part
in red. ``plot_*`` functions draw one scene on a given ``ax``.
"""

from __future__ import annotations

import math
import textwrap
from typing import Any

import numpy as np

from ffplan.footprint import body_corners
from ffplan.plotting import pyplot
from ffplan.route import Route
from ffplan.vehicle import Vehicle

__all__ = [
    "draw_body",
    "plot_route",
    "lanechange_figure",
    "overtake_figure",
    "shift_figure",
    "connect_figure",
]

_GEAR_COLOURS = {1: "tab:blue", -1: "tab:orange"}
_BAD = "tab:red"


def _title(ax: Any, text: str, feasible: bool, reason: str, width: int = 105) -> None:
    lines = textwrap.wrap(text, width)
    if not feasible:
        lines += textwrap.wrap("INFEASIBLE: " + reason, width)
    ax.set_title("\n".join(lines), fontsize="medium", color="black" if feasible else _BAD, loc="left")


def _legend_below(figure: Any, ax: Any, ncols: int = 4) -> None:
    """One legend for ``ax`` under the figure, so that it hides nothing of the scene."""
    handles, labels = ax.get_legend_handles_labels()
    figure.legend(handles, labels, loc="outside lower center", ncols=ncols, fontsize="small", frameon=False)


def draw_body(ax: Any, vehicle: Vehicle, x: float, y: float, heading: float, **style: Any) -> Any:
    """The body outline at a pose, with a tick at the front; returns the polygon."""
    corners = body_corners(vehicle, np.array([x]), np.array([y]), np.array([heading]))[0]
    ring = np.vstack([corners, corners[:1]])
    style.setdefault("linewidth", 1.0)
    (line,) = ax.plot(ring[:, 0], ring[:, 1], **style)
    front = 0.5 * (corners[0] + corners[1])
    ax.plot([x, front[0]], [y, front[1]], color=line.get_color(), linewidth=0.6, alpha=style.get("alpha", 1.0))
    return line


def plot_route(ax: Any, route: Route, vehicle: Vehicle, *, outlines: int = 6, label: bool = True,
               start_label: str = "start", end_label: str = "end") -> list[Any]:
    """The rear-axle path of each leg (blue forwards, orange in reverse) and body outlines along it."""
    drawn = []
    seen: set[int] = set()
    for leg in route.legs:
        samples = leg.sample(vehicle.wheelbase, count=301)
        colour = _GEAR_COLOURS[leg.direction]
        name = "rear axle, forwards" if leg.direction > 0 else "rear axle, in reverse"
        show = label and leg.direction not in seen
        seen.add(leg.direction)
        (line,) = ax.plot(samples.x, samples.y, color=colour, linewidth=1.6, label=name if show else None)
        drawn.append(line)
        for i in np.linspace(0, samples.x.size - 1, outlines + 2).astype(int)[1:-1]:
            draw_body(ax, vehicle, samples.x[i], samples.y[i], samples.heading[i], color="0.6", alpha=0.7,
                      linewidth=0.7)
    start, end = route.start_pose, route.end_pose
    drawn.append(draw_body(ax, vehicle, start.x, start.y, start.heading, color="tab:green", linewidth=1.6,
                           label=start_label if label else None))
    drawn.append(draw_body(ax, vehicle, end.x, end.y, end.heading, color="tab:purple", linewidth=1.6,
                           label=end_label if label else None))
    return drawn


def _scene_axes(ax: Any) -> None:
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)


def _strip_figure(length: float, height: float):
    """A figure with a to-scale scene strip on top and a profile below, sized for a long thin scene."""
    plt = pyplot()
    width = 11.0
    scene_h = min(max(width * height / max(length, 1e-9), 1.4), 5.0)
    figure, (top, bottom) = plt.subplots(
        2, 1, figsize=(width, scene_h + 3.6), layout="constrained",
        gridspec_kw={"height_ratios": [scene_h + 0.8, 2.6]},
    )
    return figure, top, bottom


# --------------------------------------------------------------------------- lane change


def lanechange_figure(plan: Any):
    """Lane change (§4.4): the transfer between two lanes, and steering and lateral acceleration along it."""
    vehicle, w = plan.vehicle, plan.lane_width
    x_len = plan.choice.length
    figure, top, bottom = _strip_figure(x_len + vehicle.length + 4, 2 * w + 1)
    for k, style in ((-0.5, "-"), (0.5, "--"), (1.5, "-")):
        top.axhline(k * w, color="0.3", linestyle=style, linewidth=0.8)
    plot_route(top, plan.route, vehicle, outlines=5)
    top.set_xlim(-vehicle.rear_overhang - 2, x_len + vehicle.front_reach + 2)
    top.set_ylim(-0.5 * w - 0.5, 1.5 * w + 0.5)
    top.set_aspect("equal", adjustable="box")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.grid(True, alpha=0.3)
    _legend_below(figure, top, ncols=6)
    _title(
        top,
        f"Lane change — {vehicle.name} at {plan.speed:g} m/s, {plan.curve.name} curve: X = {x_len:.2f} m "
        f"(set by {plan.choice.governed_by}), lane width {w:g} m",
        plan.feasible, plan.reason,
    )
    tr = plan.trajectory
    moving = tr.gear != 0
    x = tr.x[moving]
    steer = np.degrees(tr.steer[moving])
    lat = tr.lateral_accel[moving]
    bottom.plot(x, steer, color="tab:blue", label="steering φ [deg]")
    limit = plan.choice.steer_limit_deg
    peak = max(float(np.abs(steer).max()), 1e-6)
    scale = 1.3 * (limit if limit < 3 * peak else peak)  # the limit shown only when it is near the data
    for sign in (1, -1):
        bottom.axhline(sign * limit, color="tab:blue", linestyle=":", linewidth=0.8)
    if plan.end_steer_jump_deg > 1e-9:  # the jumps a moving vehicle cannot make (eq. 8 curves)
        ends = plan.route.legs[0].sample(vehicle.wheelbase, x_frame=np.array([0.0, x_len]))
        for i, where in enumerate((0.0, x_len)):
            bottom.plot([where, where], [0.0, math.degrees(ends.steer[i])], color=_BAD, linewidth=3, zorder=5,
                        label="steering jump (standstill only)" if i == 0 else None)
    bottom.set_xlabel("x [m]")
    bottom.set_ylabel("steering φ [deg]", color="tab:blue")
    bottom.set_ylim(-scale, scale)
    bottom.grid(True, alpha=0.3)
    twin = bottom.twinx()
    twin.plot(x, lat, color="tab:red", linestyle="--", label="lateral acceleration v²κ [m/s²]")
    a_max = plan.max_lat_accel
    if a_max is not None:
        for sign in (1, -1):
            twin.axhline(sign * a_max, color="tab:red", linestyle=":", linewidth=0.8)
    a_peak = max(float(np.abs(lat).max()), 1e-6)
    a_scale = 1.3 * (a_max if a_max is not None and a_max < 3 * a_peak else a_peak)
    twin.set_ylim(-a_scale, a_scale)
    twin.set_ylabel("lateral acceleration [m/s²]", color="tab:red")
    handles = [h for h in bottom.get_lines() if not h.get_label().startswith("_")] + twin.get_lines()[:1]
    bottom.legend(handles, [h.get_label() for h in handles], fontsize="small", loc="lower left")
    bottom.set_title(
        f"peak φ {plan.peak_steer_deg:.2f}° (limit {limit:g}°, dotted where in range); peak v²κ "
        f"{tr.summary()['peak_lateral_accel']:.2f} m/s²"
        + ("" if a_max is None else f" (limit {a_max:g}, dotted)")
        + f"; duration {tr.duration:.2f} s",
        fontsize="small", loc="left",
    )
    return figure


# --------------------------------------------------------------------------- overtaking


def _rect_patch(ax: Any, rect: Any, **style: Any) -> Any:
    from matplotlib.patches import Rectangle

    patch = Rectangle((rect.x_min, rect.y_min), rect.x_max - rect.x_min, rect.y_max - rect.y_min, **style)
    ax.add_patch(patch)
    return patch


def _lanes(ax: Any, w: float) -> None:
    for k, style in ((-0.5, "-"), (0.5, "--"), (1.5, "-")):
        ax.axhline(k * w, color="0.3", linestyle=style, linewidth=0.8)


def _strip(ax: Any, left: float, right: float, w: float) -> None:
    ax.set_xlim(left, right)
    ax.set_ylim(-0.5 * w - 0.5, 1.5 * w + 0.5)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)


def overtake_figure(plan: Any):
    """Overtaking (Fig. 13): the manoeuvre with the obstacle, and the clearance between the bodies.

    Stationary obstacle: the scene, then the clearance along the way. Moving
    obstacle: the scene on the road with the obstacle at its start and end
    positions, the same manoeuvre seen from the obstacle (where the clearance
    is measured: the vehicle's pose at t moved back by the obstacle's travel),
    then the clearance.
    """
    from ffplan.footprint import Rect, signed_distance

    plt = pyplot()
    vehicle = plan.vehicle
    tr = plan.trajectory
    w = plan.offset
    start = plan.obstacle_at(0.0)
    end = plan.obstacle_at(tr.duration)
    left = -vehicle.rear_overhang - 2
    right = max(float(tr.x[-1]) + vehicle.front_reach, end.x_max if end is not None else 0.0) + 2
    relative_view = plan.moving and start is not None
    moving = tr.gear != 0
    t, x, y, h = tr.t[moving], tr.x[moving], tr.y[moving], tr.heading[moving]
    shift = np.zeros_like(t) if start is None else plan.start_distance + plan.obstacle_speed * t - start.x_min
    rel_x = x - shift  # the vehicle seen from the obstacle (obstacle fixed at its start position)
    rel_right = float(rel_x.max()) + vehicle.front_reach + 2 if relative_view else right
    width = 11.0
    heights = [min(max(width * (2 * w + 1) / (right - left), 0.9), 4.0)]
    if relative_view:
        heights.append(min(max(width * (2 * w + 1) / (rel_right - left), 0.9), 4.0))
    heights.append(2.2)
    figure, axes = plt.subplots(len(heights), 1, figsize=(width, sum(heights) + 0.9 * len(heights) + 1.0),
                                layout="constrained", gridspec_kw={"height_ratios": heights})
    top, bottom = axes[0], axes[-1]
    _lanes(top, w)
    plot_route(top, plan.route, vehicle, outlines=4)
    if start is not None:
        _rect_patch(top, start, facecolor="0.75", edgecolor="k", label="obstacle at the start")
        if plan.moving:
            _rect_patch(top, end, facecolor="none", edgecolor="k", linestyle="--",
                        label=f"obstacle at the end ({plan.obstacle_speed:g} m/s)")
    _strip(top, left, right, w)
    what = f"overtaking at {plan.obstacle_speed:g} m/s" if plan.moving else "stationary"
    figures = f"X = {plan.choice.length:.2f} m ({plan.choice.governed_by})"
    if plan.start_distance is not None:
        figures += f", start {plan.start_distance:.2f} m behind its rear edge"
    if plan.straight_length is not None:
        figures += f", straight {plan.straight_length:.2f} m, total {plan.total_length:.2f} m"
    _title(top, f"Obstacle avoidance — {vehicle.name} at {plan.speed:g} m/s, obstacle {plan.obstacle_length:g} m "
                f"({what}): {figures}", plan.feasible, plan.reason)
    _legend_below(figure, top, ncols=6)
    if relative_view:
        rel = axes[1]
        _lanes(rel, w)
        rel.plot(rel_x, y, color="tab:blue", linewidth=1.6)
        for i in np.linspace(0, t.size - 1, 12).astype(int)[1:-1]:
            draw_body(rel, vehicle, rel_x[i], y[i], h[i], color="0.6", alpha=0.7, linewidth=0.7)
        draw_body(rel, vehicle, rel_x[0], y[0], h[0], color="tab:green", linewidth=1.6)
        draw_body(rel, vehicle, rel_x[-1], y[-1], h[-1], color="tab:purple", linewidth=1.6)
        _rect_patch(rel, start, facecolor="0.75", edgecolor="k")
        _strip(rel, left, rel_right, w)
        rel.set_xlabel("x relative to the obstacle's start position [m]")
        rel.set_title("seen from the obstacle: the vehicle's path relative to it (outlines every "
                      f"{tr.duration / 11:.2f} s)", fontsize="small", loc="left")
    if start is not None:
        obstacle = Rect("obstacle", 0.0, plan.obstacle_length, -0.5 * plan.obstacle_width, 0.5 * plan.obstacle_width)
        clearance = signed_distance(body_corners(vehicle, x - (plan.start_distance + plan.obstacle_speed * t), y, h),
                                    obstacle)
        ok = clearance >= plan.clearance - 1e-6
        bottom.plot(x, clearance, color="tab:blue", label="clearance body–obstacle")
        if not np.all(ok):
            bottom.plot(np.where(ok, np.nan, x), np.where(ok, np.nan, clearance), color=_BAD, linewidth=2.2,
                        label="below the margin")
        bottom.axhline(plan.clearance, color="k", linestyle=":", linewidth=0.9, label=f"margin {plan.clearance:g} m")
        if plan.min_clearance is not None:
            i = int(np.argmin(clearance))
            short = plan.min_clearance < plan.clearance - 1e-6
            bottom.plot([x[i]], [clearance[i]], "o", color=_BAD if short else "tab:green",
                        label=f"minimum {plan.min_clearance:.3f} m ({plan.min_clearance_leg})")
        cap = 4 * max(plan.clearance, 1.0)
        bottom.set_ylim(min(-0.2, float(clearance.min()) - 0.2), max(float(np.minimum(clearance, cap).max()), 1.0) + 0.3)
        bottom.legend(fontsize="small", loc="upper right")
    bottom.set_xlim(left, right)
    bottom.set_xlabel("x of the rear axle on the road [m]")
    bottom.set_ylabel("clearance [m]")
    bottom.grid(True, alpha=0.3)
    bottom.set_title(f"clearance to the obstacle's footprint where it is at that moment; duration {tr.duration:.2f} s, "
                     f"obstacle travels {plan.obstacle_speed * tr.duration:.2f} m", fontsize="small", loc="left")
    return figure


# --------------------------------------------------------------------------- lateral shift


def shift_figure(plan: Any):
    """Lateral shift (Fig. 14): locations 1, 3 and 2, the legs, and the free space ahead and behind."""
    plt = pyplot()
    vehicle = plan.vehicle
    figure, ax = plt.subplots(figsize=(9.0, 6.5), layout="constrained")
    front_limit = vehicle.front_reach + plan.space_ahead
    rear_limit = -vehicle.rear_overhang - plan.space_behind
    chosen = plan.chosen
    reach_ahead = vehicle.front_reach + chosen.needed_ahead
    reach_behind = -vehicle.rear_overhang - chosen.needed_behind
    plot_route(ax, plan.route, vehicle, outlines=3, start_label="location 1 (start)", end_label="location 2 (goal)")
    x3, y3 = chosen.intermediate
    draw_body(ax, vehicle, x3, y3, 0.0, color="tab:cyan", linewidth=1.6, linestyle="--", label="location 3")
    for limit, reach, name in (
        (front_limit, reach_ahead, f"end of the space ahead ({plan.space_ahead:g} m)"),
        (rear_limit, reach_behind, f"end of the space behind ({plan.space_behind:g} m)"),
    ):
        bad = abs(reach) > abs(limit) + 1e-9 and (reach - limit) * (1 if limit > 0 else -1) > 1e-9
        ax.axvline(limit, color=_BAD if bad else "k", linewidth=1.4, linestyle="-" if limit > 0 else "--",
                   label=name + (" — overrun" if bad else ""))
        if bad:
            ax.axvspan(min(limit, reach), max(limit, reach), color=_BAD, alpha=0.25)
    ys = [0.0, plan.offset, y3]
    ax.set_xlim(min(rear_limit, reach_behind) - 1.0, max(front_limit, reach_ahead) + 1.0)
    ax.set_ylim(min(ys) - vehicle.width - 0.8, max(ys) + vehicle.width + 0.8)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)
    _legend_below(figure, ax, ncols=3)
    legs = ", ".join(f"{'reverse' if leg.reverse else 'forward'} {leg.shape.x_end:.2f} m" for leg in plan.route.legs)
    _title(
        ax,
        f"Lateral shift — {vehicle.name}, {plan.curve.name} curve: Y = {plan.offset:g} m"
        + (f", advance {plan.advance:g} m" if plan.advance else "")
        + f"; {chosen.strategy}: {legs}; needs {chosen.needed_ahead:.2f} m ahead, {chosen.needed_behind:.2f} m behind",
        plan.feasible, plan.reason, width=85,
    )
    return figure


# --------------------------------------------------------------------------- connect


def _arrow(ax: Any, x: float, y: float, heading: float, length: float, colour: str) -> None:
    ax.annotate("", xy=(x + length * math.cos(heading), y + length * math.sin(heading)), xytext=(x, y),
                arrowprops={"arrowstyle": "->", "color": colour, "linewidth": 1.4})


def connect_figure(plan: Any):
    """Connect (§3.1-3.2): start and goal configurations, the chord frame, the fitted legs, and the steering."""
    plt = pyplot()
    vehicle = plan.vehicle
    figure, (ax, prof) = plt.subplots(1, 2, figsize=(12.0, 5.2), layout="constrained",
                                      gridspec_kw={"width_ratios": [1.5, 1.0]})
    start, goal = plan.start, plan.goal
    arrow = 0.6 * vehicle.length
    ax.plot([start.x, goal.x], [start.y, goal.y], color="0.4", linestyle="--", linewidth=0.9, label="chord (fit frame x axis)")
    if plan.route is not None:
        plot_route(ax, plan.route, vehicle, outlines=4)
        worst = max(plan.legs, key=lambda c: c.peak_steer)
        bad = worst.peak_steer > vehicle.max_steer * (1 + 1e-9)
        ax.plot([worst.peak_at[0]], [worst.peak_at[1]], "o", color=_BAD if bad else "k",
                label=f"peak steering {math.degrees(worst.peak_steer):.1f}°")
        if plan.transitional is not None:
            t = plan.transitional
            draw_body(ax, vehicle, t.x, t.y, t.heading, color="tab:cyan", linestyle="--", linewidth=1.4,
                      label="transitional configuration")
    else:
        draw_body(ax, vehicle, start.x, start.y, start.heading, color="tab:green", linewidth=1.6, label="start")
        draw_body(ax, vehicle, goal.x, goal.y, goal.heading, color="tab:purple", linewidth=1.6, label="goal")
    for config, colour in ((start, "tab:green"), (goal, "tab:purple")):
        _arrow(ax, config.x, config.y, config.heading, arrow, colour)
    _scene_axes(ax)
    _legend_below(figure, ax, ncols=4)
    gear = "in reverse" if plan.reverse else "forwards"
    _title(ax, f"Connect — {vehicle.name}, {plan.curve} ({'eq. 9-10' if plan.curve == 'quintic' else 'eq. 11'}), "
               f"driven {gear}; chord {plan.chord_length:.2f} m", plan.feasible, plan.reason)
    if plan.trajectory is not None:  # as driven, with the steering set at standstill
        tr = plan.trajectory
        prof.plot(tr.s, np.degrees(tr.steer), color="tab:blue", label="steering φ as driven")
    elif plan.route is not None:  # not drivable: what the path would need
        samples = plan.route.sample(vehicle.wheelbase, step=0.02)
        steer = np.degrees(samples.steer)
        over = np.abs(steer) > vehicle.max_steer_deg
        prof.plot(samples.s, steer, color="tab:blue", label="steering φ the path needs")
        prof.plot(samples.s, np.where(over, steer, np.nan), color=_BAD, linewidth=2.2, label="beyond the limit")
    else:
        prof.text(0.5, 0.5, "no path y = f(x)", ha="center", va="center", transform=prof.transAxes, color=_BAD)
    if plan.route is not None:
        for sign in (1, -1):
            prof.axhline(sign * vehicle.max_steer_deg, color=_BAD, linestyle=":", linewidth=0.9,
                         label=f"limit ±{vehicle.max_steer_deg:g}°" if sign < 0 else None)
        prof.legend(fontsize="small", loc="best")
    prof.set_xlabel("distance travelled s [m]")
    prof.set_ylabel("steering φ [deg]")
    prof.grid(True, alpha=0.3)
    prof.set_title("steering along the path" + (" (vertical steps: set at standstill)" if plan.trajectory is not None
                   else ": not drivable"), fontsize="small", loc="left")
    return figure

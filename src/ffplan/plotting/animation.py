"""Animations: the vehicle driving a plan in real time, from its trajectory (paper §2, eq. 7).

:func:`animate` writes a GIF (Pillow, through ``matplotlib.animation.PillowWriter``)
or an MP4 (ffmpeg, where it is installed) of a trajectory: the body and its
wheels (the front wheels turned by the steering angle φ) at each frame, the
footprint trail it leaves, the rear-axle path ahead and behind, the obstacles
(parked cars, kerb, a moving obstacle), lane lines or space limits, and a clock
with the steering angle and the speed. The body is outlined in red, and the
clock says COLLISION, in the frames where it overlaps an obstacle (the exact
signed distance of :func:`ffplan.footprint.signed_distance` below 0).

Timing
------
Frame k shows the state at trajectory time ``t_k = k · Δ · playback`` (the
last frame: the end, ``t = duration``), where Δ is the frame delay in wall
time. Δ is a whole number of centiseconds (a GIF stores delays in 1/100 s):
1/``fps`` (default 10 fps, Δ = 0.1 s) unless that would give more than
``max_frames`` frames, in which case Δ is lengthened (fewer frames per second,
the same real-time duration) so that the file is written in seconds. The
animation lasts ``n · Δ`` ≈ ``duration / playback`` (within one frame).

matplotlib is imported only inside the functions here.
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ffplan.errors import InputError
from ffplan.footprint import Rect, body_corners, signed_distance
from ffplan.records import record

__all__ = [
    "ANIMATION_SUFFIXES",
    "DEFAULT_FPS",
    "MAX_FRAMES",
    "FrameTimes",
    "frame_times",
    "mp4_available",
    "animate",
    "scene_of",
    "animate_plan",
]

#: Animation formats, chosen by the file's extension.
ANIMATION_SUFFIXES = (".gif", ".mp4")
#: Frames per second unless the frame cap lowers it.
DEFAULT_FPS = 10
#: At most this many frames (a long lane change at ×1 gets longer frames, not more of them).
MAX_FRAMES = 240

_GEAR_COLOUR = {1: "tab:blue", -1: "tab:orange", 0: "0.45"}
_GEAR_WORD = {1: "forward", -1: "reverse", 0: "standstill"}


@record
class FrameTimes:
    """When each frame is shown.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Trajectory time of each frame, s (0 … duration).
    delay_cs : int
        Time each frame is shown, centiseconds (wall time).
    playback : float
        Trajectory seconds per wall-clock second.
    capped : bool
        True when :data:`MAX_FRAMES` lengthened the frames beyond 1/fps.
    """

    t: np.ndarray
    delay_cs: int
    playback: float
    capped: bool

    @property
    def fps(self) -> float:
        """Frames per second of wall time."""
        return 100.0 / self.delay_cs

    @property
    def length(self) -> float:
        """Wall-clock length of the animation, s: n × delay."""
        return self.t.size * self.delay_cs / 100.0


def frame_times(duration: float, playback: float = 1.0, *, fps: int = DEFAULT_FPS,
                max_frames: int = MAX_FRAMES) -> FrameTimes:
    """Frame times for a trajectory of ``duration`` seconds shown ``playback`` times as fast.

    Parameters
    ----------
    duration : float
        Trajectory duration, s (≥ 0).
    playback : float
        Speed-up factor (> 0): 2 plays twice as fast, 0.5 in slow motion.
    fps : int
        Frames per second wanted (the delay is rounded to whole centiseconds).
    max_frames : int
        Upper bound on the number of frames.

    Returns
    -------
    FrameTimes
        ``n = max(1, round(duration / playback / Δ))`` frames, so that
        ``n · Δ`` is ``duration / playback`` within half a frame (one frame
        for a still picture).
    """
    if not (math.isfinite(playback) and playback > 0):
        raise InputError(f"playback must be a positive finite factor, got {playback!r}")
    wall_cs = max(float(duration), 0.0) / playback * 100.0
    delay = max(1, round(100.0 / fps))
    capped = False
    if wall_cs / delay > max_frames:
        delay = math.ceil(wall_cs / max_frames)
        capped = True
    n = max(1, round(wall_cs / delay))
    if n == 1:
        t = np.array([float(duration)])
    else:
        t = np.minimum(np.arange(n) * float(duration) / (n - 1), float(duration))
    return FrameTimes(t, int(delay), float(playback), capped)


def mp4_available() -> bool:
    """Whether matplotlib finds ffmpeg to write MP4."""
    from matplotlib import animation

    return bool(animation.writers.is_available("ffmpeg"))


# --------------------------------------------------------------------------- drawing


def _wheels(vehicle: Any, x: float, y: float, heading: float, steer: float) -> list[np.ndarray]:
    """The four wheels as rectangles (4, 2) in the scene: rear straight, front turned by φ."""
    radius = min(0.35, 0.18 * vehicle.wheelbase)
    half_w = min(0.12, 0.08 * vehicle.width)
    track = vehicle.track_width - 2 * half_w if vehicle.track is None else vehicle.track
    local = np.array([[radius, -half_w], [radius, half_w], [-radius, half_w], [-radius, -half_w]])
    wheels = []
    for ax, turn in ((0.0, 0.0), (vehicle.wheelbase, steer)):
        for side in (-0.5, 0.5):
            c, s = math.cos(turn), math.sin(turn)
            rotated = local @ np.array([[c, s], [-s, c]]) + np.array([ax, side * track])
            ch, sh = math.cos(heading), math.sin(heading)
            scene = rotated @ np.array([[ch, sh], [-sh, ch]]) + np.array([x, y])
            wheels.append(scene)
    return wheels


def _extent(points: np.ndarray, margin: float) -> tuple[float, float, float, float]:
    lo = points.min(axis=0) - margin
    hi = points.max(axis=0) + margin
    return float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])


def animate(
    route: Any,
    trajectory: Any,
    vehicle: Any,
    path: Path | str,
    *,
    obstacles: Sequence[Rect] = (),
    obstacle_at: Callable[[float], Rect | None] | None = None,
    lanes: Sequence[float] = (),
    limits_x: Sequence[tuple[float, str]] = (),
    goal: tuple[float, float, float] | None = None,
    title: str = "",
    playback: float = 1.0,
    fps: int = DEFAULT_FPS,
    max_frames: int = MAX_FRAMES,
    dpi: int = 80,
) -> FrameTimes:
    """Write an animation of ``vehicle`` driving ``trajectory`` to ``path`` (.gif or .mp4), atomically.

    Parameters
    ----------
    route : ffplan.route.Route or None
        The planned legs: their rear-axle path is drawn faintly for the whole plan.
    trajectory : ffplan.trajectory.Trajectory or None
        Time along the route (arrays ``t, x, y, heading, steer, speed, gear`` of shape (n,),
        s, m, rad, m/s). None (a path that cannot be driven): one still frame of the
        route, saying so.
    vehicle : ffplan.vehicle.Vehicle
    path : path
        Output file; ``.gif`` (Pillow) or ``.mp4`` (needs ffmpeg).
    obstacles : sequence of Rect
        Fixed obstacles (parked cars, kerb), m.
    obstacle_at : callable, optional
        ``t -> Rect or None``: a moving obstacle's footprint at trajectory time t (overtaking).
    lanes : sequence of float
        y of lane lines, m (the middle one dashed).
    limits_x : sequence of (float, str)
        Vertical limits (x, m; label): the end of the free space ahead and behind.
    goal : (x, y, heading), optional
        A goal configuration to outline (m, m, rad).
    title : str
        Shown above the scene.
    playback : float
        Trajectory seconds per wall-clock second (1: real time).
    fps, max_frames : int
        See :func:`frame_times`.
    dpi : int
        Resolution of the frames.

    Returns
    -------
    FrameTimes
        The frames written.

    Raises
    ------
    InputError
        When the file cannot be written, or .mp4 is asked for without ffmpeg.
    """
    from ffplan.output import atomic_writer
    from ffplan.plotting import pyplot

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in ANIMATION_SUFFIXES:
        raise InputError(f"cannot animate to '{path}': use a .gif or .mp4 file")
    if suffix == ".mp4" and not mp4_available():
        raise InputError(f"cannot write '{path}': MP4 needs ffmpeg, which is not installed; write a .gif instead")
    plt = pyplot()
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Polygon, Rectangle

    drivable = trajectory is not None and getattr(trajectory, "t", np.empty(0)).size > 0
    duration = float(trajectory.duration) if drivable else 0.0
    times = frame_times(duration, playback, fps=fps, max_frames=max_frames)

    # -- what is where: the states at the frame times, and the extent of the scene
    if drivable:
        tr = trajectory
        t_rows = np.asarray(tr.t, dtype=float)
        fx = np.interp(times.t, t_rows, tr.x)
        fy = np.interp(times.t, t_rows, tr.y)
        fh = np.interp(times.t, t_rows, tr.heading)
        fs = np.interp(times.t, t_rows, tr.steer)
        fv = np.interp(times.t, t_rows, tr.speed)
        index = np.clip(np.searchsorted(t_rows, times.t, side="right") - 1, 0, t_rows.size - 1)
        fgear = np.asarray(tr.gear)[index]
        path_x, path_y = np.asarray(tr.x), np.asarray(tr.y)
        path_h = np.asarray(tr.heading)
    elif route is not None and route.legs:
        samples = route.sample(vehicle.wheelbase, step=0.05)
        path_x, path_y, path_h = samples.x, samples.y, samples.heading
        fx, fy, fh = path_x[:1], path_y[:1], path_h[:1]
        fs, fv, fgear = np.zeros(1), np.zeros(1), np.zeros(1, dtype=int)
    else:
        raise InputError("nothing to animate: the plan has no path")
    bodies = body_corners(vehicle, fx, fy, fh)  # (n, 4, 2)
    # The clearance of the body at each frame to the nearest obstacle (where it is then), m: < 0 is a collision.
    gaps = [signed_distance(bodies, rect) for rect in obstacles]
    if obstacle_at is not None:
        where = [obstacle_at(float(t)) for t in times.t]
        gaps += [np.array([signed_distance(bodies[k][None], r)[0] if r is not None else np.inf
                           for k, r in enumerate(where)])]
    clearance = np.min(gaps, axis=0) if gaps else np.full(times.t.size, np.inf)
    every = body_corners(vehicle, path_x, path_y, path_h).reshape(-1, 2)
    pts = [every, bodies.reshape(-1, 2)]
    pts += [r.corners() for r in obstacles if r.name != "kerb"]
    if obstacle_at is not None:
        for when in (times.t[0], times.t[-1]):
            rect = obstacle_at(float(when))
            if rect is not None:
                pts.append(rect.corners())
    for x, _ in limits_x:
        pts.append(np.array([[x, float(every[:, 1].mean())]]))
    if goal is not None:
        pts.append(body_corners(vehicle, np.array([goal[0]]), np.array([goal[1]]), np.array([goal[2]]))[0])
    x0, x1, y0, y1 = _extent(np.vstack(pts), 0.6)
    for rect in obstacles:
        if rect.name == "kerb":  # the kerb runs along the whole scene: show a 0.3 m strip of it
            if rect.y_min >= 0.5 * (y0 + y1):
                y1 = max(y1, rect.y_min + 0.3)
            else:
                y0 = min(y0, rect.y_max - 0.3)
    if lanes:
        y0, y1 = min(y0, min(lanes) - 0.4), max(y1, max(lanes) + 0.4)
    span_x, span_y = x1 - x0, y1 - y0
    # A long thin scene (a lane change, an overtaking at speed) is seen through a camera window of
    # ``view_x`` metres that turns a page when the body nears its edge, so that the vehicle is not a speck
    # (and the static scene is drawn again only at a page turn).
    view_x = max(30.0, 4.0 * span_y, 4.0 * vehicle.length)
    follow = span_x > 1.25 * view_x
    if not follow:
        view_x = span_x

    # -- the figure: the scene to scale, the title and clock above it, the legend below it
    width, top_in, bottom_in = 9.0, 0.95, 1.0
    scene_h = float(np.clip((width - 0.9) * span_y / max(view_x, 1e-9), 1.5, 6.0))
    height = scene_h + top_in + bottom_in
    figure = plt.figure(figsize=(width, height), dpi=dpi)
    ax = figure.add_axes((0.7 / width, bottom_in / height, (width - 0.9) / width, scene_h / height))
    ax.set_xlim(x0, x0 + view_x)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.25)
    for k, y_lane in enumerate(sorted(lanes)):
        middle = 0 < k < len(lanes) - 1
        ax.axhline(y_lane, color="0.35", linewidth=0.9, linestyle="--" if middle else "-", zorder=1)
    kerbs = [rect for rect in obstacles if _is_kerb(rect.name)]
    for rect in obstacles:
        kerb = _is_kerb(rect.name)
        ax.add_patch(Rectangle((rect.x_min, rect.y_min), rect.x_max - rect.x_min, rect.y_max - rect.y_min,
                               facecolor="#e8e2d0" if kerb else "#d0d0d0", edgecolor="dimgray",
                               hatch="//" if kerb else None, linewidth=1.0, zorder=2,
                               label=("kerbs" if len(kerbs) > 1 else "kerb") if kerb and rect is kerbs[0] else None))
        if not kerb:
            ax.annotate(rect.name.replace("_", " "), ((rect.x_min + rect.x_max) / 2, (rect.y_min + rect.y_max) / 2),
                        ha="center", va="center", fontsize="small", color="0.3", zorder=3)
    if any(not _is_kerb(r.name) for r in obstacles):
        ax.plot([], [], "s", color="#d0d0d0", markeredgecolor="dimgray", label="parked cars")
    middle_x = 0.5 * (x0 + x1)
    for x, label in limits_x:
        right = x > middle_x
        ax.axvline(x, color="k", linewidth=1.2, linestyle="-", zorder=2)
        ax.annotate(label, (x, y1), textcoords="offset points", xytext=(-3 if right else 3, -10), fontsize="x-small",
                    color="0.2", ha="right" if right else "left")
    ax.plot(path_x, path_y, color="0.55", linewidth=0.9, linestyle=":", zorder=3, label="planned rear-axle path")
    if goal is not None:
        ring = body_corners(vehicle, np.array([goal[0]]), np.array([goal[1]]), np.array([goal[2]]))[0]
        ax.add_patch(Polygon(ring, closed=True, fill=False, edgecolor="tab:purple", linestyle="--", linewidth=1.2,
                             zorder=3, label="goal"))
    animated: list[Any] = []
    moving = None
    if obstacle_at is not None:
        moving = Rectangle((0, 0), 0, 0, facecolor="0.75", edgecolor="k", zorder=4, label="obstacle")
        ax.add_patch(moving)
        animated.append(moving)
    trail = LineCollection([], colors="0.3", linewidths=0.6, alpha=0.4, zorder=4)
    ax.add_collection(trail)
    ax.plot([], [], color="0.3", linewidth=0.6, alpha=0.6, label="footprint trail")
    (travelled,) = ax.plot([], [], color="k", linewidth=1.3, zorder=5, label="rear axle so far")
    body = Polygon(bodies[0], closed=True, facecolor=_GEAR_COLOUR[1], edgecolor="k", alpha=0.6, linewidth=1.2,
                   zorder=6)
    ax.add_patch(body)
    wheels = [Polygon(w, closed=True, facecolor="k", edgecolor="k", zorder=7)
              for w in _wheels(vehicle, fx[0], fy[0], fh[0], fs[0])]
    for wheel in wheels:
        ax.add_patch(wheel)
    for gear in [g for g in (1, -1) if np.any(fgear == g)] or [1]:
        ax.plot([], [], "s", color=_GEAR_COLOUR[gear], alpha=0.6, markeredgecolor="k",
                label=f"vehicle, {_GEAR_WORD[gear]}")
    if np.any(clearance < 0.0):
        ax.plot([], [], color="tab:red", linewidth=2.4, label="body overlapping an obstacle")
    handles, labels = ax.get_legend_handles_labels()
    figure.legend(handles, labels, loc="lower center", ncols=min(4, len(labels)), fontsize="small", frameon=False,
                  bbox_to_anchor=(0.5, 0.0))
    figure.text(0.7 / width, 1.0 - 0.12 / height, title, ha="left", va="top", fontsize="small")
    rate = f"×{times.playback:g}" + (f" ({times.fps:.3g} frames/s: at most {max_frames} frames)" if times.capped else "")
    if drivable:
        figure.text(0.7 / width, 1.0 - 0.68 / height, f"duration {duration:.1f} s, playback {rate}", ha="left",
                    va="top", fontsize="small", color="0.3")
    clock = figure.text(0.7 / width, 1.0 - 0.36 / height, "", ha="left", va="top", fontsize="medium",
                        family="monospace")
    animated += [trail, travelled, body, *wheels, clock]

    trail_segments: list[np.ndarray] = []
    last = [math.inf, math.inf, math.inf]  # pose of the last outline left on the trail
    trail_step = 0.3 * vehicle.length  # an outline each time the vehicle has moved this far, m ...
    trail_turn = math.radians(10.0)  # ... or turned this much

    view = [x0]  # left edge of the camera window, m

    def draw(k: int) -> bool:
        """Set the artists to frame k; True when the camera moved (the static scene must be redrawn)."""
        gear = int(fgear[k])
        changed = False
        if follow:  # the window turns a page when the body nears its edge, the vehicle 30 % in from the back
            low, high = float(bodies[k][:, 0].min()), float(bodies[k][:, 0].max())
            left = view[0]
            if high > left + 0.9 * view_x or low < left + 0.1 * view_x or k == 0:
                nxt = min(k + 1, fx.size - 1)
                forward = fx[nxt] >= fx[k] if nxt != k else True
                centre = 0.5 * (low + high)
                left = centre - (0.3 if forward else 0.7) * view_x
                left = float(np.clip(left, x0, max(x0, x1 - view_x)))
                changed = left != view[0] or k == 0
                view[0] = left
                ax.set_xlim(left, left + view_x)
        body.set_xy(bodies[k])
        body.set_facecolor(_GEAR_COLOUR.get(gear, "0.45"))
        hit = clearance[k] < 0.0
        body.set_edgecolor("tab:red" if hit else "k")
        body.set_linewidth(2.4 if hit else 1.2)
        for wheel, ring in zip(wheels, _wheels(vehicle, fx[k], fy[k], fh[k], fs[k])):
            wheel.set_xy(ring)
        moved = math.hypot(fx[k] - last[0], fy[k] - last[1]) >= trail_step or abs(fh[k] - last[2]) >= trail_turn
        if moved or k == times.t.size - 1:
            trail_segments.append(np.vstack([bodies[k], bodies[k][:1]]))
            last[:] = [fx[k], fy[k], fh[k]]
        trail.set_segments(list(trail_segments))
        if drivable:
            upto = np.searchsorted(t_rows, times.t[k], side="right")
            travelled.set_data(np.append(path_x[:upto], fx[k]), np.append(path_y[:upto], fy[k]))
            clock.set_text(f"t {times.t[k]:5.1f} s   steering {math.degrees(fs[k]):+5.1f}°   "
                           f"speed {fv[k]:+5.2f} m/s {_GEAR_WORD.get(gear, '')}" + ("   COLLISION" if hit else ""))
            clock.set_color("tab:red" if hit else "k")
        else:
            clock.set_text("not drivable: the path needs more steering than the vehicle has")
        if moving is not None:
            rect = obstacle_at(float(times.t[k]))
            moving.set_visible(rect is not None)
            if rect is not None:
                moving.set_bounds(rect.x_min, rect.y_min, rect.x_max - rect.x_min, rect.y_max - rect.y_min)
        return changed

    try:
        with atomic_writer(path, "wb") as handle:
            if suffix == ".gif":
                _write_gif(figure, animated, draw, times, handle)
            else:
                _write_mp4(figure, draw, times, handle, dpi)
    finally:
        plt.close(figure)
    return times


def _write_gif(figure: Any, animated: list[Any], draw: Callable[[int], bool], times: FrameTimes, handle: Any) -> None:
    """Render the frames, the moving artists over the static scene (drawn again only when the camera moves),
    and let Pillow write the GIF."""
    from PIL import Image

    for artist in animated:
        artist.set_animated(True)
    canvas = figure.canvas
    canvas.draw()
    background = canvas.copy_from_bbox(figure.bbox)
    frames = []
    for k in range(times.t.size):
        if draw(k):
            canvas.draw()
            background = canvas.copy_from_bbox(figure.bbox)
        canvas.restore_region(background)
        for artist in animated:
            figure.draw_artist(artist)
        rgba = np.asarray(canvas.buffer_rgba())
        frame = Image.fromarray(rgba[..., :3].copy())
        frames.append(frame.quantize(colors=64, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE))
    frames[0].save(handle, format="GIF", save_all=True, append_images=frames[1:], duration=times.delay_cs * 10,
                   loop=0, optimize=False, disposal=1)


def _write_mp4(figure: Any, draw: Callable[[int], bool], times: FrameTimes, handle: Any, dpi: int) -> None:
    """ffmpeg through matplotlib, into a scratch file copied to ``handle``."""
    from matplotlib import animation

    writer = animation.FFMpegWriter(fps=100.0 / times.delay_cs, codec="h264", extra_args=["-pix_fmt", "yuv420p"])
    with tempfile.TemporaryDirectory(prefix="ffplan-") as tmp:
        scratch = os.path.join(tmp, "animation.mp4")
        with writer.saving(figure, scratch, dpi):
            for k in range(times.t.size):
                draw(k)
                writer.grab_frame()
        with open(scratch, "rb") as rendered:
            shutil.copyfileobj(rendered, handle)


# --------------------------------------------------------------------------- the manoeuvres' scenes


def _is_kerb(name: str) -> bool:
    """A kerb among the obstacles: the park's ``kerb``, the turn's ``near_kerb`` and ``far_kerb``."""
    return name == "kerb" or name.endswith("_kerb")


def scene_of(kind: str, plan: Any) -> dict[str, Any]:
    """Keyword arguments of :func:`animate` for a plan of a manoeuvre command.

    ``kind`` is the command: ``park``, ``moveoff`` (the parked cars and kerb of
    ``plan.obstacles``), ``turn`` (its two kerbs), ``lanechange`` (lane lines), ``overtake`` (lane lines
    and the obstacle where it is at each moment), ``shift`` (the ends of the
    free space ahead and behind), ``connect`` (the goal configuration).
    """
    vehicle = plan.vehicle
    if kind in ("park", "moveoff", "turn"):  # the parked cars and kerb; for turn, the two kerbs
        return {"obstacles": tuple(plan.obstacles)}
    if kind == "lanechange":
        w = plan.lane_width
        return {"lanes": (-0.5 * w, 0.5 * w, 1.5 * w)}
    if kind == "overtake":
        w = plan.offset
        return {"lanes": (-0.5 * w, 0.5 * w, 1.5 * w), "obstacle_at": plan.obstacle_at}
    if kind == "shift":
        return {"limits_x": ((vehicle.front_reach + plan.space_ahead, f"end of the space ahead ({plan.space_ahead:g} m)"),
                             (-vehicle.rear_overhang - plan.space_behind,
                              f"end of the space behind ({plan.space_behind:g} m)"))}
    if kind == "connect":
        return {"goal": (plan.goal.x, plan.goal.y, plan.goal.heading)}
    raise ValueError(f"no scene for {kind!r}")


def animate_plan(kind: str, plan: Any, trajectory: Any, path: Path | str, *, playback: float = 1.0,
                 title: str = "") -> FrameTimes:
    """:func:`animate` a manoeuvre command's plan, its scene from :func:`scene_of`."""
    return animate(getattr(plan, "route", None), trajectory, plan.vehicle, path, title=title, playback=playback,
                   **scene_of(kind, plan))

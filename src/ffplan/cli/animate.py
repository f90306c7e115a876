"""The ``--gif`` and ``--playback`` options of the manoeuvre commands, declared once.

``--gif FILE`` writes an animation of the plan (:mod:`ffplan.plotting.animation`):
``.gif`` always (Pillow), ``.mp4`` where ffmpeg is installed (else exit 2 before
any planning). ``--playback FACTOR`` plays the trajectory that many times as
fast as real time (default 1).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ffplan import validation
from ffplan.cli.options import output_file

__all__ = ["GifOpt", "PlaybackOpt", "DEFAULT_PLAYBACK", "PLAYBACK_RANGE", "write_animation"]

#: Default playback factor: real time.
DEFAULT_PLAYBACK = 1.0
#: The playback factors accepted: from a hundredth of real time to a hundred times as fast.
PLAYBACK_RANGE = (0.01, 100.0)


def animation_file(ctx: typer.Context, param: typer.CallbackParam, value: Optional[Path]) -> Optional[Path]:
    """Callback: a .gif (or, with ffmpeg installed, .mp4) file in a directory that exists, and not the
    file of another output option of the same command."""
    value = output_file(ctx, param, value)
    if value is None:
        if _given(ctx, "playback"):
            raise _playback_alone()
        return None
    suffix = value.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise typer.BadParameter(f"unsupported file type {validation.quote(value.suffix or value.name)}; "
                                 "use .gif (or .mp4 with ffmpeg)")
    if suffix == ".mp4":
        from ffplan.plotting.animation import mp4_available

        if not mp4_available():
            raise typer.BadParameter(f"{validation.show_path(value)}: writing .mp4 needs ffmpeg, which is not installed; use a .gif file")
    return value


def _given(ctx: Optional[typer.Context], name: str) -> bool:
    """Whether the option ``name`` was given (on the command line), not left at its default."""
    if ctx is None:
        return False
    source = ctx.get_parameter_source(name)
    return getattr(source, "name", None) in ("COMMANDLINE", "ENVIRONMENT")


def _playback_alone() -> typer.BadParameter:
    return typer.BadParameter("only with --gif: it sets the speed of the animation --gif writes; give --gif "
                              "FILE.gif or leave --playback out", param_hint="'--playback'")


def playback_value(ctx: typer.Context, value: Optional[float]) -> Optional[float]:
    """Callback: a playback factor, finite, within :data:`PLAYBACK_RANGE`; refused without ``--gif``.

    Click runs the callbacks of the options given in the order they were given, then the others: whichever
    of ``--gif`` and ``--playback`` comes second sees the other, so both check.
    """
    if value is None:
        return None
    if "gif" in ctx.params and ctx.params["gif"] is None and _given(ctx, "playback"):
        raise _playback_alone()
    low, high = PLAYBACK_RANGE
    if not math.isfinite(value) or not low <= value <= high:
        raise typer.BadParameter(f"must be a speed-up factor between {low:g} and {high:g} (1 = real time), got {value!r}")
    return value


GifOpt = Annotated[
    Optional[Path],
    typer.Option(
        "--gif",
        metavar="FILE.gif",
        callback=animation_file, readable=False,
        help=(
            "Animate the plan: the vehicle driving its trajectory in real time (see --playback), its footprint "
            "trail, the obstacles, a clock and the steering angle. .gif, or .mp4 where ffmpeg is installed."
        ),
    ),
]
PlaybackOpt = Annotated[
    float,
    typer.Option(
        "--playback",
        metavar="FACTOR",
        callback=playback_value,
        help="Speed of the --gif animation relative to real time: 2 twice as fast, 0.5 slow motion (0.01 to 100).",
    ),
]


def write_animation(kind: str, plan: Any, trajectory: Any, path: Optional[Path], playback: float, title: str) -> None:
    """Write the ``--gif`` animation of a plan of command ``kind``; nothing when ``path`` is None."""
    if path is None:
        return
    from ffplan.plotting.animation import animate_plan

    animate_plan(kind, plan, trajectory, path, playback=playback, title=title)

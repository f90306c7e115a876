"""Make the pictures of the docs from the current code.

Run from the repository's root with ffplan installed (``pip install .``)::

    python docs/make_figures.py

Each figure is drawn by the installed ``ffplan`` command line, exactly as a
user would draw it, and written to ``docs/img/``. The commands are listed in
``FIGURES`` below; the docs quote the same commands beside the pictures.
"""

from __future__ import annotations

import pathlib
import shutil
import subprocess
import sys

IMG = pathlib.Path(__file__).resolve().parent / "img"

#: resolution of the committed pictures: the command line draws at its own
#: resolution; the pictures are resampled to this one to keep the
#: repository small.
DPI = 100

#: file name in docs/img -> the ffplan arguments that draw it (the output
#: option is added at the end).  Exit 1 (infeasible) would still draw a
#: picture, but every figure here is of a feasible plan: any non-zero exit
#: status is treated as a failure.
FIGURES: dict[str, list[str]] = {
    # the README's worked example: the car reversing into a 6.2 m gap
    "park-sweep.png": ["park", "--gap", "6.2", "--kerb", "0.3", "--png"],
    # a 4.6 m gap, shorter than any one move allows: three moves at full lock
    "park-moves.png": ["park", "--gap", "4.6", "--png"],
    # turning round in a 6 m road: a three-point turn
    "turn.png": ["turn", "--road-width", "6", "--png"],
    # every registered curve's park side by side (car, default offset and clearance)
    "curves.png": ["curves", "--png"],
    # a lane change at 10 m/s (the quintic, lengthened for 2 m/s² lateral acceleration)
    "lanechange.png": ["lanechange", "--speed", "10", "--png"],
    # passing a stationary 4.5 m obstacle at 10 m/s
    "overtake.png": ["overtake", "--obstacle-length", "4.5", "--png"],
    # the paper's Fig. 5: the steering the three curves need along x (car, X = 6 m)
    "plot-steering.png": ["plot", "steering", "-o"],
}


def ffplan_command() -> list[str]:
    """The installed ``ffplan`` script, or ``python -m ffplan`` beside this Python."""
    exe = shutil.which("ffplan")
    return [exe] if exe else [sys.executable, "-m", "ffplan"]


def shrink(path: pathlib.Path, dpi: float = DPI) -> None:
    """Resample the PNG at ``path`` to ``dpi`` (Pillow, a matplotlib dependency)."""
    from PIL import Image

    with Image.open(path) as im:
        src = float(im.info.get("dpi", (dpi, dpi))[0])
        if src <= dpi * 1.01:
            return
        size = (round(im.width * dpi / src), round(im.height * dpi / src))
        small = im.convert("RGB").resize(size, Image.LANCZOS)
    # 256 colours: line drawings lose nothing visible and the files shrink 3-4x
    small = small.quantize(colors=256)
    small.save(path, dpi=(dpi, dpi), optimize=True)


def main() -> int:
    IMG.mkdir(exist_ok=True)
    base = ffplan_command()
    for name, args in FIGURES.items():
        target = IMG / name
        cmd = [*base, *args, str(target)]
        done = subprocess.run(cmd, capture_output=True, text=True)
        if done.returncode != 0:
            print(f"make_figures: {' '.join(cmd[len(base):])} exited {done.returncode}: "
                  f"{done.stderr.strip()}", file=sys.stderr)
            return 1
        shrink(target)
        print(f"{target.relative_to(IMG.parent.parent)}  ({target.stat().st_size // 1024} KiB)"
              f"  ffplan {' '.join(args)} {target.name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

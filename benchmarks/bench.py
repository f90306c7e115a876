#!/usr/bin/env python
"""ffplan benchmarks: the figures the issues ask for, as ratios to a baseline measured in the same run.

Usage::

    python benchmarks/bench.py                # every section
    python benchmarks/bench.py startup park   # some sections

Run it with the Python of an environment where ffplan is installed. Wall
times are medians over interleaved repetitions (these machines are noisy);
each figure is reported against its baseline from the same run.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

SECTIONS: dict[str, Callable[[argparse.Namespace], None]] = {}


def section(name: str):
    def register(func):
        SECTIONS[name] = func
        return func

    return register


def ffplan_exe() -> list[str]:
    script = Path(sys.executable).with_name("ffplan")
    return [str(script)] if script.exists() else [sys.executable, "-m", "ffplan"]


def wall(cmd: list[str], cwd: str) -> float:
    start = time.perf_counter()
    proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    elapsed = time.perf_counter() - start
    if proc.returncode not in (0, 1):
        raise SystemExit(f"benchmark command failed ({proc.returncode}): {' '.join(cmd)}\n{proc.stderr.decode()}")
    return elapsed


def cold_start(commands: dict[str, list[str]], repeat: int) -> dict[str, float]:
    """Median wall time of each command, runs interleaved so that drift hits all alike."""
    times: dict[str, list[float]] = {name: [] for name in commands}
    with tempfile.TemporaryDirectory() as cwd:
        for name, cmd in commands.items():  # warm the file cache once
            wall(cmd, cwd)
        for _ in range(repeat):
            for name, cmd in commands.items():
                times[name].append(wall(cmd, cwd))
    return {name: statistics.median(values) for name, values in times.items()}


def report(title: str, medians: dict[str, float], baseline: str, targets: dict[str, float]) -> None:
    base = medians[baseline]
    print(f"\n## {title}")
    print(f"{'command':<58} {'median s':>9} {'ratio':>7} {'target':>7}")
    for name, value in medians.items():
        ratio = value / base
        target = targets.get(name)
        mark = "" if target is None else (" ok" if ratio <= target else " MISSED")
        print(f"{name:<58} {value:9.3f} {ratio:7.2f} {('≤ %.1f' % target) if target else '':>7}{mark}")


@section("startup")
def startup(args: argparse.Namespace) -> None:
    """Issue 2: cold start of `xmin --json` and `--help` against importing numpy, typer, rich, yaml."""
    exe = ffplan_exe()
    commands = {
        "baseline: python -c 'import numpy, typer, rich, yaml'": [sys.executable, "-c", "import numpy, typer, rich, yaml"],
        "ffplan xmin --vehicle car --curve all --json": [*exe, "xmin", "--vehicle", "car", "--curve", "all", "--json"],
        "ffplan --help": [*exe, "--help"],
    }
    medians = cold_start(commands, args.repeat)
    names = list(commands)
    report("Cold start (issue 2)", medians, names[0], {names[1]: 1.5, names[2]: 1.5})


@section("park")
def park(args: argparse.Namespace) -> None:
    """Issue 3: one park answer in-process; cold starts of park --json and --png against their baselines."""
    import timeit

    from ffplan.manoeuvres.parking import plan_park
    from ffplan.profiles import resolve_vehicle

    car = resolve_vehicle("car")
    plan_park(car, 6.2)
    number = 20
    runs = [timeit.timeit(lambda: plan_park(car, 6.2), number=number) / number for _ in range(5)]
    print("\n## One park answer in-process (issue 3)")
    print(f"plan_park(car, gap=6.2), all three curves: median {statistics.median(runs) * 1e3:.1f} ms "
          f"(best {min(runs) * 1e3:.1f} ms) over 5 x {number} calls")
    exe = ffplan_exe()
    with tempfile.TemporaryDirectory() as tmp:
        png = str(Path(tmp) / "park.png")
        commands = {
            "baseline: python -c 'import numpy, typer, rich, yaml'": [sys.executable, "-c", "import numpy, typer, rich, yaml"],
            "ffplan park --gap 6.2 --json": [*exe, "park", "--gap", "6.2", "--json"],
            "baseline + matplotlib: ... yaml, matplotlib.pyplot": [
                sys.executable, "-c", "import numpy, typer, rich, yaml, matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot"],
            "ffplan park --gap 6.2 --png F.png": [*exe, "park", "--gap", "6.2", "--png", png],
        }
        medians = cold_start(commands, args.repeat)
    names = list(commands)
    report("Cold start of park (issue 3)", {k: medians[k] for k in names[:2]}, names[0], {names[1]: 2.0})
    report("Cold start of park with a picture (issue 3)", {k: medians[k] for k in names[2:]}, names[2], {})


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sections", nargs="*", choices=[[], *SECTIONS] if False else None, help=f"any of {', '.join(SECTIONS)}")
    parser.add_argument("--repeat", type=int, default=7, help="repetitions for each wall-time median (>= 5)")
    args = parser.parse_args()
    unknown = [s for s in args.sections if s not in SECTIONS]
    if unknown:
        parser.error(f"unknown section(s) {', '.join(unknown)}; choose from {', '.join(SECTIONS)}")
    args.repeat = max(5, args.repeat)
    import numpy

    print(f"# ffplan benchmarks — {platform.node()}, {platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, numpy {numpy.__version__}")
    for name in args.sections or list(SECTIONS):
        SECTIONS[name](args)


if __name__ == "__main__":
    main()

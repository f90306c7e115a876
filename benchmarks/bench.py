#!/usr/bin/env python
"""ffplan benchmarks: the figures the issues ask for, as ratios to a baseline measured in the same run.

Usage::

    python benchmarks/bench.py                # every section
    python benchmarks/bench.py startup park   # some sections
    python benchmarks/bench.py batch --repeat 5

Run it with the Python of an environment where ffplan is installed — a
normal (non-editable) install, as users have it: pip compiles the bytecode
then, whereas an editable install under PYTHONDONTWRITEBYTECODE recompiles
ffplan's modules at every start. Wall times are medians over interleaved
repetitions (these machines are noisy); each figure is reported against its
baseline from the same run.
"""

from __future__ import annotations

import argparse
import os
import platform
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


# --------------------------------------------------------------------------- batch (issue 5)


def _random_profiles(directory: Path, count: int, rng) -> list[str]:
    """``count`` random vehicle profiles as YAML files; their paths relative to ``directory.parent``."""
    directory.mkdir()
    paths = []
    for k in range(count):
        name = f"random{k:03d}"
        (directory / f"{name}.yaml").write_text(
            f"name: {name}\nwidth: {rng.uniform(0.6, 2.6):.4f}\nfront_overhang: {rng.uniform(0.1, 1.6):.4f}\n"
            f"wheelbase: {rng.uniform(0.8, 7.0):.4f}\nrear_overhang: {rng.uniform(0.1, 2.2):.4f}\n"
            f"max_steer_deg: {rng.uniform(25.0, 50.0):.3f}\noffset: {rng.uniform(1.0, 4.0):.4f}\n")
        paths.append(f"{directory.name}/{name}.yaml")
    return paths


def _write_jobs(path: Path, header: list[str], rows) -> Path:
    import csv

    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)
    return path


def _xmin_rows(count: int, vehicles: list[str], rng):
    curves = ("quintic", "cubic", "cosine", "triangular")
    for _ in range(count):
        yield ("xmin", rng.choice(vehicles), rng.choice(curves), f"{rng.uniform(0.3, 4.5):.6f}")


def _descendants(root: int) -> list[int]:
    """Pids of ``root`` and every process below it (Linux /proc)."""
    children: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as handle:
                fields = handle.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(fields[1]), []).append(int(entry))
    found, todo = [], [root]
    while todo:
        pid = todo.pop()
        found.append(pid)
        todo.extend(children.get(pid, ()))
    return found


def _rss_kb(pid: int) -> int:
    try:
        with open(f"/proc/{pid}/status") as handle:
            for line in handle:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def _measure_memory(cmd: list[str]) -> None:
    """Helper mode (``bench.py _memory CMD...``): run CMD, print its peak RSS as JSON.

    Run in a fresh process so that ``ru_maxrss`` of the children is this command's alone.
    """
    import json
    import resource

    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    tree = 0
    while proc.poll() is None:
        tree = max(tree, sum(_rss_kb(pid) for pid in _descendants(proc.pid)))
        time.sleep(0.01)
    print(json.dumps({"code": proc.returncode, "seconds": time.perf_counter() - start, "tree_kb": tree,
                      "single_kb": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss}))


def peak_memory(cmd: list[str], cwd: str) -> tuple[float, float, float]:
    """(largest single process, largest sum over the process tree) peak RSS in MB, and wall seconds.

    The single-process peak is the kernel's (``ru_maxrss`` of the waited-for descendants, in a fresh
    helper process); the tree total is sampled every 10 ms from /proc (it can miss a shorter spike).
    """
    import json

    proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "_memory", *cmd], cwd=cwd,
                          capture_output=True, text=True)
    result = json.loads(proc.stdout)
    if result["code"] not in (0, 1):
        raise SystemExit(f"benchmark command failed ({result['code']}): {' '.join(cmd)}")
    return result["single_kb"] / 1024, result["tree_kb"] / 1024, result["seconds"]


@section("batch")
def batch(args: argparse.Namespace) -> None:
    """Issue 5: ffplan batch throughput (xmin, park), peak memory 1M vs 10k rows, --jobs 1 vs 2 identity."""
    import hashlib
    import random

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import reeds_shepp

    exe = ffplan_exe()
    rng = random.Random(20260501)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        vehicles = ["car", "truck", "robot", *_random_profiles(root / "profiles", 60, rng)]
        xmin = _write_jobs(root / "xmin_100k.csv", ["command", "vehicle", "curve", "offset"],
                           _xmin_rows(100_000, vehicles, rng))
        park_rows = {(f"{rng.uniform(4.5, 9.0):.6f}", f"{rng.uniform(1.5, 3.0):.6f}", f"{rng.uniform(0.0, 0.2):.6f}")
                     for _ in range(20_000)}
        while len(park_rows) < 20_000:
            park_rows.add((f"{rng.uniform(4.5, 9.0):.6f}", f"{rng.uniform(1.5, 3.0):.6f}", "0.05"))
        park = _write_jobs(root / "park_20k.csv", ["command", "vehicle", "gap", "offset", "clearance"],
                           (("park", "car", *r) for r in sorted(park_rows)))

        def batch_run(path: Path, jobs: int) -> list[str]:
            return [*exe, "batch", str(path), "--jobs", str(jobs), "-o", str(root / "out.csv")]

        commands = {
            "xmin 100k --jobs 1": batch_run(xmin, 1),
            "xmin 100k --jobs 2": batch_run(xmin, 2),
            "park 20k --jobs 1": batch_run(park, 1),
            "park 20k --jobs 2": batch_run(park, 2),
            "one process per case: ffplan xmin --curve quintic --json": [*exe, "xmin", "--curve", "quintic", "--json"],
        }
        medians = cold_start(commands, args.repeat)
        rows = {"xmin 100k --jobs 1": 100_000, "xmin 100k --jobs 2": 100_000, "park 20k --jobs 1": 20_000,
                "park 20k --jobs 2": 20_000}
        targets = {"xmin 100k --jobs 1": 50_000, "xmin 100k --jobs 2": 50_000, "park 20k --jobs 2": 5_000}
        per_process = 1.0 / medians["one process per case: ffplan xmin --curve quintic --json"]
        print("\n## Batch throughput (issue 5): wall time of the whole `ffplan batch FILE -o out.csv`, start-up included")
        print(f"{'run':<26} {'median s':>9} {'rows/s':>9} {'target':>9}  {'vs one process per case':>24}")
        for name, count in rows.items():
            speed = count / medians[name]
            target = targets.get(name)
            mark = "" if target is None else (" ok" if speed >= target else " MISSED")
            shown = f"≥ {target}" if target else ""
            print(f"{name:<26} {medians[name]:9.2f} {speed:9.0f} {shown:>9}{mark:<7} {speed / per_process:12.0f}x")
        print(f"baseline, one `ffplan xmin` process per case: {medians['one process per case: ffplan xmin --curve quintic --json']:.3f} s "
              f"= {per_process:.1f} rows/s")

        # a park row against one pure-Python Reeds–Shepp path, measured now on this machine
        worst = reeds_shepp.check()
        goals = [(rng.uniform(-8, 8), rng.uniform(-8, 8), rng.uniform(-3, 3)) for _ in range(2000)]
        runs = []
        for _ in range(args.repeat):
            begin = time.perf_counter()
            for goal in goals:
                reeds_shepp.shortest((0.0, 0.0, 0.0), goal, 2.86)
            runs.append((time.perf_counter() - begin) / len(goals))
        rs_us = statistics.median(runs) * 1e6
        park_us = medians["park 20k --jobs 2"] / 20_000 * 1e6
        park_cpu_us = medians["park 20k --jobs 1"] / 20_000 * 1e6
        print(f"\n## A park row against one Reeds–Shepp path (pure Python, length and word of the shortest of "
              f"the 5 families x symmetries; endpoint check {worst:.1e} m)")
        print(f"Reeds–Shepp path: {rs_us:.1f} µs; park row: {park_us:.0f} µs of wall time with --jobs 2 "
              f"({park_cpu_us:.0f} µs with --jobs 1): ratio {park_us / rs_us:.1f} (issue: ≤ 1, taking ~200 µs "
              f"for the Reeds–Shepp path)")

        # memory: 1M against 10k xmin rows, each in a fresh process tree
        small = _write_jobs(root / "xmin_10k.csv", ["command", "vehicle", "curve", "offset"],
                            _xmin_rows(10_000, vehicles, rng))
        large = _write_jobs(root / "xmin_1m.csv", ["command", "vehicle", "curve", "offset"],
                            _xmin_rows(1_000_000, vehicles, rng))
        print("\n## Peak memory (issue 5): 1,000,000 against 10,000 xmin rows (target ratio ≤ 1.2)")
        print(f"{'run':<16} {'10k MB':>8} {'1M MB':>8} {'ratio':>6}   (largest process / whole tree)   1M rows/s")
        for jobs in (1, 2):
            s_single, s_tree, _ = peak_memory([*exe, "batch", str(small), "--jobs", str(jobs), "-o", str(root / "m.csv")], tmp)
            l_single, l_tree, seconds = peak_memory([*exe, "batch", str(large), "--jobs", str(jobs), "-o", str(root / "m.csv")], tmp)
            for label, a, b in (("largest process", s_single, l_single), ("whole tree", s_tree, l_tree)):
                ratio = b / a
                print(f"--jobs {jobs} {label:<16} {a:8.1f} {b:8.1f} {ratio:6.2f} {'ok' if ratio <= 1.2 else 'MISSED'}"
                      + (f"   {1_000_000 / seconds:9.0f}" if label == "whole tree" else ""))

        # identity: a 10k-row mixed batch of every command, --jobs 1 against --jobs 2
        header = ["command", "vehicle", "curve", "gap", "offset", "clearance", "space_ahead", "kerb", "speed",
                  "obstacle_length", "from", "to"]
        mixed = []
        for i in range(10_000):
            pick = rng.random()
            row = dict.fromkeys(header, "")
            if pick < 0.55:
                row.update(command="xmin", vehicle=rng.choice(vehicles), curve=rng.choice(("quintic", "cubic", "cosine")))
            elif pick < 0.78:
                row.update(command="park", vehicle=rng.choice(("car", "robot", "truck")), gap=f"{rng.uniform(2.5, 15):.4f}",
                           clearance=f"{rng.uniform(0, 0.2):.3f}", kerb=rng.choice(("", f"{rng.uniform(0.1, 0.5):.3f}")))
            elif pick < 0.93:
                row.update(command="moveoff", vehicle="car", curve=rng.choice(("", "auto", "cubic")),
                           space_ahead=f"{rng.uniform(0.3, 3):.3f}")
            elif pick < 0.955:
                row.update(command="lanechange", vehicle=rng.choice(("car", "truck")), speed=f"{rng.uniform(3, 35):.2f}")
            elif pick < 0.97:
                row.update(command="shift", offset=f"{rng.uniform(-2, 2):.3f}", space_ahead=f"{rng.uniform(0, 6):.2f}")
            elif pick < 0.985:
                row.update(command="connect", **{"from": "0,0,0", "to": f"{rng.uniform(5, 15):.2f},{rng.uniform(-3, 3):.2f},"
                                                                      f"{rng.uniform(-40, 40):.1f}"})
            elif pick < 0.99:
                row.update(command="overtake", obstacle_length=f"{rng.uniform(3, 12):.2f}", speed=f"{rng.uniform(8, 30):.1f}")
            else:  # bad rows: error rows, answered as such
                row.update(command=rng.choice(("lanechange", "park", "xmin", "uturn")), vehicle="car", gap="x", offset="-1")
            mixed.append(tuple(row[k] for k in header))
        path = _write_jobs(root / "mixed_10k.csv", header, mixed)
        digests = {}
        for jobs in (1, 2):
            out = root / f"mixed_{jobs}.csv"
            subprocess.run([*exe, "batch", str(path), "--jobs", str(jobs), "-o", str(out)], cwd=tmp,
                           stderr=subprocess.DEVNULL, check=False)
            digests[jobs] = hashlib.sha256(out.read_bytes()).hexdigest()
        same = digests[1] == digests[2]
        print(f"\n## 10,000-row mixed batch of every command, --jobs 1 against --jobs 2: "
              f"{'identical' if same else 'DIFFERENT'} "
              f"(sha256 {digests[1][:16]}…{'' if same else ' vs ' + digests[2][:16] + '…'})")


# --------------------------------------------------------------------------- speed (issue 12)


def _median_call(func, number: int, repeat: int) -> float:
    """Median seconds per call of ``func`` over ``repeat`` timings of ``number`` calls."""
    import timeit

    func()
    return statistics.median(timeit.repeat(func, number=number, repeat=repeat)) / number


def _paired_call(func, number: int, baseline, baseline_number: int, repeat: int) -> tuple[float, float]:
    """Median seconds per call of ``func``, and the median of its ratio to ``baseline`` timed just before it.

    Each of the ``repeat`` rounds times the baseline, then ``func``: the machine's drift between figures
    (a 2x swing within a minute on a shared VM) reaches both sides of each ratio alike.
    """
    import timeit

    func()
    baseline()
    seconds, ratios = [], []
    for _ in range(repeat):
        base = timeit.timeit(baseline, number=baseline_number) / baseline_number
        own = timeit.timeit(func, number=number) / number
        seconds.append(own)
        ratios.append(own / base)
    return statistics.median(seconds), statistics.median(ratios)


def _rsplan_path():
    """One rsplan ``path()`` on the two poses a car's park joins (start in the lane, parked pose), or None."""
    try:
        import rsplan
    except ImportError:
        return None
    # the park of the car: X 5.82 m back and Y 2.4 m to the kerb side, heading 0 at both ends
    return lambda: rsplan.path((0.0, 0.0, 0.0), (-5.82, -2.4, 0.0), 2.86, 0.0, 0.05)


@section("speed")
def speed(args: argparse.Namespace) -> None:
    """Issue 12: one answer in-process, a park row, the quintic's X_min, batch streaming, against rsplan."""
    import csv
    import importlib
    import io
    import random

    import numpy as np

    import ffplan.manoeuvres.parking as parking
    from ffplan.profiles import resolve_vehicle
    from ffplan.steering import x_min_array

    rs = _rsplan_path()
    if rs is None:
        print("\n## Speed (issue 12): rsplan is not installed (pip install '.[bench]'); skipped")
        return
    car = resolve_vehicle("car")
    repeat = max(5, args.repeat)
    rs_s = _median_call(rs, 200, repeat)
    print("\n## Speed (issue 12): in-process, against one rsplan path() timed just before each round of each figure")
    print(f"rsplan.path() on the car's park poses (step 0.05 m): {rs_s * 1e3:.3f} ms (at the start; each ratio is "
          f"the median over {repeat} rounds of figure / the path() timed just before it)")
    print(f"{'figure':<58} {'median':>10} {'x rsplan':>9} {'target':>7}")

    def line(name: str, func, number: int, target: float | None, per: int = 1) -> None:
        """One figure: ``func`` timed in rounds, each right after rsplan's path(); ``per``: answers per call."""
        seconds, ratio = _paired_call(func, number, rs, 50, repeat)
        seconds, ratio = seconds / per, ratio / per
        mark = "" if target is None else (" ok" if ratio <= target else " MISSED")
        print(f"{name:<58} {seconds * 1e3:8.3f} ms {ratio:9.2f} {('<= %g' % target) if target else '':>7}{mark}")

    try:
        from ffplan.trajectory import plan_trajectory
    except ImportError:  # pragma: no cover
        plan_trajectory = None

    line("one park (car, gap 6.2, curve auto), no trajectory", lambda: parking.plan_park(car, 6.2), 10, 15)
    # the limits of a case do not depend on the gap and are kept between calls (parking/limits.py): a new gap
    # at every call, and a first call (nothing kept), show what the repeated call above does not
    kept = getattr(importlib.import_module("ffplan.manoeuvres.parking.limits"), "_CACHE", {})
    gaps_seen = iter(np.linspace(5.5, 9.0, 100_000))
    line("one park, a new gap at every call (limits kept)", lambda: parking.plan_park(car, float(next(gaps_seen))), 10, 15)

    def first_call():
        kept.clear()
        return parking.plan_park(car, 6.2)
    line("one park, first call (nothing kept)", first_call, 10, 15)
    if plan_trajectory is not None:
        def park_traj():
            plan = parking.plan_park(car, 6.2)
            return plan_trajectory(plan.route, car, speed=1.0, accel=0.5, steer_rate=np.radians(30.0))
        line("one park with its trajectory", park_traj, 5, 25)
    line("one moveoff (car, space ahead 1.8), no trajectory",
         lambda: parking.plan_moveoff(car, space_ahead=1.8, curve="auto"), 10, 15)

    def first_moveoff():
        kept.clear()
        return parking.plan_moveoff(car, space_ahead=1.8, curve="auto")
    line("one moveoff, first call (nothing kept)", first_moveoff, 10, 15)
    try:
        from ffplan.manoeuvres.lanechange import plan_lanechange
        line("one lane change (car, 25 m/s)", lambda: plan_lanechange(car, speed=25.0), 10, 15)
    except (ImportError, TypeError) as exc:  # the signature may differ
        print(f"lane change: not measured ({exc})")

    rng = np.random.default_rng(12)
    n = 2048
    gaps = rng.uniform(4.5, 9.0, n)
    offsets = rng.uniform(1.5, 3.0, n)

    def rows():
        return parking.park_rows(wheelbase=2.4, front_overhang=0.6, rear_overhang=0.8, width=1.6,
                                 max_steer=np.radians(40.0), parked_width=1.6, parked_length=3.8,
                                 offset=offsets, gap=gaps, clearance=0.05)
    line(f"a park row in a {n}-row chunk (park_rows, curve auto)", rows, 1, 0.25, per=n)
    Y = rng.uniform(0.5, 4.0, 100_000)
    L = rng.uniform(0.5, 7.0, 100_000)
    phi = np.radians(rng.uniform(20.0, 45.0, 100_000))
    per = _median_call(lambda: x_min_array("quintic", L, Y, phi), 1, repeat) / Y.size
    print(f"{'the quintic X_min per row (x_min_array, 100k rows)':<58} {per * 1e6:8.3f} us {'':>9} {'<= 1 us'}"
          f"{' ok' if per <= 1e-6 else ' MISSED'}")

    # batch streaming: ffplan batch of 100k distinct xmin rows against the csv module alone
    pyrng = random.Random(20261214)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        jobs = root / "xmin.csv"
        with jobs.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["command", "vehicle", "curve", "offset"])
            for _ in range(100_000):
                w.writerow(["xmin", pyrng.choice(("car", "truck", "robot")), pyrng.choice(("quintic", "cubic", "cosine")),
                            f"{pyrng.uniform(0.5, 4.0):.9f}"])
        out = root / "out.csv"
        exe = ffplan_exe()
        t_batch = statistics.median(wall([*exe, "batch", str(jobs), "--jobs", "1", "-o", str(out)], tmp)
                                    for _ in range(max(3, repeat // 2)))
        columns = len(next(csv.reader(out.open())))

        def bare(width: int):
            """Read, parse (the offset as a float) and write ``width`` columns per row with the csv module."""
            buf = io.StringIO()
            w = csv.writer(buf)
            with jobs.open(newline="") as f:
                r = csv.reader(f)
                next(r)
                for row in r:
                    value = float(row[3])
                    cells = [*row, *(repr(value) for _ in range(5))]
                    w.writerow(cells + [""] * (width - len(cells)))
        t_bare9 = statistics.median(timeit_once(lambda: bare(9)) for _ in range(3))
        t_bare = statistics.median(timeit_once(lambda: bare(columns)) for _ in range(3))
        print(f"\n## ffplan batch of 100,000 distinct xmin rows, --jobs 1 (wall, start-up included)")
        print(f"ffplan batch: {t_batch:.2f} s = {100_000 / t_batch:,.0f} rows/s (target >= 200,000)"
              f"{' ok' if 100_000 / t_batch >= 200_000 else ' MISSED'}")
        print(f"csv module alone, read + parse + write 9 columns: {t_bare9 * 10:.1f} us/row; "
              f"all {columns} output columns: {t_bare * 10:.1f} us/row")
        print(f"ratio ffplan batch / bare csv streaming of the same {columns} columns: {t_batch / t_bare:.2f} "
              f"(the whole run, start-up and X_min included)")
        # the batch's own share: the whole run less its start-up (a run of one row) and the X_min arithmetic
        one = root / "one.csv"
        one.write_text("command,vehicle,curve,offset\nxmin,car,quintic,2.4\n")
        t_start = statistics.median(wall([*exe, "batch", str(one), "--jobs", "1", "-o", str(root / "one-out.csv")], tmp)
                                    for _ in range(max(3, repeat // 2)))
        from ffplan.profiles import resolve_vehicle as _resolve
        cars = [_resolve(n) for n in ("car", "truck", "robot")]
        Lr = np.array([cars[i % 3].wheelbase for i in range(100_000)])
        Yr = rng.uniform(0.5, 4.0, 100_000)
        pr = np.array([cars[i % 3].max_steer for i in range(100_000)])
        t_math = sum(_median_call(lambda c=c: x_min_array(c, Lr[:33_334], Yr[:33_334], pr[:33_334]), 1, 3)
                     for c in ("quintic", "cubic", "cosine"))
        own = t_batch - t_start - t_math
        print(f"the batch's own reading, validating and writing: {own:.2f} s (run {t_batch:.2f} s - start-up "
              f"{t_start:.2f} s - X_min {t_math:.3f} s) = {own / t_bare:.2f} x bare csv streaming of the same "
              f"{columns} columns {'ok' if own / t_bare <= 2 else 'MISSED'} (<= 2)")

        # the floor under the rows/s target: the start-up, and the float repr of each column's distinct
        # results, which the frozen output format needs (the shortest repr of each float, as Python writes it)
        with out.open(newline="") as f:
            table = list(csv.reader(f))
        header, body = table[0], table[1:]
        first_result = header.index("status")
        from ffplan.batch.core import result_types

        distinct: list[float] = []
        types = result_types()
        for k in range(first_result, len(header)):
            if types.get(header[k]) == "float":  # the columns written as float repr
                distinct.extend(float(c) for c in {row[k] for row in body if row[k]})
        t_repr = statistics.median(timeit_once(lambda: list(map(float.__repr__, distinct))) for _ in range(5))
        floor = t_start + t_repr
        print(f"floor: start-up {t_start:.2f} s + repr of the {len(distinct):,} distinct result floats "
              f"{t_repr:.2f} s = {floor:.2f} s = {100_000 / floor:,.0f} rows/s at most, before reading, "
              f"X_min, validating and joining anything")

        # a park row in batch, per core: ffplan batch --jobs 1 of distinct one-move park rows (max_moves 1: the
        # vectorised row engine, as park_rows above; a multi-move row costs ~0.1 s), start-up subtracted
        park_jobs = root / "park.csv"
        with park_jobs.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["command", "vehicle", "gap", "offset", "clearance", "max_moves"])
            for _ in range(20_000):
                w.writerow(["park", "car", f"{pyrng.uniform(4.5, 9.0):.6f}", f"{pyrng.uniform(1.5, 3.0):.6f}",
                            f"{pyrng.uniform(0.0, 0.2):.6f}", "1"])
        t_park = statistics.median(wall([*exe, "batch", str(park_jobs), "--jobs", "1", "-o", str(out)], tmp)
                                   for _ in range(3))
        per_row = (t_park - t_start) / 20_000
        rs_then = _median_call(rs, 200, repeat)  # rsplan timed again, right after the batch runs
        ratio = per_row / rs_then
        print(f"{'a park row in `ffplan batch --jobs 1` (20,000 rows, start-up out)':<58} {per_row * 1e3:8.3f} ms "
              f"{ratio:9.2f} {'<= 0.25':>7}{' ok' if ratio <= 0.25 else ' MISSED'}  (rsplan {rs_then * 1e3:.3f} ms now)")

def timeit_once(func) -> float:
    start = time.perf_counter()
    func()
    return time.perf_counter() - start


@section("startup12")
def startup12(args: argparse.Namespace) -> None:
    """Issue 12: cold starts of park --json, xmin and --help against the import baseline."""
    exe = ffplan_exe()
    commands = {
        "baseline: python -c 'import numpy, typer, rich, yaml'": [sys.executable, "-c", "import numpy, typer, rich, yaml"],
        "ffplan park --gap 6.2 --json": [*exe, "park", "--gap", "6.2", "--json"],
        "ffplan xmin": [*exe, "xmin"],
        "ffplan --help": [*exe, "--help"],
    }
    medians = cold_start(commands, args.repeat)
    names = list(commands)
    report("Cold start (issue 12)", medians, names[0], {names[1]: 1.3, names[2]: 1.1, names[3]: 1.1})


@section("memory12")
def memory12(args: argparse.Namespace) -> None:
    """Issue 12: peak memory flat in rows: xmin 1,000,000 against 10,000 rows, park 200,000 against 10,000."""
    import random

    exe = ffplan_exe()
    rng = random.Random(20261215)

    def xmin_rows(count: int):
        for _ in range(count):
            yield ("xmin", rng.choice(("car", "truck", "robot")), rng.choice(("quintic", "cubic", "cosine")),
                   f"{rng.uniform(0.5, 4.0):.9f}")

    def park_rows(count: int):
        for _ in range(count):
            yield ("park", "car", f"{rng.uniform(4.5, 9.0):.6f}", f"{rng.uniform(1.5, 3.0):.6f}",
                   f"{rng.uniform(0.0, 0.2):.6f}", "1")

    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        cases = {
            "xmin": (["command", "vehicle", "curve", "offset"], xmin_rows, 10_000, 1_000_000),
            # one-move rows (max_moves 1): the vectorised row engine; a multi-move row costs ~0.1 s, and a
            # fifth of these gaps would need several moves under the default of 15
            "park": (["command", "vehicle", "gap", "offset", "clearance", "max_moves"], park_rows, 10_000, 200_000),
        }
        print("\n## Peak memory (issue 12): ffplan batch --jobs 1, large against small (target ratio <= 1.2)")
        print(f"{'command':<8} {'small':>9} {'large':>9} {'small MB':>9} {'large MB':>9} {'ratio':>6}  large rows/s")
        for name, (header, rows, small, large) in cases.items():
            sizes = {}
            for count in (small, large):
                path = _write_jobs(root / f"{name}_{count}.csv", header, rows(count))
                single, _, seconds = peak_memory([*exe, "batch", str(path), "--jobs", "1", "-o", str(root / "m.csv")], tmp)
                sizes[count] = (single, seconds)
            ratio = sizes[large][0] / sizes[small][0]
            print(f"{name:<8} {small:>9,} {large:>9,} {sizes[small][0]:9.1f} {sizes[large][0]:9.1f} {ratio:6.2f}"
                  f" {'ok' if ratio <= 1.2 else 'MISSED'}  {large / sizes[large][1]:9,.0f}")


def main() -> None:
    if sys.argv[1:2] == ["_memory"]:
        _measure_memory(sys.argv[2:])
        return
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

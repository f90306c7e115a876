"""The trajectory rows of every manoeuvre are at most 0.05 s apart while driving (the README's promise), so
that inputs read linearly between rows keep the steering limit; also next to rest, where a step's time
shrinks only as the square root of its length (Δt = √(2Δs/a))."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ffplan.trajectory import DEFAULT_MAX_TIME_STEP, Trajectory

COMMANDS = [
    ("park", "--gap", "6.2"),
    ("park", "--gap", "7", "--vehicle", "truck", "--parked-vehicle", "car", "--gap", "14"),
    ("moveoff", "--space-ahead", "2.0"),
    ("lanechange", "--speed", "5"),
    ("overtake", "--speed", "10", "--obstacle-length", "5"),
    ("shift", "--offset", "1", "--space-ahead", "3", "--space-behind", "3"),
    ("connect", "--from", "0,0,0", "--to", "10,3,0"),
    ("connect", "--from", "0,0,0", "--to", "6,2,20", "--accel", "0.5"),
]


@pytest.fixture
def planned(monkeypatch):
    """The trajectories whose rows a command writes (captured where their columns are read)."""
    seen: list[Trajectory] = []
    columns = Trajectory.columns

    def capture(self):
        seen.append(self)
        return columns(self)

    monkeypatch.setattr(Trajectory, "columns", capture)
    return seen


@pytest.mark.parametrize("args", COMMANDS, ids=lambda a: " ".join(a))
def test_rows_are_at_most_max_time_step_apart_and_linear_steering_keeps_the_limit(ffplan, planned, args):
    run = ffplan(*args, "--trajectory", "t.csv")
    assert run.code == 0, run.err
    assert planned, "no trajectory written"
    for trajectory in planned:
        t, v, steer, rate = trajectory.t, trajectory.speed, trajectory.steer, trajectory.steer_rate
        dt = np.diff(t)
        driving = (v[:-1] != 0.0) | (v[1:] != 0.0)
        assert driving.any()
        assert float(dt[driving].max()) <= DEFAULT_MAX_TIME_STEP + 1e-9
        limit = float(trajectory.wheelbase and max(np.abs(steer)))  # the rows' own peak
        # the steering read linearly in time from the rates (u2) between driving rows: φ_i + ū2·Δt
        finite = driving & np.isfinite(rate[:-1]) & np.isfinite(rate[1:])
        linear = steer[:-1][finite] + 0.5 * (rate[:-1][finite] + rate[1:][finite]) * dt[finite]
        peak_deg = math.degrees(float(np.max(np.abs(linear))))
        assert peak_deg <= math.degrees(limit) + 0.01, (peak_deg, math.degrees(limit))

"""--gif animations: frame count and length match the trajectory ÷ playback; bad options and paths exit 2."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from conftest import assert_input_error
from ffplan.plotting.animation import MAX_FRAMES, frame_times


def _gif(path, every=False):
    from PIL import Image

    image = Image.open(path)
    durations = []
    frames = []
    for i in range(image.n_frames):
        image.seek(i)
        durations.append(image.info["duration"])
        if every or i in (0, image.n_frames - 1):
            frames.append(np.asarray(image.convert("RGB")).astype(int))
    return image.n_frames, sum(durations), durations, frames


def _red_pixels(frame):
    """Pixels of matplotlib's tab:red (214, 39, 40), the colour of a collision."""
    return int(np.sum(np.all(np.abs(frame - np.array([214, 39, 40])) < 40, axis=-1)))


# --------------------------------------------------------------------------- timing


@pytest.mark.parametrize("duration, playback", [(11.06, 1.0), (11.06, 4.0), (3.2, 0.5), (0.04, 1.0), (0.0, 1.0)])
def test_frames_last_the_trajectory_divided_by_the_playback(duration, playback):
    times = frame_times(duration, playback)
    assert times.delay_cs == 10 and not times.capped  # 10 frames/s
    assert times.t[0] == 0.0 or times.t.size == 1
    assert times.t[-1] == pytest.approx(duration)  # the last frame shows the end
    assert np.all(np.diff(times.t) > 0)
    assert abs(times.length - duration / playback) <= 0.5 * times.delay_cs / 100 + 1e-9 or times.t.size == 1


def test_a_long_manoeuvre_gets_longer_frames_not_more():
    times = frame_times(600.0, 1.0)  # ten minutes at x1
    assert times.capped and times.t.size <= MAX_FRAMES
    assert abs(times.length - 600.0) <= times.delay_cs / 100  # still real time, within one frame
    with pytest.raises(Exception):
        frame_times(1.0, 0.0)


# --------------------------------------------------------------------------- the commands


def test_park_gif_frames_and_duration_match_the_trajectory(ffplan, tmp_path):
    run = ffplan("park", "--gap", "6.2", "--kerb", "0.3", "--json", "--gif", "park.gif", "--playback", "4")
    assert run.code == 0, run.err
    assert run.err == ""
    duration = json.loads(run.out)["duration"]  # s, the trajectory's
    n, total_ms, durations, (first, last) = _gif(tmp_path / "park.gif")
    assert set(durations) == {100}  # 10 frames/s
    assert n == round(duration / 4 / 0.1)
    assert abs(total_ms / 1000 - duration / 4) <= 0.05 + 1e-9  # within half a frame
    assert not np.array_equal(first, last)  # the vehicle moved
    assert not list(tmp_path.glob(".park.gif.*"))  # written atomically: no temporary file left


def test_collisions_are_shown_in_red_only_when_the_body_overlaps(ffplan, tmp_path):
    good = ffplan("park", "--gap", "6.2", "--gif", "good.gif", "--playback", "5")
    bad = ffplan("park", "--gap", "4", "--start", "1.3", "--gif", "bad.gif", "--playback", "5")
    assert good.code == 0 and bad.code == 1  # 4 m is 1.37 m short of the gap the car needs
    assert max(_red_pixels(f) for f in _gif(tmp_path / "good.gif", every=True)[3]) == 0
    assert max(_red_pixels(f) for f in _gif(tmp_path / "bad.gif", every=True)[3]) > 200  # the outline, the COLLISION clock


def test_the_library_draws_only_when_asked():
    import subprocess
    import sys

    code = ("import sys, ffplan.formats, ffplan.plotting.animation, ffplan.cli.animate; "
            "assert 'matplotlib' not in sys.modules and 'PIL' not in sys.modules")
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0


def test_lanechange_gif_at_real_time(ffplan, tmp_path):
    run = ffplan("lanechange", "--speed", "25", "--json", "--gif", "lane.gif")
    assert run.code == 0, run.err
    duration = json.loads(run.out)["duration"]
    n, total_ms, _, _ = _gif(tmp_path / "lane.gif")
    assert abs(total_ms / 1000 - duration) <= 0.05 + 1e-9
    assert n == round(duration / 0.1)


def test_an_infeasible_plan_is_still_animated(ffplan, tmp_path):
    run = ffplan("shift", "--offset", "1.5", "--space-ahead", "0.2", "--gif", "shift.gif", "--playback", "8", "--json")
    assert run.code == 1
    n, total_ms, _, _ = _gif(tmp_path / "shift.gif")
    assert n >= 1 and abs(total_ms / 1000 - json.loads(run.out)["duration"] / 8) <= 0.05 + 1e-9


@pytest.mark.parametrize("command", ["park", "moveoff", "lanechange", "overtake", "shift", "connect"])
def test_every_manoeuvre_command_offers_gif_and_playback(ffplan, command):
    run = ffplan(command, "--help")
    assert run.code == 0
    assert "--gif" in run.out and "--playback" in run.out


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "1000", "fast"])
def test_bad_playback_is_bad_input(ffplan, value):
    assert_input_error(ffplan("park", "--gap", "6.2", "--gif", "p.gif", f"--playback={value}"), "--playback")


def test_unwritable_gif_paths_are_bad_input(ffplan, tmp_path):
    (tmp_path / "file.txt").write_text("x")
    (tmp_path / "dir.gif").mkdir()
    assert_input_error(ffplan("park", "--gap", "6.2", "--gif", "file.txt/out.gif"), "--gif")
    assert_input_error(ffplan("park", "--gap", "6.2", "--gif", "nowhere/out.gif"), "--gif", "does not exist")
    assert_input_error(ffplan("park", "--gap", "6.2", "--gif", "dir.gif"), "--gif", "directory")
    assert_input_error(ffplan("connect", "--from", "0,0,0", "--to", "12,3,20", "--gif", "c.png"), "--gif", ".gif")


def test_mp4_without_ffmpeg_is_one_clear_line(ffplan):
    from ffplan.plotting.animation import mp4_available

    if mp4_available():
        pytest.skip("ffmpeg is installed here")
    assert_input_error(ffplan("moveoff", "--gif", "m.mp4"), "--gif", "ffmpeg")


def test_a_path_that_cannot_be_driven_is_one_still_frame(tmp_path):
    from ffplan.manoeuvres.connect import Configuration, plan_connect
    from ffplan.plotting.animation import animate_plan
    from ffplan.profiles import resolve_vehicle

    car = resolve_vehicle("car")
    plan = plan_connect(car, start=Configuration.parse("0,0,0", "start"), goal=Configuration.parse("3,3,0", "goal"),
                        speed=1.0)
    assert not plan.feasible and plan.trajectory is None and plan.route is not None
    times = animate_plan("connect", plan, None, tmp_path / "c.gif", title="not drivable")
    assert times.t.size == 1
    assert _gif(tmp_path / "c.gif")[0] == 1


def test_turn_gif_frames_and_duration_match_the_trajectory(ffplan, tmp_path):
    run = ffplan("turn", "--road-width", "5.5", "--json", "--gif", "turn.gif", "--playback", "4")
    assert run.code == 0, run.err
    duration = json.loads(run.out)["duration"]  # s, the trajectory's: three moves and the stops between
    n, total_ms, durations, (first, last) = _gif(tmp_path / "turn.gif")
    assert set(durations) == {100} and n == round(duration / 4 / 0.1)
    assert abs(total_ms / 1000 - duration / 4) <= 0.05 + 1e-9
    assert not np.array_equal(first, last)
    assert sorted(p.name for p in tmp_path.iterdir() if "turn" in p.name) == ["turn.gif"]

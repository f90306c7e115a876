"""An infeasible ``turn`` is an answer that shows why: its --csv, --png, --gif and --trajectory are written, of the
moves tried before the planner stopped (or of the vehicle standing at its start where no move fits), as an
infeasible park's and shift's are.
"""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

import ffplan
from ffplan.footprint import body_points, place
from ffplan.output import ROUTE_COLUMNS

CAR = ffplan.vehicle("car")


def _rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def _body_y(pose: dict) -> tuple[float, float]:
    """The lowest and highest y of the body outline at a pose of ``--json``."""
    corners = place(body_points(CAR), np.array([pose["x"]]), np.array([pose["y"]]),
                    np.array([math.radians(pose["heading_deg"])]))[0]
    return float(corners[:, 1].min()), float(corners[:, 1].max())


@pytest.mark.parametrize("road", [4.0, 1.62, 1.5])
def test_an_infeasible_turn_writes_every_output(ffplan, tmp_path, road):
    files = {name: tmp_path / name for name in ("t.csv", "t.png", "t.gif", "traj.csv")}
    run = ffplan("turn", "--road-width", str(road), "--csv", str(files["t.csv"]), "--png", str(files["t.png"]),
                 "--gif", str(files["t.gif"]), "--trajectory", str(files["traj.csv"]), "--playback", "50")
    assert run.code == 1, run.err
    assert run.err.startswith("ffplan: infeasible: ") and len(run.err.splitlines()) == 1
    assert files["t.png"].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert files["t.gif"].read_bytes()[:6] == b"GIF89a"
    samples = _rows(files["t.csv"])
    assert list(samples[0]) == list(ROUTE_COLUMNS) and len(samples) >= 2
    trajectory = _rows(files["traj.csv"])
    assert trajectory and {"t", "x", "y", "speed"} <= set(trajectory[0])


def test_the_moves_tried_are_the_json_legs_and_the_first_stops_at_the_far_kerb(ffplan, tmp_path):
    """In a 4 m road the car drives one forward move at full lock until its body reaches the far kerb."""
    road = 4.0
    run = ffplan("turn", "--road-width", str(road), "--json", "--csv", str(tmp_path / "t.csv"))
    assert run.code == 1
    answer = json.loads(run.out)
    assert answer["feasible"] is False and answer["moves"] is None  # the contract: no turn, so no move count
    legs = answer["legs"]
    assert [leg["move"] for leg in legs] == [1] and legs[0]["gear"] == "forward"
    assert legs[0]["start"]["steer_deg"] == pytest.approx(CAR.max_steer_deg, rel=1e-9)
    low, high = _body_y(legs[0]["end"])
    assert high == pytest.approx(road, abs=1e-6)  # the contact that ended the move
    assert low >= -1e-9  # clear of the near kerb
    samples = _rows(tmp_path / "t.csv")
    first, last = samples[0], samples[-1]
    for row, pose in ((first, legs[0]["start"]), (last, legs[0]["end"])):
        assert float(row["x"]) == pytest.approx(pose["x"], abs=1e-6)
        assert float(row["y"]) == pytest.approx(pose["y"], abs=1e-6)
    assert answer["driven_distance"] == pytest.approx(legs[0]["length"], rel=1e-6)  # the trajectory's keys


def test_where_no_move_fits_the_vehicle_stands_at_its_start_against_the_kerbs(ffplan, tmp_path):
    road = 1.5  # narrower than the car (1.6 m)
    run = ffplan("turn", "--road-width", str(road), "--json", "--csv", str(tmp_path / "t.csv"),
                 "--trajectory", str(tmp_path / "traj.csv"))
    assert run.code == 1
    answer = json.loads(run.out)
    assert answer["legs"] == [] and answer["driven_distance"] == 0.0 and answer["duration"] == 0.0
    samples = _rows(tmp_path / "t.csv")
    assert {(r["x"], r["y"], r["heading_deg"]) for r in samples} == {(samples[0]["x"], samples[0]["y"], "0.000000")}
    ys = [float(samples[0][f"{p}_y"]) for p in ("front_left", "front_right", "rear_left", "rear_right")]
    assert max(ys) - min(ys) == pytest.approx(CAR.width, abs=1e-6)
    assert max(ys) > road  # the picture shows why: the body does not fit between the kerbs
    assert float(_rows(tmp_path / "traj.csv")[-1]["t"]) == 0.0


def test_the_library_plan_of_an_infeasible_turn_has_its_route_trajectory_and_picture():
    import matplotlib

    matplotlib.use("Agg")
    for road in (4.0, 1.5):
        plan = ffplan.turn(CAR, road_width=road)
        assert not plan.feasible
        assert plan.route is not None and plan.trajectory is not None
        assert plan.as_dict()["moves"] is None
        figure = plan.plot()
        assert figure.axes
        matplotlib.pyplot.close(figure)


def test_a_feasible_turn_is_unchanged_by_it(ffplan, tmp_path):
    run = ffplan("turn", "--road-width", "6", "--json")
    assert run.code == 0
    answer = json.loads(run.out)
    assert answer["moves"] == 3 and answer["final_heading_error_deg"] == pytest.approx(0.0, abs=1e-6)

"""Scenes: the model, its validation and its readers (YAML, JSON, the benchmark vector format), street scenes."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import ffplan
from ffplan.errors import FieldError
from ffplan.route import Pose
from ffplan.scenes import Scene, SceneError, read_scene, street_scene, write_scene
from ffplan.scenes.model import MAX_SCENE_BYTES, scene_from_numbers

SQUARE = [[4.0, -1.0], [6.0, -1.0], [6.0, 1.0], [4.0, 1.0]]


def numbers(start, goal, polygons) -> list[float]:
    out = list(start) + list(goal) + [len(polygons)] + [len(p) for p in polygons]
    for p in polygons:
        for x, y in p:
            out += [x, y]
    return out


def write(path, values, layout="row") -> None:
    text = ",".join(repr(float(v)) for v in values) if layout == "row" else "\n".join(repr(float(v)) for v in values)
    path.write_text(text + "\n")


# --------------------------------------------------------------------------- the vector format


@pytest.mark.parametrize("layout", ["row", "column"])
def test_csv_row_and_column_read_the_same(tmp_path, layout):
    values = numbers((1.0, 2.0, 0.5), (10.0, -3.0, -4.1), [SQUARE, [[0, 5], [2, 5], [1, 7]]])
    path = tmp_path / f"case_{layout}.csv"
    write(path, values, layout)
    scene = read_scene(path)
    assert scene.start == Pose(1.0, 2.0, 0.5)
    assert scene.goal == Pose(10.0, -3.0, -4.1)  # not normalised in the scene
    assert [o.vertices for o in scene.obstacles] == [tuple(map(tuple, SQUARE)), ((0, 5), (2, 5), (1, 7))]
    assert scene.vehicle.name == "benchmark-car"
    # the planner's local goal: relative to the start, heading wrapped into (−π, π]
    assert scene.local_goal.x == 9.0 and scene.local_goal.y == -5.0
    assert scene.local_goal.heading == pytest.approx(-4.1 + 2 * math.pi, abs=1e-15)
    # the default boundary: the two positions' bounding box grown by 8 m
    assert scene.area.bounds == pytest.approx((-8.0, -13.0, 17.0, 8.0))


def test_csv_counts_that_do_not_match(tmp_path):
    good = numbers((0, 0, 0), (5, 0, 0), [SQUARE])
    path = tmp_path / "bad.csv"
    write(path, good + [1.0])
    with pytest.raises(SceneError, match=r"bad.csv: values: the counts .* call for 7 \+ m \+ 2·Σn = 16 numbers; the file has 17"):
        read_scene(path)
    write(path, good[:-1])
    with pytest.raises(SceneError, match=r"the file has 15"):
        read_scene(path)
    write(path, [0, 0, 0, 5, 0, 0, 3, 4])  # m = 3 but only one count follows
    with pytest.raises(SceneError, match=r"m: says 3 obstacles, but only 1 numbers follow"):
        read_scene(path)
    write(path, [0, 0, 0, 5, 0, 0, 1.5, 4])
    with pytest.raises(SceneError, match=r"m: the number of obstacles must be a whole number"):
        read_scene(path)
    write(path, [0, 0, 0, 5])
    with pytest.raises(SceneError, match=r"needs at least 7 numbers, got 4"):
        read_scene(path)


def test_csv_fewer_than_three_vertices(tmp_path):
    path = tmp_path / "two.csv"
    write(path, numbers((0, 0, 0), (5, 0, 0), [SQUARE, [[0, 5], [2, 5]]]))
    with pytest.raises(SceneError, match=r"obstacles\[1\]: has 2 vertices \(n2\); a polygon needs at least 3"):
        read_scene(path)


@pytest.mark.parametrize("bad, where", [(math.nan, "x0"), (math.inf, "thetaf"), (-math.inf, r"obstacles\[0\]\[2\]\[1\]")])
def test_csv_not_finite(tmp_path, bad, where):
    values = numbers((0, 0, 0), (5, 0, 0), [SQUARE])
    index = {"x0": 0, "thetaf": 5}.get(where, 7 + 1 + 2 * 2 + 1)
    values[index] = bad
    path = tmp_path / "nan.csv"
    write(path, values)
    with pytest.raises(SceneError, match=rf"nan.csv: {where}: must be a finite number"):
        read_scene(path)


def test_csv_not_a_number_and_layout(tmp_path):
    path = tmp_path / "text.csv"
    path.write_text("0,0,0,5,0,0,1,3,0,4,x,4,1,5\n")
    with pytest.raises(SceneError, match=r"value 11: \(line 1, field 11\) must be a number, got 'x'"):
        read_scene(path)
    path.write_text("0,0\n0,5\n")
    with pytest.raises(SceneError, match=r"line 1: has 2 fields; the file must be one row or one column"):
        read_scene(path)
    path.write_text("\n\n")
    with pytest.raises(SceneError, match=r"the file is empty"):
        read_scene(path)


def test_self_intersecting_and_degenerate_polygons(tmp_path):
    bowtie = [[0, 0], [2, 2], [2, 0], [0, 2]]
    path = tmp_path / "bowtie.csv"
    write(path, numbers((10, 10, 0), (15, 10, 0), [SQUARE, bowtie]))
    with pytest.raises(SceneError, match=r"obstacles\[1\]: is not a simple polygon \(self-intersection at \(1, 1\)\)"):
        read_scene(path)
    line = [[0, 0], [1, 1], [2, 2]]
    write(path, numbers((10, 10, 0), (15, 10, 0), [line]))
    with pytest.raises(SceneError, match=r"obstacles\[0\]: is degenerate"):
        read_scene(path)
    repeated = [[0, 0], [0, 0], [1, 0], [0, 0]]
    write(path, numbers((10, 10, 0), (15, 10, 0), [repeated]))
    with pytest.raises(SceneError, match=r"obstacles\[0\]: has 2 distinct vertices"):
        read_scene(path)


def test_file_over_64_mib_is_refused_before_reading(tmp_path):
    path = tmp_path / "huge.csv"
    with open(path, "wb") as handle:
        handle.truncate(MAX_SCENE_BYTES + 1)  # a sparse file: nothing is written, nothing need be read
    with pytest.raises(SceneError, match=rf"huge.csv: file: is {MAX_SCENE_BYTES + 1} bytes; a scene file may be at most"):
        read_scene(path)


def test_far_coordinates_are_planned_relative_to_the_start(tmp_path):
    x0 = 4.5e9
    values = numbers((x0 + 10.0, 1234.5, 0.0), (x0 + 2.25, 1236.0, 0.0),
                     [[[x0 + v[0], 1234.5 + v[1]] for v in SQUARE]])
    path = tmp_path / "far.csv"
    write(path, values)
    scene = read_scene(path)
    assert scene.origin == (x0 + 10.0, 1234.5)
    assert scene.local_goal.x == -7.75 and scene.local_goal.y == 1.5  # exact: the subtraction is exact here
    np.testing.assert_array_equal(scene.local_obstacles[0], np.array(SQUARE) - [10.0, 0.0])


# --------------------------------------------------------------------------- YAML and JSON


def test_yaml_scene_with_names_vehicle_and_boundary(tmp_path):
    path = tmp_path / "lot.yaml"
    path.write_text(
        "vehicle: car\nclearance: 0.1\nstart: {x: 0, y: 0, heading_deg: 90}\ngoal: {x: 12, y: -3.5, heading_deg: -180}\n"
        "obstacles:\n  - [[4, -9], [6, -9], [6, -5], [4, -5]]\n  - {name: pillar, vertices: [[9, 2], [10, 2], [10, 3]]}\n"
        "boundary: [[-10, -15], [25, -15], [25, 10], [-10, 10]]\n")
    scene = read_scene(path)
    assert scene.vehicle.name == "car" and scene.clearance == 0.1
    assert scene.start.heading == pytest.approx(math.pi / 2) and scene.goal.heading == pytest.approx(-math.pi)
    assert [o.name for o in scene.obstacles] == ["", "pillar"]
    assert scene.obstacles[1].label == "obstacles[1] (pillar)"
    assert scene.area.bounds == (-10.0, -15.0, 25.0, 10.0)


@pytest.mark.parametrize("text, words", [
    ("start: {x: 0, y: 0, heading_deg: 0}\n", r"goal: missing"),
    ("start: {x: 0, y: 0}\ngoal: {x: 1, y: 0, heading_deg: 0}\n", r"start.heading_deg: missing"),
    ("start: {x: 0, y: 0, heading_deg: 0, z: 1}\ngoal: {x: 1, y: 0, heading_deg: 0}\n", r"start.z: unknown field"),
    ("start: {x: .nan, y: 0, heading_deg: 0}\ngoal: {x: 1, y: 0, heading_deg: 0}\n", r"start.x: must be a finite number"),
    ("start: {x: a, y: 0, heading_deg: 0}\ngoal: {x: 1, y: 0, heading_deg: 0}\n", r"start.x: must be a number of metres, got 'a'"),
    ("start: {x: 0, y: 0, heading_deg: 0}\ngoal: {x: 1, y: 0, heading_deg: 0}\nobstacle: []\n", r"obstacle: unknown field; did you mean 'obstacles'\?"),
    ("start: {x: 0, y: 0, heading_deg: 0}\ngoal: {x: 1, y: 0, heading_deg: 0}\nobstacles: [[[0, 5], [1, 5]]]\n", r"obstacles\[0\]: has 2 distinct vertices"),
    ("start: {x: 0, y: 0, heading_deg: 0}\ngoal: {x: 1, y: 0, heading_deg: 0}\nobstacles: [[[0, 5], [1]]]\n", r"obstacles\[0\]\[1\]: must be a vertex \[x, y\]"),
    ("start: {x: 0, y: 0, heading_deg: 0}\ngoal: {x: 1, y: 0, heading_deg: 0}\nclearance: -1\n", r"clearance: must be between 0 and 10 m"),
    ("start: {x: 0, y: 0, heading_deg: 0}\ngoal: {x: 1, y: 0, heading_deg: 0}\nvehicle: bus\n", r"vehicle: no vehicle 'bus'"),
    ("start: {x: 0, y: 0, heading_deg: 0}\ngoal: {x: 1, y: 0, heading_deg: 0}\nboundary: [[0, 0], [1, 1], [1, 0], [0, 1]]\n", r"boundary: is not a simple polygon"),
    ("[1, 2]\n", r"scene: must be a mapping"),
    ("a: *b\n", r"malformed YAML"),
    ("start: {x: 0, x: 1}\n", r"malformed YAML .*duplicate key"),
])
def test_bad_yaml_scenes_name_the_field(tmp_path, text, words):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(SceneError, match=words) as info:
        read_scene(path)
    message = str(info.value)
    assert message.startswith(str(path)) and "\n" not in message
    assert isinstance(info.value, FieldError)


def test_json_reads_like_yaml_and_refuses_nan(tmp_path):
    data = {"start": {"x": 0, "y": 0, "heading_deg": 0}, "goal": {"x": 9, "y": 1, "heading_deg": 10},
            "obstacles": [SQUARE], "vehicle": "robot"}
    (tmp_path / "a.json").write_text(json.dumps(data))
    (tmp_path / "a.yaml").write_text(json.dumps(data))  # JSON is YAML
    assert read_scene(tmp_path / "a.json") == read_scene(tmp_path / "a.yaml") == read_scene(data)
    (tmp_path / "b.json").write_text('{"start": {"x": NaN, "y": 0, "heading_deg": 0}}')
    with pytest.raises(SceneError, match=r"b.json: file: malformed JSON: NaN is not a number JSON allows"):
        read_scene(tmp_path / "b.json")


def test_unknown_suffix_and_missing_file(tmp_path):
    with pytest.raises(SceneError, match=r"unknown scene format '.txt'"):
        read_scene(tmp_path / "scene.txt")
    with pytest.raises(SceneError, match=r"nowhere.yaml: file: no such file"):
        read_scene(tmp_path / "nowhere.yaml")
    with pytest.raises(FieldError, match=r"field 'source'"):
        read_scene(42)


def test_written_scene_reads_back_equal(tmp_path):
    scene = Scene(Pose(1.0, 2.0, 0.3), Pose(-4.0, 7.5, -2.0), [SQUARE, {"name": "wall", "vertices": [[0, 9], [9, 9], [9, 10]]}],
                  [[-20, -20], [20, -20], [20, 20], [-20, 20]], ffplan.vehicle("truck"), 0.2)
    for name in ("s.yaml", "s.json"):
        write_scene(scene, tmp_path / name)
        again = read_scene(tmp_path / name)
        assert again.obstacles == scene.obstacles and again.boundary == scene.boundary
        assert again.vehicle == scene.vehicle and again.clearance == scene.clearance
        for a, b in ((again.start, scene.start), (again.goal, scene.goal)):
            assert (a.x, a.y) == (b.x, b.y) and a.heading == pytest.approx(b.heading, rel=1e-15)


def test_scene_made_in_code_is_validated():
    with pytest.raises(SceneError, match=r"obstacles\[0\]\[0\]\[0\]: must be a number of metres, got True"):
        Scene((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), [[[True, 1], [2, 1], [2, 2]]])
    with pytest.raises(SceneError, match=r"goal: must be a pose"):
        Scene((0.0, 0.0, 0.0), "here")
    with pytest.raises(SceneError, match=r"goal: is .* m from the start; a scene may span at most"):
        Scene((0.0, 0.0, 0.0), (5e6, 0.0, 0.0))
    with pytest.raises(SceneError, match=r"start\[2\]: must be at most"):
        Scene((0.0, 0.0, 1e7), (1.0, 0.0, 0.0))


# --------------------------------------------------------------------------- the street as a scene


def test_street_scene_of_a_park_holds_the_park_geometry():
    park = ffplan.park("car", gap=4.6, kerb=0.3)
    scene = street_scene(park)
    assert [o.name for o in scene.obstacles] == ["car1", "car2", "kerb"]
    assert scene.vehicle == park.vehicle and scene.clearance == park.clearance
    start, goal = park.route.start_pose, park.route.end_pose
    assert (scene.start.x, scene.start.y) == (start.x, start.y) and (scene.goal.x, scene.goal.y) == (goal.x, goal.y)
    car1 = np.array(scene.obstacles[0].vertices)
    rect = park.obstacles[0]
    assert car1.min(axis=0).tolist() == [rect.x_min, rect.y_min] and car1.max(axis=0).tolist() == [rect.x_max, rect.y_max]
    # the kerb runs across the whole road, which ends at the kerb's far side
    kerb = np.array(scene.obstacles[2].vertices)
    x0, y0, x1, y1 = scene.area.bounds
    assert kerb[:, 0].min() == x0 - scene.origin[0] + scene.origin[0] and kerb[:, 1].max() == pytest.approx(y1 + scene.origin[1])


def test_street_scene_of_an_infeasible_plan_is_refused():
    plan = ffplan.park("car", gap=3.0, max_moves=1)
    with pytest.raises(FieldError, match=r"field 'plan': has no route .*: it is infeasible \(gap 3.00 m"):
        street_scene(plan)


def test_scene_from_numbers_directly():
    scene = scene_from_numbers(numbers((0, 0, 0), (3, 0, 0), [SQUARE]), vehicle=None)
    assert scene.vehicle is None and len(scene.obstacles) == 1


def test_street_scenes_of_a_moveoff_and_a_turn():
    moveoff = ffplan.moveoff("car", space_ahead=0.6, space_behind=0.5)
    scene = street_scene(moveoff)
    assert [o.name for o in scene.obstacles] == ["car_ahead", "car_behind"]
    assert scene.local_start.x == 0.0 and scene.clearance == moveoff.clearance
    turn = ffplan.turn("car", road_width=9.0)
    scene = street_scene(turn)
    names = [o.name for o in scene.obstacles]
    assert names == ["near_kerb", "far_kerb"]
    # the road is closed at the kerbs' outer edges, and both kerbs run across it
    x0, y0, x1, y1 = scene.area.bounds
    oy = scene.origin[1]
    assert y0 + oy == pytest.approx(-0.3) and y1 + oy == pytest.approx(9.3)
    for o in scene.obstacles:
        xs = [v[0] for v in o.vertices]
        assert min(xs) == pytest.approx(x0 + scene.origin[0]) and max(xs) == pytest.approx(x1 + scene.origin[0])

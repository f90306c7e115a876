"""A parking scene: obstacles as polygons, the drivable area, and the start and goal of the vehicle.

The poses are of the rear-axle midpoint (the project's frame, paper §2, Fig. 1)
with the heading of the front. Obstacles are simple polygons of three or more
vertices, convex or not, in either orientation; the *boundary* is the outer
polygon of the drivable area (by default the bounding box of the two poses'
positions grown by :data:`DEFAULT_MARGIN`, as the benchmark format's own viewer
frames it). A scene may carry its vehicle and the clearance to keep.

Coordinates may lie far from the origin (a benchmark case lives near
x = 4.5·10⁹ m, where a float64 resolves about 1 µm), so everything the planner
uses is relative to the start position, :attr:`Scene.origin`: the *local*
geometry (:attr:`Scene.polygons`, :attr:`Scene.area`, :attr:`Scene.local_start`,
:attr:`Scene.local_goal`). The subtraction is exact wherever the two values
are within a factor of two of each other (Sterbenz), which is the case for any
scene a few kilometres across however far it lies.

Three readers make a scene (:func:`read_scene`):

* a YAML or JSON file (or a mapping) of the schema in ``docs/scenes.md``::

      vehicle: benchmark-car           # optional: a profile name, a profile file, or a profile mapping
      clearance: 0.0                   # optional, m
      start: {x: 0.0, y: 0.0, heading_deg: 0.0}
      goal: {x: 12.0, y: -3.5, heading_deg: 90.0}
      obstacles:                       # each a list of [x, y] vertices, or {name, vertices}
        - [[4, -9], [6, -9], [6, -5], [4, -5]]
        - {name: pillar, vertices: [[9, 2], [10, 2], [10, 3]]}
      boundary: [[-10, -15], [25, -15], [25, 10], [-10, 10]]   # optional

* the parking-benchmark vector format (``.csv``): one row, or one column, of
  numbers ``x0, y0, θ0, xf, yf, θf, m, n1 … nm`` and then the ``n1 + … + nm``
  vertices of the m obstacles as ``x, y`` pairs; angles in radians, not
  normalised; the vehicle defaults to the built-in ``benchmark-car``;
* :func:`street_scene`, the scene of one of ffplan's own street plans (park,
  move off, turn): the parked cars and kerbs as polygons, the road as the
  boundary, the plan's first and last poses.

Every field is validated; a bad one raises :class:`SceneError` (an
:class:`~ffplan.errors.FieldError`) of one line naming the file, the field
(``obstacles[2]``, ``start.heading_deg``, ...) and what would be valid.
Whether the start or goal collides is not a property of the scene but of
the vehicle in it: the planner answers that (infeasible, with the reason).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ffplan.errors import FieldError, InputError
from ffplan.route import Pose, wrap_angle
from ffplan.validation import escape, quote, show_path
from ffplan.vehicle import Vehicle

__all__ = [
    "DEFAULT_MARGIN",
    "MAX_SCENE_BYTES",
    "MAX_COORDINATE",
    "MAX_EXTENT",
    "Obstacle",
    "Scene",
    "SceneError",
    "read_scene",
    "scene_from_mapping",
    "scene_from_numbers",
    "street_scene",
    "write_scene",
]

#: The default boundary is the bounding box of the start and goal positions grown by this much, m.
DEFAULT_MARGIN = 8.0
#: Largest scene file read, bytes (refused before reading: 64 MiB).
MAX_SCENE_BYTES = 64 * 1024 * 1024
#: Largest coordinate accepted, m: a float64 still resolves 0.2 mm there.
MAX_COORDINATE = 1e12
#: Largest distance of any vertex or pose from the start, m.
MAX_EXTENT = 1e6
#: Largest |heading| accepted, radians (angles need not be normalised; beyond this they lose precision).
MAX_HEADING = 1e6
#: Smallest area of a polygon, m² (less is a degenerate polygon: a line or a point).
MIN_AREA = 1e-9
#: Name of the boundary where an obstacle's index would be.
BOUNDARY = "boundary"


class SceneError(FieldError):
    """A scene that cannot be used: names the file (when there is one), the field and what would be valid.

    ``str(error)`` is one line: ``'lot.csv': obstacles[2]: self-intersecting at (4.5, 2)``.
    """

    def __init__(self, source: str | os.PathLike[str] | None, field: str, message: str) -> None:
        self.source = "" if source is None else os.fspath(source)
        self.field = field
        self.message = message
        where = f"{show_path(self.source)[1:-1]}: " if self.source else ""
        InputError.__init__(self, f"{where}{escape(field)}: {message}")


@dataclass(frozen=True)
class Obstacle:
    """One obstacle: a simple polygon, in the scene's own (original) coordinates.

    Attributes
    ----------
    index : int
        Its place in the scene's list (what a plan's ``closest`` gives), from 0.
    vertices : tuple of (float, float)
        Three or more vertices, m, either orientation, without a repeated closing vertex.
    name : str
        Optional name (``car1``, ``kerb``, ``pillar``); empty when none was given.
    """

    index: int
    vertices: tuple[tuple[float, float], ...]
    name: str = ""

    @property
    def label(self) -> str:
        """``obstacles[i]``, with the name when it has one: ``obstacles[0] (car1)``."""
        return f"obstacles[{self.index}]" + (f" ({self.name})" if self.name else "")


def _number(value: object, where: str, source: str, *, what: str = "a number") -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise SceneError(source, where, f"must be {what}, got {quote(value)}")
    number = float(value)
    if not math.isfinite(number):
        raise SceneError(source, where, f"must be a finite number, got {quote(number)}")
    return number


def _coordinate(value: object, where: str, source: str) -> float:
    number = _number(value, where, source, what="a number of metres")
    if abs(number) > MAX_COORDINATE:
        raise SceneError(source, where, f"must be at most {MAX_COORDINATE:g} m in size, got {number:g}")
    return number


def _pose(value: object, where: str, source: str) -> Pose:
    """A :class:`Pose` from a Pose, an (x, y, heading) triple in radians, or a mapping {x, y, heading_deg}."""
    if isinstance(value, Pose):
        x, y, heading = value.x, value.y, value.heading
        names = (f"{where}.x", f"{where}.y", f"{where}.heading")
    elif isinstance(value, Mapping):
        keys = set(value)
        unknown = sorted(str(k) for k in keys - {"x", "y", "heading_deg"})
        if unknown:
            raise SceneError(source, f"{where}.{unknown[0]}", "unknown field; a pose has x, y and heading_deg")
        for key in ("x", "y", "heading_deg"):
            if key not in keys:
                raise SceneError(source, f"{where}.{key}", "missing (a pose is {x, y, heading_deg}: metres, degrees)")
        deg = _number(value["heading_deg"], f"{where}.heading_deg", source, what="a number of degrees")
        if abs(math.radians(deg)) > MAX_HEADING:
            raise SceneError(source, f"{where}.heading_deg", f"must be at most {math.degrees(MAX_HEADING):g}° in size, got {deg:g}")
        x, y, heading = value["x"], value["y"], math.radians(deg)
        names = (f"{where}.x", f"{where}.y", f"{where}.heading_deg")
    elif isinstance(value, Sequence) and not isinstance(value, (str, bytes)) and len(value) == 3:
        x, y, heading = value
        names = (f"{where}[0]", f"{where}[1]", f"{where}[2]")
    else:
        raise SceneError(source, where, f"must be a pose {{x, y, heading_deg}} or (x, y, heading), got {quote(value)}")
    x = _coordinate(x, names[0], source)
    y = _coordinate(y, names[1], source)
    heading = _number(heading, names[2], source, what="an angle")
    if abs(heading) > MAX_HEADING:
        raise SceneError(source, names[2], f"must be at most {MAX_HEADING:g} rad in size, got {heading:g}")
    return Pose(x, y, heading)


def _vertices(value: object, where: str, source: str) -> tuple[tuple[float, float], ...]:
    """Vertices [[x, y], ...] as a tuple of float pairs, the closing vertex (a repeat of the first) dropped."""
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if not isinstance(value, Sequence) or isinstance(value, (str, bytes)):
        raise SceneError(source, where, f"must be a list of [x, y] vertices, got {quote(value)}")
    out: list[tuple[float, float]] = []
    for i, vertex in enumerate(value):
        if isinstance(vertex, np.ndarray):
            vertex = vertex.tolist()
        if not isinstance(vertex, Sequence) or isinstance(vertex, (str, bytes)) or len(vertex) != 2:
            raise SceneError(source, f"{where}[{i}]", f"must be a vertex [x, y], got {quote(vertex)}")
        out.append((_coordinate(vertex[0], f"{where}[{i}][0]", source),
                     _coordinate(vertex[1], f"{where}[{i}][1]", source)))
    if len(out) > 1 and out[0] == out[-1]:
        out.pop()
    return tuple(out)


def _polygon_problem(local: np.ndarray, origin: tuple[float, float]) -> str | None:
    """What is wrong with a polygon given by its local vertices (n, 2), or None."""
    import shapely

    distinct = np.unique(local, axis=0)
    if len(local) < 3 or len(distinct) < 3:
        count = len(distinct)
        return f"has {count} distinct vert{'ex' if count == 1 else 'ices'}; a polygon needs at least 3"
    centred = distinct - distinct.mean(axis=0)
    spread = np.linalg.svd(centred, compute_uv=False)
    if spread[-1] <= 1e-12 * max(spread[0], 1e-300):
        return "is degenerate (its vertices lie on a line: zero area)"
    polygon = shapely.Polygon(local)
    if not polygon.is_valid:
        reason = shapely.is_valid_reason(polygon)
        words, _, at = reason.partition("[")
        place = ""
        if at:
            try:
                px, py = (float(v) for v in at.rstrip("]").split()[:2])
                place = f" at ({px + origin[0]:.6g}, {py + origin[1]:.6g})"
            except ValueError:
                place = ""
        kind = words.strip().lower() or "invalid"
        return f"is not a simple polygon ({kind}{place}); its edges must not cross or touch"
    if polygon.area <= MIN_AREA:
        return f"is degenerate (area {polygon.area:.3g} m²; a polygon needs an area of at least {MIN_AREA:g} m²)"
    return None


@dataclass(frozen=True)
class Scene:
    """Obstacles, the drivable area and the two poses (module docstring); validated when made.

    Parameters
    ----------
    start, goal : Pose, (x, y, heading) or {x, y, heading_deg}
        The rear-axle midpoint (m) and the heading of the front (radians; degrees in a mapping).
    obstacles : sequence
        :class:`Obstacle` objects, or vertex lists ``[[x, y], ...]``, or mappings ``{name, vertices}``.
    boundary : vertex list or None
        The drivable area's outer polygon; None: the bounding box of the two positions grown by
        :data:`DEFAULT_MARGIN`.
    vehicle : Vehicle or None
        The vehicle the scene is meant for (the planner's default).
    clearance : float or None
        The clearance to keep, m (the planner's default).
    source : str
        Where it was read from (named in errors; not compared).

    Raises
    ------
    SceneError
        Naming the field: a pose not finite, a polygon of fewer than three vertices, self-intersecting or
        degenerate, a vertex not finite or farther than :data:`MAX_EXTENT` from the start, a bad clearance.
    """

    start: Pose
    goal: Pose
    obstacles: tuple[Obstacle, ...] = ()
    boundary: tuple[tuple[float, float], ...] | None = None
    vehicle: Vehicle | None = None
    clearance: float | None = None
    source: str = field(default="", compare=False)
    _local: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        source = self.source
        start = _pose(self.start, "start", source)
        goal = _pose(self.goal, "goal", source)
        object.__setattr__(self, "start", start)
        object.__setattr__(self, "goal", goal)
        origin = (start.x, start.y)
        if isinstance(self.obstacles, (str, bytes, Mapping)) or not isinstance(self.obstacles, (Sequence, np.ndarray)):
            raise SceneError(source, "obstacles", f"must be a list of polygons, got {quote(self.obstacles)}")
        obstacles = []
        for i, item in enumerate(self.obstacles):
            where = f"obstacles[{i}]"
            name = ""
            if isinstance(item, Obstacle):
                vertices, name = item.vertices, item.name
            elif isinstance(item, Mapping):
                unknown = sorted(str(k) for k in set(item) - {"name", "vertices"})
                if unknown:
                    raise SceneError(source, f"{where}.{unknown[0]}", "unknown field; an obstacle has vertices and "
                                                                      "an optional name")
                if "vertices" not in item:
                    raise SceneError(source, f"{where}.vertices", "missing (an obstacle is {name, vertices} or a "
                                                                  "list of [x, y] vertices)")
                name = item.get("name", "")
                if name is None:
                    name = ""
                if not isinstance(name, str) or len(name) > 80:
                    raise SceneError(source, f"{where}.name", f"must be text of at most 80 characters, got {quote(name)}")
                vertices = item["vertices"]
            else:
                vertices = item
            vertices = _vertices(vertices, where, source)
            obstacles.append(Obstacle(i, vertices, name))
        object.__setattr__(self, "obstacles", tuple(obstacles))
        boundary = None if self.boundary is None else _vertices(self.boundary, "boundary", source)
        object.__setattr__(self, "boundary", boundary)
        if self.vehicle is not None and not isinstance(self.vehicle, Vehicle):
            raise SceneError(source, "vehicle", f"must be a Vehicle (read_scene resolves names), got {quote(self.vehicle)}")
        if self.clearance is not None:
            c = _number(self.clearance, "clearance", source, what="a number of metres")
            if not 0.0 <= c <= 10.0:
                raise SceneError(source, "clearance", f"must be between 0 and 10 m, got {c:g}")
            object.__setattr__(self, "clearance", c)
        # local geometry, relative to the start position
        goal_local = (goal.x - origin[0], goal.y - origin[1])
        if max(abs(goal_local[0]), abs(goal_local[1])) > MAX_EXTENT:
            raise SceneError(source, "goal", f"is {math.hypot(*goal_local):.6g} m from the start; a scene may span "
                                             f"at most {MAX_EXTENT:g} m")
        local_obstacles = []
        for obstacle in obstacles:
            local = np.array(obstacle.vertices, dtype=float) - np.array(origin)
            far = np.abs(local).max() if local.size else 0.0
            if far > MAX_EXTENT:
                raise SceneError(source, obstacle.label, f"lies {far:.6g} m from the start; a scene may span at "
                                                         f"most {MAX_EXTENT:g} m")
            problem = _polygon_problem(local, origin)
            if problem:
                raise SceneError(source, obstacle.label, problem)
            local_obstacles.append(local)
        if boundary is not None:
            local = np.array(boundary, dtype=float) - np.array(origin)
            if local.size and np.abs(local).max() > MAX_EXTENT:
                raise SceneError(source, "boundary", f"lies more than {MAX_EXTENT:g} m from the start")
            problem = _polygon_problem(local, origin)
            if problem:
                raise SceneError(source, "boundary", problem)
            boundary_local = local
        else:
            lo = np.minimum((0.0, 0.0), goal_local) - DEFAULT_MARGIN
            hi = np.maximum((0.0, 0.0), goal_local) + DEFAULT_MARGIN
            boundary_local = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
        self._local.update(
            origin=origin,
            obstacles=tuple(local_obstacles),
            boundary=boundary_local,
            start=Pose(0.0, 0.0, float(wrap_angle(start.heading))),
            goal=Pose(goal_local[0], goal_local[1], float(wrap_angle(goal.heading))),
        )

    # -- the local geometry the planner uses ---------------------------------
    @property
    def origin(self) -> tuple[float, float]:
        """The start position in the scene's coordinates: the origin of the local geometry, m."""
        return self._local["origin"]

    @property
    def local_start(self) -> Pose:
        """The start relative to :attr:`origin` (at (0, 0)), heading wrapped into (−π, π]."""
        return self._local["start"]

    @property
    def local_goal(self) -> Pose:
        """The goal relative to :attr:`origin`, heading wrapped into (−π, π]."""
        return self._local["goal"]

    @property
    def local_obstacles(self) -> tuple[np.ndarray, ...]:
        """Each obstacle's vertices relative to :attr:`origin`, arrays of shape (n, 2), m."""
        return self._local["obstacles"]

    @property
    def local_boundary(self) -> np.ndarray:
        """The boundary's vertices relative to :attr:`origin` (the default box when none was given), (n, 2), m."""
        return self._local["boundary"]

    @property
    def polygons(self) -> tuple[Any, ...]:
        """The obstacles as Shapely polygons in local coordinates, in order."""
        if "polygons" not in self._local:
            import shapely

            self._local["polygons"] = tuple(shapely.Polygon(v) for v in self.local_obstacles)
        return self._local["polygons"]

    @property
    def area(self) -> Any:
        """The drivable area's outer polygon (Shapely, local coordinates)."""
        if "area" not in self._local:
            import shapely

            self._local["area"] = shapely.Polygon(self.local_boundary)
        return self._local["area"]

    def to_scene(self, x: Any, y: Any) -> tuple[np.ndarray, np.ndarray]:
        """Local coordinates back to the scene's own, m."""
        return np.asarray(x, dtype=float) + self.origin[0], np.asarray(y, dtype=float) + self.origin[1]

    def obstacle_name(self, index: int | str) -> str:
        """The words for obstacle ``index`` (or ``"boundary"``) in a message."""
        if index == BOUNDARY:
            return "the boundary"
        return self.obstacles[int(index)].label

    # -- output ---------------------------------------------------------------
    def as_dict(self) -> dict[str, object]:
        """The scene as the YAML/JSON schema reads it (headings in degrees; the vehicle as a profile mapping)."""
        def pose(p: Pose) -> dict[str, float]:
            return {"x": p.x, "y": p.y, "heading_deg": math.degrees(p.heading)}

        obstacles: list[object] = []
        for o in self.obstacles:
            vertices = [[x, y] for x, y in o.vertices]
            obstacles.append({"name": o.name, "vertices": vertices} if o.name else vertices)
        out: dict[str, object] = {}
        if self.vehicle is not None:
            v = self.vehicle
            out["vehicle"] = {"name": v.name, "description": v.description, "width": v.width,
                              "front_overhang": v.front_overhang, "wheelbase": v.wheelbase,
                              "rear_overhang": v.rear_overhang, "max_steer_deg": v.max_steer_deg, "offset": v.offset,
                              **({"track": v.track} if v.track is not None else {})}
        if self.clearance is not None:
            out["clearance"] = self.clearance
        out["start"] = pose(self.start)
        out["goal"] = pose(self.goal)
        out["obstacles"] = obstacles
        if self.boundary is not None:
            out["boundary"] = [[x, y] for x, y in self.boundary]
        return out

    def to_yaml(self) -> str:
        """The scene as YAML text (:meth:`as_dict`), which :func:`read_scene` reads back."""
        import yaml

        return yaml.safe_dump(self.as_dict(), sort_keys=False, default_flow_style=None, width=120)

    def plot(self, ax: Any = None) -> Any:
        """Draw the scene: obstacles (numbered), boundary, start and goal (bodies when the scene has a vehicle).

        Returns the new Figure when ``ax`` is None, else the Axes drawn on.
        """
        from ffplan.plotting.scene import plot_scene

        return plot_scene(self, ax=ax)

    def __repr__(self) -> str:
        def at(p: Pose) -> str:
            return f"({p.x:.6g}, {p.y:.6g}, {p.heading_deg:.4g}°)"

        vehicle = f", vehicle {self.vehicle.name}" if self.vehicle is not None else ""
        return (f"Scene({len(self.obstacles)} obstacle{'s' if len(self.obstacles) != 1 else ''}, "
                f"{at(self.start)} → {at(self.goal)}{vehicle})")


# --------------------------------------------------------------------------- readers


def _resolve_vehicle(spec: object, source: str, base: Path | None, vehicles_dir: Path | str | None) -> Vehicle:
    from ffplan.errors import ProfileError
    from ffplan.profiles import resolve_vehicle, vehicle_from_mapping

    if isinstance(spec, Vehicle):
        return spec
    if isinstance(spec, Mapping):
        try:
            return vehicle_from_mapping(dict(spec), f"{source or 'scene'}: vehicle")
        except ProfileError as exc:
            raise SceneError(source, "vehicle" + (f".{exc.field}" if exc.field else ""), exc.message) from None
    if not isinstance(spec, str) or not spec:
        raise SceneError(source, "vehicle", f"must name a profile, a profile file or give a profile mapping, "
                                            f"got {quote(spec)}")
    given = Path(spec)
    if base is not None and not given.is_absolute() and (spec.endswith((".yaml", ".yml")) or os.sep in spec):
        beside = base / given
        if beside.exists():
            spec = str(beside)
    try:
        return resolve_vehicle(spec, vehicles_dir)
    except FieldError as exc:
        raise SceneError(source, "vehicle", exc.message) from None
    except InputError as exc:
        raise SceneError(source, "vehicle", str(exc)) from None


def scene_from_mapping(data: object, source: str = "", *, vehicles_dir: Path | str | None = None,
                       base: Path | None = None) -> Scene:
    """A :class:`Scene` from a parsed YAML/JSON mapping (module docstring's schema).

    ``vehicle`` may name a profile, a profile file (relative to ``base``, the scene file's directory) or
    give a profile mapping. Raises :class:`SceneError` naming the field.
    """
    if not isinstance(data, Mapping):
        kind = "empty" if data is None else f"a {type(data).__name__}"
        raise SceneError(source, "scene", f"must be a mapping with start, goal and obstacles, got {kind}")
    known = ("vehicle", "clearance", "start", "goal", "obstacles", "boundary")
    for key in data:
        if key not in known:
            import difflib

            close = difflib.get_close_matches(str(key), known, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else f"; a scene has {', '.join(known)}"
            raise SceneError(source, escape(str(key)[:60]), f"unknown field{hint}")
    for key in ("start", "goal"):
        if key not in data:
            raise SceneError(source, key, "missing (a scene needs start and goal poses {x, y, heading_deg})")
    vehicle = data.get("vehicle")
    if vehicle is not None:
        vehicle = _resolve_vehicle(vehicle, source, base, vehicles_dir)
    obstacles = data.get("obstacles")
    if obstacles is None:
        obstacles = []
    start, goal = data["start"], data["goal"]
    for key, pose in (("start", start), ("goal", goal)):
        if not isinstance(pose, Mapping):
            raise SceneError(source, key, f"must be a mapping {{x, y, heading_deg}}, got {quote(pose)}")
    return Scene(start, goal, obstacles, data.get("boundary"), vehicle, data.get("clearance"), source=source)


def _benchmark_vehicle() -> Vehicle:
    from ffplan.profiles import resolve_vehicle

    return resolve_vehicle("benchmark-car")


def scene_from_numbers(values: Sequence[float] | np.ndarray, source: str = "", *,
                       vehicle: Vehicle | None | str = "benchmark-car") -> Scene:
    """A :class:`Scene` from the numbers of the benchmark vector format (module docstring).

    The counts are checked against the number of values; poses are in radians. ``vehicle``: the
    scene's vehicle (default the built-in ``benchmark-car``, the format's own; None: none).
    """
    a = np.asarray(values, dtype=float).ravel()
    if a.size < 7:
        raise SceneError(source, "values", f"the format starts x0, y0, θ0, xf, yf, θf, m: needs at least 7 numbers, "
                                           f"got {a.size}")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        i = int(bad[0])
        raise SceneError(source, _value_name(a, i), f"must be a finite number, got {quote(float(a[i]))}")
    m = a[6]
    if m != int(m) or m < 0:
        raise SceneError(source, "m", f"the number of obstacles must be a whole number >= 0, got {m:g}")
    m = int(m)
    if 7 + m > a.size:
        raise SceneError(source, "m", f"says {m} obstacles, but only {a.size - 7} numbers follow it (the vertex "
                                      "counts n1 … nm alone need m)")
    counts = a[7:7 + m]
    for i, n in enumerate(counts):
        if n != int(n) or n < 0:
            raise SceneError(source, f"n{i + 1}", f"the vertex count of obstacles[{i}] must be a whole number, "
                                                  f"got {n:g}")
        if n < 3:
            raise SceneError(source, f"obstacles[{i}]", f"has {int(n)} vert{'ex' if n == 1 else 'ices'} (n{i + 1}); "
                                                        "a polygon needs at least 3")
    total = 7 + m + 2 * int(counts.sum())
    if total != a.size:
        raise SceneError(source, "values", f"the counts (m = {m}, n1 … nm summing to {int(counts.sum())}) call for "
                                           f"7 + m + 2·Σn = {total} numbers; the file has {a.size}")
    xy = a[7 + m:].reshape(-1, 2)
    ends = np.cumsum(counts.astype(int))
    obstacles = [xy[e - int(n):e] for e, n in zip(ends, counts)]
    if isinstance(vehicle, str):
        vehicle = _benchmark_vehicle() if vehicle == "benchmark-car" else _resolve_vehicle(vehicle, source, None, None)
    return Scene(Pose(a[0], a[1], a[2]), Pose(a[3], a[4], a[5]), obstacles, None, vehicle, None, source=source)


def _value_name(a: np.ndarray, i: int) -> str:
    """The name of value ``i`` (0-based) of the vector format: x0 … m, n3, obstacles[1][2][0] (its x)."""
    names = ("x0", "y0", "theta0", "xf", "yf", "thetaf", "m")
    if i < 7:
        return names[i]
    m = a[6]
    if not (np.isfinite(m) and m == int(m) and 0 <= m <= a.size):
        return f"value {i + 1}"
    m = int(m)
    if i < 7 + m:
        return f"n{i - 6}"
    counts = a[7:7 + m]
    if not np.all(np.isfinite(counts)):
        return f"value {i + 1}"
    k = (i - 7 - m) // 2
    axis = (i - 7 - m) % 2
    ends = np.cumsum(counts)
    j = int(np.searchsorted(ends, k, side="right"))
    if j >= m:
        return f"value {i + 1}"
    first = 0 if j == 0 else int(ends[j - 1])
    return f"obstacles[{j}][{k - first}][{axis}]"


def _parse_numbers(text: str, source: str) -> np.ndarray:
    """The numbers of a one-row or one-column CSV text, with the position of anything that is not one."""
    lines = [(n, line) for n, line in enumerate(text.splitlines(), start=1) if line.strip()]
    if not lines:
        raise SceneError(source, "values", "the file is empty; expected one row (or one column) of numbers "
                                           "x0, y0, θ0, xf, yf, θf, m, n1 … nm, vertices")
    rows = [(n, line.split(",")) for n, line in lines]
    if len(rows) > 1:
        for n, fields in rows:
            if len(fields) != 1 and not (len(fields) == 2 and not fields[1].strip()):
                raise SceneError(source, f"line {n}", f"has {len(fields)} fields; the file must be one row or one "
                                                      "column of numbers")
        tokens = [(n, 1, fields[0]) for n, fields in rows]
    else:
        n, fields = rows[0]
        if len(fields) > 1 and not fields[-1].strip():
            fields = fields[:-1]  # a trailing comma
        tokens = [(n, k, f) for k, f in enumerate(fields, start=1)]
    try:
        return np.array([float(t) for _, _, t in tokens])
    except ValueError:
        pass
    for i, (n, k, t) in enumerate(tokens):
        try:
            float(t)
        except ValueError:
            where = f"line {n}" + (f", field {k}" if len(rows) == 1 else "")
            shown = "an empty field" if not t.strip() else quote(t.strip())
            raise SceneError(source, f"value {i + 1}", f"({where}) must be a number, got {shown}") from None
    raise AssertionError("unreachable")


def _read_text(path: Path) -> str:
    """The UTF-8 text of a scene file, refused before reading when over :data:`MAX_SCENE_BYTES`."""
    source = os.fspath(path)
    try:
        with open(path, "rb") as handle:
            st = os.fstat(handle.fileno())
            import stat

            if stat.S_ISDIR(st.st_mode):
                raise SceneError(source, "file", "is a directory; give a scene file (.yaml, .json or .csv)")
            if st.st_size > MAX_SCENE_BYTES:
                raise SceneError(source, "file", f"is {st.st_size} bytes; a scene file may be at most "
                                                 f"{MAX_SCENE_BYTES} bytes (64 MiB)")
            data = handle.read(MAX_SCENE_BYTES + 1)
    except FileNotFoundError:
        raise SceneError(source, "file", "no such file") from None
    except IsADirectoryError:
        raise SceneError(source, "file", "is a directory; give a scene file (.yaml, .json or .csv)") from None
    except OSError as exc:
        raise SceneError(source, "file", f"cannot be read ({exc.__class__.__name__}: {exc.strerror or exc})") from None
    if len(data) > MAX_SCENE_BYTES:
        raise SceneError(source, "file", f"is more than {MAX_SCENE_BYTES} bytes; a scene file may be at most "
                                         f"{MAX_SCENE_BYTES} bytes (64 MiB)")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise SceneError(source, "file", f"cannot be read: not UTF-8 text (byte {exc.start + 1})") from None


def _load_yaml(text: str, source: str) -> object:
    import yaml

    from ffplan.profiles import _StrictLoader

    try:
        if "&" not in text and "*" not in text and len(text) > 1_000_000 and hasattr(yaml, "CSafeLoader"):
            return yaml.load(text, Loader=yaml.CSafeLoader)  # noqa: S506 - a safe loader; no aliases are possible
        return yaml.load(text, Loader=_StrictLoader)  # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        problem = str(getattr(exc, "problem", None) or str(exc).splitlines()[0]).replace("in a profile", "in a scene")
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise SceneError(source, "file", f"malformed YAML{where}: {escape(problem[:120])}") from None
    except (ValueError, RecursionError, MemoryError, OverflowError) as exc:
        raise SceneError(source, "file", f"malformed YAML: {type(exc).__name__}: {escape(str(exc)[:120])}") from None


def _load_json(text: str, source: str) -> object:
    def refuse_constant(word: str) -> float:
        raise SceneError(source, "file", f"malformed JSON: {word} is not a number JSON allows")

    try:
        return json.loads(text, parse_constant=refuse_constant)
    except json.JSONDecodeError as exc:
        raise SceneError(source, "file", f"malformed JSON at line {exc.lineno}, column {exc.colno}: {exc.msg}") from None
    except RecursionError:
        raise SceneError(source, "file", "malformed JSON: nested too deeply") from None


def read_scene(source: str | os.PathLike[str] | Mapping[str, object], *,
               vehicles_dir: Path | str | None = None) -> Scene:
    """Read a scene: a ``.yaml``/``.yml``/``.json`` file, a benchmark-format ``.csv`` file, or a mapping.

    Parameters
    ----------
    source : path or mapping
        A file (by its suffix) or an already parsed mapping of the YAML/JSON schema.
    vehicles_dir : path, optional
        Where to look for a vehicle profile the scene names (before the built-in profiles).

    Raises
    ------
    SceneError
        One line naming the file and the field: an unreadable or oversized file (more than 64 MiB,
        refused before reading), malformed text, a count that does not match the numbers, a value that
        is not finite, a polygon of fewer than three vertices, self-intersecting or degenerate.
    """
    if isinstance(source, Mapping):
        return scene_from_mapping(source, "", vehicles_dir=vehicles_dir)
    if not isinstance(source, (str, os.PathLike)):
        raise FieldError("source", f"must be a scene file's path or a mapping, got {quote(source)}")
    path = Path(source)
    name = os.fspath(source)
    suffix = path.suffix.lower()
    if suffix not in (".yaml", ".yml", ".json", ".csv"):
        raise SceneError(name, "file", f"unknown scene format {quote(path.suffix or '(no suffix)')}; expected "
                                       ".yaml, .yml, .json or .csv")
    text = _read_text(path)
    if suffix == ".csv":
        return scene_from_numbers(_parse_numbers(text, name), name)
    data = _load_json(text, name) if suffix == ".json" else _load_yaml(text, name)
    return scene_from_mapping(data, name, vehicles_dir=vehicles_dir, base=path.parent)


def write_scene(scene: Scene, path: str | os.PathLike[str]) -> None:
    """Write ``scene`` as YAML (``.yaml``/``.yml``) or JSON (``.json``), atomically (no half-written file)."""
    from ffplan.output import atomic_writer

    suffix = Path(path).suffix.lower()
    if suffix == ".json":
        text = json.dumps(scene.as_dict(), indent=1) + "\n"
    elif suffix in (".yaml", ".yml"):
        text = scene.to_yaml()
    else:
        raise FieldError("path", f"a scene is written as .yaml, .yml or .json, got {quote(Path(path).suffix or '(no suffix)')}")
    with atomic_writer(path, "w") as handle:
        handle.write(text)


# --------------------------------------------------------------------------- the street as a scene


def street_scene(plan: Any, *, margin: float = DEFAULT_MARGIN) -> Scene:
    """The scene of one of ffplan's street plans (park, moveoff, turn), so that it can be planned again.

    The plan's obstacles (parked cars, kerbs: axis-aligned rectangles with names) become named polygons;
    the boundary is the road: the bounding box of the two poses and the parked cars grown by ``margin``,
    closed at the outer edge of each kerb, the kerbs stretched across it. The start and goal are the
    plan's first and last poses; its vehicle and clearance come along.

    Raises
    ------
    FieldError
        ``plan`` when it is infeasible (it has no start and goal to plan between).
    """
    route = getattr(plan, "route", None)
    if route is None or not getattr(plan, "feasible", True):
        raise FieldError("plan", "has no route to take the start and goal from: it is infeasible "
                                 f"({getattr(plan, 'reason', '')})")
    start, goal = route.start_pose, route.end_pose
    rects = tuple(getattr(plan, "obstacles", ()) or ())
    kerbs = [r for r in rects if "kerb" in r.name]
    others = [r for r in rects if "kerb" not in r.name]
    xs = [start.x, goal.x] + [v for r in others for v in (r.x_min, r.x_max)]
    ys = [start.y, goal.y] + [v for r in others for v in (r.y_min, r.y_max)]
    x_lo, x_hi = min(xs) - margin, max(xs) + margin
    y_lo, y_hi = min(ys) - margin, max(ys) + margin
    for kerb in kerbs:  # close the road at the far side of each kerb
        if kerb.y_min >= start.y:
            y_hi = min(y_hi, kerb.y_max) if kerb.y_max > start.y else y_hi
        else:
            y_lo = max(y_lo, kerb.y_min)
    obstacles = []
    for r in rects:
        x0, x1 = (x_lo, x_hi) if r in kerbs else (r.x_min, r.x_max)
        obstacles.append({"name": r.name, "vertices": [[x0, r.y_min], [x1, r.y_min], [x1, r.y_max], [x0, r.y_max]]})
    boundary = [[x_lo, y_lo], [x_hi, y_lo], [x_hi, y_hi], [x_lo, y_hi]]
    return Scene(start, goal, obstacles, boundary, getattr(plan, "vehicle", None), getattr(plan, "clearance", None),
                 source="")

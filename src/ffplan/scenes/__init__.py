"""Scenes: plan a manoeuvre in any parking scene given as polygons.

A :class:`Scene` holds obstacles (polygons), the drivable area, and the start
and goal poses of the rear-axle midpoint; :func:`read_scene` reads one from
YAML, JSON or the parking-benchmark vector format (``.csv``), and
:func:`street_scene` makes one of ffplan's own street plans. :func:`plan_scene`
searches (Hybrid A* with Reeds–Shepp expansions), smooths the steering to be
continuous within every move, checks every leg exactly and answers with a
:class:`ScenePlan`.

>>> from ffplan.scenes import Scene, plan_scene
>>> scene = Scene((0.0, 0.0, 0.0), (12.0, 0.0, 0.0), [[[5, 1.6], [7, 1.6], [7, 4], [5, 4]]])
>>> plan = plan_scene(scene, "car", clearance=0.1, time_limit=10)
>>> plan.feasible, plan.moves, plan.worst_clearance >= 0.1
(True, 1, True)
"""

from ffplan.scenes.model import Obstacle, Scene, SceneError, read_scene, street_scene, write_scene
from ffplan.scenes.plan import ScenePlan, plan_scene

__all__ = ["Obstacle", "Scene", "SceneError", "ScenePlan", "plan_scene", "read_scene", "street_scene", "write_scene"]

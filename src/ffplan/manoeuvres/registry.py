"""One registry of manoeuvres: name → planner, result type, figure and batch command.

The facade (:mod:`ffplan.api`), the command line (its figures), the plans'
``plot`` and the batch commands read the entries here. Every reference is a
dotted path ``"module:attribute"`` resolved on first use, so that reading the
registry imports no planner, no plotting and no command line.

Adding a manoeuvre: write its module under :mod:`ffplan.manoeuvres` (a
planner returning a plan with ``feasible``, ``reason``, ``route``,
``trajectory``, ``as_dict`` and the :class:`~ffplan.results.PlanProtocol`
methods), its facade function in :mod:`ffplan.api`, a figure in
:mod:`ffplan.plotting`, then add one :func:`register` call below.

>>> sorted(MANOEUVRES)
['connect', 'lanechange', 'moveoff', 'overtake', 'park', 'shift', 'turn']
>>> MANOEUVRES["park"].batch
'park'
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import import_module
from typing import Any

__all__ = ["Manoeuvre", "MANOEUVRES", "register", "get", "for_plan", "resolve"]


def resolve(path: str) -> Any:
    """The object at ``"package.module:attribute"``."""
    module, _, attribute = path.partition(":")
    return getattr(import_module(module), attribute)


@dataclass(frozen=True)
class Manoeuvre:
    """One manoeuvre of ffplan.

    Attributes
    ----------
    name : str
        The command's name (``ffplan NAME``) and the facade function's (``ffplan.NAME``).
    summary : str
        One line for listings.
    planner : str
        ``module:function`` of the facade function (command-line units and defaults).
    result : str
        ``module:class`` of the plan it returns.
    figure : str
        ``module:function`` drawing a whole figure of a plan (``figure(plan) -> Figure``), or,
        with ``scene=True``, drawing on given axes (``figure(plan, title=..., ax=...)``).
    batch : str or None
        The name of its batch command (:data:`ffplan.batch.COMMANDS`), None when it has none.
    scene : bool
        Whether ``figure`` draws on an axes (parking scenes) rather than making its own figure.
    """

    name: str
    summary: str
    planner: str
    result: str
    figure: str
    batch: str | None = None
    scene: bool = False

    @property
    def plan(self) -> Any:
        """The facade function."""
        return resolve(self.planner)

    @property
    def result_type(self) -> type:
        return resolve(self.result)

    def plot(self, plan: Any, ax: Any = None) -> Any:
        """Draw ``plan``: a new figure when ``ax`` is None (returned), else its route on ``ax`` (the artists)."""
        if self.scene:
            from ffplan import plotting

            given = ax is not None
            ax = plotting.axes_or_new(ax)
            drawn = resolve(self.figure)(plan, title=repr(plan), ax=ax)
            return drawn if given else ax.figure  # a new figure, as the other manoeuvres' plot() returns
        if ax is None:
            return resolve(self.figure)(plan)
        if plan.route is None:
            return []
        from ffplan.plotting.manoeuvres import plot_route

        return plot_route(ax, plan.route, plan.vehicle)


#: The manoeuvres by name, in the order of the command line's help.
MANOEUVRES: dict[str, Manoeuvre] = {}


def register(manoeuvre: Manoeuvre) -> Manoeuvre:
    """Add ``manoeuvre`` (its name must be new)."""
    if manoeuvre.name in MANOEUVRES:
        raise ValueError(f"manoeuvre {manoeuvre.name!r} is registered twice")
    MANOEUVRES[manoeuvre.name] = manoeuvre
    return manoeuvre


def get(name: str) -> Manoeuvre:
    """The manoeuvre called ``name`` (KeyError naming the known ones otherwise)."""
    try:
        return MANOEUVRES[name]
    except KeyError:
        raise KeyError(f"no manoeuvre {name!r}; known: {', '.join(MANOEUVRES)}") from None


def for_plan(plan: Any) -> Manoeuvre:
    """The manoeuvre whose result type ``plan`` is."""
    cls = type(plan)
    path = f"{cls.__module__}:{cls.__qualname__}"
    for manoeuvre in MANOEUVRES.values():
        if manoeuvre.result == path or isinstance(plan, manoeuvre.result_type):
            return manoeuvre
    raise KeyError(f"{cls.__qualname__} is not the plan of a registered manoeuvre")


register(Manoeuvre("park", "reverse parking between two parked cars (paper §4.3, Fig. 8)",
                   "ffplan.api:park", "ffplan.manoeuvres.parking.plans:ParkPlan",
                   "ffplan.plotting.parking:plot_scene", batch="park", scene=True))
register(Manoeuvre("moveoff", "moving off from behind a parked car (paper Fig. 12)",
                   "ffplan.api:moveoff", "ffplan.manoeuvres.parking.plans:MoveOffPlan",
                   "ffplan.plotting.parking:plot_scene", batch="moveoff", scene=True))
register(Manoeuvre("turn", "turning round between two kerbs: a U-turn, a three-point turn or more moves",
                   "ffplan.api:turn", "ffplan.manoeuvres.turn:TurnPlan",
                   "ffplan.plotting.tight:plot_moves", batch="turn", scene=True))
register(Manoeuvre("lanechange", "a lane change at speed (paper §4.4, Fig. 2)",
                   "ffplan.api:lanechange", "ffplan.manoeuvres.lanechange:LaneChangePlan",
                   "ffplan.plotting.manoeuvres:lanechange_figure", batch="lanechange"))
register(Manoeuvre("overtake", "passing or overtaking an obstacle (paper §4.4, Fig. 13)",
                   "ffplan.api:overtake", "ffplan.manoeuvres.overtake:OvertakePlan",
                   "ffplan.plotting.manoeuvres:overtake_figure", batch="overtake"))
register(Manoeuvre("shift", "a sideways move in a parking lot (paper §4.4, Fig. 14)",
                   "ffplan.api:shift", "ffplan.manoeuvres.shift:ShiftPlan",
                   "ffplan.plotting.manoeuvres:shift_figure", batch="shift"))
register(Manoeuvre("connect", "a path from one configuration to another (paper §2, §3.1-3.2)",
                   "ffplan.api:connect", "ffplan.manoeuvres.connect:ConnectPlan",
                   "ffplan.plotting.manoeuvres:connect_figure", batch="connect"))

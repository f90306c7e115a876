"""One registry of manoeuvres: the one declaration the facade, the CLI, batch and plotting are built from.

Each :class:`Manoeuvre` entry names its facade planner (``ffplan.NAME``), the
plan it returns, its figure, its command line command (``ffplan NAME``) and
its batch command (rows with ``command=NAME``):

* the facade (``ffplan.NAME``) is looked up here (:func:`ffplan.__getattr__`);
* the command line registers one command per entry, in this order
  (:func:`ffplan.cli.app.add_manoeuvre`);
* batch registers one command per entry, in this order, between ``xmin`` and
  ``gaps`` (:mod:`ffplan.batch.commands`);
* ``plan.plot()`` and ``--png`` draw through :meth:`Manoeuvre.plot`.

A manoeuvre declares its parameters once, as :class:`Param` entries (name,
kind, default, help): the batch command's columns and, for a manoeuvre
without a hand-written command, the command line's options are generated
from them. The built-in manoeuvres keep their hand-written commands and
vectorised batch entries (``command`` and ``batch_command`` below); their
option names, defaults and help texts and their batch columns are frozen.

Every reference is a dotted path ``"module:attribute"`` (or the object
itself) resolved on first use, so that reading the registry imports no
planner, no plotting, no batch and no command line. Registering or
unregistering an entry after the command line or batch were loaded updates
them too (:func:`subscribe`).

Adding a manoeuvre touches its own module and its tests, and adds one
entry here. Write its module under :mod:`ffplan.manoeuvres`: a planner
``plan_x(vehicle, **params)`` in the command line's names, units and
defaults (:mod:`ffplan.defaults`), returning a plan with ``feasible``,
``reason``, ``route``, ``trajectory``, ``vehicle``, ``as_dict()`` and the
:class:`~ffplan.results.PlotMixin`; then add one :func:`register` call at
the end of this module with its ``params`` (:class:`Param`) and ``results``
(the scalar keys of its ``as_dict()`` with their types). From that entry
come ``ffplan NAME`` (options from the params, then ``--vehicles-dir``,
``--csv``, ``--png``, ``--json``; :mod:`ffplan.cli.generated`), the batch
command ``NAME`` (one column per param, answered row by row;
:func:`ffplan.batch.registry.command_of`), ``ffplan.NAME`` and
``plan.plot()``. A figure of its own (``figure=``), a hand-written command
(``command=``) or a vectorised batch entry (``batch_command=``) are
optional. An entry registered at run time from outside the package works
in that process (the command line, :func:`ffplan.run_jobs`); the worker
processes of ``ffplan batch --workers N`` know the package's entries only.

>>> list(MANOEUVRES)
['park', 'moveoff', 'lanechange', 'overtake', 'shift', 'connect', 'turn']
>>> MANOEUVRES["park"].batch
'park'
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import field
from importlib import import_module
from typing import Any

from ffplan.records import record

__all__ = ["Param", "Manoeuvre", "MANOEUVRES", "register", "unregister", "get", "for_plan", "resolve",
           "subscribe"]


def resolve(path: Any) -> Any:
    """The object at ``"package.module:attribute"``; anything but a string is returned as it is."""
    if not isinstance(path, str):
        return path
    module, _, attribute = path.partition(":")
    return getattr(import_module(module), attribute)


#: Parameter kinds: the batch cell kinds (:data:`ffplan.batch.registry.KINDS`), which the generated
#: command line options follow too (the same rules, from :mod:`ffplan.validation`).
PARAM_KINDS = ("vehicle", "curve", "length", "distance", "coordinate", "angle", "speed", "speed0", "limit", "signed",
               "number", "configuration", "flag", "moves")


@record
class Param:
    """One parameter of a manoeuvre, declared once: a command line option, a batch column, a keyword.

    Parameters
    ----------
    name : str
        The planner's keyword and the batch column (``max_steer``); the command line option is
        ``--`` + the name with ``_`` written ``-`` (``--max-steer``).
    kind : str
        One of :data:`PARAM_KINDS`: how a value is parsed and checked (``length``: metres, positive
        and finite; ``angle``: degrees in (0, 90); ``vehicle``: a profile, resolved to a
        :class:`~ffplan.vehicle.Vehicle`; ...), on the command line and in batch alike.
    default : object
        The default (from :mod:`ffplan.defaults`); None: not given (the planner's own default).
    required : bool
        The option must be given (a required batch column).
    help : str
        The option's help text; also the batch column's documentation unless ``column_help``.
    column_help : str
        One line for the batch column's documentation, where it differs from ``help``.
    flags : tuple of str
        Short command line flags (``("-y",)``).
    metavar : str, optional
        The option's value in the usage line (default: the name in capitals).
    auto : bool
        For ``curve``: ``auto`` is accepted.
    appended : bool
        Its batch echo column comes after the result columns (see :class:`ffplan.batch.Option`).
    """

    name: str
    kind: str
    default: Any = None
    required: bool = False
    help: str = ""
    column_help: str = ""
    flags: tuple[str, ...] = ()
    metavar: str | None = None
    auto: bool = False
    appended: bool = False

    def __post_init__(self) -> None:
        if self.kind not in PARAM_KINDS:
            raise ValueError(f"parameter {self.name}: unknown kind {self.kind!r}; use one of {', '.join(PARAM_KINDS)}")
        if not self.name.isidentifier():
            raise ValueError(f"parameter {self.name!r}: must be a Python identifier")

    @property
    def option(self) -> str:
        """The command line's long option: ``--max-steer`` for ``max_steer``."""
        return "--" + self.name.replace("_", "-")


@record
class Manoeuvre:
    """One manoeuvre of ffplan: the one declaration of its facade, command, batch command and figure.

    Attributes
    ----------
    name : str
        The command's name (``ffplan NAME``), the facade function's (``ffplan.NAME``) and, unless
        ``batch`` says otherwise, the batch command's.
    summary : str
        One line for listings (the generated command's help; the batch command's summary).
    planner : str or callable
        ``module:function`` of the facade function (command-line names, units and defaults):
        ``planner(vehicle, **params) -> plan``.
    result : str or type
        ``module:class`` of the plan it returns.
    figure : str or callable, optional
        ``module:function`` drawing a whole figure of a plan (``figure(plan) -> Figure``), or, with
        ``scene=True``, drawing on given axes (``figure(plan, title=..., ax=...)``). Default: the
        route and body outlines on new axes (:func:`ffplan.plotting.manoeuvres.plot_route`).
    batch : str or None
        The name of its batch command (:data:`ffplan.batch.COMMANDS`), None when it has none.
    scene : bool
        Whether ``figure`` draws on an axes (parking scenes) rather than making its own figure.
    params : tuple of Param
        Its parameters besides the vehicle, declared once (see :class:`Param`). A ``vehicle`` param
        brings ``--vehicles-dir`` and the ``vehicles_dir`` column with it.
    results : str
        Its batch result columns: the scalar keys of ``as_dict()`` as ``"name:type ..."`` (types
        ``float`` (the default), ``bool``, ``str``, ``int``; see :func:`ffplan.batch.registry.results_of`).
    command : str or callable, optional
        ``module:function`` of a hand-written command line command (a Typer callback); None:
        generated from ``params``.
    example : str
        The command's epilog (``Example: ffplan NAME ...``).
    batch_command : str or object, optional
        ``module:ATTRIBUTE`` of a hand-written batch :class:`~ffplan.batch.Command` (a vectorised
        one); None: generated from ``params`` and ``results`` with the row-by-row adapter over
        ``planner``.
    """

    name: str
    summary: str
    planner: Any
    result: Any
    figure: Any = None
    batch: str | None = None
    scene: bool = False
    params: tuple[Param, ...] = ()
    results: str = ""
    command: Any = None
    example: str = ""
    batch_command: Any = None
    _built: dict = field(default_factory=dict, init=False, repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        names = [p.name for p in self.params]
        if len(set(names)) != len(names):
            raise ValueError(f"manoeuvre {self.name}: a parameter is declared twice")
        if not self.name.isidentifier():
            raise ValueError(f"manoeuvre {self.name!r}: the name must be a Python identifier (ffplan.NAME)")
        if self.command is None and not self.params:
            raise ValueError(f"manoeuvre {self.name}: give its params (or a hand-written command)")
        if self.batch is not None and self.batch_command is None and not self.results:
            raise ValueError(f"manoeuvre {self.name}: give its batch results (or a hand-written batch_command)")

    @property
    def plan(self) -> Any:
        """The facade function."""
        return resolve(self.planner)

    @property
    def result_type(self) -> type:
        return resolve(self.result)

    def cli_command(self) -> Callable[..., Any]:
        """The command line command: the hand-written one, or one generated from ``params`` (built once)."""
        if self.command is not None:
            return resolve(self.command)
        if "cli" not in self._built:
            from ffplan.cli.generated import build_command

            self._built["cli"] = build_command(self)
        return self._built["cli"]

    def batch_entry(self) -> Any:
        """The batch :class:`~ffplan.batch.Command` (None without ``batch``): hand-written or generated."""
        if self.batch is None:
            return None
        if self.batch_command is not None:
            return resolve(self.batch_command)
        if "batch" not in self._built:
            from ffplan.batch.registry import command_of

            self._built["batch"] = command_of(self)
        return self._built["batch"]

    def plot(self, plan: Any, ax: Any = None) -> Any:
        """Draw ``plan``: a new figure when ``ax`` is None (returned), else its route on ``ax`` (the artists)."""
        if self.scene:
            from ffplan import plotting

            given = ax is not None
            ax = plotting.axes_or_new(ax)
            drawn = resolve(self.figure)(plan, title=repr(plan), ax=ax)
            return drawn if given else ax.figure  # a new figure, as the other manoeuvres' plot() returns
        if ax is None and self.figure is not None:
            return resolve(self.figure)(plan)
        from ffplan.plotting.manoeuvres import plot_route

        if ax is None:
            from ffplan import plotting

            ax = plotting.axes_or_new(None)
            if plan.route is not None:
                plot_route(ax, plan.route, plan.vehicle)
            ax.set_aspect("equal", adjustable="datalim")
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
            ax.set_title(repr(plan))
            return ax.figure
        if plan.route is None:
            return []
        return plot_route(ax, plan.route, plan.vehicle)


#: The manoeuvres by name, in the order of the command line's help and of batch's commands.
MANOEUVRES: dict[str, Manoeuvre] = {}

#: Callbacks ``(event, manoeuvre)`` told of every later registration (``"register"``) and removal (``"unregister"``).
_LISTENERS: list[Callable[[str, Manoeuvre], None]] = []


def subscribe(listener: Callable[[str, Manoeuvre], None]) -> None:
    """Tell ``listener`` of the entries registered or unregistered from now on (the CLI and batch do)."""
    if listener not in _LISTENERS:
        _LISTENERS.append(listener)


def register(manoeuvre: Manoeuvre) -> Manoeuvre:
    """Add ``manoeuvre`` (its name must be new); the command line and batch, if loaded, get it too."""
    if manoeuvre.name in MANOEUVRES:
        raise ValueError(f"manoeuvre {manoeuvre.name!r} is registered twice")
    from ffplan import _LAZY

    if manoeuvre.name in _LAZY:
        raise ValueError(f"manoeuvre {manoeuvre.name!r}: ffplan.{manoeuvre.name} is already a facade name")
    MANOEUVRES[manoeuvre.name] = manoeuvre
    told: list[Callable[[str, Manoeuvre], None]] = []
    try:
        for listener in list(_LISTENERS):
            listener("register", manoeuvre)
            told.append(listener)
    except Exception:  # a name the command line or batch already has: nothing is left registered
        for listener in reversed(told):
            listener("unregister", manoeuvre)
        del MANOEUVRES[manoeuvre.name]
        raise
    return manoeuvre


def unregister(name: str) -> Manoeuvre:
    """Remove the manoeuvre ``name`` from the registry, the command line and batch (a test's clean-up)."""
    manoeuvre = get(name)
    for listener in list(_LISTENERS):
        listener("unregister", manoeuvre)
    del MANOEUVRES[name]
    return manoeuvre


def get(name: str) -> Manoeuvre:
    """The manoeuvre called ``name`` (KeyError naming the known ones otherwise)."""
    try:
        return MANOEUVRES[name]
    except KeyError:
        raise KeyError(f"no manoeuvre {name!r}; known: {', '.join(MANOEUVRES)}") from None


def for_plan(plan: Any) -> Manoeuvre:
    """The manoeuvre whose result type ``plan`` is (by its class's path first, importing nothing)."""
    cls = type(plan)
    path = f"{cls.__module__}:{cls.__qualname__}"
    for manoeuvre in MANOEUVRES.values():
        if manoeuvre.result == path or manoeuvre.result is cls:
            return manoeuvre
    for manoeuvre in MANOEUVRES.values():
        if isinstance(plan, manoeuvre.result_type):
            return manoeuvre
    raise KeyError(f"{cls.__qualname__} is not the plan of a registered manoeuvre")


# The built-in manoeuvres: hand-written commands (their tables and files) and vectorised batch entries.
register(Manoeuvre("park", "reverse parking between two parked cars (paper §4.3, Fig. 8)",
                   "ffplan.api:park", "ffplan.manoeuvres.parking.plans:ParkPlan",
                   "ffplan.plotting.parking:plot_scene", batch="park", scene=True,
                   command="ffplan.cli.parking:park", batch_command="ffplan.batch.commands:PARK",
                   example="Example: ffplan park --vehicle car --gap 6.2 --kerb 0.3 --png park.png"))
register(Manoeuvre("moveoff", "moving off from behind a parked car (paper Fig. 12)",
                   "ffplan.api:moveoff", "ffplan.manoeuvres.parking.plans:MoveOffPlan",
                   "ffplan.plotting.parking:plot_scene", batch="moveoff", scene=True,
                   command="ffplan.cli.parking:moveoff", batch_command="ffplan.batch.commands:MOVEOFF",
                   example="Example: ffplan moveoff --vehicle car --space-ahead 1.8 --png moveoff.png"))
register(Manoeuvre("lanechange", "a lane change at speed (paper §4.4, Fig. 2)",
                   "ffplan.api:lanechange", "ffplan.manoeuvres.lanechange:LaneChangePlan",
                   "ffplan.plotting.manoeuvres:lanechange_figure", batch="lanechange",
                   command="ffplan.cli.manoeuvres:lanechange", batch_command="ffplan.batch.commands:LANECHANGE",
                   example="Example: ffplan lanechange --vehicle car --speed 25 --json"))
register(Manoeuvre("overtake", "passing or overtaking an obstacle (paper §4.4, Fig. 13)",
                   "ffplan.api:overtake", "ffplan.manoeuvres.overtake:OvertakePlan",
                   "ffplan.plotting.manoeuvres:overtake_figure", batch="overtake",
                   command="ffplan.cli.manoeuvres:overtake", batch_command="ffplan.batch.commands:OVERTAKE",
                   example="Example: ffplan overtake --obstacle-length 4.5 --speed 25 --obstacle-speed 20 "
                           "--png overtake.png"))
register(Manoeuvre("shift", "a sideways move in a parking lot (paper §4.4, Fig. 14)",
                   "ffplan.api:shift", "ffplan.manoeuvres.shift:ShiftPlan",
                   "ffplan.plotting.manoeuvres:shift_figure", batch="shift",
                   command="ffplan.cli.manoeuvres:shift", batch_command="ffplan.batch.commands:SHIFT",
                   example="Example: ffplan shift --vehicle car --offset 1.5 --space-ahead 4 --png shift.png"))
register(Manoeuvre("connect", "a path from one configuration to another (paper §2, §3.1-3.2)",
                   "ffplan.api:connect", "ffplan.manoeuvres.connect:ConnectPlan",
                   "ffplan.plotting.manoeuvres:connect_figure", batch="connect",
                   command="ffplan.cli.manoeuvres:connect", batch_command="ffplan.batch.commands:CONNECT",
                   example="Example: ffplan connect --from 0,0,0 --to 12,3,20 --png connect.png"))
register(Manoeuvre("turn", "turning round between two kerbs: a U-turn, a three-point turn or more moves",
                   "ffplan.api:turn", "ffplan.manoeuvres.turn:TurnPlan",
                   "ffplan.plotting.tight:plot_moves", batch="turn", scene=True,
                   command="ffplan.cli.tight:turn", batch_command="ffplan.batch.commands:TURN",
                   example="Example: ffplan turn --vehicle car --road-width 6 --png turn.png"))

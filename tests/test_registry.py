"""The manoeuvre registry is the one declaration: a manoeuvre registered once appears everywhere.

A toy manoeuvre, declared in this file only: a straight drive of ``distance`` metres (forwards,
or in reverse) with ``space_ahead`` metres free beyond the bumper it drives towards. Registered
through :func:`ffplan.manoeuvres.registry.register`, it must be ``ffplan drive`` (options from its
parameters, exit codes 0 / 1 / 2), the batch command ``drive``, ``ffplan.drive`` and
``plan.plot()`` — and be gone from all of them once unregistered.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import pytest

import ffplan as ffplan_pkg  # the fixture `ffplan` runs the command line
from ffplan.manoeuvres import registry
from ffplan.manoeuvres.registry import Manoeuvre, Param
from ffplan.results import PlotMixin
from ffplan.vehicle import Vehicle


@dataclass(frozen=True, repr=False)
class DrivePlan(PlotMixin):
    vehicle: Vehicle
    distance: float
    space_ahead: float
    reverse: bool

    @property
    def spare(self) -> float:
        """Free space left beyond the bumper at the end, m (negative: it hits)."""
        return self.space_ahead - self.distance

    @property
    def feasible(self) -> bool:
        return self.spare >= 0.0

    @property
    def reason(self) -> str:
        return "" if self.feasible else (f"a drive of {self.distance:.2f} m is {-self.spare:.2f} m longer than "
                                         f"the {self.space_ahead:.2f} m free")

    @property
    def route(self):
        from ffplan.route import Leg, Route, Straight

        return Route([Leg(Straight(self.distance), reverse=self.reverse, label="drive")])

    trajectory = None

    def as_dict(self) -> dict[str, object]:
        return {"manoeuvre": "drive", "vehicle": self.vehicle.name, "distance": self.distance,
                "space_ahead": self.space_ahead, "reverse": self.reverse, "spare": self.spare,
                "feasible": self.feasible, "reason": self.reason}

    def __repr__(self) -> str:
        return f"DrivePlan({self.vehicle.name}, {self.distance:.2f} m: {'feasible' if self.feasible else 'infeasible'})"


def plan_drive(vehicle="car", *, distance, space_ahead=5.0, reverse=False):
    if not isinstance(vehicle, Vehicle):
        vehicle = ffplan_pkg.vehicle(vehicle)
    return DrivePlan(vehicle, distance, space_ahead, reverse)


DRIVE = Manoeuvre(
    "drive", "drive straight ahead (or in reverse) into a space", plan_drive, DrivePlan, batch="drive",
    params=(
        Param("distance", "length", required=True, help="Distance to drive, m.", metavar="D"),
        Param("vehicle", "vehicle", default="car", help="Vehicle profile.", flags=("-v",)),
        Param("space_ahead", "distance", default=5.0, help="Free length beyond the bumper, m."),
        Param("reverse", "flag", default=False, help="Drive backwards."),
    ),
    results="manoeuvre:str vehicle:str distance space_ahead reverse:bool spare feasible:bool reason:str",
    example="Example: ffplan drive --distance 3",
)


@pytest.fixture
def drive():
    """The toy manoeuvre, registered for one test (the CLI and batch already loaded), then removed."""
    import ffplan.cli  # noqa: F401  (the command line loaded first: registration must reach it)
    from ffplan.batch import COMMANDS, output_columns

    before = list(output_columns())
    registry.register(DRIVE)
    try:
        yield DRIVE
    finally:
        registry.unregister("drive")
    assert "drive" not in registry.MANOEUVRES and "drive" not in COMMANDS
    assert output_columns() == before


def test_the_toy_is_a_command_with_options_from_its_declaration(drive, ffplan):
    run = ffplan("drive", "--help")
    assert run.code == 0
    for text in ("--distance", "Distance to drive, m.", "--space-ahead", "--reverse", "--vehicle", "-v",
                 "--vehicles-dir", "--png", "--json", "Drive straight ahead", "Example: ffplan drive --distance 3"):
        assert text in run.out, text
    assert "drive" in ffplan("--help").out


def test_the_toy_answers_at_its_limit_and_fails_one_centimetre_past_it(drive, ffplan):
    exact = ffplan("drive", "--distance", "5", "--space-ahead", "5", "--json")
    assert exact.code == 0, exact.err
    data = json.loads(exact.out)
    assert data == plan_drive("car", distance=5.0, space_ahead=5.0).as_dict()
    assert data["spare"] == 0.0
    past = ffplan("drive", "--distance", "5.01", "--space-ahead", "5", "--json")
    assert past.code == 1
    assert past.err_lines == ["ffplan: infeasible: a drive of 5.01 m is 0.01 m longer than the 5.00 m free"]


def test_the_toy_refuses_bad_input_naming_the_option(drive, ffplan):
    for args, option in ((["--distance", "-1"], "--distance"), (["--distance", "2", "--space-ahead", "x"],
                                                                "--space-ahead"),
                         (["--distance", "2", "--vehicle", "nosuch"], "--vehicle"), ([], "--distance")):
        run = ffplan("drive", *args)
        assert run.code == 2, (args, run.err)
        assert len(run.err_lines) == 1 and run.err_lines[0].startswith("ffplan: error:")
        assert option in run.err, (args, run.err)


def test_the_toy_is_a_batch_command_whose_row_is_its_json(drive, ffplan, tmp_path):
    from ffplan.batch import COMMANDS

    assert [o.name for o in COMMANDS["drive"].options] == ["distance", "vehicle", "space_ahead", "reverse",
                                                           "vehicles_dir"]
    (tmp_path / "jobs.jsonl").write_text(
        json.dumps({"command": "drive", "distance": "3", "reverse": "yes", "vehicle": "truck"}) + "\n"
        + json.dumps({"command": "drive", "distance": "6"}) + "\n"
        + json.dumps({"command": "drive", "distance": "0"}) + "\n")
    run = ffplan("batch", "jobs.jsonl", "--format", "jsonl")
    rows = [json.loads(line) for line in run.out.splitlines()]
    assert [r["status"] for r in rows] == ["ok", "infeasible", "error"]
    single = json.loads(ffplan("drive", "--distance", "3", "--reverse", "--vehicle", "truck", "--json").out)
    assert {k: rows[0][k] for k in single} == single
    assert "column 'distance'" in rows[2]["error"]


def test_the_toy_is_a_facade_function_and_plots(drive, ffplan, tmp_path):
    import matplotlib.figure

    assert ffplan_pkg.drive is plan_drive
    assert "drive" in dir(ffplan_pkg)
    plan = ffplan_pkg.drive("robot", distance=1.5)
    figure = plan.plot()
    assert isinstance(figure, matplotlib.figure.Figure)
    assert plan.plot(ax=figure.axes[0])  # the route drawn on given axes: its artists
    run = ffplan("drive", "--distance", "2", "--png", "drive.png", "--csv", "drive.csv")
    assert run.code == 0, run.err
    assert (tmp_path / "drive.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    header, *samples = (tmp_path / "drive.csv").read_text().splitlines()
    assert header.startswith("leg,gear,s,x,y,heading_deg")
    assert float(samples[-1].split(",")[3]) == pytest.approx(2.0)  # x of the rear axle at the end


def test_unregistered_the_toy_is_gone_everywhere(ffplan):
    from ffplan.batch import COMMANDS

    registry.register(DRIVE)
    registry.unregister("drive")
    assert "drive" not in COMMANDS
    assert ffplan("drive", "--distance", "1").code == 2
    with pytest.raises(AttributeError):
        ffplan_pkg.drive  # noqa: B018


def test_a_declaration_is_checked():
    with pytest.raises(ValueError, match="kind"):
        Param("distance", "metres")
    with pytest.raises(ValueError, match="twice"):
        Manoeuvre("x", "x", plan_drive, DrivePlan, params=(Param("a", "length"), Param("a", "length")))
    with pytest.raises(ValueError, match="results"):
        Manoeuvre("x", "x", plan_drive, DrivePlan, batch="x", params=(Param("a", "length"),))
    with pytest.raises(ValueError, match="registered twice"):
        registry.register(registry.MANOEUVRES["park"])


@pytest.mark.parametrize("name,batch,clash", [("curves", None, "already a command"), ("vehicle", None, "facade"),
                                              ("drive", "xmin", "batch command 'xmin' exists")])
def test_a_name_taken_elsewhere_is_refused_and_nothing_is_left_registered(ffplan, name, batch, clash):
    from ffplan import cli  # noqa: F401  (the command line loaded: it must refuse the name too)
    from ffplan.batch import COMMANDS, output_columns
    from ffplan.cli.app import app

    before = (list(registry.MANOEUVRES), list(COMMANDS), [i.name for i in app.registered_commands], output_columns())
    toy = Manoeuvre(name, "a toy", plan_drive, DrivePlan, batch=batch, params=DRIVE.params, results=DRIVE.results)
    with pytest.raises(ValueError, match=clash):
        registry.register(toy)
    assert before == (list(registry.MANOEUVRES), list(COMMANDS), [i.name for i in app.registered_commands],
                      output_columns())
    assert ffplan("gaps", "--max-moves", "1", "--json").code == 0


# --------------------------------------------------------------------------- the built-in manoeuvres

#: Batch columns whose empty cell is "not given" while the command line shows the default it applies
#: (a park row computes its trajectory figures only when one of them is given).
_APPLIED_LATER = {"speed", "accel", "steer_rate"}


def _click_options(name: str) -> dict[str, object]:
    import typer

    from ffplan.cli.app import app

    info = next(i for i in app.registered_commands if i.name == name)
    commands, groups = app.registered_commands, app.registered_groups
    try:
        app.registered_commands, app.registered_groups = [info], []
        group = typer.main.get_command(app)
    finally:
        app.registered_commands, app.registered_groups = commands, groups
    command = group.commands[name]
    return {next(o for o in p.opts if o.startswith("--")): p for p in command.params
            if any(o.startswith("--") for o in p.opts)}


@pytest.mark.parametrize("name", list(registry.MANOEUVRES))
def test_every_batch_column_of_a_manoeuvre_is_its_commands_option_with_the_same_default(name):
    """The CLI command and the batch command of each registry entry take the same options, alike."""
    import ffplan.cli  # noqa: F401
    from ffplan.batch import COMMANDS

    manoeuvre = registry.MANOEUVRES[name]
    assert COMMANDS[manoeuvre.batch] is manoeuvre.batch_entry()
    options = _click_options(name)
    for column in manoeuvre.batch_entry().options:
        option = options.get("--" + column.name.replace("_", "-"))
        assert option is not None, f"{name}: batch column {column.name} is no option of ffplan {name}"
        assert column.required == option.required, column.name
        default = getattr(option.default, "value", option.default)
        if column.default is not None:
            assert default == column.default, column.name
        elif column.name not in _APPLIED_LATER:
            assert default is None or column.required, column.name


def test_the_commands_and_batch_follow_the_registry_order():
    import ffplan.cli  # noqa: F401
    from ffplan.batch import COMMANDS
    from ffplan.cli.app import app

    names = list(registry.MANOEUVRES)
    assert [n for n in COMMANDS if n in names] == names
    assert list(COMMANDS)[0] == "xmin" and list(COMMANDS)[-1] == "gaps"
    assert [i.name for i in app.registered_commands if i.name in names] == names

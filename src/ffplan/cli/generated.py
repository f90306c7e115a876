"""Command line commands generated from a manoeuvre's declaration (:mod:`ffplan.manoeuvres.registry`).

A manoeuvre registered with its parameters (:class:`~ffplan.manoeuvres.registry.Param`) and no
hand-written command gets ``ffplan NAME`` from :func:`build_command`: one option per parameter
(``--`` + the name with ``_`` written ``-``, its short flags, default, help and metavar), checked
by the rules of its kind (:mod:`ffplan.validation`, as batch checks the same cells), and then
``--vehicles-dir`` (when it takes a vehicle), ``--csv`` (the path samples), ``--png`` and
``--json``. The command calls the facade planner with the parameters as keywords, draws and
writes what was asked, prints the plan's ``as_dict()`` (JSON, or a table of its scalar fields)
and exits 1 with the reason when the plan is infeasible.
"""

from __future__ import annotations

import inspect
import sys
from enum import Enum
from pathlib import Path
from typing import Annotated, Any, Optional

import typer

from ffplan import defaults, validation
from ffplan.cli.options import (
    configuration,
    JsonOpt,
    VehiclesDirOpt,
    _callback,
    curve_enum,
    load_vehicle,
    output_file,
    picture_file,
)
from ffplan.errors import EXIT_INFEASIBLE

__all__ = ["build_command"]

#: The range of :mod:`ffplan.validation` each numeric kind is checked against (batch's, too).
_RANGES = {
    "length": "LENGTH", "distance": "DISTANCE", "coordinate": "COORDINATE", "signed": "SIGNED_LENGTH",
    "angle": "STEER_LIMIT_DEG", "speed": "SPEED", "speed0": "SPEED0", "limit": "ACCEL", "number": "NUMBER",
}


def _parameter(param: Any) -> tuple[Any, Any]:
    """The annotation (``Annotated[type, typer.Option(...)]``) and default of one declared parameter."""
    names = (param.option, *param.flags)
    metavar = param.metavar or ("NAME|FILE" if param.kind == "vehicle" else param.name.upper())
    kind = param.kind
    extra: dict[str, Any] = {}
    if kind in _RANGES:
        range_ = getattr(validation, "STEER_RATE_DEG_S" if kind == "limit" and "steer_rate" in param.name
                         else _RANGES[kind])
        kind_type, extra["callback"] = float, _callback(range_)
    elif kind == "moves":
        kind_type, extra = int, {"min": 1, "max": 99}
    elif kind == "flag":
        kind_type, metavar = bool, None
    elif kind == "curve":
        kind_type = curve_enum(f"{param.name}_choices", last=("auto",) if param.auto else ())
        extra["case_sensitive"] = False
    elif kind == "configuration":
        kind_type, extra["callback"] = str, configuration
    else:  # vehicle: resolved in the command
        kind_type = str
    default = param.default
    if kind == "vehicle" and default is None:
        default = defaults.VEHICLE
    if kind == "curve" and default is not None:
        default = kind_type(default)
    optional = default is None and not param.required and kind != "flag"
    if kind == "flag" and default:  # on unless turned off
        names = (f"{param.option}/--no-{param.option[2:]}", *param.flags)
    annotation = Annotated[Optional[kind_type] if optional else kind_type,  # type: ignore[valid-type]
                           typer.Option(*names, metavar=metavar, help=param.help, **extra)]
    if param.required:
        return annotation, inspect.Parameter.empty
    return annotation, (False if kind == "flag" and default is None else default)


_OUTPUTS = {
    "csv": (Annotated[Optional[Path], typer.Option("--csv", metavar="FILE.csv", callback=output_file, readable=False,
                                                   help="Write the path samples as CSV (every 0.05 m): leg, gear, "
                                                        "s (m), x (m), y (m), heading_deg, curvature (1/m), "
                                                        "steer_deg.")], None),
    "png": (Annotated[Optional[Path], typer.Option("--png", metavar="FILE", callback=picture_file, readable=False,
                                                   help="Draw the manoeuvre: .png, .svg or .pdf.")], None),
    "json": (JsonOpt, False),
}


def build_command(manoeuvre: Any):
    """A Typer callback for ``manoeuvre``, its options generated from ``manoeuvre.params``.

    Parameters
    ----------
    manoeuvre : ffplan.manoeuvres.registry.Manoeuvre
        The declaration; its planner is called as ``planner(**params)`` with the vehicle resolved
        (a :class:`~ffplan.vehicle.Vehicle`) and curves by their canonical names.

    Returns
    -------
    callable
        The command, with ``__signature__`` and ``__annotations__`` that Typer reads.
    """
    params = manoeuvre.params
    reserved = {"vehicles_dir", *_OUTPUTS}
    clash = [p.name for p in params if p.name in reserved]
    if clash:
        raise ValueError(f"manoeuvre {manoeuvre.name}: parameter {clash[0]!r} is one of the generated options")
    vehicles = [p.name for p in params if p.kind == "vehicle"]
    signature: list[inspect.Parameter] = []
    annotations: dict[str, Any] = {}
    extras = {**({"vehicles_dir": (VehiclesDirOpt, None)} if vehicles else {}), **_OUTPUTS}
    for name, (annotation, default) in [*((p.name, _parameter(p)) for p in params), *extras.items()]:
        signature.append(inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=default,
                                           annotation=annotation))
        annotations[name] = annotation

    def command(**options: Any) -> None:
        json, csv, png = options.pop("json"), options.pop("csv"), options.pop("png")
        vehicles_dir = options.pop("vehicles_dir", None)
        for name in vehicles:
            options[name] = load_vehicle(options[name], vehicles_dir, option=f"--{name.replace('_', '-')}")
        for param in params:
            value = options.get(param.name)
            if param.kind == "curve" and isinstance(value, Enum):
                from ffplan.curves import get_curve

                options[param.name] = value.value if value.value == "auto" else get_curve(value.value).name
        plan = manoeuvre.plan(**options)
        _render(manoeuvre, plan, json=json, csv=csv, png=png)

    command.__name__ = command.__qualname__ = manoeuvre.name
    command.__doc__ = manoeuvre.summary[:1].upper() + manoeuvre.summary[1:] + "."
    command.__signature__ = inspect.Signature(signature)  # type: ignore[attr-defined]
    command.__annotations__ = annotations
    return command


def _render(manoeuvre: Any, plan: Any, *, json: bool, csv: Path | None, png: Path | None) -> None:
    """Write the files asked for, print the answer, exit 1 with the reason when infeasible."""
    from ffplan.output import dumps_json, write_csv

    if csv is not None:
        from ffplan.output import ROUTE_COLUMNS, route_columns

        route = getattr(plan, "route", None)
        columns = route_columns(route, plan.vehicle, defaults.PATH_STEP) if route is not None \
            else {k: [] for k in ROUTE_COLUMNS}
        write_csv(columns, csv)
    if png is not None:
        from ffplan import plotting

        plotting.save_figure(manoeuvre.plot(plan), png)
    data = plan.as_dict()
    if json:
        typer.echo(dumps_json(data))
    else:
        from ffplan.output import console, fmt, table

        rows = [[key, fmt(value) if isinstance(value, float) else str(value)]
                for key, value in data.items() if not isinstance(value, (list, tuple, dict))]
        console().print(table(repr(plan), [("quantity", "left"), ("value", "left")], rows))
    if not plan.feasible:
        sys.stderr.write(f"ffplan: infeasible: {plan.reason}\n")
        raise typer.Exit(EXIT_INFEASIBLE)

"""Options shared by the commands, their validation, and vehicle loading.

Every numeric option is checked by a callback, so that a bad value is one line
naming the option and what would be valid (exit 2).
"""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from ffplan.errors import FieldError, OptionError
from ffplan.vehicle import Vehicle, check_distance, check_length, check_steer_deg

__all__ = [
    "CurveName",
    "CurveOrAll",
    "VehicleOpt",
    "VehiclesDirOpt",
    "OffsetOpt",
    "MaxSteerOpt",
    "JsonOpt",
    "positive_length",
    "non_negative_length",
    "finite_length",
    "signed_length",
    "steer_limit",
    "load_vehicle",
    "curve_names",
    "curve_enum",
    "MaxSteerGradientOpt",
    "steer_gradient",
    "sigma_of",
    "output_file",
    "picture_file",
    "PICTURE_SUFFIXES",
]

#: Picture formats, chosen by the file's extension.
PICTURE_SUFFIXES = (".png", ".svg", ".pdf")


def curve_enum(name: str, *, first: tuple[str, ...] = (), last: tuple[str, ...] = ()) -> type[Enum]:
    """A ``str`` Enum of every curve name the registry accepts (canonical names, then aliases), for ``--curve``.

    ``first`` and ``last``: extra choices (``auto``, ``all``) before and after them.
    """
    from ffplan.curves import accepted_names

    members = [*first, *accepted_names(), *last]
    return Enum(name, {m: m for m in members}, type=str)  # type: ignore[return-value]


#: A fitting curve (``triangular`` is the paper's name for ``cosine``); generated from the curve registry.
CurveName = curve_enum("CurveName")
#: A fitting curve, or ``all`` (every curve registered with ``in_all``).
CurveOrAll = curve_enum("CurveOrAll", last=("all",))


def sigma_of(deg_per_m: Optional[float]) -> Optional[float]:
    """``--max-steer-gradient`` in rad/m (None: the default)."""
    import math

    return None if deg_per_m is None else math.radians(deg_per_m)


def curve_names(choice: "Enum | str") -> list[str]:
    """Canonical curve names selected by a ``--curve`` value (``all``: the registry's ``in_all`` curves)."""
    from ffplan.curves import curve_names as registered, get_curve

    value = getattr(choice, "value", choice)
    if value == "all":
        return registered(in_all=True)
    return [get_curve(value).name]


def steer_gradient(value: Optional[float]) -> Optional[float]:
    """Callback: a bound on |dφ/ds| in °/m, positive, or inf for none (None when not given)."""
    if value is None:
        return None
    if not value > 0.0:  # NaN fails too
        raise typer.BadParameter(f"must be a positive number of degrees per metre, or inf for no bound; got {value!r}")
    return value


#: ``--max-steer-gradient``: the bound σ on |dφ/ds| of the ``fitted`` curve.
MaxSteerGradientOpt = Annotated[
    Optional[float],
    typer.Option("--max-steer-gradient", metavar="DEG_PER_M", callback=steer_gradient,
                 help="Bound on the steering gradient |dφ/ds| the fitted curve may use, °/m; inf: none "
                      "(default 30 = the steering-rate limit 30 °/s over the speed limit 1 m/s)."),
]


def positive_length(value: Optional[float]) -> Optional[float]:
    """Callback: a positive, finite length in metres (or None when not given)."""
    if value is None:
        return None
    try:
        return check_length(value, "value")
    except FieldError as exc:
        raise typer.BadParameter(exc.message) from None


def _callback(check):
    def callback(value: Optional[float]) -> Optional[float]:
        if value is None:
            return None
        try:
            return check(value)
        except FieldError as exc:
            raise typer.BadParameter(exc.message) from None

    return callback


#: Callback: a finite length ≥ 0 in metres, up to 10 km (a clearance, a distance).
non_negative_length = _callback(lambda v: check_distance(v, "value"))
#: Callback: a finite length in metres of either sign, up to 10 km in size (a start offset, an advance).
finite_length = _callback(lambda v: check_distance(v, "value", signed=True))
#: Callback: a finite, non-zero length in metres (a sideways move: its sign is the side).
signed_length = _callback(lambda v: check_distance(v, "value", signed=True, zero=False))


def steer_limit(value: Optional[float]) -> Optional[float]:
    """Callback: a steering limit in degrees, strictly between 0 and 90."""
    if value is None:
        return None
    try:
        return check_steer_deg(value, "value")
    except FieldError as exc:
        raise typer.BadParameter(exc.message) from None


def output_file(value: Optional[Path]) -> Optional[Path]:
    """Callback: a file to write: not a directory, in a directory that exists."""
    if value is None:
        return None
    if value.is_dir():
        raise typer.BadParameter(f"'{value}' is a directory; give a file name")
    parent = value.parent if str(value.parent) else Path(".")
    if not parent.is_dir():
        raise typer.BadParameter(f"the directory '{parent}' of '{value}' does not exist")
    return value


def picture_file(value: Optional[Path]) -> Optional[Path]:
    """Callback: a picture to write (.png, .svg or .pdf) in a directory that exists."""
    value = output_file(value)
    if value is not None and value.suffix.lower() not in PICTURE_SUFFIXES:
        raise typer.BadParameter(f"unsupported file type '{value.suffix or value.name}'; use .png, .svg or .pdf")
    return value


VehicleOpt = Annotated[
    str,
    typer.Option(
        "--vehicle",
        "-v",
        metavar="NAME|FILE",
        help="Vehicle profile: a built-in name (car, truck, robot), a name in --vehicles-dir, or a YAML file.",
    ),
]
VehiclesDirOpt = Annotated[
    Optional[Path],
    typer.Option(
        "--vehicles-dir",
        metavar="DIR",
        help="Directory of extra vehicle profiles (<name>.yaml); replaces $FFPLAN_VEHICLES.",
    ),
]
OffsetOpt = Annotated[
    Optional[float],
    typer.Option(
        "--offset",
        "-y",
        metavar="Y",
        callback=positive_length,
        help="Lateral offset Y of the transfer, m (default: the vehicle profile's offset).",
    ),
]
MaxSteerOpt = Annotated[
    Optional[float],
    typer.Option(
        "--max-steer",
        metavar="DEG",
        callback=steer_limit,
        help="Steering limit φmax, degrees, in (0, 90) (default: the vehicle profile's).",
    ),
]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print JSON on stdout instead of a table.")]


def load_vehicle(
    spec: str,
    vehicles_dir: Path | None = None,
    *,
    offset: float | None = None,
    max_steer_deg: float | None = None,
    option: str = "--vehicle",
) -> Vehicle:
    """The vehicle named by ``--vehicle``, with ``--offset`` / ``--max-steer`` applied."""
    from ffplan.profiles import resolve_vehicle

    try:
        vehicle = resolve_vehicle(spec, vehicles_dir)
    except FieldError as exc:
        raise OptionError(option, exc.message) from None
    return vehicle.with_overrides(offset=offset, max_steer_deg=max_steer_deg)

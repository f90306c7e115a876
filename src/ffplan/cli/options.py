"""Options shared by the commands, their validation, and vehicle loading.

Every numeric option is checked by a callback, so that a bad value is one line
naming the option and what would be valid (exit 2).
"""

from __future__ import annotations

import os
from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from ffplan import validation
from ffplan.errors import FieldError, OptionError
from ffplan.vehicle import Vehicle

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
    "vehicles_dir_option",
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
    """Callback: a bound on |dφ/ds| in °/m within :data:`ffplan.validation.STEER_GRADIENT_DEG_M`, or inf (None when not given)."""
    return _callback(validation.STEER_GRADIENT_DEG_M)(value)


#: ``--max-steer-gradient``: the bound σ on |dφ/ds| of the ``fitted`` curve.
MaxSteerGradientOpt = Annotated[
    Optional[float],
    typer.Option("--max-steer-gradient", metavar="DEG_PER_M", callback=steer_gradient,
                 help="Bound on the steering gradient |dφ/ds| the fitted curve may use, °/m; inf: none "
                      "(default 30 = the steering-rate limit 30 °/s over the speed limit 1 m/s)."),
]


def checked_by(check):
    """A typer callback: ``check(value)`` of a given value (None: not given), its FieldError as the option's."""

    def callback(value):
        if value is None:
            return None
        try:
            return check(value)
        except FieldError as exc:
            raise typer.BadParameter(exc.message) from None

    return callback


def _callback(range_):
    """A typer callback checking a number option against a :class:`ffplan.validation.Range` (None: not given)."""
    return checked_by(lambda value: range_.check(value, "value"))


#: Callback: a positive, finite length in metres, 0.1 mm to 10 km (or None when not given).
positive_length = _callback(validation.LENGTH)
#: Callback: a finite length ≥ 0 in metres, up to 10 km (a clearance, a distance).
non_negative_length = _callback(validation.DISTANCE)
#: Callback: a finite length in metres of either sign, up to 10 km in size (a start offset, an advance).
finite_length = _callback(validation.COORDINATE)
#: Callback: a finite, non-zero length in metres (a sideways move: its sign is the side).
signed_length = _callback(validation.SIGNED_LENGTH)
#: Callback: a steering limit in degrees, strictly between 0 and 90 (0.01 to 89.99).
steer_limit = _callback(validation.STEER_LIMIT_DEG)
#: Callback: a finite speed in m/s, ≥ 0 and at most 1000 m/s.
non_negative_speed = _callback(validation.SPEED0)


class _Claims:
    """The files the output options of one command write, so that two options never name the same file."""

    key = "ffplan.outputs"

    @classmethod
    def claim(cls, ctx: Optional[typer.Context], param: Optional[typer.CallbackParam], path: Path) -> None:
        if ctx is None:
            return
        claims: dict[object, str] = ctx.meta.setdefault(cls.key, {})
        option = _option_name(param)
        identity = _identity(path)
        other = claims.get(identity)
        if other is not None and other != option:
            what = "standard output" if identity == "-" else validation.show_path(path)
            raise typer.BadParameter(f"{what} is also given to {other}; each output needs a file of its own")
        claims[identity] = option


def _option_name(param: Optional[typer.CallbackParam]) -> str:
    if param is None:
        return "another option"
    longs = [o for o in getattr(param, "opts", ()) if o.startswith("--")]
    return longs[0] if longs else (param.opts[0] if getattr(param, "opts", None) else str(param.name))


def _identity(path: Path) -> object:
    """The same key for every spelling of one file: '-' for stdout, (device, inode) if it exists, else its real path."""
    if str(path) == "-":
        return "-"
    try:
        st = os.stat(path)
    except OSError:
        return os.path.realpath(path)
    return (st.st_dev, st.st_ino)


def output_file(ctx: typer.Context, param: typer.CallbackParam, value: Optional[Path]) -> Optional[Path]:
    """Callback: a file to write: a name the system allows, not a directory, in a directory that exists,
    and not the file of another output option of the same command."""
    if value is None:
        return None
    if str(value) != "-":
        option = _option_name(param)
        try:
            validation.check_path(value, option)
        except OptionError as exc:
            raise typer.BadParameter(exc.message) from None
        try:
            if value.is_dir():
                raise typer.BadParameter(f"{validation.show_path(value)} is a directory; give a file name")
            parent = value.parent if str(value.parent) else Path(".")
            if not parent.is_dir():
                state = "is not a directory" if parent.exists() else "does not exist"
                raise typer.BadParameter(
                    f"the directory {validation.show_path(parent)} of {validation.show_path(value)} {state}")
        except OSError as exc:
            raise typer.BadParameter(f"{validation.show_path(value)}: {exc.strerror or exc}") from None
    _Claims.claim(ctx, param, value)
    return value


def picture_file(ctx: typer.Context, param: typer.CallbackParam, value: Optional[Path]) -> Optional[Path]:
    """Callback: a picture to write (.png, .svg or .pdf) in a directory that exists."""
    value = output_file(ctx, param, value)
    if value is not None and value.suffix.lower() not in PICTURE_SUFFIXES:
        suffix = validation.quote(value.suffix or value.name)
        raise typer.BadParameter(f"unsupported file type {suffix}; use .png, .svg or .pdf")
    return value


def vehicles_dir_option(value: Optional[str]) -> Optional[Path]:
    """Callback: the ``--vehicles-dir`` directory: a name the system allows (not empty)."""
    if value is None:
        return None
    try:
        return validation.check_path(value, "--vehicles-dir")
    except OptionError as exc:
        raise typer.BadParameter(exc.message) from None


VehicleOpt = Annotated[
    str,
    typer.Option(
        "--vehicle",
        "-v",
        metavar="NAME|FILE",
        help=(
            "Vehicle profile: a built-in name (car, truck, robot), a name in --vehicles-dir, or a file: an ffplan "
            "YAML profile, Autoware vehicle_info.param.yaml, CommonRoad vehicle parameters or MATLAB "
            "vehicleDimensions (a YAML/JSON table or a .m script's literal call), recognised from the content (see 'ffplan vehicles show FILE')."
        ),
    ),
]
VehiclesDirOpt = Annotated[
    Optional[str],
    typer.Option(
        "--vehicles-dir",
        metavar="DIR",
        callback=vehicles_dir_option,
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
        if spec:
            validation.check_path(spec, option)
        vehicle = resolve_vehicle(spec, vehicles_dir)
    except (FieldError, OptionError) as exc:
        if not option.startswith("-"):  # an argument (vehicles show NAME), not an option
            from ffplan.errors import InputError

            raise InputError(f"argument {option}: {exc.message}") from None
        raise OptionError(option, exc.message) from None
    return vehicle.with_overrides(offset=offset, max_steer_deg=max_steer_deg)


def _parse_configuration(value: str):
    from ffplan.manoeuvres.connect import Configuration

    return Configuration.parse(value, "value")


#: Callback of a configuration option (``X,Y,HEADING_DEG[,STEER_DEG]``): the parsed configuration, or None.
configuration = checked_by(_parse_configuration)

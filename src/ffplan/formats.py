"""Vehicle parameter files of other tools, mapped onto an ffplan profile.

Three formats are recognised from their content (never from the file name):

``autoware``
    Autoware's ``vehicle_info.param.yaml``: one node key (usually ``/**``)
    holding ``ros__parameters`` with ``wheel_base``, ``front_overhang``,
    ``rear_overhang``, ``wheel_tread``, ``left_overhang``, ``right_overhang``
    (metres) and ``max_steer_angle`` (**radians**). Mapped as
    L = wheel_base, TF = front_overhang, TB = rear_overhang,
    W = left_overhang + wheel_tread + right_overhang, track = wheel_tread,
    φmax = max_steer_angle in degrees. Other keys (wheel_radius,
    vehicle_height, ...) are ignored.
``commonroad``
    CommonRoad's vehicle parameter YAML (``parameters_vehicle*.yaml`` of the
    CommonRoad vehicle models): ``l`` (length), ``w`` (width), ``a`` and ``b``
    (centre of gravity to the front and to the rear axle), ``steering: max``
    (**radians**); metres. Mapped as L = a + b, W = w, φmax = steering.max.
    CommonRoad has **no overhangs**; ffplan assumes the rest of the length,
    l − (a + b), is split equally: TF = TB = (l − a − b) / 2. The other keys
    (masses, tyres, longitudinal limits, ...) are ignored.
``matlab``
    A MATLAB-style ``vehicleDimensions`` table (Automated Driving Toolbox), as
    YAML or JSON, at the top level or under a ``vehicleDimensions`` key:
    ``Length``, ``Width``, ``Wheelbase``, ``FrontOverhang``, ``RearOverhang``
    (metres; ``WorldUnits``, when given, must be meters). ``Length`` must equal
    FrontOverhang + Wheelbase + RearOverhang within 1 mm. The table holds no
    steering limit: φmax defaults to 40°, the limit of all three vehicles of
    the paper's Table I (override it with ``--max-steer``). ``Height``,
    ``RearAxleRatio`` and the like are ignored.

What a format does not hold gets a stated default: the profile ``name`` from
the file name, the transfer ``offset`` Y = 1.5 × the width (the paper's car:
1.5 × 1.6 m = 2.4 m), the ``description`` saying where the profile came from.
Every mapped field carries a note of where its value came from
(:attr:`Imported.notes`), which ``ffplan vehicles show`` prints.

A field the format defines but the file lacks, or a value of the wrong type or
unit (a steering limit in degrees where the format wants radians), is bad
input: :class:`~ffplan.errors.ProfileError` naming the file and the field as
the format spells it.

This module is pure: a parsed mapping in, an ffplan profile mapping and notes
out (:func:`convert`); :func:`import_vehicle` validates that mapping exactly
as a native profile is validated. YAML is read by :mod:`ffplan.profiles`.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

from ffplan.errors import ProfileError
from ffplan.records import record
from ffplan.validation import quote

__all__ = [
    "FORMATS",
    "DEFAULT_MAX_STEER_DEG",
    "OFFSET_PER_WIDTH",
    "Imported",
    "detect",
    "convert",
    "import_vehicle",
    "profile_text",
]

#: The formats recognised, with the name people know them by.
FORMATS = {
    "autoware": "Autoware vehicle_info.param.yaml",
    "commonroad": "CommonRoad vehicle parameters",
    "matlab": "MATLAB vehicleDimensions",
}
#: φmax given to a format without a steering limit (MATLAB vehicleDimensions), degrees: the paper's Table I limit.
DEFAULT_MAX_STEER_DEG = 40.0
#: The default transfer offset Y is this many widths (the paper's car: 1.5 × 1.6 m = 2.4 m).
OFFSET_PER_WIDTH = 1.5

_AUTOWARE_FIELDS = ("wheel_base", "front_overhang", "rear_overhang", "wheel_tread", "left_overhang",
                    "right_overhang", "max_steer_angle")
_MATLAB_FIELDS = ("Length", "Width", "Wheelbase", "FrontOverhang", "RearOverhang")
_LENGTH_TOLERANCE = 1e-3  # m
_UNSAFE = re.compile(r"[^A-Za-z0-9_.-]+")


@record
class Imported:
    """A foreign vehicle file mapped onto an ffplan profile.

    Attributes
    ----------
    format : str
        A key of :data:`FORMATS` (``autoware``, ``commonroad``, ``matlab``).
    profile : dict
        The ffplan profile fields (name, description, width, front_overhang,
        wheelbase, rear_overhang, max_steer_deg, offset and, where the format
        has it, track), metres and degrees.
    notes : dict
        For each profile field, where its value came from: ``"from X"`` (read),
        ``"default: ..."`` (the format does not hold it) or ``"assumed: ..."``
        (derived under a stated assumption).
    """

    format: str
    profile: dict[str, object]
    notes: dict[str, str]

    @property
    def format_name(self) -> str:
        """The format's name for people (``Autoware vehicle_info.param.yaml``)."""
        return FORMATS[self.format]

    @property
    def defaulted(self) -> list[str]:
        """The profile fields given a default or an assumption, not read from the file."""
        return [k for k, v in self.notes.items() if v.startswith(("default", "assumed"))]

    def as_dict(self) -> dict[str, object]:
        """``format``, ``format_name``, ``notes`` and ``defaulted``, for ``vehicles show --json``."""
        return {"format": self.format, "format_name": self.format_name, "notes": dict(self.notes),
                "defaulted": self.defaulted}


# --------------------------------------------------------------------------- recognition


def _autoware_parameters(data: dict) -> dict | None:
    """The ``ros__parameters`` mapping of an Autoware file, if ``data`` is one."""
    if len(data) != 1:
        return None
    (node,) = data.values()
    if isinstance(node, dict) and "ros__parameters" in node:
        return node["ros__parameters"] if isinstance(node["ros__parameters"], dict) else {}
    return None


def _matlab_table(data: dict) -> dict | None:
    inner = data.get("vehicleDimensions") if len(data) == 1 else None
    table = inner if isinstance(inner, dict) else data
    if any(key in table for key in _MATLAB_FIELDS) or "WorldUnits" in table:
        return table
    return None


def detect(data: object) -> str | None:
    """The format of a parsed file: ``autoware``, ``commonroad``, ``matlab``, or None (an ffplan profile).

    Recognised from the content: Autoware by its ``ros__parameters`` node,
    CommonRoad by ``l`` and ``w`` or a ``steering`` mapping, MATLAB by the
    capitalised vehicleDimensions properties (``Length``, ``Wheelbase``, ...).
    """
    if not isinstance(data, dict) or "name" in data:
        return None
    if _autoware_parameters(data) is not None:
        return "autoware"
    if ("l" in data and "w" in data) or isinstance(data.get("steering"), dict):
        return "commonroad"
    if _matlab_table(data) is not None:
        return "matlab"
    return None


# --------------------------------------------------------------------------- helpers


def _metres(table: dict, key: str, source: str, shown: str | None = None, *, zero: bool = False) -> float:
    """``table[key]`` as a finite number of metres (> 0, or ≥ 0 with ``zero``), else ProfileError naming it."""
    shown = shown or key
    if key not in table:
        raise ProfileError(source, shown, "missing (the format defines it; ffplan needs it)")
    value = table[key]
    number = _read_number(value, source, shown, "a number of metres")
    if not math.isfinite(number) or number < 0.0 or (number == 0.0 and not zero):
        bound = ">= 0" if zero else "> 0"
        raise ProfileError(source, shown, f"must be a finite number of metres {bound}, got {quote(value)}")
    return number


def _read_number(value: object, source: str, shown: str, what: str) -> float:
    """A field as a number by the rules of every profile, option and batch cell (:func:`ffplan.validation.number`)."""
    from ffplan.errors import FieldError
    from ffplan.validation import number

    try:
        return number(value, shown, what)
    except FieldError as exc:
        raise ProfileError(source, shown, exc.message) from None


def _radians(table: dict, key: str, source: str, shown: str) -> float:
    """A steering limit in radians, strictly between 0 and π/2; a value in degrees is named as such."""
    if key not in table:
        raise ProfileError(source, shown, "missing (the format defines it; ffplan needs the steering limit)")
    value = table[key]
    number = _read_number(value, source, shown, "a number of radians")
    if not math.isfinite(number) or not 0.0 < number < math.pi / 2:
        hint = (f" ({number:g} looks like degrees: the format gives radians, e.g. {math.radians(number):.4g})"
                if math.isfinite(number) and 1.0 < number < 90.0 else "")
        raise ProfileError(source, shown, f"must be a steering limit in radians, between 0 and pi/2 "
                                          f"(exclusive), got {quote(value)}{hint}")
    return number


def _default_name(source: str | Path) -> str:
    stem = Path(str(source)).name
    for suffix in (".yaml", ".yml", ".json"):
        if stem.lower().endswith(suffix):
            stem = stem[: -len(suffix)]
            break
    name = _UNSAFE.sub("_", stem).lstrip("_.-")
    return name or "imported"


# --------------------------------------------------------------------------- the formats


def _autoware(data: dict, source: str) -> tuple[dict[str, object], dict[str, str]]:
    (node_key,) = data.keys()
    params = _autoware_parameters(data) or {}
    where = f"{node_key}.ros__parameters."
    L = _metres(params, "wheel_base", source, where + "wheel_base")
    tf = _metres(params, "front_overhang", source, where + "front_overhang")
    tb = _metres(params, "rear_overhang", source, where + "rear_overhang")
    tread = _metres(params, "wheel_tread", source, where + "wheel_tread")
    left = _metres(params, "left_overhang", source, where + "left_overhang", zero=True)
    right = _metres(params, "right_overhang", source, where + "right_overhang", zero=True)
    steer = _radians(params, "max_steer_angle", source, where + "max_steer_angle")
    width = left + tread + right
    profile = {"wheelbase": L, "front_overhang": tf, "rear_overhang": tb, "width": width, "track": tread,
               "max_steer_deg": math.degrees(steer)}
    notes = {
        "wheelbase": "from wheel_base",
        "front_overhang": "from front_overhang",
        "rear_overhang": "from rear_overhang",
        "width": "from left_overhang + wheel_tread + right_overhang",
        "track": "from wheel_tread (between the wheel centres)",
        "max_steer_deg": "from max_steer_angle (radians → degrees)",
    }
    return profile, notes


def _commonroad(data: dict, source: str) -> tuple[dict[str, object], dict[str, str]]:
    length = _metres(data, "l", source)
    width = _metres(data, "w", source)
    a = _metres(data, "a", source)
    b = _metres(data, "b", source)
    steering = data.get("steering")
    if steering is None:
        raise ProfileError(source, "steering.max", "missing (the format defines it; ffplan needs the steering limit)")
    if not isinstance(steering, dict):
        raise ProfileError(source, "steering", f"must be a mapping with min, max, ... (radians), got {quote(steering)}")
    steer = _radians(steering, "max", source, "steering.max")
    rest = length - (a + b)
    if rest <= 0.0:
        raise ProfileError(source, "l", f"{length:g} m must exceed the wheelbase a + b = {a + b:g} m "
                                        "(ffplan places the overhangs in l - (a + b))")
    overhang = 0.5 * rest
    profile = {"wheelbase": a + b, "front_overhang": overhang, "rear_overhang": overhang, "width": width,
               "max_steer_deg": math.degrees(steer)}
    notes = {
        "wheelbase": "from a + b (centre of gravity to the front and to the rear axle)",
        "front_overhang": "assumed: (l - a - b) / 2, CommonRoad has no overhangs; the rest of the length split equally",
        "rear_overhang": "assumed: (l - a - b) / 2, as the front overhang",
        "width": "from w",
        "max_steer_deg": "from steering.max (radians → degrees)",
    }
    return profile, notes


def _matlab(data: dict, source: str) -> tuple[dict[str, object], dict[str, str]]:
    table = _matlab_table(data) or {}
    prefix = "vehicleDimensions." if table is not data else ""
    units = table.get("WorldUnits")
    if units is not None and (not isinstance(units, str) or units.strip().lower() not in ("meters", "metres", "m")):
        raise ProfileError(source, prefix + "WorldUnits", f"must be 'meters' (ffplan plans in metres), got {quote(units)}")
    length = _metres(table, "Length", source, prefix + "Length")
    width = _metres(table, "Width", source, prefix + "Width")
    L = _metres(table, "Wheelbase", source, prefix + "Wheelbase")
    tf = _metres(table, "FrontOverhang", source, prefix + "FrontOverhang")
    tb = _metres(table, "RearOverhang", source, prefix + "RearOverhang")
    if abs(length - (tf + L + tb)) > _LENGTH_TOLERANCE:
        raise ProfileError(source, prefix + "Length", f"{length:g} m does not equal FrontOverhang + Wheelbase + "
                                                      f"RearOverhang = {tf + L + tb:g} m (tolerance 1 mm)")
    profile = {"wheelbase": L, "front_overhang": tf, "rear_overhang": tb, "width": width,
               "max_steer_deg": DEFAULT_MAX_STEER_DEG}
    notes = {
        "wheelbase": "from Wheelbase",
        "front_overhang": "from FrontOverhang",
        "rear_overhang": "from RearOverhang",
        "width": "from Width",
        "max_steer_deg": f"default: {DEFAULT_MAX_STEER_DEG:g}°, the paper's Table I limit (vehicleDimensions "
                         "holds no steering limit; set it with --max-steer)",
    }
    return profile, notes


_CONVERTERS = {"autoware": _autoware, "commonroad": _commonroad, "matlab": _matlab}


def convert(data: object, source: str | Path, *, name: str | None = None, name_note: str | None = None) -> Imported:
    """Map a parsed foreign vehicle file onto an ffplan profile mapping.

    Parameters
    ----------
    data : object
        The parsed file (a mapping) in one of :data:`FORMATS`.
    source : str or Path
        The file, for messages and the default name.
    name : str, optional
        The profile name; by default the file name without its extension.
    name_note : str, optional
        Where ``name`` came from, for :attr:`Imported.notes` (default: the --name option).

    Returns
    -------
    Imported

    Raises
    ------
    ProfileError
        When ``data`` is in no known format, or lacks a field its format
        defines, or holds a value of the wrong type or unit.
    """
    source = str(source)
    kind = detect(data)
    if kind is None:
        raise ProfileError(source, None, "is neither an ffplan profile nor a vehicle file of "
                                         + ", ".join(FORMATS.values()))
    assert isinstance(data, dict)
    profile, notes = _CONVERTERS[kind](data, source)
    # Sums and conversions to 12 decimals (1.896, not 1.8959999999999997): far below any tolerance.
    profile = {k: round(float(v), 12) for k, v in profile.items()}  # type: ignore[arg-type]
    width = float(profile["width"])  # type: ignore[arg-type]
    full = {
        "name": name if name is not None else _default_name(source),
        "description": f"Imported from {FORMATS[kind]} ({Path(source).name})",
        **profile,
        "offset": OFFSET_PER_WIDTH * width,
    }
    notes = {
        "name": (name_note or "from the --name option") if name is not None else "default: from the file name",
        "description": "default: where it was imported from",
        **notes,
        "offset": f"default: {OFFSET_PER_WIDTH:g} × the width (the paper's car: 1.5 × 1.6 m = 2.4 m)",
    }
    if "track" not in profile:
        notes["track"] = "default: the width (not in the format)"
    return Imported(kind, full, notes)


def import_vehicle(data: object, source: str | Path, *, name: str | None = None,
                   name_note: str | None = None):  # -> (Vehicle, Imported)
    """The :class:`~ffplan.vehicle.Vehicle` of a foreign vehicle file and its :class:`Imported` record.

    The mapped profile is validated by :func:`ffplan.profiles.vehicle_from_mapping`,
    exactly as a native profile; a problem is a ProfileError naming ``source``.
    """
    from ffplan.profiles import vehicle_from_mapping

    imported = convert(data, source, name=name, name_note=name_note)
    try:
        return vehicle_from_mapping(imported.profile, source), imported
    except ProfileError as exc:
        note = imported.notes.get(exc.field or "")
        if note is None:
            raise
        raise ProfileError(source, exc.field, f"{exc.message} (the profile's {exc.field}, {note})") from None


def _number(value: float) -> str:
    return repr(float(value))


def profile_text(vehicle, imported: Imported | None = None, source: str | Path | None = None) -> str:
    """An ffplan profile (YAML) for ``vehicle`` that loads back to the same Vehicle.

    Numbers are written with ``repr`` (exact round trip), the name plainly or, where YAML would read
    the plain word as something else (``yes``, ``null``, ``0x10``, ``2001-01-01``), in quotes
    (:func:`ffplan.profiles.yaml_text`); each field is followed by a comment saying where its value came from when ``imported``
    is given.
    """
    from ffplan.profiles import yaml_text

    notes = imported.notes if imported is not None else {}

    def line(key: str, value: str) -> str:
        note = notes.get(key)
        return f"{key}: {value}" + (f"  # {note}" if note else "")

    head = []
    if imported is not None:
        head.append(f"# An ffplan vehicle profile, imported from {imported.format_name}"
                    + (f": {source}" if source is not None else ""))
        head.append("# Lengths in metres, the steering limit in degrees.")
    lines = [
        *head,
        line("name", yaml_text(vehicle.name)),
        line("description", json.dumps(vehicle.description, ensure_ascii=True)),
        line("width", _number(vehicle.width)),
        line("front_overhang", _number(vehicle.front_overhang)),
        line("wheelbase", _number(vehicle.wheelbase)),
        line("rear_overhang", _number(vehicle.rear_overhang)),
        f"length: {_number(vehicle.length)}  # TL = front_overhang + wheelbase + rear_overhang",
        line("max_steer_deg", _number(vehicle.max_steer_deg)),
        line("offset", _number(vehicle.offset)),
    ]
    if vehicle.track is not None:
        lines.append(line("track", _number(vehicle.track)))
    return "\n".join(lines) + "\n"

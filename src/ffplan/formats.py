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
    ``RearAxleRatio`` and the like are ignored. A MATLAB *script* that builds
    the vehicle with a literal ``vehicleDimensions(...)`` call is read as that
    table (:func:`matlab_script`: read, never run), with MATLAB's defaults.

A length over :data:`MAX_LENGTH` (100 m) is no road vehicle's and is refused,
with a hint where it looks like millimetres (a 2790 m wheelbase). A CommonRoad
``trailer`` is not planned (one rigid body: the tractor) and is reported as
ignored (:attr:`Imported.ignored`), not dropped silently.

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
#: The longest length, m, of a vehicle file of another tool: they describe road vehicles (a rigid truck is
#: about 12 m; the longest road trains, several bodies, about 50 m). Longer is a unit mistake, not a vehicle.
MAX_LENGTH = 100.0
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
    ignored : tuple of (str, str)
        Parts of the file that describe the vehicle but are not planned, and why (a CommonRoad
        ``trailer``): ``vehicles show`` reports them rather than dropping them silently.
    """

    format: str
    profile: dict[str, object]
    notes: dict[str, str]
    ignored: tuple[tuple[str, str], ...] = ()

    @property
    def format_name(self) -> str:
        """The format's name for people (``Autoware vehicle_info.param.yaml``)."""
        return FORMATS[self.format]

    @property
    def defaulted(self) -> list[str]:
        """The profile fields given a default or an assumption, not read from the file."""
        return [k for k, v in self.notes.items() if v.startswith(("default", "assumed"))]

    def as_dict(self) -> dict[str, object]:
        """``format``, ``format_name``, ``notes``, ``defaulted`` and ``ignored``, for ``vehicles show --json``."""
        return {"format": self.format, "format_name": self.format_name, "notes": dict(self.notes),
                "defaulted": self.defaulted, "ignored": dict(self.ignored)}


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


# --------------------------------------------------------------------------- MATLAB scripts

#: vehicleDimensions' properties (MATLAB matches their names without regard to case).
_MATLAB_PROPERTIES = ("Length", "Width", "Height", "FrontOverhang", "RearOverhang", "Wheelbase", "WorldUnits")
#: What MATLAB's vehicleDimensions gives a property the call does not set (its default passenger car).
MATLAB_DEFAULTS = {"Length": 4.7, "Width": 1.8, "Height": 1.4, "FrontOverhang": 0.9, "RearOverhang": 1.0,
                   "WorldUnits": "meters"}
_CALL_RE = re.compile(r"\bvehicleDimensions\b(\s*\()?")
_NUMBER_RE = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?")
_NAME_VALUE_RE = re.compile(r"([A-Za-z]\w*)\s*=(?!=)")


class MatlabScript(dict):
    """A MATLAB script's ``vehicleDimensions(...)`` call read as a table: ``{"vehicleDimensions": {...}}``.

    ``notes``: for each property, where its value came from (``'Wheelbase', 2.8 on line 3``, MATLAB's
    default, or derived as vehicleDimensions derives it).
    """

    def __init__(self, table: dict[str, object], notes: dict[str, str]) -> None:
        super().__init__(vehicleDimensions=table)
        self.notes = notes


def _code_lines(text: str) -> list[str]:
    """The script's lines without comments (``%``, ``%{ ... %}``) and with ``...`` continuations cut, strings kept."""
    lines, block = [], 0
    for raw in text.splitlines():
        stripped = raw.strip()
        if stripped == "%{":
            block += 1
            lines.append("")
            continue
        if block:
            block -= stripped == "%}"
            lines.append("")
            continue
        out, i, previous = [], 0, ""
        while i < len(raw):
            char = raw[i]
            if char == '"' or (char == "'" and (not previous or previous in "=(,[{;+-*/ \t")):
                end = i + 1
                while end < len(raw):
                    if raw[end] == char:
                        if end + 1 < len(raw) and raw[end + 1] == char:  # '' inside '...': one quote
                            end += 2
                            continue
                        break
                    end += 1
                out.append(raw[i:end + 1])
                i, previous = end + 1, char
                continue
            if char == "%" or raw.startswith("...", i):
                break
            out.append(char)
            if not char.isspace():
                previous = char
            i += 1
        lines.append("".join(out))
    return lines


def _literal(token: str):
    """A literal number or text of MATLAB source, or None when ``token`` is anything else (a name, an expression)."""
    token = token.strip()
    if _NUMBER_RE.fullmatch(token):
        return float(token)
    if len(token) >= 2 and token[0] == token[-1] and token[0] in "'\"":
        return token[1:-1].replace(token[0] * 2, token[0])
    return None


def _split_arguments(text: str, start: int) -> tuple[list[str], int]:
    """The comma-separated arguments of the call whose '(' is at ``start - 1``, and the index after its ')'."""
    args, depth, current, i = [], 0, [], start
    last = ""  # the last character of the argument so far that is not a blank ("": none yet)
    while i < len(text):
        char = text[i]
        if char in "'\"" and (char == '"' or last in ("", "=", "(", ",")):  # else ' is MATLAB's transpose
            end = text.find(char, i + 1)
            while end != -1 and text[end + 1:end + 2] == char:
                end = text.find(char, end + 2)
            end = len(text) - 1 if end == -1 else end
            current.append(text[i:end + 1])
            i, last = end + 1, char
            continue
        if char in "([{":
            depth += 1
        elif char in ")]}":
            if depth == 0:
                if "".join(current).strip():
                    args.append("".join(current))
                return args, i + 1
            depth -= 1
        elif char == "," and depth == 0:
            args.append("".join(current))
            current, last = [], ""
            i += 1
            continue
        current.append(char)
        if not char.isspace():
            last = char
        i += 1
    return args, -1


def matlab_script(text: str, source: str | Path) -> MatlabScript | None:
    """The ``vehicleDimensions(...)`` call of a MATLAB script, read as a table; None when it has none.

    Read, never run: the call's literal arguments — three leading numbers (length, width, height), then
    name-value pairs (``'Wheelbase', 2.8`` or ``Wheelbase=2.8``), names in any case — and assignments of
    literal values to the variable it is assigned to (``dims.RearOverhang = 1.0;``). A property the script
    does not set gets MATLAB's default (:data:`MATLAB_DEFAULTS`), the wheelbase being derived as
    vehicleDimensions derives it, Length − FrontOverhang − RearOverhang (or, given the wheelbase and not the
    length, the length from it). Anything else in the call — a variable, an expression — is bad input
    naming it, the line and what would be read.

    Raises
    ------
    ProfileError
        For a call that is not of literals, a second call, an unknown or repeated property.
    """
    if "vehicleDimensions" not in text:
        return None
    source = str(source)
    lines = _code_lines(text)
    code = "\n".join(lines)
    calls = list(_CALL_RE.finditer(code))
    if not calls:
        return None
    line_of = lambda index: code.count("\n", 0, index) + 1  # noqa: E731
    if len(calls) > 1:
        raise ProfileError(source, None, f"holds {len(calls)} vehicleDimensions(...) calls (lines "
                                         f"{', '.join(str(line_of(c.start())) for c in calls[:5])}); ffplan reads "
                                         "a script with one")
    call = calls[0]
    line = line_of(call.start())
    args, end = _split_arguments(code, call.end()) if call.group(1) else ([], call.end())  # no (): no arguments
    if end < 0:
        raise ProfileError(source, None, f"line {line}: the vehicleDimensions( call has no closing ')'")
    where = f"vehicleDimensions(...) on line {line}"
    canonical = {name.lower(): name for name in _MATLAB_PROPERTIES}
    given: dict[str, object] = {}
    said: dict[str, str] = {}

    def put(name: str, value: object, how: str) -> None:
        key = canonical.get(name.lower())
        if key is None:
            raise ProfileError(source, name[:60], f"unknown property of vehicleDimensions ({where}); its properties "
                                                  f"are {', '.join(_MATLAB_PROPERTIES)}")
        if key in given:
            raise ProfileError(source, key, f"given twice ({where} and after it); give it once")
        given[key] = value
        said[key] = how

    def not_literal(number: int, token: str) -> ProfileError:
        return ProfileError(source, None, f"argument {number} of {where}, {quote(token.strip())}, is not a literal "
                                          "number or text: ffplan reads the call's literal values and never runs "
                                          "the script; write the value itself")

    values = [(_NAME_VALUE_RE.match(a.strip()), a) for a in args]
    positional = 0
    while positional < len(values) and values[positional][0] is None \
            and isinstance(_literal(values[positional][1]), float):
        positional += 1
    if positional not in (0, 3):
        raise ProfileError(source, None, f"{where} starts with {positional} number{'s' if positional != 1 else ''}; "
                                         "vehicleDimensions takes three (length, width, height) or none before "
                                         "its name-value pairs")
    for number, name in zip(range(positional), ("Length", "Width", "Height")):
        put(name, _literal(values[number][1]), f"the call's argument {number + 1}, {values[number][1].strip()} "
                                               f"(line {line})")
    i = positional
    while i < len(values):
        match, token = values[i]
        if match is not None:  # Name=Value (R2021a syntax)
            value = _literal(token.strip()[match.end():])
            if value is None:
                raise not_literal(i + 1, token)
            put(match.group(1), value, f"{token.strip()} (line {line})")
            i += 1
            continue
        name = _literal(token)
        if not isinstance(name, str):
            raise not_literal(i + 1, token)
        if i + 1 >= len(values):
            raise ProfileError(source, name[:60], f"{where} gives the name {quote(name)} without a value")
        value = _literal(values[i + 1][1])
        if value is None:
            raise not_literal(i + 2, values[i + 1][1])
        put(name, value, f"{token.strip()}, {values[i + 1][1].strip()} (line {line})")
        i += 2
    assigned = re.match(r"\s*([A-Za-z]\w*)\s*=\s*$", code[code.rfind("\n", 0, call.start()) + 1:call.start()])
    if assigned is not None:
        variable = assigned.group(1)
        for number, text_line in enumerate(lines[line:], start=line + 1):
            for prop, rhs in re.findall(rf"\b{re.escape(variable)}\s*\.\s*([A-Za-z]\w*)\s*=(?!=)\s*([^;,]*)",
                                        text_line):
                value = _literal(rhs)
                if value is None:
                    raise ProfileError(source, prop[:60], f"{variable}.{prop} = {quote(rhs.strip())} on line {number} "
                                                          "is not a literal number or text: ffplan reads literal "
                                                          "values and never runs the script")
                put(prop, value, f"{variable}.{prop} = {rhs.strip()} (line {number})")
    table: dict[str, object] = {}
    notes: dict[str, str] = {}
    for name in ("Length", "Width", "FrontOverhang", "RearOverhang", "WorldUnits"):
        if name in given:
            table[name], notes[name] = given[name], f"from {said[name]}"
        elif name == "Length" and "Wheelbase" in given:
            continue
        else:
            table[name] = MATLAB_DEFAULTS[name]
            notes[name] = f"default: {MATLAB_DEFAULTS[name]:g} m, MATLAB's vehicleDimensions default (not set)" \
                if name != "WorldUnits" else "default: meters"
    overhangs = float(table["FrontOverhang"]) + float(table["RearOverhang"])  # type: ignore[arg-type]
    if "Wheelbase" in given:
        table["Wheelbase"], notes["Wheelbase"] = given["Wheelbase"], f"from {said['Wheelbase']}"
        if "Length" not in table and isinstance(given["Wheelbase"], float):
            table["Length"] = given["Wheelbase"] + overhangs
            notes["Length"] = "derived: FrontOverhang + Wheelbase + RearOverhang"
    elif isinstance(table["Length"], float):
        table["Wheelbase"] = table["Length"] - overhangs
        notes["Wheelbase"] = "derived: Length - FrontOverhang - RearOverhang, as vehicleDimensions derives it"
    if "Length" not in table:
        table["Length"] = given.get("Length")
    return MatlabScript(table, notes)


# --------------------------------------------------------------------------- helpers


def _metres(table: dict, key: str, source: str, shown: str | None = None, *, zero: bool = False) -> float:
    """``table[key]`` as a finite number of metres (> 0, or ≥ 0 with ``zero``), else ProfileError naming it.

    A length over :data:`MAX_LENGTH` is no road vehicle's: refused, and where it is a plausible length in
    millimetres (or centimetres) the message says so, as a steering limit in degrees is named.
    """
    shown = shown or key
    if key not in table:
        raise ProfileError(source, shown, "missing (the format defines it; ffplan needs it)")
    value = table[key]
    number = _read_number(value, source, shown, "a number of metres")
    if not math.isfinite(number) or number < 0.0 or (number == 0.0 and not zero):
        bound = ">= 0" if zero else "> 0"
        raise ProfileError(source, shown, f"must be a finite number of metres {bound}, got {quote(value)}")
    if number > MAX_LENGTH:
        raise ProfileError(source, shown, f"must be a length of a road vehicle, at most {MAX_LENGTH:g} m, got "
                                          f"{quote(value)}{_unit_hint(number)}")
    return number


def _unit_hint(number: float) -> str:
    """`` (2790 looks like millimetres: ...)`` for a length too long in metres but plausible in a smaller unit."""
    if not 100.0 < number <= 1000.0 * MAX_LENGTH:
        return ""
    if number >= 1000.0:
        return f" ({number:g} looks like millimetres: the format gives metres, e.g. {number / 1000:.4g})"
    return (f" ({number:g} looks like centimetres or millimetres: the format gives metres, e.g. "
            f"{number / 100:.4g} or {number / 1000:.4g})")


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
    for suffix in (".yaml", ".yml", ".json", ".m"):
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
    script = data if isinstance(data, MatlabScript) else None
    prefix = "vehicleDimensions." if table is not data and script is None else ""
    units = table.get("WorldUnits")
    if units is not None and (not isinstance(units, str) or units.strip().lower() not in ("meters", "metres", "m")):
        raise ProfileError(source, prefix + "WorldUnits", f"must be 'meters' (ffplan plans in metres; convert the "
                                                          f"lengths to metres), got {quote(units)}")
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
    if script is not None:  # where each value of the script came from: the call, an assignment, MATLAB's default
        for field, name in (("wheelbase", "Wheelbase"), ("front_overhang", "FrontOverhang"),
                            ("rear_overhang", "RearOverhang"), ("width", "Width")):
            notes[field] = script.notes[name]
    return profile, notes


_CONVERTERS = {"autoware": _autoware, "commonroad": _commonroad, "matlab": _matlab}


def _ignored(kind: str, data: dict) -> tuple[tuple[str, str], ...]:
    """The parts of a file that describe the vehicle but are not planned, each with why (see :class:`Imported`)."""
    if kind != "commonroad" or "trailer" not in data:
        return ()
    trailer = data["trailer"]
    sizes = []
    if isinstance(trailer, dict):
        for key in ("l", "w", "l_hitch", "l_total", "l_wb"):
            value = trailer.get(key)
            if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value):
                sizes.append(f"{key} {value:g} m")
    what = f"a trailer ({', '.join(sizes)})" if sizes else "a trailer"
    return (("trailer", f"{what}: not planned; ffplan plans one rigid body, here the tractor alone (l, w, a, b), "
                        "and does not check the trailer's sweep"),)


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
    return Imported(kind, full, notes, _ignored(kind, data))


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
        head.extend(f"# Ignored: {part}: {why}" for part, why in imported.ignored)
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

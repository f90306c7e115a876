"""One place for what ffplan accepts as a number, the range of every quantity, and how values are quoted.

Profiles (YAML), command-line options and batch cells all read their numbers
through :func:`number` and check them against one of the :class:`Range`
objects below, so that the three agree on what a number is and on what is
valid. The ranges are physical: outside them an answer would be meaningless or
would lose all precision, and inside them the core computes without a floating
point warning. docs/limits.md lists them.

What a person means by a number
-------------------------------
* an ``int`` or ``float`` (a bool is not a number);
* text written as a decimal number, as Python's ``float`` (and so the
  command line) reads it: ``6``, ``-2.5``, ``2.4e0``, ``1E3``, ``.5``, with
  surrounding blanks; ``inf``/``nan`` are read (and then refused wherever a
  finite value is needed). YAML 1.1 reads ``2.4e0`` as text: a profile
  accepts it all the same;
* at most :data:`MAX_DIGITS` characters of text, and integers of at most
  :data:`MAX_DIGITS` digits: longer ones are refused *before* any conversion,
  so no ``OverflowError`` or "Exceeds the limit (4300 digits)" can arise.

Messages that quote a value bound it to :data:`QUOTE_LIMIT` characters (with
an ellipsis) and escape control characters (:func:`quote`, :func:`show_path`).
"""

from __future__ import annotations

import math
import os
import re
from numbers import Integral, Real
from pathlib import Path

from ffplan.errors import FieldError, OptionError
from ffplan.records import record

__all__ = [
    "MAX_DIGITS",
    "QUOTE_LIMIT",
    "Range",
    "LENGTH",
    "DISTANCE",
    "COORDINATE",
    "SIGNED_LENGTH",
    "SPEED",
    "SPEED0",
    "ACCEL",
    "LAT_ACCEL",
    "STEER_RATE_DEG_S",
    "STEER_LIMIT_DEG",
    "STEER_DEG",
    "HEADING_DEG",
    "NUMBER",
    "escape",
    "quote",
    "show_path",
    "number",
    "check",
    "check_path",
]

#: Longest text (or integer, in digits) read as a number.
MAX_DIGITS = 100
#: Longest quotation of a value in a message, characters (an ellipsis marks the cut).
QUOTE_LIMIT = 60
#: Longest quotation of a path in a message, characters.
PATH_QUOTE_LIMIT = 80

_CONTROL_RE = re.compile(r"[\x00-\x1f\x7f-\x9f\u2028\u2029\u202a-\u202e\u2066-\u2069]")


def escape(text: str) -> str:
    """``text`` with control characters (terminal escapes, newlines, bidi overrides) written as ``\\xNN``/``\\uNNNN``."""

    def code(match: re.Match[str]) -> str:
        value = ord(match.group())
        return f"\\x{value:02x}" if value < 0x100 else f"\\u{value:04x}"

    return _CONTROL_RE.sub(code, text)


def _cut(text: str, limit: int, keep_tail: int = 0) -> str:
    if len(text) <= limit:
        return text
    if keep_tail:
        return text[: limit - keep_tail - 1] + "…" + text[-keep_tail:]
    return text[: limit - 1] + "…"


def quote(value: object, limit: int = QUOTE_LIMIT) -> str:
    """A short, printable quotation of ``value`` for a message: ``'abc'``, ``12.5``, ``a list of 3 items``.

    Text and numbers longer than ``limit`` characters are cut with an ellipsis;
    control characters are escaped; containers are described, not printed.
    """
    if isinstance(value, (list, tuple, set, frozenset)):
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}"
    if isinstance(value, dict):
        return f"a mapping of {len(value)} key{'s' if len(value) != 1 else ''}"
    if isinstance(value, str):
        return "'" + _cut(escape(value[: 4 * limit]), limit) + "'"
    if isinstance(value, bool) or value is None:
        return repr(value)
    if isinstance(value, Integral):
        if abs(int(value)).bit_length() > 4 * limit:  # str() of a huge int is slow and may raise
            return f"an integer of about {int(abs(int(value)).bit_length() * 0.30103)} digits"
        return _cut(str(int(value)), limit)
    if isinstance(value, Real):
        return _cut(repr(float(value)), limit)
    return escape(_cut(type(value).__name__, limit))


def show_path(path: object, limit: int = PATH_QUOTE_LIMIT) -> str:
    """A path for a message: quoted, control characters escaped, the middle cut when longer than ``limit``."""
    text = os.fsdecode(path) if isinstance(path, (str, bytes, os.PathLike)) else str(path)
    return "'" + _cut(escape(text), limit, keep_tail=limit // 2) + "'"


def number(value: object, name: str, what: str = "a number") -> float:
    """``value`` as a float, when it is what a person means by a number (see the module docstring).

    Parameters
    ----------
    value : int, float or str
    name : str
        The field or option named in the error.
    what : str
        What was expected, for the error ("a number of metres").

    Raises
    ------
    FieldError
        For a bool, a container, text that is not a decimal number, or a number longer than
        :data:`MAX_DIGITS` characters.
    """
    if isinstance(value, bool) or value is None:
        raise FieldError(name, f"must be {what}, got {quote(value)}")
    if isinstance(value, Integral):
        as_int = int(value)
        if abs(as_int).bit_length() > MAX_DIGITS * 3.32:  # ~MAX_DIGITS decimal digits, checked without str()
            raise FieldError(name, f"must be {what} of at most {MAX_DIGITS} digits, got {quote(value)}")
        return float(as_int)
    if isinstance(value, Real):
        return float(value)
    if isinstance(value, str):
        text = value.strip()
        if len(text) > MAX_DIGITS:
            raise FieldError(name, f"must be {what} of at most {MAX_DIGITS} characters, got {quote(value)}")
        try:
            return float(text)
        except ValueError:
            raise FieldError(name, f"must be {what}, got {quote(value)}") from None
    raise FieldError(name, f"must be {what}, got {quote(value)}")


@record
class Range:
    """A closed range of a quantity, in the unit it is given in.

    Parameters
    ----------
    low, high : float
        Bounds, inclusive (of the size ``|v|`` when ``symmetric``).
    unit : str
        Unit for messages ("m", "m/s", "degrees").
    what : str
        What the value is, for messages ("a number of metres").
    inf_ok : bool
        ``inf`` is accepted and means "no limit".
    symmetric : bool
        Either sign is accepted; the bounds apply to the size (``low`` > 0 then refuses 0).
    """

    low: float
    high: float
    unit: str
    what: str
    inf_ok: bool = False
    symmetric: bool = False
    words: str = ""

    def describe(self) -> str:
        """The rule in words: ``between 0.0001 and 10000 m``."""
        if self.words:
            return self.words
        unit = f" {self.unit}" if self.unit else ""
        if self.symmetric:
            rule = f"between -{self.high:g} and {self.high:g}{unit}"
            if self.low > 0.0:
                rule += f", non-zero: at least {self.low:g}{unit} in size"
        elif self.low == 0.0:
            rule = f">= 0 and at most {self.high:g}{unit}"
        else:
            rule = f"between {self.low:g} and {self.high:g}{unit}"
        return rule + (", or inf for no limit" if self.inf_ok else "")

    def check(self, value: object, name: str) -> float:
        """``value`` as a float within this range.

        Raises
        ------
        FieldError
            Naming ``name``, with the rule and the value as given (bounded, escaped).
        """
        number_ = number(value, name, self.what)
        if math.isinf(number_) and self.inf_ok and number_ > 0:
            return math.inf
        wrong_sign = not self.symmetric and (number_ < 0.0 or (self.low > 0.0 and number_ == 0.0))
        if not math.isfinite(number_) or wrong_sign:
            rule = self.words or self._kind()
            raise FieldError(name, f"must be {rule}, got {quote(value)}")
        size = abs(number_) if self.symmetric else number_
        if not self.low <= size <= self.high:
            raise FieldError(name, f"must be {self.describe()}, got {quote(value)}")
        return number_

    def _kind(self) -> str:
        """What the value must be, without its bounds: ``a positive finite number of metres``."""
        noun = self.what.removeprefix("a ")
        if self.inf_ok:
            return f"a positive {noun}, or inf for no limit"
        if self.symmetric:
            return f"a finite {noun}"
        if self.low == 0.0:
            return f"a finite {noun} >= 0"
        return f"a positive finite {noun}"


#: A positive length, m: from 0.1 mm to 10 km (vehicle dimensions, offsets, gaps, transfer lengths).
LENGTH = Range(1e-4, 1e4, "m", "a number of metres")
#: A distance ≥ 0, m, up to 10 km (clearances, spaces, kerb distances).
DISTANCE = Range(0.0, 1e4, "m", "a number of metres")
#: A coordinate or signed offset, m, up to 10 km in size (start offsets, advances, positions).
COORDINATE = Range(0.0, 1e4, "m", "a number of metres", symmetric=True)
#: A non-zero signed length, m (a sideways move: its sign is the side).
SIGNED_LENGTH = Range(1e-4, 1e4, "m", "a number of metres", symmetric=True)
#: A speed, m/s: from 1 mm/s to 1000 m/s.
SPEED = Range(1e-3, 1e3, "m/s", "a speed in m/s")
#: A speed ≥ 0, m/s (an obstacle's speed; 0 = standing).
SPEED0 = Range(0.0, 1e3, "m/s", "a speed in m/s")
#: An acceleration limit, m/s²: from 1 mm/s² to 1000 m/s² (about 100 g), or inf (instantaneous).
ACCEL = Range(1e-3, 1e3, "m/s²", "a number of m/s²", inf_ok=True)
#: A lateral acceleration limit, m/s², as :data:`ACCEL` (inf: none).
LAT_ACCEL = ACCEL
#: A steering-rate limit of the road wheels, deg/s: from 1e-6 to 1e6 deg/s, or inf (none).
STEER_RATE_DEG_S = Range(1e-6, 1e6, "deg/s", "a number of deg/s", inf_ok=True)
#: A bound σ on the steering gradient |dφ/ds| of the fitted curve, °/m: from 1 °/m (a road vehicle's gentlest
#: steering, 5 °/s at 5 m/s; below it a ramp to 40° of steering alone takes over 40 m of path, and the
#: answers run to kilometres) to 1e6 °/m, or inf (no bound). The default, 30 °/m, is the default
#: steering-rate limit 30 °/s over the default speed limit 1 m/s.
STEER_GRADIENT_DEG_M = Range(1.0, 1e6, "°/m", "a number of degrees per metre", inf_ok=True)
#: A steering limit φmax, degrees: from 0.01° to 89.9999° (0 and 90 are not steering limits).
STEER_LIMIT_DEG = Range(1e-2, 89.9999, "degrees", "a number of degrees",
                        words="between 0 and 90 degrees (exclusive: from 0.01 to 89.9999)")
#: A steering angle of a configuration, degrees, either sign, up to 89.99° in size.
STEER_DEG = Range(0.0, 89.99, "degrees", "a number of degrees", symmetric=True,
                  words="between -90 and 90 degrees (exclusive: up to 89.99 in size)")
#: A heading of a configuration, degrees, up to 3600° (ten turns) in size.
HEADING_DEG = Range(0.0, 3600.0, "degrees", "a number of degrees", symmetric=True)
#: Any finite number of a moderate size.
NUMBER = Range(0.0, 1e15, "", "a number", symmetric=True)


def check(value: object, name: str, range_: Range) -> float:
    """``range_.check(value, name)``: the one validator every option, field and cell calls."""
    return range_.check(value, name)


def _name_max(directory: str) -> int:
    try:
        return int(os.pathconf(directory or ".", "PC_NAME_MAX"))
    except (OSError, ValueError):
        return 255


def _path_max() -> int:
    try:
        return int(os.pathconf("/", "PC_PATH_MAX"))
    except (OSError, ValueError, AttributeError):
        return 4096


def file_name_problem(value: str) -> str | None:
    """Why the text ``value`` cannot name a file to read or write, or None: an empty path (which
    ``Path('')`` turns into ``.``), or one that ends with '/' (``Path('afile/')`` is ``Path('afile')``:
    the file before the '/' would be taken). ``-`` (the standard stream) is a name."""
    if value == "":
        return "an empty path; give a file name"
    if value.endswith(("/", os.sep)) and value != "-":
        return f"{show_path(value)} ends with '/', which names a directory; give a file name"
    return None


def check_path(path: object, option: str) -> Path:
    """``path`` as a Path, when the system can open a file of that name.

    Refuses an empty name, a NUL byte and names longer than the system allows
    (a component over NAME_MAX, the whole over PATH_MAX: ``ENAMETOOLONG``),
    before anything touches the file system.

    Raises
    ------
    OptionError
        Naming ``option``, the path (bounded) and the reason.
    """
    text = os.fsdecode(path) if isinstance(path, (str, bytes, os.PathLike)) else str(path)
    if not text:
        raise OptionError(option, "an empty path; give a file or directory name")
    if "\x00" in text:
        raise OptionError(option, f"{show_path(text)}: a path cannot contain a NUL byte")
    try:
        encoded = os.fsencode(text)
    except UnicodeError:
        raise OptionError(option, f"{show_path(text)}: cannot be encoded as a file name") from None
    if len(encoded) >= _path_max():
        raise OptionError(option, f"{show_path(text)}: file name too long ({len(encoded)} bytes; "
                                  f"the system allows {_path_max() - 1})")
    limit = _name_max(os.path.dirname(text))
    for part in encoded.split(b"/"):
        if len(part) > limit:
            raise OptionError(option, f"{show_path(text)}: file name too long (a component of {len(part)} bytes; "
                                      f"the system allows {limit})")
    return Path(text)

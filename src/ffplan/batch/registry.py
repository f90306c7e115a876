"""The batch command registry: each planning command is one :class:`Command` entry.

An entry says everything the batch runner needs to know about a command, as
data, so that the runner itself knows no command:

* its **options** (:class:`Option`): the input columns, named after the
  command's long options with ``-`` written ``_`` (``--max-steer`` is the
  column ``max_steer``), each with a *kind* that fixes how a cell is parsed
  and validated (the same rules as the command-line option), a default and
  whether it is required;
* its **results** (:class:`Result`): the output columns with their types,
  the scalar fields of the command's ``--json`` object, in that order;
* its **answer** function, columns in → columns out: it receives the parsed
  rows of that command (:class:`Cases`, arrays of shape (R,)) and returns a
  :class:`CommandOutput` (result arrays of shape (R,), which rows are
  feasible, and optionally a per-row error message).

Extension point
---------------
A manoeuvre needs no entry here: its batch command is built from its
declaration in :mod:`ffplan.manoeuvres.registry` (:func:`command_of`, one
column per declared parameter, answered row by row by its facade planner)
and registered by :mod:`ffplan.batch.commands`. A command with a vectorised core (``park_rows``, ``x_min_array``) gets an
answer function written against arrays (see :mod:`ffplan.batch.commands`). A
command whose planner answers one case at a time, ``plan_x(vehicle, **options)
-> result with .as_dict()``, is registered through the generic adapter
:func:`row_by_row`, for example (after issue 4 is merged)::

    register(Command(
        name="lanechange",
        options=(VEHICLE, Option("speed", "speed", required=True), ..., VEHICLES_DIR),
        results=results_of("feasible:bool reason:str vehicle:str curve:str length:float ..."),
        answer=row_by_row(lambda vehicle, max_steer, **kw:
                          plan_lanechange(vehicle.with_overrides(max_steer_deg=max_steer), **kw)),
    ))

in :mod:`ffplan.batch.commands` (not at run time elsewhere: worker processes
import that module to know the commands). Until a command is registered, its
rows are answered as ``error`` rows ("unknown command"). The batch columns
of a registered command are a stable interface: ``tests/test_batch.py``
freezes them.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ffplan.errors import FfplanError
from ffplan.records import record

__all__ = [
    "KINDS",
    "Option",
    "Result",
    "Cases",
    "CommandOutput",
    "Command",
    "COMMANDS",
    "register",
    "results_of",
    "row_by_row",
    "command_of",
    "vehicle_fields",
    "CellError",
    "parse_cell",
    "CURVE_AUTO",
]

#: Curve code of ``auto`` (the same value as :data:`ffplan.manoeuvres.parking.AUTO`).
CURVE_AUTO = -1


def _curve_registry():
    """The curve registry (:mod:`ffplan.curves`): names in code order, and aliases."""
    from ffplan.curves import CURVE_ALIASES, CURVES

    return tuple(CURVES), CURVE_ALIASES

#: Option kinds: how a cell is parsed and what the parsed column holds.
KINDS: dict[str, str] = {
    "vehicle": "a profile name or a YAML file (relative to the current directory); resolved to a Vehicle",
    "directory": "a directory of profiles (--vehicles-dir), relative to the current directory",
    "curve": "a curve name: quintic, cubic, cosine (triangular is cosine), or auto where allowed; an int code",
    "length": "metres, positive and finite",
    "distance": "metres, finite and >= 0",
    "coordinate": "metres, finite (any sign)",
    "angle": "degrees, strictly between 0 and 90",
    "speed": "metres per second, positive and finite",
    "speed0": "metres per second, finite and >= 0",
    "limit": "a positive limit (m/s², deg/s), or inf for none",
    "signed": "metres, finite and not zero (the sign is a side)",
    "number": "any finite number",
    "configuration": "X,Y,HEADING_DEG[,STEER_DEG]: metres and degrees",
    "flag": "true or false (also 1/0, yes/no)",
    "moves": "a whole number of moves from 1 to 99",
}
_NUMERIC = {"length", "distance", "coordinate", "angle", "speed", "speed0", "limit", "signed", "number", "moves"}
_FLAGS = {"true": True, "1": True, "yes": True, "false": False, "0": False, "no": False}


class CellError(ValueError):
    """A cell that cannot be used; the message says what would be valid (without row or column)."""


@record
class Option:
    """An input column of a command.

    Parameters
    ----------
    name : str
        Column name: the long option with ``-`` → ``_`` (``max_steer``).
    kind : str
        One of :data:`KINDS`.
    default : object
        Used when the cell is empty or the column absent (None: not given).
        For ``curve`` a name (``"auto"``, ``"quintic"``), for numbers a float.
    required : bool
        An empty cell is an error.
    auto : bool
        For ``curve``: whether ``auto`` is accepted.
    help : str
        One line for the documentation.
    appended : bool
        Its echo column ``in_<name>`` comes after the result columns (an option added after the output
        columns were frozen: existing columns keep their places).
    """

    name: str
    kind: str
    default: object = None
    required: bool = False
    auto: bool = False
    help: str = ""
    appended: bool = False

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"option {self.name}: unknown kind {self.kind!r}; use one of {', '.join(KINDS)}")


@record
class Result:
    """An output column: a scalar field of the command's ``--json`` object.

    ``type`` is ``float`` (NaN/None → empty cell, JSON null), ``bool``
    (``true``/``false``; may be null), ``str`` or ``int``.
    """

    name: str
    type: str
    #: After every other command's results in the output (a column added after they were frozen).
    appended: bool = False

    def __post_init__(self) -> None:
        if self.type not in ("float", "bool", "str", "int"):
            raise ValueError(f"result {self.name}: unknown type {self.type!r}")


def results_of(spec: str, appended: bool = False) -> tuple[Result, ...]:
    """Results from a compact ``"name:type name:type ..."`` string (``appended``: see :class:`Result`)."""
    out = []
    for item in spec.split():
        name, _, kind = item.partition(":")
        out.append(Result(name, kind or "float", appended))
    return tuple(out)


@dataclass
class Cases:
    """The parsed rows of one command (after deduplication), columns of shape (R,).

    ``values[name]`` by option kind: numbers → float64 (NaN: not given, or
    the default applied); ``curve`` → int64 codes (0 quintic, 1 cubic,
    2 cosine, -1 auto); ``vehicle`` → object array of
    :class:`~ffplan.vehicle.Vehicle` (None: not given). ``directory`` options
    are consumed by vehicle resolution and are not passed on.
    """

    size: int
    values: dict[str, np.ndarray]
    options: tuple[Option, ...]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.values[name]

    def value(self, name: str, i: int) -> object:
        """Row ``i`` of option ``name`` as a plain Python value (None when not given; curves by name)."""
        array = self.values[name]
        kind = next(o.kind for o in self.options if o.name == name)
        item = array[i]
        if kind == "curve":
            return "auto" if int(item) == CURVE_AUTO else _curve_registry()[0][int(item)]
        if kind in _NUMERIC:
            number = float(item)
            return None if math.isnan(number) else number
        return item


@dataclass
class CommandOutput:
    """What a command's answer function returns for R rows.

    Attributes
    ----------
    columns : dict of str to array_like
        Every declared result column, each of length R.
    feasible : ndarray of bool, shape (R,), optional
        False where the answer is ``infeasible``; None when every answer is ``ok``.
    errors : list of (str or None), optional
        A message for rows the planner rejected as bad input (``error`` rows).
    """

    columns: dict[str, Any]
    feasible: NDArray[np.bool_] | None = None
    errors: list[str | None] | None = None


@record
class Command:
    """One batch command: its input columns, result columns and answer function (see the module docstring)."""

    name: str
    options: tuple[Option, ...]
    results: tuple[Result, ...]
    answer: Callable[[Cases], CommandOutput]
    summary: str = ""
    option_names: frozenset[str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "option_names", frozenset(o.name for o in self.options))
        if len(self.option_names) != len(self.options):
            raise ValueError(f"command {self.name}: duplicate option names")
        if len({r.name for r in self.results}) != len(self.results):
            raise ValueError(f"command {self.name}: duplicate result names")
        for option in self.options:
            if option.name in ("command", "row", "status", "error"):
                raise ValueError(f"command {self.name}: option name {option.name!r} is reserved")


#: The registered commands, in registry order (which is the order of the output columns).
COMMANDS: dict[str, Command] = {}


def register(command: Command) -> Command:
    """Add (or replace) a command in :data:`COMMANDS`; returns it."""
    COMMANDS[command.name] = command
    return command


# --------------------------------------------------------------------------- cells


def is_empty(raw: object) -> bool:
    """An empty cell (CSV ``""``, JSON null or a missing key): the option is not given."""
    return raw is None or (isinstance(raw, str) and not raw.strip())


def _quote(raw: object) -> str:
    from ffplan.validation import quote

    return quote(raw)


def shown(raw: object) -> str:
    """A cell quoted in a message: bounded in length, control characters escaped (:func:`ffplan.validation.quote`)."""
    return _quote(raw)


def _number(raw: object, what: str) -> float:
    """A cell as a number, by :func:`ffplan.validation.number` (the rules of profiles and options)."""
    from ffplan.errors import FieldError
    from ffplan.validation import number

    try:
        return number(raw, "cell", what)
    except FieldError as exc:
        raise CellError(exc.message) from None


def _range_of(kind: str):
    """The range of :mod:`ffplan.validation` that the cells of a numeric option kind are checked against."""
    from ffplan import validation

    return {
        "length": validation.LENGTH,
        "speed": validation.SPEED,
        "distance": validation.DISTANCE,
        "coordinate": validation.COORDINATE,
        "signed": validation.SIGNED_LENGTH,
        "number": validation.NUMBER,
        "angle": validation.STEER_LIMIT_DEG,
        "speed0": validation.SPEED0,
        "limit": validation.ACCEL,
    }[kind]


#: The option kinds whose cells are numbers in a range (read at C speed by :func:`plain_numbers`);
#: move counts are whole numbers, checked cell by cell by :func:`parse_cell`.
NUMERIC_KINDS = frozenset(_NUMERIC - {"moves"})


def _cell_range(option: Option):
    from ffplan import validation

    if option.kind == "limit" and "steer_rate" in option.name:
        return validation.STEER_RATE_DEG_S
    return _range_of(option.kind)


def plain_numbers(option: Option, raws: list[object], out: np.ndarray) -> list[int]:
    """Parse the cells ``raws`` of a numeric ``option`` that are plain numbers within its range into ``out``.

    A cell taken here is text of at most :data:`ffplan.validation.MAX_DIGITS` characters that
    ``float`` reads to a finite value inside the range: exactly what :func:`parse_cell` returns for
    it. Returns the positions left for :func:`parse_cell` (empty cells, other types, bad or out of
    range values, inf), whose messages stay those of the rules.
    """
    from ffplan.validation import MAX_DIGITS

    values = None
    if raws and set(map(type, raws)) == {str} and max(map(len, raws)) <= MAX_DIGITS:
        try:  # every cell a number, or blank: one pass over the others
            given = np.flatnonzero(np.fromiter(map(bool, map(str.strip, raws)), dtype=bool, count=len(raws)))
            if given.size == len(raws):
                values = np.fromiter(map(float, raws), dtype=float, count=len(raws))
            else:
                values = np.full(len(raws), np.nan)
                values[given] = np.fromiter(map(float, map(raws.__getitem__, given.tolist())), dtype=float,
                                            count=given.size)
        except ValueError:
            values = None
    if values is None:
        values = np.full(len(raws), np.nan)
        for j, raw in enumerate(raws):
            if type(raw) is str and len(raw) <= MAX_DIGITS:
                try:
                    values[j] = float(raw)
                except ValueError:
                    pass
    range_ = _cell_range(option)
    size = np.abs(values) if range_.symmetric else values
    with np.errstate(invalid="ignore"):
        good = np.isfinite(values) & (size >= range_.low) & (size <= range_.high)
        if not range_.symmetric:
            good &= (values >= 0.0) & ~((range_.low > 0.0) & (values == 0.0))
    out[good] = values[good]
    return np.flatnonzero(~good).tolist()


def parse_cell(option: Option, raw: object) -> object:
    """Parse a non-empty cell of ``option`` (vehicles and directories stay text: they are resolved later).

    Raises
    ------
    CellError
        With the rule the value breaks, as the command-line option says it.
    """
    kind = option.kind
    if kind == "moves":
        # a whole number as written on the command line (digits; "3_0" or "1e1" is not one), or a JSON number
        if isinstance(raw, bool):
            value = math.nan
        elif isinstance(raw, (int, float)):
            value = float(raw)
        else:
            text = str(raw).strip()
            digits = text[1:] if text.startswith("+") else text
            value = float(digits) if digits.isascii() and digits.isdigit() else math.nan
        if not (math.isfinite(value) and value.is_integer() and 1 <= value <= 99):
            raise CellError(f"must be a whole number of moves from 1 to 99, got {_quote(raw)}")
        return value
    if kind in _NUMERIC:
        from ffplan import validation
        from ffplan.errors import FieldError

        range_ = _range_of(kind)
        if kind == "limit" and "steer_rate" in option.name:
            range_ = validation.STEER_RATE_DEG_S
        try:
            return range_.check(_number(raw, range_.what), option.name)
        except FieldError as exc:  # the rule, with the cell as it was written
            raise CellError(f"{exc.message.rsplit(', got ', 1)[0]}, got {validation.quote(raw)}") from None
    if kind == "flag":
        if isinstance(raw, bool):
            return raw
        flag = _FLAGS.get(str(raw).strip().lower())
        if flag is None:
            raise CellError(f"must be true or false, got {_quote(raw)}")
        return flag
    if not isinstance(raw, str):
        raise CellError(f"must be text, got {_quote(raw)}")
    text = raw.strip()
    if kind == "curve":
        names, aliases = _curve_registry()
        key = aliases.get(text.lower(), text.lower())
        if key == "auto" and option.auto:
            return CURVE_AUTO
        if key in names:
            return names.index(key)
        valid = ", ".join([*names, *aliases, *(["auto"] if option.auto else [])])
        if key == "all":
            raise CellError(f"'all' is not available in batch: a row answers one curve; write one row per curve "
                            f"({valid})")
        raise CellError(f"unknown curve {_quote(raw)}; valid: {valid}")
    if kind == "configuration":
        from ffplan.errors import FieldError
        from ffplan.manoeuvres.connect import Configuration

        try:
            return Configuration.parse(text, option.name)
        except FieldError as exc:
            raise CellError(exc.message) from None
    return text  # vehicle, directory


def empty_column(option: Option, size: int) -> np.ndarray:
    """The parsed column of ``size`` rows that did not give ``option``: its default, or "not given"."""
    if option.kind in _NUMERIC:
        return np.full(size, np.nan if option.default is None else float(option.default))
    if option.kind == "curve":
        default = parse_cell(option, option.default) if option.default is not None else CURVE_AUTO
        return np.full(size, default, dtype=np.int64)
    column = np.empty(size, dtype=object)
    column[:] = option.default
    return column


def unknown_column_message(column: str, command: Command) -> str:
    """Why ``column`` cannot be given to ``command``, with a hint."""
    if column in _CLI_ONLY:
        return f"column {shown(column)} is not available in batch: {_CLI_ONLY[column]}"
    names = sorted(command.option_names)
    close = difflib.get_close_matches(column.replace("-", "_"), names, n=1, cutoff=0.6) if len(column) <= 100 else []
    hint = f"did you mean {close[0]!r}?" if close else f"{command.name} takes {', '.join(o.name for o in command.options)}"
    return f"column {shown(column)} is not an option of {command.name}; {hint}"


_CLI_ONLY = {
    "json": "batch output is already machine-readable (--format csv or jsonl)",
    "csv": "path samples are written by the single command (ffplan park --csv FILE)",
    "png": "pictures are drawn by the single command (ffplan park --png FILE)",
    "step": "it only spaces the path samples of --csv",
    "output": "give -o to ffplan batch itself",
}


# --------------------------------------------------------------------------- helpers for answer functions


def unique_rows(keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``np.unique(keys, axis=0, return_index=True, return_inverse=True)[1:]`` by a stable lexsort, shape (R, K) in.

    The distinct rows come in the same order (lexicographic on the signed int64 columns), each at its
    first occurrence, without the structured view and comparisons of ``np.unique(axis=0)``, and
    without the import of ``numpy.ma`` that a plain ``np.unique(values)`` makes (to ask whether the
    array is masked), which cost a batch of any size about 10 ms of start-up.
    """
    size = keys.shape[0]
    order = np.lexsort(keys.T[::-1]) if keys.shape[1] > 1 else np.argsort(keys[:, 0], kind="stable")
    ranked = keys[order]
    new = np.ones(size, dtype=bool)
    if size > 1:
        new[1:] = (ranked[1:] != ranked[:-1]).any(axis=1)
    inverse = np.empty(size, dtype=np.intp)
    inverse[order] = np.cumsum(new) - 1
    return order[new], inverse


def unique_stable(values: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``np.unique(values, return_index=True, return_inverse=True)`` of a 1-D integer array (see :func:`unique_rows`)."""
    values = np.asarray(values).reshape(-1)
    first, inverse = unique_rows(values[:, None])
    return values[first], first, inverse


def vehicle_fields(vehicles: np.ndarray, *fields: str) -> tuple[np.ndarray, ...]:
    """Float arrays of ``fields`` (attributes of :class:`~ffplan.vehicle.Vehicle`) for an object array of vehicles.

    Each distinct vehicle object is read once, however many rows share it.
    """
    items = list(vehicles)
    ids = np.fromiter(map(id, items), dtype=np.int64, count=len(items))
    _, first, codes = unique_stable(ids)
    distinct = [items[k] for k in first.tolist()]
    table = np.array([[float(getattr(v, f)) for f in fields] for v in distinct], dtype=float)
    table = table.reshape(len(distinct), len(fields))
    return tuple(table[codes, j] for j in range(len(fields)))


def row_by_row(plan: Callable[..., Any]) -> Callable[[Cases], CommandOutput]:
    """An answer function that calls a one-case planner for each row.

    ``plan`` is called with every option of the command as a keyword
    argument, by column name (``vehicle=Vehicle``, ``gap=6.2``,
    ``curve="auto"``, None when not given and without default; ``directory``
    options are not passed) and returns an object with ``.as_dict()`` (the
    command's ``--json`` object) and, where the command can be infeasible, a
    ``feasible`` key in it. Nested values (lists, mappings) are not batch
    columns and are dropped. A :class:`~ffplan.errors.FfplanError` raised for
    a row makes it an ``error`` row with that message; any other exception
    (a bug) makes it an ``error`` row naming the internal error, and the
    other rows are still answered.
    """

    def answer(cases: Cases) -> CommandOutput:
        names = [o.name for o in cases.options if o.kind != "directory"]
        rows: list[Mapping[str, object] | None] = []
        errors: list[str | None] = []
        for i in range(cases.size):
            try:
                result = plan(**{name: cases.value(name, i) for name in names}).as_dict()
            except FfplanError as exc:
                rows.append(None)
                errors.append(" ".join(str(exc).split()))
            except Exception as exc:  # a bug: this row fails, the others are still answered
                rows.append(None)
                text = " ".join(str(exc).split())
                errors.append(f"internal error: {type(exc).__name__}{': ' + text if text else ''} "
                              "(please report it with this row)")
            else:
                rows.append(result)
                errors.append(None)
        keys: list[str] = []
        for row in rows:
            for key, value in (row or {}).items():
                if key not in keys and not isinstance(value, (list, tuple, dict)):
                    keys.append(key)
        columns = {key: [None if row is None else row.get(key) for row in rows] for key in keys}
        feasible = np.array([row is None or row.get("feasible", True) is not False for row in rows], dtype=bool)
        return CommandOutput(columns, feasible, errors if any(errors) else None)

    return answer


def command_of(manoeuvre: Any) -> Command:
    """The batch command of a manoeuvre declared in :mod:`ffplan.manoeuvres.registry`, built from its params.

    One option column per :class:`~ffplan.manoeuvres.registry.Param` (same name, kind, default,
    required, help), then ``vehicles_dir`` when it takes a vehicle; its ``results`` as the result
    columns; the answer calls the facade planner once per row (:func:`row_by_row`) with the params
    as keywords (the vehicle resolved, ``vehicles_dir`` consumed).
    """
    options = [Option(p.name, p.kind, default=p.default, required=p.required, auto=p.auto,
                      help=p.column_help or p.help, appended=p.appended) for p in manoeuvre.params]
    if any(p.kind == "vehicle" for p in manoeuvre.params):
        from ffplan.batch.commands import VEHICLES_DIR

        options.append(VEHICLES_DIR)

    def plan(**row: Any) -> Any:
        return manoeuvre.plan(**row)

    return Command(name=manoeuvre.batch, summary=manoeuvre.summary, options=tuple(options),
                   results=results_of(manoeuvre.results), answer=row_by_row(plan))

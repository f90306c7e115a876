"""The batch core: a table of jobs in, a table of answers out (:func:`run_jobs`).

A *job* is one row: a ``command`` cell naming a registered command
(:mod:`ffplan.batch.registry`) and cells named after that command's options.
An empty cell (``""``, None, or a column that is absent) means the option is
not given, so rows of different commands can share one table.

For each command present, its rows are parsed with the command line's
rules, their vehicles resolved once per distinct name, duplicate rows (equal
parsed inputs) collapsed, and the command's vectorised answer function called
once on the distinct rows; the answers are scattered back. A row that cannot
be answered (unknown command, a column the command does not take, a bad
value, a missing vehicle file) is an ``error`` row whose message names the
row and the column; every other row is still answered. Rows out = rows in,
in input order.

Output columns (:func:`output_columns`), fixed for a given registry so that a
stream of chunks can share one CSV header:

``row``, ``command``, ``in_<option>`` for the union of the registered
commands' options (the raw input cell, echoed), ``status`` (``ok``,
``infeasible``, ``error``), ``error`` (the message), then the union of the
commands' result columns (the scalar fields of their ``--json`` objects).
"""

from __future__ import annotations

import difflib
import itertools
import operator
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ffplan.batch import commands as _commands  # noqa: F401  (registers the commands)
from ffplan.batch.registry import (
    COMMANDS,
    Cases,
    CellError,
    Command,
    CommandOutput,
    Option,
    empty_column,
    is_empty,
    NUMERIC_KINDS,
    parse_cell,
    plain_numbers,
    shown,
    unique_rows,
    unique_stable,
    unknown_column_message,
)
from ffplan.errors import FieldError, InputError, ProfileError
from ffplan.validation import check_path, quote, show_path

__all__ = [
    "ROW",
    "COMMAND",
    "STATUS",
    "ERROR",
    "ECHO_PREFIX",
    "OK",
    "INFEASIBLE",
    "FAILED",
    "echo_names",
    "result_types",
    "output_columns",
    "output_types",
    "VehicleResolver",
    "Part",
    "Answers",
    "run_jobs",
    "header_warnings",
]

ROW, COMMAND, STATUS, ERROR = "row", "command", "status", "error"
#: Input cells are echoed under ``in_<option>``: the result fields keep their ``--json`` names.
ECHO_PREFIX = "in_"
OK, INFEASIBLE, FAILED = "ok", "infeasible", "error"


# --------------------------------------------------------------------------- columns


def echo_names(placed: str = "all") -> list[str]:
    """Option names of every registered command, in registry order, each once.

    ``placed``: ``"all"``, ``"first"`` (the echo columns before ``status``) or ``"last"`` (options marked
    ``appended``, whose echo columns come after the results: added after the columns were frozen).
    """
    names: dict[str, bool] = {}
    for command in COMMANDS.values():
        for option in command.options:
            names.setdefault(option.name, option.appended)
    if placed == "all":
        return list(names)
    return [n for n, late in names.items() if late == (placed == "last")]


def result_types() -> dict[str, str]:
    """Result column → type, the union over the registered commands in registry order.

    Raises
    ------
    ValueError
        When two commands declare one result name with different types (a registry bug).
    """
    types: dict[str, str] = {}
    ordered = [(c, r) for late in (False, True) for c in COMMANDS.values() for r in c.results if r.appended == late]
    for command, result in ordered:
        if True:
            known = types.setdefault(result.name, result.type)
            if known != result.type:
                raise ValueError(f"result {result.name!r} is {known} in one command and {result.type} in {command.name}")
    return types


def output_columns() -> list[str]:
    """The batch output columns, in order (see the module docstring)."""
    return [ROW, COMMAND, *(ECHO_PREFIX + n for n in echo_names("first")), STATUS, ERROR, *result_types(),
            *(ECHO_PREFIX + n for n in echo_names("last"))]


def output_types() -> dict[str, str]:
    """Type of each output column: ``int`` (row), ``str`` (command, echoes, status, error), then the results'."""
    types = {ROW: "int", COMMAND: "str", **{ECHO_PREFIX + n: "str" for n in echo_names("first")}, STATUS: "str",
             ERROR: "str"}
    types.update(result_types())
    types.update({ECHO_PREFIX + n: "str" for n in echo_names("last")})
    return types


def header_warnings(header: Sequence[str]) -> list[str]:
    """Messages for input columns that no registered command takes (their rows will be error rows)."""
    known = {COMMAND, *echo_names()}
    warnings = []
    for name in header:
        if name not in known:
            close = difflib.get_close_matches(name.replace("-", "_"), sorted(known), n=1, cutoff=0.6)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            warnings.append(f"column {name!r} is not an option of any batch command ({', '.join(COMMANDS)}){hint}; "
                            f"rows that fill it are error rows")
    return warnings


# --------------------------------------------------------------------------- vehicles


def _directory_problem(directory: str) -> str | None:
    """Why the ``vehicles_dir`` cell ``directory`` cannot be a profiles directory (None if it can)."""
    try:
        if check_path(directory, "vehicles_dir").is_dir():
            return None
    except InputError as exc:  # a name the system cannot have (too long, a NUL byte)
        return getattr(exc, "message", str(exc))
    except OSError as exc:
        return f"{show_path(directory)}: {exc.strerror or exc}"
    return f"no such directory {show_path(directory)}"


class VehicleResolver:
    """Profiles by (name or file, directory), each looked up once per run; equal vehicles are one object.

    Relative paths (of files and directories) are relative to the current
    directory, as on the command line. The cache lasts as long as the
    resolver: one batch run (profiles are assumed not to change during it).
    """

    def __init__(self, vehicles_dir: str | os.PathLike[str] | None = None) -> None:
        self.vehicles_dir = None if vehicles_dir is None else str(vehicles_dir)
        self._found: dict[tuple[str, str | None], object] = {}
        self._interned: dict[object, object] = {}
        self._directories: dict[str, str | None] = {}

    def resolve(self, spec: str, directory: str | None = None) -> object:
        """The :class:`~ffplan.vehicle.Vehicle` for ``spec``; raises CellError with the column's message."""
        key = (spec, directory if directory is not None else self.vehicles_dir)
        found = self._found.get(key)
        if found is None:
            found = self._found[key] = self._lookup(*key)
        if isinstance(found, str):
            raise CellError(found)
        return found

    def directory_problem(self, directory: str) -> str | None:
        """Why ``directory`` cannot be a profiles directory (None if it can); looked up once."""
        problem = self._directories.get(directory, False)
        if problem is False:
            problem = self._directories[directory] = _directory_problem(directory)
        return problem  # type: ignore[return-value]

    def _lookup(self, spec: str, directory: str | None) -> object:
        from ffplan.profiles import resolve_vehicle

        try:
            vehicle = resolve_vehicle(spec, directory)
        except FieldError as exc:
            return exc.message
        except ProfileError as exc:
            return str(exc)
        except InputError as exc:
            return str(exc)
        except OSError as exc:
            return f"cannot read the profile {show_path(spec)} ({exc.strerror or type(exc).__name__})"
        except (ValueError, TypeError, RecursionError, MemoryError) as exc:  # a profile no reader expects
            text = " ".join(str(exc).split())
            return f"cannot read the profile {show_path(spec)} ({type(exc).__name__}{': ' + quote(text)[1:-1] if text else ''})"
        return self._interned.setdefault(vehicle, vehicle)


# --------------------------------------------------------------------------- answers


@dataclass
class Part:
    """The answered rows of one command: positions in the table, result arrays (declared types), feasibility."""

    command: Command
    index: np.ndarray
    columns: dict[str, np.ndarray]
    feasible: np.ndarray


@dataclass
class Answers:
    """The answers to a table of jobs, one per input row, in input order.

    Attributes
    ----------
    size : int
    rows : list of int
        1-based row numbers (``first_row`` onwards).
    commands : sequence
        The raw ``command`` cells.
    echo : dict
        Option name → the raw input column (None where absent).
    status, error : list
        ``ok`` / ``infeasible`` / ``error``, and the message (None unless error).
    parts : list of Part
        The result arrays, command by command.
    """

    size: int
    rows: list[int]
    commands: Sequence[object]
    echo: dict[str, Sequence[object] | None]
    status: list[str]
    error: list[str | None]
    parts: list[Part] = field(default_factory=list)

    def counts(self) -> dict[str, int]:
        """Rows by status: ``{"ok": .., "infeasible": .., "error": ..}``."""
        return {OK: self.status.count(OK), INFEASIBLE: self.status.count(INFEASIBLE), FAILED: self.status.count(FAILED)}

    def columns(self) -> dict[str, list[object]]:
        """Every output column as a list of plain Python values (None: empty; NaN floats become None)."""
        n = self.size
        out: dict[str, list[object]] = {ROW: list(self.rows), COMMAND: list(self.commands)}
        def echo(names: list[str]) -> None:
            for name in names:
                column = self.echo.get(name)
                out[ECHO_PREFIX + name] = [None] * n if column is None else [None if is_empty(v) else v for v in column]

        echo(echo_names("first"))
        out[STATUS] = list(self.status)
        out[ERROR] = list(self.error)
        for name in result_types():
            out[name] = [None] * n
        for part in self.parts:
            for name, values in part.columns.items():
                column = out[name]
                for i, value in zip(part.index.tolist(), plain_values(values)):
                    column[i] = value
        echo(echo_names("last"))
        return out


def plain_values(values: np.ndarray) -> list[object]:
    """Python values of a result array: floats (NaN → None), bools, str or None."""
    if values.dtype.kind == "f":
        items = values.tolist()
        if np.isnan(values).any():
            for j in np.flatnonzero(np.isnan(values)).tolist():
                items[j] = None
        return items
    return [v.item() if isinstance(v, np.generic) else v for v in values.tolist()]


def _as_result(values: object, kind: str, size: int) -> np.ndarray:
    if kind == "float":
        array = np.asarray(values, dtype=float)
    else:
        array = np.empty(size, dtype=object)
        array[:] = list(values) if not isinstance(values, np.ndarray) else values
    if array.shape != (size,):
        raise ValueError(f"a result column has shape {array.shape}, expected ({size},)")
    return array


#: The longest error message of a row (a message quotes cells, which may be long).
MAX_MESSAGE = 500


def bounded(message: str, limit: int = MAX_MESSAGE) -> str:
    """``message`` on one line: control characters escaped (``\\x1b``), at most ``limit`` characters."""
    if not message.isprintable():
        message = "".join(c if c.isprintable() else (" " if c in "\n\r\t" else repr(c)[1:-1]) for c in message)
    return message if len(message) <= limit else message[: limit - 3] + "..."


def _row_label(i: int, first_row: int, lines: Sequence[int] | None) -> str:
    if lines is None:
        return f"row {first_row + i}"
    return f"row {first_row + i} (line {lines[i]})"


def _dedup_key(cases_values: dict[str, np.ndarray], options: Sequence[Option], size: int) -> np.ndarray:
    """One int64 row per case, equal exactly when the parsed inputs are equal (floats by bit pattern).

    Deterministic for given cells (no memory addresses), so that the distinct cases reach the
    answer function in the same order in every process.
    """
    parts = []
    for option in options:
        values = cases_values[option.name]
        if option.kind == "directory":
            continue
        if values.dtype.kind == "f":
            parts.append(values.view(np.int64))
        elif values.dtype.kind in "iu":
            parts.append(values.astype(np.int64))
        elif option.kind == "vehicle":  # interned objects (equal vehicles are one object), numbered by first appearance
            parts.append(_first_appearance(values))
        else:  # other values by value, by first appearance
            seen: dict[object, int] = {}
            parts.append(np.fromiter((-1 if v is None else seen.setdefault(v, len(seen)) for v in values),
                                     dtype=np.int64, count=size))
    return np.stack(parts, axis=1) if parts else np.zeros((size, 1), dtype=np.int64)


def _first_appearance(objects: np.ndarray) -> np.ndarray:
    """Codes of an object array by identity: -1 for None, else 0, 1, ... in order of first appearance, shape (R,)."""
    codes = np.full(objects.size, -1, dtype=np.int64)
    given = np.flatnonzero(_given(objects))
    if given.size:
        ids = np.fromiter(map(id, objects[given].tolist()), dtype=np.int64, count=given.size)
        _, first, inverse = unique_stable(ids)
        rank = np.empty(first.size, dtype=np.int64)
        rank[np.argsort(first, kind="stable")] = np.arange(first.size)
        codes[given] = rank[inverse]
    return codes


def _given(objects: np.ndarray) -> np.ndarray:
    """``objects is not None`` for each element of an object array (by identity: no ``__eq__`` called), shape (R,)."""
    return np.fromiter(map(operator.is_not, objects.tolist(), itertools.repeat(None)), dtype=bool, count=objects.size)


def _filled(cells: Sequence[object]) -> np.ndarray:
    """Positions of the cells that are not empty (:func:`~ffplan.batch.registry.is_empty`), shape (k,)."""
    if set(map(type, cells)) == {str}:
        return np.flatnonzero(np.fromiter(map(bool, map(str.strip, cells)), dtype=bool, count=len(cells)))
    return np.array([j for j, raw in enumerate(cells) if not is_empty(raw)], dtype=np.intp)


def _check_columns(jobs: object) -> None:
    """TypeError naming what is wrong unless ``jobs`` maps column names to sequences of cells.

    A string is a sequence of characters: ``{"command": "xmin"}`` would be four rows, so a column given
    as one value (a string, a number) is refused, naming the column.
    """
    if not isinstance(jobs, Mapping):
        raise TypeError(f"jobs: must be a mapping of column name to cells (a dict of lists), got {type(jobs).__name__}")
    for name, cells in jobs.items():
        if isinstance(cells, np.ndarray):
            bad = cells.ndim != 1
        else:
            bad = isinstance(cells, (str, bytes)) or not hasattr(cells, "__len__")
        if bad:
            raise TypeError(f"jobs: column {name!r} must be a sequence of cells, one per row (a list), "
                            f"got {type(cells).__name__}")


def run_jobs(
    jobs: Mapping[str, Sequence[object]],
    *,
    first_row: int = 1,
    lines: Sequence[int] | None = None,
    vehicles_dir: str | os.PathLike[str] | None = None,
    resolver: VehicleResolver | None = None,
    row_errors: Sequence[str | None] | None = None,
) -> Answers:
    """Answer a table of jobs: columns in, columns out (see the module docstring).

    Parameters
    ----------
    jobs : mapping of str to sequence
        Column name → cells, all of one length R. Cells are text (as read
        from CSV), or JSON values; ``""`` and None are empty. Must include
        ``command`` (rows without it are error rows).
    first_row : int
        Row number of the first row (for ``row`` and the messages).
    lines : sequence of int, optional
        Line of the input file where each row starts (for the messages).
    vehicles_dir : path, optional
        Directory of profiles for rows without a ``vehicles_dir`` cell.
    resolver : VehicleResolver, optional
        Share one across calls (chunks of one run) to look each profile up once.
    row_errors : sequence of (str or None), optional
        Rows already known to be malformed (by the reader), with the message.

    Returns
    -------
    Answers
        One row per input row, in input order; ``Answers.columns()`` gives
        the output table.

    Notes
    -----
    Work is done per column and per distinct cell text, not per row: commands, curves and vehicles are
    parsed once per distinct text, numbers in one pass (:func:`~ffplan.batch.registry.plain_numbers`),
    and only the cells that fail are looked at one by one, for their messages.
    """
    _check_columns(jobs)
    resolver = resolver or VehicleResolver(vehicles_dir)
    lengths = {len(v) for v in jobs.values()}
    if len(lengths) > 1:
        raise ValueError(f"job columns of unequal length: { {k: len(v) for k, v in jobs.items()} }")
    n = lengths.pop() if lengths else (len(row_errors) if row_errors is not None else 0)
    commands = jobs.get(COMMAND)
    if commands is None:
        commands = [None] * n
    status = [OK] * n
    error: list[str | None] = [None] * n
    if row_errors is not None:
        for i, message in enumerate(row_errors):
            if message:
                error[i] = f"{_row_label(i, first_row, lines)}: {message}"
    # each row's command by its name as curves are matched (stripped, any case), numbered by first appearance
    names: dict[object, int] = {}
    normal: dict[str, int] = {}
    text = set(map(type, commands)) == {str}
    for raw in dict.fromkeys(commands if text else (c for c in commands if isinstance(c, str))):
        names[raw] = normal.setdefault(raw.strip().lower(), len(normal))
    if text:
        codes = np.fromiter(map(names.__getitem__, commands), dtype=np.intp, count=n)
    else:
        codes = np.fromiter((names[c] if isinstance(c, str) else -1 for c in commands), dtype=np.intp, count=n)
    if row_errors is not None:
        codes[[i for i, message in enumerate(error) if message is not None]] = -2
    for i in np.flatnonzero(codes == -1).tolist():  # null, a number, a list: not a command name
        error[i] = f"{_row_label(i, first_row, lines)}: {_unknown_command(commands[i])}"
    groups: dict[str, np.ndarray] = {}
    by_code = list(normal)
    present, first, _ = unique_stable(codes[codes >= 0])
    for k in np.argsort(first, kind="stable").tolist():
        code = int(present[k])
        groups[by_code[code]] = np.flatnonzero(codes == code)
    answers = Answers(n, list(range(first_row, first_row + n)), commands,
                      {name: jobs.get(name) for name in echo_names()}, status, error)
    for name, index in groups.items():
        command = COMMANDS.get(name)
        if command is None:
            message = _unknown_command(name)
            for i in index.tolist():
                error[i] = f"{_row_label(i, first_row, lines)}: {message}"
            continue
        part = _answer_command(command, index, jobs, resolver, error, first_row, lines)
        if part is not None:
            answers.parts.append(part)
    if error.count(None) != n:
        for i, message in enumerate(error):
            if message is not None:
                error[i] = bounded(message)
                status[i] = FAILED
    for part in answers.parts:
        if not part.feasible.all():
            for i in part.index[~part.feasible].tolist():
                if status[i] == OK:
                    status[i] = INFEASIBLE
    return answers


def _unknown_command(name: object) -> str:
    known = ", ".join(COMMANDS)
    if is_empty(name):
        return f"column 'command' is empty; give one of {known}"
    if not isinstance(name, str):
        return f"column 'command' must be text, got {shown(name)}"
    close = difflib.get_close_matches(name, list(COMMANDS), n=1) if len(name) <= 100 else []
    hint = f"did you mean {close[0]!r}? " if close else ""
    return f"unknown command {shown(name)}; {hint}batch runs {known}"


def _internal(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return f"internal error: {type(exc).__name__}{': ' + text if text else ''} (please report it with this row)"


def _answer_isolating_failures(command: Command, cases: Cases) -> CommandOutput:
    """``command.answer(cases)``; if it fails, each case alone, so that one bad case fails only its row.

    A case that still fails becomes an error row naming the internal error: every other row is answered.
    """
    try:
        return command.answer(cases)
    except Exception:
        pass
    pieces: list[CommandOutput | None] = []
    errors: list[str | None] = []
    for i in range(cases.size):
        one = Cases(1, {name: array[i : i + 1] for name, array in cases.values.items()}, cases.options)
        try:
            pieces.append(command.answer(one))
            errors.append((pieces[-1].errors or [None])[0])
        except Exception as exc:
            pieces.append(None)
            errors.append(_internal(exc))
    columns: dict[str, list[object]] = {r.name: [] for r in command.results}
    feasible = []
    for piece in pieces:
        for result in command.results:
            value = None if piece is None else piece.columns.get(result.name)
            if value is not None and not isinstance(value, str):
                value = list(value)[0] if len(value) else None
            columns[result.name].append(value)
        feasible.append(True if piece is None or piece.feasible is None else bool(np.asarray(piece.feasible)[0]))
    return CommandOutput(columns, np.array(feasible, dtype=bool), errors)


def _answer_command(
    command: Command,
    index: np.ndarray,
    jobs: Mapping[str, Sequence[object]],
    resolver: VehicleResolver,
    error: list[str | None],
    first_row: int,
    lines: Sequence[int] | None,
) -> Part | None:
    """Parse, resolve, deduplicate and answer the rows ``index`` of ``command``; errors go into ``error``.

    Each check runs on a whole column (per distinct text where cells repeat); a row keeps the message of
    the first check it fails: unknown columns, then the options in order, directories, vehicles.
    """
    index = np.asarray(index, dtype=np.intp)
    m = index.size
    positions = index.tolist()
    whole = m == len(error)  # every row of the table: the columns as they are
    bad = np.zeros(m, dtype=bool)

    def fail(j: int, message: str) -> None:
        i = positions[j]
        if error[i] is None:
            error[i] = f"{_row_label(i, first_row, lines)}: {message}"
            bad[j] = True

    def taken(cells: Sequence[object]) -> list[object]:
        return list(cells) if whole else list(map(cells.__getitem__, positions))

    for column, cells in jobs.items():
        if column == COMMAND or column in command.option_names:
            continue
        message = unknown_column_message(column, command)
        for j in _filled(taken(cells)).tolist():
            fail(j, message)
    values: dict[str, np.ndarray] = {}
    for option in command.options:
        array = empty_column(option, m)
        cells = jobs.get(option.name)
        if cells is not None:
            raws = taken(cells)
            if option.kind in NUMERIC_KINDS:  # plain numbers within range at C speed; the rest cell by cell
                for j in plain_numbers(option, raws, array):
                    raw = raws[j]
                    if not is_empty(raw):
                        _parse_into(array, j, option, raw, fail)
            elif set(map(type, raws)) == {str}:  # text cells (curves, vehicles, flags) repeat: each text once
                parsed: dict[str, object] = {}
                failed: dict[str, Exception] = {}
                texts = dict.fromkeys(raws)
                for raw in texts:
                    if is_empty(raw):
                        continue
                    try:
                        parsed[raw] = parse_cell(option, raw)
                    except (CellError, ValueError, TypeError, OverflowError, RecursionError) as exc:
                        failed[raw] = exc
                if len(parsed) == len(texts):  # every cell parsed
                    picked = list(map(parsed.__getitem__, raws))
                    if array.dtype == object:
                        array[:] = np.fromiter(picked, dtype=object, count=m)
                    else:
                        array[:] = picked
                else:
                    for j in _filled(raws).tolist():
                        raw = raws[j]
                        if raw in failed:
                            _fail_cell(fail, j, option, raw, failed[raw])
                        else:
                            array[j] = parsed[raw]
            else:  # JSON values: cell by cell
                for j, raw in enumerate(raws):
                    if not is_empty(raw):
                        _parse_into(array, j, option, raw, fail)
        if option.required:
            given = np.zeros(m, dtype=bool)
            if cells is not None:
                given[_filled(raws)] = True
            for j in np.flatnonzero(~given).tolist():
                fail(j, f"column {option.name!r} is required by {command.name}")
        values[option.name] = array
    directories = [o.name for o in command.options if o.kind == "directory"]
    directory = values[directories[0]] if directories else np.full(m, None, dtype=object)
    given_dirs = np.flatnonzero(_given(directory))
    for j in given_dirs.tolist():
        problem = resolver.directory_problem(directory[j])
        if problem is not None:
            fail(j, f"column {directories[0]!r}: {problem}")
    for option in command.options:
        if option.kind != "vehicle":
            continue
        specs = values[option.name]
        wanted = np.flatnonzero(_given(specs) & ~bad)
        if not wanted.size:
            continue
        found: dict[tuple[object, object], object] = {}
        if not given_dirs.size:  # one directory for all: a vehicle per distinct name
            keys = list(zip(specs[wanted].tolist(), itertools.repeat(None)))
        else:
            keys = list(zip(specs[wanted].tolist(), directory[wanted].tolist()))
        for key in dict.fromkeys(keys):
            try:
                found[key] = resolver.resolve(*key)
            except CellError as exc:
                found[key] = exc
        vehicles = list(map(found.__getitem__, keys))
        if any(isinstance(v, CellError) for v in found.values()):
            for j, vehicle in zip(wanted.tolist(), vehicles):
                if isinstance(vehicle, CellError):
                    specs[j] = None
                    fail(j, f"column {option.name!r}: {vehicle}")
            keep = [not isinstance(v, CellError) for v in vehicles]
            wanted = wanted[keep]
            vehicles = [v for v in vehicles if not isinstance(v, CellError)]
        specs[wanted] = np.fromiter(vehicles, dtype=object, count=len(vehicles))
    good = np.flatnonzero(~bad)
    if good.size == 0:
        return None
    if good.size < m:
        values = {name: array[good] for name, array in values.items()}
    keys = _dedup_key(values, command.options, good.size)
    first, inverse = unique_rows(keys)
    distinct = {name: array[first] for name, array in values.items()}
    output = _answer_isolating_failures(command, Cases(first.size, distinct, command.options))
    columns: dict[str, np.ndarray] = {}
    for result in command.results:
        produced = output.columns.get(result.name)
        if produced is None:
            produced = [None] * first.size
        columns[result.name] = _as_result(produced, result.type, first.size)[inverse]
    feasible = (np.ones(first.size, dtype=bool) if output.feasible is None
                else np.asarray(output.feasible, dtype=bool))[inverse]
    if output.errors is not None:
        for j, k in enumerate(inverse.tolist()):
            if output.errors[k]:
                fail(int(good[j]), output.errors[k])
    return Part(command, index[good], columns, feasible)


def _fail_cell(fail, j: int, option: Option, raw: object, exc: Exception) -> None:
    """Row ``j``'s cell of ``option`` cannot be parsed: the rule's message, or what no rule foresaw."""
    if isinstance(exc, CellError):
        fail(j, f"column {option.name!r}: {exc}")
    else:
        fail(j, f"column {option.name!r}: cannot be used ({type(exc).__name__}), got {shown(raw)}")


def _parse_into(array: np.ndarray, j: int, option: Option, raw: object, fail) -> None:
    """Parse one non-empty cell into ``array[j]``, or fail its row with the message."""
    try:
        array[j] = parse_cell(option, raw)
    except (CellError, ValueError, TypeError, OverflowError, RecursionError) as exc:
        _fail_cell(fail, j, option, raw, exc)

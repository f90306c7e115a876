"""Reading jobs and writing answers in chunks: CSV and JSON Lines.

Readers yield :class:`Chunk` objects of at most ``size`` rows straight from
the stream, so that memory does not grow with the number of rows; turning a
chunk into columns (:func:`decode`) and answers into text
(:func:`format_csv`, :func:`format_jsonl`) happens wherever the chunk is
answered (a worker process).

Input rules
-----------
* CSV: UTF-8 (a byte-order mark is skipped); the first line names the
  columns and must include ``command``; names are stripped of spaces and may
  appear once. Blank lines are skipped (they are not jobs). A row with fewer
  cells than the header has its missing cells empty; one with more is an
  error row.
* JSON Lines: one JSON object per line; blank lines are skipped; a line that
  is not a JSON object is an error row. ``null`` is an empty cell.
* ``row`` is the 1-based number of the job (data rows of a CSV, non-blank
  lines of JSON Lines); messages also name the line of the file.

Output rules
------------
* CSV: the fixed header of :func:`ffplan.batch.core.output_columns`; floats
  in full precision (``repr``: they read back to the same number), NaN and
  None as an empty cell, booleans ``true``/``false``, echoes as given.
* JSON Lines: per row ``row``, ``command``, ``in_<option>`` for the options
  of its command (null where not given), ``status``, ``error``, and its
  command's result keys (null where there is none); NaN → null.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import TextIO

import numpy as np

from ffplan.batch.core import (
    COMMAND,
    ECHO_PREFIX,
    ERROR,
    ROW,
    STATUS,
    Answers,
    echo_names,
    output_columns,
    result_types,
)
from ffplan.batch.registry import COMMANDS, is_empty
from ffplan.errors import InputError
from ffplan.jsonable import to_jsonable

__all__ = ["FORMATS", "Chunk", "read_csv", "read_jsonl", "decode", "csv_header", "format_csv", "format_jsonl",
           "format_chunk"]

FORMATS = ("csv", "jsonl")


@dataclass
class Chunk:
    """Rows of input as read: CSV rows (lists of cells, with the header) or JSON Lines (the text of each line)."""

    format: str
    header: tuple[str, ...] | None
    rows: list
    first_row: int
    lines: list[int]
    position: int = 0  # bytes of the input consumed when the chunk was complete (for progress), or 0


def _source_error(name: str, line: int | None, exc: Exception) -> InputError:
    where = f"{name}: line {line}" if line else name
    if isinstance(exc, UnicodeDecodeError):
        return InputError(f"{where}: not UTF-8 text ({exc.reason} at byte {exc.start} of a block)")
    return InputError(f"{where}: {exc}")


def _checked_header(cells: list[str], name: str) -> tuple[str, ...]:
    header = tuple(cell.strip() for cell in cells)
    for k, column in enumerate(header, start=1):
        if not column:
            raise InputError(f"{name}: header column {k} has no name")
    seen: set[str] = set()
    for column in header:
        if column in seen:
            raise InputError(f"{name}: header names column {column!r} twice")
        seen.add(column)
    if COMMAND not in header:
        raise InputError(f"{name}: the header has no 'command' column; the first line must name the columns, "
                         f"e.g. command,vehicle,gap (got {','.join(header)})")
    return header


def read_csv(stream: TextIO, size: int, *, name: str = "input",
             position: Callable[[], int] | None = None) -> tuple[tuple[str, ...] | None, Iterator[Chunk]]:
    """The header of a CSV stream (None when empty) and an iterator over its chunks of ``size`` rows.

    Raises
    ------
    InputError
        For a header without ``command``, a nameless or repeated column, text
        that is not UTF-8 or a line the csv module cannot read (exit 2).
    """
    reader = csv.reader(stream, strict=False)
    try:
        first = next((cells for cells in reader if cells), None)
    except (csv.Error, UnicodeDecodeError) as exc:
        raise _source_error(name, reader.line_num, exc) from None
    if first is None:
        raise InputError(f"{name}: empty; a CSV of jobs starts with a header naming its columns, e.g. command,vehicle,gap")
    header = _checked_header(first, name)

    def chunks() -> Iterator[Chunk]:
        row = 1
        rows: list[list[str]] = []
        lines: list[int] = []
        last = reader.line_num
        try:
            for cells in reader:
                start, last = last + 1, reader.line_num
                if not cells or (len(cells) == 1 and not cells[0].strip()):
                    continue
                rows.append(cells)
                lines.append(start)
                if len(rows) == size:
                    yield Chunk("csv", header, rows, row, lines, position() if position else 0)
                    row += len(rows)
                    rows, lines = [], []
        except (csv.Error, UnicodeDecodeError) as exc:
            raise _source_error(name, reader.line_num, exc) from None
        if rows:
            yield Chunk("csv", header, rows, row, lines, position() if position else 0)

    return header, chunks()


def read_jsonl(stream: TextIO, size: int, *, name: str = "input",
               position: Callable[[], int] | None = None) -> Iterator[Chunk]:
    """Chunks of ``size`` non-blank lines of a JSON Lines stream (parsed later, by :func:`decode`)."""
    row = 1
    rows: list[str] = []
    lines: list[int] = []
    number = 0
    try:
        for number, text in enumerate(stream, start=1):
            if not text.strip():
                continue
            rows.append(text)
            lines.append(number)
            if len(rows) == size:
                yield Chunk("jsonl", None, rows, row, lines, position() if position else 0)
                row += len(rows)
                rows, lines = [], []
    except UnicodeDecodeError as exc:
        raise _source_error(name, number + 1, exc) from None
    if rows:
        yield Chunk("jsonl", None, rows, row, lines, position() if position else 0)


def decode(chunk: Chunk) -> tuple[dict[str, list[object]], list[str | None] | None]:
    """The job columns of a chunk and the rows found malformed while reading it (None if none)."""
    n = len(chunk.rows)
    errors: list[str | None] = [None] * n
    if chunk.format == "csv":
        header = chunk.header or ()
        width = len(header)
        rows = chunk.rows
        for r, cells in enumerate(rows):
            if len(cells) != width:
                if len(cells) > width:
                    errors[r] = (f"{len(cells)} cells, but the header names {width} columns "
                                 f"(quote a cell that contains a comma)")
                    rows[r] = cells[:width]
                else:
                    rows[r] = cells + [""] * (width - len(cells))
        columns = {name: list(cells) for name, cells in zip(header, zip(*rows))} if rows else {h: [] for h in header}
    else:
        objects: list[dict[str, object]] = []
        for r, text in enumerate(chunk.rows):
            try:
                value = json.loads(text)
            except ValueError as exc:
                errors[r] = f"not valid JSON ({exc.msg} at column {exc.colno})"
                value = {}
            if not isinstance(value, dict):
                if errors[r] is None:
                    errors[r] = f"must be a JSON object of column: value, got {type(value).__name__}"
                value = {}
            objects.append(value)
        keys: dict[str, None] = {}
        for value in objects:
            keys.update(dict.fromkeys(value))
        columns = {key: [value.get(key) for value in objects] for key in keys}
    return columns, (errors if any(errors) else None)


# --------------------------------------------------------------------------- output


def _text(value: object) -> str:
    """A CSV cell of an echoed input or a text result."""
    if value is None:
        return ""
    if isinstance(value, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    if isinstance(value, (dict, list)):
        return json.dumps(value, ensure_ascii=False)
    return str(value)


def _cells(values: np.ndarray, kind: str) -> list[str]:
    """CSV cells of a result array of a declared type."""
    if kind == "float":
        cells = list(map(float.__repr__, values.tolist()))
        missing = np.isnan(values)
        if missing.any():
            for j in np.flatnonzero(missing).tolist():
                cells[j] = ""
        return cells
    return [_text(v) for v in values.tolist()]


def csv_header() -> str:
    """The header line of batch CSV output."""
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerow(output_columns())
    return buffer.getvalue()


def format_csv(answers: Answers) -> str:
    """CSV lines (no header) of the answers, one per row."""
    n = answers.size
    blank = [""] * n
    columns: list[list[str]] = [list(map(str, answers.rows)), [_text(v) for v in answers.commands]]
    for name in echo_names():
        column = answers.echo.get(name)
        columns.append(blank if column is None else [_text(v) for v in column])
    columns.append(answers.status)
    columns.append([_text(v) for v in answers.error])
    types = result_types()
    filled: dict[str, list[str]] = {}
    for part in answers.parts:
        whole = part.index.size == n
        for name, values in part.columns.items():
            cells = _cells(values, types[name])
            if whole:
                filled[name] = cells
                continue
            target = filled.get(name)
            if target is None:
                target = filled[name] = [""] * n
            for i, cell in zip(part.index.tolist(), cells):
                target[i] = cell
    columns.extend(filled.get(name, blank) for name in types)
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerows(zip(*columns))
    return buffer.getvalue()


_json_value = to_jsonable  # one JSON conversion (ffplan.jsonable)


def format_jsonl(answers: Answers) -> str:
    """JSON Lines of the answers: each row with the keys of its command only."""
    n = answers.size
    results: list[dict[str, object] | None] = [None] * n
    for part in answers.parts:
        names = list(part.columns)
        lists = []
        for name in names:
            values = part.columns[name]
            items = values.tolist()
            if values.dtype.kind == "f":
                items = [None if x != x or x in (math.inf, -math.inf) else x for x in items]
            else:
                items = [_json_value(v) for v in items]
            lists.append(items)
        for i, row in zip(part.index.tolist(), zip(*lists)):
            results[i] = dict(zip(names, row))
    echo = {name: answers.echo.get(name) for name in echo_names()}
    lines = []
    for i in range(n):
        raw = answers.commands[i]
        command = COMMANDS.get(raw.strip()) if isinstance(raw, str) else None
        record: dict[str, object] = {ROW: answers.rows[i], COMMAND: raw}
        if command is not None:
            names = [o.name for o in command.options]
        else:
            names = [name for name, column in echo.items() if column is not None and not is_empty(column[i])]
        for name in names:
            column = echo.get(name)
            value = None if column is None else column[i]
            record[ECHO_PREFIX + name] = None if is_empty(value) else _json_value(value)
        record[STATUS] = answers.status[i]
        record[ERROR] = answers.error[i]
        if command is not None:
            found = results[i] or {}
            for result in command.results:
                record[result.name] = found.get(result.name)
        lines.append(json.dumps(record, ensure_ascii=False, allow_nan=False))
    return "\n".join(lines) + "\n" if lines else ""


def format_chunk(answers: Answers, output_format: str) -> str:
    """The text of the answers in ``output_format`` (``csv``: without the header)."""
    return format_csv(answers) if output_format == "csv" else format_jsonl(answers)

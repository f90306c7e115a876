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
  lines of JSON Lines); messages also name the line of the file where the
  row starts (a quoted CSV cell may span lines).
* Rows fail alone: a row the csv module cannot read, a cell longer than
  :data:`MAX_CELL` characters, a JSON integer of more than
  :data:`MAX_DIGITS` digits, JSON nested too deeply for the parser, a line
  that is not a JSON object — each is one error row, and every other row is
  answered. Only text that is not UTF-8 stops the run (exit 2), naming the
  line of the bad byte: a block that does not decode whole is decoded line
  by line, and the rows before the bad line are answered first.

Reading is column-wise where the text allows it: the input is read in blocks
of whole lines (:data:`BLOCK_BYTES`); a block without quotes, NUL or a lone
``\r`` is decoded at once and its lines are split at every comma in one pass
(:func:`decode`), which is what the csv module does with such lines; any
other block goes through the csv module line by line (a quoted cell may span
lines and blocks). :data:`FAST` = False reads everything through the csv
module (the reference the tests hold the fast path to).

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
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from itertools import repeat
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
from ffplan.batch.registry import COMMANDS, is_empty, unique_stable
from ffplan.errors import InputError
from ffplan.jsonable import to_jsonable
from ffplan.validation import quote

__all__ = ["FORMATS", "Chunk", "read_csv", "read_jsonl", "decode", "csv_header", "format_csv", "format_jsonl",
           "format_chunk"]

FORMATS = ("csv", "jsonl")


@dataclass
class Chunk:
    """Rows of input as read: CSV rows (lists of cells, or a plain line as one text that :func:`decode` splits
    at its commas; with the header) or JSON Lines (the text of each line)."""

    format: str
    header: tuple[str, ...] | None
    rows: list
    first_row: int
    lines: list[int]
    position: int = 0  # bytes of the input consumed when the chunk was complete (for progress), or 0


#: The longest cell that can be a value (a profile path is at most a few thousand characters); a longer one makes
#: its row an error row (a CSV of one 200 KB cell is not a reason to refuse the whole file).
MAX_CELL = 4096
#: The most digits a JSON integer may have (Python's own limit of int ↔ text conversions); more: an error row.
MAX_DIGITS = 4300
#: The csv module's limit of one field (a row with a longer one is an error row; the file is still read).
_FIELD_LIMIT = 1 << 30


class _TooManyDigits(ValueError):
    def __init__(self, digits: int) -> None:
        super().__init__(f"a number with {digits} digits (at most {MAX_DIGITS})")


def _json_int(text: str) -> int:
    digits = len(text) - (text[:1] == "-")
    if digits > MAX_DIGITS:
        raise _TooManyDigits(digits)
    return int(text)


def _source_error(name: str, line: int | None, exc: Exception) -> InputError:
    where = f"{name}: line {line}" if line else name
    if isinstance(exc, UnicodeDecodeError):
        return InputError(f"{where}: not UTF-8 text ({exc.reason} at byte {exc.start + 1} of the line); "
                          f"save the file as UTF-8")
    return InputError(f"{where}: {exc}")


#: Whether CSV is read, decoded and written column-wise where the text allows it (False: cell by cell with the
#: csv module throughout, the reference the fast path is tested against).
FAST = True

#: Bytes asked of the input per read (a block of whole lines is split and decoded at once).
BLOCK_BYTES = 1 << 18


class _Feed:
    """The raw lines of a binary stream, read in blocks of whole lines.

    A block ends at a ``\\n`` (or at the end of the stream), so a ``\\r\\n`` is never cut in two; the lines
    of a block are split off one at a time (:meth:`line`) only where a reader needs them so, and the rest
    of a block is handed over whole (:meth:`rest`). Memory holds one block, whatever the length of the
    stream.
    """

    def __init__(self, buffer) -> None:
        self._read = getattr(buffer, "read1", None) or buffer.read
        self._tail: list[bytes] = []  # bytes read after the last \n
        self._lines: deque[bytes] = deque()  # lines split off a block and not yet handed out
        self._eof = False

    def _block(self) -> bytes:
        while not self._eof:
            data = self._read(BLOCK_BYTES)
            if not data:
                self._eof = True
                break
            cut = data.rfind(b"\n") + 1
            if cut == 0:  # no line end yet: keep it all
                self._tail.append(data)
                continue
            whole = b"".join([*self._tail, data[:cut]]) if self._tail else data[:cut]
            self._tail = [data[cut:]] if cut < len(data) else []
            return whole
        whole = b"".join(self._tail)
        self._tail = []
        return whole

    def line(self) -> bytes:
        """The next line with its end (``b""`` at the end of the stream)."""
        if not self._lines:
            block = self._block()
            if not block:
                return b""
            self._lines.extend(block.splitlines(keepends=True))
        return self._lines.popleft()

    def rest(self) -> bytes:
        """The lines of the current block not yet handed out, or the next block (``b""`` at the end)."""
        if self._lines:
            data = b"".join(self._lines)
            self._lines.clear()
            return data
        return self._block()

    def push(self, data: bytes) -> None:
        """Give back ``data`` (whole lines, as :meth:`rest` returned them) to be read line by line."""
        self._lines.extend(data.splitlines(keepends=True))


class _Lines:
    """The lines of a text stream, one at a time, with the number of the last one read (1-based).

    A :class:`io.TextIOWrapper` is read through its binary buffer and each line decoded alone, so that a byte
    that is not UTF-8 is reported on its own line (a text stream decodes in blocks of thousands of lines). A
    line ends at ``\\n``, ``\\r\\n`` or ``\\r``, as in a text stream opened with ``newline=""``; a byte-order mark
    at the start is skipped.

    Through the binary buffer, :meth:`block` also hands over many lines at once as one text (the CSV reader's
    fast path), where they decode as a whole.
    """

    def __init__(self, stream: TextIO, name: str) -> None:
        self.number = 0
        self.name = name
        buffer = getattr(stream, "buffer", None) if isinstance(stream, io.TextIOWrapper) else None
        self.feed = _Feed(buffer) if buffer is not None else None
        self._source = iter(stream) if buffer is None else None
        self._first = True

    def _decode(self, piece: bytes) -> str:
        try:
            text = piece.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise _source_error(self.name, self.number + 1, exc) from None
        if self._first:
            text = text.removeprefix("\ufeff")
            self._first = False
        return text

    def __iter__(self) -> "_Lines":
        return self

    def __next__(self) -> str:
        if self.feed is not None:
            piece = self.feed.line()
            if not piece:
                raise StopIteration
            text = self._decode(piece)
        else:
            text = next(self._source)
        self.number += 1
        return text

    def block(self) -> tuple[str | None, bytes]:
        """The next lines as one text without line ends (``\\n`` between them), or (None, their bytes).

        The text is given only where every line of it is a CSV row the csv module would split at each comma
        and nothing else: no quote, no NUL, no ``\\r`` but in ``\\r\\n``, UTF-8 throughout, after the first
        line of the stream; the lines are then counted as read. Otherwise the bytes are returned, not counted:
        give them back (:meth:`_Feed.push`) to be read line by line. ``(None, b"")`` at the end of the stream.
        """
        if self.feed is None:
            return None, b""
        data = self.feed.rest()
        if not data:
            return None, data
        if self._first or b'"' in data or b"\x00" in data or len(data) > _FIELD_LIMIT:
            return None, data
        if b"\r" in data:
            if data.count(b"\r") != data.count(b"\r\n"):
                return None, data
            plain = data.replace(b"\r\n", b"\n")
        else:
            plain = data
        try:
            text = plain.decode("utf-8")
        except UnicodeDecodeError:
            return None, data
        if text.endswith("\n"):
            text = text[:-1]
        self.number += text.count("\n") + 1
        return text, data


def _checked_header(cells: list[str], name: str) -> tuple[str, ...]:
    header = tuple(cell.strip() for cell in cells)
    for k, column in enumerate(header, start=1):
        if not column:
            raise InputError(f"{name}: header column {k} has no name")
        if len(column) > 100:
            raise InputError(f"{name}: header column {k} is a name of {len(column)} characters; "
                             f"column names are option names such as gap or max_steer")
    seen: set[str] = set()
    for column in header:
        if column in seen:
            raise InputError(f"{name}: header names column {quote(column)} twice")
        seen.add(column)
    if COMMAND not in header:
        shown = quote(",".join(header))
        hint = "; JSON Lines are read with --input-format jsonl" if header and header[0].lstrip().startswith(("{", "[")) \
            else ""
        raise InputError(f"{name}: the header has no 'command' column; the first line must name the columns, "
                         f"e.g. command,vehicle,gap (got {shown}){hint}")
    return header


class _Row(list):
    """The cells of a CSV row, and why it cannot be a job (``problem``), or None."""

    problem: str | None = None


class _Taken:
    """The lines a CSV reader takes from :class:`_Lines`: their quote count since :meth:`reset`, and whether
    the stream ended while they were taken."""

    def __init__(self, lines: _Lines) -> None:
        self.lines = lines
        self.quotes = 0
        self.ended = False

    def reset(self) -> None:
        self.quotes, self.ended = 0, False

    def __iter__(self) -> "_Taken":
        return self

    def __next__(self) -> str:
        try:
            text = next(self.lines)
        except StopIteration:
            self.ended = True
            raise
        self.quotes += text.count('"')
        return text


def _csv_rows(lines: _Lines) -> Iterator[tuple[int, list[str]]]:
    """(line where the row starts, cells) of each row; a row the csv module cannot read is a :class:`_Row`
    with a problem, and reading goes on with the next line.

    A quoted cell never closed runs to the end of the stream (the csv module, not strict, ends it there): that
    row is a problem naming the line the quote opens on and the lines it took in, not a cell holding the rest
    of the file.
    """
    previous = csv.field_size_limit()
    csv.field_size_limit(_FIELD_LIMIT)
    taken = _Taken(lines)
    try:
        reader = csv.reader(taken, strict=False)
        while True:
            start = lines.number + 1
            taken.reset()
            try:
                cells = next(reader)
            except StopIteration:
                return
            except csv.Error as exc:
                row = _Row()
                row.problem = f"not a CSV row ({exc})"
                yield start, row
                continue
            if taken.ended and taken.quotes % 2 and lines.number > start:
                # quotes pair up (open and close, "" inside): an odd count that ran into the end is one left open
                row = _Row()
                row.problem = (f"not a CSV row (a quote opened on line {start} is never closed: lines "
                               f"{start}-{lines.number}, the rest of the input, would be one cell)")
                yield start, row
                continue
            yield start, cells
    finally:
        csv.field_size_limit(previous)


def read_csv(stream: TextIO, size: int, *, name: str = "input",
             position: Callable[[], int] | None = None) -> tuple[tuple[str, ...] | None, Iterator[Chunk]]:
    """The header of a CSV stream (None when empty) and an iterator over its chunks of ``size`` rows.

    Raises
    ------
    InputError
        For a header without ``command``, a nameless or repeated column or
        text that is not UTF-8 (exit 2; the message names the line).
    """
    lines = _Lines(stream, name)
    rows_of = _csv_rows(lines)
    first = None
    for start, cells in rows_of:
        if isinstance(cells, _Row):
            raise InputError(f"{name}: line {start}: the header is {cells.problem}")
        if cells:
            first = cells
            break
    if first is None:
        raise InputError(f"{name}: empty; a CSV of jobs starts with a header naming its columns, e.g. command,vehicle,gap")
    header = _checked_header(first, name)

    def chunks() -> Iterator[Chunk]:
        row = 1
        rows: list = []
        lines_of: list[int] = []
        fast = FAST and lines.feed is not None
        while True:
            if fast:  # a block of plain lines: kept as text, split into cells by decode()
                base = lines.number
                text, data = lines.block()
                if text is not None:
                    pieces = text.split("\n")
                    if all(map(str.strip, pieces)):
                        numbers: list[int] | range = range(base + 1, base + 1 + len(pieces))
                    else:  # blank lines are not jobs
                        numbers = [base + 1 + k for k, piece in enumerate(pieces) if piece.strip()]
                        pieces = [piece for piece in pieces if piece.strip()]
                    at = 0
                    while at < len(pieces):
                        room = size - len(rows)
                        rows.extend(pieces[at : at + room])
                        lines_of.extend(numbers[at : at + room])
                        at += room
                        if len(rows) == size:
                            yield Chunk("csv", header, rows, row, lines_of, position() if position else 0)
                            row += len(rows)
                            rows, lines_of = [], []
                    continue
                if not data:
                    break
                # quotes, a lone \r, a byte that is not UTF-8, ...: these lines through the csv module
                target = lines.number + len(data.splitlines())
                lines.feed.push(data)
            else:
                target = None
            for start, cells in rows_of:
                if not isinstance(cells, _Row) and (not cells or (len(cells) == 1 and not cells[0].strip())):
                    pass
                else:
                    rows.append(cells)
                    lines_of.append(start)
                    if len(rows) == size:
                        yield Chunk("csv", header, rows, row, lines_of, position() if position else 0)
                        row += len(rows)
                        rows, lines_of = [], []
                if target is not None and lines.number >= target:
                    break
            else:
                break
        if rows:
            yield Chunk("csv", header, rows, row, lines_of, position() if position else 0)

    return header, chunks()


def read_jsonl(stream: TextIO, size: int, *, name: str = "input",
               position: Callable[[], int] | None = None) -> Iterator[Chunk]:
    """Chunks of ``size`` non-blank lines of a JSON Lines stream (parsed later, by :func:`decode`).

    Raises
    ------
    InputError
        For text that is not UTF-8 (exit 2; the message names the line).
    """
    row = 1
    rows: list[str] = []
    lines: list[int] = []
    source = _Lines(stream, name)
    for text in source:
        if not text.strip():
            continue
        rows.append(text)
        lines.append(source.number)
        if len(rows) == size:
            yield Chunk("jsonl", None, rows, row, lines, position() if position else 0)
            row += len(rows)
            rows, lines = [], []
    if rows:
        yield Chunk("jsonl", None, rows, row, lines, position() if position else 0)


def _long_cell(cells, names) -> str | None:
    """Why a row with a cell longer than :data:`MAX_CELL` is not a job, or None."""
    for name, cell in zip(names, cells):
        if isinstance(cell, str) and len(cell) > MAX_CELL:
            return f"column {quote(name)}: a cell of {len(cell)} characters (at most {MAX_CELL})"
    return None


class _DuplicateKey(ValueError):
    """A JSON object names a key twice (which value was meant? A CSV header naming a column twice is refused too)."""


def _object(pairs: list[tuple[str, object]]) -> dict[str, object]:
    """A JSON object from its pairs, refusing a key given twice (json.loads would keep the last silently)."""
    value = dict(pairs)
    if len(value) != len(pairs):
        seen: set[str] = set()
        twice = next(key for key, _ in pairs if key in seen or seen.add(key))
        raise _DuplicateKey(f"column {quote(twice)} given twice")
    return value


def _parse_json(text: str) -> tuple[object, str | None]:
    """A JSON Lines line as a value, or ({}, why it is not one)."""
    try:
        return json.loads(text, parse_int=_json_int, object_pairs_hook=_object), None
    except (_TooManyDigits, _DuplicateKey) as exc:
        return {}, f"not a usable JSON line ({exc})"
    except RecursionError:
        return {}, "not a usable JSON line (nested too deeply)"
    except ValueError as exc:
        msg, colno = getattr(exc, "msg", str(exc)), getattr(exc, "colno", None)
        return {}, f"not valid JSON ({msg} at column {colno})" if colno else f"not valid JSON ({msg})"


def _plain_columns(rows: list, header: tuple[str, ...]) -> dict[str, list[str]] | None:
    """The columns of a chunk whose rows are all plain lines (text) of exactly one cell per column, each
    at most :data:`MAX_CELL` characters, split at once; None for any other chunk."""
    n, width = len(rows), len(header)
    if not n or set(map(type, rows)) != {str} or max(map(len, rows)) > MAX_CELL:
        return None
    if list(map(str.count, rows, repeat(","))).count(width - 1) != n:
        return None
    cells = ",".join(rows).split(",")
    return {name: cells[k::width] for k, name in enumerate(header)}


def decode(chunk: Chunk) -> tuple[dict[str, list[object]], list[str | None] | None]:
    """The job columns of a chunk and the rows found malformed while reading it (None if none)."""
    n = len(chunk.rows)
    errors: list[str | None] = [None] * n
    if chunk.format == "csv":
        header = chunk.header or ()
        width = len(header)
        rows = chunk.rows
        columns = _plain_columns(rows, header) if FAST else None
        if columns is not None:
            return columns, None
        for r, cells in enumerate(rows):
            if type(cells) is str:  # a plain line of the fast reader: the csv module would split it so
                rows[r] = cells.split(",")
        for r, cells in enumerate(rows):
            if isinstance(cells, _Row):
                problem = cells.problem
            else:  # text cells of the csv module: their lengths looked at in C first
                problem = _long_cell(cells, header) if max(map(len, cells), default=0) > MAX_CELL else None
            if problem is not None:
                errors[r] = problem
                rows[r] = [""] * width
                continue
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
            value, errors[r] = _parse_json(text)
            if isinstance(value, dict) and errors[r] is None:
                long_key = next((key for key in value if len(key) > 100), None)
                problem = (f"a column name of {len(long_key)} characters" if long_key is not None
                           else _long_cell(value.values(), value.keys()))
                if problem is not None:
                    errors[r], value = problem, {}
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
        return _float_cells(values)
    return _texts(values.tolist())


def _float_cells(values: np.ndarray) -> list[str]:
    """``repr`` of each float, NaN as an empty cell; each distinct value (by bit pattern) written once.

    ``repr`` of a float costs ~10 times a list look-up, and result columns repeat (a vehicle's wheelbase,
    R_min, a curve's k1): where at most half the values are distinct, the distinct ones are written and
    the cells picked from them.
    """
    values = np.asarray(values, dtype=float)
    n = values.size
    if FAST and n > 8 and 2 * unique_stable(values[:64].view(np.int64))[0].size <= min(n, 64):  # repeats in a sample
        bits, _, inverse = unique_stable(values.view(np.int64))
        if 2 * bits.size <= n:
            texts = list(map(float.__repr__, bits.view(np.float64).tolist()))
            for k in np.flatnonzero(np.isnan(bits.view(np.float64))).tolist():
                texts[k] = ""
            return list(map(texts.__getitem__, inverse.tolist()))
    cells = list(map(float.__repr__, values.tolist()))
    missing = np.isnan(values)
    if missing.any():
        for j in np.flatnonzero(missing).tolist():
            cells[j] = ""
    return cells


#: Cells of booleans and None (``_text``); looked up, not converted, where a column holds only these.
_FLAG_TEXT = {True: "true", False: "false", None: ""}


def _texts(items: list[object]) -> list[str]:
    """``[_text(v) for v in items]``: text as it is, None as blank, at C speed when that is all there is."""
    kinds = set(map(type, items))
    if kinds <= {str}:
        return items
    if kinds <= {str, type(None)}:
        return ["" if v is None else v for v in items]
    if kinds <= {bool, np.bool_, type(None)}:
        return list(map(_FLAG_TEXT.__getitem__, items))
    return [_text(v) for v in items]


def csv_header() -> str:
    """The header line of batch CSV output."""
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerow(output_columns())
    return buffer.getvalue()


def format_csv(answers: Answers) -> str:
    """CSV lines (no header) of the answers, one per row."""
    n = answers.size
    blank = [""] * n
    columns: list[list[str]] = [list(map(str, answers.rows)), _texts(list(answers.commands))]

    def echo(names: list[str]) -> None:
        for name in names:
            column = answers.echo.get(name)
            columns.append(blank if column is None else _texts(list(column)))

    echo(echo_names("first"))
    columns.append(answers.status)
    columns.append(blank if answers.error.count(None) == n else _texts(list(answers.error)))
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
    echo(echo_names("last"))
    return _csv_lines(columns, blank)


#: Characters that make the csv module quote a cell (the delimiter, the quote, line ends, NUL).
_QUOTED = (",", '"', "\n", "\r", "\x00")


def _csv_lines(columns: list[list[str]], blank: list[str]) -> str:
    """The bytes ``csv.writer(lineterminator="\\n").writerows(zip(*columns))`` writes, column-wise.

    A batch row has ~130 cells, most of them blank for a given command: columns blank in every
    row become runs of commas between the others, joined row by row with ``str.join``. Any
    column with a cell the csv module would quote (an error message with a comma, ...) sends the
    chunk to the csv module itself.
    """
    if not blank:
        return ""
    template, kept, where = [], [], set()
    for k, column in enumerate(columns):
        if column is not blank and any(column):
            try:
                text = "".join(column)
            except TypeError:  # not all text: the csv module's own conversions
                text = _QUOTED[0]
            if any(mark in text for mark in _QUOTED):
                kept = []
                break
            kept.append(column)
            where.add(k)
            template.append("," + "{}" if k else "{}")
        else:
            template.append("," if k else "")
    if not kept or len(columns) == 1:  # a cell to quote, or the csv module's rules for one-cell rows
        buffer = io.StringIO()
        csv.writer(buffer, lineterminator="\n").writerows(zip(*columns))
        return buffer.getvalue()
    if not FAST:
        line = "".join(template) + "\n"
        return "".join(map(line.format, *kept))
    # each row joined at commas: the kept columns, and before each one a constant cell of the commas of the
    # blank columns there but one (",".join writes that one); the same for the blank columns at the end
    parts: list = []
    gap = 0
    for k, column in enumerate(columns):
        if k in where:
            if gap:
                parts.append(repeat("," * (gap - 1)))
            parts.append(column)
            gap = 0
        else:
            gap += 1
    if gap:
        parts.append(repeat("," * (gap - 1)))
    return "\n".join(map(",".join, zip(*parts))) + "\n"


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
            lists.append(_json_value(values))  # a column at once (ffplan.jsonable's array path)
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

"""The column-wise batch reader and writer give the bytes of the cell-by-cell csv-module path, for any file.

The fast path (:data:`ffplan.batch.io.FAST`) reads blocks of plain lines and splits them at commas in one
pass, parses numbers in one pass, and writes rows by joining columns; the reference reads a text stream
line by line through the csv module and writes through a line template. Both are run in-process on the
same generated files (good rows, bad and blank cells, quoted cells with commas and line breaks, short and
long rows, blank lines, CRLF and lone CR line ends, a byte-order mark, JSON Lines), the fast one with tiny
read blocks and chunks so that quoted cells and chunks straddle block ends: the outputs must be the same
bytes, the summaries the same counts and messages.
"""

from __future__ import annotations

import io
import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import ffplan.batch.core as core
import ffplan.batch.io as batch_io
from ffplan.batch.registry import unique_rows, unique_stable
from ffplan.batch.runner import run_batch
from ffplan.errors import InputError

FAST_ENOUGH = settings(max_examples=40, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                                               HealthCheck.function_scoped_fixture])

GOOD = st.sampled_from([
    ["xmin", "car", "quintic", "2.4"],
    ["xmin", "truck", "cubic", ""],
    ["XMIN", "robot", "", "1"],
    [" xmin ", "car", "cosine", "0.75"],
    ["xmin", "car", "triangular", "1e0"],
    ["xmin", "", "quintic", "-0.0"],
])
CELL = st.one_of(
    st.sampled_from(["", " ", "2.4", "nan", "inf", "1e999", "-1", "0", "1_0", "abc", "car", "truck", "cubic",
                     "all", "a,b", 'say "hi"', "x\ny", "x\r\ny", "park", "moveoff", "xmim", "\u00e9", "\x1b[2J",
                     "v" * 5000, "3." + "1" * 4400]),
    st.text(alphabet=st.characters(codec="utf-8", exclude_categories=["Cs"], exclude_characters="\x00"),
            max_size=6),
)
BAD = st.builds(lambda good, k, cell: [*good[:k], cell, *good[k + 1:]], GOOD, st.integers(0, 3), CELL)
SHORT_OR_LONG = st.builds(lambda good, n, extra: (good + extra)[:n], GOOD, st.integers(1, 6),
                          st.lists(CELL, max_size=2))
ROW = st.one_of(GOOD, GOOD, BAD, SHORT_OR_LONG, st.just([]), st.just(["  "]))
HEADER = ["command", "vehicle", "curve", "offset"]


def _csv_text(header: list[str], rows: list[list[str]], crlf: bool) -> str:
    """A CSV file as a spreadsheet writes one: cells quoted where they must be, blank rows as blank lines."""
    end = "\r\n" if crlf else "\n"
    lines = []
    for cells in [header, *rows]:
        quoted = [f'"{c.replace(chr(34), chr(34) * 2)}"' if any(m in c for m in ',"\r\n') else c for c in cells]
        lines.append(",".join(quoted))
    return end.join(lines) + end


class _TextOnly:
    """A text stream that is not an io.TextIOWrapper: the reader takes it line by line (the reference path)."""

    def __init__(self, data: bytes) -> None:
        self._text = io.TextIOWrapper(io.BytesIO(data), encoding="utf-8-sig", newline="")

    def __iter__(self):
        return iter(self._text)


def _run(source, output_format: str, input_format: str, chunk_rows: int) -> tuple[str, object]:
    sink = io.StringIO()
    try:
        summary = run_batch(source, sink, input_format=input_format, output_format=output_format,
                            chunk_rows=chunk_rows)
    except InputError as exc:
        return sink.getvalue(), str(exc)
    return sink.getvalue(), (summary.rows, summary.ok, summary.infeasible, summary.errors, summary.first_errors)


def _both(monkeypatch, data: bytes, output_format: str, input_format: str = "csv",
          block: int = 7, chunk_rows: int = 3) -> tuple[tuple[str, object], tuple[str, object]]:
    """(fast, reference) outputs and summaries of one file."""
    with monkeypatch.context() as m:
        m.setattr(batch_io, "BLOCK_BYTES", block)
        fast = _run(io.TextIOWrapper(io.BytesIO(data), encoding="utf-8-sig", newline=""), output_format,
                    input_format, chunk_rows)
    with monkeypatch.context() as m:
        m.setattr(batch_io, "FAST", False)
        reference = _run(_TextOnly(data), output_format, input_format, 2048)
    return fast, reference


@FAST_ENOUGH
@given(rows=st.lists(ROW, min_size=1, max_size=12), crlf=st.booleans(), bom=st.booleans(),
       output_format=st.sampled_from(["csv", "jsonl"]), block=st.sampled_from([1, 7, 64, 1 << 18]),
       chunk_rows=st.sampled_from([1, 3, 2048]))
def test_csv_fast_path_writes_the_reference_bytes(monkeypatch, rows, crlf, bom, output_format, block, chunk_rows):
    data = ("\ufeff" if bom else "").encode() + _csv_text(HEADER, rows, crlf).encode()
    fast, reference = _both(monkeypatch, data, output_format, block=block, chunk_rows=chunk_rows)
    assert fast == reference
    jobs = sum(1 for r in rows if r and not (len(r) == 1 and not r[0].strip()))
    assert fast[1][0] == jobs  # count in = count out


@FAST_ENOUGH
@given(rows=st.lists(GOOD, min_size=1, max_size=6), lone_cr=st.integers(0, 6))
def test_lone_carriage_returns_end_lines_as_the_csv_module_reads_them(monkeypatch, rows, lone_cr):
    text = _csv_text(HEADER, rows, crlf=False)
    ends = [k for k, c in enumerate(text) if c == "\n"]
    k = ends[min(lone_cr, len(ends) - 1)]
    data = (text[:k] + "\r" + text[k + 1:]).encode()  # one line ends with a bare CR (old Mac files)
    for output_format in ("csv", "jsonl"):
        fast, reference = _both(monkeypatch, data, output_format)
        assert fast == reference


@FAST_ENOUGH
@given(rows=st.lists(st.one_of(GOOD, BAD), min_size=1, max_size=8),
       blank=st.sampled_from(["", "  ", "\t"]), null=st.booleans())
def test_jsonl_input_reads_as_before(monkeypatch, rows, blank, null):
    lines = []
    for cells in rows:
        record = {name: (None if null and cell == "" else cell) for name, cell in zip(HEADER, cells)}
        lines.append(json.dumps(record, ensure_ascii=False))
        lines.append(blank)
    data = ("\n".join(lines) + "\n").encode()
    for output_format in ("csv", "jsonl"):
        fast, reference = _both(monkeypatch, data, output_format, input_format="jsonl")
        assert fast == reference


@pytest.mark.parametrize("fmt", ["csv", "jsonl"])
@pytest.mark.parametrize("block", [1, 5, 1 << 18])
def test_a_bad_byte_stops_at_its_own_line_after_the_rows_before_it(monkeypatch, fmt, block):
    rows = ["command,vehicle,offset"] + [f"xmin,car,{1 + k / 10}" for k in range(9)]
    if fmt == "jsonl":
        rows = [json.dumps({"command": "xmin", "offset": 1 + k / 10}) for k in range(10)]
    data = ("\n".join(rows[:7]) + "\n").encode() + b"xmin,car,\xff2\n" + ("\n".join(rows[7:]) + "\n").encode()
    with monkeypatch.context() as m:
        m.setattr(batch_io, "BLOCK_BYTES", block)
        out, message = _run(io.TextIOWrapper(io.BytesIO(data), newline=""), "csv", fmt, 2)
    assert message == "input: line 8: not UTF-8 text (invalid start byte at byte 10 of the line); save the file as UTF-8"
    # the header and the chunks read before the bad line are written: 3 chunks of 2 of the 6 or 7 jobs before it
    assert out.count("\n") == 1 + 6


def test_one_pass_number_parsing_keeps_each_bad_cell_its_own_message(monkeypatch):
    rows = [["xmin", "car", "quintic", o] for o in ("2.4", "", "abc", "-1", "1e999", "nan", " 2.5 ", "1_0")]
    data = _csv_text(HEADER, rows, crlf=False).encode()
    fast, reference = _both(monkeypatch, data, "jsonl")
    assert fast == reference
    answers = [json.loads(line) for line in fast[0].splitlines()]
    assert [a["status"] for a in answers] == ["ok", "ok", "error", "error", "error", "error", "ok", "ok"]
    assert answers[2]["error"] == "row 3 (line 4): column 'offset': must be a number of metres, got 'abc'"
    assert answers[6]["offset"] == 2.5 and answers[7]["offset"] == 10.0


def test_unique_rows_orders_cases_as_numpy_unique_does():
    rng = np.random.default_rng(3)
    for width in (1, 2, 4):
        keys = rng.integers(-3, 3, size=(500, width)).astype(np.int64)
        keys[::7, 0] = np.array([-0.0]).view(np.int64)[0]  # a sign bit: negative as int64
        _, want_first, want_inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
        first, inverse = unique_rows(keys)
        assert np.array_equal(first, want_first) and np.array_equal(inverse, want_inverse.reshape(-1))


@given(values=st.lists(st.integers(-2**63, 2**63 - 1) | st.integers(-3, 3), max_size=60))
def test_unique_stable_answers_as_numpy_unique_does(values):
    array = np.array(values, dtype=np.int64)
    want = np.unique(array, return_index=True, return_inverse=True)
    got = unique_stable(array)
    assert len(got) == 3
    for a, b in zip(got, want):
        assert np.array_equal(a, b.reshape(-1))


def test_repeated_float_results_are_written_as_repr_once_per_value():
    values = np.array([2.86, -0.0, 0.0, np.nan, 2.86, 1e-7, 1e16, 2.86, -0.0, 0.1 + 0.2, np.nan, 0.0])
    assert batch_io._float_cells(values) == ["" if v != v else repr(v) for v in values.tolist()]

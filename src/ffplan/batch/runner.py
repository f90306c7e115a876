"""A batch run from a stream of jobs to a stream of answers: what ``ffplan batch`` calls.

The command line opens the files, calls :func:`run_batch` and prints the
summary; everything between is here and in the modules it calls.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TextIO

from ffplan.batch.core import FAILED, INFEASIBLE, OK, header_warnings
from ffplan.batch.io import csv_header, read_csv, read_jsonl
from ffplan.batch.parallel import CHUNK_ROWS, Done, Settings, answer_chunks

__all__ = ["Summary", "run_batch", "EXIT_ALL_ANSWERED", "EXIT_SOME_ERRORS"]

#: Every row answered (ok or infeasible).
EXIT_ALL_ANSWERED = 0
#: Every row answered, but some are error rows (bad input in those rows).
EXIT_SOME_ERRORS = 1


@dataclass
class Summary:
    """Counts of a run, and the first error messages."""

    rows: int = 0
    ok: int = 0
    infeasible: int = 0
    errors: int = 0
    elapsed: float = 0.0
    first_errors: list[str] = field(default_factory=list)
    started: float = field(default_factory=time.perf_counter, repr=False)

    def add(self, done: Done, keep: int = 3) -> None:
        self.rows += done.rows
        self.ok += done.counts[OK]
        self.infeasible += done.counts[INFEASIBLE]
        self.errors += done.counts[FAILED]
        room = keep - len(self.first_errors)
        if room > 0:
            self.first_errors.extend(done.errors[:room])
        self.elapsed = time.perf_counter() - self.started

    @property
    def exit_code(self) -> int:
        """0 when no row is an error row, 1 otherwise (every row is answered either way)."""
        return EXIT_ALL_ANSWERED if self.errors == 0 else EXIT_SOME_ERRORS

    @property
    def rate(self) -> float:
        return self.rows / self.elapsed if self.elapsed > 0 else 0.0

    def line(self) -> str:
        """``20000 rows: 19870 ok, 120 infeasible, 10 errors in 3.21 s (6231 rows/s)``."""
        return (f"{self.rows} rows: {self.ok} ok, {self.infeasible} infeasible, {self.errors} "
                f"error{'s' if self.errors != 1 else ''} in {self.elapsed:.2f} s ({self.rate:.0f} rows/s)")


def run_batch(
    source: TextIO,
    sink: TextIO,
    *,
    input_format: str = "csv",
    output_format: str = "csv",
    jobs: int = 1,
    vehicles_dir: str | os.PathLike[str] | None = None,
    name: str = "input",
    position: Callable[[], int] | None = None,
    on_chunk: Callable[[Summary, int], None] | None = None,
    on_warning: Callable[[str], None] | None = None,
    chunk_rows: int = CHUNK_ROWS,
) -> Summary:
    """Answer every job of ``source`` onto ``sink``, chunk by chunk, in input order.

    Parameters
    ----------
    source, sink : text streams
        ``source`` opened with ``newline=""`` for CSV.
    input_format, output_format : {"csv", "jsonl"}
    jobs : int
        Processes (1: this one). The output does not depend on it.
    vehicles_dir : path, optional
        Profiles directory for rows without a ``vehicles_dir`` cell.
    name : str
        The source's name, for messages.
    position : callable, optional
        Bytes of the source consumed so far (for progress).
    on_chunk : callable, optional
        Called with the summary so far and the position after each chunk is written.
    on_warning : callable, optional
        Called with each warning about the input's header, before any row is answered.

    Raises
    ------
    ffplan.errors.InputError
        When the input cannot be read as a batch file (exit 2).
    """
    if input_format == "csv":
        header, chunks = read_csv(source, chunk_rows, name=name, position=position)
        for warning in header_warnings(header or ()):
            if on_warning is not None:
                on_warning(warning)
    else:
        chunks = read_jsonl(source, chunk_rows, name=name, position=position)
    summary = Summary()
    if output_format == "csv":
        sink.write(csv_header())
    for done in answer_chunks(chunks, Settings.here(output_format, vehicles_dir), jobs):
        sink.write(done.text)
        summary.add(done)
        if on_chunk is not None:
            on_chunk(summary, done.position)
    summary.elapsed = time.perf_counter() - summary.started
    return summary

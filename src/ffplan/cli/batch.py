"""``ffplan batch``: many jobs from a CSV or JSON Lines file, answered in one process run.

Reads, calls :func:`ffplan.batch.run_batch`, writes; nothing else. Exit
codes: 0 every row answered (``ok`` or ``infeasible``), 1 every row answered
but some are ``error`` rows, 2 the batch could not run (an unreadable file, a
header without ``command``, a bad option), 130 interrupted (SIGINT, SIGTERM or SIGHUP; no
output file is written). When the reader of stdout goes away before every row is written
(``ffplan batch big.csv | head -3``) the process ends by SIGPIPE, as the single commands do
(exit status 141 in a shell; 141 is also the exit code where SIGPIPE does not exist).
"""

from __future__ import annotations

import contextlib
import io
import os
import stat
import sys
from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from ffplan import validation

from ffplan.cli.app import app
from ffplan.cli.options import VehiclesDirOpt
from ffplan.errors import InputError


class Format(str, Enum):
    csv = "csv"
    jsonl = "jsonl"


_JSONL_SUFFIXES = (".jsonl", ".ndjson")


def _positive_jobs(value: Optional[int]) -> Optional[int]:
    if value is not None and value < 1:
        raise typer.BadParameter(f"must be a whole number >= 1, got {value}")
    return value


def _format_of(path: str | None, given: Optional[Format]) -> str:
    if given is not None:
        return given.value
    if path and path != "-" and Path(path).suffix.lower() in _JSONL_SUFFIXES:
        return "jsonl"
    return "csv"


class _JobsFile(io.FileIO):
    """The jobs file, whose read errors (EIO, a file that cannot be read after all) are bad input naming it."""

    def _failed(self, exc: OSError) -> InputError:
        return InputError(f"argument FILE: cannot read {validation.show_path(self.name)} ({exc.strerror or exc})")

    def readinto(self, buffer):  # noqa: ANN001 - io's signature
        try:
            return super().readinto(buffer)
        except OSError as exc:
            raise self._failed(exc) from None

    def readall(self) -> bytes:
        try:
            return super().readall()
        except OSError as exc:
            raise self._failed(exc) from None


def _open_source(file: str):
    """(text stream, raw binary stream or None, size in bytes or None, name)."""
    problem = validation.file_name_problem(file)
    if problem:
        raise InputError(f"argument FILE: {problem}" + (", or '-' for standard input" if file == "" else ""))
    if file == "-":
        return io.TextIOWrapper(sys.stdin.buffer, encoding="utf-8-sig", newline=""), None, None, "<stdin>"
    try:
        path = validation.check_path(file, "FILE")
    except InputError as exc:  # a name the system cannot have (too long, a NUL byte)
        raise InputError(f"argument FILE: {getattr(exc, 'message', exc)}") from None
    shown = validation.show_path(file)
    try:
        if path.is_dir():
            raise InputError(f"argument FILE: {shown} is a directory")
        raw = io.BufferedReader(_JobsFile(path))  # closed by the caller
        st = os.fstat(raw.fileno())
    except FileNotFoundError:
        raise InputError(f"argument FILE: no such file {shown}") from None
    except OSError as exc:
        raise InputError(f"argument FILE: cannot read {shown} ({exc.strerror or exc})") from None
    size = st.st_size if stat.S_ISREG(st.st_mode) else None
    return io.TextIOWrapper(raw, encoding="utf-8-sig", newline=""), raw, size, file


def _same_file(a: str, b: str) -> bool:
    """Whether two names reach the same file (the same inode, or the same real path for a new name)."""
    try:
        sa, sb = os.stat(a), os.stat(b)
    except OSError:
        return os.path.realpath(a) == os.path.realpath(b)
    return (sa.st_dev, sa.st_ino) == (sb.st_dev, sb.st_ino)


def _output_file(output: str):
    """The atomic writer of ``-o FILE``, or one line saying why FILE cannot be written (exit 2)."""
    from ffplan.output import atomic_writer

    problem = validation.file_name_problem(output)
    if problem:
        raise InputError(f"option --output: {problem}" + (", or '-' for standard output" if output == "" else ""))
    target = Path(output)
    if target.is_dir():
        raise InputError(f"option --output: '{output}' is a directory")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"option --output: no such directory '{parent}'")
    writer = atomic_writer(target, newline="")

    @contextlib.contextmanager
    def opened():
        try:
            sink = writer.__enter__()
        except OSError as exc:
            raise InputError(f"option --output: cannot write in '{parent}' ({exc.strerror or exc})") from None
        with contextlib.ExitStack() as stack:
            stack.push(writer.__exit__)
            yield sink

    return opened()


#: The exit code when stdout closed before every row was written and SIGPIPE cannot end the process (128 + 13).
EXIT_BROKEN_PIPE = 141


def _die_of_sigpipe() -> None:
    """End this process by SIGPIPE (as `head` expects of a writer), or exit 141 where there is no SIGPIPE."""
    import signal

    if hasattr(signal, "SIGPIPE") and sys.stdout.fileno() == 1 and sys.stdout is sys.__stdout__:
        sys.stdout.flush()
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
        os.kill(os.getpid(), signal.SIGPIPE)
    raise typer.Exit(EXIT_BROKEN_PIPE)


class _Progress:
    """A rich progress bar on stderr (rows, rate, ETA from the bytes read) — only when stderr is a terminal."""

    def __init__(self, total_bytes: int | None) -> None:
        from rich.console import Console
        from rich.progress import BarColumn, Progress, SpinnerColumn, TextColumn, TimeElapsedColumn, TimeRemainingColumn

        columns = [SpinnerColumn(), TextColumn("batch")]
        if total_bytes:
            columns += [BarColumn(), TextColumn("{task.percentage:>3.0f}%")]
        columns += [TextColumn("{task.fields[rows]} rows, {task.fields[rate]} rows/s"), TimeElapsedColumn()]
        if total_bytes:
            columns += [TextColumn("ETA"), TimeRemainingColumn()]
        self.progress = Progress(*columns, console=Console(file=sys.stderr), transient=True)
        self.task = self.progress.add_task("batch", total=total_bytes or None, rows=0, rate="—")

    def __enter__(self) -> "_Progress":
        self.progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.progress.stop()

    def update(self, summary, position: int) -> None:
        self.progress.update(self.task, completed=position or None, rows=summary.rows, rate=f"{summary.rate:.0f}")


@app.command(epilog="Example: ffplan batch jobs.csv -o answers.csv  (the columns of each command are in the README)")
def batch(
    file: Annotated[str, typer.Argument(metavar="FILE", help="Jobs: a CSV with a header (or .jsonl); '-' for standard input.")],
    output: Annotated[Optional[str], typer.Option("--output", "-o", metavar="FILE",
                                                  help="Write the answers here, atomically (default: stdout).")] = None,
    output_format: Annotated[Optional[Format], typer.Option("--format", "-f", case_sensitive=False,
                                                            help="Output format (default: jsonl for a .jsonl -o, else csv).")] = None,
    input_format: Annotated[Optional[Format], typer.Option("--input-format", case_sensitive=False,
                                                           help="Input format (default: jsonl for a .jsonl/.ndjson FILE, else csv).")] = None,
    jobs: Annotated[Optional[int], typer.Option("--jobs", "-j", metavar="N", callback=_positive_jobs,
                                                help="Processes (default: the number of cores). The output does not depend on it.")] = None,
    vehicles_dir: VehiclesDirOpt = None,
) -> None:
    """Answer many planning jobs: one row per job, with a `command` column and option columns.

    command is any planning command: xmin, park, moveoff, lanechange, overtake,
    shift, connect, turn, gaps (case does not matter).

    Columns are named after the command's long options with '-' as '_'
    (vehicle, curve, offset, gap, clearance, max_steer, parked_vehicle, ...);
    an empty cell means the option is not given. Each output row echoes its
    inputs (in_<option>) and adds status (ok, infeasible, error), error and
    the command's --json fields, in input order. A summary goes to stderr.
    Exit 0 every row answered, 1 some rows are errors (all still answered),
    2 the batch could not run, 130 interrupted (SIGINT, SIGTERM, SIGHUP);
    killed by SIGPIPE (shell status 141) when stdout closes before every row is written.
    """
    from ffplan.batch.parallel import default_jobs
    from ffplan.batch.runner import run_batch

    if vehicles_dir is not None and not vehicles_dir.is_dir():
        raise InputError(f"option --vehicles-dir: no such directory '{vehicles_dir}'")
    in_format = _format_of(file, input_format)
    out_format = _format_of(output, output_format)
    if output not in (None, "-") and file != "-" and _same_file(file, output):
        raise InputError(f"option --output: {validation.show_path(output)} is the input file {validation.show_path(file)}; "
                         "the answers would replace the jobs: write them to another file")
    source, raw, size, name = _open_source(file)
    position = raw.tell if raw is not None else None
    to_stdout = output is None or output == "-"
    # on a terminal only, and not when the answers scroll past on the same terminal
    show_progress = sys.stderr.isatty() and not (to_stdout and sys.stdout.isatty())

    def run(sink) -> object:
        def warn(message: str) -> None:
            sys.stderr.write(f"ffplan: warning: {name}: {message}\n")

        options = dict(input_format=in_format, output_format=out_format, jobs=jobs or default_jobs(),
                       vehicles_dir=vehicles_dir, name=name, position=position, on_warning=warn)
        if not show_progress:
            return run_batch(source, sink, **options)
        with _Progress(size) as bar:
            return run_batch(source, sink, on_chunk=bar.update, **options)

    # Typer turns KeyboardInterrupt into a silent exit 130 and a broken pipe into exit 1 before the app's
    # handler sees them, so both are handled here: the atomic writer has removed its temporary file by then.
    # A SIGTERM (kill, a job scheduler's timeout) or SIGHUP (the terminal closed) is handled as Ctrl-C is,
    # for the same clean-up.
    import signal

    def terminated(signum, frame):
        raise KeyboardInterrupt

    hangup = getattr(signal, "SIGHUP", None)
    previous = {sig: signal.signal(sig, terminated) for sig in (signal.SIGTERM, hangup) if sig is not None}
    try:
        if to_stdout:
            summary = run(sys.stdout)
            sys.stdout.flush()
        else:
            with contextlib.ExitStack() as stack:
                sink = stack.enter_context(_output_file(output))
                summary = run(sink)
    except KeyboardInterrupt:
        sys.stderr.write("ffplan: interrupted\n")
        raise typer.Exit(130) from None
    except BrokenPipeError:
        # The reader of stdout went away (ffplan batch ... | head) before every row was answered: end as the
        # single commands and other Unix tools do, by SIGPIPE (the workers have been stopped by then), so
        # that `set -o pipefail` sees that the answers are incomplete. Python's final flush of stdout must
        # not complain first.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        _die_of_sigpipe()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        source.close()
    for message in summary.first_errors:
        sys.stderr.write(f"ffplan: {message}\n")
    if summary.errors > len(summary.first_errors):
        sys.stderr.write(f"ffplan: ... and {summary.errors - len(summary.first_errors)} more error rows "
                         f"(see the error column)\n")
    sys.stderr.write(f"ffplan: batch: {summary.line()}\n")
    raise typer.Exit(summary.exit_code)

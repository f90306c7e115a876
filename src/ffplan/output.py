"""Rendering of result objects: JSON, CSV and rich tables; atomic file writes.

Nothing here plans. JSON goes to stdout with nothing else on it (scripts parse
it); tables are for people. Regular files are written atomically: to a
temporary file in the same directory, fsynced and renamed over the target only
when complete, so that an interrupted run or a full disk never leaves a
half-written file under the final name (nor a temporary file). Devices and
FIFOs are written directly, symbolic links are written through, read-only
files are refused (:func:`atomic_writer`; docs/limits.md).
"""

from __future__ import annotations

import contextlib
import errno
import io
import json
import math
import os
import stat
import sys
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

from ffplan.errors import InputError
from ffplan.jsonable import to_jsonable

__all__ = ["to_jsonable", "dumps_json", "atomic_writer", "write_text", "csv_text", "write_csv", "fmt"]


def dumps_json(value: Any, *, indent: int | None = 2) -> str:
    """JSON text of ``value`` (non-finite numbers become null; strictly valid JSON)."""
    return json.dumps(to_jsonable(value), indent=indent, allow_nan=False, ensure_ascii=False)


def _file_mode(target: Path) -> int:
    """The mode a new file would get (0o666 less the umask), or the target's own if it exists."""
    try:
        return target.stat().st_mode & 0o7777
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def _write_error(target: Path, exc: OSError, *, direct: bool = False) -> InputError:
    """The bad-input error for a failed write: 'no space left on PATH' for a full disk or quota."""
    from ffplan.validation import show_path

    if exc.errno in (errno.ENOSPC, errno.EDQUOT):
        kept = "" if direct else "; the previous file, if any, is untouched"
        return InputError(f"no space left on {show_path(target)} ({exc.strerror or exc}){kept}")
    if exc.errno == errno.EFBIG:
        return InputError(f"cannot write {show_path(target)}: the file would be too large ({exc.strerror})")
    return InputError(f"cannot write {show_path(target)}: {exc.strerror or exc}")


@contextlib.contextmanager
def _direct_writer(target: Path, mode: str, newline: str | None) -> Iterator[IO[Any]]:
    """Write straight into a non-regular file (a character device, a FIFO): never replaced, never truncated."""
    flags = os.O_WRONLY | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(target, flags)
    except OSError as exc:
        raise _write_error(target, exc, direct=True) from None
    handle: IO[Any] = os.fdopen(fd, mode, **(
        {} if "b" in mode else {"encoding": "utf-8", "newline": newline}))
    try:
        with handle:
            yield handle
            handle.flush()
    except OSError as exc:
        raise _write_error(target, exc, direct=True) from None


@contextlib.contextmanager
def atomic_writer(path: Path | str, mode: str = "w", newline: str | None = None) -> Iterator[IO[Any]]:
    """Open ``path`` for writing so that the previous file is replaced only by a complete new one.

    * A regular file (or a new name) is written to a temporary file in the same
      directory, flushed to disk (``fsync``) and renamed over the target only
      when the block succeeds; on any failure (an exception, a full disk,
      SIGTERM) the temporary file is removed and the previous file is untouched.
    * A symbolic link is written *through*: its final target is replaced as
      above, in the target's directory, and the link is kept.
    * An existing file without write permission is refused, as ``cp`` would.
    * A non-regular file (a character device such as /dev/null, a FIFO) is
      written directly: it is never replaced by a regular file.

    Raises
    ------
    InputError
        For a directory, a read-only file, a full disk ("no space left on PATH") or any other
        write error, naming the path.
    """
    from ffplan.validation import show_path

    given = Path(path)
    target = Path(os.path.realpath(given)) if given.is_symlink() else given
    try:
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise _write_error(given, exc) from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise InputError(f"cannot write {show_path(given)}: it is a directory")
    _refuse_profile(given, st)
    if st is not None and not stat.S_ISREG(st.st_mode):
        with _direct_writer(target, mode, newline) as handle:
            yield handle
        return
    if st is not None and (not os.access(target, os.W_OK) or not st.st_mode & 0o222):
        raise InputError(f"cannot write {show_path(given)}: the file is read-only (permission denied); "
                         "make it writable or choose another name")
    directory = target.parent if str(target.parent) else Path(".")
    prefix = f".{target.name[:200]}."
    fd = _anonymous_file(directory)
    tmp_name: str | None = None
    try:
        if fd is None:  # no O_TMPFILE here: a named temporary file, removed on any failure we see
            import tempfile  # here, not at the top: a quick command's start-up does without it

            fd, tmp_name = tempfile.mkstemp(prefix=prefix, suffix=".tmp", dir=directory)
    except OSError as exc:
        if exc.errno in (errno.EACCES, errno.EPERM, errno.EROFS):  # the file may be writable, its directory is not
            raise InputError(f"cannot write {show_path(given)}: its directory {show_path(directory)} may not be "
                             f"written ({exc.strerror or exc}); the new file is written beside the old one and "
                             "renamed over it") from None
        raise _write_error(given, exc) from None
    try:
        if "b" in mode:
            handle: IO[Any] = os.fdopen(fd, mode)
        else:
            handle = os.fdopen(fd, mode, encoding="utf-8", newline=newline)
        with handle:
            yield handle
            _refuse_profile(given, st)  # a profile read while the output was written (a batch row's vehicle)
            handle.flush()
            os.fsync(handle.fileno())
            os.fchmod(handle.fileno(), _file_mode(target))
            if tmp_name is None:  # give the anonymous file a name only now that it is complete
                tmp_name = _name_anonymous(handle.fileno(), directory, prefix)
        os.replace(tmp_name, target)
    except OSError as exc:
        if tmp_name is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp_name)
        raise _write_error(given, exc) from None
    except BaseException:
        if tmp_name is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp_name)
        raise


def _refuse_profile(given: Path, st: os.stat_result | None) -> None:
    """InputError when the regular file ``st`` (the output's target) is a vehicle profile this run read."""
    profiles = sys.modules.get("ffplan.profiles")
    if profiles is None or st is None or not stat.S_ISREG(st.st_mode):
        return
    read = profiles.read_profile(st.st_dev, st.st_ino)
    if read is not None:
        from ffplan.validation import show_path

        raise InputError(f"cannot write {show_path(given)}: it is the vehicle profile {show_path(read)} this run "
                         "reads; write the output to another file")


def _anonymous_file(directory: Path) -> int | None:
    """A file descriptor of a new, nameless file in ``directory`` (Linux ``O_TMPFILE``), or None.

    A nameless file vanishes with the process, so that even ``kill -KILL`` during a write leaves no
    partial file behind; it gets a name (and then replaces the target) only once complete.
    """
    flag = getattr(os, "O_TMPFILE", None)
    if flag is None or not os.path.isdir("/proc/self/fd"):
        return None
    try:
        return os.open(directory, flag | os.O_WRONLY, 0o600)
    except OSError:  # a file system or kernel without O_TMPFILE
        return None


def _name_anonymous(fd: int, directory: Path, prefix: str) -> str:
    """Link the complete nameless file ``fd`` into ``directory`` under a fresh temporary name.

    Where the link is refused, its content is copied to a named temporary file instead.
    """
    import secrets

    source = f"/proc/self/fd/{fd}"
    dir_fd = os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    try:
        for _ in range(100):
            name = f"{prefix}{secrets.token_hex(4)}.tmp"
            try:  # dst_dir_fd makes Python call linkat(..., AT_SYMLINK_FOLLOW): the file, not /proc's link
                os.link(source, name, dst_dir_fd=dir_fd, follow_symlinks=True)
                return os.path.join(directory, name)
            except FileExistsError:
                continue
            except OSError as exc:
                if exc.errno in (errno.ENOSPC, errno.EDQUOT):
                    raise
                break
    finally:
        os.close(dir_fd)
    import shutil
    import tempfile

    out, name = tempfile.mkstemp(prefix=prefix, suffix=".tmp", dir=directory)
    try:
        with open(source, "rb") as src, os.fdopen(out, "wb") as dst:
            shutil.copyfileobj(src, dst)
            dst.flush()
            os.fsync(dst.fileno())
        os.chmod(name, os.stat(source).st_mode & 0o7777)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(name)
        raise
    return name


#: The standard output that data (a CSV, a profile) was written to, if any: the human table then goes to
#: stderr (:func:`console`), so that ``ffplan park --gap 6.2 --csv - | ...`` pipes the CSV alone.
_data_stdout = None


def forget_data_stdout() -> None:
    """Tables go to stdout again (the CLI calls this before each command run in one process)."""
    global _data_stdout
    _data_stdout = None


def write_text(text: str, path: Path | str | None) -> None:
    """Write ``text`` to ``path`` atomically, or to stdout when ``path`` is None or ``-``."""
    global _data_stdout
    if path is None or str(path) == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
        _data_stdout = sys.stdout
        return
    with atomic_writer(path) as handle:
        handle.write(text)


def _cell(value: Any, digits: int) -> str:
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if math.isnan(number):
            return ""
        if math.isinf(number):
            return "inf" if number > 0 else "-inf"
        return f"{number:.{digits}f}"
    return str(value)


def csv_text(columns: Mapping[str, Sequence[Any] | np.ndarray], digits: int = 6) -> str:
    """CSV text with a header row from equal-length columns (floats to ``digits`` decimals)."""
    names = list(columns)
    arrays = [np.asarray(columns[name]) for name in names]
    lengths = {len(a) for a in arrays}
    if len(lengths) > 1:
        raise ValueError(f"columns of unequal length: {dict(zip(names, map(len, arrays)))}")
    import csv

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(names)
    for row in zip(*(a.tolist() for a in arrays)):
        writer.writerow([_cell(v, digits) for v in row])
    return buffer.getvalue()


def write_csv(columns: Mapping[str, Sequence[Any] | np.ndarray], path: Path | str | None, digits: int = 6) -> None:
    """Write columns as CSV to ``path`` (atomically) or stdout."""
    write_text(csv_text(columns, digits), path)


def fmt(value: float | None, digits: int = 3, unit: str = "") -> str:
    """A number for a table cell: fixed decimals, '—' for None or non-finite.

    A value that rounds to zero is written without a sign (a contact at -1e-13 m is '0.000', not '-0.000').

    >>> fmt(-1e-13), fmt(-0.0015), fmt(None), fmt(2.5, 1, " m")
    ('0.000', '-0.002', '—', '2.5 m')
    """
    if value is None or not math.isfinite(float(value)):
        return "—"
    text = f"{float(value):.{digits}f}"
    if text.startswith("-") and not text.strip("-0."):
        text = text[1:]
    return f"{text}{unit}"


def obstacle_words(name: str) -> str:
    """An obstacle's name for people: car1 → car 1, car_ahead → car ahead, near_kerb → near kerb.

    >>> obstacle_words("car1"), obstacle_words("car_ahead"), obstacle_words("near_kerb")
    ('car 1', 'car ahead', 'near kerb')
    """
    import re

    return re.sub(r"^car(\d)", r"car \1", name).replace("_", " ")


def console(stderr: bool = False):  # -> rich.console.Console or ffplan.console.PlainConsole
    """A console on stdout (or stderr); wide when not a terminal, so tables do not wrap in logs.

    On a terminal, a rich console; otherwise a :class:`ffplan.console.PlainConsole`, which writes
    the same characters without importing rich (and hands anything it cannot lay out to rich).
    Once data has been written to this stdout (``--csv -``, ``--trajectory -``), the console is on
    stderr: the table stays readable on the terminal and the data on stdout stays parseable.
    """
    stream = sys.stderr if stderr or (_data_stdout is not None and _data_stdout is sys.stdout) else sys.stdout
    if stream.isatty():
        from rich.console import Console

        return Console(file=stream, width=None, highlight=False, soft_wrap=False)
    from ffplan.console import PlainConsole, plain_console_allowed

    columns = os.environ.get("COLUMNS", "")
    width = int(columns) if columns.isdigit() and 0 < int(columns) < 10_000 else 160  # COLUMNS=abc: not our bug
    if not plain_console_allowed():
        from rich.console import Console

        return Console(file=stream, width=width, highlight=False, soft_wrap=False)
    return PlainConsole(stream, width)


def table(
    title: str,
    columns: Sequence[str | tuple[str, str]],
    rows: Sequence[Sequence[str]],
    caption: str | None = None,
    show_header: bool = True,
):
    """A table for :func:`console`; a column given as (header, 'left') is left-justified, others right.

    An :class:`ffplan.console.Table`: printed plainly where rich would print no colours, else as
    the rich Table it stands for (box ``SIMPLE_HEAD``, title and caption on the left).
    """
    from ffplan.console import Table

    return Table(title, [column if isinstance(column, tuple) else (column, "right") for column in columns], rows,
                 caption=caption, show_header=show_header)


def route_columns(route, vehicle, step: float = 0.05) -> dict[str, np.ndarray]:
    """CSV columns of a route, the same for every manoeuvre.

    ``leg`` (its label), ``gear`` (forward/reverse), ``s`` (distance travelled,
    m), ``x, y`` of the rear-axle midpoint (m), ``heading_deg`` (the direction
    the front points, in (−180, 180]), ``curvature`` (1/m, signed along the
    travel), ``steer_deg`` (positive to the vehicle's left), then ``NAME_x,
    NAME_y`` for the six points the paper traces.
    """
    from ffplan.footprint import TRACKED_POINTS, place, tracked_points
    from ffplan.route import wrap_angle

    samples = route.sample(vehicle.wheelbase, step=step)
    labels = np.array([leg.label or f"leg {i + 1}" for i, leg in enumerate(route.legs)])
    points = tracked_points(vehicle)
    located = place(np.array([points[name] for name in TRACKED_POINTS]), samples.x, samples.y, samples.heading)
    columns: dict[str, np.ndarray] = {
        "leg": labels[samples.leg],
        "gear": np.where(samples.direction > 0, "forward", "reverse"),
        "s": samples.s,
        "x": samples.x,
        "y": samples.y,
        "heading_deg": np.degrees(wrap_angle(samples.heading)),
        "curvature": samples.curvature,
        "steer_deg": np.degrees(samples.steer),
    }
    for k, name in enumerate(TRACKED_POINTS):
        columns[f"{name}_x"] = located[:, k, 0]
        columns[f"{name}_y"] = located[:, k, 1]
    return columns


#: The columns of :func:`route_columns`, for an empty file.
ROUTE_COLUMNS = ("leg", "gear", "s", "x", "y", "heading_deg", "curvature", "steer_deg",
                 "rear_axle_x", "rear_axle_y", "rear_right_wheel_x", "rear_right_wheel_y", "front_left_x",
                 "front_left_y", "front_right_x", "front_right_y", "rear_left_x", "rear_left_y",
                 "rear_right_x", "rear_right_y")

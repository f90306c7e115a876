"""Answering chunks of jobs in input order: in this process, or in a pool of worker processes.

A chunk is answered the same way wherever it runs (:func:`answer_chunk`:
decode, :func:`~ffplan.batch.core.run_jobs`, format), and the chunks are
cut at a fixed number of rows, independent of the number of processes, so
the output is the same bytes whatever ``jobs`` is.

The pool is a :class:`concurrent.futures.ProcessPoolExecutor` on the
``forkserver`` start method (``spawn`` where there is none): workers are
forked from a server that has imported the planner once, not from the main
process, which may run threads (the progress bar). This process answers
every ``jobs``-th chunk itself and ``jobs − 1`` workers the others. At most
``2 × jobs`` chunks are in flight, so memory stays bounded however long the input is.
Each worker keeps one profile cache for the whole run. Workers ignore
SIGINT; the main process stops them when interrupted.
"""

from __future__ import annotations

import os
import signal
from collections import deque
from collections.abc import Iterable, Iterator
from dataclasses import dataclass

from ffplan.batch.core import VehicleResolver, run_jobs
from ffplan.batch.io import Chunk, decode, format_chunk
from ffplan.profiles import ENV_VAR

__all__ = ["CHUNK_ROWS", "Settings", "Done", "answer_chunk", "answer_chunks", "default_jobs"]

#: Rows per chunk. Large enough that numpy's per-call overhead is small against the rows (a park row
#: costs ~30 % more in chunks of 250 than of 1000), small enough that two workers share a 20,000-row
#: file evenly and that an array of a chunk stays in cache. Fixed: the output must not depend on --jobs.
CHUNK_ROWS = 2048
#: Error messages kept per chunk for the summary.
ERROR_SAMPLES = 3
_PRELOAD = ["ffplan.batch.parallel", "ffplan.manoeuvres.parking", "ffplan.steering", "ffplan.profiles"]


def default_jobs() -> int:
    """The number of cores this process may use."""
    counter = getattr(os, "process_cpu_count", None)  # Python 3.13
    if counter is not None:
        return counter() or 1
    try:
        return len(os.sched_getaffinity(0)) or 1
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


@dataclass(frozen=True)
class Settings:
    """What every chunk of a run is answered with (sent once to each worker)."""

    output_format: str = "csv"
    vehicles_dir: str | None = None
    cwd: str = "."
    profiles_env: str | None = None  # $FFPLAN_VEHICLES of the main process

    @classmethod
    def here(cls, output_format: str, vehicles_dir: str | os.PathLike[str] | None) -> "Settings":
        """Settings that make a worker see what this process sees (directory, $FFPLAN_VEHICLES)."""
        return cls(output_format, None if vehicles_dir is None else str(vehicles_dir), os.getcwd(),
                   os.environ.get(ENV_VAR))


@dataclass
class Done:
    """A chunk answered: its text, and counts for the summary."""

    text: str
    counts: dict[str, int]
    errors: list[str]
    rows: int
    position: int


def answer_chunk(chunk: Chunk, settings: Settings, resolver: VehicleResolver) -> Done:
    """Decode, answer and format one chunk."""
    jobs, row_errors = decode(chunk)
    try:
        answers = [run_jobs(jobs, first_row=chunk.first_row, lines=chunk.lines, resolver=resolver,
                            row_errors=row_errors)]
    except Exception:  # a bug of ours: answer the rows one by one, so that only the rows that raise fail
        answers = [_one_row(jobs, i, chunk, resolver, row_errors) for i in range(len(chunk.rows))]
    counts = {key: sum(a.counts()[key] for a in answers) for key in answers[0].counts()}
    errors = [message for a in answers for message in a.error if message][:ERROR_SAMPLES]
    text = "".join(format_chunk(a, settings.output_format) for a in answers)
    return Done(text, counts, errors, sum(a.size for a in answers), chunk.position)


def _one_row(jobs: dict, i: int, chunk: Chunk, resolver: VehicleResolver, row_errors) -> object:
    """The answer to row ``i`` of a chunk alone; an ``internal error`` row if it still raises."""
    one = {name: cells[i : i + 1] for name, cells in jobs.items()}
    known = None if row_errors is None else row_errors[i : i + 1]
    try:
        return run_jobs(one, first_row=chunk.first_row + i, lines=chunk.lines[i : i + 1], resolver=resolver,
                        row_errors=known)
    except Exception as exc:
        text = " ".join(str(exc).split())[:200]
        message = f"internal error: {type(exc).__name__}{': ' + text if text else ''} (please report it with this row)"
        command = {"command": [c if isinstance(c, str) else None for c in jobs.get("command", [None] * (i + 1))[i : i + 1]]}
        return run_jobs(command, first_row=chunk.first_row + i, lines=chunk.lines[i : i + 1], resolver=resolver,
                        row_errors=[message])


_WORKER: dict[str, object] = {}


def _start_worker(settings: Settings) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.chdir(settings.cwd)
    if settings.profiles_env is None:
        os.environ.pop(ENV_VAR, None)
    else:
        os.environ[ENV_VAR] = settings.profiles_env
    _WORKER["settings"] = settings
    _WORKER["resolver"] = VehicleResolver(settings.vehicles_dir)


def _work(chunk: Chunk) -> Done:
    return answer_chunk(chunk, _WORKER["settings"], _WORKER["resolver"])  # type: ignore[arg-type]


def _pool(jobs: int, settings: Settings):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    method = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
    context = multiprocessing.get_context(method)
    if method == "forkserver":
        context.set_forkserver_preload(_PRELOAD)
    return ProcessPoolExecutor(jobs, mp_context=context, initializer=_start_worker, initargs=(settings,))


def _stop(pool) -> None:
    pool.shutdown(wait=False, cancel_futures=True)
    for process in list(getattr(pool, "_processes", None) or {}):  # best effort: no public API
        try:
            pool._processes[process].terminate()
        except (KeyError, AttributeError, OSError):
            pass


def answer_chunks(chunks: Iterable[Chunk], settings: Settings, jobs: int = 1) -> Iterator[Done]:
    """Answers to ``chunks`` in their order, computed by ``jobs`` processes (1: this one).

    With ``jobs`` = N > 1 and more than one chunk, N − 1 worker processes
    answer chunks while this process answers every N-th one itself: its
    share of the work hides the start of the pool, and this process has
    little else to do (reading and writing cost ~1 % of a park row).
    """
    stream = iter(chunks)
    resolver = VehicleResolver(settings.vehicles_dir)
    if jobs <= 1:
        for chunk in stream:
            yield answer_chunk(chunk, settings, resolver)
        return
    first = next(stream, None)
    if first is None:
        return
    second = next(stream, None)
    if second is None:
        yield answer_chunk(first, settings, resolver)
        return
    pool = _pool(jobs - 1, settings)
    try:
        pending: deque = deque()  # futures of the pool, and chunks answered here, in input order
        for k, chunk in enumerate(_chain(first, second, stream)):
            if k % jobs == jobs - 1:
                pending.append(answer_chunk(chunk, settings, resolver))
            else:
                pending.append(pool.submit(_work, chunk))
            while pending and (len(pending) >= 2 * jobs or _ready(pending[0])):
                yield _result(pending.popleft())
        while pending:
            yield _result(pending.popleft())
    except BaseException:
        _stop(pool)
        raise
    pool.shutdown(wait=True)


def _ready(item: object) -> bool:
    return isinstance(item, Done) or item.done()  # type: ignore[attr-defined]


def _result(item: object) -> Done:
    return item if isinstance(item, Done) else item.result()  # type: ignore[attr-defined]


def _chain(first: Chunk, second: Chunk, rest: Iterator[Chunk]) -> Iterator[Chunk]:
    yield first
    yield second
    yield from rest

"""Answering chunks of jobs in input order: in this process, or in a pool of worker processes.

A chunk is answered the same way wherever it runs (:func:`answer_chunk`:
decode, :func:`~ffplan.batch.core.run_jobs`, format), and the chunks are
cut at a fixed number of rows, independent of the number of processes, so
the output is the same bytes whatever ``jobs`` is.

The workers are processes on the ``forkserver`` start method (``spawn``
where there is none): they are forked from a server that has imported the
planner once, not from the main process, which may run threads (the
progress bar). Each talks to the main process through one pipe and nothing
else (no queue, lock or semaphore). This process answers every
``jobs``-th chunk itself and ``jobs − 1`` workers the others, one chunk in
flight each, so memory stays bounded however long the input is. Each
worker keeps one profile cache for the whole run.

Shutdown belongs to the main process: workers ignore SIGINT; when the main
process is interrupted it terminates them and waits for them; when it dies
(``kill -KILL``) their pipes reach end of file and they end by themselves
(within the chunk they are answering), and so does the fork server.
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
from ffplan.records import record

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


@record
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


def _serve(connection, settings: Settings) -> None:
    """A worker process: answer the chunks received on ``connection`` until it is closed.

    The main process owns shutdown: a worker ignores SIGINT (a Ctrl-C reaches the whole process group) and
    ends when the main process closes its end of the pipe, or dies (the pipe is then at end of file, so a
    ``kill -KILL`` of ``ffplan batch`` leaves no worker behind), or terminates it.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if hasattr(signal, "SIGHUP"):
        signal.signal(signal.SIGHUP, signal.SIG_DFL)
    os.chdir(settings.cwd)
    if settings.profiles_env is None:
        os.environ.pop(ENV_VAR, None)
    else:
        os.environ[ENV_VAR] = settings.profiles_env
    resolver = VehicleResolver(settings.vehicles_dir)
    while True:
        try:
            chunk = connection.recv()
        except (EOFError, OSError):
            return
        try:
            reply: object = answer_chunk(chunk, settings, resolver)
        except Exception as exc:  # a bug of ours: the main process reports it
            reply = _Failed(f"{type(exc).__name__}: {exc}")
        try:
            connection.send(reply)
        except OSError:  # the main process has gone
            return


@dataclass
class _Failed:
    """A worker's report of an exception (a bug of ours)."""

    message: str


class _Workers:
    """``count`` worker processes, each with one pipe and at most one chunk in flight.

    No queue, lock or semaphore is shared with a worker (only its pipe), so that nothing a worker is still
    starting with can be removed under it while the main process shuts down.
    """

    def __init__(self, count: int, settings: Settings) -> None:
        import multiprocessing

        method = "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"
        context = multiprocessing.get_context(method)
        if method == "forkserver":
            context.set_forkserver_preload(_PRELOAD)
        self.processes = []
        self.connections = []
        try:
            for _ in range(count):
                mine, theirs = context.Pipe(duplex=True)
                process = context.Process(target=_serve, args=(theirs, settings), daemon=True)
                process.start()
                theirs.close()
                self.processes.append(process)
                self.connections.append(mine)
        except BaseException:
            self.stop()
            raise

    def send(self, w: int, chunk: Chunk) -> None:
        self.connections[w].send(chunk)

    def ready(self, w: int) -> bool:
        """Whether worker ``w`` has answered its chunk."""
        return self.connections[w].poll()

    def receive(self, w: int) -> Done:
        try:
            reply = self.connections[w].recv()
        except (EOFError, OSError):
            code = self.processes[w].exitcode
            raise RuntimeError(f"batch worker {w + 1} ended unexpectedly (exit code {code})") from None
        if isinstance(reply, _Failed):
            raise RuntimeError(f"batch worker {w + 1} failed: {reply.message}")
        return reply

    def close(self) -> None:
        """End the workers after their last chunk (they see the pipe closed)."""
        for connection in self.connections:
            connection.close()
        for process in self.processes:
            process.join(timeout=30)
            if process.is_alive():  # pragma: no cover - a worker that does not end
                process.kill()
                process.join()

    def stop(self) -> None:
        """End the workers now (on an interrupt or an error), and wait for them."""
        for connection in self.connections:
            connection.close()
        for process in self.processes:
            if process.is_alive():
                process.terminate()
        for process in self.processes:
            process.join(timeout=10)
            if process.is_alive():  # pragma: no cover
                process.kill()
                process.join()


def answer_chunks(chunks: Iterable[Chunk], settings: Settings, jobs: int = 1) -> Iterator[Done]:
    """Answers to ``chunks`` in their order, computed by ``jobs`` processes (1: this one).

    With ``jobs`` = N > 1 and more than one chunk, N − 1 worker processes
    answer chunks while this process answers every N-th one itself: its
    share of the work hides the start of the workers, and this process has
    little else to do (reading and writing cost ~1 % of a park row). Chunk k
    goes to worker k mod N (or here), so the answers come back in order.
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
    workers = _Workers(jobs - 1, settings)
    try:
        pending: deque = deque()  # Done, or the number of the worker answering that chunk, in input order
        busy: set[int] = set()
        for k, chunk in enumerate(_chain(first, second, stream)):
            w = k % jobs
            if w == jobs - 1:
                pending.append(answer_chunk(chunk, settings, resolver))
            else:
                if w in busy:  # its previous chunk first: one chunk in flight per worker, so no pipe can jam
                    at = next(i for i, item in enumerate(pending) if not isinstance(item, Done) and item == w)
                    pending[at] = workers.receive(w)
                    busy.discard(w)
                workers.send(w, chunk)
                busy.add(w)
                pending.append(w)
            while pending and (isinstance(pending[0], Done) or workers.ready(pending[0])):
                item = pending.popleft()  # answers go out as soon as they are in order
                if not isinstance(item, Done):
                    busy.discard(item)
                    item = workers.receive(item)
                yield item
        while pending:
            item = pending.popleft()
            yield item if isinstance(item, Done) else workers.receive(item)
    except BaseException:
        workers.stop()
        raise
    workers.close()


def _chain(first: Chunk, second: Chunk, rest: Iterator[Chunk]) -> Iterator[Chunk]:
    yield first
    yield second
    yield from rest

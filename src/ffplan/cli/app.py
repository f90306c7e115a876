"""The Typer application and the one place where errors become exit codes."""

from __future__ import annotations

import contextlib
import errno
import gc
import io
import os
import signal
import sys
from collections.abc import Sequence

import typer

from ffplan import __version__, signals
from ffplan.errors import EXIT_INPUT, EXIT_INTERNAL, FfplanError

__all__ = ["app", "main", "fail", "add_manoeuvres"]

app = typer.Typer(
    name="ffplan",
    help=(
        "Manoeuvre planner for car-like vehicles by function fitting "
        "(Wang & Cartmell, Robotica 1998): parallel transfers, reverse parking, "
        "moving off, lane change, overtaking.\n\n"
        "Lengths are metres, angles degrees. Exit codes: 0 feasible, 1 infeasible "
        "(an answer, with the reason), 2 bad input."
    ),
    epilog="Example: ffplan xmin --vehicle car --curve all",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        sys.stdout.write(f"ffplan {__version__}\n")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Manoeuvre planner for car-like vehicles by function fitting."""


def add_manoeuvres() -> None:
    """Register one command per entry of the manoeuvre registry (:mod:`ffplan.manoeuvres.registry`), in its order.

    A hand-written command (``Manoeuvre.command``) is registered as it is, else one generated from
    the declared parameters; an entry registered or removed later is added to (removed from) the
    application as it happens.
    """
    from ffplan.manoeuvres.registry import MANOEUVRES, subscribe

    for manoeuvre in MANOEUVRES.values():
        _add(manoeuvre)
    subscribe(_follow)


def _name(info) -> str:
    """The name of a registered command (the callback's, where it was registered without one)."""
    return info.name or typer.main.get_command_name(info.callback.__name__)


def _add(manoeuvre) -> None:
    callback = manoeuvre.cli_command()
    for info in app.registered_commands:
        if _name(info) == manoeuvre.name:
            if info.callback is callback:
                return
            raise ValueError(f"manoeuvre {manoeuvre.name!r}: ffplan {manoeuvre.name} is already a command")
    app.command(manoeuvre.name, epilog=manoeuvre.example or None)(callback)


def _follow(event: str, manoeuvre) -> None:
    if event == "register":
        _add(manoeuvre)
    else:
        app.registered_commands[:] = [info for info in app.registered_commands if _name(info) != manoeuvre.name]


def fail(message: str, code: int = EXIT_INPUT) -> "typer.Exit":
    """Print one error line on stderr and return the Exit to raise."""
    sys.stderr.write(f"ffplan: error: {message}\n")
    return typer.Exit(code)


def _one_line(text: str) -> str:
    """One line, control characters escaped (an error message may quote what a user gave)."""
    from ffplan.validation import escape

    return escape(" ".join(part.strip() for part in text.strip().splitlines() if part.strip()))


def _bound_echoes(message: str, args: list[str]) -> str:
    """``message`` with each long command-line value it quotes cut to a bounded quotation.

    Click's own messages ("Invalid value for '--gap': 'VALUE' is not a valid float", "'VALUE' is not
    one of ...") repeat the value as given, however long; docs/limits.md promises at most
    :data:`ffplan.validation.QUOTE_LIMIT` characters of it (:func:`ffplan.validation.quote`).
    """
    from ffplan.validation import QUOTE_LIMIT, quote

    values = set()
    for arg in args:
        values.add(arg)
        if arg.startswith("--") and "=" in arg:
            values.add(arg.split("=", 1)[1])
        elif arg.startswith("-") and not arg.startswith("--"):
            values.add(arg[2:])  # -g6.2
    for value in sorted((v for v in values if len(v) > QUOTE_LIMIT), key=len, reverse=True):
        if value not in message and repr(value) not in message:
            continue
        shown = quote(value)
        for spelled in (repr(value), f"'{value}'", f'"{value}"'):
            message = message.replace(spelled, shown)
        message = message.replace(value, shown[1:-1])
    return message


def _stdout_closed() -> bool:
    """Whether file descriptor 1 is closed (``>&-``), which Python may not notice until the first write."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):
        return False  # a test's capture buffer or similar: not a closed descriptor
    try:
        os.fstat(fd)
    except OSError:
        return True
    return False


def _stdout_clash(args: list[str]) -> str | None:
    """The file option set to '-' (stdout) beside --json, which writes there too, if any."""
    if "--json" not in args:
        return None
    for i, arg in enumerate(args):
        for option in ("--csv", "--trajectory"):
            if arg == f"{option}=-" or (arg == option and i + 1 < len(args) and args[i + 1] == "-"):
                return option
    return None


def _empty_path(command, args: list[str]) -> str | None:
    """The error line for a file option or argument given an empty path, if any.

    Typer reads ``''`` as ``Path('.')``, the current directory, so the options' own checks
    would say "'.' is a directory"; an empty path is refused as ``--vehicles-dir ''`` is. A path
    that ends with '/' names a directory, but ``Path('afile/')`` is ``Path('afile')``: ``--csv afile/``
    would replace the file ``afile``; it is refused here, where the '/' is still seen.
    """
    if "" not in args and not any(a.endswith(("=", "/", os.sep)) for a in args):
        return None
    path, i = ["ffplan"], 0
    while isinstance(getattr(command, "commands", None), dict) and i < len(args) and args[i] in command.commands:
        command = command.commands[args[i]]
        path.append(args[i])
        i += 1
    from ffplan.validation import file_name_problem

    files = [p for p in getattr(command, "params", ()) if getattr(p.type, "name", None) == "path"]
    where = f" (see '{' '.join(path)} --help')"
    for j in range(i, len(args)):
        for param in files:
            if param.param_type_name != "option":
                continue
            for opt in param.opts:
                if opt.startswith("--") and args[j].startswith(f"{opt}="):
                    value = args[j][len(opt) + 1:]
                elif args[j] == opt and j + 1 < len(args):
                    value = args[j + 1]
                else:
                    continue
                shown = " / ".join(f"'{o}'" for o in param.opts)
                problem = file_name_problem(value)
                if problem:
                    return f"Invalid value for {shown}: {problem}{where}"
    arguments = [p for p in getattr(command, "params", ()) if p.param_type_name == "argument"]
    positional = [a for a in args[i:] if not a.startswith("-")]
    for param, value in zip(arguments, positional):
        problem = file_name_problem(value) if param in files else None
        if problem:
            return f"argument {param.human_readable_name}: {problem}{where}"
    return None


class _ClosedStdout(io.TextIOBase):
    """Stands in for a closed standard output (``ffplan table >&-``): writing to it is bad input, exit 2."""

    def writable(self) -> bool:
        return True

    def isatty(self) -> bool:
        return False

    def write(self, text: str) -> int:
        if not text:
            return 0
        raise FfplanError("standard output is closed; give it a file or a pipe (or write the answer with --csv FILE)")

    def flush(self) -> None:
        return None


def _flush_stdout() -> None:
    """Flush stdout before exiting, so that a full disk or a closed descriptor is an error, not a lost answer."""
    stream = sys.stdout
    if stream is None or isinstance(stream, _ClosedStdout):
        return
    try:
        stream.flush()
    except BrokenPipeError:
        raise
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        if getattr(exc, "errno", None) in (errno.ENOSPC, errno.EDQUOT):
            reason = "no space left on device"
        with contextlib.suppress(Exception):
            sys.stdout = _ClosedStdout()
        sys.stderr.write(f"ffplan: error: cannot write standard output: {reason}\n")
        sys.exit(EXIT_INPUT)


def _click_command(args: list[str]):
    """The click command to run ``args``: for one top-level command, a group holding only that command.

    Typer builds every command's options from its signature before running any (tens of
    milliseconds for all of them); a run of one command needs only its own. The usage lines,
    help and errors of that command are the same; anything else (no command, ``--help``, a group
    such as ``vehicles``, an unknown name) gets the whole application.
    """
    name = args[0] if args else ""
    if name and not name.startswith("-"):
        for info in app.registered_commands:
            if (info.name or typer.main.get_command_name(info.callback.__name__)) == name:
                commands, groups = app.registered_commands, app.registered_groups
                try:
                    app.registered_commands, app.registered_groups = [info], []
                    return typer.main.get_command(app)
                finally:
                    app.registered_commands, app.registered_groups = commands, groups
    if args == ["--version"]:
        return _root_group()
    return typer.main.get_command(app)


def _root_group():
    """``app`` built without its commands (its groups kept): enough for ``--version`` and the top-level help."""
    commands = app.registered_commands
    try:
        app.registered_commands = []
        return typer.main.get_command(app)
    finally:
        app.registered_commands = commands


def _top_level_help(args: list[str]) -> str | None:
    """``ffplan``, ``ffplan --help``, ``ffplan -h``: the help text laid out without rich (None: let Typer do it)."""
    if args not in ([], ["--help"], ["-h"]):
        return None
    from ffplan.cli.help import group_help

    try:
        root = _root_group()
        return group_help(app, root, root.make_context("ffplan", [], resilient_parsing=True))
    except Exception:  # a Typer whose internals differ: its own help, as before
        return None


def _as_option(exc: FfplanError, args: list[str]) -> str:
    """The error's text, a planner's complaint about a field named as the option the user gave for it.

    ``park --offset 6 --curve arcs``: the planner says "field 'offset'"; the user wrote ``--offset``. A field the
    user did not give an option for (an offset from the vehicle's profile, say) keeps its field name.
    """
    from ffplan.errors import FieldError

    if isinstance(exc, FieldError) and exc.field.isidentifier():
        option = "--" + exc.field.replace("_", "-")
        if any(a == option or a.startswith(option + "=") for a in args):
            return f"option {option}: {exc.message}"
    return str(exc)


def main(argv: Sequence[str] | None = None) -> None:
    """Run the CLI; every error is one line on stderr and an exit code, never a traceback."""
    try:  # typer >= 0.26 vendors click
        from typer._click import exceptions as click_errors
    except ImportError:  # pragma: no cover - older typer depends on click
        from click import exceptions as click_errors

    args = list(sys.argv[1:] if argv is None else argv)
    help_text = _top_level_help(args)
    command = _click_command(args) if help_text is None else None
    empty = _empty_path(command, args) if command is not None else None
    if empty:
        sys.stderr.write(f"ffplan: error: {empty}\n")
        sys.exit(EXIT_INPUT)
    clash = _stdout_clash(args)
    if clash:
        sys.stderr.write(f"ffplan: error: option {clash} - and --json both write to stdout; give {clash} a file\n")
        sys.exit(EXIT_INPUT)
    if sys.stdout is None or _stdout_closed():
        sys.stdout = _ClosedStdout()
    if argv is None and "batch" in args[:1]:
        signals.release()  # batch handles its own signals: its workers, its output
    elif argv is None:
        # SIGINT, SIGTERM, SIGHUP end a single command cleanly: one line, exit 128 + the signal (ffplan.signals)
        signals.install()
        # The objects made so far (modules, the command) live until the end: the collection at the end
        # (:func:`_exit_without_teardown`) need not look at them again, only at what the command made.
        gc.freeze()
    if argv is None and hasattr(signal, "SIGPIPE") and "batch" not in args[:1]:
        # A reader that stops early (ffplan table | head) ends ffplan as it ends other Unix tools, by
        # SIGPIPE, rather than as typer would, by a silent exit 1 (our "infeasible"). batch handles it itself.
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    output = sys.modules.get("ffplan.output")  # a run in-process after another: stdout carries no data yet
    if output is not None:
        output.forget_data_stdout()
    profiles = sys.modules.get("ffplan.profiles")  # nor has it read a profile yet
    if profiles is not None:
        profiles.forget_reads()
    try:
        if command is None:
            sys.stdout.write(help_text + "\n")  # typer's help ends with click's echo of an empty line too
            result = 0
        else:
            result = command.main(args=args, prog_name="ffplan", standalone_mode=False)
        _flush_stdout()
    except signals.Stopped as exc:
        signals.settle()
        sys.stderr.write(f"ffplan: {exc.message}\n")
        sys.exit(exc.exit_code)
    except click_errors.UsageError as exc:
        if type(exc).__name__ == "NoArgsIsHelpError" and exc.ctx is not None:
            sys.stdout.write(exc.ctx.get_help() + "\n")
            sys.exit(0)
        hint = ""
        if exc.ctx is not None and not isinstance(exc, click_errors.NoSuchOption):
            hint = f" (see '{exc.ctx.command_path} --help')"
        sys.stderr.write(f"ffplan: error: {_one_line(_bound_echoes(exc.format_message(), args))}{hint}\n")
        sys.exit(EXIT_INPUT)
    except click_errors.ClickException as exc:
        sys.stderr.write(f"ffplan: error: {_one_line(_bound_echoes(exc.format_message(), args))}\n")
        sys.exit(EXIT_INPUT)
    except FfplanError as exc:
        sys.stderr.write(f"ffplan: error: {_one_line(_as_option(exc, args))}\n")
        sys.exit(exc.exit_code)
    except OSError as exc:  # a file or stdout that failed outside the readers and writers: bad input, not a bug
        if isinstance(exc, BrokenPipeError):
            sys.stderr.close()
            sys.exit(0)
        from ffplan.validation import show_path

        # Files are read and written through readers and writers that name what failed; what gets here
        # without a file name is a write to standard output, and with one, a file looked at on the way
        # (read or written: the error does not say which).
        where = f"cannot access {show_path(exc.filename)}" if exc.filename else "cannot write standard output"
        reason = "no space left" if exc.errno in (errno.ENOSPC, errno.EDQUOT) else (exc.strerror or str(exc))
        sys.stderr.write(f"ffplan: error: {where}: {reason}\n")
        sys.exit(EXIT_INPUT)
    except (typer.Abort, click_errors.Abort if hasattr(click_errors, "Abort") else typer.Abort):
        sys.stderr.write("ffplan: interrupted\n")
        sys.exit(130)
    except KeyboardInterrupt:
        sys.stderr.write("ffplan: interrupted\n")
        sys.exit(130)
    except BrokenPipeError:
        # The reader of stdout went away (``ffplan ... | head``): not an error of ours.
        sys.stderr.close()
        sys.exit(0)
    except Exception as exc:  # a bug of ours: still one line, and an exit code of its own
        where = f"{type(exc).__name__}: {_one_line(str(exc))}" if str(exc) else type(exc).__name__
        sys.stderr.write(f"ffplan: internal error: {where} (please report it with the command that caused it)\n")
        sys.exit(EXIT_INTERNAL)
    code = result if isinstance(result, int) else 0
    if argv is None and "batch" not in args[:1]:
        signals.settle()  # answered: no signal turns the way out into a traceback
        _exit_without_teardown(code)
    sys.exit(code)


def _exit_without_teardown(code: int) -> None:
    """End the process after one command without the interpreter's teardown of every module.

    Clearing the modules at exit (numpy, typer, ffplan: several hundred) costs about 30 ms, as
    much as a quick command's own work. The exit handlers still run (``atexit``), unreachable
    objects are collected (closing any file left to the garbage collector), and both standard
    streams are flushed; with another thread still running, or without ``atexit._run_exitfuncs``,
    it is a normal exit instead. The objects that existed before the command ran (the modules,
    frozen by :func:`main` with :func:`gc.freeze`) are not collected again: a full collection of
    them alone costs about 10 ms.
    """
    import atexit
    import threading

    run_exit_handlers = getattr(atexit, "_run_exitfuncs", None)
    if run_exit_handlers is None or threading.active_count() > 1:
        sys.exit(code)
    run_exit_handlers()
    gc.collect()
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            if stream is not None:
                stream.flush()
    os._exit(code)

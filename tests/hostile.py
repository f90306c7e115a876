"""Shared checks of the hostile-input tests (tests/test_hostile_*.py).

``verdict(run)`` names what is wrong with an answer to hostile input (None when
it is right): an exit code outside {0, 1, 2}, an "internal error", a warning on
stderr, a bad-input answer that is not exactly one ``ffplan: error:`` line.

Setting ``FFPLAN_HOSTILE_TALLY=FILE`` records one JSON line per generated input
(category and verdict) in FILE instead of failing: that is how the counts per
failure class were measured before and after the fix (the same derandomized
examples run against both versions of the code).
"""

from __future__ import annotations

import json
import os
import warnings

import numpy as np

TALLY = os.environ.get("FFPLAN_HOSTILE_TALLY")


def verdict(run) -> str | None:
    """The failure class of an answer to hostile input, or None when it is acceptable."""
    if "internal error" in run.err or run.code == 3:
        return "internal error (exit 3)"
    if "Traceback" in run.err:
        return "traceback"
    if "Warning" in run.err or "warning:" in run.err.lower():
        return "warning on stderr"
    if run.code not in (0, 1, 2):
        return f"exit {run.code}"
    if run.code == 2:
        lines = run.err_lines
        if len(lines) != 1 or not lines[0].startswith("ffplan: error: "):
            return "bad input not one error line"
        if len(lines[0]) > 1000:
            return "error line over 1000 characters"
    return None


def judge(category: str, run, extra: str | None = None) -> None:
    """Assert the answer is acceptable (or, with FFPLAN_HOSTILE_TALLY, record its verdict)."""
    problem = verdict(run) or extra
    if TALLY:
        with open(TALLY, "a", encoding="utf-8") as handle:
            handle.write(json.dumps({"category": category, "problem": problem}) + "\n")
        return
    assert problem is None, (problem, run.code, run.err[:2000])


def cli_commands():
    """(the words of the command, its click command) for every command of the application, groups walked."""
    import typer

    from ffplan.cli.app import app

    def walk(command, path):
        if hasattr(command, "commands"):
            for name, sub in command.commands.items():
                yield from walk(sub, [*path, name])
        else:
            yield path, command

    return list(walk(typer.main.get_command(app), []))


def strict(call):
    """Run ``call()`` with every numpy floating-point event numpy would print (not underflow) and every RuntimeWarning turned into an error.

    A warning the core would print becomes an exception, which the CLI answers as an
    internal error (exit 3): so a passing test proves that no warning is printed.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        with np.errstate(divide="raise", over="raise", invalid="raise", under="ignore"):  # numpy prints no underflow
            return call()

"""The top-level ``ffplan --help`` without building every command or importing rich.

Typer renders help with rich (``typer.rich_utils`` imports rich's console, markdown, panel and
table modules and lays the panels out: about 0.1 s, more than the rest of the start-up), and
builds every command's options first, though the listing shows only each command's name and
first paragraph. This module lays out the same text in the same panels with plain string
operations: the usage line, the application's help, the root options, one row per command
and the epilog, wrapped as rich wraps them, so that the output is the same characters as
Typer's (without colours). Anything it does not reproduce exactly (rich markup or emoji
codes in a help text, a deprecated or hidden-panel command, an option with a value) makes
:func:`group_help` return None, and Typer renders the help as before.
"""

from __future__ import annotations

import inspect
import os
import re

from ffplan.console import wrap

__all__ = ["group_help", "terminal_width"]

#: Rich markup tags (``[bold]``, ``[/]``) and emoji codes (``:smile:``) that rich would interpret.
_RICH_SYNTAX = re.compile(r"\[[a-z#/@][^\[]*?]|:\S*?:")


def terminal_width() -> int:
    """The width rich would give Typer's help console: ``TERMINAL_WIDTH``, ``COLUMNS``, the terminal, else 80."""
    for name in ("TERMINAL_WIDTH", "COLUMNS"):
        value = os.environ.get(name)
        if value is not None and value.isdigit() and int(value) > 0:
            return int(value)
    for fd in (0, 1, 2):
        try:
            columns = os.get_terminal_size(fd).columns
        except (AttributeError, ValueError, OSError):
            continue
        if os.environ.get("TERM", "").lower() in ("dumb", "unknown"):
            return 80
        return columns or 80
    return 80


def _paragraph_lines(text: str, width: int) -> list[str]:
    """Lines of a help text: hard line breaks kept, each line wrapped to ``width``."""
    out: list[str] = []
    for line in text.split("\n"):
        out.extend(wrap(line, width))
    return out


def _pad(line: str, width: int) -> str:
    return line + " " * max(0, width - len(line))


def _padded_block(lines: list[str], width: int) -> list[str]:
    """Rich's ``Padding(..., 1)``: a blank line, each line indented by one and padded, a blank line."""
    return [" " * width, *(_pad(" " + line, width) for line in lines), " " * width]


def _panel(title: str, rows: list[str], width: int) -> list[str]:
    """A rich ``Panel`` with a left-aligned title, rounded box and one column of padding."""
    top = f"╭─ {title} "
    inner = width - 4
    return [
        top + "─" * max(0, width - len(top) - 1) + "╮",
        *(f"│ {_pad(row, inner)} │" for row in rows),
        "╰" + "─" * (width - 2) + "╯",
    ]


def _table(cells: list[list[str]], fixed: list[int], width: int) -> list[str] | None:
    """Rows of a borderless rich table (padding (0, 1), no edge padding), the last column taking the rest.

    ``fixed``: the widths of every column but the last (the content, without padding).
    """
    gaps = 2 * len(fixed)
    last = width - sum(fixed) - gaps
    if last < 10:
        return None
    out: list[str] = []
    for row in cells:
        lead = "".join(_pad(cell, w) + "  " for cell, w in zip(row[:-1], fixed))
        for i, line in enumerate(_paragraph_lines(row[-1], last)):
            out.append((lead if i == 0 else " " * len(lead)) + line)
    return out


def _first_paragraph(text: str) -> str:
    return inspect.cleandoc(text).split("\n\n")[0].strip()


def _command_help(info) -> str:
    """The help a command's row shows: its short help, else its help or docstring (as typer builds it)."""
    if info.short_help:
        return info.short_help
    if info.help is not None:
        return inspect.cleandoc(info.help)
    return inspect.getdoc(info.callback) or ""


def group_help(app, root, ctx, width: int | None = None) -> str | None:
    """The top-level help of ``app`` as Typer prints it (without colours), or None to let Typer print it.

    Parameters
    ----------
    app : typer.Typer
        The application; its commands are listed from their registrations, not built.
    root : click.Group
        ``app`` built without its commands (its groups kept): the usage, the root options, the
        application's help and epilog, and the groups' rows come from it.
    ctx : click.Context
        A context of ``root`` (for the usage line and the options).
    width : int, optional
        The width of the help, characters (default: as rich would choose it, :func:`terminal_width`).

    Returns
    -------
    str or None
        The help text, newline-terminated; None where it would differ from Typer's.
    """
    from typer.main import get_command_name

    width = terminal_width() if width is None else width
    if width < 40:
        return None
    texts: list[str] = []

    # Options: flags only (no value, no default shown, not required), with a long name.
    option_rows: list[list[str]] = []
    for param in root.get_params(ctx):
        if getattr(param, "hidden", False):
            continue
        if not getattr(param, "is_flag", False) or param.default or param.required or getattr(param, "secondary_opts", None) \
                or getattr(param, "envvar", None) or getattr(param, "rich_help_panel", None) \
                or getattr(param, "deprecated", False):
            return None
        long_names = [o for o in param.opts if "--" in o]
        short_names = [o for o in param.opts if "--" not in o]
        texts.append(param.help or "")
        option_rows.append([",".join(long_names), ",".join(short_names), "", "", "", _first_paragraph(param.help or "")])

    # Commands: the registered commands (not built), then the groups (built, small).
    command_rows: list[list[str]] = []
    for info in app.registered_commands:
        if info.hidden:
            continue
        if info.deprecated or info.rich_help_panel:
            return None
        name = info.name or get_command_name(info.callback.__name__)
        text = _command_help(info)
        texts.append(text)
        command_rows.append([name, _first_paragraph(text)])
    for name in root.list_commands(ctx):
        command = root.get_command(ctx, name)
        if command is None or command.hidden:
            continue
        if command.deprecated or getattr(command, "rich_help_panel", None):
            return None
        text = command.short_help or command.help or ""
        texts.append(text)
        command_rows.append([command.name or name, _first_paragraph(text)])

    help_text = inspect.cleandoc(root.help or "").partition("\f")[0]
    epilog = root.epilog or ""
    texts += [help_text, epilog]
    if root.deprecated or any("\b" in t or "\x1b" in t or _RICH_SYNTAX.search(t) for t in texts):
        return None

    lines = _padded_block(wrap(root.get_usage(ctx), width - 2), width)
    if help_text:
        first, *rest = help_text.split("\n\n")
        body = wrap(inspect.cleandoc(first.replace("\n", " ").strip()), width - 2)
        if rest:
            body += [""] + _paragraph_lines(inspect.cleandoc("\n\n".join(rest)), width - 2)
        lines += [_pad(" " + line, width) for line in body] + [" " * width]
    inner = width - 4
    if option_rows:
        fixed = [max(len(row[k]) for row in option_rows) for k in range(5)]
        rows = _table(option_rows, fixed, inner)
        if rows is None:
            return None
        lines += _panel("Options", rows, width)
    if command_rows:
        rows = _table(command_rows, [max(len(row[0]) for row in command_rows)], inner)
        if rows is None:
            return None
        lines += _panel("Commands", rows, width)
    if epilog:
        lines += _padded_block(_paragraph_lines(inspect.cleandoc(epilog), width - 2), width)
    return "\n".join(lines) + "\n"

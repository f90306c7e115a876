"""Tables and lines for output that is not a terminal, laid out as rich lays them out, without rich.

Importing rich's console and table modules and rendering one table costs about 30 ms, as much
as the rest of a quick command such as ``ffplan xmin``. When standard output is a file or a
pipe, rich writes no colours, and the layout of the project's tables (box ``SIMPLE_HEAD``,
left-aligned title and caption, one space of padding, no wrapping when the table fits) is
plain string work: :class:`PlainConsole` writes the same characters as rich would.

Whatever it does not reproduce exactly (a table wider than the console, rich markup it does
not know, an escaped ``\\[``, emoji codes, wide or combining characters, a renderable that is
not a :class:`Table` or a string, any option of ``print``) goes to a rich console, created
on first use, so that the output is always rich's. On a terminal :func:`ffplan.output.console`
returns a rich console as before (colours, the terminal's width), and a :class:`Table` renders
there through its ``__rich__``.
"""

from __future__ import annotations

import os
import re
import sys
import unicodedata
from collections.abc import Sequence
from typing import Any, TextIO

__all__ = ["Table", "PlainConsole", "wrap", "plain_markup", "plain_allowed"]

#: rich's markup tags (``rich.markup.RE_TAGS``).
_TAGS = re.compile(r"((\\*)\[([a-z#/@][^[]*?)])")
#: Emoji codes rich might replace (``:smile:``); any such text goes to rich.
_EMOJI = re.compile(r":\S*?:")


def wrap(text: str, width: int) -> list[str]:
    """Greedy word wrap of one line as rich wraps it (``rich._wrap.divide_line``); a long word is folded.

    A word (with the spaces after it) goes on the current line while the word without its
    trailing spaces fits; spaces at the end of a line are kept as far as they fit in ``width``
    (rich's ``rstrip_end``). ``[""]`` for an empty line.
    """
    width = max(1, width)
    lines: list[str] = []
    line = ""
    for word in re.findall(r"\s*\S+\s*", text):
        if len(line) + len(word.rstrip()) <= width:
            line += word
            continue
        if line:
            lines.append(_rstrip_end(line, width))
        while len(word.rstrip()) > width:
            lines.append(word[:width])
            word = word[width:]
        line = word
    lines.append(_rstrip_end(line or text, width))
    return lines


def _rstrip_end(line: str, width: int) -> str:
    """Trailing spaces beyond ``width`` removed, as ``rich.text.Text.rstrip_end``."""
    excess = len(line) - width
    if excess <= 0:
        return line
    spaces = len(line) - len(line.rstrip())
    return line[:len(line) - min(spaces, excess)]


def plain_markup(text: str) -> str | None:
    """``text`` with rich's markup tags removed, as rich shows it without colours; None where rich might differ.

    None for an escaped tag (``\\[``), an emoji code, a closing tag without its opening tag
    (rich raises there), wide or zero-width characters, and control characters.
    """
    if _EMOJI.search(text) or not plain_allowed(text):
        return None
    open_tags: list[str] = []
    out: list[str] = []
    position = 0
    for match in _TAGS.finditer(text):
        if match.group(2):  # backslashes before a tag: rich's escaping
            return None
        out.append(text[position:match.start()])
        position = match.end()
        tag = match.group(3)
        if tag.startswith("/"):
            name = tag[1:].strip()
            if not open_tags:
                return None
            if name:
                if name not in open_tags:
                    return None
                del open_tags[len(open_tags) - 1 - open_tags[::-1].index(name)]
            else:
                open_tags.pop()
        else:
            open_tags.append(tag.split("=", 1)[0].strip() if tag.startswith("@") else tag.strip())
    out.append(text[position:])
    result = "".join(out)
    return None if "\\" in result and "[" in result else result


def plain_allowed(text: str) -> bool:
    """Whether every character of ``text`` is one terminal cell wide (no control, wide or combining characters)."""
    if text.isascii():
        return text.isprintable()
    for char in text:
        if not char.isprintable() or unicodedata.combining(char) or unicodedata.east_asian_width(char) in "WF":
            return False
    return True


class Table:
    """A table as :func:`ffplan.output.table` makes it: rendered plainly or, on a terminal, by rich.

    Parameters
    ----------
    title, caption : str or None
        Above and below the table, left-aligned, wrapped to the table's width.
    columns : sequence of (str, str)
        Each column's header and justification (``"left"`` or ``"right"``). A header is literal
        text, never markup, so that a unit such as ``R_min [m]`` is shown as written.
    rows : sequence of sequence of str
        The cells, one string each.
    show_header : bool
        Whether the header row (and the rule under it) is drawn.
    """

    def __init__(self, title: str | None, columns: Sequence[tuple[str, str]], rows: Sequence[Sequence[str]],
                 caption: str | None = None, show_header: bool = True) -> None:
        self.title = title
        self.caption = caption
        self.columns = [(str(h), j) for h, j in columns]
        self.rows = [list(r) for r in rows]
        self.show_header = show_header

    def add_row(self, *cells: str) -> None:
        self.rows.append(list(cells))

    def add_column(self, header: str, justify: str = "right") -> None:
        self.columns.append((header, justify))

    def __rich__(self):
        """The rich Table (box ``SIMPLE_HEAD``), for a rich console."""
        from rich import box
        from rich.table import Table as RichTable
        from rich.text import Text

        result = RichTable(title=self.title, caption=self.caption, box=box.SIMPLE_HEAD, title_justify="left",
                           caption_justify="left", show_header=self.show_header)
        for header, justify in self.columns:
            result.add_column(Text(header), justify=justify)
        for row in self.rows:
            result.add_row(*row)
        return result

    def plain_lines(self, width: int) -> list[str] | None:
        """The lines rich would print on a console ``width`` wide without colours; None where it might differ."""
        n = len(self.columns)
        if n == 0 or any(len(row) != n for row in self.rows):
            return None
        headers = [h if plain_allowed(h) else None for h, _ in self.columns]  # literal, as Text(h) is
        cells = [[plain_markup(str(c)) for c in row] for row in self.rows]
        if any(h is None or "\n" in h for h in headers) or any(c is None or "\n" in c for row in cells for c in row):
            return None
        texts = ([headers] if self.show_header else []) + cells
        widths = [max([len(row[k]) for row in texts] or [0]) for k in range(n)]
        table_width = sum(widths) + 3 * n + 1  # one space of padding each side, dividers and edges one space
        if table_width > width or 0 in widths or any(j not in ("left", "right") for _, j in self.columns):
            return None

        def line(row: list[str]) -> str:
            # rich strips a right-justified cell before padding it, but measured it with its trailing spaces
            parts = [c.ljust(w) if j == "left" else c.rstrip().rjust(w) for c, w, (_, j) in zip(row, widths, self.columns)]
            return "  " + "   ".join(parts) + "  "

        def annotation(text: str | None) -> list[str] | None:
            if text is None:
                return []
            plain = plain_markup(text)
            if plain is None:
                return None
            return [piece.ljust(table_width) for part in plain.split("\n") for piece in wrap(part, table_width)]

        title, caption = annotation(self.title), annotation(self.caption)
        if title is None or caption is None:
            return None
        out = [*title, " " * table_width]
        if self.show_header:
            out += [line(headers), " " + "─" * (table_width - 2) + " "]
        out += [line(row) for row in cells]
        return [*out, " " * table_width, *caption]


class PlainConsole:
    """The part of ``rich.console.Console`` the commands use, writing plain text to a file that is not a terminal.

    ``print(table_or_text)`` writes what rich would; anything else, and any method not defined
    here, goes to a rich console on the same file (created on first use).
    """

    def __init__(self, file: TextIO, width: int) -> None:
        self.file = file
        self.width = width
        self._rich = None

    def _rich_console(self):
        if self._rich is None:
            from rich.console import Console

            self._rich = Console(file=self.file, width=self.width, highlight=False, soft_wrap=False)
        return self._rich

    def __getattr__(self, name: str) -> Any:
        return getattr(self._rich_console(), name)

    def _plain(self, renderable: object) -> list[str] | None:
        if isinstance(renderable, Table):
            return renderable.plain_lines(self.width)
        if isinstance(renderable, str):
            plain = plain_markup(renderable)
            if plain is None:
                return None
            return [piece for part in plain.split("\n") for piece in wrap(part, self.width)]
        return None

    def print(self, *objects: Any, **options: Any) -> None:
        lines = self._plain(objects[0]) if len(objects) == 1 and not options else None
        if lines is None:
            self._rich_console().print(*objects, **options)
            return
        self.file.write("".join(line + "\n" for line in lines))


def plain_console_allowed() -> bool:
    """Whether rich would write no colours to a non-terminal here (no ``FORCE_COLOR``, ``TTY_COMPATIBLE``, Jupyter)."""
    env = os.environ
    if env.get("FORCE_COLOR") or env.get("TTY_COMPATIBLE", "") == "1" or env.get("TTY_INTERACTIVE", "") == "1":
        return False
    return "ipykernel" not in sys.modules and "google.colab" not in sys.modules

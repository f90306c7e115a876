"""Cold start: the top-level help and the tables written without rich are the characters rich writes.

``ffplan --help`` is laid out by :mod:`ffplan.cli.help` without building the commands, and a
table to a file or pipe by :class:`ffplan.console.PlainConsole`; both must print exactly what
Typer and rich print (without colours), fall back to them where they would differ, and keep
rich out of the quick commands' imports.
"""

from __future__ import annotations

import io
import os
import subprocess
import sys

import pytest
import typer
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from ffplan.console import PlainConsole, Table, plain_markup, wrap

def _app_module():
    import ffplan.cli  # noqa: F401  (registers the commands)

    return sys.modules["ffplan.cli.app"]


def _rich_print(renderable, width: int) -> str:
    from rich.console import Console

    out = io.StringIO()
    Console(file=out, width=width, highlight=False, soft_wrap=False).print(renderable)
    return out.getvalue()


def _plain_print(renderable, width: int) -> str:
    out = io.StringIO()
    PlainConsole(out, width).print(renderable)
    return out.getvalue()


# --- the top-level help ---------------------------------------------------------------------------


@pytest.mark.parametrize("width", [40, 57, 80, 123, 200])
def test_top_level_help_is_typers_rich_help_character_for_character(monkeypatch, width):
    app_module = _app_module()
    monkeypatch.delenv("TERMINAL_WIDTH", raising=False)
    monkeypatch.setenv("COLUMNS", str(width))
    fast = app_module._top_level_help(["--help"])
    assert fast is not None
    typers = CliRunner().invoke(app_module.app, ["--help"], env={"COLUMNS": str(width)}).output
    assert fast + "\n" == typers


def test_top_level_help_lists_every_registered_command_with_its_first_paragraph(monkeypatch):
    app_module = _app_module()
    monkeypatch.setenv("COLUMNS", "400")
    text = app_module._top_level_help(["-h"])
    names = [info.name or typer.main.get_command_name(info.callback.__name__)
             for info in app_module.app.registered_commands] + [g.name for g in app_module.app.registered_groups]
    assert len(names) >= 15
    rows = [line.strip("│ ").split(None, 1) for line in text.splitlines() if line.startswith("│ ")]
    listed = {row[0]: row[1].strip() for row in rows if row}
    for name in names:
        assert name in listed, name
    assert listed["xmin"].startswith("Minimum transfer length X_min")
    assert "--version" in listed and "--help" in listed
    assert "Example: ffplan xmin --vehicle car --curve all" in text


def test_bare_ffplan_prints_the_help_once_and_exits_0(capsys):
    app_module = _app_module()
    with pytest.raises(SystemExit) as stop:
        app_module.main([])
    assert stop.value.code == 0
    out = capsys.readouterr()
    assert out.out.count("Usage: ffplan [OPTIONS] COMMAND [ARGS]...") == 1
    assert out.err == ""


def test_help_fast_path_declines_what_it_does_not_copy(monkeypatch):
    from ffplan.cli.help import group_help

    monkeypatch.setenv("COLUMNS", "80")

    def built(app):
        root = typer.main.get_command(app)
        return group_help(app, root, root.make_context("demo", [], resilient_parsing=True))

    plain = typer.Typer(add_completion=False)

    @plain.command()
    def one() -> None:
        """A plain first paragraph."""

    @plain.command()
    def two() -> None:
        """Another."""

    assert built(plain) is not None

    marked = typer.Typer(add_completion=False)

    @marked.command()
    def bold() -> None:
        """Some [bold]rich markup[/bold] here."""

    @marked.command()
    def other() -> None:
        """Plain."""

    assert built(marked) is None

    valued = typer.Typer(add_completion=False)

    @valued.callback()
    def root(level: int = typer.Option(3, help="A root option with a value.")) -> None:
        """Root."""

    @valued.command()
    def three() -> None:
        """Plain."""

    assert built(valued) is None


def test_version_is_still_one_line_and_exit_0(capsys):
    from ffplan import __version__

    app_module = _app_module()
    with pytest.raises(SystemExit) as stop:
        app_module.main(["--version"])
    assert stop.value.code == 0 and capsys.readouterr().out == f"ffplan {__version__}\n"


def test_an_unknown_top_level_option_is_still_one_error_line_exit_2(capsys):
    app_module = _app_module()
    with pytest.raises(SystemExit) as stop:
        app_module.main(["--helpp"])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and err.startswith("ffplan: error: ") and err.count("\n") == 1 and "--helpp" in err


# --- tables and lines without rich ----------------------------------------------------------------


TABLES = [
    Table("X_min for car: L = 2.4 m, φmax = 40°", [("curve", "left"), ("eq.", "right"), ("R_min [m]", "right")],
          [["quintic", "19-20", "2.860"], ["cosine", "23", "2.860"]], caption="k1: where the steering peaks."),
    Table("Plan", [("", "left"), ("", "left")], [["vehicle", "car (L 2.4, φmax 40°)"], ["gap Δx2", "6.200 m"]],
          show_header=False),
    Table("A title much longer than the table it stands above, which rich wraps to the table's width",
          [("a", "right"), ("b", "left")], [["1", "x"], ["22", "yy"]],
          caption="limits: speed 1.0 m/s, acceleration 0.5 m/s², steering rate 30 deg/s, and more words here"),
    Table("[bold]styled[/] title", [("h [°]", "right"), ("[m]", "left")], [["[red]1[/red]", "two  "], ["3", ""]]),
    Table("empty", [("only", "right")], []),
]


@pytest.mark.parametrize("width", [60, 160])
@pytest.mark.parametrize("index", range(len(TABLES)))
def test_a_plain_table_is_riches_character_for_character(index, width):
    table = TABLES[index]
    assert table.plain_lines(width) is not None or width == 60
    assert _plain_print(table, width) == _rich_print(table.__rich__(), width)


@pytest.mark.parametrize("renderable", [
    Table("wider than the console " * 3, [("x" * 50, "right"), ("y" * 50, "left")], [["1", "2"]]),
    Table("escaped", [("a", "right")], [["\\[not a tag]"]]),
    Table("emoji :smile:", [("a", "right")], [["1"]]),
    Table("wide", [("a", "right")], [["日本"]]),
    "[bold green]feasible[/]: a verdict that is long enough to be wrapped by the console at its width, twice over.",
    "closing [/] without an opening tag is rich's error",
])
def test_what_plain_output_does_not_copy_goes_to_rich(renderable):
    width = 60
    if isinstance(renderable, str) and "[/] without" in renderable:
        from rich.errors import MarkupError

        with pytest.raises(MarkupError):
            _plain_print(renderable, width)
        return
    assert _plain_print(renderable, width) == _rich_print(renderable, width)


_WORDS = st.sampled_from(["a", "bb", "ccc", "φ", "°", "[m]", "[b]x[/b]", "Δx1", "12.345", "-", "eq. 8", " ", "  "])
_CELL = st.lists(_WORDS, max_size=5).map("".join)


@settings(max_examples=60, deadline=None)
@given(
    headers=st.lists(st.tuples(_CELL, st.sampled_from(["left", "right"])), min_size=1, max_size=4),
    rows=st.lists(st.lists(_CELL, min_size=4, max_size=4), max_size=4),
    title=st.one_of(st.none(), st.lists(_WORDS, max_size=30).map(" ".join)),
    caption=st.one_of(st.none(), st.lists(_WORDS, max_size=30).map(" ".join)),
    show_header=st.booleans(),
    width=st.integers(20, 120),
)
def test_any_table_plain_or_not_prints_as_rich_prints_it(headers, rows, title, caption, show_header, width):
    table = Table(title, headers, [row[:len(headers)] for row in rows], caption=caption, show_header=show_header)
    assert _plain_print(table, width) == _rich_print(table.__rich__(), width)


@settings(max_examples=60, deadline=None)
@given(text=st.lists(_WORDS, max_size=40).map(" ".join), width=st.integers(5, 80))
def test_a_line_prints_as_rich_prints_it(text, width):
    assert _plain_print(text, width) == _rich_print(text, width)


def test_wrap_folds_a_word_longer_than_the_line_and_keeps_short_lines():
    assert wrap("", 10) == [""]
    assert wrap("abc def", 10) == ["abc def"]
    assert wrap("abcdefghijkl", 5) == ["abcde", "fghij", "kl"]
    assert plain_markup("R_min [m]") == "R_min "
    assert plain_markup("\\[x]") is None


@pytest.mark.parametrize("args", [["xmin"], ["park", "--gap", "6.2"], ["moveoff"], ["vehicles"], ["vehicles", "show", "truck"], ["curves"]])
def test_command_tables_to_a_pipe_are_riches(monkeypatch, args):
    import ffplan.console

    app_module = _app_module()
    runner = CliRunner()
    plain = runner.invoke(app_module.app, args, env={"COLUMNS": "160"})
    monkeypatch.setattr(ffplan.console, "plain_console_allowed", lambda: False)
    rich = runner.invoke(app_module.app, args, env={"COLUMNS": "160"})
    assert plain.exit_code == rich.exit_code == 0
    assert plain.output == rich.output
    assert "─" in plain.output


# --- what the quick commands import ---------------------------------------------------------------


@pytest.mark.parametrize("args", [["--help"], ["xmin"], ["park", "--gap", "6.2", "--json"]])
def test_quick_commands_import_neither_rich_console_nor_typers_rich_help(tmp_path, args):
    proc = subprocess.run([sys.executable, "-X", "importtime", "-m", "ffplan", *args], cwd=tmp_path,
                          capture_output=True, text=True, env={**os.environ, "COLUMNS": "120"})
    assert proc.returncode == 0, proc.stderr[-500:]
    imported = {line.split("|")[-1].strip() for line in proc.stderr.splitlines() if "|" in line}
    assert "typer.main" in imported  # the import log is really there
    # numpy.polynomial pulls in numpy.ma (~15 ms of a start): the fitted curve's Gauss-Legendre nodes wait for use
    assert not imported & {"rich.console", "rich.table", "typer.rich_utils", "scipy", "matplotlib", "numpy.ma",
                           "numpy.polynomial"}


def test_a_batch_of_every_fast_command_imports_no_masked_arrays(tmp_path):
    # np.unique asks numpy.ma whether its array is masked: ~10 ms of every batch start; the batch sorts itself
    jobs = tmp_path / "jobs.csv"
    # more than 8 rows with repeated results: the writer's path for repeated floats is taken too
    jobs.write_text("command,vehicle,curve,offset,gap,max_moves,max_steer\n"
                    "xmin,car,quintic,2.4,,,\nxmin,truck,cosine,,,,33\npark,car,,,6.2,1,\npark,robot,,,3.6,1,\n"
                    + "xmin,car,cubic,2.5,,,\n" * 10)
    proc = subprocess.run([sys.executable, "-X", "importtime", "-m", "ffplan", "batch", str(jobs), "--jobs", "1",
                           "-o", str(tmp_path / "out.csv")], cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-500:]
    imported = {line.split("|")[-1].strip() for line in proc.stderr.splitlines() if "|" in line}
    assert "ffplan.batch.commands" in imported
    assert not imported & {"numpy.ma", "numpy.polynomial", "scipy", "matplotlib"}
    assert (tmp_path / "out.csv").read_text().count(",ok,") == 14


# --- the exit without the interpreter's teardown --------------------------------------------------


def _run_python(code: str, tmp_path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)


def test_the_quick_exit_runs_exit_handlers_flushes_and_keeps_the_code(tmp_path):
    proc = _run_python(
        "import atexit, sys\n"
        "import ffplan.cli\n"
        "app = sys.modules['ffplan.cli.app']\n"
        "atexit.register(lambda: sys.stdout.write(' and the handler ran'))\n"
        "sys.stdout.write('buffered answer')\n"
        "sys.stderr.write('a note')\n"
        "app._exit_without_teardown(3)\n"
        "sys.stdout.write(' never printed')\n", tmp_path)
    assert proc.returncode == 3
    assert proc.stdout == "buffered answer and the handler ran"
    assert proc.stderr == "a note"


def test_the_quick_exit_waits_for_a_running_thread_like_a_normal_exit(tmp_path):
    proc = _run_python(
        "import sys, threading, time\n"
        "import ffplan.cli\n"
        "app = sys.modules['ffplan.cli.app']\n"
        "threading.Thread(target=lambda: (time.sleep(0.2), print('thread finished'))).start()\n"
        "app._exit_without_teardown(1)\n", tmp_path)
    assert proc.returncode == 1 and proc.stdout == "thread finished\n"


def test_a_single_command_freezes_what_exists_before_it_and_still_collects_its_own_garbage(tmp_path):
    """main() freezes the modules' objects (the exit's collection skips them); what the command leaves in a
    reference cycle is still collected, its finaliser run, before the process ends."""
    proc = _run_python(
        "import gc, sys\n"
        "import ffplan.cli\n"
        "app = sys.modules['ffplan.cli.app']\n"
        "class Left:\n"
        "    def __del__(self):\n"
        "        sys.stdout.write('|cycle collected')\n"
        "def command(*args, **kwargs):\n"
        "    left = Left(); left.me = left\n"
        "    sys.stderr.write(f'frozen {gc.get_freeze_count()}')\n"
        "    return 0\n"
        "class Command:\n"
        "    main = staticmethod(command)\n"
        "app._click_command = lambda args: Command()\n"
        "sys.argv = ['ffplan', 'xmin']\n"
        "app.main()\n", tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "|cycle collected"
    frozen = int(proc.stderr.removeprefix("frozen "))
    assert frozen > 5000  # the modules imported so far, not scanned again at the exit


def test_a_whole_command_with_files_exits_with_its_answers_complete(tmp_path):
    """Exit 0 and 1 through the quick exit: the JSON on stdout and the files written are whole."""
    import json

    base = [sys.executable, "-m", "ffplan"]
    ok = subprocess.run([*base, "park", "--gap", "6.2", "--json", "--csv", "p.csv", "--trajectory", "t.csv"],
                        cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0 and ok.stderr == ""
    assert json.loads(ok.stdout)["feasible"] is True
    lines = (tmp_path / "p.csv").read_text().splitlines()
    assert lines[0].startswith("leg,gear,s,x,y") and len(lines) > 50
    assert all(len(line.split(",")) == len(lines[0].split(",")) for line in lines)
    assert len((tmp_path / "t.csv").read_text().splitlines()) > 50
    short = subprocess.run([*base, "park", "--gap", "3", "--max-moves", "1", "--json"], cwd=tmp_path,
                           capture_output=True, text=True, timeout=120)
    assert short.returncode == 1 and json.loads(short.stdout)["feasible"] is False
    assert short.stderr.startswith("ffplan: infeasible: gap 3.00 m") and short.stderr.count("\n") == 1


@pytest.mark.parametrize("columns", ["abc", "0", "-5", ""])
def test_a_table_command_with_a_meaningless_columns_variable_prints_at_160(tmp_path, columns):
    proc = subprocess.run([sys.executable, "-m", "ffplan", "xmin"], cwd=tmp_path, capture_output=True, text=True,
                          env={**os.environ, "COLUMNS": columns}, timeout=120)
    assert proc.returncode == 0 and proc.stderr == ""
    assert proc.stdout.splitlines()[0].startswith("X_min for car")

"""Defects found by a hostile review of this stage (multi-move, turn, gaps, curves, batch), each pinned by a test."""

from __future__ import annotations

import pytest

from conftest import assert_input_error


@pytest.fixture
def jobs(tmp_path):
    path = tmp_path / "jobs.csv"
    path.write_text("command,offset\nxmin,2.0\n", encoding="utf-8")
    return path


def test_batch_of_an_empty_path_says_an_empty_path_not_a_directory(ffplan):
    run = ffplan("batch", "")
    assert_input_error(run, "argument FILE", "an empty path", "'-' for standard input")
    assert "directory" not in run.err


@pytest.mark.parametrize("flag", ["-o", "--output"])
def test_batch_output_to_an_empty_path_says_an_empty_path(ffplan, jobs, flag):
    run = ffplan("batch", str(jobs), flag, "")
    assert_input_error(run, "option --output", "an empty path")
    assert "directory" not in run.err


def test_batch_help_lists_every_batch_command(ffplan):
    from ffplan.batch import COMMANDS

    text = " ".join(ffplan("batch", "--help").out.split())
    listed = text.split("command is any planning command:")[1].split("(case")[0]
    assert {name.strip(" ,") for name in listed.split()} == set(COMMANDS)

"""The answers of a fixed set of commands do not change (contracts grow only by addition).

See ``tests/golden/cases.py``: every JSON key recorded must hold the same
value (exactly: the planner is deterministic), every CSV column recorded must
hold the same text, and every exit code must be the same. Human tables are not
compared (they gain rows as features grow); their numbers are in the JSON.
"""

from __future__ import annotations

import csv
import io
import json
import sys
from pathlib import Path

import pytest

GOLDEN = Path(__file__).resolve().parent / "golden"
sys.path.insert(0, str(GOLDEN))

from cases import BATCH_CSV, CASES  # noqa: E402

RECORDED = json.loads((GOLDEN / "recorded.json").read_text())


def _json_documents(text: str) -> list[object]:
    text = text.strip()
    try:
        return [json.loads(text)]
    except json.JSONDecodeError:
        return [json.loads(line) for line in text.splitlines() if line.strip()]


def _assert_contains(old: object, new: object, where: str) -> None:
    """``new`` holds everything ``old`` holds: the same values, new keys allowed in mappings."""
    if isinstance(old, dict):
        assert isinstance(new, dict), where
        for key, value in old.items():
            assert key in new, f"{where}.{key} disappeared"
            _assert_contains(value, new[key], f"{where}.{key}")
    elif isinstance(old, list):
        assert isinstance(new, list) and len(new) == len(old), f"{where}: length changed"
        for i, (a, b) in enumerate(zip(old, new)):
            _assert_contains(a, b, f"{where}[{i}]")
    else:
        assert new == old, f"{where}: {old!r} became {new!r}"


def _csv_columns(text: str) -> dict[str, list[str]]:
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    return {name: [row[i] if i < len(row) else "" for row in body] for i, name in enumerate(header)}


def _compare_text(old: str, new: str, where: str) -> None:
    if not old.strip():
        assert not new.strip(), f"{where}: output appeared"
        return
    first = old.lstrip()[:1]
    if first in "{[":
        olds, news = _json_documents(old), _json_documents(new)
        assert len(news) == len(olds), f"{where}: {len(olds)} documents became {len(news)}"
        for i, (a, b) in enumerate(zip(olds, news)):
            _assert_contains(a, b, f"{where}#{i}")
    elif "," in old.splitlines()[0]:
        oc, nc = _csv_columns(old), _csv_columns(new)
        for name, values in oc.items():
            assert name in nc, f"{where}: column {name} disappeared"
            assert nc[name] == values, f"{where}: column {name} changed"
        assert list(nc)[: len(oc)] == list(oc), f"{where}: columns reordered"


@pytest.mark.parametrize("name,argv,files", CASES, ids=[c[0] for c in CASES])
def test_recorded_answers_are_unchanged(ffplan, tmp_path, name, argv, files):
    (tmp_path / "jobs.csv").write_text(BATCH_CSV)
    rec = RECORDED[name]
    assert rec["argv"] == argv, "cases.py changed: re-record deliberately"
    run = ffplan(*argv)
    assert run.code == rec["code"], (run.code, run.err)
    if argv[0] not in ("park", "moveoff") or "--json" in argv:
        _compare_text(rec["stdout"], run.out, f"{name}:stdout")
    for file in files:
        _compare_text(rec["files"][file], (tmp_path / file).read_text(), f"{name}:{file}")

"""The answers of a fixed set of commands do not change (contracts grow only by addition).

See ``tests/golden/cases.py``. Every JSON key recorded must still be there
with the same value, every CSV column recorded must still be there in the
same place with the same cells, and every exit code must be the same.

"The same" is exact for structure and text: keys, list lengths, column
names and order, strings, booleans, nulls, integers (move counts, exit codes)
and the text of every non-numeric cell. Real numbers agree within
:data:`RELATIVE` of the recorded value, or within :data:`ABSOLUTE` (metres or
radians, degrees being stricter still) where the value is near zero: the
last bits of a float depend on which vector paths numpy and the BLAS pick on
the CPU at hand, so the recording is a tolerance, not a byte string. Human
tables are not compared (they gain rows as features grow); their numbers are
in the JSON.
"""

from __future__ import annotations

import csv
import io
import json
import math
import sys
from pathlib import Path

import pytest

GOLDEN = Path(__file__).resolve().parent / "golden"
sys.path.insert(0, str(GOLDEN))

from cases import BATCH_CSV, CASES  # noqa: E402

pytestmark = pytest.mark.golden

RECORDED = json.loads((GOLDEN / "recorded.json").read_text())

#: Largest relative difference of a recorded real number.
RELATIVE = 1e-9
#: Largest absolute difference of a recorded real number near zero (m, rad; degrees are held to it too).
ABSOLUTE = 1e-9


def same_number(old: float, new: float) -> bool:
    """``new`` is ``old`` within the tolerance; non-finite values must be identical."""
    if not (math.isfinite(old) and math.isfinite(new)):
        return old == new or (math.isnan(old) and math.isnan(new))
    return abs(new - old) <= max(RELATIVE * abs(old), ABSOLUTE)


def _json_documents(text: str) -> list[object]:
    text = text.strip()
    try:
        return [json.loads(text)]
    except json.JSONDecodeError:
        return [json.loads(line) for line in text.splitlines() if line.strip()]


def assert_contains(old: object, new: object, where: str) -> None:
    """``new`` holds everything ``old`` holds: the same structure and values, new keys allowed in mappings."""
    if isinstance(old, dict):
        assert isinstance(new, dict), f"{where}: a mapping became {type(new).__name__}"
        for key, value in old.items():
            assert key in new, f"{where}.{key} disappeared"
            assert_contains(value, new[key], f"{where}.{key}")
    elif isinstance(old, list):
        assert isinstance(new, list) and len(new) == len(old), f"{where}: length changed"
        for i, (a, b) in enumerate(zip(old, new)):
            assert_contains(a, b, f"{where}[{i}]")
    elif isinstance(old, float) and not isinstance(new, bool) and isinstance(new, (int, float)):
        assert same_number(old, float(new)), f"{where}: {old!r} became {new!r}"
    else:  # text, booleans, null and integers (counts, codes) are exact, and so is their type
        assert type(new) is type(old) and new == old, f"{where}: {old!r} became {new!r}"


def _real(cell: str) -> float | None:
    """The cell as a real number when it is written as one (``1.5``, ``2e-3``, ``nan``), else None.

    A cell without a decimal point or exponent (``3``, ``row``, ``true``) is compared as text, so that a
    count or a name must be exactly the same.
    """
    if not any(mark in cell.lower() for mark in (".", "e", "nan", "inf")):
        return None
    try:
        return float(cell)
    except ValueError:
        return None


def same_cell(old: str, new: str) -> bool:
    a, b = _real(old), _real(new)
    if a is None or b is None:
        return old == new
    return same_number(a, b)


def _csv_columns(text: str) -> dict[str, list[str]]:
    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    return {name: [row[i] if i < len(row) else "" for row in body] for i, name in enumerate(header)}


def compare_text(old: str, new: str, where: str) -> None:
    if not old.strip():
        assert not new.strip(), f"{where}: output appeared"
        return
    first = old.lstrip()[:1]
    if first in "{[":
        olds, news = _json_documents(old), _json_documents(new)
        assert len(news) == len(olds), f"{where}: {len(olds)} documents became {len(news)}"
        for i, (a, b) in enumerate(zip(olds, news)):
            assert_contains(a, b, f"{where}#{i}")
    elif "," in old.splitlines()[0]:
        oc, nc = _csv_columns(old), _csv_columns(new)
        assert list(nc)[: len(oc)] == list(oc), f"{where}: columns renamed, removed or reordered"
        for name, values in oc.items():
            assert len(nc[name]) == len(values), f"{where}: column {name} has {len(nc[name])} rows, not {len(values)}"
            for i, (a, b) in enumerate(zip(values, nc[name])):
                assert same_cell(a, b), f"{where}: column {name} row {i + 1}: {a!r} became {b!r}"
    else:
        assert new == old, f"{where}: text changed"


@pytest.mark.parametrize("name,argv,files", CASES, ids=[c[0] for c in CASES])
def test_recorded_answers_are_unchanged(ffplan, tmp_path, name, argv, files):
    (tmp_path / "jobs.csv").write_text(BATCH_CSV)
    rec = RECORDED[name]
    assert rec["argv"] == argv, "cases.py changed: re-record deliberately"
    run = ffplan(*argv)
    assert run.code == rec["code"], (run.code, run.err)
    if argv[0] not in ("park", "moveoff") or "--json" in argv:
        compare_text(rec["stdout"], run.out, f"{name}:stdout")
    for file in files:
        compare_text(rec["files"][file], (tmp_path / file).read_text(), f"{name}:{file}")


# The comparison itself: it must tell a last-bit difference from a change of answer or contract.

def test_a_last_bit_difference_passes_and_a_real_change_fails():
    assert same_number(0.15160429948481707, 0.1516042994848173)
    assert same_number(0.0, 3e-10) and not same_number(0.0, 2e-9)
    assert not same_number(5.370117738254171, 5.370117748254171)  # 1e-8 m
    assert not same_number(float("nan"), 1.0) and same_number(float("nan"), float("nan"))
    assert not same_number(float("inf"), 1e308)
    assert_contains({"gap": 5.0, "moves": 3, "feasible": True}, {"gap": 5.0 + 1e-15, "moves": 3, "feasible": True,
                                                                   "new": 1}, "ok")
    for changed in ({"gap": 5.0, "moves": 4, "feasible": True}, {"gap": 5.0, "moves": 3, "feasible": False},
                    {"gap": 5.0, "moves": 3.0, "feasible": True}, {"gap": 5.1, "moves": 3, "feasible": True},
                    {"moves": 3, "feasible": True}, {"gap": "5.0", "moves": 3, "feasible": True}):
        with pytest.raises(AssertionError):
            assert_contains({"gap": 5.0, "moves": 3, "feasible": True}, changed, "changed")
    with pytest.raises(AssertionError):
        assert_contains([1.0, 2.0], [1.0], "shorter")


def test_csv_cells_compare_numbers_within_the_tolerance_and_text_exactly():
    old = "leg,x,gear\n0,1.25,reverse\n1,2.5000000000000004,forward\n"
    compare_text(old, "leg,x,gear,new\n0,1.2500000000000002,reverse,7\n1,2.5,forward,8\n", "ok")
    for changed in ("leg,x,gear\n0,1.26,reverse\n1,2.5,forward\n",        # a number
                    "leg,x,gear\n0,1.25,forward\n1,2.5,forward\n",        # a text cell
                    "leg,x,gear\n1,1.25,reverse\n1,2.5,forward\n",        # an integer cell
                    "x,leg,gear\n1.25,0,reverse\n2.5,1,forward\n",        # column order
                    "leg,x,gear\n0,1.25,reverse\n"):                     # a row
        with pytest.raises(AssertionError):
            compare_text(old, changed, "changed")

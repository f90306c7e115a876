"""Record the answers of the golden cases: ``python tests/golden/record.py``.

Run it only to freeze a deliberate change of a contract (and say so in the
commit); the test compares against the recording, never against itself.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from cases import BATCH_CSV, CASES  # noqa: E402


def run_case(argv: list[str], files: list[str], command: list[str]) -> dict[str, object]:
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "jobs.csv").write_text(BATCH_CSV)
        env = {**os.environ, "COLUMNS": "200"}
        proc = subprocess.run([*command, *argv], cwd=tmp, env=env, capture_output=True, text=True, timeout=300)
        return {
            "code": proc.returncode,
            "stdout": proc.stdout,
            "files": {name: (Path(tmp) / name).read_text() for name in files},
        }


def main() -> None:
    command = [sys.executable, "-m", "ffplan"]
    recorded = {name: {"argv": argv, **run_case(argv, files, command)} for name, argv, files in CASES}
    for rec in recorded.values():  # human tables are not compared (see test_golden.py): not kept
        if rec["argv"][0] in ("park", "moveoff") and "--json" not in rec["argv"]:
            rec["stdout"] = None
    (HERE / "recorded.json").write_text(json.dumps(recorded, indent=1, sort_keys=True) + "\n")
    print(f"recorded {len(recorded)} cases")


if __name__ == "__main__":
    main()

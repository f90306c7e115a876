"""The Dask example maps the batch core over the partitions of a dask.dataframe: the same answers as the core.

Needs the ``dask`` extra (the ``test`` extra includes it, so CI runs this).
"""

from __future__ import annotations

import csv

import pytest

pytest.importorskip("dask.dataframe", reason="the dask extra is not installed (pip install '.[dask]')")
distributed = pytest.importorskip("distributed")
pd = pytest.importorskip("pandas")

from ffplan.batch import run_jobs  # noqa: E402
from ffplan.batch.dask_example import answer_csv, answer_frame, meta, to_frame  # noqa: E402


def _jobs(path):
    header = ["command", "vehicle", "curve", "gap", "offset", "clearance", "space_ahead"]
    rows = []
    for i in range(120):
        kind = i % 6
        if kind < 3:
            rows.append(["xmin", ["car", "truck", "robot"][kind], ["quintic", "cubic", "cosine"][i % 3], "", f"{1 + i / 100:.2f}", "", ""])
        elif kind < 5:
            rows.append(["park", "car", "", f"{4.6 + i / 40:.3f}", "", f"{(i % 4) / 20:.2f}", ""])
        else:
            rows.append(["moveoff", "car", "auto", "", "", "", f"{0.5 + i / 60:.2f}"])
    rows += [["lanechange", "car", "", "", "", "", ""], ["park", "car", "", "abc", "", "", ""]]
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)
    return header, rows


@pytest.mark.slow
def test_dask_partitions_on_a_local_cluster_give_the_cores_answers(tmp_path):
    path = tmp_path / "jobs.csv"
    header, rows = _jobs(path)
    with distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None,
                                  local_directory=str(tmp_path / "dask")) as cluster, distributed.Client(cluster):
        answers = answer_csv(str(path), blocksize=800)
        assert answers.npartitions >= 3  # several partitions, numbered across
        got = answers.compute().reset_index(drop=True)
    want = to_frame(run_jobs({name: [r[k] for r in rows] for k, name in enumerate(header)}).columns())
    pd.testing.assert_frame_equal(got, want)
    assert got["row"].tolist() == list(range(1, len(rows) + 1))
    assert got["status"].tolist().count("error") == 2
    assert list(got.columns) == list(meta().columns)


def test_answer_frame_is_one_partition():
    frame = pd.DataFrame({"command": ["xmin", "park"], "vehicle": ["truck", ""], "gap": ["", "6.2"]})
    answers = answer_frame(frame, first_row=41)
    assert answers["row"].tolist() == [41, 42]
    assert answers["status"].tolist() == ["ok", "ok"]
    assert answers.dtypes.to_dict() == meta().dtypes.to_dict()

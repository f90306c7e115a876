"""The batch core mapped over the partitions of a ``dask.dataframe`` (an example; needs the ``dask`` extra).

For tables that outgrow one machine (every kerbside space of a city against
a fleet), Dask schedules the work; ffplan only supplies the function of one
partition, :func:`answer_frame`, which is :func:`ffplan.batch.run_jobs`
on a pandas frame. Install and run::

    pip install 'ffplan[dask]'

    from dask.distributed import Client
    from ffplan.batch.dask_example import answer_csv

    with Client():                                   # or Client("tcp://scheduler:8786")
        answers = answer_csv("spaces-*.csv", blocksize="64MB")
        answers.to_csv("answers-*.csv", index=False)  # or .to_parquet("answers/")

The input is the same CSV as ``ffplan batch`` takes (every cell read as
text, empty cells empty), the output the same columns, with the same row
numbers: rows are numbered across the files of the glob in order, which
costs one extra pass over the input to count the rows of each partition
(cheap beside planning them). Messages name the row but not the file line.
Vehicle files and ``vehicles_dir`` are paths on the workers.

This module is the only one of ffplan that imports dask or pandas, and it
imports them when called, not when imported.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from ffplan.batch.core import output_types, run_jobs

if TYPE_CHECKING:  # pragma: no cover
    import dask.dataframe
    import pandas

__all__ = ["require_dask", "meta", "to_frame", "answer_frame", "answer_csv"]

_INSTALL = "pip install 'ffplan[dask]'"


def require_dask() -> tuple[Any, Any, Any]:
    """``(dask, dask.dataframe, pandas)``, or an ImportError that says how to install them."""
    try:
        import dask
        import dask.dataframe as dd
        import pandas as pd
    except ImportError as exc:
        raise ImportError(f"ffplan.batch.dask_example needs dask and pandas, which ffplan does not install by "
                          f"default: {_INSTALL} ({exc})") from exc
    return dask, dd, pd


def _pandas():
    try:
        import pandas as pd
    except ImportError as exc:
        raise ImportError(f"ffplan.batch.dask_example needs pandas: {_INSTALL} ({exc})") from exc
    return pd


_DTYPES = {"float": "float64", "int": "Int64", "bool": "boolean", "str": "string"}  # nullable: empty cells


def to_frame(columns: Mapping[str, list[object]]) -> "pandas.DataFrame":
    """A pandas frame of batch output columns, with the dtypes of :func:`meta` (floats NaN where empty)."""
    pd = _pandas()
    types = output_types()
    data = {}
    for name, values in columns.items():
        dtype = _DTYPES[types.get(name, "str")]
        if dtype == "float64":
            values = [float("nan") if v is None else v for v in values]
        data[name] = pd.Series(values, dtype=dtype)
    return pd.DataFrame(data, columns=list(columns))


def meta() -> "pandas.DataFrame":
    """The empty frame that describes a partition of answers (for ``map_partitions`` / ``from_delayed``)."""
    return to_frame({name: [] for name in output_types()})


def answer_frame(frame: "pandas.DataFrame", first_row: int = 1,
                 vehicles_dir: str | os.PathLike[str] | None = None) -> "pandas.DataFrame":
    """Answer a pandas frame of jobs (text cells, as ``ffplan batch`` reads them): one partition."""
    jobs = {str(name).strip(): frame[name].tolist() for name in frame.columns}
    answers = run_jobs(jobs, first_row=first_row, vehicles_dir=vehicles_dir)
    return to_frame(answers.columns())


def answer_csv(urlpath: str | list[str], *, blocksize: str | int | None = "64MB",
               vehicles_dir: str | os.PathLike[str] | None = None, **read_csv: Any) -> "dask.dataframe.DataFrame":
    """The answers to the jobs of CSV file(s) as a lazy ``dask.dataframe`` (one partition per block).

    Parameters
    ----------
    urlpath : str or list of str
        Files or a glob, anything ``dask.dataframe.read_csv`` takes.
    blocksize : str or int or None
        Bytes per partition (None: one per file).
    vehicles_dir : path, optional
        As ``ffplan batch --vehicles-dir``.
    **read_csv
        More arguments for ``dask.dataframe.read_csv``.
    """
    dask, dd, _ = require_dask()
    jobs = dd.read_csv(urlpath, blocksize=blocksize, dtype=str, keep_default_na=False, na_filter=False,
                       skip_blank_lines=True, **read_csv)
    lengths = jobs.map_partitions(len).compute().tolist()
    starts = [1]
    for length in lengths[:-1]:
        starts.append(starts[-1] + int(length))
    answer = dask.delayed(answer_frame, pure=True)
    parts = [answer(part, start, vehicles_dir) for part, start in zip(jobs.to_delayed(), starts)]
    return dd.from_delayed(parts, meta=meta(), verify_meta=True)

"""Batch runs: many planning jobs in one table, answered with numpy over the rows that share a command.

The library view is one function, columns in → columns out::

    from ffplan.batch import run_jobs

    answers = run_jobs({"command": ["xmin", "park"], "vehicle": ["truck", "car"], "gap": ["", "6.2"]})
    table = answers.columns()   # {"row": [1, 2], "command": [...], ..., "status": ["ok", "ok"], "x_min": [...], ...}

``ffplan batch`` streams a CSV or JSON Lines file through the same function
chunk by chunk (:func:`run_batch`), optionally on several processes; the
optional :mod:`ffplan.batch.dask_example` maps it over the partitions of a
``dask.dataframe``. Commands are entries of a registry
(:mod:`ffplan.batch.registry`); ``xmin``, ``park`` and ``moveoff`` are
registered in :mod:`ffplan.batch.commands`.

Modules: ``registry`` (commands as data, cell parsing, the row-by-row
adapter), ``commands`` (the entries), ``core`` (:func:`run_jobs`, the output
columns), ``io`` (chunked CSV/JSONL reading and writing), ``parallel``
(chunks in order on a process pool), ``runner`` (a whole run, for the CLI),
``dask_example`` (needs the ``dask`` extra).
"""

from ffplan.batch.core import Answers, output_columns, output_types, run_jobs
from ffplan.batch.registry import COMMANDS, Command, CommandOutput, Option, Result, register, row_by_row
from ffplan.batch.runner import Summary, run_batch

__all__ = [
    "run_jobs",
    "Answers",
    "output_columns",
    "output_types",
    "COMMANDS",
    "Command",
    "CommandOutput",
    "Option",
    "Result",
    "register",
    "row_by_row",
    "run_batch",
    "Summary",
]

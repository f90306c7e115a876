"""The ``ffplan`` command line: parse options, call the core, render the result.

Each module here holds the commands of one family and registers them on the
one Typer ``app``; none of them plans anything itself. Exit codes:

=====  ==========================================================
0      the answer is feasible (or the command succeeded)
1      the request is infeasible: an answer, with the reason in numbers
2      bad input: an option, a profile file or a batch file; one line on stderr
=====  ==========================================================
"""

from ffplan.cli.app import add_manoeuvres, app, main
from ffplan.cli import batch, core, curves, manoeuvres, parking, tight  # noqa: F401  (registers the other commands)

add_manoeuvres()  # then one command per entry of ffplan.manoeuvres.registry, in its order

__all__ = ["app", "main"]

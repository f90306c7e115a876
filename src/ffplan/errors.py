"""The exception tree of ffplan.

Only bad input is an exception. An infeasible request (a gap too short, a
steering limit exceeded) is a result with ``feasible=False`` and a reason, never
an exception.

::

    FfplanError                 base of everything ffplan raises on purpose
    └── InputError              bad input from the user; the CLI exits with code 2
        ├── FieldError          a bad field of a value object (Vehicle, ...)
        ├── ProfileError        a vehicle profile file (names the file and field)
        └── OptionError         a command-line or batch option (names the option)

The CLI catches ``FfplanError`` once, prints ``str(error)`` as one line on
stderr and exits with ``error.exit_code``.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["FfplanError", "InputError", "FieldError", "ProfileError", "OptionError", "EXIT_OK", "EXIT_INFEASIBLE", "EXIT_INPUT", "EXIT_INTERNAL"]

#: Exit code of a feasible answer.
EXIT_OK = 0
#: Exit code of an infeasible answer: not an error, an answer (the reason is printed).
EXIT_INFEASIBLE = 1
#: Exit code of bad input (an option, a profile file, a batch file).
EXIT_INPUT = 2
#: Exit code of an internal error (a bug): one line on stderr, never a traceback.
EXIT_INTERNAL = 3


class FfplanError(Exception):
    """Base of the errors ffplan raises on purpose."""

    exit_code = EXIT_INPUT


class InputError(FfplanError, ValueError):
    """Bad input: the message says what was wrong and what would be valid."""


class FieldError(InputError):
    """A value object built with a bad field; callers add where it came from."""

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        self.message = message
        super().__init__(f"field '{field}': {message}")


class ProfileError(InputError):
    """A vehicle profile that cannot be used.

    Parameters
    ----------
    source : str or Path
        The file (or other source) of the profile.
    field : str or None
        The offending field, or None for a problem with the file as a whole.
    message : str
        What is wrong and what would be valid.
    """

    def __init__(self, source: str | Path, field: str | None, message: str) -> None:
        from ffplan.validation import quote, show_path

        self.source = str(source)
        self.field = field
        self.message = message
        shown = show_path(self.source)[1:-1]  # bounded, control characters escaped
        # a field is named as the file spells it, which may be any key: bounded and escaped as a value is
        where = f"{shown}: field {quote(str(field))}" if field else shown
        super().__init__(f"{where}: {message}")


class OptionError(InputError):
    """A bad value of a named option (``--offset``) or batch column (``offset``)."""

    def __init__(self, option: str, message: str) -> None:
        self.option = option
        self.message = message
        super().__init__(f"option {option}: {message}")

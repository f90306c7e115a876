"""``python -m ffplan`` and the ``ffplan`` console script: the command line of :mod:`ffplan.cli`.

The signals that end a command (:mod:`ffplan.signals`) are handled from the first moment: the command
line's imports take a quarter of a second, and a Ctrl-C then printed a traceback.
"""

import sys


def main() -> None:
    """Run the command line on ``sys.argv``; a signal during its start-up ends it as one during the command does."""
    from ffplan import signals

    signals.install()
    try:
        from ffplan.cli import main as run
    except signals.Stopped as exc:
        signals.settle()
        if sys.argv[1:2] == ["batch"]:  # batch answers every one of its signals as an interruption: 130
            sys.stderr.write("ffplan: interrupted\n")
            sys.exit(130)
        sys.stderr.write(f"ffplan: {exc.message}\n")
        sys.exit(exc.exit_code)
    run()


if __name__ == "__main__":
    main()

"""``python -m ffplan``: the same program as the ``ffplan`` console script."""

from ffplan.cli import main

if __name__ == "__main__":
    main()

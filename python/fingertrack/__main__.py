"""``python -m fingertrack``: the command line (see :mod:`fingertrack.cli`)."""

from fingertrack.cli import main

if __name__ == "__main__":
    main()

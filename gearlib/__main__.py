"""``python -m gearlib``: the command line interface (gearlib.cli)."""
import sys

from gearlib.cli import main

if __name__ == "__main__":
    sys.exit(main())

"""``python -m deduction``: see :mod:`deduction.cli`."""

import sys

from deduction.cli import main

if __name__ == "__main__":
    sys.exit(main())

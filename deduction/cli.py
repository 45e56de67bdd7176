"""``python -m deduction``: deduce an intention from recordings, generate for a new table.

Exit status 0 on success; 2 with one line ``error: ...`` on bad input (the file and what is
wrong). ``--debug`` or ``TOOL_HANDLING_DEBUG=1`` shows the traceback instead.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence

from deduction import console
from deduction.commands.arguments import (
    DEDUCE_DESCRIPTION,
    DEMONSTRATION_SUFFIXES,
    EXAMPLES,
    EXIT_BAD_INPUT,
    GENERATE_DESCRIPTION,
    PLOT_SUFFIXES,
    POSE_FORMAT,
    QUATERNION_TOLERANCE,
    InputError,
    build_parser,
    parse_pose,
)
from deduction.commands.deduce import run_deduce
from deduction.commands.generate import run_generate
from deduction.demonstration import DemonstrationError
from deduction.serialization import DeductionFileError

__all__ = [
    "DEDUCE_DESCRIPTION",
    "DEMONSTRATION_SUFFIXES",
    "EXAMPLES",
    "EXIT_BAD_INPUT",
    "GENERATE_DESCRIPTION",
    "PLOT_SUFFIXES",
    "POSE_FORMAT",
    "QUATERNION_TOLERANCE",
    "InputError",
    "build_parser",
    "main",
    "parse_pose",
    "run_deduce",
    "run_generate",
]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    arguments = list(sys.argv[1:] if argv is None else argv)
    console.configure_logging(console.verbosity_level(arguments))
    try:
        args = build_parser().parse_args(arguments)
    except SystemExit as stop:  # --help, or a bad argument already reported in one line
        return stop.code if isinstance(stop.code, int) else EXIT_BAD_INPUT
    debug = args.debug or os.environ.get("TOOL_HANDLING_DEBUG", "") not in ("", "0")
    try:
        return run_deduce(args) if args.command == "deduce" else run_generate(args)
    except (InputError, DemonstrationError, DeductionFileError, OSError) as error:
        if debug:
            raise
        message = " ".join(str(error).split())
        print(f"error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT

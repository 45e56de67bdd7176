"""The convention every command line of the project follows on bad input.

- Arguments are checked before any work: an argparse ``type=`` of this module
  (:func:`seed`, :func:`positive_int`, :func:`input_file`, :func:`output_file`,
  :func:`output_folder`) or a :class:`UsageError` raised by the command itself.
- A bad argument or input file ends the command with exit status 2 and ONE line on stderr,
  ``error: <what> ...``, naming the argument or file and what is wrong.
- No traceback, unless ``--debug`` is among the arguments or the environment variable
  ``TOOL_HANDLING_DEBUG=1`` is set; then the error propagates with its traceback.
- A failure that is not the user's input (a bug, a crashed worker) ends with exit status 1,
  also in one line, which says how to get the traceback.
- Warnings (a missing optional extra) print as one ``warning: ...`` line each.
- ``-q``/``--quiet`` and ``-v``/``--verbose`` set how much the command logs
  (:mod:`deduction.console`): the log goes to standard output, progress bars only to a terminal.

Use::

    parser = cli_errors.ArgumentParser(prog="python -m x")
    parser.add_argument("--out", type=cli_errors.output_file(".npz"), required=True)
    def main(argv=None):
        return cli_errors.run(_main, argv)
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import NoReturn, TypeVar

from deduction import console

T = TypeVar("T")

DEBUG_FLAG = "--debug"
DEBUG_VARIABLE = "TOOL_HANDLING_DEBUG"
USAGE = 2  # exit status of a bad argument or input file (argparse's own)
FAILURE = 1  # exit status of a failure that is not the input's fault


class UsageError(ValueError):
    """A bad argument or input: the message is one line that names it."""


# Errors that mean "the input is wrong": exit 2 (deduction's DemonstrationError is a
# ValueError; OSError: a file that cannot be read or written). A CLI may add its own.
INPUT_ERRORS: tuple[type[BaseException], ...] = (ValueError, OSError)


class ArgumentParser(argparse.ArgumentParser):
    """An ``argparse.ArgumentParser`` whose errors are one ``error: ...`` line, exit 2.

    It knows ``--debug`` (anywhere on the line, also after a subcommand) and subparsers made
    from it are of the same class.
    """

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        if not any(a.dest == "debug" for a in self._actions):
            self.add_argument(DEBUG_FLAG, action="store_true",
                              help=f"show tracebacks (or set {DEBUG_VARIABLE}=1)")
        console.add_verbosity_flags(self)

    def error(self, message: str) -> NoReturn:
        """Print ``error: message (see PROG --help)`` and exit 2."""
        self.exit(USAGE, f"error: {_one_line(message)} (see {self.prog} --help)\n")


def debug_requested(argv: Sequence[str] | None = None) -> bool:
    """Whether ``--debug`` is in ``argv`` (default ``sys.argv[1:]``) or the debug variable is 1."""
    arguments = sys.argv[1:] if argv is None else argv
    return DEBUG_FLAG in arguments or os.environ.get(DEBUG_VARIABLE, "") == "1"


def run(main: Callable[[list[str]], int], argv: Sequence[str] | None = None, *,
        input_errors: tuple[type[BaseException], ...] = (), log_to_stderr: bool = False) -> int:
    """Call ``main(argv)`` under the convention of the module docstring; its exit status.

    ``log_to_stderr``: the command's product is on standard output (one JSON object), so its
    log lines and progress go to standard error.

    ``--debug`` is removed from ``argv`` before ``main`` sees it; ``input_errors`` are more
    exception types that mean bad input (exit 2), besides :data:`INPUT_ERRORS`.
    """
    arguments = list(sys.argv[1:] if argv is None else argv)
    debug = debug_requested(arguments)
    arguments = [a for a in arguments if a != DEBUG_FLAG]
    console.configure_logging(console.verbosity_level(arguments), to_stderr=log_to_stderr)
    formatwarning = warnings.formatwarning
    if not debug:  # warnings as one "warning: ..." line too, without the source line
        warnings.formatwarning = _one_line_warning
    try:
        return main(arguments)
    except SystemExit as stop:  # argparse's --help and errors, the command's own exits
        if stop.code is None or isinstance(stop.code, int):
            return stop.code or 0
        print(f"error: {_one_line(str(stop.code))}", file=sys.stderr)  # sys.exit("message")
        return USAGE
    except KeyboardInterrupt:
        if debug:
            raise
        print("error: interrupted", file=sys.stderr)
        return 130
    except INPUT_ERRORS + input_errors as error:
        if debug:
            raise
        print(f"error: {describe(error)}", file=sys.stderr)
        return USAGE
    except Exception as error:  # noqa: BLE001  (one line instead of a traceback, on purpose)
        if debug:
            raise
        print(f"error: {type(error).__name__}: {describe(error)} (rerun with {DEBUG_FLAG} or "
              f"{DEBUG_VARIABLE}=1 for the traceback)", file=sys.stderr)
        return FAILURE
    finally:
        warnings.formatwarning = formatwarning


def _one_line_warning(message, category, filename, lineno, line=None) -> str:
    return f"warning: {_one_line(str(message))}\n"


def describe(error: BaseException) -> str:
    """The error's message on one line; an OSError with its file name and reason."""
    if isinstance(error, OSError) and error.filename is not None and error.strerror:
        return f"{error.filename}: {error.strerror}"
    return _one_line(str(error)) or type(error).__name__


def _one_line(text: str) -> str:
    return " ".join(text.split())


def read_input(read: Callable[[Path], T], path: Path) -> T:
    """``read(path)``; whatever goes wrong is the file's fault: a :class:`UsageError` that
    names the file (a loader's own message is kept when it already names it)."""
    try:
        return read(path)
    except Exception as error:  # noqa: BLE001  (a raw EOFError, BadZipFile, MemoryError ...)
        text = describe(error)
        if isinstance(error, ValueError) and str(path) in text:
            raise UsageError(text) from error
        raise UsageError(f"{path}: cannot read it ({type(error).__name__}: {text})") from error


def fail(message: str) -> NoReturn:
    """Raise a :class:`UsageError` (convenience for checks inside a command)."""
    raise UsageError(message)


# --- argparse types ---------------------------------------------------------------------
def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None


def seed(text: str) -> int:
    """A seed of ``numpy.random.default_rng``: a whole number >= 0."""
    value = _integer(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"{value} is negative; a seed is a whole number >= 0")
    return value


def positive_int(text: str) -> int:
    """A whole number >= 1 (counts, workers)."""
    value = _integer(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} is less than 1")
    return value


def index(text: str) -> int:
    """An index from 0."""
    value = _integer(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"{value} is negative; indices count from 0")
    return value


def input_file(text: str) -> Path:
    """An existing, readable regular file."""
    path = Path(text)
    if not path.exists():
        raise argparse.ArgumentTypeError(f"{path}: no such file")
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{path} is a directory, not a file")
    if not os.access(path, os.R_OK):
        raise argparse.ArgumentTypeError(f"{path}: not readable (permission denied)")
    return path


def output_file(*suffixes: str) -> Callable[[str], Path]:
    """A type for a file to write: its suffix one of ``suffixes`` (any when none), not a
    directory, in a folder that exists or can be made and where a file can be created."""
    allowed = tuple(s.lower() for s in suffixes)

    def check(text: str) -> Path:
        path = Path(text)
        if path.is_dir():
            raise argparse.ArgumentTypeError(f"{path} is a directory; name a file in it")
        if allowed and path.suffix.lower() not in allowed:
            raise argparse.ArgumentTypeError(
                f"{path}: writes {' or '.join(allowed)} files, not "
                f"{path.suffix or 'a name without a suffix'}")
        _check_writable_folder(path.parent, path)
        return path

    return check


def output_folder(text: str) -> Path:
    """A folder to write into: an existing directory, or one that can be made."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{path} is a file, not a folder")
    _check_writable_folder(path, path)
    return path


def _check_writable_folder(folder: Path, named: Path) -> None:
    """Raise ArgumentTypeError naming ``named`` unless files can be created in ``folder``
    (or in the nearest existing ancestor, when ``folder`` is still to be made)."""
    existing = folder
    while not existing.exists():
        if existing.parent == existing:
            break
        existing = existing.parent
    if not existing.is_dir():
        raise argparse.ArgumentTypeError(f"{named}: {existing} is a file, not a folder")
    try:  # as root os.access says yes to everything; try it instead
        with tempfile.TemporaryFile(dir=existing):
            pass
    except OSError as error:
        raise argparse.ArgumentTypeError(
            f"{named}: cannot write in {existing} ({error.strerror or error})") from None

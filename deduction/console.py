"""How every command line of the project talks to its user: log lines by verbosity, progress.

- What a command says on its way (the steps, what it found) goes through :mod:`logging` to
  standard output, one plain line each: ``-q``/``--quiet`` keeps warnings and errors only,
  ``-v``/``--verbose`` adds debug lines, and a program that imports the package captures or
  silences it with the ordinary logging calls (the loggers are named after the modules).
- Progress of a long loop (:func:`with_progress`) is a tqdm bar on an interactive terminal
  and, in a log or a pipe, a line now and then (at most every :data:`LOG_EVERY_SECONDS`) and
  at the end, so a log file holds no bar redraws.

``sim.cli_errors`` (the project's convention for bad input) adds these flags to every parser.
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Iterable, Iterator, Sequence
from typing import TypeVar

T = TypeVar("T")

QUIET_FLAGS = ("-q", "--quiet")
VERBOSE_FLAGS = ("-v", "--verbose")
LOG_EVERY_SECONDS = 10.0  # s between progress lines in a log (non-interactive stream)
QUIET_BELOW_SECONDS = 3.0  # s: a loop done sooner logs nothing (no line per quick call)
_HANDLER_NAME = "tool-handling-console"

log = logging.getLogger(__name__)


def add_verbosity_flags(parser) -> None:
    """Add ``-q/--quiet`` and ``-v/--verbose`` to an ``argparse`` parser (once)."""
    if any(action.dest == "quiet" for action in parser._actions):
        return
    group = parser.add_mutually_exclusive_group()
    group.add_argument(*QUIET_FLAGS, dest="quiet", action="store_true",
                       help="only warnings and errors")
    group.add_argument(*VERBOSE_FLAGS, dest="verbose", action="store_true",
                       help="debug lines too")


def verbosity_level(argv: Sequence[str]) -> int:
    """The logging level that ``argv``'s flags ask for: WARNING, DEBUG or INFO (default)."""
    if any(flag in argv for flag in QUIET_FLAGS):
        return logging.WARNING
    if any(flag in argv for flag in VERBOSE_FLAGS):
        return logging.DEBUG
    return logging.INFO


def configure_logging(level: int = logging.INFO, *, to_stderr: bool = False) -> None:
    """Send the project's log lines at ``level`` and above to standard output (standard error
    with ``to_stderr``: a command that prints its product, e.g. one JSON object, on standard
    output), message only.

    The handler goes on the root logger once (calling again only changes the level and the
    stream), so lines of every package of the project and of the libraries it calls show alike.
    """
    root = logging.getLogger()
    handler = next((h for h in root.handlers if h.get_name() == _HANDLER_NAME), None)
    if handler is None:
        handler = _StandardOutput()
        handler.set_name(_HANDLER_NAME)
        handler.setFormatter(logging.Formatter("%(message)s"))
        root.addHandler(handler)
    handler.to_stderr = to_stderr
    handler.setLevel(level)
    root.setLevel(level)
    for noisy in ("numba", "matplotlib", "PIL", "h5py", "jax", "absl", "OpenGL"):
        logging.getLogger(noisy).setLevel(max(level, logging.WARNING))


class _StandardOutput(logging.StreamHandler):
    """A handler that writes to whatever ``sys.stdout`` (or, for a command whose standard
    output is its product, ``sys.stderr``) is when a line is logged (a test's capture, a
    redirected stream), not to the stream of the moment it was made."""

    def __init__(self) -> None:
        super().__init__()
        self.to_stderr = False

    @property
    def stream(self):  # noqa: D102
        return sys.stderr if self.to_stderr else sys.stdout

    @stream.setter
    def stream(self, value) -> None:  # StreamHandler.__init__ assigns stderr: ignored
        pass


def interactive(stream=None) -> bool:
    """Whether ``stream`` (default stderr, where bars go) is a terminal."""
    stream = sys.stderr if stream is None else stream
    return bool(getattr(stream, "isatty", lambda: False)())


def with_progress(iterable: Iterable[T], *, total: int | None = None, desc: str,
          enabled: bool = True, logger: logging.Logger | None = None,
          leave: bool = False) -> Iterator[T]:
    """Iterate ``iterable`` with word of its progress: a bar on a terminal, lines in a log.

    Parameters
    ----------
    iterable : iterable
        The work, one item a step.
    total : int, optional
        Steps in all (default ``len(iterable)`` where it has one).
    desc : str
        What the steps are, e.g. ``"execute"``.
    enabled : bool
        False says nothing.
    logger : logging.Logger, optional
        Where the lines go in a log (default this module's).
    leave : bool
        Keep the finished bar on the terminal.
    """
    if total is None and hasattr(iterable, "__len__"):
        total = len(iterable)  # type: ignore[arg-type]
    if not enabled:
        yield from iterable
        return
    if interactive():
        from tqdm import tqdm

        yield from tqdm(iterable, total=total, desc=desc, leave=leave)
        return
    logger = log if logger is None else logger
    started = last = time.monotonic()
    done, said = 0, False
    for item in iterable:
        yield item
        done += 1
        now = time.monotonic()
        if now - last >= LOG_EVERY_SECONDS:
            last, said = now, True
            logger.info("%s: %s (%.0f s)", desc, _count(done, total), now - started)
    elapsed = time.monotonic() - started
    if said or elapsed >= QUIET_BELOW_SECONDS:  # a loop of a moment needs no word
        logger.info("%s: %s done (%.0f s)", desc, _count(done, total), elapsed)


def _count(done: int, total: int | None) -> str:
    if not total:
        return f"{done}"
    return f"{done}/{total} ({100 * done / total:.0f} %)"

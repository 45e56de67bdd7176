"""What every reader and writer of demonstration files shares: the error, message helpers."""

from __future__ import annotations

from pathlib import Path

from deduction.demonstration import DemonstrationError

MIN_FILE_SAMPLES = 2  # a demonstration in a file has a start and an end (and a duration > 0)


class DemonstrationFileError(DemonstrationError):
    """A demonstration file that cannot be read; the message names the file."""


def one_line(error: BaseException | str) -> str:
    """An exception's message on one line (or its type's name when it has none)."""
    text = " ".join(str(error).split())
    return text or type(error).__name__


def shown(text: str, limit: int = 60) -> str:
    """``text`` quoted for a message, at most ``limit`` characters of it."""
    return repr(text[:limit] + ("..." if len(text) > limit else ""))


def existing_file(path: Path) -> None:
    """Refuse a path that is not a regular file, saying what it is instead."""
    if path.is_dir():
        raise DemonstrationFileError(f"{path}: is a directory, not a demonstration file")
    if not path.exists():
        raise DemonstrationFileError(f"{path}: no such file")
    if not path.is_file():
        raise DemonstrationFileError(f"{path}: not a regular file")

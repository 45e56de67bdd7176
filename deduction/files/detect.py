"""Telling which layout a demonstration file holds, by content first, then by name."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Literal

from deduction.files.common import DemonstrationFileError, existing_file, one_line

ZIP_SIGNATURES = (b"PK\x03\x04", b"PK\x05\x06")  # a local file header; an empty archive
NPY_SIGNATURE = b"\x93NUMPY"
DemonstrationFormat = Literal["npz", "csv"]


def _head(path: Path, size: int = 64) -> bytes:
    existing_file(path)
    try:
        with open(path, "rb") as handle:
            return handle.read(size)
    except OSError as error:
        raise DemonstrationFileError(f"{path}: cannot be read ({one_line(error)})") from error


def _looks_like_csv(head: bytes) -> bool:
    text = head.removeprefix(b"\xef\xbb\xbf").lstrip(b" \t\r\n\"")
    return text.startswith(b"t,") or text.startswith(b"t\",") or text.startswith(b"name,")


def demonstration_format(path: str | os.PathLike[str]) -> DemonstrationFormat:
    """Which layout ``path`` holds: ``"npz"`` or ``"csv"``, told by content, then by name.

    A zip archive is ``"npz"`` and text starting with a CSV header is ``"csv"`` whatever the
    file is called; other content is ``"csv"`` when the name ends in ``.csv`` (the CSV reader
    then says what is wrong with it) and refused otherwise.

    Raises
    ------
    DemonstrationFileError
        No such file, a directory, an unreadable or empty file, a single ``.npy`` array, or
        content that is neither layout; the message names the file.
    """
    path = Path(path)
    head = _head(path)
    if not head:
        raise DemonstrationFileError(f"{path}: empty file, not a demonstration file")
    if head.startswith(ZIP_SIGNATURES):
        return "npz"
    if head.startswith(NPY_SIGNATURE):
        raise DemonstrationFileError(
            f"{path}: a single .npy array, not an .npz archive of demonstrations "
            "(layout: deduction.io)"
        )
    if _looks_like_csv(head) or path.suffix.lower() == ".csv":
        return "csv"
    what = "an .npz file is a zip archive" if path.suffix.lower() == ".npz" else (
        "expected an .npz archive or a .csv demonstration")  # fmt: skip
    raise DemonstrationFileError(
        f"{path}: not a demonstration file ({what}; it starts with {head[:16]!r})"
    )

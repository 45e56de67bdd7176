"""The arrays of an ``.npz`` archive, each header checked before its data is allocated.

Every member's dtype, dimensions and declared size (against the bytes the archive holds), the
total size (against the file's size: zip bombs are refused) and the shapes against each other
are checked from the ``.npy`` headers alone; object arrays (pickles) are never read.
"""

from __future__ import annotations

import math
import zipfile
import zlib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.lib.format as npy_format

from deduction.files.common import DemonstrationFileError, one_line

MAX_EXPANSION = 32  # uncompressed bytes an .npz may hold per byte on disk, above the floor...
EXPANSION_FLOOR = 64 * 2**20  # ...of 64 MiB, which any file may hold (zip bombs: refused)
REAL_KINDS = "fiu"  # numpy dtype kinds of real numbers
TEXT_KINDS = "US"  # str, and bytes decoded as UTF-8
# Archive member -> (dtype kinds, number of dimensions, required): checked before reading.
NPZ_LAYOUT: dict[str, tuple[str, int, bool]] = {
    "format": (TEXT_KINDS, 0, True),
    "rate": (REAL_KINDS, 0, True),
    "object_names": (TEXT_KINDS, 1, True),
    "lengths": ("iu", 1, True),
    "poses": (REAL_KINDS, 2, True),
    "objects": (REAL_KINDS, 3, True),
    "labels": (TEXT_KINDS, 1, False),
    "metadata": (TEXT_KINDS, 0, False),
}

# What zipfile, zlib and numpy.lib.format raise on damaged archives and members.
_ARCHIVE_ERRORS = (
    OSError, EOFError, ValueError, zipfile.BadZipFile, zlib.error, NotImplementedError,
    RuntimeError, OverflowError, UnicodeDecodeError, SyntaxError,
)  # fmt: skip


@dataclass(frozen=True)
class _Member:
    """One ``.npy`` member of an archive, as its header declares it."""

    key: str
    info: zipfile.ZipInfo
    shape: tuple[int, ...]
    dtype: np.dtype
    header_size: int

    @property
    def data_size(self) -> int:
        """Bytes of array data the header declares."""
        return math.prod(self.shape) * self.dtype.itemsize

    def describe(self) -> str:
        """``(546, 7) float64``."""
        return f"{self.shape} {self.dtype}"


def _open_archive(path: Path) -> zipfile.ZipFile:
    try:
        return zipfile.ZipFile(path)
    except _ARCHIVE_ERRORS as error:
        raise DemonstrationFileError(
            f"{path}: not a readable .npz archive ({one_line(error)})"
        ) from error


def _member_header(archive: zipfile.ZipFile, key: str, path: Path) -> _Member:
    """Parse the ``.npy`` header of member ``key`` without reading its data."""
    info = archive.getinfo(f"{key}.npy")
    try:
        with archive.open(info) as handle:
            version = npy_format.read_magic(handle)
            if version == (1, 0):
                shape, _, dtype = npy_format.read_array_header_1_0(handle)
            elif version == (2, 0):
                shape, _, dtype = npy_format.read_array_header_2_0(handle)
            else:
                raise ValueError(f".npy format version {version} is not supported")
            header_size = handle.tell()
    except _ARCHIVE_ERRORS as error:
        raise DemonstrationFileError(
            f"{path}: array {key!r} cannot be read: damaged header ({one_line(error)})"
        ) from error
    return _Member(key, info, tuple(int(n) for n in shape), np.dtype(dtype), header_size)


def _check_member(member: _Member, path: Path) -> None:
    """Refuse a member whose dtype, dimensions or declared size do not fit the layout."""
    kinds, ndim, _ = NPZ_LAYOUT[member.key]
    dtype = member.dtype
    if dtype.hasobject or dtype.names is not None or dtype.kind not in kinds:
        expected = {REAL_KINDS: "real numbers", "iu": "integers", TEXT_KINDS: "text"}[kinds]
        raise DemonstrationFileError(
            f"{path}: array {member.key!r} has dtype {dtype}, expected {expected} "
            "(layout: deduction.io)"
        )
    if len(member.shape) != ndim and not (member.key == "rate" and member.shape == (1,)):
        raise DemonstrationFileError(
            f"{path}: array {member.key!r} has shape {member.shape}, expected {ndim} "
            "dimension(s) (layout: deduction.io)"
        )
    stored = member.info.file_size - member.header_size
    if member.data_size != stored:
        raise DemonstrationFileError(
            f"{path}: array {member.key!r} declares {member.describe()} = {member.data_size} "
            f"bytes but the archive holds {stored}: truncated or corrupted"
        )


def _check_budget(members: Iterable[_Member], path: Path) -> None:
    """Refuse an archive that would expand far beyond its size on disk (a zip bomb)."""
    total = sum(m.info.file_size for m in members)
    on_disk = path.stat().st_size
    allowed = max(EXPANSION_FLOOR, MAX_EXPANSION * on_disk)
    if total > allowed:
        raise DemonstrationFileError(
            f"{path}: the arrays would take {total} bytes, more than {MAX_EXPANSION} times the "
            f"file's {on_disk} bytes (limit {allowed}): refused as a zip bomb"
        )


def _check_shapes(members: dict[str, _Member], path: Path) -> None:
    """Refuse arrays whose shapes do not fit each other, before any is read."""
    samples, rows = members["poses"].shape, members["lengths"].shape[0]
    names = members["object_names"].shape[0]
    expected = {
        "poses": (samples[0], 7),
        "objects": (rows, names, 4),
        "labels": (samples[0],),
    }
    for key, shape in expected.items():
        if key in members and members[key].shape != shape:
            raise DemonstrationFileError(
                f"{path}: array {key!r} has shape {members[key].shape}, expected {shape} "
                f"({rows} demonstrations, {names} objects, {samples[0]} samples in 'poses')"
            )


def _read_member(archive: zipfile.ZipFile, member: _Member, path: Path) -> np.ndarray:
    try:
        with archive.open(member.info) as handle:
            array = npy_format.read_array(handle, allow_pickle=False)
            if handle.read(1):
                raise ValueError("data after the array")
    except _ARCHIVE_ERRORS as error:
        raise DemonstrationFileError(
            f"{path}: array {member.key!r} cannot be read ({one_line(error)})"
        ) from error
    return array


def read_npz(path: Path, keys: Sequence[str]) -> dict[str, np.ndarray]:
    """The arrays ``keys`` of the archive ``path`` (optional ones only when present)."""
    with _open_archive(path) as archive:
        present = {n.removesuffix(".npy") for n in archive.namelist() if n.endswith(".npy")}
        for key in keys:
            if NPZ_LAYOUT[key][2] and key not in present:
                raise DemonstrationFileError(
                    f"{path}: missing array {key!r} (layout: deduction.io)"
                )
        members = {key: _member_header(archive, key, path) for key in keys if key in present}
        for member in members.values():
            _check_member(member, path)
        _check_budget(members.values(), path)
        if "poses" in members:
            _check_shapes(members, path)
        return {key: _read_member(archive, m, path) for key, m in members.items()}

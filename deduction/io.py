"""Demonstration files that users can write from their own tracker.

Two layouts are read and written.

``.npz`` (many demonstrations in one file; ``numpy.savez_compressed``)
    ============== ============== ======================================================
    key            shape / dtype  meaning
    ============== ============== ======================================================
    ``format``     () str         ``"tool-handling-demonstrations/1"``
    ``rate``       () float       sampling rate in Hz, shared by all demonstrations
    ``object_names`` (S,) str     object names, in index order, each once
    ``lengths``    (R,) int       samples per demonstration, each at least 2
    ``poses``      (sum L, 7)     tool poses of all demonstrations one after another:
                                  x, y, z in metres, qw, qx, qy, qz
    ``objects``    (R, S, 4)      object poses per demonstration: x, y, z (m), yaw (rad)
    ``labels``     (sum L,) str   optional: ground-truth action per sample, ``""`` = none
    ``metadata``   () str         optional: a JSON object (task, settings, seed, ...)
    ============== ============== ======================================================

    Numbers are real (integer or floating point dtypes; no complex, no booleans), text is
    ``str`` (or UTF-8 ``bytes``); object arrays (pickles) are never read.

``.csv`` (one demonstration)
    A row per sample with the header ``t,x,y,z,qw,qx,qy,qz`` and optionally a last column
    ``label``; ``t`` in seconds at a constant rate. The object poses stand in a side file
    ``<stem>.objects.csv`` with the header ``name,x,y,z,yaw``, each name once. Files are
    UTF-8 (a byte-order mark is allowed). Fields are quoted as by Python's ``csv`` module, so
    commas, quotes and line breaks inside an object name or a label survive a round trip;
    white space around a name does not (hand-written files often have ``B, 0.3, ...``, and it
    is stripped), so :func:`save_demonstration_csv` refuses names with leading or trailing
    white space. The rate is inferred from ``t``: a file written here gives back the rate bit
    for bit (for a very short file, possibly a neighbouring float giving the same times).

Reading never trusts a file: the format is told by content (:func:`demonstration_format`),
every ``.npz`` member's header is checked (dtype, shape, declared size against the bytes the
archive holds, total size against the file's size) before an array is allocated, and every
fault is a :class:`DemonstrationFileError` whose one-line message names the file and the
array, demonstration, line, sample or object that is wrong.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import re
import stat
import tempfile
import zipfile
import zlib
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.lib.format as npy_format

from deduction.demonstration import Demonstration, DemonstrationError

FORMAT = "tool-handling-demonstrations/1"
CSV_POSE_COLUMNS = ("t", "x", "y", "z", "qw", "qx", "qy", "qz")
CSV_OBJECT_COLUMNS = ("name", "x", "y", "z", "yaw")
RATE_TOLERANCE = 1e-3  # relative spread of sample intervals accepted as one constant rate
MIN_FILE_SAMPLES = 2  # a demonstration in a file has a start and an end (and a duration > 0)
MAX_EXPANSION = 32  # uncompressed bytes an .npz may hold per byte on disk, above the floor...
EXPANSION_FLOOR = 64 * 2**20  # ...of 64 MiB, which any file may hold (zip bombs: refused)
MAX_RATE_DIGITS = 17  # significant digits that identify any float64
RATE_ULPS = 16  # float steps around the estimated rate searched for the one written
ZIP_SIGNATURES = (b"PK\x03\x04", b"PK\x05\x06")  # a local file header; an empty archive
NPY_SIGNATURE = b"\x93NUMPY"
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
DemonstrationFormat = Literal["npz", "csv"]


class DemonstrationFileError(DemonstrationError):
    """A demonstration file that cannot be read; the message names the file."""


def _one_line(error: BaseException | str) -> str:
    """An exception's message on one line (or its type's name when it has none)."""
    text = " ".join(str(error).split())
    return text or type(error).__name__


def _shown(text: str, limit: int = 60) -> str:
    """``text`` quoted for a message, at most ``limit`` characters of it."""
    return repr(text[:limit] + ("..." if len(text) > limit else ""))


# --- writing -------------------------------------------------------------------------------


def _umask() -> int:
    """The process umask, read without changing it where ``/proc`` tells it (Linux)."""
    try:
        with open("/proc/self/status") as status:
            for line in status:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)  # elsewhere: set and restore (not thread-safe, but brief)
    os.umask(mask)
    return mask


def plain_open_mode(path: Path) -> int:
    """The permission bits ``open(path, "w")`` would leave on ``path``.

    An existing file keeps its mode; a new one gets ``0o666 & ~umask`` (0644 under umask 022).
    """
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except FileNotFoundError:
        return 0o666 & ~_umask()


def atomic_write(path: Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then rename it to ``path``.

    Nothing half-written is ever left under ``path``. The file ends with the mode a plain
    ``open(path, "w")`` gives (:func:`plain_open_mode`), not the 0600 of the temporary file.
    Returns ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(Path(tmp))
        os.chmod(tmp, plain_open_mode(path))
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def _metadata_json(metadata: object, path: Path) -> str:
    """``metadata`` as a JSON object string; TypeError naming the file when it is not one."""
    if not isinstance(metadata, dict):
        raise TypeError(f"{path}: metadata must be a dict; got {type(metadata).__name__}")
    try:
        return json.dumps(metadata, sort_keys=True)
    except (TypeError, ValueError) as error:
        raise TypeError(
            f"{path}: metadata must be JSON-serialisable ({_one_line(error)})"
        ) from error


def save_demonstrations(
    path: str | os.PathLike[str],
    demonstrations: Sequence[Demonstration],
    metadata: dict[str, Any] | None = None,
) -> Path:
    """Write demonstrations to one ``.npz`` file (layout in the module docstring).

    All demonstrations must share the rate and the object names. Labels are written when every
    demonstration has them. Returns the path written.

    Raises
    ------
    DemonstrationFileError
        Not an ``.npz`` name, no demonstrations, mixed rates or object names.
    TypeError
        ``metadata`` not a JSON-serialisable dict.
    """
    path = Path(path)
    if path.suffix != ".npz":
        raise DemonstrationFileError(f"{path}: demonstration files end in .npz")
    if not demonstrations:
        raise DemonstrationFileError(f"{path}: no demonstrations to save")
    first = demonstrations[0]
    names = first.object_names
    for index, demo in enumerate(demonstrations):
        if demo.rate != first.rate:
            raise DemonstrationFileError(
                f"{path}: demonstration {index} has rate {demo.rate} Hz, demonstration 0 "
                f"{first.rate} Hz"
            )
        if demo.object_names != names:
            raise DemonstrationFileError(
                f"{path}: demonstration {index} has objects {list(demo.object_names)}, "
                f"demonstration 0 {list(names)}"
            )
    arrays: dict[str, np.ndarray] = {
        "format": np.array(FORMAT),
        "rate": np.array(first.rate),
        "object_names": np.array(names, dtype=np.str_).reshape(len(names)),
        "lengths": np.array([d.length for d in demonstrations], dtype=np.int64),
        "poses": np.concatenate([d.poses for d in demonstrations]),
        "objects": np.stack([d.object_array(names) for d in demonstrations]),
    }
    if all(d.labels is not None for d in demonstrations):
        arrays["labels"] = np.concatenate([d.labels for d in demonstrations])  # type: ignore[misc]
    if metadata is not None:
        arrays["metadata"] = np.array(_metadata_json(metadata, path))

    def write(tmp: Path) -> None:
        with open(tmp, "wb") as handle:
            np.savez_compressed(handle, **arrays)

    atomic_write(path, write)
    return path


# --- telling the format --------------------------------------------------------------------


def _existing_file(path: Path) -> None:
    """Refuse a path that is not a regular file, saying what it is instead."""
    if path.is_dir():
        raise DemonstrationFileError(f"{path}: is a directory, not a demonstration file")
    if not path.exists():
        raise DemonstrationFileError(f"{path}: no such file")
    if not path.is_file():
        raise DemonstrationFileError(f"{path}: not a regular file")


def _head(path: Path, size: int = 64) -> bytes:
    _existing_file(path)
    try:
        with open(path, "rb") as handle:
            return handle.read(size)
    except OSError as error:
        raise DemonstrationFileError(f"{path}: cannot be read ({_one_line(error)})") from error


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


# --- reading .npz --------------------------------------------------------------------------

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
            f"{path}: not a readable .npz archive ({_one_line(error)})"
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
            f"{path}: array {key!r} cannot be read: damaged header ({_one_line(error)})"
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
            f"{path}: array {member.key!r} cannot be read ({_one_line(error)})"
        ) from error
    return array


def _read_npz(path: Path, keys: Sequence[str]) -> dict[str, np.ndarray]:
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


def _texts(array: np.ndarray, key: str, path: Path) -> list[str]:
    """The strings of a text array (``bytes`` decoded as UTF-8)."""
    if array.dtype.kind == "U":
        return [str(v) for v in array.reshape(-1)]
    try:
        return [bytes(v).decode("utf-8") for v in array.reshape(-1)]
    except UnicodeDecodeError as error:
        raise DemonstrationFileError(
            f"{path}: array {key!r} holds bytes that are not UTF-8 text ({_one_line(error)})"
        ) from error


def _object_names(array: np.ndarray, path: Path) -> tuple[str, ...]:
    """The object names, each non-empty and once."""
    first: dict[str, int] = {}
    for index, name in enumerate(_texts(array, "object_names", path)):
        if not name:
            raise DemonstrationFileError(f"{path}: object {index} has an empty name")
        if name in first:
            raise DemonstrationFileError(
                f"{path}: object name {name!r} appears twice in 'object_names' (objects "
                f"{first[name]} and {index})"
            )
        first[name] = index
    return tuple(first)


def _lengths(array: np.ndarray, samples: int, path: Path) -> np.ndarray:
    if len(array) == 0:
        raise DemonstrationFileError(f"{path}: holds no demonstrations ('lengths' is empty)")
    for index, length in enumerate(array.tolist()):
        if length < MIN_FILE_SAMPLES:
            raise DemonstrationFileError(
                f"{path}: demonstration {index} has {length} samples ('lengths'); a "
                f"demonstration needs at least {MIN_FILE_SAMPLES}"
            )
    total = sum(array.tolist())
    if total != samples:
        raise DemonstrationFileError(
            f"{path}: 'lengths' add up to {total} samples but 'poses' has {samples}"
        )
    return np.array(array, dtype=np.int64)


def _load_npz(path: Path) -> list[Demonstration]:
    arrays = _read_npz(path, [k for k in NPZ_LAYOUT if k != "metadata"])
    fmt = _texts(arrays["format"], "format", path)[0]
    if fmt != FORMAT:
        raise DemonstrationFileError(f"{path}: format {_shown(fmt)}, expected {FORMAT!r}")
    rate = float(arrays["rate"].reshape(-1)[0])
    names = _object_names(arrays["object_names"], path)
    poses, objects = arrays["poses"], arrays["objects"]
    lengths = _lengths(arrays["lengths"], len(poses), path)
    labels = arrays.get("labels")
    label_texts = None if labels is None else np.array(_texts(labels, "labels", path))
    starts = np.concatenate([[0], np.cumsum(lengths)])
    demonstrations = []
    for index in range(len(lengths)):
        rows = slice(int(starts[index]), int(starts[index + 1]))
        try:
            demonstrations.append(
                Demonstration(
                    poses[rows],
                    dict(zip(names, objects[index], strict=True)),
                    rate,
                    None if label_texts is None else label_texts[rows],
                )
            )
        except DemonstrationError as error:
            raise DemonstrationFileError(f"{path}: demonstration {index}: {error}") from error
    return demonstrations


def load_demonstrations(path: str | os.PathLike[str]) -> list[Demonstration]:
    """Read every demonstration of an ``.npz`` file, or the one of a ``.csv`` file.

    The layout is told by content (:func:`demonstration_format`), not only by the name.

    Raises
    ------
    DemonstrationFileError
        Naming the file, and the demonstration, sample, line or array that is wrong.
    """
    path = Path(path)
    if demonstration_format(path) == "csv":
        return [load_demonstration_csv(path)]
    return _load_npz(path)


def load_metadata(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The JSON metadata of an ``.npz`` demonstration file (empty when it has none).

    A ``.csv`` demonstration has no metadata: ``{}``.

    Raises
    ------
    DemonstrationFileError
        The file is not a demonstration file, or its metadata is not a JSON object.
    """
    path = Path(path)
    if demonstration_format(path) == "csv":
        return {}
    arrays = _read_npz(path, ["metadata"])
    if "metadata" not in arrays:
        return {}
    text = _texts(arrays["metadata"], "metadata", path)[0]
    try:
        metadata = json.loads(text)
    except (ValueError, RecursionError) as error:
        raise DemonstrationFileError(
            f"{path}: 'metadata' is not JSON ({_one_line(error)})"
        ) from error
    if not isinstance(metadata, dict):
        raise DemonstrationFileError(
            f"{path}: 'metadata' is a JSON {type(metadata).__name__}, expected an object"
        )
    return metadata


# --- CSV ----------------------------------------------------------------------------------


def objects_path_for(path: Path) -> Path:
    """The side file holding the object poses of the CSV demonstration ``path``."""
    return path.with_name(path.stem + ".objects.csv")


def _check_csv_names(demonstration: Demonstration, side: Path) -> None:
    """Refuse object names that the CSV layout would not give back unchanged."""
    for name in demonstration.object_names:
        if name != name.strip():
            raise DemonstrationFileError(
                f"{side}: object name {name!r} has leading or trailing white space, which "
                "the CSV layout strips (the .npz layout keeps it)"
            )


def save_demonstration_csv(path: str | os.PathLike[str], demonstration: Demonstration) -> Path:
    """Write one demonstration as ``path`` plus its ``<stem>.objects.csv`` side file.

    Times are written with ``repr``, so the reader recovers the rate exactly; names and
    labels are quoted by the ``csv`` module.

    Raises
    ------
    DemonstrationFileError
        ``path`` does not end in ``.csv``, or an object name has surrounding white space.
    """
    path = Path(path)
    if path.suffix != ".csv":
        raise DemonstrationFileError(f"{path}: CSV demonstration files end in .csv")
    _check_csv_names(demonstration, objects_path_for(path))
    header = list(CSV_POSE_COLUMNS) + (["label"] if demonstration.labels is not None else [])

    def write_poses(tmp: Path) -> None:
        with open(tmp, "w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(header)
            for index, pose in enumerate(demonstration.poses):
                row = [repr(index / demonstration.rate)] + [repr(float(v)) for v in pose]
                if demonstration.labels is not None:
                    row.append(str(demonstration.labels[index]))
                writer.writerow(row)

    def write_objects(tmp: Path) -> None:
        with open(tmp, "w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle)
            writer.writerow(CSV_OBJECT_COLUMNS)
            for name, pose in demonstration.objects.items():
                writer.writerow([name] + [repr(float(v)) for v in pose])

    atomic_write(objects_path_for(path), write_objects)
    atomic_write(path, write_poses)
    return path


def _csv_text(path: Path) -> str:
    """The file's text, UTF-8 (with or without a byte-order mark)."""
    _existing_file(path)
    try:
        data = path.read_bytes()
    except OSError as error:
        raise DemonstrationFileError(f"{path}: cannot be read ({_one_line(error)})") from error
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        line = data.count(b"\n", 0, error.start) + 1
        raise DemonstrationFileError(
            f"{path}: line {line}: not UTF-8 text (byte {data[error.start]:#04x} at offset "
            f"{error.start}); save the file as UTF-8"
        ) from error


def _read_csv(path: Path, expected: Sequence[str]) -> tuple[list[str], list[tuple[int, list[str]]]]:
    """The stripped header and the non-empty rows, each with its line number."""
    reader = csv.reader(io.StringIO(_csv_text(path), newline=""))
    rows: list[tuple[int, list[str]]] = []
    try:
        for row in reader:
            if row:
                rows.append((reader.line_num, row))
    except csv.Error as error:
        raise DemonstrationFileError(
            f"{path}: line {reader.line_num}: {_one_line(error)}"
        ) from error
    if not rows:
        raise DemonstrationFileError(f"{path}: no header; expected {','.join(expected)}")
    header = [c.strip() for c in rows[0][1]]
    if header[: len(expected)] != list(expected):
        raise DemonstrationFileError(
            f"{path}: header must start with {','.join(expected)}; found "
            f"{_shown(','.join(header))}"
        )
    return header, rows[1:]


def _numbers(row: Sequence[str], columns: Sequence[str], path: Path, line: int) -> list[float]:
    """The fields of ``row`` under ``columns`` as floats, naming the first that is not one."""
    values = []
    for column, field in zip(columns, row, strict=False):
        try:
            values.append(float(field))
        except ValueError:
            raise DemonstrationFileError(
                f"{path}: line {line}, column {column}: {_shown(field)} is not a number"
            ) from None
    return values


def _check_width(row: Sequence[str], header: Sequence[str], path: Path, line: int) -> None:
    if not len(CSV_POSE_COLUMNS) <= len(row) <= len(header):
        raise DemonstrationFileError(
            f"{path}: line {line} has {len(row)} fields; the header has {len(header)}"
        )


def _rate_from_times(times: np.ndarray) -> float:
    """The rate of sample times ``t``: exactly the one they were written with when there is one.

    Files written here hold ``t = k / rate`` (``repr``). A float near ``(L - 1) / t_last`` that
    gives those floats back is the rate: the shortest decimal first (30, 29.97), then the
    floats within ``RATE_ULPS`` steps of the estimate (the one with the shortest ``repr``).
    Other files (hand-written, rounded or offset times) get ``(L - 1) / (t_last - t_0)``
    rounded to 6 decimals.
    """
    estimate = (len(times) - 1) / float(times[-1] - times[0])
    if times[0] != 0.0:
        return float(np.round(estimate, 6))
    steps = np.arange(len(times), dtype=np.float64)

    def gives_back(rate: float) -> bool:
        return rate > 0 and np.array_equal(steps / rate, times)

    for digits in range(1, MAX_RATE_DIGITS):
        candidate = float(f"{estimate:.{digits}g}")
        if gives_back(candidate):
            return candidate
    below = above = estimate
    candidates = [estimate]
    for _ in range(RATE_ULPS):
        below, above = float(np.nextafter(below, 0.0)), float(np.nextafter(above, np.inf))
        candidates += [below, above]
    found = [c for c in candidates if gives_back(c)]
    if found:
        return min(found, key=lambda c: len(repr(c)))
    return float(np.round(estimate, 6))


def _check_times(times: np.ndarray, lines: Sequence[int], path: Path) -> None:
    """Refuse sample times that are not finite or not at a constant rate."""
    bad = np.flatnonzero(~np.isfinite(times))
    if bad.size:
        raise DemonstrationFileError(f"{path}: line {lines[bad[0]]}: time t is {times[bad[0]]}")
    intervals = np.diff(times)
    period = float(np.median(intervals))
    deviation = np.abs(intervals - period)
    if not period > 0 or deviation.max() > RATE_TOLERANCE * period:
        worst = int(np.argmax(deviation)) if period > 0 else int(np.argmin(intervals))
        raise DemonstrationFileError(
            f"{path}: sample times are not at a constant rate (line {lines[worst + 1]}: "
            f"interval {intervals[worst]:.6g} s against the median {period:.6g} s)"
        )


def _read_objects(side: Path) -> dict[str, tuple[float, ...]]:
    """The object poses of a side file, each name once."""
    _, rows = _read_csv(side, CSV_OBJECT_COLUMNS)
    objects: dict[str, tuple[float, ...]] = {}
    first_line: dict[str, int] = {}
    for line, row in rows:
        if len(row) < len(CSV_OBJECT_COLUMNS):
            raise DemonstrationFileError(
                f"{side}: line {line} has {len(row)} fields; expected "
                f"{','.join(CSV_OBJECT_COLUMNS)}"
            )
        name = row[0].strip()
        if not name:
            raise DemonstrationFileError(f"{side}: line {line}: empty object name")
        if name in objects:
            raise DemonstrationFileError(
                f"{side}: line {line}: object {name!r} is listed twice (first on line "
                f"{first_line[name]})"
            )
        pose = _numbers(row[1:5], CSV_OBJECT_COLUMNS[1:], side, line)
        if not all(math.isfinite(v) for v in pose):
            raise DemonstrationFileError(
                f"{side}: line {line}: object {name!r} has a non-finite pose {pose}"
            )
        objects[name], first_line[name] = tuple(pose), line
    return objects


def load_demonstration_csv(
    path: str | os.PathLike[str], objects_path: str | os.PathLike[str] | None = None
) -> Demonstration:
    """Read one demonstration from the CSV layout of the module docstring.

    Raises
    ------
    DemonstrationFileError
        Naming the file (pose file or side file) and the line, column, sample or object.
    """
    path = Path(path)
    if demonstration_format(path) != "csv":
        raise DemonstrationFileError(
            f"{path}: an .npz archive, not a CSV demonstration (read it with "
            "load_demonstrations)"
        )
    header, rows = _read_csv(path, CSV_POSE_COLUMNS)
    has_labels = len(header) > len(CSV_POSE_COLUMNS) and header[len(CSV_POSE_COLUMNS)] == "label"
    if len(rows) < MIN_FILE_SAMPLES:
        raise DemonstrationFileError(
            f"{path}: {len(rows)} samples; a demonstration needs at least {MIN_FILE_SAMPLES}"
        )
    values = np.empty((len(rows), len(CSV_POSE_COLUMNS)))
    labels = []
    for index, (line, row) in enumerate(rows):
        _check_width(row, header, path, line)
        values[index] = _numbers(row, CSV_POSE_COLUMNS, path, line)
        labels.append(row[len(CSV_POSE_COLUMNS)] if has_labels and len(row) > 8 else "")
    lines = [line for line, _ in rows]
    _check_times(values[:, 0], lines, path)
    side = objects_path_for(path) if objects_path is None else Path(objects_path)
    objects = _read_objects(side)
    try:
        return Demonstration(
            values[:, 1:],
            objects,
            _rate_from_times(values[:, 0]),
            np.array(labels) if has_labels else None,
        )
    except DemonstrationError as error:
        raise DemonstrationFileError(f"{path}: {_csv_line(error, lines)}{error}") from error


def _csv_line(error: DemonstrationError, lines: Sequence[int]) -> str:
    """``"line 5: "`` for an error about ``sample 3`` of a CSV file (else ``""``)."""
    match = re.match(r"sample (\d+) ", str(error))
    return f"line {lines[int(match[1])]}: " if match and int(match[1]) < len(lines) else ""

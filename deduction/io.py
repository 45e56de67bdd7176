"""Demonstration files that users can write from their own tracker.

Two layouts are read and written.

``.npz`` (many demonstrations in one file; ``numpy.savez_compressed``)
    ============== ============== ======================================================
    key            shape / dtype  meaning
    ============== ============== ======================================================
    ``format``     () str         ``"tool-handling-demonstrations/1"``
    ``rate``       () float       sampling rate in Hz, shared by all demonstrations
    ``object_names`` (S,) str     object names, in index order
    ``lengths``    (R,) int       samples per demonstration
    ``poses``      (sum L, 7)     tool poses of all demonstrations one after another:
                                  x, y, z in metres, qw, qx, qy, qz
    ``objects``    (R, S, 4)      object poses per demonstration: x, y, z (m), yaw (rad)
    ``labels``     (sum L,) str   optional: ground-truth action per sample, ``""`` = none
    ``metadata``   () str         optional: a JSON object (task, settings, seed, ...)
    ============== ============== ======================================================

``.csv`` (one demonstration)
    A row per sample with the header ``t,x,y,z,qw,qx,qy,qz`` and optionally a last column
    ``label``; ``t`` in seconds at a constant rate. The object poses stand in a side file
    ``<stem>.objects.csv`` with the header ``name,x,y,z,yaw``.
"""

from __future__ import annotations

import csv
import json
import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from deduction.demonstration import Demonstration, DemonstrationError

FORMAT = "tool-handling-demonstrations/1"
CSV_POSE_COLUMNS = ("t", "x", "y", "z", "qw", "qx", "qy", "qz")
CSV_OBJECT_COLUMNS = ("name", "x", "y", "z", "yaw")
RATE_TOLERANCE = 1e-3  # relative spread of sample intervals accepted as one constant rate


class DemonstrationFileError(DemonstrationError):
    """A demonstration file that cannot be read; the message names the file."""


def atomic_write(path: Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then rename it to ``path``.

    Nothing half-written is ever left under ``path``; returns ``path``.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(Path(tmp))
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def save_demonstrations(
    path: str | os.PathLike[str],
    demonstrations: Sequence[Demonstration],
    metadata: dict[str, Any] | None = None,
) -> Path:
    """Write demonstrations to one ``.npz`` file (layout in the module docstring).

    All demonstrations must share the rate and the object names. Labels are written when every
    demonstration has them. Returns the path written.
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
        arrays["metadata"] = np.array(json.dumps(metadata, sort_keys=True))

    def write(tmp: Path) -> None:
        with open(tmp, "wb") as handle:
            np.savez_compressed(handle, **arrays)

    atomic_write(path, write)
    return path


def _require(data: Any, key: str, path: Path) -> np.ndarray:
    if key not in data.files:
        raise DemonstrationFileError(f"{path}: missing array {key!r} (layout: deduction.io)")
    return data[key]


def load_demonstrations(path: str | os.PathLike[str]) -> list[Demonstration]:
    """Read every demonstration of an ``.npz`` file, or the one of a ``.csv`` file.

    Raises
    ------
    DemonstrationFileError
        Naming the file, and the demonstration, sample or array that is wrong.
    """
    path = Path(path)
    if path.suffix == ".csv":
        return [load_demonstration_csv(path)]
    if not path.is_file():
        raise DemonstrationFileError(f"{path}: no such file")
    try:
        data = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as error:
        raise DemonstrationFileError(f"{path}: not a readable .npz file ({error})") from error
    with data:
        fmt = str(_require(data, "format", path))
        if fmt != FORMAT:
            raise DemonstrationFileError(f"{path}: format {fmt!r}, expected {FORMAT!r}")
        rate = float(_require(data, "rate", path))
        names = tuple(str(n) for n in _require(data, "object_names", path))
        lengths = _require(data, "lengths", path).astype(np.int64)
        poses = _require(data, "poses", path)
        objects = _require(data, "objects", path)
        labels = data["labels"] if "labels" in data.files else None
    if poses.ndim != 2 or poses.shape[1] != 7:
        raise DemonstrationFileError(f"{path}: 'poses' has shape {poses.shape}, expected (N, 7)")
    if (lengths < 0).any() or int(lengths.sum()) != len(poses):
        raise DemonstrationFileError(
            f"{path}: 'lengths' add up to {int(lengths.sum())} samples but 'poses' has "
            f"{len(poses)}"
        )
    if objects.shape != (len(lengths), len(names), 4):
        raise DemonstrationFileError(
            f"{path}: 'objects' has shape {objects.shape}, expected "
            f"({len(lengths)}, {len(names)}, 4)"
        )
    if labels is not None and labels.shape != (len(poses),):
        raise DemonstrationFileError(
            f"{path}: 'labels' has shape {labels.shape}, expected ({len(poses)},)"
        )
    demonstrations = []
    starts = np.concatenate([[0], np.cumsum(lengths)])
    for index in range(len(lengths)):
        rows = slice(starts[index], starts[index + 1])
        try:
            demonstrations.append(
                Demonstration(
                    poses[rows],
                    dict(zip(names, objects[index], strict=True)),
                    rate,
                    None if labels is None else labels[rows],
                )
            )
        except DemonstrationError as error:
            raise DemonstrationFileError(f"{path}: demonstration {index}: {error}") from error
    return demonstrations


def load_metadata(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The JSON metadata of an ``.npz`` demonstration file (empty when it has none)."""
    path = Path(path)
    with np.load(path, allow_pickle=False) as data:
        if "metadata" not in data.files:
            return {}
        return json.loads(str(data["metadata"]))


def objects_path_for(path: Path) -> Path:
    """The side file holding the object poses of the CSV demonstration ``path``."""
    return path.with_name(path.stem + ".objects.csv")


def save_demonstration_csv(path: str | os.PathLike[str], demonstration: Demonstration) -> Path:
    """Write one demonstration as ``path`` plus its ``<stem>.objects.csv`` side file."""
    path = Path(path)
    header = list(CSV_POSE_COLUMNS) + (["label"] if demonstration.labels is not None else [])

    def write_poses(tmp: Path) -> None:
        with open(tmp, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(header)
            for index, pose in enumerate(demonstration.poses):
                row = [repr(index / demonstration.rate)] + [repr(float(v)) for v in pose]
                if demonstration.labels is not None:
                    row.append(str(demonstration.labels[index]))
                writer.writerow(row)

    def write_objects(tmp: Path) -> None:
        with open(tmp, "w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(CSV_OBJECT_COLUMNS)
            for name, pose in demonstration.objects.items():
                writer.writerow([name] + [repr(float(v)) for v in pose])

    atomic_write(objects_path_for(path), write_objects)
    atomic_write(path, write_poses)
    return path


def _read_csv(path: Path, expected: Sequence[str]) -> tuple[list[str], list[list[str]]]:
    if not path.is_file():
        raise DemonstrationFileError(f"{path}: no such file")
    with open(path, newline="") as handle:
        rows = [row for row in csv.reader(handle) if row]
    if not rows or [c.strip() for c in rows[0][: len(expected)]] != list(expected):
        found = rows[0] if rows else []
        raise DemonstrationFileError(
            f"{path}: header must start with {','.join(expected)}; found {','.join(found)}"
        )
    return [c.strip() for c in rows[0]], rows[1:]


def load_demonstration_csv(
    path: str | os.PathLike[str], objects_path: str | os.PathLike[str] | None = None
) -> Demonstration:
    """Read one demonstration from the CSV layout of the module docstring."""
    path = Path(path)
    header, rows = _read_csv(path, CSV_POSE_COLUMNS)
    has_labels = len(header) > len(CSV_POSE_COLUMNS) and header[len(CSV_POSE_COLUMNS)] == "label"
    values = np.empty((len(rows), len(CSV_POSE_COLUMNS)))
    labels = []
    for line, row in enumerate(rows, start=2):
        try:
            values[line - 2] = [float(c) for c in row[: len(CSV_POSE_COLUMNS)]]
        except ValueError as error:
            raise DemonstrationFileError(f"{path}: line {line}: {error}") from error
        if len(row) < len(CSV_POSE_COLUMNS):
            raise DemonstrationFileError(f"{path}: line {line} has {len(row)} columns")
        labels.append(row[len(CSV_POSE_COLUMNS)] if has_labels and len(row) > 8 else "")
    if len(values) < 2:
        raise DemonstrationFileError(f"{path}: needs at least two samples")
    intervals = np.diff(values[:, 0])
    period = float(np.median(intervals))
    if period <= 0 or np.abs(intervals - period).max() > RATE_TOLERANCE * period:
        worst = int(np.argmax(np.abs(intervals - period)))
        raise DemonstrationFileError(
            f"{path}: sample times are not at a constant rate (line {worst + 3}: interval "
            f"{intervals[worst]:.6g} s against the median {period:.6g} s)"
        )
    side = objects_path_for(path) if objects_path is None else Path(objects_path)
    _, object_rows = _read_csv(side, CSV_OBJECT_COLUMNS)
    objects = {}
    for line, row in enumerate(object_rows, start=2):
        try:
            objects[row[0].strip()] = tuple(float(c) for c in row[1:5])
        except (ValueError, IndexError) as error:
            raise DemonstrationFileError(f"{side}: line {line}: {error}") from error
    try:
        return Demonstration(
            values[:, 1:],
            objects,
            float(np.round(1.0 / period, 6)),
            np.array(labels) if has_labels else None,
        )
    except DemonstrationError as error:
        raise DemonstrationFileError(f"{path}: {error}") from error

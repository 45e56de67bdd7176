"""The CSV layout (one demonstration, its objects in a side file): writing and reading."""

from __future__ import annotations

import csv
import io
import math
import os
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from deduction.demonstration import Demonstration, DemonstrationError
from deduction.files.atomic import atomic_write
from deduction.files.common import (
    MIN_FILE_SAMPLES,
    DemonstrationFileError,
    existing_file,
    one_line,
    shown,
)
from deduction.files.detect import demonstration_format
from deduction.files.sample_times import check_times, jitter, rate_from_times
from deduction.magnitudes import absurd_demonstration, absurd_object

CSV_POSE_COLUMNS = ("t", "x", "y", "z", "qw", "qx", "qy", "qz")
CSV_OBJECT_COLUMNS = ("name", "x", "y", "z", "yaw")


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
    existing_file(path)
    try:
        data = path.read_bytes()
    except OSError as error:
        raise DemonstrationFileError(f"{path}: cannot be read ({one_line(error)})") from error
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
            f"{path}: line {reader.line_num}: {one_line(error)}"
        ) from error
    if not rows:
        raise DemonstrationFileError(f"{path}: no header; expected {','.join(expected)}")
    header = [c.strip() for c in rows[0][1]]
    if header[: len(expected)] != list(expected):
        raise DemonstrationFileError(
            f"{path}: header must start with {','.join(expected)}; found "
            f"{shown(','.join(header))}"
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
                f"{path}: line {line}, column {column}: {shown(field)} is not a number"
            ) from None
    return values


def _check_width(row: Sequence[str], header: Sequence[str], path: Path, line: int) -> None:
    if not len(CSV_POSE_COLUMNS) <= len(row) <= len(header):
        raise DemonstrationFileError(
            f"{path}: line {line} has {len(row)} fields; the header has {len(header)}"
        )


def load_objects_csv(side: str | os.PathLike[str]) -> dict[str, tuple[float, ...]]:
    """The object poses ``(x, y, z, yaw)`` (m, rad) of a ``name,x,y,z,yaw`` file, each name once.

    The side file of a demonstration, or a new table for ``python -m deduction generate``.
    """
    side = Path(side)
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
        absurd = absurd_object(name, np.array(pose))
        if absurd:
            raise DemonstrationFileError(f"{side}: line {line}: {absurd}")
        objects[name], first_line[name] = tuple(pose), line
    return objects


def load_demonstration_csv(
    path: str | os.PathLike[str], objects_path: str | os.PathLike[str] | None = None
) -> Demonstration:
    """Read one demonstration from the CSV layout (documented in :mod:`deduction.io`).

    Raises
    ------
    DemonstrationFileError
        Naming the file (pose file or side file) and the line, column, sample or object.
    """
    return _load_csv(Path(path), objects_path, constant=True)[0]


def load_recording_csv(
    path: str | os.PathLike[str], objects_path: str | os.PathLike[str] | None = None
) -> tuple[Demonstration, np.ndarray]:
    """Read one recording of the CSV layout whose sample times may be uneven (a tracker's
    jitter, dropped samples): the demonstration at its median rate and the times (L,), s.

    ``deduction.recordings.resampled(demo, rate, times)`` interpolates it onto a uniform grid.
    Times must be finite and increasing.
    """
    return _load_csv(Path(path), objects_path, constant=False)


def _load_csv(path: Path, objects_path: str | os.PathLike[str] | None, constant: bool
              ) -> tuple[Demonstration, np.ndarray]:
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
    times = values[:, 0]
    check_times(times, lines, path, constant)
    rate = rate_from_times(times) if constant else 1.0 / jitter(times).period
    side = objects_path_for(path) if objects_path is None else Path(objects_path)
    objects = load_objects_csv(side)
    try:
        demo = Demonstration(values[:, 1:], objects, rate,
                             np.array(labels) if has_labels else None)
    except DemonstrationError as error:
        raise DemonstrationFileError(f"{path}: {_csv_line(error, lines)}{error}") from error
    absurd = absurd_demonstration(demo)
    if absurd:
        raise DemonstrationFileError(f"{path}: {_csv_line(absurd, lines)}{absurd}")
    return demo, times.copy()


def _csv_line(error: DemonstrationError | str, lines: Sequence[int]) -> str:
    """``"line 5: "`` for an error about ``sample 3`` of a CSV file (else ``""``)."""
    match = re.match(r"sample (\d+) ", str(error))
    return f"line {lines[int(match[1])]}: " if match and int(match[1]) < len(lines) else ""

"""The ``.npz`` layout (many demonstrations in one file): writing, reading, metadata."""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from deduction.demonstration import Demonstration, DemonstrationError
from deduction.files.atomic import atomic_write
from deduction.files.common import (
    MIN_FILE_SAMPLES,
    DemonstrationFileError,
    one_line,
    shown,
)
from deduction.files.detect import demonstration_format
from deduction.files.npz_members import NPZ_LAYOUT, read_npz
from deduction.magnitudes import absurd_demonstration

FORMAT = "tool-handling-demonstrations/1"


def _metadata_json(metadata: object, path: Path) -> str:
    """``metadata`` as a JSON object string; TypeError naming the file when it is not one."""
    if not isinstance(metadata, dict):
        raise TypeError(f"{path}: metadata must be a dict; got {type(metadata).__name__}")
    try:
        return json.dumps(metadata, sort_keys=True)
    except (TypeError, ValueError) as error:
        raise TypeError(
            f"{path}: metadata must be JSON-serialisable ({one_line(error)})"
        ) from error


def save_demonstrations(
    path: str | os.PathLike[str],
    demonstrations: Sequence[Demonstration],
    metadata: dict[str, Any] | None = None,
) -> Path:
    """Write demonstrations to one ``.npz`` file (layout: :mod:`deduction.io`).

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


def _texts(array: np.ndarray, key: str, path: Path) -> list[str]:
    """The strings of a text array (``bytes`` decoded as UTF-8)."""
    if array.dtype.kind == "U":
        return [str(v) for v in array.reshape(-1)]
    try:
        return [bytes(v).decode("utf-8") for v in array.reshape(-1)]
    except UnicodeDecodeError as error:
        raise DemonstrationFileError(
            f"{path}: array {key!r} holds bytes that are not UTF-8 text ({one_line(error)})"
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


def load_npz(path: Path) -> list[Demonstration]:
    """Every demonstration of the ``.npz`` archive ``path``, each array checked first."""
    arrays = read_npz(path, [k for k in NPZ_LAYOUT if k != "metadata"])
    fmt = _texts(arrays["format"], "format", path)[0]
    if fmt != FORMAT:
        raise DemonstrationFileError(f"{path}: format {shown(fmt)}, expected {FORMAT!r}")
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
        absurd = absurd_demonstration(demonstrations[-1])
        if absurd:
            raise DemonstrationFileError(f"{path}: demonstration {index}: {absurd}")
    return demonstrations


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
    arrays = read_npz(path, ["metadata"])
    if "metadata" not in arrays:
        return {}
    text = _texts(arrays["metadata"], "metadata", path)[0]
    try:
        metadata = json.loads(text)
    except (ValueError, RecursionError) as error:
        raise DemonstrationFileError(
            f"{path}: 'metadata' is not JSON ({one_line(error)})"
        ) from error
    if not isinstance(metadata, dict):
        raise DemonstrationFileError(
            f"{path}: 'metadata' is a JSON {type(metadata).__name__}, expected an object"
        )
    return metadata

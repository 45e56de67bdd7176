"""A :class:`~deduction.intention.Deduction` to and from JSON, exactly.

Floats are written as JSON numbers with Python's shortest round-trip ``repr``, so every float
(poses, scores, object poses) reads back bit for bit. The document (schema version 2; a
version-1 document, without ``matches``, still reads, with no matches)::

    {
      "format": "tool-handling-deduction",
      "version": 2,
      "validating_index": 2,                 # int, index of V* in the deduction's input
      "error": 0.1234,                       # E*(V*) / L_V*
      "scores": [0.2, 0.15, 0.1234],         # E*(V) / L_V per demonstration, input order
      "min_samples": 9,                      # m
      "object_names": ["B", "C", "background"],
      "segments": [[40, 61, "B"], ...],      # MI**: [start, end, object], inclusive samples
      "events": [[40, 75, "B"], ...],        # segments merged into events
      "motion_indices": [[[...], ...], ...], # the optimum of every demonstration as V
      "matches": [[[1, 80.5, 101.0, 0.02], ...], ...],  # per segment, per training
                                             # demonstration: [index, start, end, E_sim] of the
                                             # similar function's best match (precedence)
      "validating": {                        # V* as the deduction used it
        "rate": 30.0,                        # Hz
        "objects": {"B": [x, y, z, yaw], ...},   # metres, radians, background included
        "poses": [[x, y, z, qw, qx, qy, qz], ...],   # (L_V*, 7), metres
        "labels": null                       # or one string per sample
      }
    }

``generate`` needs ``segments`` and ``validating``; the rest is the record of the deduction.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from deduction.demonstration import Demonstration, DemonstrationError, Segment
from deduction.events import merge_events
from deduction.intention import Deduction
from deduction.io import atomic_write
from deduction.precedence import Match

FORMAT = "tool-handling-deduction"
VERSION = 2
READABLE_VERSIONS = (1, 2)


class DeductionFileError(ValueError):
    """A deduction document that cannot be read; the message names the file and the field."""


def _segments(segments: tuple[Segment, ...]) -> list[list[Any]]:
    return [[s.start, s.end, s.obj] for s in segments]


def deduction_to_dict(result: Deduction) -> dict[str, Any]:
    """The JSON-able document of ``result`` (schema in the module docstring)."""
    validating = result.validating
    labels = None if validating.labels is None else [str(v) for v in validating.labels]
    return {
        "format": FORMAT,
        "version": VERSION,
        "validating_index": int(result.validating_index),
        "error": float(result.error),
        "scores": [float(v) for v in result.scores],
        "min_samples": int(result.min_samples),
        "object_names": list(result.object_names),
        "segments": _segments(result.segments),
        "events": _segments(result.events),
        "motion_indices": [_segments(mi) for mi in result.motion_indices],
        "matches": [[[int(m.demonstration), float(m.start), float(m.end), float(m.error)]
                     for m in per_segment] for per_segment in result.matches],
        "validating": {
            "rate": float(validating.rate),
            "objects": {n: [float(v) for v in pose] for n, pose in validating.objects.items()},
            "poses": np.asarray(validating.poses, dtype=np.float64).tolist(),
            "labels": labels,
        },
    }


def deduction_to_json(result: Deduction, indent: int | None = None) -> str:
    """``result`` as a JSON text; non-finite numbers are refused (they are not JSON)."""
    return json.dumps(deduction_to_dict(result), indent=indent, allow_nan=False)


def _field(data: Mapping[str, Any], key: str, kind: type | tuple[type, ...], where: str) -> Any:
    if key not in data:
        raise DeductionFileError(f"{where}: missing field {key!r}")
    value = data[key]
    kinds = kind if isinstance(kind, tuple) else (kind,)
    if isinstance(value, bool) or not isinstance(value, kinds):
        names = " or ".join(k.__name__ for k in kinds)
        raise DeductionFileError(f"{where}: field {key!r} must be {names}; got {value!r:.60}")
    return value


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise DeductionFileError(f"{where}: must be a finite number; got {value!r:.60}")
    return float(value)


def _read_segments(value: Any, names: tuple[str, ...], length: int, where: str
                   ) -> tuple[Segment, ...]:
    if not isinstance(value, list):
        raise DeductionFileError(f"{where}: must be a list of [start, end, object]")
    segments = []
    for k, item in enumerate(value):
        ok = (isinstance(item, list) and len(item) == 3 and all(
            isinstance(v, int) and not isinstance(v, bool) for v in item[:2])
            and isinstance(item[2], str))
        if not ok:
            raise DeductionFileError(
                f"{where}[{k}]: must be [start, end, object]; got {item!r:.60}"
            )
        start, end, obj = item
        if not 0 <= start <= end < length:
            raise DeductionFileError(
                f"{where}[{k}]: samples {start}..{end} are not within 0..{length - 1}"
            )
        if obj not in names:
            raise DeductionFileError(f"{where}[{k}]: object {obj!r} is not one of {list(names)}")
        segments.append(Segment(start, end, obj))
    return tuple(segments)


def _read_validating(data: Mapping[str, Any], names: tuple[str, ...], where: str) -> Demonstration:
    where = f"{where}: field 'validating'"
    rate = _number(_field(data, "rate", (int, float), where), f"{where}.rate")
    objects_in = _field(data, "objects", dict, where)
    objects = {}
    for name, pose in objects_in.items():
        if not isinstance(pose, list) or len(pose) != 4:
            raise DeductionFileError(f"{where}.objects[{name!r}]: must be [x, y, z, yaw]")
        objects[name] = tuple(_number(v, f"{where}.objects[{name!r}]") for v in pose)
    if set(objects) != set(names):
        raise DeductionFileError(
            f"{where}.objects: names {sorted(objects)} are not the object_names {list(names)}"
        )
    poses_in = _field(data, "poses", list, where)
    try:
        poses = np.array(poses_in, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise DeductionFileError(
            f"{where}.poses: not an (L, 7) array of numbers ({error})"
        ) from error
    labels_in = data.get("labels")
    if labels_in is not None and not (
        isinstance(labels_in, list) and all(isinstance(v, str) for v in labels_in)
    ):
        raise DeductionFileError(f"{where}.labels: must be null or a list of strings")
    try:
        return Demonstration(poses, {n: objects[n] for n in names}, rate,
                             None if labels_in is None else np.array(labels_in, dtype=np.str_))
    except DemonstrationError as error:
        raise DeductionFileError(f"{where}: {error}") from error


def deduction_from_dict(data: Any, source: str = "deduction") -> Deduction:
    """The :class:`Deduction` of a document written by :func:`deduction_to_dict`.

    Parameters
    ----------
    data : dict
        The decoded JSON document.
    source : str
        What to call the document in error messages (a file name).

    Raises
    ------
    DeductionFileError
        Naming ``source`` and the field that is missing, of the wrong type or inconsistent.
    """
    if not isinstance(data, dict):
        raise DeductionFileError(f"{source}: not a JSON object")
    fmt = data.get("format")
    if fmt != FORMAT:
        raise DeductionFileError(f"{source}: format {fmt!r}, expected {FORMAT!r}")
    version = _field(data, "version", int, source)
    if version not in READABLE_VERSIONS:
        raise DeductionFileError(f"{source}: version {version} is not supported (only "
                                 f"{', '.join(map(str, READABLE_VERSIONS))})")
    names = tuple(_field(data, "object_names", list, source))
    distinct = len(set(names)) == len(names)
    if not names or not distinct or not all(isinstance(n, str) and n for n in names):
        raise DeductionFileError(f"{source}: 'object_names' must be distinct non-empty strings")
    validating = _read_validating(_field(data, "validating", dict, source), names, source)
    length = validating.length
    scores = tuple(_number(v, f"{source}: scores") for v in _field(data, "scores", list, source))
    index = _field(data, "validating_index", int, source)
    if not 0 <= index < len(scores):
        raise DeductionFileError(
            f"{source}: validating_index {index} is not within the {len(scores)} scores"
        )
    error = _number(_field(data, "error", (int, float), source), f"{source}: error")
    if error != scores[index]:
        raise DeductionFileError(
            f"{source}: error {error!r} is not scores[{index}] = {scores[index]!r}"
        )
    min_samples = _field(data, "min_samples", int, source)
    if min_samples < 1:
        raise DeductionFileError(f"{source}: min_samples must be at least 1; got {min_samples}")
    segments = _read_segments(_field(data, "segments", list, source), names, length,
                              f"{source}: segments")
    mis_in = _field(data, "motion_indices", list, source)
    if len(mis_in) != len(scores):
        raise DeductionFileError(
            f"{source}: {len(mis_in)} motion_indices for {len(scores)} scores"
        )
    motion_indices = tuple(
        _read_segments(mi, names, 2**62, f"{source}: motion_indices[{r}]")
        for r, mi in enumerate(mis_in)
    )
    if motion_indices[index] != segments:
        raise DeductionFileError(
            f"{source}: segments are not motion_indices[{index}] (the validating one's)"
        )
    events = _read_segments(_field(data, "events", list, source), names, length,
                            f"{source}: events")
    if events != merge_events(segments, min_samples):
        raise DeductionFileError(f"{source}: events are not the segments merged with m = "
                                 f"{min_samples}")
    matches = _read_matches(data, len(segments), len(scores), index, source)
    return Deduction(
        validating_index=index,
        segments=segments,
        events=events,
        error=error,
        scores=scores,
        motion_indices=motion_indices,
        validating=validating,
        object_names=names,
        min_samples=min_samples,
        matches=matches,
    )


def _read_matches(data: Mapping[str, Any], segments: int, demonstrations: int, validating: int,
                  source: str) -> tuple[tuple[Match, ...], ...]:
    """The ``matches`` field: per segment, one ``[index, start, end, E_sim]`` per training
    demonstration; empty for a version-1 document, which has none."""
    if data.get("version") == 1 and "matches" not in data:
        return ()
    rows = _field(data, "matches", list, source)
    if rows and len(rows) != segments:
        raise DeductionFileError(f"{source}: {len(rows)} matches for {segments} segments")
    training = [r for r in range(demonstrations) if r != validating]
    matches = []
    for k, row in enumerate(rows):
        where = f"{source}: matches[{k}]"
        if not isinstance(row, list) or len(row) != len(training):
            raise DeductionFileError(f"{where} must list one match per training demonstration "
                                     f"({len(training)})")
        per_segment = []
        for match in row:
            if not (isinstance(match, list) and len(match) == 4):
                raise DeductionFileError(f"{where}: a match is [index, start, end, E_sim]")
            per_segment.append(Match(match[0], *(_number(v, where) for v in match[1:])))
        if [m.demonstration for m in per_segment] != training:
            raise DeductionFileError(f"{where}: the matches must name the training "
                                     f"demonstrations {training} in order")
        matches.append(tuple(per_segment))
    return tuple(matches)


def deduction_from_json(text: str, source: str = "deduction") -> Deduction:
    """Parse a JSON text written by :func:`deduction_to_json`."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        raise DeductionFileError(f"{source}: not valid JSON ({error})") from error
    return deduction_from_dict(data, source)


def save_deduction(path: str | os.PathLike[str], result: Deduction) -> Path:
    """Write ``result`` to ``path`` as JSON (atomically); returns the path."""
    path = Path(path)
    text = deduction_to_json(result, indent=1)
    atomic_write(path, lambda tmp: tmp.write_text(text + "\n"))
    return path


def load_deduction(path: str | os.PathLike[str]) -> Deduction:
    """Read a deduction written by :func:`save_deduction`.

    Raises
    ------
    DeductionFileError
        Naming the file, and the field that is wrong.
    """
    path = Path(path)
    if not path.is_file():
        raise DeductionFileError(f"{path}: no such file")
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as error:
        raise DeductionFileError(f"{path}: cannot be read ({error})") from error
    return deduction_from_json(text, str(path))


def same_deduction(a: Deduction, b: Deduction) -> bool:
    """Whether two deductions are equal field by field, floats and poses bit for bit."""
    def bits(values: Any) -> bytes:
        return np.asarray(values, dtype=np.float64).tobytes()

    va, vb = a.validating, b.validating
    labels_equal = (va.labels is None) == (vb.labels is None) and (
        va.labels is None or list(va.labels) == list(vb.labels)  # type: ignore[arg-type]
    )
    return (
        a.validating_index == b.validating_index
        and a.segments == b.segments
        and a.events == b.events
        and bits(a.error) == bits(b.error)
        and bits(a.scores) == bits(b.scores)
        and a.motion_indices == b.motion_indices
        and a.object_names == b.object_names
        and a.min_samples == b.min_samples
        and len(a.matches) == len(b.matches)
        and all(len(x) == len(y) and all(
            m.demonstration == n.demonstration and bits([m.start, m.end, m.error])
            == bits([n.start, n.end, n.error]) for m, n in zip(x, y, strict=True))
            for x, y in zip(a.matches, b.matches, strict=True))
        and bits(va.rate) == bits(vb.rate)
        and va.poses.shape == vb.poses.shape
        and bits(va.poses) == bits(vb.poses)
        and va.object_names == vb.object_names
        and all(bits(va.objects[n]) == bits(vb.objects[n]) for n in va.object_names)
        and labels_equal
    )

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
    ``label``; ``t`` in seconds at a constant rate (:func:`load_recording_csv` reads uneven
    times, for resampling onto a uniform grid). The object poses stand in a side file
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

This module is the public face of demonstration files; the code is in :mod:`deduction.files`,
one concept a module (format detection, ``.npz`` members, each layout, CSV sample times).
"""

from __future__ import annotations

import os
from pathlib import Path

from deduction.demonstration import Demonstration
from deduction.files.atomic import atomic_write, plain_open_mode
from deduction.files.common import MIN_FILE_SAMPLES, DemonstrationFileError
from deduction.files.csv_layout import (
    CSV_OBJECT_COLUMNS,
    CSV_POSE_COLUMNS,
    load_demonstration_csv,
    load_objects_csv,
    load_recording_csv,
    objects_path_for,
    save_demonstration_csv,
)
from deduction.files.detect import (
    NPY_SIGNATURE,
    ZIP_SIGNATURES,
    DemonstrationFormat,
    demonstration_format,
)
from deduction.files.npz import FORMAT, load_metadata, load_npz, save_demonstrations
from deduction.files.npz_members import (
    EXPANSION_FLOOR,
    MAX_EXPANSION,
    NPZ_LAYOUT,
    REAL_KINDS,
    TEXT_KINDS,
)
from deduction.files.sample_times import (
    MAX_RATE_DIGITS,
    RATE_TOLERANCE,
    RATE_ULPS,
    Jitter,
    jitter,
)

__all__ = [
    "CSV_OBJECT_COLUMNS",
    "CSV_POSE_COLUMNS",
    "EXPANSION_FLOOR",
    "FORMAT",
    "MAX_EXPANSION",
    "MAX_RATE_DIGITS",
    "MIN_FILE_SAMPLES",
    "NPY_SIGNATURE",
    "NPZ_LAYOUT",
    "RATE_TOLERANCE",
    "RATE_ULPS",
    "REAL_KINDS",
    "TEXT_KINDS",
    "ZIP_SIGNATURES",
    "DemonstrationFileError",
    "DemonstrationFormat",
    "Jitter",
    "atomic_write",
    "demonstration_format",
    "jitter",
    "load_demonstration_csv",
    "load_objects_csv",
    "load_recording_csv",
    "load_demonstrations",
    "load_metadata",
    "objects_path_for",
    "plain_open_mode",
    "save_demonstration_csv",
    "save_demonstrations",
]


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
    return load_npz(path)

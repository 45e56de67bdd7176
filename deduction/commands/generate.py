"""``python -m deduction generate``: a trajectory for a new table from a deduction result."""

from __future__ import annotations

import argparse
import csv
import json
import math
from pathlib import Path

from deduction.commands.arguments import InputError, check_inputs, check_output
from deduction.demonstration import Demonstration
from deduction.io import (
    CSV_OBJECT_COLUMNS,
    objects_path_for,
    save_demonstration_csv,
    save_demonstrations,
)


def read_objects_csv(path: Path) -> dict[str, tuple[float, float, float, float]]:
    """Object poses from a file with the header ``name,x,y,z,yaw`` (metres, radians)."""
    try:
        with open(path, newline="") as handle:
            rows = [row for row in csv.reader(handle) if row]
    except (UnicodeDecodeError, csv.Error) as error:
        raise InputError(f"{path}: not a readable CSV text file ({error})") from error
    if not rows or [c.strip() for c in rows[0][:5]] != list(CSV_OBJECT_COLUMNS):
        found = ",".join(rows[0]) if rows else "nothing"
        raise InputError(f"{path}: header must be {','.join(CSV_OBJECT_COLUMNS)}; found {found}")
    objects: dict[str, tuple[float, float, float, float]] = {}
    for line, row in enumerate(rows[1:], start=2):
        try:
            pose = tuple(float(c) for c in row[1:5])
        except ValueError as error:
            raise InputError(f"{path}: line {line}: {error}") from error
        if len(pose) != 4 or not all(math.isfinite(v) for v in pose) or not row[0].strip():
            raise InputError(f"{path}: line {line}: expected name,x,y,z,yaw with finite numbers")
        if row[0].strip() in objects:
            raise InputError(f"{path}: line {line}: object {row[0].strip()!r} appears twice")
        objects[row[0].strip()] = pose  # type: ignore[assignment]
    if not objects:
        raise InputError(f"{path}: no objects")
    return objects


def run_generate(args: argparse.Namespace) -> int:
    """The ``generate`` command."""
    from deduction.generate import generate
    from deduction.serialization import load_deduction

    check_inputs([args.result], (".json",), "a deduction result")
    check_inputs([args.objects], (".csv",), "an objects file")
    check_output(args.out, (".csv", ".npz"), "--out")
    metadata = None
    if args.metadata is not None:
        if args.out.suffix != ".npz":
            raise InputError(f"--metadata: only an .npz output carries metadata; --out is "
                             f"{args.out}")
        try:
            metadata = json.loads(args.metadata)
        except json.JSONDecodeError as error:
            raise InputError(f"--metadata: not valid JSON ({error})") from error
        if not isinstance(metadata, dict):
            raise InputError("--metadata: must be a JSON object")
    result = load_deduction(args.result)
    objects = read_objects_csv(args.objects)
    try:
        trajectory = generate(result, objects, args.start, args.end)
    except ValueError as error:
        raise InputError(f"{args.objects}: {error}") from error
    demo = Demonstration(trajectory, objects, result.rate)
    if args.out.suffix == ".csv":
        save_demonstration_csv(args.out, demo)
        written = f"{args.out} and {objects_path_for(args.out)}"
    else:
        save_demonstrations(args.out, [demo], metadata)
        written = str(args.out)
    print(f"wrote {written}: {demo.length} samples at {demo.rate:g} Hz ({demo.duration:.2f} s), "
          f"{len(result.segments)} delicate motions on "
          f"{', '.join(dict.fromkeys(s.obj for s in result.segments))}")
    return 0

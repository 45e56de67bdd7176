"""``python -m deduction``: deduce an intention from recordings, generate for a new table.

Exit status 0 on success; 2 with one line ``error: ...`` on bad input (the file and what is
wrong). ``--debug`` or ``DEDUCTION_DEBUG=1`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import re
import sys
import textwrap
import time
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

import numpy as np

from deduction.demonstration import Demonstration, DemonstrationError
from deduction.intention import DEFAULT_MIN_DURATION, Deduction
from deduction.io import (
    CSV_OBJECT_COLUMNS,
    load_demonstrations,
    objects_path_for,
    save_demonstration_csv,
    save_demonstrations,
)
from deduction.serialization import DeductionFileError

EXIT_BAD_INPUT = 2
DEMONSTRATION_SUFFIXES = (".npz", ".csv")
PLOT_SUFFIXES = (".png", ".pdf", ".svg")
POSE_FORMAT = "x,y,z,qw,qx,qy,qz"
QUATERNION_TOLERANCE = 1e-2  # |1 - |q|| accepted (and renormalised) in a pose argument

EXAMPLES = """\
examples:
  # deduce from one file of many demonstrations, write the result and a Fig. 4.6-style plot
  python -m deduction deduce pour.npz --json result.json --plot intentions.png
  # one CSV per demonstration, recorded at 120 Hz with the tracker's z axis down
  python -m deduction deduce rec/*.csv --resample 30 \\
      --frame 0.4,0,0.8,0,1,0,0 --tool-offset 0,0,-0.12,1,0,0,0 --json result.json
  # a trajectory for a new table (objects file: name,x,y,z,yaw), in the loaders' CSV layout
  python -m deduction generate result.json --objects new.objects.csv \\
      --start 0.3,-0.25,0.05,1,0,0,0 --end 0.3,-0.25,0.05,1,0,0,0 --out trajectory.csv
"""
DEDUCE_DESCRIPTION = (
    "Deduce the intention from two or more demonstrations: .npz files (many demonstrations "
    "each) or .csv files (one each, with <stem>.objects.csv beside), layouts in deduction/io.py. "
    "Poses are x,y,z in metres and a unit quaternion qw,qx,qy,qz; the rate is the file's. The "
    "tool offset is applied first (right-multiplied on the sensor pose), then the frame "
    "(left-multiplied on tool and object poses), then the resampling."
)
GENERATE_DESCRIPTION = (
    "Generate the tool trajectory doing the deduced intention in a new environment and write "
    "it in the loaders' layout (.csv plus <stem>.objects.csv, or a one-demonstration .npz that "
    "can carry metadata for python -m sim replay)."
)


class InputError(ValueError):
    """Bad input found by the command line itself; the message names the culprit."""


class _Parser(argparse.ArgumentParser):
    """An argument parser that reports a bad argument as one line ``error: ...``, status 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"error: {message} (see {self.prog} --help)\n")


def parse_pose(text: str, what: str) -> np.ndarray:
    """Seven comma-separated numbers ``x,y,z,qw,qx,qy,qz`` as a pose, shape (7,).

    Metres and a quaternion within 1e-2 of unit norm (renormalised).
    """
    parts = [p.strip() for p in text.split(",")]
    try:
        values = np.array([float(p) for p in parts])
    except ValueError:
        values = np.array([])
    if values.shape != (7,) or not np.isfinite(values).all():
        raise InputError(f"{what}: expected 7 comma-separated numbers {POSE_FORMAT}; got {text!r}")
    norm = float(np.linalg.norm(values[3:]))
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        raise InputError(f"{what}: the quaternion {values[3:].tolist()} has norm {norm:.6g}, "
                         "not a unit quaternion")
    values[3:] /= norm
    return values


def _pose_argument(what: str):
    def convert(text: str) -> np.ndarray:
        try:
            return parse_pose(text, what)
        except InputError as error:
            raise argparse.ArgumentTypeError(str(error).removeprefix(f"{what}: ")) from error

    convert.__name__ = what  # argparse names the argument in its message
    return convert


def _positive(what: str):
    def convert(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value) or value <= 0:
            raise argparse.ArgumentTypeError(f"must be a positive number; got {text!r}")
        return value

    convert.__name__ = what
    return convert


def _wrapped(text: str) -> str:
    return textwrap.fill(text, width=79)


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``python -m deduction``."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--debug", action="store_true",
                        help="show the traceback on an error (also DEDUCTION_DEBUG=1)")
    parser = _Parser(prog="python -m deduction", description=_wrapped(
        "Intention deduction by demonstration (docs/method.md): find the delicate motions and "
        "the objects they act on in recorded tool trajectories, and generate a trajectory for "
        "a new arrangement of the objects."), epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    deduce = commands.add_parser(
        "deduce", parents=[common], formatter_class=argparse.RawDescriptionHelpFormatter,
        help="deduce the intention from demonstrations", epilog=EXAMPLES,
        description=_wrapped(DEDUCE_DESCRIPTION))
    deduce.add_argument("files", nargs="+", type=Path, metavar="FILE",
                        help="demonstration files (.npz or .csv)")
    deduce.add_argument("--resample", type=_positive("--resample"), metavar="HZ",
                        help="resample every recording to HZ (positions linearly, "
                        "quaternions by slerp), e.g. a 100-120 Hz recording to 30 Hz")
    deduce.add_argument("--min-duration", type=_positive("--min-duration"), metavar="S",
                        default=DEFAULT_MIN_DURATION,
                        help="shortest delicate motion, seconds (default %(default)s)")
    deduce.add_argument("--no-background", action="store_true",
                        help="do not add the background object (pose 0,0,0,0) for fixed props")
    deduce.add_argument("--frame", type=_pose_argument("--frame"), metavar=POSE_FORMAT,
                        help="pose of the tracker frame in the robot frame, applied to tool and "
                        "object poses; its rotation must keep +z vertical (up or down)")
    deduce.add_argument("--tool-offset", type=_pose_argument("--tool-offset"),
                        metavar=POSE_FORMAT,
                        help="pose of the tool in the sensor frame, right-multiplied on every "
                        "recorded pose")
    deduce.add_argument("--json", type=Path, metavar="OUT",
                        help="write the whole result as JSON (schema: deduction/serialization.py)")
    deduce.add_argument("--plot", type=Path, metavar="OUT.png",
                        help="draw every demonstration's motion index per object over time")

    generate = commands.add_parser(
        "generate", parents=[common], formatter_class=argparse.RawDescriptionHelpFormatter,
        help="a trajectory for a new environment from a deduction", epilog=EXAMPLES,
        description=_wrapped(GENERATE_DESCRIPTION))
    generate.add_argument("result", type=Path, metavar="RESULT.json",
                          help="written by deduce --json")
    generate.add_argument("--objects", type=Path, required=True, metavar="NEW.csv",
                          help="object poses of the new environment, header name,x,y,z,yaw "
                          "(metres, radians); the background may be left out")
    generate.add_argument("--start", type=_pose_argument("--start"), required=True,
                          metavar=POSE_FORMAT, help="tool pose at the first sample, at rest")
    generate.add_argument("--end", type=_pose_argument("--end"), required=True,
                          metavar=POSE_FORMAT, help="tool pose at the last sample, at rest")
    generate.add_argument("--out", type=Path, required=True, metavar="TRAJ.csv",
                          help="where to write the trajectory (.csv or .npz)")
    generate.add_argument("--metadata", metavar="JSON",
                          help="a JSON object stored in an .npz output, e.g. "
                          "'{\"task\": \"pouring\", \"targets\": [\"B\", \"C\"]}' for sim replay")
    return parser


def _check_inputs(paths: Sequence[Path], suffixes: Sequence[str], what: str) -> None:
    for path in paths:
        if path.suffix not in suffixes:
            raise InputError(f"{path}: {what} must end in {' or '.join(suffixes)}")
        if not path.is_file():
            raise InputError(f"{path}: no such file")


def _check_output(path: Path | None, suffixes: Sequence[str], option: str) -> None:
    if path is None:
        return
    if path.suffix not in suffixes:
        raise InputError(f"{option} {path}: must end in {' or '.join(suffixes)}")
    if path.is_dir():
        raise InputError(f"{option} {path}: is a directory")
    existing = path.absolute().parent
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir() or not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(f"{option} {path}: cannot write in {existing}")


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


def _load(paths: Sequence[Path], args: argparse.Namespace
          ) -> tuple[list[Demonstration], list[str]]:
    """The demonstrations of every file, brought to the robot frame and rate; their sources."""
    from deduction.recordings import in_frame, resampled, with_tool_offset

    demos, sources = [], []
    for path in paths:
        try:
            loaded = load_demonstrations(path)
        except (UnicodeDecodeError, csv.Error) as error:
            raise InputError(f"{path}: not a readable CSV text file ({error})") from error
        for index, demo in enumerate(loaded):
            source = f"{path}" if path.suffix == ".csv" else f"{path} #{index}"
            try:
                if args.tool_offset is not None:
                    demo = with_tool_offset(demo, args.tool_offset)
                if args.frame is not None:
                    demo = in_frame(demo, args.frame)
                if args.resample is not None and demo.rate != args.resample:
                    demo = resampled(demo, args.resample)
            except ValueError as error:
                raise InputError(f"{source}: {error}") from error
            demos.append(demo)
            sources.append(source)
    return demos, sources


def _with_sources(message: str, sources: Sequence[str]) -> str:
    """Name the file of every ``demonstration k`` the deduction's message mentions."""
    def name(match: re.Match[str]) -> str:
        k = int(match.group(1))
        return f"{match.group(0)} ({sources[k]})" if 0 <= k < len(sources) else match.group(0)

    return re.sub(r"demonstration (\d+)", name, message)


def _report(result: Deduction, sources: Sequence[str]) -> None:
    rate = result.rate
    v = result.validating_index
    print(f"validating demonstration V*: {v} ({sources[v]}), E*/L = {result.error:.6g}")
    print("events (merged delicate motions):")
    for event in result.events:
        print(f"  {event.start / rate:8.2f} s - {event.end / rate:8.2f} s  {event.obj:<12} "
              f"samples {event.start}..{event.end}")
    print(f"segments (the raw motion index used by generate): {len(result.segments)}")
    print("E*/L per demonstration: " + ", ".join(f"{s:.4g}" for s in result.scores))


def run_deduce(args: argparse.Namespace) -> int:
    """The ``deduce`` command."""
    from deduction.intention import deduce
    from deduction.preprocess import (
        check_demonstrations,
        min_samples_for,
        object_names_with_background,
    )
    from deduction.serialization import save_deduction

    _check_inputs(args.files, DEMONSTRATION_SUFFIXES, "a demonstration file")
    _check_output(args.json, (".json",), "--json")
    _check_output(args.plot, PLOT_SUFFIXES, "--plot")
    demos, sources = _load(args.files, args)
    if len(demos) < 2:
        raise InputError(f"{', '.join(map(str, args.files))}: {len(demos)} demonstration(s); "
                         "the deduction needs at least 2")
    lengths = [d.length for d in demos]
    objects = len(object_names_with_background(demos[0].object_names, not args.no_background))
    try:
        m = min_samples_for(args.min_duration, demos[0].rate)
    except ValueError as error:
        raise InputError(f"--min-duration: {error}") from error
    try:  # the checks of deduce, before the long part: a bad set fails at once
        check_demonstrations(demos, m)
    except ValueError as error:
        raise InputError(_with_sources(str(error), sources)) from error
    print(f"deducing from R = {len(demos)} demonstrations, L = {min(lengths)}-{max(lengths)} "
          f"samples at {demos[0].rate:g} Hz, S = {objects} objects, m = {m} samples ...",
          file=sys.stderr, flush=True)
    began = time.perf_counter()
    try:
        result = deduce(demos, args.min_duration, not args.no_background)
    except ValueError as error:
        raise InputError(_with_sources(str(error), sources)) from error
    seconds = time.perf_counter() - began
    print(f"deduced in {seconds:.1f} s", file=sys.stderr, flush=True)
    _report(result, sources)
    if args.json is not None:
        save_deduction(args.json, result)
        print(f"wrote {args.json}")
    if args.plot is not None:
        from deduction.plotting import intentions_figure

        args.plot.parent.mkdir(parents=True, exist_ok=True)
        intentions_figure(result, demos, args.plot)
        print(f"wrote {args.plot}")
    return 0


def run_generate(args: argparse.Namespace) -> int:
    """The ``generate`` command."""
    from deduction.generate import generate
    from deduction.serialization import load_deduction

    _check_inputs([args.result], (".json",), "a deduction result")
    _check_inputs([args.objects], (".csv",), "an objects file")
    _check_output(args.out, (".csv", ".npz"), "--out")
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


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    args = build_parser().parse_args(argv)
    debug = args.debug or os.environ.get("DEDUCTION_DEBUG", "") not in ("", "0")
    try:
        return run_deduce(args) if args.command == "deduce" else run_generate(args)
    except (InputError, DemonstrationError, DeductionFileError, OSError) as error:
        if debug:
            raise
        message = " ".join(str(error).split())
        print(f"error: {message}", file=sys.stderr)
        return EXIT_BAD_INPUT

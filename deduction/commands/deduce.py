"""``python -m deduction deduce``: the intention from demonstration files, reported."""

from __future__ import annotations

import argparse
import csv
import logging
import re
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from deduction.commands.arguments import (
    DEMONSTRATION_SUFFIXES,
    PLOT_SUFFIXES,
    InputError,
    check_inputs,
    check_output,
)
from deduction.commands.recordings import check_units, without_side_files
from deduction.demonstration import Demonstration
from deduction.intention import Deduction
from deduction.io import load_demonstrations
from deduction.magnitudes import error_warning, scalar_last_warning
from deduction.progress import CompileTimer

log = logging.getLogger(__name__)


def _read(path: Path, args: argparse.Namespace) -> list[tuple[Demonstration, object]]:
    """The demonstrations of one file, each with its sample times (None: the file's rate);
    with ``--resample`` a CSV file may have uneven times (their jitter is reported)."""
    from deduction.io import jitter, load_recording_csv

    try:
        if args.resample is None or path.suffix != ".csv":
            return [(demo, None) for demo in load_demonstrations(path)]
        demo, times = load_recording_csv(path)
    except (UnicodeDecodeError, csv.Error) as error:
        raise InputError(f"{path}: not a readable CSV text file ({error})") from error
    spread = jitter(times)
    if spread.constant:  # read as without --resample: the rate exactly as written
        return [(demo, None) for demo in load_demonstrations(path)]
    log.info(f"{path}: sample times {spread.describe()}: interpolated onto a uniform "
           f"{args.resample:g} Hz grid")
    return [(demo, times)]


def _load(paths: Sequence[Path], args: argparse.Namespace
          ) -> tuple[list[Demonstration], list[str]]:
    """The demonstrations of every file, brought to the robot frame and rate; their sources."""
    from deduction.io import objects_path_for
    from deduction.recordings import in_frame, resampled, with_tool_offset

    demos, sources = [], []
    for path in paths:
        side = str(objects_path_for(path)) if path.suffix == ".csv" else str(path)
        for index, (demo, times) in enumerate(_read(path, args)):
            source = f"{path}" if path.suffix == ".csv" else f"{path} #{index}"
            check_units(demo, source, side if path.suffix == ".csv" else source)
            try:
                if args.tool_offset is not None:
                    demo = with_tool_offset(demo, args.tool_offset)
                if args.frame is not None:
                    demo = in_frame(demo, args.frame)
                if args.resample is not None and (times is not None or
                                                  demo.rate != args.resample):
                    demo = resampled(demo, args.resample, times)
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
    log.info(f"validating demonstration V*: {v} ({sources[v]}), E*/L = {result.error:.6g}")
    log.info("events (merged delicate motions):")
    for event in result.events:
        log.info(f"  {event.start / rate:8.2f} s - {event.end / rate:8.2f} s  {event.obj:<12} "
              f"samples {event.start}..{event.end}")
    log.info(f"segments (the raw motion index used by generate): {len(result.segments)}")
    log.info("E*/L per demonstration: " + ", ".join(f"{s:.4g}" for s in result.scores))


def run_deduce(args: argparse.Namespace) -> int:
    """The ``deduce`` command."""
    from deduction.intention import deduce
    from deduction.preprocess import (
        check_demonstrations,
        min_samples_for,
        object_names_with_background,
    )
    from deduction.serialization import save_deduction

    files, side_files = without_side_files(args.files)
    check_inputs(files, DEMONSTRATION_SUFFIXES, "a demonstration file")
    check_output(args.json, (".json",), "--json")
    check_output(args.plot, PLOT_SUFFIXES, "--plot")
    if side_files:
        log.info(f"skipped {len(side_files)} objects side file(s) given among the demonstrations "
               f"({', '.join(p.name for p in side_files[:3])}"
               f"{', ...' if len(side_files) > 3 else ''}): each is read with its demonstration")
    demos, sources = _load(files, args)
    if len(demos) < 2:
        raise InputError(f"{', '.join(map(str, files))}: {len(demos)} demonstration(s); "
                         "the deduction needs at least 2")
    rests = np.array([np.asarray(d.poses)[k, 3:] for d in demos for k in (0, -1)])
    order = scalar_last_warning(rests, sources)
    if order is not None:
        log.warning(f"warning: {order}")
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
    log.info(f"deducing from R = {len(demos)} demonstrations, L = {min(lengths)}-{max(lengths)} "
          f"samples at {demos[0].rate:g} Hz, S = {objects} objects, m = {m} samples ...")
    began = time.perf_counter()
    try:
        with CompileTimer() as compiling:
            result = deduce(demos, args.min_duration, not args.no_background)
    except ValueError as error:
        raise InputError(_with_sources(str(error), sources)) from error
    seconds = time.perf_counter() - began - compiling.seconds
    log.info(f"deduced in {seconds:.2f} s (besides {compiling.seconds:.1f} s compiling the "
             "kernels, once per process)")
    _report(result, sources)
    high = error_warning(result.error, result.scores)
    if high is not None:
        log.warning(f"warning: {high}")
    if args.json is not None:
        save_deduction(args.json, result)
        log.info(f"wrote {args.json}")
    if args.plot is not None:
        from deduction.plotting import intentions_figure

        args.plot.parent.mkdir(parents=True, exist_ok=True)
        intentions_figure(result, demos, args.plot)
        log.info(f"wrote {args.plot}")
    return 0

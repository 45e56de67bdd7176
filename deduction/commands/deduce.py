"""``python -m deduction deduce``: the intention from demonstration files, reported."""

from __future__ import annotations

import argparse
import csv
import logging
import re
import time
from collections.abc import Sequence
from pathlib import Path

from deduction.commands.arguments import (
    DEMONSTRATION_SUFFIXES,
    PLOT_SUFFIXES,
    InputError,
    check_inputs,
    check_output,
)
from deduction.demonstration import Demonstration
from deduction.intention import Deduction
from deduction.io import load_demonstrations
from deduction.progress import CompileTimer

log = logging.getLogger(__name__)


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

    check_inputs(args.files, DEMONSTRATION_SUFFIXES, "a demonstration file")
    check_output(args.json, (".json",), "--json")
    check_output(args.plot, PLOT_SUFFIXES, "--plot")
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
    if args.json is not None:
        save_deduction(args.json, result)
        log.info(f"wrote {args.json}")
    if args.plot is not None:
        from deduction.plotting import intentions_figure

        args.plot.parent.mkdir(parents=True, exist_ok=True)
        intentions_figure(result, demos, args.plot)
        log.info(f"wrote {args.plot}")
    return 0

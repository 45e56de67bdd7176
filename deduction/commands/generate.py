"""``python -m deduction generate``: a trajectory for a new table from a deduction result."""

from __future__ import annotations

import argparse
import json
import logging

from deduction.commands.arguments import InputError, check_inputs, check_output
from deduction.demonstration import Demonstration
from deduction.files.csv_layout import load_objects_csv
from deduction.io import (
    objects_path_for,
    save_demonstration_csv,
    save_demonstrations,
)
from deduction.magnitudes import object_findings

log = logging.getLogger(__name__)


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
    objects = load_objects_csv(args.objects)
    if not objects:
        raise InputError(f"{args.objects}: no objects")
    refusals = object_findings(str(args.objects), objects)
    if refusals:
        raise InputError(refusals[0])
    try:
        trajectory = generate(result, objects, args.start, args.end, joins=args.joins)
    except ValueError as error:
        raise InputError(f"{args.objects}: {error}") from error
    extra = [name for name in objects if name not in result.object_names]
    if extra:
        log.warning(f"warning: {args.objects}: object(s) {', '.join(map(repr, extra))} not among "
               f"the deduction's objects {list(result.object_names)}: ignored (a misspelt "
               "name? names must match the demonstrations' objects)")
    demo = Demonstration(trajectory, objects, result.rate)
    if args.out.suffix == ".csv":
        save_demonstration_csv(args.out, demo)
        written = f"{args.out} and {objects_path_for(args.out)}"
    else:
        save_demonstrations(args.out, [demo], metadata)
        written = str(args.out)
    log.info(f"wrote {written}: {demo.length} samples at {demo.rate:g} Hz ({demo.duration:.2f} s), "
          f"{len(result.segments)} delicate motions on "
          f"{', '.join(dict.fromkeys(s.obj for s in result.segments))}")
    return 0

"""The command line: ``python -m experiments list|run|all|check|quickstart``."""

from __future__ import annotations

import argparse
import logging
from collections.abc import Sequence
from pathlib import Path

from experiments import catalog, registry
from experiments.executors import DEFAULT_WORKERS, make_executor
from experiments.runner import DEFAULT_RESULTS, RunRecord, run_all, run_experiment
from sim import cli_errors, extras

log = logging.getLogger(__name__)

QUICKSTART_TASK_FAILED = 3  # exit status: the pipeline ran but the robot did not do the task
# The quickstart's people are the default of every command: lab (v4, tracker at Table 4.1's
# accuracy, no metal field; v3's field of 2.9 cm made its seed-0 robot run fail, issue 26).
QUICKSTART_PROFILE = "lab"
QUICKSTART_OUT = Path("runs") / "quickstart"  # relative to the working directory


def _executor_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--executor", choices=("local", "ray"), default="local",
                        help="local process pool (default) or a Ray cluster")
    parser.add_argument("--address", default=None,
                        help="Ray cluster address (with --executor ray); default: local Ray")
    parser.add_argument("--workers", type=cli_errors.positive_int, default=DEFAULT_WORKERS,
                        help=f"local worker processes (default {DEFAULT_WORKERS}; 1 = inline)")
    parser.add_argument("--out", type=cli_errors.output_folder, default=DEFAULT_RESULTS,
                        help="results root (default: the repository's results/)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``python -m experiments``."""
    parser = cli_errors.ArgumentParser(
        prog="python -m experiments",
        description="Reproduce the tables and figures of the dissertation's chapter 4.")
    commands = parser.add_subparsers(dest="command", required=True)
    listing = commands.add_parser("list", help="list the registered experiments")
    listing.add_argument("--tag", action="append", default=[], help="only those with this tag")
    run = commands.add_parser("run", help="run one experiment")
    run.add_argument("name", help="experiment name (see list)")
    run.add_argument("--quick", action="store_true", help="minutes-sized run (results/_quick)")
    run.add_argument("--no-resume", action="store_true", help="ignore cached task results")
    _executor_options(run)
    every = commands.add_parser("all", help="run every experiment, resuming where it stopped")
    every.add_argument("--quick", action="store_true")
    every.add_argument("--force", action="store_true", help="rerun complete experiments too")
    _executor_options(every)
    check = commands.add_parser("check", help="compare a fresh run with committed results")
    check.add_argument("names", nargs="*", help="experiments (default: all with results)")
    _executor_options(check)
    quick = commands.add_parser("quickstart", help="demonstrate, deduce, generate, execute")
    quick.add_argument("--seed", type=cli_errors.seed, default=0)
    quick.add_argument("--out", type=cli_errors.output_folder, default=QUICKSTART_OUT,
                       help=f"folder for its files (default {QUICKSTART_OUT}, which git "
                       "ignores; results/ changes only through run, all and check)")
    quick.add_argument("--no-video", action="store_true", help="skip the video")
    quick.add_argument("--profile", choices=("lab", "tidy", "stress"), default=QUICKSTART_PROFILE,
                       help=f"the virtual people (default {QUICKSTART_PROFILE}; the experiments "
                       "use lab)")
    return parser


def _print_record(record: RunRecord) -> None:
    if record.skipped:
        log.info(f"{record.name}: complete in {record.folder}, skipped (--force reruns it)")
        return
    log.info(f"{record.name}: {record.tasks_run} tasks run, {record.tasks_cached} from the "
             f"cache, {record.seconds:.1f} s -> {record.folder}")
    if record.outcome is not None:
        for key, value in record.outcome.summary.items():
            log.info(f"  {key}: {value}")
    for difference in record.differences:
        log.warning(f"  note: {difference}")


def _check_arguments(args: argparse.Namespace) -> None:
    """Refuse what the parser's types cannot see, before any work (cli_errors.UsageError)."""
    for name in [args.name] if args.command == "run" else getattr(args, "names", None) or []:
        catalog.get(name)  # a RegistryError naming the known experiments
    if getattr(args, "executor", None) == "ray":
        if not extras.available("distributed"):
            cli_errors.fail(f"--executor ray: {extras.message('distributed')}")
    elif getattr(args, "address", None) is not None:
        cli_errors.fail(f"--address {args.address} is for --executor ray; the executor is "
                        f"{args.executor}")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit status (2 with one ``error:`` line on bad input)."""
    return cli_errors.run(_main, argv,
                          input_errors=(registry.RegistryError, extras.MissingExtraError))


def _main(argv: Sequence[str]) -> int:
    args = build_parser().parse_args(argv)
    if args.command == "list":
        known = {tag for name in catalog.names() for tag in catalog.get(name).tags}
        for tag in args.tag:
            if tag not in known:
                cli_errors.fail(f"--tag {tag}: no experiment has it; tags: "
                                f"{', '.join(sorted(known))}")
        for name in catalog.names(args.tag):
            experiment = catalog.get(name)
            tags = ",".join(sorted(experiment.tags))
            print(f"{name:16s} {experiment.summary}  [{tags}]")
        return 0
    _check_arguments(args)
    if args.command == "quickstart":
        from experiments.quickstart import quickstart

        result = quickstart(args.out, seed=args.seed, video=not args.no_video,
                            profile=args.profile)
        return 0 if result.success else QUICKSTART_TASK_FAILED
    executor = make_executor(args.executor, workers=args.workers, address=args.address)
    progress = not args.no_progress
    try:
        if args.command == "run":
            _print_record(run_experiment(args.name, quick=args.quick, executor=executor,
                                         root=args.out, resume=not args.no_resume,
                                         progress=progress))
            return 0
        if args.command == "all":
            for record in run_all(quick=args.quick, executor=executor, root=args.out,
                                  force=args.force, progress=progress):
                _print_record(record)
            return 0
        from experiments.check import check

        reports = check(args.names or None, root=args.out, executor=executor, progress=progress)
        for report in reports:
            log.info(f"{report.name}: {report.status} ({report.detail})")
            for mismatch in report.mismatches:
                log.info(f"  {mismatch}")
        return 1 if any(r.status == "fail" for r in reports) else 0
    finally:
        executor.close()

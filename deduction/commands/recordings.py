"""What ``python -m deduction`` makes of a researcher's own recording files before deducing.

- **Side files.** ``deduce rec/*.csv`` also matches the ``<stem>.objects.csv`` side files; a
  given file named so whose header is the objects header (``name,...``) is skipped when its
  demonstration ``<stem>.csv`` is given too, and refused naming that file when it is not.
- **Uneven times.** With ``--resample HZ`` a CSV recording may have jittered or uneven sample
  times: it is read with its times (``deduction.io.load_recording_csv``) and interpolated onto
  the uniform grid; the jitter is reported.
- **Unit and convention slips** (``deduction.magnitudes``): refused or warned in one line each.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path

from deduction.commands.arguments import InputError
from deduction.demonstration import Demonstration
from deduction.magnitudes import unit_findings

SIDE_SUFFIX = ".objects.csv"

log = logging.getLogger(__name__)


def is_side_file(path: Path) -> bool:
    """A ``<stem>.objects.csv`` file whose header is the objects layout's (``name,...``)."""
    if not path.name.endswith(SIDE_SUFFIX) or not path.is_file():
        return False
    try:
        with open(path, encoding="utf-8-sig", errors="replace") as handle:
            head = handle.readline()
    except OSError:
        return False
    return head.lstrip(' \t"').startswith("name")


def demonstration_of(side: Path) -> Path:
    """The demonstration file whose side file is ``side``."""
    return side.with_name(side.name[: -len(SIDE_SUFFIX)] + ".csv")


def without_side_files(paths: Sequence[Path]) -> tuple[list[Path], list[Path]]:
    """(demonstration files, skipped side files) of the given paths (module docstring)."""
    given = {path.resolve() for path in paths if path.exists()}
    kept, skipped = [], []
    for path in paths:
        if not is_side_file(path):
            kept.append(path)
        elif demonstration_of(path).resolve() in given:
            skipped.append(path)
        else:
            raise InputError(f"{path}: the objects side file of {demonstration_of(path)}, not a "
                             f"demonstration; give {demonstration_of(path)} (its side file is "
                             "read with it)")
    return kept, skipped


def check_units(demo: Demonstration, source: str, side: str) -> None:
    """Refuse (InputError, the first refusal) or warn (one line each) the likely unit slips
    of one recording as read."""
    refusals, warnings = unit_findings(source, demo.poses, dict(demo.objects), side)
    if refusals:
        raise InputError(refusals[0])
    for warning in warnings:
        log.warning(f"warning: {warning}")

"""Demonstration files as the lab's commands read them: which layout, and their metadata.

``deduction.load_demonstrations`` reads both layouts of ``deduction.io``: ``.npz`` (many
demonstrations and a JSON metadata) and ``.csv`` (one demonstration, no metadata). The
commands (``python -m sim replay``, ``python -m sim.demonstrators stats``) dispatch the
same way through :func:`demonstration_format`, the one place to change when the loader's
own format test (``deduction.io.demonstration_format``) is there.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Literal

from deduction import load_metadata

Format = Literal["npz", "csv"]


def demonstration_format(path: str | os.PathLike[str]) -> Format:
    """``"csv"`` or ``"npz"``: how ``deduction.load_demonstrations`` reads ``path`` (its
    suffix, as the loader decides today)."""
    return "csv" if Path(path).suffix.lower() == ".csv" else "npz"


def file_metadata(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The metadata of a demonstration file: its JSON object (``.npz``), empty for a ``.csv``."""
    if demonstration_format(path) == "csv":
        return {}
    return dict(load_metadata(path) or {})

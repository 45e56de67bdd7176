"""Intention deduction by demonstration for tool-handling tasks (shared/SPEC.md).

Public API::

    from deduction import Demonstration, Segment, Deduction, deduce, generate, dtw_position_error
"""

from deduction.demonstration import BACKGROUND, Demonstration, DemonstrationError, Segment
from deduction.io import (
    DemonstrationFileError,
    load_demonstration_csv,
    load_demonstrations,
    load_metadata,
    save_demonstration_csv,
    save_demonstrations,
)

__all__ = [
    "BACKGROUND",
    "Demonstration",
    "DemonstrationError",
    "DemonstrationFileError",
    "Segment",
    "load_demonstration_csv",
    "load_demonstrations",
    "load_metadata",
    "save_demonstration_csv",
    "save_demonstrations",
]

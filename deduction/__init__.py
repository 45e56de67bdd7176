"""Intention deduction by demonstration for tool-handling tasks (docs/method.md).

Public API::

    from deduction import Demonstration, Segment, Deduction, deduce, generate, dtw_position_error
    from deduction import plan_order, ordered_trajectory  # another order of V*'s events
"""

from deduction.demonstration import (
    BACKGROUND,
    Demonstration,
    DemonstrationError,
    DemonstrationTypeError,
    Segment,
)
from deduction.dtw import dtw_position_error
from deduction.generate import generate
from deduction.intention import Deduction, deduce
from deduction.io import (
    DemonstrationFileError,
    demonstration_format,
    load_demonstration_csv,
    load_demonstrations,
    load_metadata,
    save_demonstration_csv,
    save_demonstrations,
)
from deduction.plan import OrderPlan, plan_order
from deduction.precedence import Match, Precedence
from deduction.reorder import OrderedTrajectory, ordered_trajectory
from deduction.serialization import DeductionFileError, load_deduction, save_deduction

__all__ = [
    "BACKGROUND",
    "Deduction",
    "DeductionFileError",
    "Demonstration",
    "DemonstrationError",
    "DemonstrationFileError",
    "DemonstrationTypeError",
    "Match",
    "OrderPlan",
    "OrderedTrajectory",
    "Precedence",
    "Segment",
    "deduce",
    "demonstration_format",
    "dtw_position_error",
    "generate",
    "load_deduction",
    "load_demonstration_csv",
    "load_demonstrations",
    "load_metadata",
    "ordered_trajectory",
    "plan_order",
    "save_deduction",
    "save_demonstration_csv",
    "save_demonstrations",
]

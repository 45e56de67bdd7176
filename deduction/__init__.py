"""Intention deduction by demonstration for tool-handling tasks (shared/SPEC.md).

Public API::

    from deduction import Demonstration, Segment, Deduction, deduce, generate, dtw_position_error
    from deduction import plan_order, ordered_trajectory  # another order of V*'s events
"""

from deduction.demonstration import BACKGROUND, Demonstration, DemonstrationError, Segment
from deduction.dtw import dtw_position_error
from deduction.generate import OrderedTrajectory, generate, ordered_trajectory
from deduction.intention import Deduction, deduce
from deduction.io import (
    DemonstrationFileError,
    load_demonstration_csv,
    load_demonstrations,
    load_metadata,
    save_demonstration_csv,
    save_demonstrations,
)
from deduction.plan import OrderPlan, plan_order
from deduction.precedence import Match, Precedence

__all__ = [
    "BACKGROUND",
    "Deduction",
    "Demonstration",
    "DemonstrationError",
    "DemonstrationFileError",
    "Match",
    "OrderPlan",
    "OrderedTrajectory",
    "Precedence",
    "Segment",
    "deduce",
    "dtw_position_error",
    "generate",
    "load_demonstration_csv",
    "load_demonstrations",
    "load_metadata",
    "ordered_trajectory",
    "plan_order",
    "save_demonstration_csv",
    "save_demonstrations",
]

"""What a ToolHandling task makes of the physical scores after a command (its ``_assess``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Assessment:
    """What a task makes of the physical scores after one command.

    Attributes
    ----------
    progress : ndarray, shape (P,)
        The observation's ``progress``, each entry in [0, 1].
    potential : dict[str, float]
        Weighted terms whose sum is the shaping potential; the reward of a step is the change
        of each term (``info["reward_terms"]``) plus the success reward.
    success : bool
        Whether the task is done (the episode terminates).
    scores : dict[str, Any]
        JSON-able physical scores (``info["scores"]``).
    """

    progress: np.ndarray
    potential: dict[str, float]
    success: bool
    scores: dict[str, Any]

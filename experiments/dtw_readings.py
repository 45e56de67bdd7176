"""Three readings of one DTW alignment, beside the one the project reports.

The dissertation reports Table 4.4's DTW error in metres without saying how the aligned
distances are summarised. The project uses the mean Euclidean distance along the warping
path (``deduction.dtw_position_error``: the path's accumulated cost over its number of
steps). Two other readings of the same optimal path are common, and Table 4.4 reports them
beside it (``experiments.pouring``):

* ``rms_path``: the root mean square of the distances along the same path;
* ``rms_test``: the root mean square over the test demonstration's samples of each sample's
  distance to what it is aligned with (the mean square over its aligned pairs), so every
  sample of the person counts once however often the path repeats it.

The path is the one of ``deduction.dtw_position_error`` (steps (1,0), (0,1), (1,1), the
diagonal preferred on ties), so ``mean_path`` equals that function's value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from deduction.dtw import warping_path as dtw_path


@dataclass(frozen=True)
class DtwReadings:
    """One alignment's three summaries (m)."""

    mean_path: float
    rms_path: float
    rms_test: float


def warping_path(generated: np.ndarray, test: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The optimal alignment of ``generated`` to ``test``: ``deduction.dtw.warping_path``
    (rows, cols, distances in m), the path of ``deduction.dtw_position_error``."""
    return dtw_path(generated, test, names=("generated", "test"))


def dtw_readings(generated: np.ndarray, test: np.ndarray) -> DtwReadings:
    """The three readings (module docstring) of the alignment of ``generated`` to ``test``."""
    _, cols, distances = warping_path(generated, test)
    squares = np.bincount(cols, distances**2, minlength=len(test))
    counts = np.bincount(cols, minlength=len(test))
    return DtwReadings(float(distances.mean()), float(np.sqrt(np.mean(distances**2))),
                       float(np.sqrt(np.mean(squares / counts))))

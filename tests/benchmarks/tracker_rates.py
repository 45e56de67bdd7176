"""Inputs at a tracker's own rate for the deduction's benchmark (issue 29).

Trackers record at 60-240 Hz (a FASTRAK gives 120 Hz with one sensor), the dissertation's data
and the virtual people at 30 Hz. Two ways to get the same motions at a higher rate:

- **upsampled**: a 30 Hz set resampled with :func:`deduction.recordings.resampled` (positions
  linearly, quaternions by slerp, at ``k / rate``), what ``python -m deduction deduce --rate``
  does to a recording;
- **recorded anew**: the virtual people of ``sim.demonstrators`` recorded by a tracker that
  samples at the higher rate. ``sim.demonstrators.pouring`` records with the module's
  ``FASTRAK`` (30 Hz) and takes no rate, so :func:`recorded_anew` runs it with that tracker
  rate=...)``), the seed kept. The first person's motion is the 30 Hz set's, sampled anew
  (tremor and tracker noise at the new rate); the noise takes more draws at a higher rate,
  so the later people of the set are other people than the 30 Hz set's (lengths differ).
  At 30 Hz the set is the CLI's, sample for sample.

Only the benchmark uses this; ``sim`` is unchanged.
"""

from __future__ import annotations

import dataclasses
import importlib
from pathlib import Path

import numpy as np

FASTRAK_RATE = 30.0  # Hz, the dissertation's tracker (section 4.1)
HIGH_RATES = (60.0, 120.0)  # Hz: a FASTRAK with one sensor gives 120 Hz


def upsampled(demonstrations: list, rate: float) -> list:
    """Every demonstration resampled to ``rate`` Hz (:func:`deduction.recordings.resampled`)."""
    from deduction.recordings import resampled

    return [resampled(demo, rate) for demo in demonstrations]


def recorded_anew(out: Path, rate: float, seed: int, profile: str = "lab", order: str = "same",
                  cups: int = 4, count: int = 8) -> Path:
    """The virtual people's pouring set of ``sim.demonstrators`` (as its CLI's ``pouring
    --cups cups --order order --count count --seed seed --profile profile``) recorded at
    ``rate`` Hz, written to ``out`` (npz). Needs ``sim`` (MuJoCo is not touched)."""
    # the modules, not the functions sim.demonstrators exports under the same names
    pouring_module = importlib.import_module("sim.demonstrators.pouring")
    tracker_module = importlib.import_module("sim.demonstrators.tracker")

    from deduction import save_demonstrations

    tracker = dataclasses.replace(tracker_module.FASTRAK, rate=float(rate))
    saved = pouring_module.FASTRAK, pouring_module.record

    def record(script, rng, tracker_unused=None, tremor=tracker_module.TREMOR, profile=None):
        return tracker_module.record(script, rng, tracker, tremor, profile)

    pouring_module.FASTRAK, pouring_module.record = tracker, record
    try:
        demos = pouring_module.pouring(pouring_module.VESSELS[:cups], order, count,
                                       np.random.default_rng(seed), profile=profile)
    finally:
        pouring_module.FASTRAK, pouring_module.record = saved
    if any(abs(demo.rate - rate) > 1e-9 for demo in demos):
        raise RuntimeError(f"sim.demonstrators recorded at {demos[0].rate} Hz, not {rate} Hz: "
                           "its tracker is no longer the module's FASTRAK")  # fmt: skip
    save_demonstrations(out, demos)
    return out

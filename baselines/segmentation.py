"""Cutting demonstrations into segments: an HMM on object-relative positions and velocity
(``hmmlearn``'s GaussianHMM, after Niekum et al. 2012, who used a BP-AR-HMM), or the
ground-truth labels (the oracle).

A segmentation partitions every sample of a demonstration into consecutive inclusive runs
``(start, end, key)``; runs with the same key are instances of the same step, across
demonstrations.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numpy as np
from hmmlearn.hmm import GaussianHMM

from baselines.frames import environment_frames
from deduction import BACKGROUND, Demonstration

Run = tuple[int, int, str]
VELOCITY_TIME = 0.3  # s: velocity (m/s) times this is a length comparable to the positions
MIN_COVARIANCE = 1e-5  # m^2 (3 mm): floor of the HMM's diagonal covariances
HMM_ITERATIONS = 100
# hmmlearn logs a warning for every EM step that lowers the likelihood by rounding (seen
# here on every fit); the fitted model is kept either way, so only errors are shown.
logging.getLogger("hmmlearn.base").setLevel(logging.ERROR)


def features(demo: Demonstration, names: Sequence[str]) -> np.ndarray:
    """Tool position seen from each named frame, then its velocity, shape (L, 3 J + 3) (m)."""
    frames = environment_frames(demo.objects, names)
    positions = [frame.to_local(demo.poses)[:, :3] for frame in frames]
    velocity = np.gradient(demo.poses[:, :3], axis=0) * demo.rate * VELOCITY_TIME
    return np.hstack([*positions, velocity])


def runs_of(states: np.ndarray, min_samples: int) -> list[Run]:
    """Runs of equal states; a run shorter than ``min_samples`` joins the run before it (the
    first joins the next), then equal neighbours merge."""
    runs: list[list[int]] = []
    first = 0
    for index in range(1, len(states) + 1):
        if index == len(states) or states[index] != states[first]:
            runs.append([first, index - 1, int(states[first])])
            first = index
    while len(runs) > 1:
        short = [i for i, (a, b, _) in enumerate(runs) if b - a + 1 < min_samples]
        if not short:
            break
        i = short[0]
        if i == 0:
            runs[1][0] = runs[0][0]
        else:
            runs[i - 1][1] = runs[i][1]
        del runs[i]
    merged: list[list[int]] = []
    for run in runs:
        if merged and merged[-1][2] == run[2]:
            merged[-1][1] = run[1]
        else:
            merged.append(run)
    return [(a, b, f"state-{s}") for a, b, s in merged]


def hmm_segmentation(demos: Sequence[Demonstration], names: Sequence[str],
                     candidates: Sequence[int], min_samples: int, seed: int
                     ) -> tuple[list[list[Run]], dict[int, float]]:
    """One GaussianHMM over all demonstrations, its number of states chosen by BIC.

    A number of states whose EM degenerates (a state left without samples: hmmlearn divides by
    zero and its parameters turn NaN, in 9 of the 61 lab splits at some candidate) is skipped,
    as a user would skip it, and the BIC chooses among the others.

    Returns
    -------
    runs : list (one per demonstration) of list of (start, end, key)
    bic : dict of number of states to BIC
    """
    data = [features(d, names) for d in demos]
    stacked, lengths = np.concatenate(data), [len(x) for x in data]
    best, scores = None, {}
    for states in candidates:
        if len(stacked) < 4 * states:
            continue
        model = GaussianHMM(states, covariance_type="diag", n_iter=HMM_ITERATIONS,
                            min_covar=MIN_COVARIANCE, random_state=seed)
        with np.errstate(invalid="ignore", divide="ignore"):  # detected just below
            model.fit(stacked, lengths)
        if not all(np.isfinite(a).all() for a in (model.startprob_, model.transmat_,
                                                  model.means_, model.covars_)):
            continue
        scores[states] = float(model.bic(stacked, lengths))
        if best is None or scores[states] < scores[best[0]]:
            best = (states, model)
    if best is None:
        raise ValueError(f"no HMM of {list(candidates)} states could be fitted on "
                         f"{len(stacked)} samples (too few, or every EM degenerated)")
    model = best[1]
    return [runs_of(model.predict(x), min_samples) for x in data], scores


def label_segmentation(demo: Demonstration) -> list[Run]:
    """Ground-truth segments: each labelled run keyed by its label and occurrence
    (``"pour:B#2"``), each move before it keyed ``"move>pour:B#2"``, the last move
    ``"move>end"``.

    Raises
    ------
    ValueError
        The demonstration has no labels.
    """
    if demo.labels is None:
        raise ValueError("the oracle segmentation needs labelled demonstrations")
    labels, runs, seen, first = demo.labels, [], {}, 0
    for index in range(1, demo.length + 1):
        if index == demo.length or labels[index] != labels[first]:
            label = str(labels[first])
            if label:
                seen[label] = seen.get(label, 0) + 1
                key = f"{label}#{seen[label]}"
                if runs and runs[-1][2] == "move":
                    runs[-1] = (runs[-1][0], runs[-1][1], f"move>{key}")
                runs.append((first, index - 1, key))
            else:
                runs.append((first, index - 1, "move"))
            first = index
    if runs[-1][2] == "move":
        runs[-1] = (runs[-1][0], runs[-1][1], "move>end")
    return runs


def label_object(key: str, demo: Demonstration) -> str:
    """The object of an oracle key (``"pour:B#1"`` -> B; background when the environment does
    not list it, as the fixed coffee jars)."""
    obj = key.split("#")[0].partition(":")[2]
    return obj if obj in demo.objects else BACKGROUND

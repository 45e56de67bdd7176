"""Task-parameterized GMM and GMR (Calinon 2016, "A tutorial on task-parameterized movement
learning and retrieval").

Each demonstration is seen from every frame at once (objects, the background, the start
pose); a component has one Gaussian per frame over ``[phase, x, y, z, qw, qx, qy, qz]`` and
one prior. The EM's E-step multiplies the frames' densities (a GMM fitted on stacked
coordinates instead is a strawman: it fails even on same-order data). Reproduction maps each
component's Gaussians into the new frames, multiplies them, and regresses the pose on the
phase with ``gmr`` (Gaussian mixture regression). The number of components is chosen on the
training demonstrations only, by BIC. No maintained Python library has the task-parameterized
EM (pbdlib is not packaged), so it is written here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from gmr import GMM
from scipy.special import logsumexp

from baselines.frames import (
    START,
    Frame,
    continuous_quaternions,
    environment_frames,
    in_hemisphere,
    object_names,
)
from baselines.interface import Generation, Objects
from deduction import BACKGROUND, Demonstration

DIMENSIONS = 8  # phase, position (3), quaternion (4)
# Covariance floor per dimension: phase (1 % of the task), position (3 mm), quaternion
# components (0.01, about 1 degree): keeps components of tight, repeated motions invertible.
REGULARIZATION = np.array([1e-4, 1e-5, 1e-5, 1e-5, 1e-4, 1e-4, 1e-4, 1e-4])
MAX_ITERATIONS = 200
TOLERANCE = 1e-6  # relative change of the mean log-likelihood that ends the EM


@dataclass(frozen=True, eq=False)
class TPGMMModel:
    """A fitted task-parameterized GMM.

    Attributes
    ----------
    frames : tuple of str
        The frame names, in the order of the arrays' first axis.
    priors : ndarray, shape (K,)
    means : ndarray, shape (J, K, 8)
        Per frame and component: phase, then the local pose.
    covariances : ndarray, shape (J, K, 8, 8)
    length : int
        Samples of a reproduction (the training demonstrations' median length).
    rate : float
        Hz.
    reference : ndarray, shape (4,)
        The quaternion hemisphere of the training starts.
    bic : dict of int to float
        BIC of every candidate number of components (the chosen one is ``len(priors)``).
    """

    frames: tuple[str, ...]
    priors: np.ndarray
    means: np.ndarray
    covariances: np.ndarray
    length: int
    rate: float
    reference: np.ndarray
    bic: dict[int, float] = field(default_factory=dict)

    @property
    def components(self) -> int:
        """K."""
        return int(len(self.priors))


def local_data(demos: Sequence[Demonstration], frames: Sequence[str], stride: int,
               reference: np.ndarray) -> np.ndarray:
    """Every demonstration's samples seen from every frame, with their phase in [0, 1].

    Returns
    -------
    ndarray, shape (J, N, 8)
    """
    per_frame: list[list[np.ndarray]] = [[] for _ in frames]
    for demo in demos:
        poses = continuous_quaternions(demo.poses, reference)
        kept = np.unique(np.r_[np.arange(0, demo.length, stride), demo.length - 1])
        phase = kept / (demo.length - 1)
        # the frames of this environment, the start frame from the sign-fixed first pose
        for j, frame in enumerate(environment_frames(demo.objects, frames, poses[0],
                                                     poses[-1])):
            per_frame[j].append(np.column_stack([phase, frame.to_local(poses[kept])]))
    return np.stack([np.concatenate(chunks) for chunks in per_frame])


def _log_densities(data: np.ndarray, means: np.ndarray, covariances: np.ndarray) -> np.ndarray:
    """Sum over frames of log N(x_jn | mu_jk, Sigma_jk), shape (N, K)."""
    frames, points, dims = data.shape
    total = np.zeros((points, means.shape[1]))
    for j in range(frames):
        for k in range(means.shape[1]):
            chol = np.linalg.cholesky(covariances[j, k])
            solved = np.linalg.solve(chol, (data[j] - means[j, k]).T)
            total[:, k] += (-0.5 * np.sum(solved**2, axis=0) - np.log(np.diag(chol)).sum()
                            - 0.5 * dims * np.log(2 * np.pi))
    return total


def _time_based_init(data: np.ndarray, components: int) -> tuple[np.ndarray, ...]:
    """Components on equal phase bins (pbdlib's init_tensorGMM_timeBased)."""
    frames, _, dims = data.shape
    edges = np.linspace(0.0, 1.0, components + 1)
    priors = np.empty(components)
    means = np.empty((frames, components, dims))
    covariances = np.empty((frames, components, dims, dims))
    phase = data[0, :, 0]
    for k in range(components):
        inside = (phase >= edges[k]) & (phase <= edges[k + 1])
        priors[k] = inside.mean()
        for j in range(frames):
            chunk = data[j, inside]
            means[j, k] = chunk.mean(axis=0)
            covariances[j, k] = np.cov(chunk.T) + np.diag(REGULARIZATION)
    return priors / priors.sum(), means, covariances


def fit_em(data: np.ndarray, components: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """The task-parameterized EM on ``data`` (J, N, 8).

    Returns
    -------
    priors (K,), means (J, K, 8), covariances (J, K, 8, 8), log_likelihood (total, nats)
    """
    if data.shape[1] < 2 * components:
        raise ValueError(f"{data.shape[1]} samples are too few for {components} components")
    priors, means, covariances = _time_based_init(data, components)
    previous = -np.inf
    for _ in range(MAX_ITERATIONS):
        joint = _log_densities(data, means, covariances) + np.log(priors)
        norm = logsumexp(joint, axis=1, keepdims=True)
        likelihood = float(norm.sum())
        weights = np.exp(joint - norm)  # (N, K) responsibilities
        mass = weights.sum(axis=0) + 1e-12
        priors = mass / mass.sum()
        for j in range(data.shape[0]):
            means[j] = (weights.T @ data[j]) / mass[:, None]
            for k in range(components):
                centred = data[j] - means[j, k]
                covariances[j, k] = ((weights[:, k, None] * centred).T @ centred / mass[k]
                                     + np.diag(REGULARIZATION))
        if abs(likelihood - previous) <= TOLERANCE * abs(likelihood):
            break
        previous = likelihood
    joint = _log_densities(data, means, covariances) + np.log(priors)
    return priors, means, covariances, float(logsumexp(joint, axis=1).sum())


def bic(log_likelihood: float, components: int, frames: int, points: int) -> float:
    """Bayesian information criterion of a TP-GMM (lower is better)."""
    free = (components - 1) + components * frames * (DIMENSIONS
                                                     + DIMENSIONS * (DIMENSIONS + 1) // 2)
    return -2.0 * log_likelihood + free * np.log(points)


def product_gmm(model: TPGMMModel, frames: Sequence[Frame]) -> GMM:
    """The components' frame Gaussians mapped into ``frames`` and multiplied: a ``gmr.GMM``
    over ``[phase, pose]`` in the world."""
    means, covariances = [], []
    for k in range(model.components):
        precision, weighted = np.zeros((DIMENSIONS, DIMENSIONS)), np.zeros(DIMENSIONS)
        for j, frame in enumerate(frames):
            A = np.eye(DIMENSIONS)
            A[1:, 1:] = frame.A
            b = np.r_[0.0, frame.b]
            mean = A @ model.means[j, k] + b
            inverse = np.linalg.inv(A @ model.covariances[j, k] @ A.T)
            precision += inverse
            weighted += inverse @ mean
        covariance = np.linalg.inv(precision)
        means.append(covariance @ weighted)
        covariances.append(0.5 * (covariance + covariance.T))
    return GMM(model.components, priors=model.priors, means=np.array(means),
               covariances=np.array(covariances))


@dataclass(frozen=True)
class TPGMMMethod:
    """TP-GMM/TP-GMR behind the shared interface.

    Parameters
    ----------
    candidates : tuple of int
        Numbers of components tried; the lowest BIC on the training data wins.
    max_samples : int
        Samples kept per demonstration for the EM (every n-th; the phase keeps the timing).
    """

    name: str = "tp-gmm"
    candidates: tuple[int, ...] = (4, 6, 8, 10, 13, 16, 20)
    max_samples: int = 100

    def fit(self, demos: Sequence[Demonstration]) -> TPGMMModel:
        demos = list(demos)
        frames = (*object_names(demos), BACKGROUND, START)
        reference = np.asarray(demos[0].poses[0, 3:])
        stride = max(1, int(np.ceil(max(d.length for d in demos) / self.max_samples)))
        data = local_data(demos, frames, stride, reference)
        best, scores = None, {}
        for components in self.candidates:
            if data.shape[1] < 2 * components:
                continue
            priors, means, covariances, likelihood = fit_em(data, components)
            scores[components] = bic(likelihood, components, len(frames), data.shape[1])
            if best is None or scores[components] < scores[best[0]]:
                best = (components, priors, means, covariances)
        if best is None:
            raise ValueError(f"{data.shape[1]} training samples are too few for any of "
                             f"{self.candidates} components")
        _, priors, means, covariances = best
        return TPGMMModel(frames, priors, means, covariances,
                          int(np.median([d.length for d in demos])), demos[0].rate,
                          reference, scores)

    def generate(self, model: TPGMMModel, objects: Objects, start: np.ndarray,
                 end: np.ndarray) -> Generation:
        start = in_hemisphere(np.asarray(start, dtype=np.float64), model.reference)
        frames = environment_frames(objects, model.frames, start, end)
        phase = np.linspace(0.0, 1.0, model.length)[:, None]
        poses = product_gmm(model, frames).predict(np.array([0]), phase)
        return Generation(poses, model.rate)

"""A slow, obviously-correct reference of the deduction, written straight from docs/method.md.

Plain Python and numpy, no numba, no pruning, nothing shared between candidates: every delicate
candidate ``(n, l, s)`` runs its own similar-function recursion against every training
demonstration, every move error is a direct sample-by-sample Hermite evaluation, and the optimum
is a plain dynamic program over all states (eqs. 3.15/3.16) or, for tiny inputs, a brute-force
enumeration of every motion index. The exactness tests compare ``deduction.deduce`` with it.

Readings of docs/method.md where it leaves room (the fast path must read it the same way):

1. ``m = ceil(min_duration * rate - 1e-9)``: the 1e-9 absorbs float noise of the product
   (``1.1 * 50`` is ``55.00000000000001``, which a bare ceil makes 56). Tenths of a second at
   10 or 30 Hz multiply exactly, so both readings agree there.
2. The flip of a transformed training demonstration compares its first quaternion with the
   first quaternion of the whole validating demonstration ``V[0]`` (not the candidate's first).
3. The start/end velocity of a one-sample delicate motion is zero (reachable only with m = 1).
4. Move samples include the fixed ends: the first move covers ``0..n_1-1`` with ``C(0) = V[0]``,
   the last ``l_N+1..L-1`` with ``C(L-1) = V[L-1]``; both ends contribute 0 to the error.
5. Events: the gap between consecutive segments ``a, b`` is ``b.start - a.end - 1`` samples;
   segments merge when they act on the same object and the gap is ``< m``.
6. DTW: "the number of its steps" is the number of aligned pairs on the path (cells), so two
   one-sample trajectories give their distance. Backtracking from the last cell prefers the
   diagonal, then ``(i-1, j)`` (a step in ``a``), then ``(i, j-1)``.
7. Generation uses ``V*`` in metres after the whole of preprocessing step 1 (continuity, then the
   flip against demonstration 0), pieces transformed without any further flip, piece velocities
   ``D'[1] - D'[0]`` and ``D'[-1] - D'[-2]`` of the transformed piece (metres per sample), the
   start and end poses as given, and every output quaternion renormalised. A ``background``
   object missing from the new environment is at ``(0, 0, 0, 0)``.
8. ``validating_index`` is the first index of the smallest score (exact comparison).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from deduction import BACKGROUND, Demonstration, Segment

WINDOW = 4  # predecessors rho-4 .. rho-1, eq. 3.18 (speeds 1/2 to 2 times the training motion)
_CEIL_SLACK = 1e-9  # samples, reading 1 of the module docstring

State = tuple[int, int, int]  # (n, l, s): inclusive sample range and object index


# ----------------------------------------------------------------------------- preprocessing
def continuous_quaternions(poses: np.ndarray) -> np.ndarray:
    """Flip ``q[t]`` when ``q[t] . q[t-1] < 0`` (against the already-flipped ``q[t-1]``), (L, 7)."""
    fixed = np.array(poses, dtype=np.float64, copy=True)
    for t in range(1, len(fixed)):
        if float(fixed[t, 3:] @ fixed[t - 1, 3:]) < 0.0:
            fixed[t, 3:] = -fixed[t, 3:]
    return fixed


def aligned_to(poses: np.ndarray, quaternion: np.ndarray) -> np.ndarray:
    """``poses`` with all quaternions negated when the first has ``. quaternion < 0``."""
    if float(poses[0, 3:] @ quaternion) < 0.0:
        poses = poses.copy()
        poses[:, 3:] = -poses[:, 3:]
    return poses


def position_scale(positions: Sequence[np.ndarray]) -> float:
    """``sigma = sqrt(mean |p - p_mean|^2 / 3)`` over all samples of the (L_r, 3) arrays, metres."""
    stacked = np.concatenate([np.asarray(p, dtype=np.float64) for p in positions])
    mean = stacked.mean(axis=0)
    return math.sqrt(float(np.mean(np.sum((stacked - mean) ** 2, axis=1) / 3.0)))


def min_samples(min_duration: float, rate: float) -> int:
    """``m = ceil(min_duration * rate)`` samples, the shortest delicate motion."""
    return max(1, math.ceil(min_duration * rate - _CEIL_SLACK))


@dataclass(frozen=True)
class Prepared:
    """Demonstrations after the preprocessing of docs/method.md.

    ``metres[r]`` (L_r, 7): continuity-fixed and aligned poses in metres; ``scaled[r]`` the same
    with positions divided by ``sigma``; ``objects_metres`` / ``objects_scaled`` (R, S, 4):
    object poses ``x, y, z, yaw`` per demonstration in index order ``object_names``.
    """

    metres: tuple[np.ndarray, ...]
    scaled: tuple[np.ndarray, ...]
    objects_metres: np.ndarray
    objects_scaled: np.ndarray
    object_names: tuple[str, ...]
    sigma: float
    m: int
    rate: float


def prepare(
    demos: Sequence[Demonstration], min_duration: float = 0.3, background: bool = True
) -> Prepared:
    """The preprocessing (docs/method.md) of ``demos`` (steps 1-3 and the background object)."""
    if len(demos) < 2:
        raise ValueError(f"the deduction needs at least two demonstrations; got {len(demos)}")
    names = demos[0].object_names
    if background and BACKGROUND not in names:
        names = names + (BACKGROUND,)
    m = min_samples(min_duration, demos[0].rate)
    for index, demo in enumerate(demos):
        if demo.length < m:
            raise ValueError(f"demonstration {index} has {demo.length} samples, fewer than m={m}")
    fixed = [continuous_quaternions(demo.poses) for demo in demos]
    metres = tuple(aligned_to(poses, fixed[0][0, 3:]) for poses in fixed)
    sigma = position_scale([poses[:, :3] for poses in metres])
    scaled = tuple(np.concatenate([p[:, :3] / sigma, p[:, 3:]], axis=1) for p in metres)
    for index, demo in enumerate(demos):
        missing = [n for n in names if n not in demo.objects and n != BACKGROUND]
        if missing:
            raise ValueError(f"demonstration {index} has no object {missing[0]!r}")
    rest = (0.0, 0.0, 0.0, 0.0)  # the background object's pose (docs/method.md, Data)
    objects = np.array([[demo.objects.get(name, rest) for name in names] for demo in demos])
    objects_scaled = objects.copy()
    objects_scaled[:, :, :3] /= sigma
    return Prepared(metres, scaled, objects, objects_scaled, names, sigma, m, demos[0].rate)


# ----------------------------------------------------------------------------- transform
def yaw_quaternion(delta: float) -> np.ndarray:
    """``qz(delta) = (cos delta/2, 0, 0, sin delta/2)``, shape (4,)."""
    return np.array([math.cos(delta / 2.0), 0.0, 0.0, math.sin(delta / 2.0)])


def quaternion_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a (x) b`` of scalar-first quaternions; a (4,), b (..., 4) -> (..., 4)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = np.moveaxis(np.asarray(b, dtype=np.float64), -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


def transform(poses: np.ndarray, source: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Move (L, 7) ``poses`` rigidly with an object from ``source`` to ``target`` (x, y, z, yaw)."""
    delta = float(target[3] - source[3])
    c, s = math.cos(delta), math.sin(delta)
    rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    moved = np.empty_like(poses, dtype=np.float64)
    moved[:, :3] = (poses[:, :3] - source[:3]) @ rotation.T + target[:3]
    moved[:, 3:] = quaternion_product(yaw_quaternion(delta), poses[:, 3:])
    return moved


def training_in(prepared: Prepared, training: int, validating: int, obj: int) -> np.ndarray:
    """Scaled training demonstration moved by object ``obj`` into the validating environment."""
    moved = transform(
        prepared.scaled[training],
        prepared.objects_scaled[training, obj],
        prepared.objects_scaled[validating, obj],
    )
    return aligned_to(moved, prepared.scaled[validating][0, 3:])


# ----------------------------------------------------------------------------- similar function
def resample(poses: np.ndarray) -> np.ndarray:
    """``P[2k] = T[k]``, ``P[2k+1] = (T[k] + T[k+1]) / 2``; (L, 7) -> (2L-1, 7)."""
    resampled = np.empty((2 * len(poses) - 1, poses.shape[1]))
    resampled[0::2] = poses
    resampled[1::2] = (poses[:-1] + poses[1:]) / 2.0
    return resampled


@dataclass(frozen=True)
class Match:
    """The similar function's answer for one training demonstration: ``E_sim``, the path's ends."""

    error: float
    path: tuple[int, ...]
    start_pose: np.ndarray  # (7,) P[rho_1]
    start_velocity: np.ndarray  # (7,) P[rho_2] - P[rho_1], per sample of V
    end_pose: np.ndarray  # (7,) P[rho_lambda]
    end_velocity: np.ndarray  # (7,) P[rho_lambda] - P[rho_lambda-1]


def match(resampled: np.ndarray, candidate: np.ndarray) -> Match:
    """The DTW-like recursion of eq. 3.18: (lambda, 7) ``candidate`` on (rho, 7) ``resampled``."""
    steps, count = len(candidate), len(resampled)
    cost = np.sum((resampled[None, :, :] - candidate[:, None, :]) ** 2, axis=2)  # (lambda, rho)
    table = np.full((steps, count), np.inf)
    predecessor = np.full((steps, count), -1)
    table[0] = cost[0]
    rho = np.arange(count)
    padded = np.full(WINDOW + count, np.inf)  # padded[WINDOW + iota] = H(iota, step - 1)
    for step in range(1, steps):
        # min over iota = rho-4 .. rho-1 of H(iota, step-1); iota tried from the smallest, and
        # only a strictly smaller value replaces the best: ties go to the smallest iota
        padded[WINDOW:] = table[step - 1]
        best, best_iota = padded[:count], rho - WINDOW
        for back in range(WINDOW - 1, 0, -1):
            earlier = padded[WINDOW - back : WINDOW - back + count]  # H(rho - back, step - 1)
            smaller = earlier < best
            best = np.where(smaller, earlier, best)
            best_iota = np.where(smaller, rho - back, best_iota)
        table[step] = cost[step] + best
        predecessor[step] = np.where(rho > 0, best_iota, -1)
    last = int(np.argmin(table[-1]))
    error = float(table[-1, last])
    zero = np.zeros(resampled.shape[1])
    if not np.isfinite(error):
        return Match(math.inf, (), zero, zero, zero, zero)
    path = [last]
    for step in range(steps - 1, 0, -1):
        path.append(int(predecessor[step, path[-1]]))
    path.reverse()
    poses = resampled[path]
    start_velocity = poses[1] - poses[0] if steps > 1 else zero
    end_velocity = poses[-1] - poses[-2] if steps > 1 else zero
    return Match(error, tuple(path), poses[0], start_velocity, poses[-1], end_velocity)


@dataclass(frozen=True)
class Knot:
    """An end of a Hermite curve: sample ``time``, pose and velocity, (7,) or (R-1, 7)."""

    time: int
    poses: np.ndarray  # (..., 7), scaled units
    velocities: np.ndarray  # (..., 7), scaled units per sample


@dataclass(frozen=True)
class Delicate:
    """One delicate candidate ``(n, l, s)`` of V: ``E_D`` and the path ends per training (rows)."""

    error: float
    start: Knot  # at sample n: P[rho_1], P[rho_2] - P[rho_1], shape (R-1, 7)
    end: Knot  # at sample l: P[rho_lambda], P[rho_lambda] - P[rho_lambda-1], shape (R-1, 7)


def delicate_table(prepared: Prepared, validating: int) -> dict[State, Delicate]:
    """Every delicate candidate ``(n, l, s)`` of V, each matched on its own (no shared tables)."""
    trainings = [i for i in range(len(prepared.scaled)) if i != validating]
    length = len(prepared.scaled[validating])
    table: dict[State, Delicate] = {}
    for obj in range(len(prepared.object_names)):
        resampled = [resample(training_in(prepared, i, validating, obj)) for i in trainings]
        for start in range(length):
            for end in range(start + prepared.m - 1, length):
                candidate = prepared.scaled[validating][start : end + 1]
                found = [match(p, candidate) for p in resampled]
                table[(start, end, obj)] = Delicate(
                    max(f.error for f in found),
                    Knot(
                        start,
                        np.array([f.start_pose for f in found]),
                        np.array([f.start_velocity for f in found]),
                    ),
                    Knot(
                        end,
                        np.array([f.end_pose for f in found]),
                        np.array([f.end_velocity for f in found]),
                    ),
                )
    return table


# ----------------------------------------------------------------------------- moves
def hermite(times: np.ndarray, start: Knot, end: Knot) -> np.ndarray:
    """Cubic Hermite curve at sample ``times`` (k,) between two knots; (..., 7) -> (..., k, 7)."""
    h = end.time - start.time
    tau = ((np.asarray(times, dtype=np.float64) - start.time) / h)[:, None]
    p0, v0, p1, v1 = (
        np.asarray(x, dtype=np.float64)[..., None, :]
        for x in (start.poses, start.velocities, end.poses, end.velocities)
    )
    return (
        (2 * tau**3 - 3 * tau**2 + 1) * p0
        + (tau**3 - 2 * tau**2 + tau) * h * v0
        + (-2 * tau**3 + 3 * tau**2) * p1
        + (tau**3 - tau**2) * h * v1
    )


def move_error(validating: np.ndarray, first: int, last: int, start: Knot, end: Knot) -> np.ndarray:
    """``E_M = max_i sum_{t=first..last} |V[t] - C_i(t)|^2``, knots (..., R-1, 7) -> (...).

    Leading knot axes are a batch of moves (0-d for one move); empty moves give 0.
    """
    batch = np.broadcast_shapes(start.poses.shape, end.poses.shape)[:-2]
    if last < first:
        return np.zeros(batch)
    times = np.arange(first, last + 1)
    curves = hermite(times, start, end)  # (..., R-1, k, 7)
    return np.max(np.sum((validating[times] - curves) ** 2, axis=(-2, -1)), axis=-1)


def _rest(validating: np.ndarray, time: int, shape: tuple[int, ...]) -> Knot:
    pose = np.broadcast_to(validating[time], shape)
    return Knot(time, pose, np.zeros(shape))


def first_move_error(validating: np.ndarray, nxt: Delicate) -> float:
    """Move over samples ``0..n-1`` from ``(V[0], 0)`` at sample 0 to the start of ``nxt``."""
    rest = _rest(validating, 0, nxt.start.poses.shape)
    return float(move_error(validating, 0, nxt.start.time - 1, rest, nxt.start))


def between_move_error(validating: np.ndarray, previous: Delicate, nxt: Delicate) -> float:
    """Move over samples ``l_a+1..n_b-1`` from the end of ``previous`` to the start of ``nxt``."""
    first, last = previous.end.time + 1, nxt.start.time - 1
    return float(move_error(validating, first, last, previous.end, nxt.start))


def last_move_error(validating: np.ndarray, previous: Delicate) -> float:
    """Move over samples ``l+1..L-1`` from the end of ``previous`` to ``(V[L-1], 0)``."""
    rest = _rest(validating, len(validating) - 1, previous.end.poses.shape)
    last = len(validating) - 1
    return float(move_error(validating, previous.end.time + 1, last, previous.end, rest))


# ----------------------------------------------------------------------------- objective
def _check_motion_index(motion_index: Sequence[State], length: int, m: int, objects: int) -> None:
    if not motion_index:
        raise ValueError("a motion index needs at least one delicate motion")
    previous_end = -1
    for j, (start, end, obj) in enumerate(motion_index):
        if not (previous_end < start and end - start + 1 >= m and end < length):
            raise ValueError(
                f"delicate motion {j} = {(start, end, obj)} is not valid after end {previous_end} "
                f"(m={m}, L={length})"
            )
        if not 0 <= obj < objects:
            raise ValueError(f"delicate motion {j} names object index {obj} of {objects}")
        previous_end = end


def objective(
    prepared: Prepared,
    validating: int,
    motion_index: Sequence[State],
    table: Mapping[State, Delicate] | None = None,
) -> float:
    """``E(MI) = sum_j E_D(d_j) + sum_{j=1}^{N+1} E_M(move j)`` for any valid motion index of V."""
    v_poses = prepared.scaled[validating]
    _check_motion_index(motion_index, len(v_poses), prepared.m, len(prepared.object_names))
    table = delicate_table(prepared, validating) if table is None else table
    pieces = [table[tuple(state)] for state in motion_index]  # type: ignore[index]
    total = sum(piece.error for piece in pieces)
    total += first_move_error(v_poses, pieces[0])
    for previous, nxt in itertools.pairwise(pieces):
        total += between_move_error(v_poses, previous, nxt)
    return float(total + last_move_error(v_poses, pieces[-1]))


def optimum(
    prepared: Prepared, validating: int, table: Mapping[State, Delicate] | None = None
) -> tuple[float, tuple[State, ...]]:
    """``E*(V)`` and a minimiser by the plain dynamic program of eqs. 3.15/3.16 over all states.

    Each state tries every predecessor ending before it; the predecessors that end at the same
    sample are evaluated together (their moves cover the same samples), nothing else is shared.
    """
    v_poses = prepared.scaled[validating]
    table = delicate_table(prepared, validating) if table is None else table
    states = sorted(table)  # by start: every predecessor (end < start) comes first
    ending = {e: [s for s in states if s[1] == e] for e in range(len(v_poses))}
    ends = {  # the end knots of all states ending at sample e, stacked: (K, R-1, 7)
        e: Knot(
            e,
            np.stack([table[s].end.poses for s in group]),
            np.stack([table[s].end.velocities for s in group]),
        )
        for e, group in ending.items()
        if group
    }
    best: dict[State, tuple[float, State | None]] = {}
    for state in states:
        piece = table[state]
        value, link = first_move_error(v_poses, piece), None
        for end, knots in ((e, k) for e, k in ends.items() if e < state[0]):
            moves = move_error(v_poses, end + 1, state[0] - 1, knots, piece.start)  # (K,)
            totals = np.array([best[s][0] for s in ending[end]]) + moves
            k = int(np.argmin(totals))
            if totals[k] < value:
                value, link = float(totals[k]), ending[end][k]
        best[state] = (value + piece.error, link)
    finals = {s: best[s][0] + last_move_error(v_poses, table[s]) for s in states}
    last = min(states, key=lambda s: finals[s])
    chain: list[State] = [last]
    while (link := best[chain[-1]][1]) is not None:
        chain.append(link)
    return finals[last], tuple(reversed(chain))


def motion_indices(
    length: int, m: int, objects: int, first: int = 0
) -> Iterator[tuple[State, ...]]:
    """Every motion index of a length-``length`` trajectory using samples ``first..``."""
    for start in range(first, length):
        for end in range(start + m - 1, length):
            for obj in range(objects):
                yield ((start, end, obj),)
                for rest in motion_indices(length, m, objects, end + 1):
                    yield ((start, end, obj),) + rest


def brute_force(
    prepared: Prepared, validating: int, table: Mapping[State, Delicate] | None = None
) -> float:
    """``E*(V)`` as the minimum of ``objective`` over every motion index (tiny inputs only)."""
    table = delicate_table(prepared, validating) if table is None else table
    length = len(prepared.scaled[validating])
    return min(
        objective(prepared, validating, mi, table)
        for mi in motion_indices(length, prepared.m, len(prepared.object_names))
    )


# ----------------------------------------------------------------------------- answer
def events(segments: Sequence[Segment], m: int) -> tuple[Segment, ...]:
    """Merge runs of segments on one object whose gaps ``start - previous end - 1`` are < ``m``."""
    merged: list[Segment] = []
    for segment in segments:
        if merged and merged[-1].obj == segment.obj and segment.start - merged[-1].end - 1 < m:
            merged[-1] = Segment(merged[-1].start, segment.end, segment.obj)
        else:
            merged.append(segment)
    return tuple(merged)


@dataclass(frozen=True)
class ReferenceDeduction:
    """The reference answer: ``optima[v] = E*(V)``, a minimiser per V, and ``MI**``."""

    prepared: Prepared
    tables: tuple[dict[State, Delicate], ...]  # every delicate candidate per V
    optima: tuple[float, ...]
    minimisers: tuple[tuple[State, ...], ...]
    scores: tuple[float, ...]
    validating_index: int
    segments: tuple[Segment, ...]
    events: tuple[Segment, ...]


def deduce(
    demos: Sequence[Demonstration], min_duration: float = 0.3, background: bool = True
) -> ReferenceDeduction:
    """The deduction of docs/method.md by the plain dynamic program, each demonstration once V."""
    prepared = prepare(demos, min_duration, background)
    tables = tuple(delicate_table(prepared, v) for v in range(len(demos)))
    optima, minimisers = zip(*(optimum(prepared, v, t) for v, t in enumerate(tables)), strict=True)
    scores = tuple(e / len(prepared.scaled[v]) for v, e in enumerate(optima))
    chosen = scores.index(min(scores))
    names = prepared.object_names
    segments = tuple(Segment(start, end, names[s]) for start, end, s in minimisers[chosen])
    merged = events(segments, prepared.m)
    return ReferenceDeduction(
        prepared, tables, optima, minimisers, scores, chosen, segments, merged
    )


# ----------------------------------------------------------------------------- generation
def generate(
    prepared: Prepared,
    validating: int,
    segments: Sequence[Segment],
    objects: Mapping[str, Sequence[float]],
    start: np.ndarray,
    end: np.ndarray,
) -> np.ndarray:
    """Generation for a new environment ``objects`` (name -> x, y, z, yaw); (L_V*, 7) in metres."""
    poses = prepared.metres[validating]
    length = len(poses)
    out = np.empty((length, 7))
    previous = Knot(0, np.asarray(start, dtype=np.float64), np.zeros(7))
    first_sample = 0
    for segment in segments:
        obj = prepared.object_names.index(segment.obj)
        if segment.obj in objects:
            target = np.asarray(objects[segment.obj], dtype=np.float64)
        elif segment.obj == BACKGROUND:
            target = np.zeros(4)
        else:
            raise ValueError(f"the new environment has no object {segment.obj!r}")
        source = prepared.objects_metres[validating, obj]
        piece = transform(poses[segment.start : segment.end + 1], source, target)
        still = len(piece) == 1
        entry = Knot(segment.start, piece[0], np.zeros(7) if still else piece[1] - piece[0])
        times = np.arange(first_sample, segment.start)
        out[times] = hermite(times, previous, entry)
        out[segment.start : segment.end + 1] = piece
        previous = Knot(segment.end, piece[-1], np.zeros(7) if still else piece[-1] - piece[-2])
        first_sample = segment.end + 1
    times = np.arange(first_sample, length)
    out[times] = hermite(times, previous, Knot(length - 1, np.asarray(end, float), np.zeros(7)))
    out[:, 3:] /= np.linalg.norm(out[:, 3:], axis=1, keepdims=True)
    return out


# ----------------------------------------------------------------------------- DTW error
def dtw_position_error(a: np.ndarray, b: np.ndarray) -> float:
    """Classic DTW of the positions (first 3 columns, metres) per aligned pair of the path."""
    a, b = np.asarray(a, dtype=np.float64)[:, :3], np.asarray(b, dtype=np.float64)[:, :3]
    rows, cols = len(a), len(b)
    total = np.full((rows + 1, cols + 1), np.inf)
    total[0, 0] = 0.0
    for i in range(1, rows + 1):
        for j in range(1, cols + 1):
            local = float(np.linalg.norm(a[i - 1] - b[j - 1]))
            total[i, j] = local + min(total[i - 1, j - 1], total[i - 1, j], total[i, j - 1])
    i, j, cells = rows, cols, 1
    while (i, j) != (1, 1):
        options = [(i - 1, j - 1), (i - 1, j), (i, j - 1)]  # preference order on ties
        i, j = min(options, key=lambda cell: total[cell])
        cells += 1
    return float(total[rows, cols] / cells)

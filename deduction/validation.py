"""The optimum for one validating demonstration: tables, then the dynamic program.

The search runs twice. First over short candidates only (at most ``1.5 m`` samples) that start
at multiples of ``m``: its optimum is a valid motion index, so its error bounds
``E*(V)`` from above (when it has none, neither has the full search: a candidate of ``m``
samples at sample 0 is among them). From 90 Hz on (``COARSE_FROM_FACTOR``) the search at the
coarse rate gives a motion index instead (:mod:`deduction.coarse`), and the first search runs
over the start samples near its delicate motions (all lengths): the lesser of the two errors
bounds ``E*(V)``, 1.02-1.05 times ``E*`` on the 120 Hz sets tried where the short candidates
gave 1.53-1.59. Then over all
candidates with that bound: no candidate whose own ``E_D`` exceeds the bound can be part of the
optimum (every term of ``E`` is non-negative), so the similar function's passes stop there and
the program ignores everything that cannot come in under it. The second result is the exact
optimum.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from deduction.coarse import (
    coarse_factor,
    decimated,
    mapped_segments,
    motion_index_error,
    polish_limits,
)
from deduction.distances import rows_read, squared_distances_into
from deduction.keys import end_keys_rows, key_poses_rows, shared_ends_rows, start_keys_rows
from deduction.moves import gram_tables
from deduction.preprocess import Prepared
from deduction.search import FROM_START, NO_PREDECESSOR, dynamic_program, last_totals
from deduction.similar import similar_rows
from deduction.transform import training_in_environment

COARSE_LENGTH = 1.5  # first pass: candidates of at most ceil(1.5 m) samples
COARSE_STRIDE = 1  # first pass: candidates starting at multiples of this times m only
BOUND_MARGIN = 1e-7  # relative slack on the first pass's bound: rounding never prunes E*
COARSE_FROM_FACTOR = 3  # the coarse-rate bound from k = 3 (90 Hz) on: at 60 Hz its search (the
# 30 Hz problem, ~0.5 s) cost more than its tighter bound saved (5.45 s against 6.29 s CPU for
# three 60 Hz validations of the rates benchmark); at 120 Hz it saved a fifth (18.9 s, 23.6 s)


def _no_step() -> None:
    pass


@dataclass(frozen=True)
class ValidationResult:
    """The optimum for one validating demonstration."""

    total_error: float  # E*(V), in scaled units
    segments: tuple[tuple[int, int, int], ...]  # (n, l, s), inclusive samples, object index


@dataclass(frozen=True, eq=False)
class SimilarTables:
    """The similar function of every (training demonstration, object, candidate), by rows.

    The candidates of object ``s`` and start sample ``n`` are one row (:func:`similar_rows`):
    ``row_offsets[s, n] .. row_offsets[s, n + 1] - 1``, the first with end sample
    ``row_start[s, n]``, the next ones one sample longer each; rows are stored object major,
    start sample minor (``row_offsets[s, L] = row_offsets[s + 1, 0]``). ``paths`` (R', S,
    L_P max, 7) the resampled moved training trajectories; ``row_offsets`` (S, L + 1) and
    ``row_start`` (S, L) int64; ``delicate`` (C,) ``E_D`` (``inf``: no candidate); ``first,
    second, before_last, last`` (R', C) int32 path indices.
    """

    paths: np.ndarray
    row_offsets: np.ndarray
    row_start: np.ndarray
    delicate: np.ndarray
    first: np.ndarray
    second: np.ndarray
    before_last: np.ndarray
    last: np.ndarray

    def index(self, s: int, n: int, l: int) -> int:
        """The candidate ``(n, l)`` of object ``s`` (it must lie in its row)."""
        return int(self.row_offsets[s, n] + l - self.row_start[s, n])

    def dense_delicate(self) -> np.ndarray:
        """``E_D`` as a dense table (S, L, L), ``inf`` where there is no candidate."""
        n_objects, length = self.row_start.shape
        out = np.full((n_objects, length, length), np.inf)
        for s in range(n_objects):
            for n in range(length):
                lo, hi = self.row_offsets[s, n], self.row_offsets[s, n + 1]
                start = self.row_start[s, n]
                out[s, n, start : start + hi - lo] = self.delicate[lo:hi]
        return out


COST_MEMORY_BYTES = 1 << 28  # squared distances of all objects kept up to this (256 MiB: R = 8,
# S = 5 at 30 Hz, L ~ 600); longer inputs compute one object's at a time, in each pass (0.2 GB
# an object at 60 Hz, 0.8 GB at 120 Hz), which costs 0.1-0.5 s a validation there


@dataclass(frozen=True, eq=False)
class TrainingPaths:
    """The training demonstrations as the validating one's similar function sees them.

    Computed once per validating demonstration and read by both passes. ``paths`` (R', S,
    L_P max, 7): every training demonstration moved by every object into ``V``'s environment
    and resampled (docs/method.md); ``lengths`` (R',) their ``L_P = 2 L_T - 1``; ``cost`` (S, R',
    L, L_P max): ``|P[ρ] - V[t]|²``, or None when that would take more than
    ``COST_MEMORY_BYTES`` (``8 · R' · S · L · 2L`` bytes: 0.2 GB at R = 8, S = 5, L = 600): then
    :meth:`cost_for` computes one object's table when it is read, into ``scratch`` (R', L,
    L_P max), one table reused for every object and pass: its padding is never read, and a
    fresh table each time took up to ten times as long (first-touch page faults: 0.77 s
    against 0.06 s for R' = 7 at 120 Hz on this machine).
    """

    paths: np.ndarray
    lengths: np.ndarray
    cost: np.ndarray | None
    validating: np.ndarray
    scratch: np.ndarray | None = None

    @classmethod
    def of(
        cls, prepared: Prepared, index: int, memory: int = COST_MEMORY_BYTES
    ) -> TrainingPaths:
        """The paths (and, within ``memory`` bytes, the squared distances) for the validating
        demonstration ``index``."""
        validating = prepared.scaled_poses[index]
        training = [r for r in range(len(prepared.scaled_poses)) if r != index]
        lengths = np.array([2 * len(prepared.scaled_poses[r]) - 1 for r in training], np.int64)
        n_objects, longest = len(prepared.names), int(lengths.max())
        paths = np.zeros((len(training), n_objects, longest, 7))
        for s in range(n_objects):
            for i, r in enumerate(training):
                path = training_in_environment(
                    prepared.scaled_poses[r],
                    prepared.scaled_objects[r, s],
                    prepared.scaled_objects[index, s],
                    validating[0, 3:],
                )
                paths[i, s, : len(path)] = path
        if 8 * n_objects * len(training) * len(validating) * longest <= memory:
            cost = np.zeros((n_objects, len(training), len(validating), longest))
            for s in range(n_objects):
                _costs_into(paths[:, s], lengths, validating, cost[s])
            return cls(paths, lengths, cost, validating)
        scratch = np.empty((len(training), len(validating), longest))
        return cls(paths, lengths, None, validating, scratch)

    def cost_for(self, s: int, rows: np.ndarray | None = None) -> np.ndarray:
        """``|P[ρ] - V[t]|²`` of object ``s``, shape (R', L, L_P max); without the stored
        tables it is ``scratch``, valid until the next call (past ``L_P`` its rows hold
        anything), and only the samples where ``rows`` (L,) is True are computed when given
        (the others hold anything: the passes that read only those must be the caller's)."""
        if self.cost is not None:
            return self.cost[s]
        if rows is None:
            _costs_into(self.paths[:, s], self.lengths, self.validating, self.scratch)
            return self.scratch
        edges = np.flatnonzero(np.diff(np.concatenate([[0], rows.astype(np.int8), [0]])))
        for a, b in zip(edges[::2], edges[1::2], strict=True):  # each run of samples
            _costs_into(self.paths[:, s], self.lengths, self.validating[a:b], self.scratch[:, a:b])
        return self.scratch


def _costs_into(paths: np.ndarray, lengths: np.ndarray, validating: np.ndarray,
                out: np.ndarray) -> None:  # fmt: skip
    """``out[i] = |P_i[ρ] - V[t]|²`` for every training path ``paths[i]`` (R', L_P max, 7) up to
    its length (the padding of ``out`` untouched)."""
    for i in range(len(paths)):
        squared_distances_into(paths[i, : lengths[i]], validating, out[i])


def similar_for(
    prepared: Prepared,
    index: int,
    max_samples: int,
    bound: float,
    stride: int = 1,
    step: Callable[[], None] | None = None,
    training: TrainingPaths | None = None,
    limit: np.ndarray | None = None,
) -> SimilarTables:
    """Tables of the validating demonstration ``index`` against every other one.

    Per object, the passes of all training demonstrations advance together: a candidate one of
    them cannot follow within ``bound`` ends them all (``E_D`` is their maximum). ``stride > 1``
    computes only candidates starting at multiples of it (a coarse pass: its optimum is still a
    motion index, so its error bounds ``E*(V)``). ``limit`` (S, L), when given, replaces both:
    the candidates ``(n, l)`` of object ``s`` with ``l < limit[s, n]`` (:func:`similar_rows`).
    ``step`` is called
    after each object; ``training`` is computed when not given. Memory: ``delicate`` 8 bytes and
    the four path indices 16 bytes per training demonstration for each candidate computed.
    """
    if training is None:
        training = TrainingPaths.of(prepared, index)
    n_objects, length = training.paths.shape[1], len(training.validating)
    m = prepared.min_samples
    row_offsets = np.zeros((n_objects, length + 1), np.int64)
    parts = []
    total = 0
    if limit is None:
        every = np.minimum(np.arange(length) + max_samples, length).astype(np.int64)
        every[np.arange(length) % stride != 0] = 0
        limit = np.broadcast_to(every, (n_objects, length))
    for s in range(n_objects):
        if limit[s].any():
            rows = rows_read(limit[s], int(training.lengths.min()))  # the costs its passes read
            offsets, *part = similar_rows(training.cost_for(s, rows), training.lengths, m, bound,
                                          limit[s].copy())  # fmt: skip
        else:  # nothing to search on this object: no table of it
            offsets, *part = _no_rows(length, training.lengths.shape[0])
        row_offsets[s] = offsets + total
        total += int(offsets[-1])
        parts.append(part)
        if step is not None:
            step()
    row_start = np.broadcast_to(np.arange(length, dtype=np.int64) + m - 1, (n_objects, length))
    delicate = np.concatenate([part[0] for part in parts])
    first, second, before_last, last = (
        np.concatenate([part[j] for part in parts], axis=1) for j in range(1, 5)
    )
    return SimilarTables(training.paths, row_offsets, np.ascontiguousarray(row_start), delicate,
                         first, second, before_last, last)  # fmt: skip


def _no_rows(length: int, n_paths: int) -> tuple[np.ndarray, ...]:
    """What :func:`similar_rows` returns for no candidate."""
    index = np.empty((n_paths, 0), np.int32)
    return np.zeros(length + 1, np.int64), np.empty(0), index, index, index, index


@dataclass(frozen=True, eq=False)
class MoveTables:
    """The move table of one validating demonstration's length (:mod:`deduction.moves`):
    ``gram`` (L, 4, 4) ``G(h)``. The moves' moments are not tabulated: the dynamic program
    keeps one column of them (``O(L)`` memory)."""

    gram: np.ndarray  # (L, 4, 4)

    @classmethod
    def of(cls, validating: np.ndarray) -> MoveTables:
        """Tabulate for ``validating``, shape (L, 7) in scaled coordinates."""
        return cls(gram_tables(len(validating)))


def solve(
    validating: np.ndarray,
    tables: SimilarTables,
    min_samples: int,
    bound: float,
    moves: MoveTables | None = None,
) -> ValidationResult | None:
    """The least-error motion index below ``bound``, or None when there is none.

    ``moves`` are the validating demonstration's move tables, computed when not given.
    """
    delicate, rows = tables.delicate, tables.row_offsets
    start_of, start_sample, start_object, start_candidate, start_offsets = start_keys_rows(
        tables.first, tables.second, delicate, rows
    )
    end_of, end_sample, end_object, end_candidate, end_offsets = end_keys_rows(
        tables.before_last, tables.last, delicate, rows, tables.row_start
    )
    start_pose, start_velocity = key_poses_rows(
        tables.paths, tables.first, tables.second, start_object, start_candidate, True
    )
    end_pose, end_velocity = key_poses_rows(
        tables.paths, tables.before_last, tables.last, end_object, end_candidate, False
    )
    start_ends, shared_pose, shared_velocity = shared_ends_rows(
        tables.first, tables.second, start_object, start_sample, start_candidate, start_pose,
        start_velocity,
    )  # fmt: skip
    moves = MoveTables.of(validating) if moves is None else moves
    gram = moves.gram
    accumulated, best_start, predecessor = dynamic_program(
        validating, delicate, rows, start_of, start_offsets, start_pose, start_velocity,
        start_ends, shared_pose, shared_velocity, end_of, end_sample, end_offsets, end_pose,
        end_velocity,
        gram, min_samples, bound,
    )  # fmt: skip
    totals = last_totals(validating, end_sample, end_pose, end_velocity, gram, accumulated,
                         bound)
    if totals.size == 0 or not np.isfinite(totals.min()) or totals.min() > bound:
        return None
    end = int(np.argmin(totals))
    segments = []
    while True:
        n, l, s = int(best_start[end]), int(end_sample[end]), int(end_object[end])
        segments.append((n, l, s))
        end = int(predecessor[start_of[tables.index(s, n, l)]])
        if end in (FROM_START, NO_PREDECESSOR):
            break
    return ValidationResult(float(totals.min()), tuple(reversed(segments)))


def coarse_pass(min_samples: int) -> tuple[int, int]:
    """Longest candidate and stride of start samples of the first pass, in samples."""
    return math.ceil(COARSE_LENGTH * min_samples), COARSE_STRIDE * min_samples


def coarse_rate_solution(
    prepared: Prepared, index: int, training: TrainingPaths
) -> tuple[tuple[tuple[int, int, int], ...], float] | None:
    """The optimum at the coarse rate mapped to this rate and its exact error here
    (:mod:`deduction.coarse`), an upper bound of ``E*(V)``; None at 30 Hz and below, or when the
    coarse search finds no motion index or the mapped one is none."""
    factor = coarse_factor(prepared.rate)
    if factor < 2:
        return None
    try:
        result = validate(decimated(prepared, factor), index)
    except ValueError:  # the coarse demonstrations admit no motion index: no bound from them
        return None
    segments = mapped_segments(result.segments, factor, len(prepared.scaled_poses[index]),
                               prepared.min_samples)
    error = motion_index_error(prepared, index, segments, training.paths, training.lengths)
    return (segments, error) if np.isfinite(error) else None


def coarse_rate_error(prepared: Prepared, index: int, training: TrainingPaths) -> float:
    """The error of :func:`coarse_rate_solution`, ``inf`` without one."""
    solution = coarse_rate_solution(prepared, index, training)
    return np.inf if solution is None else solution[1]


def polished_error(
    prepared: Prepared,
    index: int,
    segments: tuple[tuple[int, int, int], ...],
    bound: float,
    step: Callable[[], None],
    training: TrainingPaths,
    moves: MoveTables,
) -> float:
    """The least error of a motion index whose delicate motions start near those of
    ``segments`` (:func:`deduction.coarse.polish_limits`, ``k`` samples around them), searched
    below ``bound``: an upper bound of ``E*(V)`` (``inf`` when none is below ``bound``)."""
    validating = prepared.scaled_poses[index]
    limit = polish_limits(segments, len(validating), coarse_factor(prepared.rate),
                          len(prepared.names))  # fmt: skip
    near = similar_for(prepared, index, len(validating), bound, 1, step, training, limit)
    result = solve(validating, near, prepared.min_samples, bound, moves)
    return np.inf if result is None else result.total_error


def steps_per_validation(n_objects: int) -> int:
    """How often :func:`validate` calls its ``step``: per object and pass, and per search."""
    return 2 * n_objects + 2


def validate(
    prepared: Prepared, index: int, step: Callable[[], None] | None = None
) -> ValidationResult:
    """``E*(V)`` and its minimiser for the demonstration ``index`` as ``V``.

    ``step`` (optional) is called :func:`steps_per_validation` times as the work proceeds.

    Raises
    ------
    ValueError
        When no motion index has a finite error (no candidate every training demonstration can
        follow: they are all much shorter than ``V``).
    """
    validating = prepared.scaled_poses[index]
    m = prepared.min_samples
    moves = MoveTables.of(validating)
    training = TrainingPaths.of(prepared, index)
    tick = step if step is not None else _no_step
    coarse = None
    if coarse_factor(prepared.rate) >= COARSE_FROM_FACTOR:
        coarse = coarse_rate_solution(prepared, index, training)
    if coarse is None:
        coarse_length, stride = coarse_pass(m)
        short = similar_for(prepared, index, coarse_length, np.inf, stride, tick, training)
        first = solve(validating, short, m, np.inf, moves)
        del short
        upper = np.inf if first is None else first.total_error
    else:  # the coarse rate's optimum, then the fine search near it (instead of the short pass)
        segments, upper = coarse
        upper = min(upper, polished_error(prepared, index, segments,
                                          upper * (1 + BOUND_MARGIN) + 1e-12, tick, training,
                                          moves))  # fmt: skip
    tick()
    bound = upper * (1 + BOUND_MARGIN) + 1e-12
    full = similar_for(prepared, index, len(validating), bound, 1, tick, training)
    result = solve(validating, full, m, bound, moves)
    tick()
    if result is None:
        raise ValueError(
            f"demonstration {index}: no motion index has a finite error (no delicate candidate "
            "can be followed by every training demonstration)"
        )
    return result

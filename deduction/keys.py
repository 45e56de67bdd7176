"""Grouping delicate candidates by what their move motions see of them.

A move into the candidate ``(n, l, s)`` sees, of every training demonstration ``i``, only the
start pose and start velocity of the generated delicate motion, i.e. the first two path indices
``(ρ_1, ρ_2)``; a move out of it only ``(ρ_{λ-1}, ρ_λ)``. Candidates with the same start sample,
object and start indices for every ``i`` share a *start key*; with the same end sample, object
and end indices an *end key*. The dynamic program keeps one best predecessor per start key and
one best accumulated error per end key: exact, and far fewer than candidates.

The candidates are those of :class:`deduction.validation.SimilarTables`, by rows (one row per
object and start sample, the end sample growing by one along it): the ``*_rows`` functions take
its row offsets and index every candidate by its place ``c`` in the rows. The functions without
the suffix take dense tables ``[.., s, n, l]`` (tests and small inputs) and call them.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True, inline="always")
def _same_indices(a: np.ndarray, b: np.ndarray, c0: int, c1: int) -> bool:
    for i in range(a.shape[0]):
        if a[i, c0] != a[i, c1] or b[i, c0] != b[i, c1]:
            return False
    return True


@njit(cache=True, nogil=True)
def start_keys_rows(a: np.ndarray, b: np.ndarray, delicate: np.ndarray, row_offsets: np.ndarray):
    """Number the start keys, start sample major, object minor.

    Parameters
    ----------
    a, b : ndarray of int32, shape (R', C)
        ``ρ_1, ρ_2`` per training demonstration and candidate.
    delicate : ndarray, shape (C,)
        ``E_D``; candidates with an infinite error get no key.
    row_offsets : ndarray of int64, shape (S, L + 1)
        The candidates of object ``s`` and start sample ``n`` are ``row_offsets[s, n] ..
        row_offsets[s, n + 1] - 1``.

    Returns
    -------
    key_of : ndarray of int64, shape (C,)
        Start key of every candidate, -1 for none.
    key_sample, key_object, key_candidate : ndarray of int64, shape (K,)
        The start sample and object of each key, and one candidate with it (its first).
    offsets : ndarray of int64, shape (L + 1,)
        Keys of start sample ``n`` are ``offsets[n] .. offsets[n + 1] - 1``.
    """
    n_objects, length = row_offsets.shape[0], row_offsets.shape[1] - 1
    n_candidates = delicate.shape[0]
    key_of = np.full(n_candidates, -1, np.int64)
    sample = np.empty(n_candidates, np.int64)
    obj = np.empty_like(sample)
    other = np.empty_like(sample)
    offsets = np.zeros(length + 1, np.int64)
    count = 0
    for x in range(length):
        offsets[x] = count
        for s in range(n_objects):
            begin = count
            for c in range(row_offsets[s, x], row_offsets[s, x + 1]):
                if not np.isfinite(delicate[c]):
                    continue
                found = -1
                for key in range(begin, count):
                    if _same_indices(a, b, other[key], c):
                        found = key
                        break
                if found < 0:
                    found = count
                    sample[count], obj[count], other[count] = x, s, c
                    count += 1
                key_of[c] = found
    offsets[length] = count
    return key_of, sample[:count].copy(), obj[:count].copy(), other[:count].copy(), offsets


@njit(cache=True, nogil=True)
def end_keys_rows(
    a: np.ndarray, b: np.ndarray, delicate: np.ndarray, row_offsets: np.ndarray,
    row_start: np.ndarray,
):  # fmt: skip
    """Number the end keys by equal ``(a, b) = (ρ_{λ-1}, ρ_λ)`` for every ``i``: end sample
    ``l`` major, object, then start sample of first appearance (the numbering of
    :func:`start_keys_rows` on the transposed tables), found in the rows' own order (``l``
    innermost; the transposed order costs a cache miss a candidate). Each (object, end sample)
    group lists its keys in order of appearance, which is the order of ``n`` in both
    traversals. ``row_start`` (S, L) is the end sample of each row's first candidate.

    Returns ``key_of`` (C,), ``key_sample`` (the end sample), ``key_object``,
    ``key_candidate`` (the first candidate with the key) and ``offsets`` by end sample.
    """
    n_objects, length = row_offsets.shape[0], row_offsets.shape[1] - 1
    n_candidates = delicate.shape[0]
    key_of = np.full(n_candidates, -1, np.int64)
    start = np.empty(n_candidates, np.int64)  # provisional keys: a candidate with it,
    following = np.empty(n_candidates, np.int64)  # the next key of its group (-1: the last)
    head = np.full((n_objects, length), -1, np.int64)
    tail = np.full((n_objects, length), -1, np.int64)
    count = 0
    for s in range(n_objects):
        for n in range(length):
            lo = row_offsets[s, n]
            for c in range(lo, row_offsets[s, n + 1]):
                if not np.isfinite(delicate[c]):
                    continue
                l = row_start[s, n] + c - lo
                found = head[s, l]
                while found >= 0 and not _same_indices(a, b, start[found], c):
                    found = following[found]
                if found < 0:
                    found = count
                    start[count], following[count] = c, -1
                    if tail[s, l] < 0:
                        head[s, l] = count
                    else:
                        following[tail[s, l]] = count
                    tail[s, l] = count
                    count += 1
                key_of[c] = found
    final = np.empty(count, np.int64)
    sample = np.empty(count, np.int64)
    obj = np.empty(count, np.int64)
    other = np.empty(count, np.int64)
    offsets = np.zeros(length + 1, np.int64)
    number = 0
    for l in range(length):
        offsets[l] = number
        for s in range(n_objects):
            key = head[s, l]
            while key >= 0:
                final[key] = number
                sample[number], obj[number], other[number] = l, s, start[key]
                number += 1
                key = following[key]
    offsets[length] = number
    for c in range(n_candidates):
        if key_of[c] >= 0:
            key_of[c] = final[key_of[c]]
    return key_of, sample, obj, other, offsets


@njit(cache=True, nogil=True)
def key_poses_rows(paths, index_a, index_b, objects, candidates, at_second):
    """Pose and velocity of every key for every training demonstration, shapes (K, R', 7).

    For start keys (``at_second=True``): pose ``P[ρ_1]``, velocity ``P[ρ_2] - P[ρ_1]``; for end
    keys: pose ``P[ρ_λ]``, velocity ``P[ρ_λ] - P[ρ_{λ-1}]`` (pass ``index_a = before_last``,
    ``index_b = last``), read at each key's ``candidates`` (R', C tables) on path ``objects``.
    One gather (numpy's fancy indexing took 7 % of a 4-cup search).
    """
    n_keys, n_training = objects.shape[0], paths.shape[0]
    pose = np.empty((n_keys, n_training, 7))
    velocity = np.empty((n_keys, n_training, 7))
    for key in range(n_keys):
        s, c = objects[key], candidates[key]
        for i in range(n_training):
            a, b = index_a[i, c], index_b[i, c]
            for k in range(7):
                pose_a, pose_b = paths[i, s, a, k], paths[i, s, b, k]
                pose[key, i, k] = pose_a if at_second else pose_b
                velocity[key, i, k] = pose_b - pose_a
    return pose, velocity


@njit(cache=True, nogil=True)
def shared_ends_rows(first, second, key_object, key_sample, key_candidate, pose, velocity):
    """Ids of the start keys' per-demonstration ends, shared within a start sample.

    Two start keys of the same sample and object whose path indices ``(ρ_1, ρ_2)`` agree for
    training demonstration ``i`` have the same start pose and velocity for ``i`` (they differ
    in another demonstration), so what a move computes from them alone is the same for both.
    Ids are numbered in order of first appearance, key major. One pass over the keys (numpy's
    unique of codes took 5 % of a 4-cup search): the keys of one (start sample, object) are
    consecutive, so an end is looked up among the ids of its key's group and demonstration.

    Parameters
    ----------
    first, second : ndarray of int32, shape (R', C)
        ``ρ_1, ρ_2`` per training demonstration and candidate.
    key_object, key_sample, key_candidate : ndarray of int64, shape (K,)
        The object, start sample and one candidate of every start key
        (:func:`start_keys_rows`).
    pose, velocity : ndarray, shape (K, R', 7)
        Start pose and velocity per key (:func:`key_poses_rows`).

    Returns
    -------
    ends : ndarray of int64, shape (K, R')
        The id of every key's end for every demonstration.
    shared_pose, shared_velocity : ndarray, shape (U, 7)
        Pose and velocity of every id.
    """
    n_keys, n_training = key_sample.shape[0], first.shape[0]
    ends = np.empty((n_keys, n_training), np.int64)
    row = np.empty(n_keys * n_training, np.int64)  # per id: key · R' + i of its first key
    pair_first = np.empty(n_keys * n_training, np.int64)
    pair_second = np.empty(n_keys * n_training, np.int64)
    largest, size = 0, 0  # the most keys of one group
    for key in range(n_keys):
        same = key > 0 and key_sample[key] == key_sample[key - 1] and (
            key_object[key] == key_object[key - 1])
        size = size + 1 if same else 1
        largest = max(largest, size)
    members = np.empty((n_training, max(largest, 1)), np.int64)  # the group's ids, per i
    counts = np.zeros(n_training, np.int64)
    count = 0
    for key in range(n_keys):
        s, n, c = key_object[key], key_sample[key], key_candidate[key]
        if key > 0 and (n != key_sample[key - 1] or s != key_object[key - 1]):
            if (n, s) < (key_sample[key - 1], key_object[key - 1]):
                raise ValueError("start keys must be numbered start sample major, object minor")
            counts[:] = 0
        for i in range(n_training):
            a, b = np.int64(first[i, c]), np.int64(second[i, c])
            found = -1
            for j in range(counts[i]):
                u = members[i, j]
                if pair_first[u] == a and pair_second[u] == b:
                    found = u
                    break
            if found < 0:
                found = count
                pair_first[count], pair_second[count] = a, b
                row[count] = key * n_training + i
                members[i, counts[i]] = count
                counts[i] += 1
                count += 1
            ends[key, i] = found
    shared_pose = np.empty((count, 7))
    shared_velocity = np.empty((count, 7))
    for u in range(count):
        key, i = row[u] // n_training, row[u] % n_training
        for k in range(7):
            shared_pose[u, k] = pose[key, i, k]
            shared_velocity[u, k] = velocity[key, i, k]
    return ends, shared_pose, shared_velocity


def _dense_rows(delicate: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Dense tables (S, L, L) as rows: every ``(s, n)`` one row of all ``L`` end samples, so
    candidate ``c = (s L + n) L + l``. Returns ``row_offsets``, ``row_start`` and the flat
    ``delicate``."""
    n_objects, length = delicate.shape[0], delicate.shape[1]
    offsets = (np.arange(n_objects)[:, None] * length + np.arange(length + 1)) * length
    return (offsets.astype(np.int64), np.zeros((n_objects, length), np.int64),
            np.ascontiguousarray(delicate.reshape(-1)))  # fmt: skip


def _flat(index: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(index.reshape(index.shape[0], -1))


def _candidates(shape: tuple[int, ...], s: np.ndarray, n: np.ndarray, l: np.ndarray):
    return (np.asarray(s, np.int64) * shape[-2] + n) * shape[-1] + l


def start_keys(first: np.ndarray, second: np.ndarray, delicate: np.ndarray):
    """:func:`start_keys_rows` on dense tables ``first, second`` (R', S, L, L) and
    ``delicate`` (S, L, L): returns ``key_of`` (S, L, L), ``key_sample``, ``key_object``,
    ``key_end`` (the end sample of one candidate with the key) and ``offsets``."""
    offsets, _, flat = _dense_rows(delicate)
    key_of, sample, obj, candidate, key_offsets = start_keys_rows(
        _flat(first), _flat(second), flat, offsets)
    return key_of.reshape(delicate.shape), sample, obj, candidate % delicate.shape[2], key_offsets


def end_keys(before_last: np.ndarray, last: np.ndarray, delicate: np.ndarray):
    """:func:`end_keys_rows` on dense tables (as :func:`start_keys`): returns ``key_of`` (S, L,
    L) indexed ``[s, n, l]``, ``key_sample`` (the end sample), ``key_object``, ``key_start``
    (the start sample of one candidate with the key) and ``offsets`` by end sample."""
    offsets, row_start, flat = _dense_rows(delicate)
    key_of, sample, obj, candidate, key_offsets = end_keys_rows(
        _flat(before_last), _flat(last), flat, offsets, row_start)
    length = delicate.shape[2]
    return key_of.reshape(delicate.shape), sample, obj, (candidate // length) % length, key_offsets


def key_poses(paths, index_a, index_b, objects, starts, ends, at_second):
    """:func:`key_poses_rows` on dense index tables (R', S, L, L), each key named by its
    object, start and end sample."""
    candidates = _candidates(index_a.shape, objects, starts, ends)
    return key_poses_rows(paths, _flat(index_a), _flat(index_b), np.asarray(objects, np.int64),
                          candidates, at_second)  # fmt: skip


def shared_ends(first, second, key_object, key_sample, key_end, pose, velocity):
    """:func:`shared_ends_rows` on dense index tables (R', S, L, L), each key named by its
    object, start sample and the end sample of one candidate."""
    candidates = _candidates(first.shape, key_object, key_sample, key_end)
    return shared_ends_rows(_flat(first), _flat(second), np.asarray(key_object, np.int64),
                            np.asarray(key_sample, np.int64), candidates, pose, velocity)

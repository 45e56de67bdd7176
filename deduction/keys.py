"""Grouping delicate candidates by what their move motions see of them.

A move into the candidate ``(n, l, s)`` sees, of every training demonstration ``i``, only the
start pose and start velocity of the generated delicate motion, i.e. the first two path indices
``(ρ_1, ρ_2)``; a move out of it only ``(ρ_{λ-1}, ρ_λ)``. Candidates with the same start sample,
object and start indices for every ``i`` share a *start key*; with the same end sample, object
and end indices an *end key*. The dynamic program keeps one best predecessor per start key and
one best accumulated error per end key: exact, and far fewer than candidates.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _same_indices(a: np.ndarray, b: np.ndarray, s: int, x: int, y0: int, y1: int) -> bool:
    for i in range(a.shape[0]):
        if a[i, s, x, y0] != a[i, s, x, y1] or b[i, s, x, y0] != b[i, s, x, y1]:
            return False
    return True


@njit(cache=True, nogil=True)
def _number_keys(a: np.ndarray, b: np.ndarray, delicate: np.ndarray):
    """Keys of candidates ``[s, x, y]`` by equal ``(a, b)`` for every ``i``, ``x`` major."""
    n_objects, length = delicate.shape[0], delicate.shape[1]
    key_of = np.full((n_objects, length, length), -1, np.int64)
    sample = np.empty(n_objects * length * length, np.int64)
    obj = np.empty_like(sample)
    other = np.empty_like(sample)
    offsets = np.zeros(length + 1, np.int64)
    count = 0
    for x in range(length):
        offsets[x] = count
        for s in range(n_objects):
            begin = count
            for y in range(length):
                if not np.isfinite(delicate[s, x, y]):
                    continue
                found = -1
                for key in range(begin, count):
                    if _same_indices(a, b, s, x, other[key], y):
                        found = key
                        break
                if found < 0:
                    found = count
                    sample[count], obj[count], other[count] = x, s, y
                    count += 1
                key_of[s, x, y] = found
    offsets[length] = count
    return key_of, sample[:count].copy(), obj[:count].copy(), other[:count].copy(), offsets


@njit(cache=True, nogil=True)
def _same_end_indices(a: np.ndarray, b: np.ndarray, s: int, l: int, n0: int, n1: int) -> bool:
    for i in range(a.shape[0]):
        if a[i, s, n0, l] != a[i, s, n1, l] or b[i, s, n0, l] != b[i, s, n1, l]:
            return False
    return True


@njit(cache=True, nogil=True)
def _number_end_keys(a: np.ndarray, b: np.ndarray, delicate: np.ndarray):
    """Keys of candidates ``[s, n, l]`` by equal ``(a, b)`` for every ``i``, numbered end
    sample ``l`` major, object, then start sample of first appearance: the numbering of
    :func:`_number_keys` on the transposed tables, found in the tables' own memory order
    (``l`` innermost; the transposed order costs a cache miss a candidate, 14 % of a
    validation at L = 600). Each (object, end sample) group lists its keys in order of
    appearance, which is the order of ``n`` in both traversals."""
    n_objects, length = delicate.shape[0], delicate.shape[1]
    key_of = np.full((n_objects, length, length), -1, np.int64)
    capacity = n_objects * length * length
    start = np.empty(capacity, np.int64)  # provisional keys: a candidate's start sample,
    following = np.empty(capacity, np.int64)  # the next key of its group (-1: the last)
    head = np.full((n_objects, length), -1, np.int64)
    tail = np.full((n_objects, length), -1, np.int64)
    count = 0
    for s in range(n_objects):
        for n in range(length):
            for l in range(length):
                if not np.isfinite(delicate[s, n, l]):
                    continue
                found = head[s, l]
                while found >= 0 and not _same_end_indices(a, b, s, l, start[found], n):
                    found = following[found]
                if found < 0:
                    found = count
                    start[count], following[count] = n, -1
                    if tail[s, l] < 0:
                        head[s, l] = count
                    else:
                        following[tail[s, l]] = count
                    tail[s, l] = count
                    count += 1
                key_of[s, n, l] = found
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
    for s in range(n_objects):
        for n in range(length):
            for l in range(length):
                if key_of[s, n, l] >= 0:
                    key_of[s, n, l] = final[key_of[s, n, l]]
    return key_of, sample, obj, other, offsets


def start_keys(first: np.ndarray, second: np.ndarray, delicate: np.ndarray):
    """Number the start keys, start sample major, object minor.

    Parameters
    ----------
    first, second : ndarray of int32, shape (R', S, L, L)
        ``ρ_1, ρ_2`` per training demonstration, object and candidate ``(n, l)``.
    delicate : ndarray, shape (S, L, L)
        ``E_D``; candidates with an infinite error get no key.

    Returns
    -------
    key_of : ndarray of int64, shape (S, L, L)
        Start key of every candidate ``[s, n, l]``, -1 for none.
    key_sample, key_object, key_end : ndarray of int64, shape (K,)
        The start sample and object of each key, and the end sample of one candidate with it.
    offsets : ndarray of int64, shape (L + 1,)
        Keys of start sample ``n`` are ``offsets[n] .. offsets[n + 1] - 1``.
    """
    return _number_keys(first, second, delicate)


def end_keys(before_last: np.ndarray, last: np.ndarray, delicate: np.ndarray):
    """Number the end keys, end sample major, object minor (as :func:`start_keys`).

    Returns ``key_of`` (S, L, L) indexed ``[s, n, l]``, ``key_sample`` (the end sample),
    ``key_object``, ``key_start`` (the start sample of one candidate with the key) and
    ``offsets`` by end sample.
    """
    return _number_end_keys(before_last, last, delicate)


def key_poses(
    paths: np.ndarray,
    index_a: np.ndarray,
    index_b: np.ndarray,
    objects: np.ndarray,
    starts: np.ndarray,
    ends: np.ndarray,
    at_second: bool,
) -> tuple[np.ndarray, np.ndarray]:
    """Pose and velocity of every key for every training demonstration.

    For start keys (``at_second=True``): pose ``P[ρ_1]``, velocity ``P[ρ_2] - P[ρ_1]``; for end
    keys: pose ``P[ρ_λ]``, velocity ``P[ρ_λ] - P[ρ_{λ-1}]`` (pass ``index_a = before_last``,
    ``index_b = last``). Shapes (K, R', 7).
    """
    return _key_poses(paths, index_a, index_b, objects, starts, ends, at_second)


@njit(cache=True, nogil=True)
def _key_poses(paths, index_a, index_b, objects, starts, ends, at_second):
    """:func:`key_poses` as one gather (numpy's fancy indexing took 7 % of a 4-cup search)."""
    n_keys, n_training = objects.shape[0], paths.shape[0]
    pose = np.empty((n_keys, n_training, 7))
    velocity = np.empty((n_keys, n_training, 7))
    for key in range(n_keys):
        s, x, y = objects[key], starts[key], ends[key]
        for i in range(n_training):
            a, b = index_a[i, s, x, y], index_b[i, s, x, y]
            for k in range(7):
                pose_a, pose_b = paths[i, s, a, k], paths[i, s, b, k]
                pose[key, i, k] = pose_a if at_second else pose_b
                velocity[key, i, k] = pose_b - pose_a
    return pose, velocity


def shared_ends(
    first: np.ndarray,
    second: np.ndarray,
    key_object: np.ndarray,
    key_sample: np.ndarray,
    key_end: np.ndarray,
    pose: np.ndarray,
    velocity: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Ids of the start keys' per-demonstration ends, shared within a start sample.

    Two start keys of the same sample and object whose path indices ``(ρ_1, ρ_2)`` agree for
    training demonstration ``i`` have the same start pose and velocity for ``i`` (they differ
    in another demonstration), so what a move computes from them alone is the same for both.
    Ids are numbered in order of first appearance, key major.

    Parameters
    ----------
    first, second : ndarray of int32, shape (R', S, L, L)
        ``ρ_1, ρ_2`` per training demonstration, object and candidate.
    key_object, key_sample, key_end : ndarray of int64, shape (K,)
        The object, start sample and the end sample of one candidate of every start key
        (:func:`start_keys`).
    pose, velocity : ndarray, shape (K, R', 7)
        Start pose and velocity per key (:func:`key_poses`).

    Returns
    -------
    ends : ndarray of int64, shape (K, R')
        The id of every key's end for every demonstration.
    shared_pose, shared_velocity : ndarray, shape (U, 7)
        Pose and velocity of every id.
    """
    return _shared_ends(first, second, key_object, key_sample, key_end, pose, velocity)


@njit(cache=True, nogil=True)
def _shared_ends(first, second, key_object, key_sample, key_end, pose, velocity):
    """:func:`shared_ends` in one pass over the keys (numpy's unique of codes took 5 % of a
    4-cup search): the keys of one (start sample, object) are consecutive, so an end is
    looked up among the ids of its key's group and demonstration only."""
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
        s, n, l = key_object[key], key_sample[key], key_end[key]
        if key > 0 and (n != key_sample[key - 1] or s != key_object[key - 1]):
            if (n, s) < (key_sample[key - 1], key_object[key - 1]):
                raise ValueError("start keys must be numbered start sample major, object minor")
            counts[:] = 0
        for i in range(n_training):
            a, b = np.int64(first[i, s, n, l]), np.int64(second[i, s, n, l])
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

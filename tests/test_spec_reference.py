"""The slow reference (docs/method.md) itself: hand-computed tiny cases, brute force vs DP."""

from __future__ import annotations

import functools
import itertools
import math

import demo_factory as factory
import numpy as np
import pytest
import spec_reference as ref

from deduction import BACKGROUND, Demonstration, Segment


def _x_poses(xs: list[float]) -> np.ndarray:
    """(len, 7) vectors that differ only in x (the similar function never needs unit q)."""
    poses = np.zeros((len(xs), 7))
    poses[:, 0] = xs
    return poses


def _identity_poses(positions: np.ndarray) -> np.ndarray:
    return np.concatenate([positions, np.tile([1.0, 0, 0, 0], (len(positions), 1))], axis=1)


def _rotation_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


# ----------------------------------------------------------------------------- similar function
def test_resample_inserts_midpoints() -> None:
    resampled = ref.resample(_x_poses([0.0, 2.0, 6.0]))
    np.testing.assert_array_equal(resampled[:, 0], [0.0, 1.0, 2.0, 4.0, 6.0])


def test_match_hand_computed_best_path() -> None:
    # P x = 0..4; H(., 1) = [1, 0, 1, 4, 9]; H(., 2) = [inf, 5, 1, 0, 1] -> rho = 3 via 1.
    found = ref.match(ref.resample(_x_poses([0.0, 2.0, 4.0])), _x_poses([1.0, 3.0]))
    assert found.error == 0.0
    assert found.path == (1, 3)
    assert (found.start_pose[0], found.start_velocity[0]) == (1.0, 2.0)
    assert (found.end_pose[0], found.end_velocity[0]) == (3.0, 2.0)


def test_match_window_reaches_four_back_and_final_tie_takes_smallest_index() -> None:
    # P x = 0..6, D = [0, 5]: H(4, 2) = 1 + H(0, 1) = 1 and H(5, 2) = 0 + H(1, 1) = 1: tie -> 4.
    found = ref.match(_x_poses([0, 1, 2, 3, 4, 5, 6]), _x_poses([0.0, 5.0]))
    assert found.error == 1.0
    assert found.path == (0, 4)


def test_match_window_does_not_reach_five_back() -> None:
    # D = [0, 6] on P x = 0..6: rho = 6 may only look back to rho = 2 (cost 4 there).
    found = ref.match(_x_poses([0, 1, 2, 3, 4, 5, 6]), _x_poses([0.0, 6.0]))
    assert found.error == 2.0  # rho = 5 from 1: 1 + 1; rho = 4 from 0: 4 + 0
    assert found.path == (1, 5)


def test_match_predecessor_tie_takes_smallest_index() -> None:
    # P x = [2, 2, 0], D = [2, 0]: H(2, 2) = 0 + min(H(0, 1), H(1, 1)) = 0 + 0 -> iota = 0.
    found = ref.match(_x_poses([2.0, 2.0, 0.0]), _x_poses([2.0, 0.0]))
    assert found.error == 0.0
    assert found.path == (0, 2)


def test_match_candidate_longer_than_any_path_is_infinite() -> None:
    assert math.isinf(ref.match(_x_poses([0.0, 1.0]), _x_poses([0.0, 1.0, 2.0])).error)


@pytest.mark.parametrize("seed", range(6))
def test_match_equals_enumeration_of_every_path(seed: int) -> None:
    rng = np.random.default_rng(seed)
    resampled = rng.normal(size=(int(rng.integers(5, 10)), 7))
    candidate = rng.normal(size=(int(rng.integers(2, 5)), 7))
    best = math.inf
    for path in itertools.product(range(len(resampled)), repeat=len(candidate)):
        if all(1 <= b - a <= ref.WINDOW for a, b in itertools.pairwise(path)):
            best = min(best, float(np.sum((resampled[list(path)] - candidate) ** 2)))
    found = ref.match(resampled, candidate)
    assert found.error == pytest.approx(best, rel=1e-12)
    assert float(np.sum((resampled[list(found.path)] - candidate) ** 2)) == pytest.approx(
        found.error, rel=1e-12
    )


# ----------------------------------------------------------------------------- Hermite and moves
def test_hermite_hits_ends_with_their_velocities_and_midpoint() -> None:
    rng = np.random.default_rng(0)
    p0, v0, p1, v1 = rng.normal(size=(4, 7))
    t0, t1, eps = 2.0, 7.0, 1e-6
    times = np.array([t0, t0 + eps, t1 - eps, t1, 4.5])
    curve = ref.hermite(times, ref.Knot(t0, p0, v0), ref.Knot(t1, p1, v1))
    np.testing.assert_allclose(curve[0], p0, atol=1e-12)
    np.testing.assert_allclose(curve[3], p1, atol=1e-12)
    np.testing.assert_allclose((curve[1] - curve[0]) / eps, v0, atol=1e-4)
    np.testing.assert_allclose((curve[3] - curve[2]) / eps, v1, atol=1e-4)
    np.testing.assert_allclose(curve[4], (p0 + p1) / 2 + (t1 - t0) * (v0 - v1) / 8, atol=1e-12)


def test_move_error_hand_computed_max_over_training() -> None:
    # V = 0; curves from (0, 0) at t = 0 to (1, 0) resp. (2, 0) in x at t = 2; C(1) = 0.5 / 1.
    validating = np.zeros((3, 7))
    p1 = np.zeros((2, 7))
    p1[:, 0] = [1.0, 2.0]
    zeros = np.zeros((2, 7))
    start, end = ref.Knot(0, zeros, zeros), ref.Knot(2, p1, zeros)
    assert ref.move_error(validating, 0, 1, start, end) == 1.0
    assert ref.move_error(validating, 1, 0, start, end) == 0.0  # empty


def test_move_error_is_zero_when_the_curve_reproduces_a_straight_line() -> None:
    validating = np.outer(np.arange(6.0), np.arange(1.0, 8.0))  # V[t] = t * w
    w = validating[1][None]
    start, end = ref.Knot(1, validating[[1]], w), ref.Knot(5, validating[[5]], w)
    assert ref.move_error(validating, 2, 4, start, end) == pytest.approx(0.0, abs=1e-20)


# ----------------------------------------------------------------------------- transform
def test_transform_hand_computed_yaw_quarter_turn() -> None:
    poses = _identity_poses(np.array([[2.0, 0.0, 0.5]]))
    moved = ref.transform(poses, np.array([1.0, 0, 0, 0]), np.array([0.0, 1, 0, math.pi / 2]))
    np.testing.assert_allclose(moved[0, :3], [0.0, 2.0, 0.5], atol=1e-12)
    half = math.sqrt(0.5)
    np.testing.assert_allclose(moved[0, 3:], [half, 0, 0, half], atol=1e-12)


def test_transform_rotates_the_tool_frame_by_the_yaw_difference() -> None:
    rng = np.random.default_rng(1)
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    poses = np.concatenate([rng.normal(size=(1, 3)), q[None]], axis=1)
    source, target = np.array([0.1, 0.2, 0.0, 0.4]), np.array([-0.3, 0.0, 0.1, -1.1])
    moved = ref.transform(poses, source, target)
    delta = target[3] - source[3]
    rz = _rotation_matrix(ref.yaw_quaternion(delta))
    np.testing.assert_allclose(_rotation_matrix(moved[0, 3:]), rz @ _rotation_matrix(q), atol=1e-12)
    back = ref.transform(moved, target, source)
    np.testing.assert_allclose(back, poses, atol=1e-12)


def test_training_in_flips_against_the_validating_first_quaternion() -> None:
    positions = np.array([[0.0, 0, 0], [1, 0, 0]])
    validating = Demonstration(_identity_poses(positions), {"B": (0, 0, 0, 0)})
    # Training turned by -0.3 rad about z; its object B has yaw 3, V's yaw 0: the transform
    # turns it by a further -3 rad, past -pi, so the moved first quaternion has w < 0.
    q = ref.yaw_quaternion(-0.3)
    training = Demonstration(
        np.concatenate([positions + [0, 1, 0], np.tile(q, (2, 1))], 1), {"B": (0, 1, 0, 3.0)}
    )
    prepared = ref.prepare([validating, training], min_duration=0.0, background=False)
    raw = ref.transform(
        prepared.scaled[1], prepared.objects_scaled[1, 0], prepared.objects_scaled[0, 0]
    )
    assert raw[0, 3] < 0  # the case needs the flip
    moved = ref.training_in(prepared, 1, 0, 0)
    np.testing.assert_array_equal(moved[:, :3], raw[:, :3])
    np.testing.assert_array_equal(moved[:, 3:], -raw[:, 3:])
    np.testing.assert_allclose(moved[0, 3:], -ref.yaw_quaternion(-3.3), atol=1e-12)


# ----------------------------------------------------------------------------- preprocessing
def test_continuous_quaternions_flips_against_the_already_flipped_previous() -> None:
    q = np.array([0.6, 0.8, 0.0, 0.0])
    poses = np.concatenate([np.zeros((4, 3)), np.array([q, -q, -q, q])], axis=1)
    fixed = ref.continuous_quaternions(poses)
    np.testing.assert_array_equal(fixed[:, 3:], np.tile(q, (4, 1)))


def test_position_scale_hand_computed() -> None:
    # mean (1, 1, 0); squared distances 2, 2, 4 -> mean 8/3, / 3 -> 8/9.
    sigma = ref.position_scale([np.array([[0.0, 0, 0], [2, 0, 0]]), np.array([[1.0, 3, 0]])])
    assert sigma == pytest.approx(math.sqrt(8.0) / 3.0, rel=1e-15)


@pytest.mark.parametrize(
    ("min_duration", "rate", "m"),
    [(0.3, 30.0, 9), (0.3, 10.0, 3), (0.25, 10.0, 3), (0.2, 10.0, 2), (1.1, 50.0, 55)],
)
def test_min_samples_is_the_ceiling_without_float_noise(
    min_duration: float, rate: float, m: int
) -> None:
    assert ref.min_samples(min_duration, rate) == m


def test_prepare_undoes_any_quaternion_sign_flips() -> None:
    rng = np.random.default_rng(3)
    demos = factory.random_demonstrations(rng, 3, (6, 9))
    flipped = [factory.with_flipped_signs(rng, demos[0], whole=True)] + [
        factory.with_flipped_signs(rng, d) for d in demos[1:]
    ]
    plain, fixed = ref.prepare(demos), ref.prepare(flipped)
    # The whole-demonstration flip is relative to demonstration 0, so compare up to one sign.
    for a, b in zip(plain.scaled, fixed.scaled, strict=True):
        np.testing.assert_array_equal(a[:, :3], b[:, :3])
        sign = np.sign(a[0, 3:] @ b[0, 3:])
        np.testing.assert_allclose(a[:, 3:], sign * b[:, 3:], atol=1e-15)
    for poses in fixed.scaled:
        assert (np.sum(poses[1:, 3:] * poses[:-1, 3:], axis=1) >= 0).all()
        assert poses[0, 3:] @ fixed.scaled[0][0, 3:] >= 0


def test_prepare_scales_positions_not_yaw_and_appends_the_background() -> None:
    rng = np.random.default_rng(4)
    demos = factory.random_demonstrations(rng, 2, (5, 5), names=("B",))
    prepared = ref.prepare(demos, min_duration=0.2)
    assert prepared.object_names == ("B", BACKGROUND)
    np.testing.assert_allclose(prepared.scaled[1][:, :3] * prepared.sigma, demos[1].poses[:, :3])
    b = np.array(demos[1].objects["B"])
    np.testing.assert_allclose(prepared.objects_scaled[1, 0], [*(b[:3] / prepared.sigma), b[3]])
    np.testing.assert_array_equal(prepared.objects_scaled[:, 1], 0.0)
    with_own = [d.with_objects({**d.objects, BACKGROUND: (0, 0, 0, 0)}) for d in demos]
    assert ref.prepare(with_own).object_names == ("B", BACKGROUND)
    assert ref.prepare(demos, background=False).object_names == ("B",)


# ----------------------------------------------------------------------------- objective and search
def test_identical_demonstrations_have_zero_optimum_in_one_motion() -> None:
    rng = np.random.default_rng(5)
    demo = factory.random_demonstration(rng, 8, ("B",))
    prepared = ref.prepare([demo, demo, demo], min_duration=0.2)
    whole = ((0, demo.length - 1, 0),)
    assert ref.objective(prepared, 1, whole) == pytest.approx(0.0, abs=1e-24)
    assert ref.optimum(prepared, 1)[0] == pytest.approx(0.0, abs=1e-24)


def test_training_moved_with_an_object_at_double_speed_matches_exactly() -> None:
    rng = np.random.default_rng(6)
    slow = factory.random_demonstration(rng, 13, ("B",))
    fast_poses = slow.poses[::2]  # V[k] = T[2k] = P[4k]: four steps of P per sample
    target = factory.random_objects(rng, ("B",))
    source = np.array(slow.objects["B"])
    moved = ref.transform(fast_poses, source, np.array(target["B"]))
    fast = Demonstration(moved, target, slow.rate)
    prepared = ref.prepare([fast, slow], min_duration=0.2, background=False)
    table = ref.delicate_table(prepared, 0)
    assert table[(0, fast.length - 1, 0)].error == pytest.approx(0.0, abs=1e-20)
    assert ref.optimum(prepared, 0, table)[0] == pytest.approx(0.0, abs=1e-20)


def test_delicate_error_is_the_worst_training_demonstration() -> None:
    rng = np.random.default_rng(11)
    demo, other = factory.random_demonstrations(rng, 2, (8, 8), ("B",))
    prepared = ref.prepare([demo, demo, other], min_duration=0.2)
    table = ref.delicate_table(prepared, 0)
    for (start, end, obj), piece in table.items():
        candidate = prepared.scaled[0][start : end + 1]
        worst = ref.match(ref.resample(ref.training_in(prepared, 2, 0, obj)), candidate)
        assert piece.error == worst.error > 0.0  # the copy (training 1) matches exactly
        np.testing.assert_array_equal(piece.start.poses[1], worst.start_pose)
        np.testing.assert_array_equal(piece.end.velocities[1], worst.end_velocity)
        np.testing.assert_allclose(piece.start.poses[0], candidate[0], atol=1e-12)


def test_objective_refuses_invalid_motion_indices() -> None:
    rng = np.random.default_rng(7)
    prepared = ref.prepare(factory.random_demonstrations(rng, 2, (8, 8)), min_duration=0.2)
    for bad in [(), ((0, 0, 0),), ((0, 3, 0), (3, 5, 1)), ((4, 8, 0),), ((0, 2, 9),)]:
        with pytest.raises(ValueError, match="motion"):
            ref.objective(prepared, 0, bad)


def test_motion_indices_counts_a_tiny_case_by_hand() -> None:
    # L = 4, m = 2, one object: [0-1], [0-2], [0-3], [1-2], [1-3], [2-3], [0-1]+[2-3].
    assert len(list(ref.motion_indices(4, 2, 1))) == 7


TINY_CASES = {
    "random-one-object": lambda rng: factory.random_demonstrations(rng, 3, (9, 11), ("B",)),
    "random-two-objects": lambda rng: factory.random_demonstrations(rng, 2, (9, 10), ("B", "C")),
    "pouring": lambda rng: factory.pouring_demonstrations(
        rng, 3, ("B",), pour_samples=(3, 4), move_samples=(2, 2)
    ),
}


@pytest.mark.parametrize("case", sorted(TINY_CASES))
@pytest.mark.parametrize("min_duration", [0.2, 0.25])
def test_dynamic_program_equals_brute_force(case: str, min_duration: float) -> None:
    rng = np.random.default_rng(sum(map(ord, case)))
    prepared = ref.prepare(TINY_CASES[case](rng), min_duration=min_duration)
    for v in range(len(prepared.scaled)):
        table = ref.delicate_table(prepared, v)
        best, minimiser = ref.optimum(prepared, v, table)
        assert ref.brute_force(prepared, v, table) == pytest.approx(best, rel=1e-12)
        assert ref.objective(prepared, v, minimiser, table) == pytest.approx(best, rel=1e-12)


def test_deduce_picks_the_smallest_normalised_optimum() -> None:
    rng = np.random.default_rng(8)
    result = ref.deduce(factory.random_demonstrations(rng, 3, (8, 11), ("B",)), 0.25)
    lengths = [len(p) for p in result.prepared.scaled]
    assert result.scores == tuple(e / n for e, n in zip(result.optima, lengths, strict=True))
    assert result.validating_index == int(np.argmin(result.scores))
    names = result.prepared.object_names
    chosen = result.minimisers[result.validating_index]
    assert result.segments == tuple(Segment(start, end, names[s]) for start, end, s in chosen)


# ----------------------------------------------------------------------------- events
def test_events_merge_runs_on_one_object_with_short_gaps() -> None:
    segments = [
        Segment(0, 3, "B"),
        Segment(5, 8, "B"),
        Segment(11, 14, "B"),  # gaps 1 and 2
        Segment(15, 17, "C"),
        Segment(20, 22, "B"),
    ]
    assert ref.events(segments, 3) == (
        Segment(0, 14, "B"),
        Segment(15, 17, "C"),
        Segment(20, 22, "B"),
    )
    assert ref.events(segments, 2) == (
        Segment(0, 8, "B"),
        Segment(11, 14, "B"),
        Segment(15, 17, "C"),
        Segment(20, 22, "B"),
    )
    assert ref.events([Segment(0, 2, "B"), Segment(3, 5, "B")], 1) == (Segment(0, 5, "B"),)


# ----------------------------------------------------------------------------- DTW error
def test_dtw_position_error_prefers_the_diagonal_on_ties() -> None:
    # a x = 0, 0, 0 and b x = 0, 2, 1: cost 3 either by the diagonal (3 pairs) or via (3, 2),
    # (3, 1), (2, 1) (5 pairs); the diagonal is preferred, so 3 / 3 and not 3 / 5.
    a, b = np.zeros((3, 3)), np.zeros((3, 3))
    b[:, 0] = [0, 2, 1]
    assert ref.dtw_position_error(a, b) == pytest.approx(1.0, rel=1e-12)


def test_dtw_position_error_hand_computed() -> None:
    origin, far = [0.0, 0.0, 0.0], [3.0, 4.0, 0.0]
    assert ref.dtw_position_error(np.array([origin]), np.array([far])) == 5.0
    # Path (0,0), (1,0): costs 0 + 5 over two pairs.
    assert ref.dtw_position_error(np.array([origin, far]), np.array([origin])) == 2.5
    # a x = 0, 1, 2 and b x = 0, 2: optimal cost 1 over three pairs.
    a, b = np.zeros((3, 3)), np.zeros((2, 3))
    a[:, 0], b[:, 0] = [0, 1, 2], [0, 2]
    assert ref.dtw_position_error(a, b) == pytest.approx(1 / 3, rel=1e-15)
    # Equal trajectories at different speeds align at no cost.
    a[:, 0] = [0, 0, 2]
    assert ref.dtw_position_error(a, b) == 0.0


def test_dtw_position_error_ignores_quaternions_and_is_symmetric() -> None:
    rng = np.random.default_rng(9)
    a, b = rng.normal(size=(7, 7)), rng.normal(size=(5, 7))
    assert ref.dtw_position_error(a, b) == pytest.approx(ref.dtw_position_error(b, a), rel=1e-12)
    assert ref.dtw_position_error(a, b) == ref.dtw_position_error(a[:, :3], b[:, :3])


# ----------------------------------------------------------------------------- generation
@functools.cache
def _pouring_result() -> ref.ReferenceDeduction:
    rng = np.random.default_rng(10)
    return ref.deduce(factory.pouring_demonstrations(rng, 3, ("B", "C")), 0.2)


def test_generate_in_the_same_environment_keeps_the_pieces() -> None:
    result = _pouring_result()
    v = result.validating_index
    poses = result.prepared.metres[v]
    same = dict(zip(result.prepared.object_names, result.prepared.objects_metres[v], strict=True))
    out = ref.generate(result.prepared, v, result.segments, same, poses[0], poses[-1])
    assert out.shape == poses.shape
    for segment in result.segments:
        piece = slice(segment.start, segment.end + 1)
        np.testing.assert_allclose(out[piece], poses[piece], atol=1e-12)
    np.testing.assert_allclose(out[[0, -1]], poses[[0, -1]], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(out[:, 3:], axis=1), 1.0, atol=1e-12)


def test_generate_moves_each_piece_with_its_object() -> None:
    result = _pouring_result()
    v = result.validating_index
    prepared = result.prepared
    new = {name: (0.1 * k, -0.2, 0.0, 0.5 * k) for k, name in enumerate(("B", "C"))}
    start = np.array([0.3, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0])
    out = ref.generate(prepared, v, result.segments, new, start, start)
    for segment in result.segments:
        obj = prepared.object_names.index(segment.obj)
        target = np.array(new.get(segment.obj, (0.0, 0.0, 0.0, 0.0)))
        piece = slice(segment.start, segment.end + 1)
        source = prepared.objects_metres[v, obj]
        expected = ref.transform(prepared.metres[v][piece], source, target)
        np.testing.assert_allclose(out[piece], expected, atol=1e-12)
    if result.segments[0].start > 0:
        np.testing.assert_allclose(out[0], start, atol=1e-12)
    with pytest.raises(ValueError, match="no object"):
        ref.generate(prepared, v, (Segment(0, 2, "B"),), {"C": (0, 0, 0, 0)}, start, start)


def test_the_reference_finds_the_pours_of_structured_demonstrations() -> None:
    rng = np.random.default_rng(2)
    demos = factory.pouring_demonstrations(rng, 3, shuffle_order=True, yaw_spread=1.2)
    result = ref.deduce(demos, 0.25)
    labels = demos[result.validating_index].labels
    poured = [e for e in result.events if e.obj != BACKGROUND]
    truth = [str(labels[i]) for i in range(len(labels)) if labels[i] and labels[i] != labels[i - 1]]
    assert [f"pour:{e.obj}" for e in poured] == truth
    for event in poured:  # each event overlaps its labelled pour
        assert (labels[event.start : event.end + 1] == f"pour:{event.obj}").any()

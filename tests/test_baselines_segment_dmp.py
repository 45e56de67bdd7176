import numpy as np
from demo_factory import pouring_demonstrations

from baselines.segment_dmp import (
    OracleSegmentDMPMethod,
    SegmentDMPMethod,
    _dmp_piece,
    assign_frames,
)
from baselines.segmentation import label_segmentation
from deduction import dtw_position_error

_MOUTH = np.array([-0.06, 0.0, 0.12])  # demo_factory's vessel mouth over an object (yaw 0)


def _demos(count: int, seed: int):
    return pouring_demonstrations(np.random.default_rng(seed), count, pour_samples=(8, 10),
                                  move_samples=(5, 7))


def test_frames_go_to_the_objects_the_segments_end_at():
    demos = _demos(5, 0)
    runs = [label_segmentation(d) for d in demos]
    frames, delicate = assign_frames(demos, runs, ("B", "C", "background"))
    assert frames["pour:B#1"] == "B" and frames["move>pour:C#1"] == "C"
    assert frames["move>end"] == "end"
    assert delicate == {"pour:B#1", "pour:C#1"}


def test_segment_assign_dmp_reproduces_the_two_segment_task_with_moved_objects():
    demos = _demos(10, 0)
    for method in (OracleSegmentDMPMethod(), SegmentDMPMethod(states=(3, 5, 7))):
        model = method.fit(demos[:6])
        for human in demos[6:]:
            generation = method.generate(model, human.objects, human.poses[0], human.poses[-1])
            for cup in ("B", "C"):
                mouth = np.asarray(human.objects[cup][:3]) + _MOUTH
                assert np.min(np.linalg.norm(generation.poses[:, :3] - mouth, axis=1)) < 0.03
            assert dtw_position_error(generation.poses[:, :3], human.poses[:, :3]) < 0.04
            np.testing.assert_allclose(generation.poses[[0, -1], :3],
                                       human.poses[[0, -1], :3], atol=0.01)
        if isinstance(method, OracleSegmentDMPMethod):
            assert [obj for *_, obj in generation.events] == ["B", "C"]


def test_a_dmp_piece_follows_its_demonstration_from_a_new_start():
    t = np.linspace(0.0, 1.0, 31)
    piece = np.zeros((31, 7))
    piece[:, 0], piece[:, 2], piece[:, 3] = 0.3 * t, 0.1 * np.sin(np.pi * t), 1.0
    start = piece[0] + np.r_[0.01, 0, 0, 0, 0, 0, 0]
    out = _dmp_piece(piece, start, 30.0)
    assert out.shape == piece.shape
    np.testing.assert_allclose(out[0], start, atol=1e-9)
    assert np.abs(out[:, :3] - piece[:, :3]).max() < 0.02


def test_a_dmp_piece_of_as_many_samples_as_weights_stays_on_its_demonstration():
    # 20 samples for 20 weights a dimension: fitted without a ridge term, this DMP ran off by
    # metres on every one of these pieces
    rng = np.random.default_rng(4)
    s = np.linspace(0.0, 1.0, 20)
    smooth = 10 * s**3 - 15 * s**4 + 6 * s**5
    for _ in range(5):
        piece = np.zeros((20, 7))
        piece[:, 0] = 0.3 + 0.2 * smooth
        piece[:, 2] = 0.1 + 0.1 * np.sin(np.pi * s)
        piece[:, :3] += rng.normal(0.0, 0.002, size=(20, 3))
        piece[:, 3] = 1.0
        out = _dmp_piece(piece, piece[0], 30.0)
        assert np.linalg.norm(out[:, :3] - piece[:, :3], axis=1).max() < 0.02

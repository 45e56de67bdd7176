import numpy as np
import pytest
from demo_factory import pouring_demonstrations

from baselines.nearest import (
    MimicGenMethod,
    RawNearestMethod,
    bridge,
    labelled_segments,
    nearest_index,
)
from deduction import Demonstration
from deduction.transform import transform_by_object


def test_nearest_demonstration_reproduces_its_own_environment_exactly():
    demos = pouring_demonstrations(np.random.default_rng(0), 5)
    for method in (RawNearestMethod(), MimicGenMethod()):
        model = method.fit(demos)
        for demo in demos:
            generation = method.generate(model, demo.objects, demo.poses[0], demo.poses[-1])
            np.testing.assert_allclose(generation.poses, demo.poses, atol=1e-9)
    raw = RawNearestMethod().generate(demos, demo.objects, demo.poses[0], demo.poses[-1])
    np.testing.assert_allclose(raw.poses, demo.poses, atol=1e-12)
    assert raw.delicate is None and raw.events is None


def test_segments_move_with_their_objects_in_a_new_environment():
    demos = pouring_demonstrations(np.random.default_rng(1), 4, yaw_spread=0.5)
    new = {"B": (0.05, 0.1, 0.0, 0.3), "C": (-0.2, -0.1, 0.02, -0.2)}
    index = nearest_index(demos, new)
    demo = demos[index]
    generation = MimicGenMethod().generate(demos, new, demo.poses[0], demo.poses[-1])
    assert [obj for *_, obj in generation.events] == ["B", "C"]
    for first, last, obj in labelled_segments(demo):
        expected = transform_by_object(demo.poses[first : last + 1],
                                       np.asarray(demo.objects[obj]), np.asarray(new[obj]))
        np.testing.assert_allclose(generation.poses[first : last + 1], expected, atol=1e-9)
    assert generation.delicate == tuple((s, e) for s, e, _ in generation.events)
    assert generation.source == index


def test_a_bridge_meets_new_ends_and_keeps_the_recorded_shape_between():
    a, b = np.r_[0.0, 0, 0, 1, 0, 0, 0], np.r_[1.0, 0, 0, 0, 0, 0, 1]
    move = np.vstack([a, np.r_[0.2, 0.3, 0, 1, 0, 0, 0], np.r_[1.0, 0, 0, 1, 0, 0, 0]])
    path = bridge(move, a + np.r_[0, 0, 0.1, 0, 0, 0, 0], b)
    np.testing.assert_allclose(path[[0, -1]], [a + np.r_[0, 0, 0.1, 0, 0, 0, 0], b],
                               atol=1e-12)
    np.testing.assert_allclose(path[1, :3], [0.2, 0.3, 0.05])  # half of each end's shift
    np.testing.assert_allclose(np.linalg.norm(path[:, 3:], axis=1), 1.0)
    bare = Demonstration(np.tile(a, (3, 1)), {"B": (0, 0, 0, 0)})
    with pytest.raises(ValueError, match="no labels"):
        MimicGenMethod().fit([bare])

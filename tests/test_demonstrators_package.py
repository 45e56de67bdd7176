"""The package's API: fresh environments for generation in new places."""

import numpy as np
import pytest

import sim.demonstrators as demonstrators
from sim.demonstrators.jam import jam_demonstration


@pytest.mark.parametrize("task, names", [("pouring", ("B", "C", "D", "E")),
                                         ("coffee", ("B",)), ("jam", ("jar", "toast"))])
def test_sample_environment_gives_objects_and_the_tools_rest(task, names):
    env = demonstrators.sample_environment(task, np.random.default_rng(0))
    assert tuple(env.objects) == names
    assert env.rest_pose.shape == (7,)
    assert np.linalg.norm(env.rest_pose[3:]) == pytest.approx(1.0)
    again = demonstrators.sample_environment(task, np.random.default_rng(0))
    assert again.objects == env.objects


def test_unknown_task_is_refused():
    with pytest.raises(ValueError, match="pouring, coffee, jam"):
        demonstrators.sample_environment("tea", np.random.default_rng(0))


def test_the_first_sample_is_the_rest_pose_up_to_tracker_error():
    rng = np.random.default_rng(4)
    env = demonstrators.sample_environment("jam", rng)
    demo = jam_demonstration(env, rng)
    assert np.abs(demo.poses[0, :3] - env.rest_pose[:3]).max() < 0.004

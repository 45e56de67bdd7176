import numpy as np
import pytest
from demo_factory import pouring_demonstrations

from baselines.tpgmm import TPGMMMethod, bic, fit_em, local_data
from deduction import dtw_position_error

_MOUTH = np.array([-0.06, 0.0, 0.12])  # demo_factory's vessel mouth over an object (yaw 0)


def _closest(poses: np.ndarray, point: np.ndarray) -> float:
    return float(np.min(np.linalg.norm(poses[:, :3] - point, axis=1)))


def test_tpgmm_reproduces_a_same_order_two_cup_task_in_new_placements():
    rng = np.random.default_rng(0)
    demos = pouring_demonstrations(rng, 14, pour_samples=(8, 10), move_samples=(5, 7))
    method = TPGMMMethod(candidates=(4, 6, 8, 10))
    model = method.fit(demos[:8])
    assert model.components in (4, 6, 8, 10) and model.bic[model.components] == min(
        model.bic.values())
    for human in demos[8:]:
        poses = method.generate(model, human.objects, human.poses[0], human.poses[-1]).poses
        for cup in ("B", "C"):  # the mouth reaches each new cup within 3 cm
            assert _closest(poses, np.asarray(human.objects[cup][:3]) + _MOUTH) < 0.03
        assert dtw_position_error(poses[:, :3], human.poses[:, :3]) < 0.05


def test_the_em_raises_the_likelihood_over_its_time_based_start():
    rng = np.random.default_rng(3)
    demos = pouring_demonstrations(rng, 4)
    data = local_data(demos, ("B", "C", "background", "start"), 1, demos[0].poses[0, 3:])
    assert data.shape[0] == 4 and data.shape[2] == 8
    np.testing.assert_allclose(data[:, :, 0], data[:1, :, 0].repeat(4, axis=0))  # one phase
    *_, one = fit_em(data, 1)
    *_, four = fit_em(data, 4)
    assert four > one
    assert bic(four, 4, 4, data.shape[1]) > -2 * four  # the penalty is positive
    with pytest.raises(ValueError, match="too few"):
        fit_em(data[:, :5], 4)

import numpy as np

from experiments import demos
from experiments.execution import execute_generated, failure_reason, intended_targets


def test_failure_reason_of_a_pour():
    record = {"task": "pouring", "success": False, "targets": ["B", "C"], "granules": 150,
              "received": {"B": 2, "C": 30, "D": 4, "E": 0}, "spilled": 114,
              "execution": {"tracking_max_deg": 12.34, "speed_violations": ["J4 ..."]}}
    assert failure_reason(record) == ("B got 2/150; C got 30/150; strays D 4; spilled 114; "
                                      "tracking max 12.3 deg; 1 joints over their speed limit")


def test_failure_reason_of_other_tasks_lists_the_scores():
    text = failure_reason({"task": "jam", "success": False, "coverage": 0.123456,
                           "dipped": False, "execution": {}})
    assert text == "coverage 0.123; dipped False"
    text = failure_reason({"task": "coffee", "success": False, "kinds": ["C", "D"],
                           "carried_into_B": {"C": 0, "D": 3}, "stirred": True})
    assert text == "kinds [C, D]; carried_into_B {C=0, D=3}; stirred True"


def test_targets_come_from_the_ground_truth_labels():
    demo = demos.pouring(2, "arbitrary", 1, 5)[0]
    assert sorted(intended_targets("pouring", demo)) == ["B", "C"]


def test_an_unreachable_trajectory_is_a_failure_with_its_reason():
    demo = demos.pouring(2, "same", 1, 5)[0]
    far = demo.poses.copy()
    far[:, 0] += 5.0  # 5 m away: beyond the RV-2A's 0.621 m reach
    record = execute_generated("pouring", dict(demo.objects), far, demo.rate, ["B", "C"],
                               np.random.default_rng(0))
    assert record["success"] is False and record["reason"].startswith("not executable")


def test_a_trajectory_is_commanded_as_given_and_an_unmapped_field_leaves_the_scene(
        monkeypatch):
    """Issue 26: no generated output is corrected; with an unmapped field (stress) the
    recording's objects are the tracker's readings, so the scene puts them where they stand."""
    from sim.demonstrators.profiles import STRESS
    from sim.demonstrators.tracker import scene_objects
    from sim.task import replay

    commanded, scenes = [], []

    def capture(task, objects, trajectory, rate, **options):
        commanded.append(np.array(trajectory))
        scenes.append(dict(objects))
        raise ValueError("captured")  # reported as a failure, not raised

    monkeypatch.setattr(replay, "execute_and_score", capture)
    demo = demos.pouring(2, "same", 1, 5, "stress")[0]
    for profile in ("lab", "tidy", "stress", None):
        record = execute_generated("pouring", dict(demo.objects), demo.poses, demo.rate,
                                   ["B", "C"], np.random.default_rng(0), profile=profile)
        assert record["reason"] == "not executable: captured"
    for trajectory in commanded:
        np.testing.assert_array_equal(trajectory, demo.poses)  # never corrected
    lab, tidy, stress, default = scenes
    assert lab == tidy == default == {n: tuple(p) for n, p in demo.objects.items()}
    assert stress == scene_objects(demo.objects, STRESS)
    assert abs(stress["B"][0] - demo.objects["B"][0]) > 1e-3  # the field taken off

"""The people's profiles: tidy unchanged, lab varied within its constants, scale k."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from deduction import load_demonstrations, load_metadata, save_demonstrations
from sim.demonstrators import coffee, jam, pouring, redundant
from sim.demonstrators.__main__ import main
from sim.demonstrators.labels import actions, label_runs
from sim.demonstrators.pouring import pouring_demonstration, sample_pouring_environment
from sim.demonstrators.profiles import (
    LAB,
    TIDY,
    Profile,
    Spread,
    chance,
    integer,
    normal,
    profile_of,
    uniform,
)
from sim.demonstrators.tracker import artefacts

# Files written by the tidy demonstrators (tests/data/tidy/), regenerated on numpy 2.4 / scipy
# 1.17 with tracker v4 (static errors of where a sensor is, objects measured) and the tidy
# people emptying A as the lab's do (issue 26); coffee-2 again with the spoon lifted over the
# jars' and the cup's rims. They are compared at a tolerance, since the last digits of float
# data move with library versions.
TIDY_FILES = {
    "pouring-2-same": ("pouring", "--cups", "2", "--order", "same", "--count", "3", "--seed", "0"),
    "pouring-4-arbitrary":
        ("pouring", "--cups", "4", "--order", "arbitrary", "--count", "3", "--seed", "1"),
    "coffee-2": ("coffee", "--coffee-task", "2", "--count", "2", "--seed", "0"),
    "jam": ("jam", "--count", "3", "--seed", "0"),
    "redundant-2+1": ("redundant", "--mix", "2+1", "--count", "5", "--seed", "0"),
}
TIDY_DATA = Path(__file__).parent / "data" / "tidy"
# m (and unit quaternion components): far above float noise, far below any change of motion
POSE_TOLERANCE = 1e-9


def assert_same_demonstrations(path, reference):
    """Poses and object poses within POSE_TOLERANCE, labels and metadata (but the profile) equal."""
    made, expected = load_demonstrations(path), load_demonstrations(reference)
    assert len(made) == len(expected)
    for index, (demo, want) in enumerate(zip(made, expected, strict=True)):
        assert demo.poses.shape == want.poses.shape, f"demonstration {index}"
        np.testing.assert_allclose(demo.poses, want.poses, rtol=0, atol=POSE_TOLERANCE,
                                   err_msg=f"demonstration {index}")
        assert list(demo.labels) == list(want.labels), f"demonstration {index}"
        assert list(demo.objects) == list(want.objects), f"demonstration {index}"
        for name, pose in demo.objects.items():
            np.testing.assert_allclose(pose, want.objects[name], rtol=0, atol=POSE_TOLERANCE,
                                       err_msg=f"demonstration {index}, object {name}")
        assert demo.rate == want.rate
    meta, want_meta = (
        {k: v for k, v in load_metadata(p).items() if k != "profile"} for p in (path, reference))
    assert meta == want_meta


@pytest.mark.parametrize("name", list(TIDY_FILES))
def test_tidy_files_are_unchanged(tmp_path, name):
    out = tmp_path / "tidy.npz"
    assert main([*TIDY_FILES[name], "--profile", "tidy", "--out", str(out)]) == 0
    assert_same_demonstrations(out, TIDY_DATA / f"{name}.npz")
    assert load_metadata(out)["profile"] == "tidy"
    default = tmp_path / "default.npz"  # the default people are lab (v4), not tidy
    assert main([*TIDY_FILES[name], "--out", str(default)]) == 0
    assert load_metadata(default)["profile"] == "lab"
    assert default.read_bytes() != out.read_bytes()


def test_a_changed_pose_fails_the_regression(tmp_path):
    """The tolerance guards: a pose moved by 1e-6 m is caught."""
    reference = TIDY_DATA / "jam.npz"
    demos = load_demonstrations(reference)
    moved = demos[1].poses.copy()
    moved[5, 0] += 1e-6
    demos[1] = dataclasses.replace(demos[1], poses=moved)
    out = tmp_path / "moved.npz"
    save_demonstrations(out, demos, metadata=load_metadata(reference))
    with pytest.raises(AssertionError, match="demonstration 1"):
        assert_same_demonstrations(out, reference)


def test_lab_files_name_their_profile_and_repeat_with_the_seed(tmp_path):
    files = [tmp_path / f"{name}.npz" for name in ("a", "b", "c")]
    for path, seed in zip(files, ("4", "4", "5"), strict=True):
        assert main(["pouring", "--cups", "2", "--order", "same", "--count", "2", "--seed",
                     seed, "--profile", "lab", "--out", str(path)]) == 0
    assert load_metadata(files[0])["profile"] == "lab"
    assert files[0].read_bytes() == files[1].read_bytes()
    assert files[0].read_bytes() != files[2].read_bytes()
    tidy = tmp_path / "tidy.npz"
    main(["pouring", "--cups", "2", "--order", "same", "--count", "2", "--seed", "4",
          "--profile", "tidy", "--out", str(tidy)])
    assert not np.array_equal(load_demonstrations(tidy)[0].poses,
                              load_demonstrations(files[0])[0].poses)


def test_unknown_profile_is_refused():
    with pytest.raises(ValueError, match="unknown profile 'messy'"):
        profile_of("messy")
    with pytest.raises(ValueError, match="k must be finite"):
        LAB.scaled(-1.0)


def test_draw_helpers_take_nothing_from_the_generator_for_a_single_value():
    rng, fresh = np.random.default_rng(0), np.random.default_rng(0)
    assert uniform(rng, Spread(0.3, 0.3)) == 0.3 and integer(rng, Spread(2, 2)) == 2
    assert normal(rng, 0.0) == 0.0 and not chance(rng, 0.0)
    assert np.array_equal(normal(rng, 0.0, 3), np.zeros(3))
    assert rng.random() == fresh.random()
    assert 0.1 <= uniform(rng, Spread(0.1, 0.2)) <= 0.2
    assert {integer(rng, Spread(1, 3)) for _ in range(60)} == {1, 2, 3}


def test_scale_k_multiplies_every_person_spread_around_its_mean():
    half = LAB.scaled(0.5)
    assert half.pace.mean == pytest.approx(LAB.pace.mean)
    assert half.pace.high - half.pace.low == pytest.approx(0.5 * (LAB.pace.high - LAB.pace.low))
    assert half.yaw_jitter == pytest.approx(0.5 * LAB.yaw_jitter)
    assert half.wrong_start == pytest.approx(0.5 * LAB.wrong_start) and half.k == 0.5
    none = LAB.scaled(0.0)
    for field in dataclasses.fields(Profile):
        value = getattr(none, field.name)
        if isinstance(value, Spread) and field.name not in ("spike_size", "hold_samples"):
            assert value.low == value.high, field.name
    assert none.pause == 0.0 and none.regrasp == 0.0 and none.top_up == 0.0
    assert none.spike_rate == LAB.spike_rate  # the tracker is not a person
    assert LAB.scaled(2.0).wrong_start == pytest.approx(2 * LAB.wrong_start)


def test_every_lab_range_differs_from_tidy_or_is_a_new_behaviour():
    differing = [f.name for f in dataclasses.fields(Profile)
                 if f.name not in ("name", "k") and getattr(LAB, f.name) != getattr(TIDY, f.name)]
    assert len(differing) >= 30, differing


def _lab_demos(rng, count=14, targets=("B", "C", "D")):
    return pouring(targets, "arbitrary", count, rng, profile="lab")


def test_lab_people_vary_pace_route_and_pour_side():
    tidy = pouring(("B", "C"), "same", 10, np.random.default_rng(7), profile="tidy")
    lab = pouring(("B", "C"), "same", 10, np.random.default_rng(7), profile="lab")
    assert np.std([d.duration for d in lab]) > 1.5 * np.std([d.duration for d in tidy])
    def heights(demos):  # highest point of A between the pours
        return [d.poses[:, 2].max() for d in demos]
    assert np.ptp(heights(lab)) > 2.0 * np.ptp(heights(tidy))


def test_lab_mistakes_are_made_and_labels_stay_right():
    rng = np.random.default_rng(11)
    env = sample_pouring_environment(rng)
    mistaken = dataclasses.replace(LAB, wrong_start=1.0, regrasp=1.0, top_up=0.0, pause=0.5)
    demo = pouring_demonstration(env, ("B", "C"), rng, profile=mistaken)
    # The corrected start toward a wrong vessel is not a pour: only B and C are labelled.
    assert actions(demo) == [("pour", "B"), ("pour", "C")]
    tilt = np.degrees(np.arccos(np.clip(1 - 2 * (demo.poses[:, 4]**2 + demo.poses[:, 5]**2),
                                        -1, 1)))
    for run in label_runs(demo.labels):
        assert tilt[run.start:run.end + 1].max() > 90.0  # every labelled pour tips A
    unlabelled = np.asarray(demo.labels) == ""
    assert tilt[unlabelled].max() < 60.0  # no tipping outside the labelled pours
    # The re-grasp sets A down: it is back near the table after the first lift.
    lifted = np.flatnonzero(demo.poses[:, 2] > 0.05)[0]
    assert demo.poses[lifted:, 2].min() < 0.02
    topped = pouring_demonstration(env, ("B", "C"), rng, profile=dataclasses.replace(
        LAB, top_up=1.0))
    assert actions(topped) == [("pour", "B"), ("pour", "C"), ("pour", "B")]


def test_lab_pauses_mid_pour_keep_the_pour_labelled():
    rng = np.random.default_rng(2)
    env = sample_pouring_environment(rng)
    still = dataclasses.replace(LAB, pause=1.0, pause_time=Spread(0.5, 0.5), spike_rate=0.0,
                                hold_rate=0.0)
    demo = pouring_demonstration(env, ("B",), rng, profile=still)
    runs = label_runs(demo.labels)
    assert [(r.action, r.target) for r in runs] == [("pour", "B")]
    run = runs[0]
    speed = np.linalg.norm(np.diff(demo.poses[run.start:run.end + 1, :3], axis=0), axis=1)
    # 0.5 s = 15 samples of near stillness inside the pour (tremor and tracker noise only).
    still_samples = np.convolve(speed < 0.002, np.ones(12), "valid").max()
    assert still_samples >= 12


def test_lab_redundant_pours_stand_anywhere():
    seen = set()
    for seed in range(4):
        for demo in redundant("2+2", 8, np.random.default_rng(seed), profile="lab"):
            sequence = [t for _, t in actions(demo)]
            if "D" in sequence:
                seen.add(sequence.index("D"))
                assert sequence.index("B") < sequence.index("C")
    assert seen >= {0, 1, 2}


def test_lab_coffee_and_jam_are_labelled_and_vary():
    rng = np.random.default_rng(3)
    cups = coffee(1, 3, rng, profile="lab")
    for demo in cups:
        assert [a for a, _ in actions(demo)] == ["scoop", "pour"] * 3 + ["stir"]
    toasts = jam(3, rng, profile="lab")
    for demo in toasts:
        assert actions(demo) == [("scoop", "jar"), ("spread", "toast")]


def test_tracker_artefacts_at_their_rate():
    rng = np.random.default_rng(5)
    poses = np.tile(np.array([0.3, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0]), (60_000, 1))
    poses[:, 0] += np.arange(60_000) * 1e-6
    spiky = dataclasses.replace(LAB, hold_rate=0.0)
    jumps = np.linalg.norm(np.diff(artefacts(poses, spiky, rng)[:, :3], axis=0), axis=1)
    spikes = np.sum(jumps > 0.004) / 2
    assert spikes == pytest.approx(60_000 * LAB.spike_rate, rel=0.3)
    held = dataclasses.replace(LAB, spike_rate=0.0)
    repeats = np.sum(np.all(np.diff(artefacts(poses, held, rng), axis=0) == 0, axis=1))
    assert repeats == pytest.approx(60_000 * LAB.hold_rate * 2.0, rel=0.3)
    assert artefacts(poses, TIDY, rng) is poses

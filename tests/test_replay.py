"""Tests of execute_and_score, target moving and the ``python -m sim replay`` command."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from deduction import save_demonstrations
from sim.__main__ import main
from sim.demonstrators.jam import jam
from sim.robot.retiming import POUR_TILT, SPOON_EMPTY_TILT
from sim.task import replay, scoring
from sim.world import layout


@pytest.fixture(scope="module")
def jam_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("data") / "jam.npz"
    demos = jam(count=2, rng=np.random.default_rng(0))
    save_demonstrations(path, demos, metadata={"task": "jam", "targets": ["jar", "toast"]})
    return path


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def test_jam_demonstration_succeeds_on_the_robot_and_fails_moved(
        jam_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = _run(capsys, "replay", str(jam_file), "--demo", "0")
    result = json.loads(out)
    assert status == 0 and out.count("\n") == 1  # one JSON object
    assert result["success"] and result["dipped"] and result["coverage"] > 0.2
    assert result["execution"]["speed_violations"] == []
    assert result["execution"]["time_scale"] >= 1.0
    status, out, _ = _run(capsys, "replay", str(jam_file), "--demo", "0", "--move-targets")
    moved = json.loads(out)
    assert not moved["success"] and moved["coverage"] == 0.0
    assert moved["objects"]["jar"] != result["objects"]["jar"]


def test_coffee_demonstration_succeeds_on_the_robot_and_fails_with_b_moved() -> None:
    from sim.demonstrators.coffee import coffee

    demo = coffee(2, count=1, rng=np.random.default_rng(0))[0]
    labels = [str(s) for s in demo.labels]
    kinds = replay.intended_targets("coffee", {}, labels)
    assert kinds == ["C", "C", "D"]  # every scoop: two arrivals of C are scored
    poses = np.asarray(demo.poses)
    done = replay.execute_and_score("coffee", dict(demo.objects), poses, demo.rate,
                                    targets=kinds)
    assert done.success, done.scores
    assert done.scores["scooped_from"] == ["C", "C", "D"]
    assert done.scores["arrivals"] == ["C", "C", "D"]
    assert all(n >= scoring.COFFEE_MIN_GRANULES for n in done.scores["per_scoop_in_B"])
    assert done.scores["carried_into_B"]["E"] == 0
    moved = replay.move_targets("coffee", dict(demo.objects), kinds, np.random.default_rng(0))
    failed = replay.execute_and_score("coffee", moved, poses, demo.rate, targets=kinds)
    assert not failed.success
    assert sum(failed.scores["carried_into_B"].values()) <= 1 and not failed.scores["stirred"]


def test_pouring_demonstration_succeeds_on_the_robot_and_fails_moved(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from sim.demonstrators.pouring import pouring

    path = tmp_path / "pour.npz"
    demos = pouring(("B", "C"), "same", count=1, rng=np.random.default_rng(0))
    save_demonstrations(path, demos, metadata={"task": "pouring", "targets": ["B", "C"]})
    status, out, _ = _run(capsys, "replay", str(path), "--demo", "0")
    result = json.loads(out)
    assert status == 0 and result["success"], result
    assert min(result["received"]["B"], result["received"]["C"]) >= 8
    status, out, _ = _run(capsys, "replay", str(path), "--demo", "0", "--move-targets")
    moved = json.loads(out)
    assert not moved["success"]
    assert moved["received"]["B"] + moved["received"]["C"] < 8


def test_replay_refuses_a_demo_index_out_of_range(jam_file: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = _run(capsys, "replay", str(jam_file), "--demo", "5")
    assert status == 2 and out == ""
    assert "jam.npz" in err and "0..1" in err


def test_replay_refuses_a_file_without_a_task(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "untold.npz"
    save_demonstrations(path, jam(count=1, rng=np.random.default_rng(1)), metadata={})
    status, _, err = _run(capsys, "replay", str(path), "--demo", "0")
    assert status == 2 and "untold.npz" in err and "task" in err


def test_intended_targets_read_labels_first_then_metadata() -> None:
    labels = ["", "pour:C", "pour:C", "", "pour:B", "stir:B"]
    assert replay.intended_targets("pouring", {"targets": ["B", "C", "D"]}, labels) == ["C", "B"]
    assert replay.intended_targets("pouring", {"targets": ["B", "D"]}, None) == ["B", "D"]
    coffee = ["scoop:C", "pour:B", "scoop:C", "pour:B", "scoop:D", "stir:B"]
    # coffee: every scoop in order (task 2 scoops C twice; the scoring counts both)
    assert replay.intended_targets("coffee", {"targets": ["B"]}, coffee) == ["C", "C", "D"]
    assert replay.intended_targets("coffee", {"scoops": ["C", "C", "D"]}, None) == ["C", "C", "D"]
    assert replay.intended_targets("coffee", {"scoops": ["C", "D", "E"]}, None) == ["C", "D", "E"]
    assert replay.intended_targets("jam", {"targets": ["jar", "toast"]}, ["scoop:jar"]) is None


def test_moved_targets_stand_apart_from_everything_and_the_rest_stays() -> None:
    objects = {"B": (0.30, 0.10, 0, 0), "C": (0.30, -0.10, 0, 0), "D": (0.38, 0.0, 0, 0),
               "E": (0.25, -0.28, 0, 0)}
    moved = replay.move_targets("pouring", objects, ["B", "C"], np.random.default_rng(2))
    assert moved["D"] == objects["D"] and moved["E"] == objects["E"]
    for name in ("B", "C"):
        for old in ("B", "C"):  # away from both vacated places
            assert np.hypot(*np.subtract(moved[name][:2], objects[old][:2])) >= 0.12
        region = layout.POURING_REGION
        x, y = moved[name][:2]
        assert region.x_min - 0.1 <= x <= region.x_max + 0.1
        assert region.y_min - 0.1 <= y <= region.y_max + 0.1
    positions = np.array([p[:2] for p in moved.values()])
    gaps = np.linalg.norm(positions[:, None] - positions[None], axis=2) + np.eye(4)
    assert gaps.min() >= layout.POURING_SEPARATION
    again = replay.move_targets("pouring", objects, ["B", "C"], np.random.default_rng(2))
    assert again == moved


def test_execute_and_score_refuses_a_bad_trajectory() -> None:
    with pytest.raises(ValueError, match=r"\(L, 7\)"):
        replay.execute_and_score("jam", {"jar": (0.45, 0.15, 0, 0),
                                         "toast": (0.48, -0.06, 0, 0)}, np.zeros((5, 6)), 30.0)


def test_speed_limit_scale_brings_commands_within_table_4_2() -> None:
    from sim.robot.joint_trajectory import JointTrajectory
    from sim.robot.rv2a import MAX_JOINT_SPEED

    times = np.arange(10) / 141.0
    qd = np.zeros((10, 6))
    qd[3, 5] = 2.0 * MAX_JOINT_SPEED[5]
    trajectory = JointTrajectory(times=times, q=np.zeros((10, 6)), qd=qd)
    assert replay.speed_limit_scale(trajectory) == pytest.approx(2.2)
    qd[3, 5] = 10.0 * MAX_JOINT_SPEED[5]
    assert replay.speed_limit_scale(JointTrajectory(times, np.zeros((10, 6)), qd)) == 4.0


def test_replay_video_is_640x480_captioned_and_refuses_smaller(
        jam_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    import imageio.v2 as imageio

    from sim.world.render import CAPTION_HEIGHT

    out = tmp_path / "jam.mp4"
    status, _, err = _run(capsys, "replay", str(jam_file), "--demo", "0", "--video", str(out))
    assert status == 0, err
    with imageio.get_reader(out) as reader:
        frames = [frame for frame in reader]
    assert frames[0].shape == (480, 640, 3)
    bars = [frame[-int(CAPTION_HEIGHT * 480):].astype(int) for frame in frames]
    # the time changes in every caption; the action text changes between the labelled runs
    assert np.abs(bars[0] - bars[len(bars) // 2]).mean() > 0.5
    status, _, err = _run(capsys, "replay", str(jam_file), "--demo", "0", "--video",
                          str(out), "--video-size", "320x240")
    assert status == 2 and "at least 640x480" in err


def test_commanded_joints_refuses_an_unknown_retiming() -> None:
    with pytest.raises(ValueError, match="retiming must be one of"):
        replay.commanded_joints(np.zeros((3, 7)), 30.0, np.array([0, 0, 0, 1.0, 0, 0, 0]),
                                retiming="faster")


class _Timed(Exception):
    """Raised by the spy below once the execution has asked for its timing."""


@pytest.mark.parametrize("task, tilt", [("pouring", POUR_TILT), ("coffee", SPOON_EMPTY_TILT),
                                        ("jam", None)])
def test_the_spoon_is_emptied_at_the_pour_pace_and_the_knife_keeps_its_own(
        task: str, tilt: float | None, monkeypatch: pytest.MonkeyPatch) -> None:
    from sim.demonstrators.coffee import coffee
    from sim.demonstrators.pouring import pouring

    asked = []

    def spy(*args, **kwargs):
        asked.append(args[6] if len(args) > 6 else kwargs.get("slow_tilt"))
        raise _Timed

    monkeypatch.setattr(replay, "commanded_joints", spy)
    rng = np.random.default_rng(0)
    demo = {"pouring": lambda: pouring(("B", "C"), "same", count=1, rng=rng),
            "coffee": lambda: coffee(1, count=1, rng=rng),
            "jam": lambda: jam(count=1, rng=rng)}[task]()[0]
    targets = ["B", "C"] if task == "pouring" else None
    with pytest.raises(_Timed):
        replay.execute_and_score(task, dict(demo.objects), np.asarray(demo.poses), demo.rate,
                                 targets=targets)
    assert asked == [tilt] and replay.slow_tilt_of(task) == tilt


def test_a_lift_the_arm_cannot_reach_is_dropped_and_the_move_runs_as_generated(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # one jam demonstration as a single move (no delicate motion): lifted over the jar and
    # the toast it would not dip or spread; say the lifted samples are out of reach
    from sim.robot.joint_trajectory import TrajectoryUnreachableError
    from sim.robot.kinematics import ReachReport

    demo = jam(count=1, rng=np.random.default_rng(0))[0]
    poses = np.asarray(demo.poses)
    real, calls = replay.commanded_joints, []

    def reach_only_as_generated(tool_poses, *args, **kwargs):
        calls.append(tool_poses)
        moved = np.any(tool_poses != poses, axis=1)
        if moved.any():
            raise TrajectoryUnreachableError(
                "lifted out of reach", ReachReport(~moved, tuple("joint limit J3" if m else ""
                                                                 for m in moved)))
        return real(tool_poses, *args, **kwargs)

    monkeypatch.setattr(replay, "commanded_joints", reach_only_as_generated)
    outcome = replay.execute_and_score("jam", dict(demo.objects), poses, demo.rate,
                                       targets=["jar", "toast"], delicate=[],
                                       rng=np.random.default_rng(1))
    assert len(calls) == 2 and np.any(calls[0] != poses)  # lifted first, then as generated
    np.testing.assert_array_equal(calls[1], poses)
    assert outcome.success
    assert outcome.as_dict()["execution"]["move_lifts_m"] == [0.0]

"""Wall time to convert and execute a 6 s tool trajectory on the RV-2A alone.

Run as a script (prints medians)::

    .venv/bin/python tests/benchmarks/bench_execution.py

or through pytest-benchmark::

    .venv/bin/python -m pytest tests/benchmarks/bench_execution.py --benchmark-only
"""

from __future__ import annotations

import statistics
import time

import numpy as np

from sim.poses import matrix_to_pose, poses_to_matrices
from sim.robot import execution as ex
from sim.robot.inverse_kinematics import ik_batch
from sim.robot.kinematics import reachable
from sim.robot.resampling import COMMAND_RATE
from sim.robot.rv2a import HOME, JOINT_LOWER, JOINT_UPPER, forward_kinematics
from sim.robot.trajectory import tool_to_joint_trajectory

_DURATION = 6.0  # s, the brief's benchmark length
_RATE = 30.0  # Hz, demonstration rate (dissertation 4.1)
_GRASP = np.array([0.0, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0])  # tool 10 cm out along the flange axis
_REPEATS = 7


def six_second_tool_trajectory() -> np.ndarray:
    """Tool poses (181, 7) at 30 Hz: out and back between two configurations, rest to rest."""
    times = np.arange(int(_DURATION * _RATE) + 1) / _RATE
    blend = 0.5 - 0.5 * np.cos(2.0 * np.pi * times / _DURATION)
    start = np.deg2rad([-30.0, 10.0, 100.0, 10.0, 60.0, -30.0])
    end = np.deg2rad([40.0, 45.0, 130.0, -40.0, 90.0, 80.0])
    grasp = poses_to_matrices(_GRASP)[0]
    joints = start + blend[:, None] * (end - start)
    return np.array([matrix_to_pose(forward_kinematics(q) @ grasp) for q in joints])


def test_execute_six_seconds(benchmark) -> None:
    model, data = ex.load_robot_scene()
    trajectory = tool_to_joint_trajectory(six_second_tool_trajectory(), _RATE, _GRASP)
    result = benchmark(ex.execute, model, data, trajectory)
    assert np.all(result.tracking_rms_deg < 0.1)


def test_convert_six_seconds(benchmark) -> None:
    tool = six_second_tool_trajectory()
    trajectory = benchmark(tool_to_joint_trajectory, tool, _RATE, _GRASP)
    assert trajectory.times.size == int(_DURATION * COMMAND_RATE) + 1


def test_reachable_six_seconds(benchmark) -> None:
    report = benchmark(reachable, six_second_tool_trajectory(), _GRASP)
    assert report.all_reachable


def ik_accuracy(count: int = 20000) -> tuple[float, float, float]:
    """Worst position error (m) and rotation error (deg) of every IK solution of the flange
    poses of ``count`` seeded random joint vectors, and the batch IK time per pose (s)."""
    rng = np.random.default_rng(0)
    flanges = forward_kinematics(rng.uniform(JOINT_LOWER, JOINT_UPPER, (count, 6)))
    started = time.perf_counter()
    batch = ik_batch(flanges, HOME)
    per_pose = (time.perf_counter() - started) / count
    assert batch.valid.any(axis=1).all()
    solutions = batch.q[batch.valid]
    targets = np.repeat(flanges, batch.valid.sum(axis=1), axis=0)
    reached = forward_kinematics(solutions)
    position = float(np.abs(reached[:, :3, 3] - targets[:, :3, 3]).max())
    relative = np.swapaxes(reached[:, :3, :3], 1, 2) @ targets[:, :3, :3]
    cosine = (np.trace(relative, axis1=1, axis2=2) - 1.0) / 2.0
    rotation = float(np.rad2deg(np.arccos(np.clip(cosine, -1.0, 1.0))).max())
    return position, rotation, per_pose


def main() -> None:
    tool = six_second_tool_trajectory()
    reach = []
    for _ in range(_REPEATS):
        started = time.perf_counter()
        reachable(tool, _GRASP)
        reach.append(time.perf_counter() - started)
    model, data = ex.load_robot_scene()
    conversion, execution = [], []
    for _ in range(_REPEATS):
        started = time.perf_counter()
        trajectory = tool_to_joint_trajectory(tool, _RATE, _GRASP)
        conversion.append(time.perf_counter() - started)
        result = ex.execute(model, data, trajectory)
        execution.append(result.wall_time)
    median = statistics.median(execution)
    print(
        f"trajectory: {_DURATION:.0f} s, {trajectory.times.size} commands, "
        f"{result.substeps} substeps each"
    )
    print(
        f"convert (resample + IK) median of {_REPEATS}: "
        f"{statistics.median(conversion) * 1e3:.1f} ms"
    )
    print(
        f"execute median of {_REPEATS}: {median * 1e3:.1f} ms ({_DURATION / median:.0f}x real time)"
    )
    print(
        f"reachable() on the {len(tool)} samples at 30 Hz, median of {_REPEATS}: "
        f"{statistics.median(reach) * 1e3:.2f} ms"
    )
    position, rotation, per_pose = ik_accuracy()
    print(
        f"IK on 20000 random reachable poses: worst {position:.1e} m, {rotation:.1e} deg, "
        f"{per_pose * 1e6:.1f} us per pose (batch)"
    )
    print("tracking RMS deg:", np.round(result.tracking_rms_deg, 4).tolist())
    print("tracking max deg:", np.round(result.tracking_max_deg, 4).tolist())


if __name__ == "__main__":
    main()

"""Execute an RV-2A joint trajectory in a compiled MuJoCo model.

At every 7.1 ms command the position actuators get the commanded joint angles and the
velocity actuators the commanded joint velocities (``assets/rv2a/rv2a.xml``: force =
kp (q_ref - q) + kv (qd_ref - qd)), then the physics takes ``period / timestep`` substeps
(4 at the robot's 1/564 s). The model may hold more than the robot: a tool attached to the
flange, props, granules; an optional callback sees the state after every command.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from deduction.console import with_progress
from sim.robot.joint_trajectory import JointTrajectory
from sim.robot.speed import SpeedViolation, speed_violations

log = logging.getLogger(__name__)

ROBOT_SCENE = Path(__file__).resolve().parents[2] / "assets" / "rv2a" / "scene_robot.xml"
FLANGE_SITE = "flange"  # site name in assets/rv2a/rv2a.xml
_SUBSTEP_TOLERANCE = 1e-6  # relative; the command period must be a whole number of timesteps

StepCallback = Callable[[int, mujoco.MjModel, mujoco.MjData], None]


class ExecutionError(RuntimeError):
    """The simulation went wrong: non-finite state or a MuJoCo warning, or a bad model."""


@dataclass(frozen=True)
class RobotHandles:
    """Addresses of the RV-2A's joints, actuators and flange site in a compiled model.

    Attributes
    ----------
    qpos : ndarray of int, shape (6,)
        ``qpos`` address of joint1..joint6.
    dof : ndarray of int, shape (6,)
        ``qvel`` address of joint1..joint6.
    position_actuators : ndarray of int, shape (6,)
        Ids of the position actuators joint1..joint6.
    velocity_actuators : ndarray of int, shape (6,)
        Ids of the velocity actuators joint1_velocity..joint6_velocity.
    flange : int
        Id of the flange site.
    """

    qpos: np.ndarray
    dof: np.ndarray
    position_actuators: np.ndarray
    velocity_actuators: np.ndarray
    flange: int


def _named_id(model: mujoco.MjModel, kind: mujoco.mjtObj, name: str) -> int:
    index = mujoco.mj_name2id(model, kind, name)
    if index < 0:
        raise ExecutionError(
            f"the model has no {kind.name.removeprefix('mjOBJ_').lower()} named {name!r}; "
            "is the RV-2A (assets/rv2a/rv2a.xml) in it, and with which prefix?"
        )
    return index


def robot_handles(model: mujoco.MjModel, prefix: str = "") -> RobotHandles:
    """Find the RV-2A in ``model`` by its names (with ``prefix`` if it was attached with one)."""
    joints = [_named_id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{prefix}joint{i}") for i in range(1, 7)]
    actuator = mujoco.mjtObj.mjOBJ_ACTUATOR
    return RobotHandles(
        qpos=model.jnt_qposadr[joints].copy(),
        dof=model.jnt_dofadr[joints].copy(),
        position_actuators=np.array(
            [_named_id(model, actuator, f"{prefix}joint{i}") for i in range(1, 7)]
        ),
        velocity_actuators=np.array(
            [_named_id(model, actuator, f"{prefix}joint{i}_velocity") for i in range(1, 7)]
        ),
        flange=_named_id(model, mujoco.mjtObj.mjOBJ_SITE, f"{prefix}{FLANGE_SITE}"),
    )


def load_robot_scene() -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The RV-2A alone on the table (``assets/rv2a/scene_robot.xml``), data at ``home``."""
    model = mujoco.MjModel.from_xml_path(str(ROBOT_SCENE))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    return model, data


def set_configuration(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    q: np.ndarray,
    qd: np.ndarray | None = None,
    prefix: str = "",
) -> None:
    """Put the robot at joint angles ``q`` (rad) moving at ``qd`` (rad/s, default 0), servos
    holding there, and recompute the derived quantities (``mj_forward``)."""
    handles = robot_handles(model, prefix)
    velocity = np.zeros(6) if qd is None else np.asarray(qd, dtype=np.float64)
    data.qpos[handles.qpos] = q
    data.qvel[handles.dof] = velocity
    data.ctrl[handles.position_actuators] = q
    data.ctrl[handles.velocity_actuators] = velocity
    mujoco.mj_forward(model, data)


def site_pose(data: mujoco.MjData, site: int) -> np.ndarray:
    """Pose ``(7,)`` x, y, z, qw, qx, qy, qz of a site in the world frame (m, unit quaternion)."""
    quaternion = np.empty(4)
    mujoco.mju_mat2Quat(quaternion, data.site_xmat[site])
    return np.concatenate([data.site_xpos[site], quaternion])


def substeps_per_command(model: mujoco.MjModel, period: float) -> int:
    """Physics steps per command; refuses a timestep that does not divide ``period`` (s)."""
    steps = int(round(period / model.opt.timestep))
    if steps < 1 or abs(steps * model.opt.timestep - period) > _SUBSTEP_TOLERANCE * period:
        raise ExecutionError(
            f"model timestep {model.opt.timestep:.6g} s does not divide the command period "
            f"{period:.6g} s; use period / n (1/564 s gives 4 substeps at 141 Hz)"
        )
    return steps


@dataclass(frozen=True, eq=False)
class ExecutionResult:
    """What the robot did when executing a joint trajectory.

    Attributes
    ----------
    times : ndarray, shape (N,)
        Command times, s (those of the trajectory).
    q : ndarray, shape (N, 6)
        Achieved joint angles at the command times, rad.
    qd : ndarray, shape (N, 6)
        Achieved joint velocities at the command times, rad/s.
    flange_poses : ndarray, shape (N, 7)
        Achieved flange poses x, y, z, qw, qx, qy, qz (m, unit quaternion).
    tool_poses : ndarray, shape (N, 7) or None
        Achieved poses of the tool site, when one was named.
    tracking_rms_deg, tracking_max_deg : ndarray, shape (6,)
        RMS and largest |achieved - commanded| joint angle per joint, degrees.
    speed_violations : tuple of SpeedViolation
        Achieved joint speeds above Table 4.2, per joint.
    substeps : int
        Physics steps per command.
    wall_time : float
        Wall-clock time of the run, s.
    """

    times: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    flange_poses: np.ndarray
    tool_poses: np.ndarray | None
    tracking_rms_deg: np.ndarray
    tracking_max_deg: np.ndarray
    speed_violations: tuple[SpeedViolation, ...]
    substeps: int
    wall_time: float


def _warning_counts(data: mujoco.MjData) -> np.ndarray:
    return np.array(data.warning.number)


def _check_stable(data: mujoco.MjData, warnings_before: np.ndarray, step: int, t: float) -> None:
    if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()):
        raise ExecutionError(f"non-finite state at command {step} (t = {t:.4f} s)")
    new = np.flatnonzero(_warning_counts(data) > warnings_before)
    if new.size:
        names = ", ".join(mujoco.mjtWarning(int(i)).name for i in new)
        raise ExecutionError(f"MuJoCo warning {names} at command {step} (t = {t:.4f} s)")


def _update_poses(model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """The poses of ``data``'s state: kinematics, centres of mass (for tracking cameras),
    cameras and lights, without the collision and constraint stages of ``mj_forward``."""
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_camlight(model, data)


def execute(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    trajectory: JointTrajectory,
    tool_site: str | None = None,
    prefix: str = "",
    callback: StepCallback | None = None,
    interpolate: bool = True,
    progress: bool = False,
) -> ExecutionResult:
    """Run ``trajectory`` on the RV-2A in ``model`` / ``data``.

    The robot is first put at the trajectory's first sample (:func:`set_configuration`; the
    rest of the state, e.g. props and granules, is left as it is). Then for each following
    command ``k`` the physics steps one command period from ``times[k-1]`` to ``times[k]``
    and the state at ``times[k]`` is compared with command ``k``. During that period the
    servos follow the line from command ``k-1`` to command ``k`` (first-order hold, the
    reference at the start of each substep), or hold command ``k`` (``interpolate=False``).

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
        A compiled model containing the RV-2A and its data (modified in place).
    trajectory : JointTrajectory
        Joint commands at a fixed rate (141 Hz from :mod:`sim.robot.trajectory`).
    tool_site : str, optional
        Full name of a site whose achieved pose is recorded (e.g. the held tool's frame).
    prefix : str
        Name prefix the robot was attached with.
    callback : callable(step, model, data), optional
        Called after every command step (``step`` = 1..N-1) for scoring or recording, with
        the poses in ``data`` (``xpos``, ``xquat``, geoms, sites, cameras, lights) those of the
        state at ``times[step]``; contacts and forces are those of the last substep.
    interpolate : bool
        Interpolate the servo references within a command period (first-order hold). Without
        it the references jump to each new command (zero-order hold), which lags more.
    progress : bool
        Word of progress: a bar on a terminal, a line now and then in a log
        (``deduction.console.steps``).

    Returns
    -------
    ExecutionResult

    Raises
    ------
    ExecutionError
        When the state becomes non-finite or MuJoCo raises any warning, naming the command.
    """
    started = time.perf_counter()
    handles = robot_handles(model, prefix)
    tool = None if tool_site is None else _named_id(model, mujoco.mjtObj.mjOBJ_SITE, tool_site)
    steps = np.diff(trajectory.times)
    uneven = np.flatnonzero(np.abs(steps - steps[0]) > _SUBSTEP_TOLERANCE * steps[0])
    if uneven.size:
        raise ExecutionError(
            f"trajectory commands must be evenly spaced; the step to command {uneven[0] + 1} is "
            f"{steps[uneven[0]]:.6g} s, the first {steps[0]:.6g} s"
        )
    substeps = substeps_per_command(model, trajectory.period)
    count = trajectory.times.size
    # Servo references at the start of each substep of command k (from command k-1 to k),
    # shape (N-1, substeps, 6).
    fractions = (np.arange(substeps) / substeps if interpolate else np.ones(substeps))[:, None]
    q_refs = trajectory.q[:-1, None] + fractions * np.diff(trajectory.q, axis=0)[:, None]
    qd_refs = trajectory.qd[:-1, None] + fractions * np.diff(trajectory.qd, axis=0)[:, None]
    q = np.empty((count, 6))
    qd = np.empty((count, 6))
    flange_poses = np.empty((count, 7))
    tool_poses = None if tool is None else np.empty((count, 7))

    set_configuration(model, data, trajectory.q[0], trajectory.qd[0], prefix)
    warnings_before = _warning_counts(data)
    for step in with_progress(range(count), desc="execute", enabled=progress, logger=log):
        if step > 0:
            for q_ref, qd_ref in zip(q_refs[step - 1], qd_refs[step - 1], strict=True):
                data.ctrl[handles.position_actuators] = q_ref
                data.ctrl[handles.velocity_actuators] = qd_ref
                mujoco.mj_step(model, data)
            # Poses of the new state (bodies, geoms, sites, cameras, lights) for the callback
            # and the records below; no collision or constraint solve, which the next
            # mj_step repeats anyway (leaves the state, hence the run, bit-identical to a
            # full mj_forward at a fifth of the physics cost).
            _update_poses(model, data)
            _check_stable(data, warnings_before, step, float(trajectory.times[step]))
            if callback is not None:
                callback(step, model, data)
        q[step] = data.qpos[handles.qpos]
        qd[step] = data.qvel[handles.dof]
        flange_poses[step] = site_pose(data, handles.flange)
        if tool_poses is not None:
            tool_poses[step] = site_pose(data, tool)

    error_deg = np.rad2deg(np.abs(q - trajectory.q))
    return ExecutionResult(
        times=trajectory.times,
        q=q,
        qd=qd,
        flange_poses=flange_poses,
        tool_poses=tool_poses,
        tracking_rms_deg=np.sqrt(np.mean(error_deg**2, axis=0)),
        tracking_max_deg=error_deg.max(axis=0),
        speed_violations=speed_violations(qd),
        substeps=substeps,
        wall_time=time.perf_counter() - started,
    )

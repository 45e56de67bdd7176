"""The MuJoCo environment all ToolHandling tasks share: the RV-2A holding a task's tool.

Why ``gymnasium.Env`` and not ``gymnasium.envs.mujoco.MujocoEnv``: every reset samples a new
table (the demonstrators' layouts) and :func:`sim.world.scene.build_scene` composes and compiles
that scene in memory, with the held tool attached at the flange; ``MujocoEnv`` wants one
model file for the env's lifetime. The step follows :func:`sim.robot.execution.execute` (one 141 Hz
command, 4 substeps of 1/564 s, first-order hold of the servo references, the reference
velocity fed forward) and the reward comes from the task monitors of :mod:`sim.task.scoring`.
"""

from __future__ import annotations

from typing import Any, ClassVar

import gymnasium
import mujoco
import numpy as np

from sim import demonstrators
from sim.envs import arguments
from sim.envs.actions import (
    ActionType,
    action_space,
    apply_tool_delta,
    commanded_tool_pose,
    limit_speed,
)
from sim.envs.assessment import Assessment
from sim.envs.frames import EnvironmentFrames
from sim.envs.observations import IMAGE_KEY, cast, observation_space
from sim.envs.start import ENVIRONMENT_TYPES, sample_start
from sim.poses import yaw_angle
from sim.robot import grasps
from sim.robot.execution import (
    ExecutionError,
    robot_handles,
    set_configuration,
    site_pose,
    substeps_per_command,
)
from sim.robot.resampling import COMMAND_RATE
from sim.task import scoring
from sim.task.replay import SETTLE_BEFORE, fixed_props
from sim.world import props
from sim.world import scene as scenes

RENDER_FPS = COMMAND_RATE  # Hz, one frame per step at frame_skip=1; an instance's is its own


class ToolHandlingEnv(EnvironmentFrames, gymnasium.Env):
    """Base of the ToolHandling environments; the task classes document the interface."""

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["rgb_array", "human"],
                                          "render_fps": RENDER_FPS}
    task: ClassVar[str]
    progress_names: ClassVar[tuple[str, ...]]

    def __init__(self, *, action_type: ActionType, joint_speed_limit: bool, success_reward: float,
                 render_mode: str | None, width: int, height: int, camera: str,
                 frame_skip: int = 1, observation_dtype: str = "float64",
                 image_size: tuple[int, int] | None = None) -> None:
        checked = arguments.check_common(
            action_type=action_type, joint_speed_limit=joint_speed_limit,
            success_reward=success_reward, render_mode=render_mode,
            render_modes=self.metadata["render_modes"], width=width, height=height, camera=camera,
            frame_skip=frame_skip, observation_dtype=observation_dtype, image_size=image_size)
        self.action_type, self.joint_speed_limit = action_type, checked["joint_speed_limit"]
        self.success_reward, self.render_mode = checked["success_reward"], render_mode
        self.width, self.height, self.camera = checked["width"], checked["height"], camera
        self.frame_skip: int = checked["frame_skip"]
        self.control_rate = COMMAND_RATE / self.frame_skip  # Hz, steps per second
        self.observation_dtype: np.dtype = checked["observation_dtype"]
        self.image_size: tuple[int, int] | None = checked["image_size"]
        # one frame per step: RecordVideo and HumanRendering play the steps at real time
        self.metadata = {**type(self).metadata, "render_fps": self.control_rate}
        if render_mode == "human":
            from sim.world.viewer import require_display

            require_display()  # one line where no window can open, before any work
        self.tool = grasps.held_tool(self.task)
        self.object_names: tuple[str, ...] = props.TASK_OBJECTS[self.task]
        self.action_space = action_space(action_type)
        self.observation_space = observation_space(
            len(self.object_names), len(self.progress_names), self.observation_dtype,
            self.image_size)
        self.scene: scenes.Scene | None = None
        self.data: mujoco.MjData | None = None
        self.environment: demonstrators.Environment | None = None
        self.refused_tables = 0  # tables sim.envs.start refused before the current episode's
        self._frames = None  # sim.envs.frames.SceneFrames of render(), then of the image
        self._image_frames = None
        self._viewer = None  # sim.world.viewer.LiveViewer in "human" mode
        self._state = 0  # counts the physics states shown, so that each renders once

    @property
    def dt(self) -> float:
        """Seconds of one step: ``frame_skip`` commands of 1/141 s."""
        return self.frame_skip / COMMAND_RATE

    # --- task hooks -------------------------------------------------------------------
    def _build(self, objects: dict[str, tuple[float, ...]]) -> scenes.Scene:
        """Compose the scene of ``objects`` (the task classes add their granule options)."""
        return scenes.build_scene(self.task, objects, fixed=fixed_props(self.task))

    def _begin_episode(self, scene: scenes.Scene) -> scoring.Monitor:
        """Start the scoring of a new episode; returns the task's monitor."""
        return scoring.make_monitor(scene)

    def _assess(self, outcome: scoring.TaskOutcome) -> Assessment:
        raise NotImplementedError

    # --- gymnasium API ----------------------------------------------------------------
    @property
    def model(self) -> mujoco.MjModel:
        """The compiled model of the current episode (a new one at every reset)."""
        if self.scene is None:
            raise gymnasium.error.ResetNeeded("call reset() before using the model")
        return self.scene.model

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """Sample a new table as the demonstrators do, hold the tool at its resting pose.

        ``options={"environment": table}`` starts on a given table instead (an environment of
        ``sim.demonstrators``, e.g. ``sample_environment(task, rng)`` or one rebuilt from a
        demonstration's objects and tool rest place); an object outside its placement region
        (grown by ``sim.envs.arguments.PLACEMENT_MARGIN``) is refused, naming it.
        """
        given = arguments.given_environment(options)
        if given is not None:
            arguments.check_table(self.task, given, self.object_names,
                                  ENVIRONMENT_TYPES[self.task])
        super().reset(seed=seed)
        self._close_frames()
        start = sample_start(self.task, self._build, self.np_random, given)
        self.environment, self.scene = start.environment, start.scene
        self.refused_tables = start.refused
        self.data = mujoco.MjData(self.scene.model)
        self._handles = robot_handles(self.scene.model)
        self._substeps = substeps_per_command(self.scene.model, 1.0 / COMMAND_RATE)
        self._tool_site = self.scene.model.site(scenes.TOOL_SITE).id
        set_configuration(self.scene.model, self.data, start.q)
        if self.scene.granule_bodies.size:
            scenes.place_granules(self.scene, self.data)
            for _ in range(int(round(SETTLE_BEFORE * COMMAND_RATE))):  # granules come to rest
                mujoco.mj_step(self.scene.model, self.data, nstep=self._substeps)
        self.data.time = 0.0
        self._warnings = np.array([w.number for w in self.data.warning])
        self._command = start.q.copy()
        self._tool_command = commanded_tool_pose(start.q, self.tool)  # not the sagging achieved one
        self._steps, self._terminated, self._warned_terminated = 0, False, False
        self._monitor = self._begin_episode(self.scene)
        self._assessment = self._assess(self._monitor.outcome(self.data))
        if self.render_mode == "human":
            self.render()
        return self._observation(), self._info({}, clipped=False, reachable=True)

    def step(self, action: np.ndarray) -> tuple[dict[str, np.ndarray], float, bool, bool,
                                                dict[str, Any]]:
        """Command the next joint angles for ``frame_skip`` 7.1 ms periods and score the physics.

        ``"joint_position"``: the commands move along the line from the previous command to
        the action, reaching it at the step's last command (the speed limit allows
        ``frame_skip`` periods). ``"tool_delta"``: the delta is applied at every command. The
        step ends early on the command on which the task succeeds. A step after the episode
        terminated (without ``reset``) still moves the arm, pays no reward, keeps
        ``terminated=True`` and warns once per episode.
        """
        if self.scene is None or self.data is None:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        if self.frame_skip == 1:
            target, clipped, reachable = self._target(action)
            self._advance(target)
            return self._score(clipped=clipped, reachable=reachable)
        before, start = self._assessment, self._command
        line, clipped, reachable = start, False, True
        if self.action_type == "joint_position":
            line, clipped, reachable = self._target(action, periods=self.frame_skip)
        commands = 0
        for k in range(1, self.frame_skip + 1):
            if self.action_type == "tool_delta":
                target, limited, reached = self._target(action)
                clipped, reachable = clipped or limited, reachable and reached
            else:
                target = start + (k / self.frame_skip) * (line - start)
            self._advance(target)
            commands += 1
            self._observe()
            if self._assessment.success:
                break
        return self._result(before, clipped=clipped, reachable=reachable, commands=commands)

    # The three parts of a step, which sim.envs.control runs as dm_control's Task.before_step,
    # Physics.step and Task.after_step.
    def _target(self, action: np.ndarray, periods: int = 1) -> tuple[np.ndarray, bool, bool]:
        """The joint command (6,) rad of ``action``, whether the speed limit clipped it and
        whether its tool pose was reachable (``"tool_delta"``). ``periods``: the command
        periods a joint-position target may take (the end of a ``frame_skip`` step's line);
        a tool delta is one command's (and moves the commanded tool pose)."""
        action = np.asarray(action, dtype=np.float64)
        if action.shape != self.action_space.shape or not np.isfinite(action).all():
            raise ValueError(f"action must be a finite array of shape {self.action_space.shape}; "
                             f"got {np.array2string(action, precision=4)}")
        reachable = True
        if self.action_type == "tool_delta":
            command = apply_tool_delta(action, self._tool_command, self._command, self.tool)
            target, reachable, self._tool_command = command.q, command.reachable, command.tool_pose
        else:
            target = np.clip(action, self.action_space.low, self.action_space.high)
        clipped = False
        if self.joint_speed_limit:
            target, clipped = limit_speed(target, self._command, periods=periods)
        return target, clipped, reachable

    def _observe(self) -> None:
        """Score the physics after one command (the monitors keep what happened)."""
        self._monitor.observe(self.data)
        self._assessment = self._assess(self._monitor.outcome(self.data))

    def _score(self, *, clipped: bool, reachable: bool) -> tuple[dict[str, np.ndarray], float,
                                                                 bool, bool, dict[str, Any]]:
        """Score the physics after a command: the return value of :meth:`step`."""
        before = self._assessment
        self._observe()
        return self._result(before, clipped=clipped, reachable=reachable, commands=1)

    def _result(self, before: Assessment, *, clipped: bool, reachable: bool, commands: int
                ) -> tuple[dict[str, np.ndarray], float, bool, bool, dict[str, Any]]:
        """The return value of :meth:`step` since the assessment ``before`` it."""
        terms = {name: value - before.potential[name]
                 for name, value in self._assessment.potential.items()}
        terms["success"] = self.success_reward if self._assessment.success else 0.0
        if self._terminated:  # the episode is over: nothing more to earn (or lose)
            if not self._warned_terminated:
                self._warned_terminated = True
                gymnasium.logger.warn(f"{type(self).__name__}.step() after the episode "
                                      "terminated: no reward until reset()")
            terms = dict.fromkeys(terms, 0.0)
        self._terminated = self._terminated or self._assessment.success
        reward = float(sum(terms.values()))
        if self.render_mode == "human":
            self.render()
        info = self._info(terms, clipped=clipped, reachable=reachable)
        info["commands"] = commands
        return self._observation(), reward, self._terminated, False, info

    def _advance(self, target: np.ndarray) -> None:
        """One command period from the previous command to ``target`` (execution's law)."""
        model, data, handles = self.scene.model, self.data, self._handles
        previous = self._command
        velocity = (target - previous) * COMMAND_RATE
        for fraction in np.arange(self._substeps) / self._substeps:
            data.ctrl[handles.position_actuators] = previous + fraction * (target - previous)
            data.ctrl[handles.velocity_actuators] = velocity
            mujoco.mj_step(model, data)
        # Positions, orientations and geom frames of the new state: all the observation, the
        # monitors and the renderer read (a full mj_forward would cost a quarter of a step).
        mujoco.mj_kinematics(model, data)
        self._command = target
        self._steps += 1
        self._state += 1
        if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()):
            raise ExecutionError(f"{type(self).__name__}: non-finite state at step {self._steps}")
        warnings = np.array([w.number for w in data.warning])
        if np.any(warnings > self._warnings):
            new = np.flatnonzero(warnings > self._warnings)
            names = [mujoco.mjtWarning(int(i)).name for i in new]
            raise ExecutionError(f"{type(self).__name__}: MuJoCo warning {', '.join(names)} at "
                                 f"step {self._steps}")

    def _observation(self) -> dict[str, np.ndarray]:
        data, scene = self.data, self.scene
        objects = np.empty((len(self.object_names), 4))
        for row, name in enumerate(self.object_names):
            body = scene.object_body(name)
            objects[row] = [*data.xpos[body], yaw_angle(data.xquat[body])]
        values = {
            "joint_pos": data.qpos[self._handles.qpos].copy(),
            "joint_vel": data.qvel[self._handles.dof].copy(),
            "tool_pose": self._tool_pose(),
            "object_poses": objects,
            "progress": self._assessment.progress.astype(np.float64, copy=True),
        }
        values = cast(values, self.observation_dtype)
        if self.image_size is not None:
            values[IMAGE_KEY] = self._image()
        return values

    def _tool_pose(self) -> np.ndarray:
        """Achieved pose of the held tool's frame, (7,), its quaternion renormalised."""
        pose = site_pose(self.data, self._tool_site)
        pose[3:] = np.clip(pose[3:] / np.linalg.norm(pose[3:]), -1.0, 1.0)
        return pose

    def _info(self, terms: dict[str, float], *, clipped: bool, reachable: bool) -> dict[str, Any]:
        return {
            "success": self._assessment.success,
            "scores": self._assessment.scores,
            "reward_terms": terms,
            "time": self._steps / COMMAND_RATE,  # s, commands so far at 141 Hz
            "command": self._command.copy(),
            "speed_limited": clipped,
            "reachable": reachable,
        }

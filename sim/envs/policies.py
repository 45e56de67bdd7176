"""Policies that play a tool-pose trajectory in a ToolHandling environment.

:class:`DeducedTrajectoryPolicy` is the method of the dissertation as a policy: at every
reset it generates the deduced intention's trajectory for the table it observes
(``deduction.generate``, from the tool's resting pose back to it; its move motions lifted
over the props in their way, ``sim.world.clearance``), turns it into RV-2A joint
commands at 141 Hz timed as ``sim.task.replay.execute_and_score`` times them
(``sim.task.replay.commanded_joints``: the grasp offset, inverse kinematics nearest the
robot's configuration, TOPP-RA under Table 4.2's joint speeds and the accelerations, the pours
and the spoon's empties at most 1/POUR_PACE of the person's pace, ``sim.task.replay.slow_tilt_of``),
and returns one command per step.
:class:`ToolTrajectoryPolicy` plays a given trajectory (e.g. a demonstration).

A trajectory is commanded as it is given or generated, never corrected. What a deduction
learned from people whose tracker had an unmapped metal field (the ``stress`` people,
``sim.demonstrators.profiles``) is in that tracker's frame: give that profile as ``tracker``
and the policy observes the table as the tracker would (the objects and the tool's pose
through the field, ``sim.demonstrators.tracker.seen_by_tracker``), as the lab's robot would.
Without a field, or where the lab mapped it (its recordings were corrected before the
deduction, ``sim.demonstrators.tracker.corrected``), the observation is used as it is; the
default (None) and the ``lab`` and ``tidy`` people have no field.

Both need ``action_type="joint_position"`` and read only the observation, so they work
through wrappers that keep the observation a ``Dict``::

    policy = DeducedTrajectoryPolicy(deduction.deduce(demos), "pouring")
    observation, info = env.reset(seed=0)
    policy.reset(observation)
    while not policy.finished:
        observation, reward, terminated, truncated, info = env.step(policy(observation))
        if terminated or truncated:
            break
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from deduction import BACKGROUND, Deduction, ordered_trajectory
from sim.demonstrators.profiles import Profile, profile_of
from sim.demonstrators.tracker import objects_seen_by_tracker, seen_by_tracker
from sim.poses import same_hemisphere
from sim.robot import grasps
from sim.robot.resampling import COMMAND_RATE
from sim.task.replay import SETTLE_AFTER, commanded_joints, fixed_props, slow_tilt_of
from sim.world import props
from sim.world.clearance import lift_moves_in_scene
from sim.world.scene import build_scene


class ToolTrajectoryPolicy:
    """Plays a tool-pose trajectory as joint-position actions, then holds the last command.

    Parameters
    ----------
    task : str
        "pouring", "coffee" or "jam": which tool is held (its grasp offset) and which
        objects the observation's ``object_poses`` rows are.
    tool_poses : ndarray, shape (L, 7), optional
        The trajectory to play at every episode (tool frame poses x, y, z, qw, qx, qy, qz);
        subclasses plan one per episode instead (:meth:`plan`).
    rate : float
        Sampling rate of the tool trajectory, Hz (30 for demonstrations and generations).
    hold : float
        Seconds the last command is held before :attr:`finished` (granules land and rest).
    slow_to_limits : bool
        Time the trajectory for the arm as the experiments do (``sim.task.replay.
        commanded_joints`` with the task's ``slow_tilt_of``: TOPP-RA under the joint limits,
        never faster than ``rate``, emptying at the pour pace); :attr:`time_scale` is the
        execution's length over the trajectory's. False: commanded at ``rate`` as it is.
    tracker : str or Profile, optional
        The people profile ("lab", "tidy", "stress" or a ``Profile``) whose tracker recorded
        the demonstrations a plan is learned from: a subclass observes the table through its
        unmapped field (module docstring). Poses are always played as given.
    """

    def __init__(self, task: str, tool_poses: np.ndarray | None = None, rate: float = 30.0,
                 hold: float = SETTLE_AFTER, slow_to_limits: bool = True,
                 tracker: str | Profile | None = None) -> None:
        self.tracker = None if tracker is None else profile_of(tracker)
        self.tool = grasps.held_tool(task)
        self.task, self.rate, self.hold = task, float(rate), float(hold)
        self.slow_to_limits = slow_to_limits
        self.time_scale = 1.0
        self.object_names: tuple[str, ...] = props.TASK_OBJECTS[task]
        self._tool_poses = None if tool_poses is None else np.asarray(tool_poses, dtype=np.float64)
        self._commands: np.ndarray | None = None
        self._next = 0
        # 141 Hz commands per environment step (the env's frame_skip; run_episode sets it):
        # each action is the last command of its step, the env interpolates the ones between
        self.frame_skip = 1

    def objects(self, observation: Mapping[str, np.ndarray]) -> dict[str, tuple[float, ...]]:
        """The observed object poses by name, ``{name: (x, y, z, yaw)}``."""
        rows = np.asarray(observation["object_poses"])
        if rows.shape != (len(self.object_names), 4):
            raise ValueError(f"object_poses must have shape ({len(self.object_names)}, 4) for the "
                             f"{self.task} task (objects {self.object_names}); got {rows.shape}")
        return {name: tuple(float(v) for v in row) for name, row in zip(self.object_names, rows,
                                                                         strict=True)}

    def plan(self, observation: Mapping[str, np.ndarray]) -> np.ndarray:
        """The tool trajectory (L, 7) at :attr:`rate` to play in the observed episode: the
        given ``tool_poses`` (a copy), commanded as they are."""
        if self._tool_poses is None:
            raise ValueError("ToolTrajectoryPolicy needs tool_poses (or a subclass's plan())")
        return self._tool_poses.copy()

    def reset(self, observation: Mapping[str, np.ndarray]) -> np.ndarray:
        """Plan for the episode that starts at ``observation``; returns the joint commands.

        Returns
        -------
        ndarray, shape (N, 6)
            Joint commands at 141 Hz, rad; the first is the robot's configuration.

        Raises
        ------
        sim.robot.trajectory.TrajectoryUnreachableError
            When the arm cannot follow the planned trajectory (its report says where).
        """
        poses, seed = self.plan(observation), np.asarray(observation["joint_pos"])
        joints, self.time_scale = commanded_joints(poses, self.rate, self.tool.tool_in_flange,
                                                   seed, self.slow_to_limits,
                                                   slow_tilt=slow_tilt_of(self.task))
        self._commands = np.array(joints.q)
        self._next = 1  # command 0 is where the robot already stands
        return self._commands

    @property
    def finished(self) -> bool:
        """Every command was given and the last one held for ``hold`` seconds."""
        if self._commands is None:
            return False
        return self._next >= len(self._commands) + int(round(self.hold * COMMAND_RATE))

    def __call__(self, observation: Mapping[str, np.ndarray]) -> np.ndarray:
        """The next joint-position action, shape (6,), rad."""
        if self._commands is None:
            raise RuntimeError("call reset(observation) at the start of every episode")
        last = self._next + self.frame_skip - 1
        action = self._commands[min(last, len(self._commands) - 1)].copy()
        self._next += self.frame_skip
        return action


class DeducedTrajectoryPolicy(ToolTrajectoryPolicy):
    """Plays the trajectory generated from a deduced intention for each observed table.

    Parameters
    ----------
    result : deduction.Deduction
        The deduction (``deduction.deduce`` on demonstrations of the same task).
    task : str
        "pouring", "coffee" or "jam".
    hold : float
        Seconds the last command is held before :attr:`finished`.
    slow_to_limits : bool
        Slow the trajectory down to the joint speed limits (see :class:`ToolTrajectoryPolicy`).
    clear_moves : bool
        Lift the generated move motions over the props in their way
        (``sim.world.clearance.lift_moves``), as ``experiments robot-success`` executes them.
    tracker : str or Profile, optional
        The profile of the people the deduction learned from (module docstring): with an
        unmapped field the table is observed through it; the generated trajectory is
        commanded as generated (its moves lifted over the props).
    """

    def __init__(self, result: Deduction, task: str, hold: float = SETTLE_AFTER,
                 slow_to_limits: bool = True, clear_moves: bool = True,
                 tracker: str | Profile | None = None) -> None:
        super().__init__(task, rate=result.validating.rate, hold=hold,
                         slow_to_limits=slow_to_limits, tracker=tracker)
        self.clear_moves = clear_moves
        unknown = set(result.object_names) - set(self.object_names) - {BACKGROUND}
        if unknown:
            raise ValueError(f"the deduction knows objects {sorted(unknown)} that the {task} "
                             f"environment does not observe ({self.object_names})")
        self.result = result
        self.trajectory: np.ndarray | None = None

    def plan(self, observation: Mapping[str, np.ndarray]) -> np.ndarray:
        """``deduction.generate`` for the observed objects, from the tool's pose back to it
        (its quaternion on the validating demonstration's side, ``sim.poses.same_hemisphere``),
        the table seen as the :attr:`tracker` would see it (module docstring), commanded as
        generated, with the moves lifted clear of the props (``clear_moves``) where they
        stand."""
        validating = np.asarray(self.result.validating.poses)
        observed = np.asarray(observation["tool_pose"], dtype=np.float64)[None]
        start = same_hemisphere(seen_by_tracker(observed, self.tracker)[0], validating[0])
        standing = self.objects(observation)
        objects = objects_seen_by_tracker(standing, self.tracker)
        end = same_hemisphere(start, validating[-1])
        done = ordered_trajectory(self.result, objects, start, end)  # V*'s order
        trajectory = done.poses
        if self.clear_moves:
            scene = build_scene(self.task, standing, fixed=fixed_props(self.task), robot=False,
                                granules=False)
            # the delicate motions where they lie in the generated trajectory (its joins
            # make it longer than V*, so V*'s own sample indices would miss them)
            trajectory = lift_moves_in_scene(scene, trajectory, done.delicate,
                                             on_background=done.on_background).poses
        self.trajectory = trajectory
        return self.trajectory

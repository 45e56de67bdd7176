"""The ToolHandling tasks as dm_env environments (``dm_control.rl.control``), same physics.

    from sim.envs import control
    env = control.load("pouring", seed=0, cups=3)        # or "ToolHandling/Pouring-v2"
    timestep = env.reset()                               # dm_env.TimeStep, step_type FIRST
    while not timestep.last():
        timestep = env.step(policy(timestep.observation))
    env.task.info["reward_terms"], env.physics.named.data.qpos["joint1"]

Each environment is a ``dm_control.rl.control.Environment`` over a :class:`ToolHandlingTask`
and a :class:`ToolHandlingPhysics`. The task holds the gymnasium environment of the same
task (``sim.envs.pouring.PouringEnv`` etc., built with the same keyword arguments) and runs
its step in dm_control's three parts: ``before_step`` turns the action into the joint
command (``ToolHandlingEnv._target``: the tool-delta IK, the joint speed limit),
``physics.step`` runs the RV-2A's command law on the episode's compiled model
(``ToolHandlingEnv._advance``: 4 substeps of 1/564 s, first-order hold of the servo
references), ``after_step`` scores it (``ToolHandlingEnv._score``). So the spaces, the
reward terms, the physics and the seeding are the gymnasium environment's, by construction:
``load(task, seed=s)`` runs the episodes of ``gymnasium.make(id).reset(seed=s)`` and the
resets after it. The physics wraps the episode's own ``MjModel``/``MjData`` (shared, not
copied; a new model at every reset, as the gymnasium environment builds one per table).

Differences of the dm_env protocol: a success ends the episode with discount 0 and the
time limit (the registration's ``max_episode_steps``) with discount 1 (on the last step
dm_control gives 1 even when it also succeeds); the step after a ``LAST`` starts a new
episode; ``info`` is not part of a ``TimeStep`` and is kept as ``env.task.info``.
"""

from __future__ import annotations

import collections
import importlib
from typing import Any

import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco import wrapper
from dm_control.rl import control as rl_control
from dm_env import specs
from gymnasium import spaces

from sim.envs import ENVIRONMENTS
from sim.envs.base import ToolHandlingEnv
from sim.envs.frames import VIEW_EXTENT
from sim.robot.execution import load_robot_scene, substeps_per_command
from sim.robot.resampling import COMMAND_RATE

# Task names and the ids they stand for (sim.envs.ENVIRONMENTS).
TASK_IDS: dict[str, str] = {"pouring": "ToolHandling/Pouring-v2",
                            "coffee": "ToolHandling/Coffee-v2",
                            "jam": "ToolHandling/FruitJam-v2"}
Seed = int | np.random.Generator | None


class ToolHandlingPhysics(dm_mujoco.Physics):
    """A dm_control ``Physics`` over the current episode of a ToolHandling gymnasium env.

    ``set_control`` takes the next joint command (6,) rad; ``step`` runs one command period
    of the RV-2A's law on the episode's model and data (those of the gymnasium environment,
    shared). Named indexing (``physics.named.data.qpos["joint1"]``) and ``physics.render``
    work as for any dm_control physics; both refer to the current episode's model.
    """

    _env: ToolHandlingEnv | None = None
    _target: np.ndarray | None = None

    @classmethod
    def of_robot(cls) -> ToolHandlingPhysics:
        """The physics of the RV-2A alone (``assets/rv2a/scene_robot.xml``) until ``attach``."""
        model, _ = load_robot_scene()
        return cls.from_model(wrapper.MjModel(model))

    def attach(self, env: ToolHandlingEnv) -> None:
        """Point at ``env``'s current episode (after its ``reset``): its model and data."""
        substeps = substeps_per_command(env.model, 1.0 / COMMAND_RATE)
        if substeps != self.substeps:
            raise ValueError(f"{type(env).__name__}: the episode's model takes {substeps} "
                             f"substeps per command, the environment was made for "
                             f"{self.substeps}")
        self._env, self._target = env, None
        # The clipping planes of the env's own frames (sim.envs.frames: the parked granules
        # stretch the extent; the env caps it on its render-time copy, dm_control renders
        # this model itself); visualisation only.
        env.model.stat.extent = min(env.model.stat.extent, VIEW_EXTENT)
        self._reload_from_data(wrapper.MjData(env.data))

    @property
    def substeps(self) -> int:
        """Physics steps per 141 Hz command (4 at 1/564 s)."""
        return substeps_per_command(self.model.ptr, 1.0 / COMMAND_RATE)

    def set_control(self, control: np.ndarray) -> None:
        """Set the joint command (6,) rad that the next ``step`` moves to."""
        target = np.asarray(control, dtype=np.float64)
        if target.shape != (6,) or not np.isfinite(target).all():
            raise ValueError(f"the joint command must be 6 finite angles (rad); got "
                             f"{np.array2string(target, precision=4)}")
        self._target = target.copy()

    def step(self, nstep: int = 1) -> None:
        """One command period (``nstep`` must be :attr:`substeps`) to the set command."""
        if self._env is None or self._target is None:
            raise RuntimeError("ToolHandlingPhysics.step needs an attached episode and a "
                               "command (set_control) first")
        if nstep != self.substeps:
            raise ValueError(f"a ToolHandling command is {self.substeps} substeps; got {nstep}")
        self._env._advance(self._target)
        self._target = None


def _bounded(box: spaces.Box, name: str) -> specs.BoundedArray:
    return specs.BoundedArray(box.shape, box.dtype, box.low, box.high, name=name)


class ToolHandlingTask(rl_control.Task):
    """A ToolHandling task for ``dm_control.rl.control.Environment``.

    Parameters
    ----------
    env : ToolHandlingEnv
        The gymnasium environment whose episodes, spaces and rewards the task runs.
    seed : int, numpy.random.Generator or None
        The first episode is ``env.reset(seed=seed)`` (an int), or ``env`` draws from the
        given generator; later episodes continue the same generator. None: fresh entropy.
    """

    def __init__(self, env: ToolHandlingEnv, seed: Seed = None) -> None:
        if isinstance(seed, bool) or not isinstance(seed, int | np.integer | np.random.Generator
                                                    | None):
            raise TypeError(f"seed must be an int, a numpy.random.Generator or None; got "
                            f"{type(seed).__name__} {seed!r}")
        if getattr(env, "frame_skip", 1) != 1:  # a dm_env step is one command (n_sub_steps)
            raise ValueError(f"frame_skip={env.frame_skip}: a dm_env step is one 141 Hz command; "
                             "use the gymnasium environment for a lower control rate")
        self.env = env
        if isinstance(seed, np.random.Generator):
            env.np_random = seed
            seed = None
        self._seed = None if seed is None else int(seed)
        self._observation: collections.OrderedDict[str, np.ndarray] | None = None
        self._reward = 0.0
        self._terminated = False
        self.info: dict[str, Any] = {}

    def _ordered(self, observation: dict[str, np.ndarray]
                 ) -> collections.OrderedDict[str, np.ndarray]:
        """Keys in the order of the gymnasium ``Dict`` space (its flattening order)."""
        return collections.OrderedDict(
            (key, observation[key]) for key in self.env.observation_space.spaces)

    def initialize_episode(self, physics: ToolHandlingPhysics) -> None:
        """Reset the gymnasium environment (a new table) and attach the physics to it."""
        seed, self._seed = self._seed, None
        observation, self.info = self.env.reset(seed=seed)
        physics.attach(self.env)
        self._observation, self._reward, self._terminated = self._ordered(observation), 0.0, False

    def before_step(self, action: np.ndarray, physics: ToolHandlingPhysics) -> None:
        """The joint command of ``action`` (its IK and speed limit) for ``physics.step``."""
        target, self._clipped, self._reachable = self.env._target(action)
        physics.set_control(target)

    def after_step(self, physics: ToolHandlingPhysics) -> None:
        """Score the command: observation, reward (its terms in ``info``), termination."""
        observation, self._reward, self._terminated, _, self.info = self.env._score(
            clipped=self._clipped, reachable=self._reachable)
        self._observation = self._ordered(observation)

    def get_observation(self, physics: ToolHandlingPhysics
                        ) -> collections.OrderedDict[str, np.ndarray]:
        """The gymnasium environment's observation: float64 arrays by key."""
        if self._observation is None:
            raise RuntimeError("ToolHandlingTask: no episode yet; call reset() first")
        return self._observation

    def get_reward(self, physics: ToolHandlingPhysics) -> float:
        """The step's reward: the sum of ``info["reward_terms"]``."""
        return self._reward

    def get_termination(self, physics: ToolHandlingPhysics) -> float | None:
        """Discount 0 when the task succeeded, else None (the episode goes on)."""
        return 0.0 if self._terminated else None

    def action_spec(self, physics: ToolHandlingPhysics) -> specs.BoundedArray:
        """The gymnasium action space (6,) as a bounded spec."""
        return _bounded(self.env.action_space, "action")

    def observation_spec(self, physics: ToolHandlingPhysics
                         ) -> collections.OrderedDict[str, specs.BoundedArray]:
        """The gymnasium observation space's boxes as bounded specs."""
        return collections.OrderedDict((key, _bounded(box, key)) for key, box
                                       in self.env.observation_space.spaces.items())


class Environment(rl_control.Environment):
    """``dm_control.rl.control.Environment`` with the flat observation's bounds in its spec
    and a ``close`` that frees the task's renderer too."""

    def observation_spec(self) -> collections.OrderedDict[str, specs.BoundedArray]:
        """The task's spec, or with ``flat_observation`` one vector of the boxes' bounds."""
        boxes = self.task.observation_spec(self.physics)
        if not self._flat_observation:
            return boxes
        low = np.concatenate([box.minimum.ravel() for box in boxes.values()])
        high = np.concatenate([box.maximum.ravel() for box in boxes.values()])
        key = rl_control.FLAT_OBSERVATION_KEY
        return collections.OrderedDict([(key, specs.BoundedArray(low.shape, low.dtype, low, high,
                                                                 name=key))])

    def close(self) -> None:
        """Close the gymnasium environment and free the physics' rendering contexts."""
        self.task.env.close()
        self.physics.free()


def load(task: str, *, seed: Seed = None, max_steps: int | None = None,
         flat_observation: bool = False, **env_kwargs: Any) -> Environment:
    """A dm_env environment of a ToolHandling task.

    Parameters
    ----------
    task : str
        ``"pouring"``, ``"coffee"``, ``"jam"`` or a gymnasium id of ``sim.envs.ENVIRONMENTS``.
    seed : int, numpy.random.Generator or None
        As ``reset(seed=...)`` of the gymnasium environment (:class:`ToolHandlingTask`).
    max_steps : int, optional
        Commands per episode (default the id's ``max_episode_steps``).
    flat_observation : bool
        One float64 vector under ``"observations"``, in ``FlattenObservation``'s order.
    **env_kwargs
        The gymnasium environment's arguments (``cups``, ``coffee_task``, ``action_type``...).

    Returns
    -------
    Environment
        A ``dm_env.Environment``; ``env.task.env`` is the gymnasium environment.
    """
    env_id = TASK_IDS.get(task, task)
    if env_id not in ENVIRONMENTS:
        raise ValueError(f"task must be one of {sorted(TASK_IDS)} or {sorted(ENVIRONMENTS)}; "
                         f"got {task!r}")
    entry_point, registered_steps = ENVIRONMENTS[env_id]
    steps = registered_steps if max_steps is None else max_steps
    if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 1:
        raise ValueError(f"max_steps must be a positive int; got {max_steps!r}")
    module, name = entry_point.split(":")
    env_class = getattr(importlib.import_module(module), name)
    physics = ToolHandlingPhysics.of_robot()
    period = physics.substeps * physics.timestep()
    # control.Environment ends an episode once step_count >= time_limit / period; half a
    # command short of ``steps`` periods makes that exactly ``steps`` despite rounding.
    return Environment(physics, ToolHandlingTask(env_class(**env_kwargs), seed),
                       time_limit=(int(steps) - 0.5) * period, n_sub_steps=physics.substeps,
                       flat_observation=flat_observation)


__all__ = ["TASK_IDS", "Environment", "ToolHandlingPhysics", "ToolHandlingTask", "load"]

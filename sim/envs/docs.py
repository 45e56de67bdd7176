"""Docstring sections every ToolHandling environment shares (Gymnasium style).

A task class writes its own description, observation ``progress`` rows, rewards and
arguments, and marks where the shared sections go with ``{action_space}``,
``{observation_rows}``, ``{common_arguments}`` and ``{episode_end}``; :func:`documented`
fills them in. ``tests/test_envs_docs.py`` checks the finished tables against the
signatures and spaces, so neither can drift.
"""

from __future__ import annotations

from typing import TypeVar

from sim.envs.actions import TOOL_STEP, TOOL_TURN

_ACTION_SPACE = f"""
    With ``action_type="joint_position"`` (default) the action is a ``Box`` of shape (6,),
    dtype float64: the RV-2A joint angles to command for the next 7.1 ms period (141 Hz),
    bounded by the joint limits of Table 4.2. With ``frame_skip=k`` a step is k such periods
    (the control rate 141/k Hz, ``env.unwrapped.control_rate``): the commands move along the
    line from the previous one to the action, reached at the step's end. The servos follow
    the line from the previous command to this one over the 4 substeps of 1/564 s, the
    reference velocity fed forward (as ``sim.robot.execution.execute``). With
    ``joint_speed_limit=True`` a command is moved no farther from the previous one than the
    Table 4.2 joint speeds allow in 7.1 ms.

    | Num | Action | Min | Max | Unit |
    |-----|--------|-----|-----|------|
    | 0 | joint1 angle (J1, waist) | -160 | 160 | deg, as rad |
    | 1 | joint2 angle (J2, shoulder) | -45 | 135 | deg, as rad |
    | 2 | joint3 angle (J3, elbow) | 50 | 170 | deg, as rad |
    | 3 | joint4 angle (J4, wrist roll) | -160 | 160 | deg, as rad |
    | 4 | joint5 angle (J5, wrist bend) | -120 | 120 | deg, as rad |
    | 5 | joint6 angle (J6, flange roll) | -200 | 200 | deg, as rad |

    With ``action_type="tool_delta"`` the action is a ``Box(-1, 1, (6,))``: the commanded
    tool pose moves by up to {TOOL_STEP} m along world x, y, z (entries 0-2) and turns by up
    to {TOOL_TURN} rad about world x, y, z (entries 3-5, a rotation vector); the inverse
    kinematics give the joint angles nearest the previous command. A delta too fast for the
    Table 4.2 joint speeds is shortened to fit; a pose out of reach, or one only another IK
    branch reaches, keeps the previous command (``info["reachable"]`` is False). With
    ``frame_skip=k`` the delta is applied at each of the step's k commands."""

_IMAGE_OBSERVATION = """With ``image_size=(width, height)`` the observation also holds `image`,
    the RGB frame (height, width, 3) uint8 of ``camera`` as ``render()`` draws it
    (``sim/envs/frames.py``); off by default (it needs an OpenGL context: ``MUJOCO_GL=egl``
    where there is no display)."""

_OBSERVATION_ROWS = """| `joint_pos` | (6,) | joint angles J1..J6, rad |
    | `joint_vel` | (6,) | joint velocities J1..J6, rad/s |
    | `tool_pose` | (7,) | held tool frame (sim/robot/grasps.py): x, y, z (m), qw, qx, qy, qz |
    | `object_poses` | {objects} | x, y, z (m), yaw (rad) of {names}, rows in that order |"""

_COMMON_ARGUMENTS = """| `action_type` | `ActionType` | `'joint_position'` | see the action space |
    | `joint_speed_limit` | `bool` | `True` | limit each command to the Table 4.2 joint speeds |
    | `success_reward` | `float` | `1.0` | reward added on the step that succeeds |
    | `render_mode` | `str \\| None` | `None` | `None`, `"rgb_array"`, `"human"` (the viewer) |
    | `width` | `int` | `640` | frame width of `render()`, pixels |
    | `height` | `int` | `480` | frame height of `render()`, pixels |
    | `camera` | `str` | `'overview'` | the videos' `"overview"`, or the lab's `"front"`, `"top"` |
    | `frame_skip` | `int` | `1` | 141 Hz commands per step (1-141): control rate 141/k Hz |
    | `observation_dtype` | `str` | `'float64'` | `"float64"` or `"float32"` observations |
    | `image_size` | `tuple[int, int] \\| None` | `None` | (width, height) of an `image` view |"""

_EPISODE_END = """The episode terminates on the step the task succeeds (``info["success"]``). It is
    truncated after ``max_episode_steps`` steps (in the registration, ``sim/envs/__init__.py``,
    counted in 141 Hz commands: with ``frame_skip=k`` pass
    ``max_episode_steps=sim.envs.episode_steps(env_id, k)`` to keep the episode's seconds).
    Unstable physics (a non-finite state or any MuJoCo warning) raises
    ``sim.robot.execution.ExecutionError`` naming the step."""

T = TypeVar("T", bound=type)


def documented(objects: str, names: str, **values: str):
    """Class decorator filling the shared sections into the class docstring.

    ``objects`` is the shape of ``object_poses`` as written in the table (e.g. ``"(4, 4)"``)
    and ``names`` the objects in row order; ``values`` fill further ``{name}`` fields (the
    current values of other modules' constants, so that the text follows them).
    """

    def fill(cls: T) -> T:
        if cls.__doc__ is None:  # python -OO strips docstrings
            return cls
        cls.__doc__ = cls.__doc__.format(
            action_space=_ACTION_SPACE.strip(),
            observation_rows=_OBSERVATION_ROWS.format(objects=objects, names=names),
            common_arguments=_COMMON_ARGUMENTS,
            episode_end=_EPISODE_END,
            image_observation=_IMAGE_OBSERVATION,
            **values,
        )
        return cls

    return fill

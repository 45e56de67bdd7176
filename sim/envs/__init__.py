"""Gymnasium environments of the three tool-handling tasks, registered when ``sim`` is imported.

    import gymnasium, sim
    env = gymnasium.make("ToolHandling/Pouring-v2", cups=3, order="arbitrary")
    env = gymnasium.make("sim:ToolHandling/Coffee-v2", coffee_task=2)   # imports sim itself
    env = gymnasium.make("ToolHandling/FruitJam-v2", render_mode="rgb_array")

Every step is one 141 Hz RV-2A command; ``max_episode_steps`` below bounds an episode.
The classes (``sim.envs.pouring.PouringEnv``, ``sim.envs.coffee.CoffeeEnv``,
``sim.envs.jam.FruitJamEnv``) are imported only when an environment is made.
"""

from __future__ import annotations

import math
import os

import gymnasium

# Offscreen rendering on a machine without a display (measured here); mujoco reads this
# when it is first imported, so it is set before any environment module imports mujoco.
os.environ.setdefault("MUJOCO_GL", "egl")

# Commands of 7.1 ms per episode: the longest demonstration of each task by the lab people
# (measured over 300 demonstrations of 4-cup pouring, both orders: 10.4 s, its top-ups,
# wrong starts and pauses making a long tail; 120 of coffee, both tasks: 14.8 s; 150 of jam:
# 6.7 s), rounded up to 11 / 15.5 / 7 s, times 4 for the robot's timing, plus 0.85 s to
# settle (v1 fitted the tidy people's ~6.5 / ~11 / ~5.5 s with 4000 / 6400 / 3200 commands).
# The factor 4 was the former uniform slow-down's ceiling (sim.task.replay.MAX_SLOWDOWN);
# TOPP-RA (sim.robot.retiming, the default) runs pouring at 2.2-3.7x the recording, its pours
# at most 1/4 of the person's pace, coffee (its empties at that pace too) at 1.8-2.7x and
# jam at 1.3-2.1x (docs/results.md, robot-success at 402b80c: generated and people's own).
POURING_ID, COFFEE_ID, FRUIT_JAM_ID = ("ToolHandling/Pouring-v2", "ToolHandling/Coffee-v2",
                                       "ToolHandling/FruitJam-v2")
ENVIRONMENTS: dict[str, tuple[str, int]] = {
    POURING_ID: ("sim.envs.pouring:PouringEnv", 6400),  # 45.4 s
    COFFEE_ID: ("sim.envs.coffee:CoffeeEnv", 8900),  # 63.1 s
    FRUIT_JAM_ID: ("sim.envs.jam:FruitJamEnv", 4100),  # 29.1 s
}

for _id, (_entry_point, _steps) in ENVIRONMENTS.items():
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point=_entry_point, max_episode_steps=_steps)



def episode_steps(env_id: str, frame_skip: int) -> int:
    """``max_episode_steps`` that keeps the registered episode's seconds at ``frame_skip``
    commands per step: ``gymnasium.make(env_id, frame_skip=5,
    max_episode_steps=episode_steps(env_id, 5))``."""
    if env_id not in ENVIRONMENTS:
        raise ValueError(f"unknown environment {env_id!r}; the ids are {list(ENVIRONMENTS)}")
    if isinstance(frame_skip, bool) or not isinstance(frame_skip, int) or frame_skip < 1:
        raise ValueError(f"frame_skip must be a positive int; got {frame_skip!r}")
    return math.ceil(ENVIRONMENTS[env_id][1] / frame_skip)


__all__ = ["COFFEE_ID", "ENVIRONMENTS", "FRUIT_JAM_ID", "POURING_ID", "episode_steps"]

"""Gymnasium environments of the three tool-handling tasks, registered when ``sim`` is imported.

    import gymnasium, sim
    env = gymnasium.make("ToolHandling/Pouring-v1", cups=3, order="arbitrary")
    env = gymnasium.make("sim:ToolHandling/Coffee-v1", coffee_task=2)   # imports sim itself
    env = gymnasium.make("ToolHandling/FruitJam-v1", render_mode="rgb_array")

Every step is one 141 Hz RV-2A command; ``max_episode_steps`` below bounds an episode.
The classes (``sim.envs.pouring.PouringEnv``, ``sim.envs.coffee.CoffeeEnv``,
``sim.envs.jam.FruitJamEnv``) are imported only when an environment is made.
"""

from __future__ import annotations

import os

import gymnasium

# Offscreen rendering on a machine without a display (measured here); mujoco reads this
# when it is first imported, so it is set before any environment module imports mujoco.
os.environ.setdefault("MUJOCO_GL", "egl")

# Commands of 7.1 ms per episode: the longest demonstration of each task (the virtual
# four-vessel pour lasts up to ~6.5 s, coffee ~11 s, jam ~5.5 s) slowed down to the joint
# speed limits as sim.task.replay does (at most MAX_SLOWDOWN = 4 times), plus time to settle.
POURING_ID, COFFEE_ID, FRUIT_JAM_ID = ("ToolHandling/Pouring-v1", "ToolHandling/Coffee-v1",
                                       "ToolHandling/FruitJam-v1")
ENVIRONMENTS: dict[str, tuple[str, int]] = {
    POURING_ID: ("sim.envs.pouring:PouringEnv", 4000),  # 28.4 s
    COFFEE_ID: ("sim.envs.coffee:CoffeeEnv", 6400),  # 45.4 s
    FRUIT_JAM_ID: ("sim.envs.jam:FruitJamEnv", 3200),  # 22.7 s
}

for _id, (_entry_point, _steps) in ENVIRONMENTS.items():
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point=_entry_point, max_episode_steps=_steps)

__all__ = ["COFFEE_ID", "ENVIRONMENTS", "FRUIT_JAM_ID", "POURING_ID"]

"""What the environments' frames cost: a step plus its 640x480 ``rgb_array`` frame, a step
with an 84x84 image observation, and a step without either (sim/envs/frames.py).

    MUJOCO_GL=egl .venv/bin/python tests/benchmarks/bench_frames.py [--steps 30]

Each figure is the median over ``--steps`` steps of milliseconds per step (frame included),
after a reset with seed 0; the action holds the robot at its command.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium

import sim  # noqa: F401  (registers the environments)

CASES = (
    ("pouring, 150 granules", "ToolHandling/Pouring-v2", {}),
    ("fruit jam", "ToolHandling/FruitJam-v2", {}),
)
MODES = (
    ("step only", {}),
    ("step + 640x480 frame", {"render_mode": "rgb_array"}),
    ("step with 84x84 image", {"image_size": (84, 84)}),
)


def milliseconds(env_id: str, kwargs: dict, steps: int) -> float:
    env = gymnasium.make(env_id, **kwargs).unwrapped
    _, info = env.reset(seed=0)
    times = []
    for _ in range(steps):
        began = time.perf_counter()
        _, _, _, _, info = env.step(info["command"])
        if env.render_mode == "rgb_array":
            env.render()
        times.append(time.perf_counter() - began)
    env.close()
    return 1e3 * statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=30)
    args = parser.parse_args()
    print("| environment | " + " | ".join(label for label, _ in MODES) + " |")
    print("|---|" + "---:|" * len(MODES))
    for label, env_id, kwargs in CASES:
        cells = [f"{milliseconds(env_id, {**kwargs, **mode}, args.steps):.1f} ms"
                 for _, mode in MODES]
        print(f"| {label} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()

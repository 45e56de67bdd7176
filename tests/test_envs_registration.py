"""Importing ``sim`` registers the three ToolHandling ids; each passes gymnasium's check_env."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import sim  # noqa: F401  (the import under test registers the ids)
from sim.envs import COFFEE_ID, ENVIRONMENTS, FRUIT_JAM_ID, POURING_ID

# Light variants for check_env (it resets ~8 times and renders): pouring keeps its 150
# granules (its scoring needs them), coffee gets 5 per jar, jam has none.
LIGHT = {"ToolHandling/Pouring-v2": {}, "ToolHandling/Coffee-v2": {"granules_per_jar": 5},
         "ToolHandling/FruitJam-v2": {}}
# What check_env recommends and we decline, with the reason: joint angles in radians are the
# RV-2A's own command (not a [-1, 1] box), and joint velocities have no physical bound.
ACCEPTED_WARNINGS = ("we recommend using a symmetric and normalized space",
                     "minimum value is -infinity", "maximum value is infinity")


def test_every_id_is_registered_with_a_step_limit() -> None:
    assert set(ENVIRONMENTS) == set(LIGHT)
    for env_id, (entry_point, steps) in ENVIRONMENTS.items():
        spec = gymnasium.spec(env_id)
        assert spec.entry_point == entry_point
        assert spec.max_episode_steps == steps > 1000


def test_ids_are_version_2_since_the_lab_people_episode_lengths() -> None:
    # v0 scored a pour done with 5 % per target; v1 episodes score by the strict rule; v2
    # episodes run long enough for a lab person's task at the robot's slow-down
    assert all(env_id.endswith("-v2") for env_id in ENVIRONMENTS)
    for env_id in ENVIRONMENTS:
        for old in ("-v0", "-v1"):
            with pytest.raises(gymnasium.error.Error):
                gymnasium.spec(env_id.replace("-v2", old))


def test_an_episode_fits_the_longest_lab_person_at_the_largest_slow_down() -> None:
    from sim import demonstrators
    from sim.robot.resampling import COMMAND_RATE
    from sim.task.replay import MAX_SLOWDOWN, SETTLE_AFTER, SETTLE_BEFORE
    from sim.world import props

    rng = np.random.default_rng(2026)
    people = {
        POURING_ID: demonstrators.pouring(props.TASK_OBJECTS["pouring"][:4], "same", 20, rng,
                                          profile="lab")
        + demonstrators.pouring(props.TASK_OBJECTS["pouring"][:4], "arbitrary", 20, rng,
                                profile="lab"),
        COFFEE_ID: demonstrators.coffee(2, 12, rng, profile="lab")
        + demonstrators.coffee(1, 12, rng, profile="lab"),
        FRUIT_JAM_ID: demonstrators.jam(20, rng, profile="lab"),
    }
    for env_id, demos in people.items():
        longest = max((len(d.poses) - 1) / d.rate for d in demos)
        needed = (longest * MAX_SLOWDOWN + SETTLE_BEFORE + SETTLE_AFTER) * COMMAND_RATE
        assert needed <= ENVIRONMENTS[env_id][1], (env_id, longest)


def test_make_with_the_module_prefix_builds_the_task_class() -> None:
    env = gymnasium.make("sim:ToolHandling/Coffee-v2", coffee_task=2, granules_per_jar=0)
    assert type(env.unwrapped).__name__ == "CoffeeEnv"
    assert env.unwrapped.kinds == ("C", "D")
    assert env.unwrapped.scoops == ("C", "C", "D")  # scored scoop by scoop
    env.close()


def test_a_typed_variant_argument_is_checked() -> None:
    with pytest.raises(ValueError, match="cups must be an int from 1 to 4"):
        gymnasium.make("ToolHandling/Pouring-v2", cups=5)


@pytest.mark.parametrize("env_id", sorted(LIGHT))
def test_check_env_passes(env_id: str) -> None:
    check(gymnasium.make(env_id, render_mode="rgb_array", **LIGHT[env_id]))


def test_check_env_passes_with_tool_delta_actions() -> None:
    check(gymnasium.make("ToolHandling/FruitJam-v2", action_type="tool_delta"))


@pytest.mark.parametrize("options", [
    {"frame_skip": 5}, {"frame_skip": 141, "action_type": "tool_delta"},
    {"observation_dtype": "float32"}, {"observation_dtype": "float32", "frame_skip": 3},
    {"image_size": (64, 48)}, {"image_size": (64, 48), "observation_dtype": "float32"},
], ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()))
def test_check_env_passes_at_a_control_rate_in_float32_and_with_images(options) -> None:
    env = gymnasium.make("ToolHandling/FruitJam-v2", render_mode="rgb_array", width=64,
                         height=48, **options)
    check(env)
    observation, _ = env.reset(seed=0)
    dtype = np.dtype(options.get("observation_dtype", "float64"))
    assert all(value.dtype == dtype for key, value in observation.items() if key != "image")
    assert env.unwrapped.metadata["render_fps"] == pytest.approx(141.0 / env.unwrapped.frame_skip)


def test_episode_steps_keep_the_seconds_of_the_registration() -> None:
    from sim.envs import episode_steps

    assert episode_steps(POURING_ID, 1) == ENVIRONMENTS[POURING_ID][1]
    assert episode_steps(POURING_ID, 5) == 1280  # 6400 / 5
    assert episode_steps(FRUIT_JAM_ID, 3) == 1367  # ceil(4100 / 3)
    with pytest.raises(ValueError, match="frame_skip"):
        episode_steps(POURING_ID, 0)


def check(env: gymnasium.Env) -> None:
    """check_env on the unwrapped env; only the declined recommendations may be warned.

    check_env makes the env in every render mode; "human" opens a window, which needs a
    display: tests/test_viewer.py checks it under Xvfb, here only "rgb_array" is made."""
    env = env.unwrapped
    assert "human" in env.metadata["render_modes"]
    env.metadata = {**env.metadata, "render_modes": ["rgb_array"]}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env)
    unexpected = [str(w.message) for w in caught
                  if not any(text in str(w.message) for text in ACCEPTED_WARNINGS)]
    assert not unexpected
    env.close()

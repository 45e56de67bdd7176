"""Bad inputs of the ToolHandling environments, each refused with one line naming the
argument or object: constructor arguments, ``reset`` options, a given table; a step after
termination pays nothing (sim/envs/base.py, sim/envs/arguments.py)."""

from __future__ import annotations

import dataclasses
import math
import warnings

import gymnasium
import numpy as np
import pytest

import sim  # noqa: F401  (registers the environments)
from sim import demonstrators
from sim.envs import COFFEE_ID, FRUIT_JAM_ID, POURING_ID
from sim.envs.base import Assessment
from sim.envs.coffee import CoffeeEnv
from sim.envs.jam import FruitJamEnv
from sim.envs.pouring import PouringEnv

CLASSES = {"pouring": PouringEnv, "coffee": CoffeeEnv, "jam": FruitJamEnv}
IDS = {"pouring": POURING_ID, "coffee": COFFEE_ID, "jam": FRUIT_JAM_ID}
# (argument, value, exception, what the message names)
COMMON = [
    ("success_reward", math.nan, ValueError, "success_reward must be finite"),
    ("success_reward", math.inf, ValueError, "success_reward must be finite"),
    ("success_reward", "1", TypeError, "success_reward must be a real number"),
    ("success_reward", None, TypeError, "success_reward"),
    ("success_reward", True, TypeError, "success_reward"),
    ("success_reward", 1 + 2j, TypeError, "success_reward"),
    ("width", 0, ValueError, "width"),
    ("width", 10_000, ValueError, "width must be from 1 to 4096"),
    ("width", 320.5, TypeError, "width must be an int"),
    ("height", -1, ValueError, "height"),
    ("height", "240", TypeError, "height"),
    ("camera", "side", ValueError, "camera must be one of"),
    ("render_mode", "ascii", ValueError, "render_mode"),
    ("action_type", "torque", ValueError, "action_type"),
    ("joint_speed_limit", "yes", TypeError, "joint_speed_limit"),
    ("frame_skip", 0, ValueError, "frame_skip must be from 1 to 141"),
    ("frame_skip", 142, ValueError, "frame_skip must be from 1 to 141"),
    ("frame_skip", 2.5, TypeError, "frame_skip must be an int"),
    ("frame_skip", True, TypeError, "frame_skip must be an int"),
    ("observation_dtype", "float16", ValueError, "observation_dtype must be one of"),
    ("observation_dtype", "int32", ValueError, "observation_dtype must be one of"),
    ("observation_dtype", None, ValueError, "observation_dtype"),
    ("image_size", 64, TypeError, "image_size must be None or"),
    ("image_size", (8, 8), ValueError, "image_size must be at least 16x16"),
    ("image_size", (64, 0), ValueError, "image_size"),
    ("image_size", (64.0, 48), TypeError, "image_size"),
]
SPECIFIC = [
    ("pouring", "cups", 0, ValueError, "cups"), ("pouring", "cups", 5, ValueError, "cups"),
    ("pouring", "cups", True, ValueError, "cups"), ("pouring", "cups", 2.0, ValueError, "cups"),
    ("pouring", "order", "backwards", ValueError, "order"),
    ("pouring", "granules", "no", TypeError, "granules"),
    ("coffee", "coffee_task", 3, ValueError, "coffee_task"),
    ("coffee", "coffee_task", True, ValueError, "coffee_task"),
    ("coffee", "granules_per_jar", -1, ValueError, "granules_per_jar"),
    ("coffee", "granules_per_jar", 1.5, ValueError, "granules_per_jar"),
]
CONSTRUCTOR_CASES = [(task, *case) for task in CLASSES for case in COMMON] + SPECIFIC


@pytest.mark.parametrize("task, argument, value, error, words", CONSTRUCTOR_CASES,
                         ids=[f"{c[0]}-{c[1]}={c[2]!r}" for c in CONSTRUCTOR_CASES])
def test_a_bad_constructor_argument_is_refused_naming_it(task, argument, value, error, words):
    with pytest.raises(error, match=words) as caught:
        CLASSES[task](**{argument: value})
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize("task", sorted(IDS))
def test_gymnasium_make_refuses_too(task):
    with pytest.raises(ValueError, match="success_reward must be finite"):
        gymnasium.make(IDS[task], success_reward=math.nan)


def _table(task: str, **moved) -> object:
    """A feasible table of ``task`` with objects of ``moved`` put elsewhere."""
    environment = demonstrators.sample_environment(task, np.random.default_rng(0))
    objects = dict(environment.objects) | moved
    return dataclasses.replace(environment, objects=objects)


FAR = (50.0, 0.0, 0.0, 0.0)  # 50 m away
RESET_CASES = [
    ("jam", [1, 2], TypeError, "reset options must be a dict"),
    ("jam", "environment", TypeError, "reset options must be a dict"),
    ("jam", {"enviroment": None}, ValueError, "'enviroment'"),
    ("jam", {"environment": "a table"}, TypeError, "JamEnvironment"),
    ("jam", {"environment": _table("pouring")}, TypeError, "JamEnvironment"),
    ("jam", {"environment": _table("jam", toast=FAR)}, ValueError, "object 'toast'"),
    ("jam", {"environment": _table("jam", jar=(0.45, 0.0, 3.0, 0.0))}, ValueError, "'jar'.*z"),
    ("jam", {"environment": _table("jam", jar=(math.nan, 0.0, 0.0, 0.0))}, ValueError, "'jar'"),
    ("jam", {"environment": _table("jam", jar=(0.45, 0.0, 0.0))}, ValueError, "'jar'"),
    ("jam", {"environment": _table("jam", plate=(0.4, 0.0, 0.0, 0.0))}, ValueError, "plate"),
    ("pouring", {"environment": _table("pouring", C=FAR)}, ValueError, "object 'C'"),
    ("pouring", {"environment": _table("pouring", B=(0.3, -0.1, 0.0, 1j))}, ValueError, "'B'"),
    ("coffee", {"environment": _table("coffee", B=(-0.6, 0.0, 0.0, 0.0))}, ValueError, "'B'"),
]


@pytest.mark.parametrize("task, options, error, words", RESET_CASES,
                         ids=[f"{c[0]}-{i}" for i, c in enumerate(RESET_CASES)])
def test_bad_reset_options_are_refused_naming_the_option_or_object(task, options, error, words):
    env = CLASSES[task](granules=False) if task == "pouring" else (
        CoffeeEnv(granules_per_jar=0) if task == "coffee" else FruitJamEnv())
    with pytest.raises(error, match=words) as caught:
        env.reset(seed=0, options=options)
    assert "\n" not in str(caught.value)


def test_a_far_rest_place_is_refused_naming_the_tool():
    environment = demonstrators.sample_environment("jam", np.random.default_rng(0))
    far = dataclasses.replace(environment, knife=(3.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="the resting knife"):
        FruitJamEnv().reset(seed=0, options={"environment": far})


def test_a_given_table_inside_its_region_still_starts():
    environment = demonstrators.sample_environment("jam", np.random.default_rng(2))
    observation, _ = FruitJamEnv().reset(seed=0, options={"environment": environment})
    np.testing.assert_allclose(observation["object_poses"][:, :2],
                               [environment.objects[n][:2] for n in ("jar", "toast")], atol=1e-9)


def test_a_step_after_termination_pays_nothing_and_warns_once(monkeypatch):
    env = FruitJamEnv(success_reward=1.0)
    _, info = env.reset(seed=1)

    real_assess = env._assess

    def succeeded(outcome):  # the task is done from the first step on
        done = real_assess(outcome)
        return Assessment(done.progress, done.potential, True, done.scores)

    monkeypatch.setattr(env, "_assess", succeeded)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        _, reward, terminated, _, _ = env.step(info["command"])
        assert terminated and reward == pytest.approx(1.0)
        for _ in range(20):
            _, reward, terminated, truncated, info = env.step(info["command"])
            assert reward == 0.0 and terminated and not truncated
            assert set(info["reward_terms"].values()) == {0.0}
    after = [w for w in caught if "after the episode terminated" in str(w.message)]
    assert len(after) == 1
    env.reset(seed=1)  # a new episode earns again
    _, reward, terminated, _, _ = env.step(env._command)
    assert terminated and reward == pytest.approx(1.0)

"""The splits the baselines experiment evaluates on: exactly the training and test
demonstrations of Table 4.4, Table 4.7, Fig. 4.18 and Table 4.5 (same seeds, same
generators), with the demonstrators' ``profile`` as one switch.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Mapping
from typing import Any

import numpy as np

from deduction import Demonstration
from experiments import demos
from experiments.demos import COFFEE_FIXED_JARS, pouring_seed, setting_seed
from experiments.paper import setting_name
from experiments.protocol import random_split
from experiments.tasks import derived_seed, key_words


def _with_profile(function: Any, profile: str | None) -> Any:
    """``function`` of ``experiments.demos``, asked for the demonstrators' ``profile``.

    Raises
    ------
    ValueError
        A profile is asked for and ``function`` has no ``profile`` option (yet).
    """
    if profile is None:
        return function
    if "profile" not in inspect.signature(function).parameters:
        raise ValueError(f"profile={profile!r}: experiments.demos.{function.__name__} has no "
                         "profile option yet")
    return functools.partial(function, profile=profile)


def setting_demos(setting: str, count: int, seed: int, profile: str | None
                  ) -> tuple[Demonstration, ...]:
    """A setting's demonstrations; with a ``profile`` the demonstrators are asked for it."""
    if profile is None:
        return demos.setting_demos(setting, count, seed)
    task = demos.task_of(setting)
    arguments = demos.SETTINGS[setting][1]
    return _with_profile(getattr(demos, task), profile)(*arguments.values(), count, seed)


# The task keys of the experiments whose splits these are (experiments.pouring.split_key,
# experiments.coffee.split_key, experiments.redundant.mix_key; only the catalog imports
# experiment modules, and tests/test_experiments_baselines.py checks the keys agree).
def pouring_key(cups: int, order: str, size: int, repetition: int) -> str:
    """A table-4.4 / fig-4.8 split's task key."""
    return f"{setting_name(cups, order)}/train-{size}/rep-{repetition}"


def coffee_key(task: int, size: int, repetition: int) -> str:
    """A table-4.7 split's task key."""
    return f"coffee-{task}/train-{size}/rep-{repetition}"


def mix_key(mix: tuple[int, int], test: int) -> str:
    """A table-4.5 test's task key."""
    return f"three-{mix[0]}-four-{mix[1]}/test-{test}"


def split_rng(experiment: str, key: str, seed: int) -> np.random.Generator:
    """The generator that task ``key`` of ``experiment`` gets (so the splits are theirs)."""
    return np.random.default_rng(np.random.SeedSequence(entropy=seed,
                                                        spawn_key=key_words(experiment, key)))


def split_of(params: Mapping[str, Any], seed: int) -> dict[str, Any]:
    """Training and test demonstrations of one split, exactly as the chapter-4 experiments
    draw them."""
    kind, profile, size = params["kind"], params["profile"], params["training"]
    if kind == "pouring":
        setting = f"pour-{params['cups']}-{params['order']}"
        every = setting_demos(setting, params["count"], pouring_seed(
            seed, params["cups"], params["order"]), profile)
        key = pouring_key(params["cups"], params["order"], size, params["repetition"])
        train, rest = random_split(params["count"], size, split_rng("table-4.4", key, seed))
        return {"task": "pouring", "setting": setting, "train": [every[i] for i in train],
                "test": [every[i] for i in rest], "background": ()}
    if kind == "coffee":
        setting = f"coffee-{params['task']}"
        every = setting_demos(setting, params["count"], setting_seed(seed, setting), profile)
        key = coffee_key(params["task"], size, params["repetition"])
        train, rest = random_split(params["count"], size, split_rng("table-4.7", key, seed))
        return {"task": "coffee", "setting": setting, "train": [every[i] for i in train],
                "test": [every[i] for i in rest], "background": COFFEE_FIXED_JARS}
    if kind == "jam":
        return {"task": "jam", "setting": "jam",
                "train": list(setting_demos("jam", size, setting_seed(seed, "jam"), profile)),
                "test": list(setting_demos("jam", params["new"], derived_seed(
                    seed, "jam new environments"), profile)), "background": ()}
    mix = (params["three"], params["four"])
    rng = split_rng("table-4.5", mix_key(mix, params["repetition"]), seed)
    train = _with_profile(demos.redundant, profile)(mix[0], mix[1], size, "same", rng)
    test = setting_demos("pour-2-same", params["count"], pouring_seed(seed, 2, "same"),
                          profile)
    return {"task": "pouring", "setting": f"redundant-{mix[0]}+{mix[1]}", "train": list(train),
            "test": list(test), "background": (), "intended": ("B", "C")}

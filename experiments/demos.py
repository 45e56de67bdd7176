"""The demonstrations of each setting, drawn from the virtual demonstrators by seed.

Every task of a setting regenerates the same demonstrations from the setting's seed (cheap,
and cached per process), so tasks stay independent and picklable: they carry a seed, not
arrays. The people are of ``DEFAULT_PROFILE`` (``sim.demonstrators.profiles``, v4 lab)
unless a caller asks for another.

Where a profile's lab mapped its tracker's metal field (``Field.mapped``), every recording,
the tool's poses and every object, is corrected here, before anything learns from it
(``sim.demonstrators.tracker.corrected``); an unmapped field (``stress``, the robustness
sweep's) stays in the recordings, and a generated trajectory is never corrected.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from deduction import Demonstration
from experiments.paper import targets_for
from experiments.tasks import derived_seed

#: The coffee jars C, D, E stand at fixed places: the deduction sees them as the background.
COFFEE_FIXED_JARS = ("C", "D", "E")
#: The virtual people of the experiments: "lab" (v4), "tidy" (idealised) or "stress".
DEFAULT_PROFILE = "lab"


def pouring_seed(seed: int, cups: int, order: str) -> int:
    """The seed of a pouring setting's demonstrations, shared by every pouring experiment."""
    return derived_seed(seed, "pouring", cups, order)


def _demonstrator(task: str):
    """The demonstrator function ``sim.demonstrators.<task>.<task>`` (imported late: listing
    experiments must not need the simulator)."""
    import importlib

    package = importlib.import_module("sim.demonstrators")
    function = getattr(package, task, None)
    if not callable(function):
        function = getattr(importlib.import_module(f"sim.demonstrators.{task}"), task)
    return function


@lru_cache(maxsize=16)
def pouring(cups: int, order: str, count: int, seed: int, profile: str = DEFAULT_PROFILE
            ) -> tuple[Demonstration, ...]:
    """``count`` demonstrations pouring into ``cups`` vessels, ``order`` "same" or "arbitrary",
    by people of ``profile``."""
    rng = np.random.default_rng(seed)
    demos = _demonstrator("pouring")(targets=targets_for(cups), order=order, count=count,
                                     rng=rng, profile=profile)
    return _checked(demos, count, f"pouring {cups} cups, {order} order", profile)


@lru_cache(maxsize=8)
def coffee(task: int, count: int, seed: int, profile: str = DEFAULT_PROFILE
           ) -> tuple[Demonstration, ...]:
    """``count`` demonstrations of coffee-making task 1 or 2 by people of ``profile``."""
    rng = np.random.default_rng(seed)
    return _checked(_demonstrator("coffee")(task=task, count=count, rng=rng, profile=profile),
                    count, f"coffee task {task}", profile)


@lru_cache(maxsize=8)
def jam(count: int, seed: int, profile: str = DEFAULT_PROFILE) -> tuple[Demonstration, ...]:
    """``count`` demonstrations of the fruit-jam task by people of ``profile``."""
    rng = np.random.default_rng(seed)
    return _checked(_demonstrator("jam")(count=count, rng=rng, profile=profile), count,
                    "fruit jam", profile)


def redundant(three: int, four: int, total: int, order: str,
              rng: np.random.Generator, profile: str = DEFAULT_PROFILE
              ) -> tuple[Demonstration, ...]:
    """``total`` two-vessel demonstrations of which ``three`` also pour into D and ``four``
    into D and E (Table 4.5), in a random order, by people of ``profile``."""
    demos = _demonstrator("redundant")(mix=f"{three}+{four}", count=total, rng=rng,
                                       order=order, profile=profile)
    return _checked(demos, total, f"redundant {three}+{four}", profile)


def _checked(demos: object, count: int, what: str, profile: object
             ) -> tuple[Demonstration, ...]:
    """The demonstrations, checked, each corrected for ``profile``'s mapped field."""
    from sim.demonstrators.profiles import profile_of
    from sim.demonstrators.tracker import corrected

    people = profile_of(profile)  # type: ignore[arg-type]
    demos = tuple(corrected(demo, people) for demo in demos)  # type: ignore[attr-defined]
    if len(demos) != count:
        raise RuntimeError(f"the {what} demonstrator returned {len(demos)} demonstrations, "
                           f"asked for {count}")
    for index, demo in enumerate(demos):
        if not isinstance(demo, Demonstration) or demo.labels is None:
            raise RuntimeError(f"the {what} demonstrator's demonstration {index} is not a "
                               f"labelled deduction.Demonstration")
    return demos


#: Every setting of chapter 4 by name: (task, demonstrator arguments).
SETTINGS: dict[str, tuple[str, dict[str, object]]] = {
    **{f"pour-{cups}-{order}": ("pouring", {"cups": cups, "order": order})
       for cups in (2, 3, 4) for order in ("same", "arbitrary")},
    "coffee-1": ("coffee", {"task": 1}),
    "coffee-2": ("coffee", {"task": 2}),
    "jam": ("jam", {}),
}


def task_of(setting: str) -> str:
    """"pouring", "coffee" or "jam" for a setting name."""
    if setting not in SETTINGS:
        raise ValueError(f"unknown setting {setting!r}; known: {', '.join(SETTINGS)}")
    return SETTINGS[setting][0]


def setting_demos(setting: str, count: int, seed: int, profile: str = DEFAULT_PROFILE
                  ) -> tuple[Demonstration, ...]:
    """``count`` demonstrations of a named setting ("pour-2-same", "coffee-1", "jam", ...) by
    people of ``profile``."""
    task = task_of(setting)
    arguments = SETTINGS[setting][1]
    if task == "pouring":
        return pouring(int(arguments["cups"]), str(arguments["order"]), count, seed, profile)
    if task == "coffee":
        return coffee(int(arguments["task"]), count, seed, profile)
    return jam(count, seed, profile)


def setting_seed(seed: int, setting: str) -> int:
    """The seed of a setting's demonstrations (pouring: the same as ``pouring_seed``)."""
    task = task_of(setting)
    if task == "pouring":
        arguments = SETTINGS[setting][1]
        return pouring_seed(seed, int(arguments["cups"]), str(arguments["order"]))
    return derived_seed(seed, setting)

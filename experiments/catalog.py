"""The chapter-4 experiments: the one module that imports every experiment module.

Importing this module registers them (each module calls :func:`experiments.registry.register`
at import); :func:`names` and :func:`get` look them up, in the dissertation's order. The
registry itself imports no experiment module, so nothing imports its way back here.
"""

from __future__ import annotations

from collections.abc import Iterable

from experiments import (
    baselines,  # noqa: F401  baselines
    coffee,  # noqa: F401  table-4.7
    jam,  # noqa: F401  fig-4.18
    pouring,  # noqa: F401  table-4.4, fig-4.8, fig-4.9
    redundant,  # noqa: F401  table-4.5
    robot_success,  # noqa: F401  robot-success, robot-success-tidy
    robustness,  # noqa: F401  robustness (beyond the dissertation)
    table_4_6,  # noqa: F401  table-4.6
)
from experiments.registry import Experiment, RegistryError, registered

#: The order ``list`` and ``all`` use (the dissertation's order), whatever the import order.
ORDER = ("table-4.4", "fig-4.8", "fig-4.9", "table-4.5", "table-4.6", "table-4.7", "fig-4.18",
    "robot-success", "robot-success-tidy", "robustness", "baselines", "baselines-tidy")


def names(tags: Iterable[str] = ()) -> tuple[str, ...]:
    """Registered names in :data:`ORDER` (then any others in registration order), optionally
    only those carrying all ``tags``."""
    experiments = registered()
    wanted = frozenset(tags)
    ordered = sorted(experiments, key=lambda n: ORDER.index(n) if n in ORDER else len(ORDER))
    return tuple(n for n in ordered if wanted <= experiments[n].tags)


def get(name: str) -> Experiment:
    """The experiment registered as ``name``; the error lists the names that exist."""
    try:
        return registered()[name]
    except KeyError:
        raise RegistryError(
            f"no experiment named {name!r}; registered: {', '.join(names())}"
        ) from None

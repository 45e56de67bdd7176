"""The registry of experiments: one per table or figure of the dissertation's chapter 4.

An experiment is a frozen config (a full size, a quick size, a seed), a pure function turning
the config into independent tasks, and a reducer turning the tasks' results into a table and
figures. Experiments are declared once, under a unique name, with tags (dm_control suite
style): registering a name twice is an error, so two modules cannot silently shadow each
other.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from experiments.outcome import Outcome
from experiments.tasks import Task


@dataclass(frozen=True)
class Tolerance:
    """How close a fresh value must be to the committed one for ``check`` to pass.

    A value passes when ``|fresh - committed| <= atol + rtol * |committed|``; a column with
    ``compare=False`` (wall-clock times) is reported but never fails the check.
    """

    rtol: float = 1e-6
    atol: float = 1e-9
    compare: bool = True


EXACT = Tolerance()
UNCHECKED = Tolerance(compare=False)


@dataclass(frozen=True)
class Experiment:
    """A registered experiment.

    Parameters
    ----------
    name : str
        The registry name, e.g. ``"table-4.4"``; also the folder under ``results/``.
    summary : str
        One line saying what the experiment reproduces.
    full, quick : frozen dataclass
        The config at the dissertation's size and at a size that finishes in minutes. Both
        carry a ``seed`` field.
    make_tasks : callable(config) -> sequence of Task
        Pure: the same config gives the same tasks.
    reduce : callable(config, {task key: result}) -> Outcome
        Builds the table and figures from the finished tasks.
    tags : frozenset of str
        For filtering (``"pouring"``, ``"robot"``, ``"timing"``, ...).
    serial : bool
        Run the tasks one at a time: experiments that measure computation time.
    tolerances : mapping of column name to Tolerance
        What ``check`` allows per table column; columns not listed use ``EXACT``.
    extras : tuple of str
        Optional extras of pyproject.toml the experiment cannot run without
        (``sim.extras``): ``run`` refuses it in one line without them, ``all`` skips it with
        a warning.
    """

    name: str
    summary: str
    full: Any
    quick: Any
    make_tasks: Callable[[Any], Sequence[Task]]
    reduce: Callable[[Any, Mapping[str, Any]], Outcome]
    tags: frozenset[str] = frozenset()
    serial: bool = False
    tolerances: Mapping[str, Tolerance] = field(default_factory=dict)
    extras: tuple[str, ...] = ()

    def config(self, quick: bool) -> Any:
        """The quick or the full config."""
        return self.quick if quick else self.full

    def tolerance(self, column: str) -> Tolerance:
        """The tolerance ``check`` applies to a table column."""
        return self.tolerances.get(column, EXACT)


class RegistryError(KeyError):
    """An unknown or duplicate experiment name."""

    def __str__(self) -> str:  # KeyError quotes its message; show it plainly
        return str(self.args[0])


_REGISTRY: dict[str, Experiment] = {}


def register(experiment: Experiment) -> Experiment:
    """Add an experiment; refuses a name that is already registered."""
    if experiment.name in _REGISTRY:
        raise RegistryError(f"experiment {experiment.name!r} is already registered")
    for size in ("full", "quick"):
        if not hasattr(getattr(experiment, size), "seed"):
            raise RegistryError(f"experiment {experiment.name!r}: its {size} config has no seed")
    _REGISTRY[experiment.name] = experiment
    return experiment


def registered() -> dict[str, Experiment]:
    """Every experiment registered so far, by name, in registration order (a copy).

    The registry only collects; :mod:`experiments.catalog` imports the modules that register
    the chapter-4 experiments and looks them up by name, in the dissertation's order.
    """
    return dict(_REGISTRY)

from dataclasses import dataclass

import pytest

from experiments import catalog
from experiments.outcome import Outcome
from experiments.registry import Experiment, RegistryError, Tolerance, register


@dataclass(frozen=True)
class _Config:
    seed: int = 0


@dataclass(frozen=True)
class _Seedless:
    count: int = 1


def _experiment(name: str, config=_Config(), tags=frozenset()) -> Experiment:
    return Experiment(name, "test", config, config, lambda c: [], lambda c, r: Outcome(),
                      frozenset(tags))


def test_chapter_four_experiments_are_registered_in_order():
    names = catalog.names()
    for name in ("table-4.4", "fig-4.8", "fig-4.9", "table-4.5", "table-4.6", "table-4.7",
                 "fig-4.18", "robot-success"):
        assert name in names
    assert names.index("table-4.4") < names.index("table-4.6")


def test_duplicate_names_are_refused():
    name = catalog.names()[0]
    with pytest.raises(RegistryError, match="already registered"):
        register(_experiment(name))


def test_configs_without_seed_are_refused():
    with pytest.raises(RegistryError, match="no seed"):
        register(_experiment("seedless-test", config=_Seedless()))
    assert "seedless-test" not in catalog.names()


def test_unknown_name_lists_the_registered_ones():
    with pytest.raises(RegistryError) as error:
        catalog.get("table-9.9")
    assert "table-4.6" in str(error.value) and "table-9.9" in str(error.value)


def test_tags_filter_names():
    pouring = catalog.names(["pouring"])
    assert "table-4.6" in pouring and "table-4.7" not in pouring
    assert set(catalog.names(["pouring", "timing"])) <= set(pouring)


def test_tolerance_defaults_to_exact():
    experiment = catalog.get("table-4.6")
    assert experiment.tolerance("no-such-column") == Tolerance()
    assert experiment.config(quick=True) is experiment.quick

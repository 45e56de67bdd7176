"""The catalog (experiments/catalog.py): it alone imports the experiment modules, and no
import, eager or deferred, runs back up to it."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from experiments import catalog, registry

ROOT = Path(__file__).resolve().parents[1]


def _imports(path: Path, package: str) -> set[str]:
    """Modules of ``package`` that ``path`` imports anywhere (functions included)."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith(package):
            found.add(node.module)
            found.update(f"{node.module}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith(package))
    return found


def _graph(package: str) -> dict[str, set[str]]:
    modules = {}
    for path in sorted((ROOT / package).rglob("*.py")):
        parts = path.relative_to(ROOT).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        modules[name] = path
    return {name: _imports(path, package) & set(modules) - {name}
            for name, path in modules.items()}


def _cycle(graph: dict[str, set[str]], ignore: set[str]) -> list[str] | None:
    """One import cycle among the modules (packages' ``__init__`` edges ignored), or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node], _ = 1, stack.append(node)
        for nxt in sorted(graph[node] - ignore):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        state[node], _ = 2, stack.pop()
        return None

    for start in sorted(graph):
        if start not in state and (found := visit(start)):
            return found
    return None


@pytest.mark.parametrize("package", ["experiments", "sim", "deduction", "baselines"])
def test_no_module_imports_its_way_back(package: str) -> None:
    packages = {name for name in _graph(package) if (ROOT / name.replace(".", "/")).is_dir()}
    assert _cycle(_graph(package), ignore=packages) is None


def test_only_the_catalog_imports_the_experiment_modules() -> None:
    experiment_modules = {"experiments." + n for n in
                          ("baselines", "coffee", "jam", "pouring", "redundant", "robot_success",
                           "table_4_6")}
    importers = {name for name, imported in _graph("experiments").items()
                 if imported & experiment_modules}
    assert importers == {"experiments.catalog"}


def test_names_follow_the_dissertation_order_and_get_names_the_known_ones() -> None:
    assert catalog.names()[: len(catalog.ORDER)] == catalog.ORDER
    assert set(catalog.names()) <= set(registry.registered())
    with pytest.raises(registry.RegistryError, match="table-4.4"):
        catalog.get("table-9.9")

"""The README's comparison by capability, from the rows of ``results/baselines/table.csv``.

    .venv/bin/python tests/benchmarks/summarize_baselines.py [results/baselines/table.csv]

Prints one markdown row per method. Each capability pools that experiment's rows:

- re-targeting: the same-order pouring settings, coffee tasks 1 and 2 and jam (one order each:
  what is left is moving the motions to the new placements);
- reordered events: the arbitrary-order pouring settings; "own order" is the error against the
  test people whose order equals the one the trajectory itself performs;
- redundant operations: the Table 4.5 mixes (training sets with extra pours into D, E; tested
  in two-vessel environments, where the intended events are B then C).

Errors are means weighted by each row's number of comparisons (m, DTW position error against
the test person); "events right" counts generations whose events name the right objects in a
right order (methods that name events); robot successes are pooled over every row, with the
Wilson 95 % interval, as generated and with the moves lifted over the props (methods that
know their delicate segments).
"""

from __future__ import annotations

import csv
import sys
from collections.abc import Callable
from pathlib import Path

from sim.envs.evaluate import wilson_interval

ROOT = Path(__file__).resolve().parents[2]
CAPABILITIES: dict[str, Callable[[str], bool]] = {
    "re-targeting (same order: pouring, coffee, jam)":
        lambda s: s.endswith("-same") or s.startswith("coffee") or s == "jam",
    "reordered events (arbitrary-order pouring)": lambda s: s.endswith("-arbitrary"),
    "redundant operations (Table 4.5 mixes)": lambda s: s.startswith("redundant"),
}


def number(text: str) -> float | None:
    """A cell as a float; None for an empty or n/a cell."""
    return None if text in ("", "n/a") else float(text)


def weighted_error(rows: list[dict[str, str]], key: str) -> float | None:
    """Mean of ``error_<key>_m`` weighted by ``comparisons_<key>``."""
    pairs = [(number(r[f"error_{key}_m"]), number(r[f"comparisons_{key}"])) for r in rows]
    pairs = [(e, c) for e, c in pairs if e is not None and c]
    total = sum(c for _, c in pairs)
    return sum(e * c for e, c in pairs) / total if total else None


def capability_cell(rows: list[dict[str, str]], reordered: bool) -> str:
    """Error, own-order error and events of one method on one capability's rows."""
    if not rows:
        return "n/a"
    error = weighted_error(rows, "all")
    text = "n/a" if error is None else f"{error:.3f} m"
    if reordered:
        own = weighted_error(rows, "own_order")
        text += f" (own order {'n/a' if own is None else f'{own:.3f} m'})"
    checked = [(int(r["events_correct"]), int(r["events_checked"])) for r in rows
               if number(r["events_checked"])]
    if checked:
        text += f"; events right {sum(a for a, _ in checked)}/{sum(b for _, b in checked)}"
    failed = sum(int(r["failed_splits"]) for r in rows)
    return text + (f"; {failed} splits failed" if failed else "")


def robot_cell(rows: list[dict[str, str]], prefix: str) -> str:
    """Pooled robot successes of ``prefix`` ("" as generated, "lifted_")."""
    counted = [(int(r[f"{prefix}successes"]), int(r[f"{prefix}executions"])) for r in rows
               if number(r[f"{prefix}executions"])]
    if not counted:
        return "n/a"
    successes, trials = sum(a for a, _ in counted), sum(b for _, b in counted)
    low, high = wilson_interval(successes, trials)
    return f"{successes}/{trials} ({100 * low:.0f}-{100 * high:.0f} %)"


def main() -> None:
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "results/baselines/table.csv"
    try:
        with path.open(newline="") as handle:
            rows = list(csv.DictReader(handle))
    except OSError as error:
        raise SystemExit(f"error: {path}: {error.strerror}") from None
    if not rows or "method" not in rows[0]:
        raise SystemExit(f"error: {path}: not a baselines table (no method column)")
    methods = list(dict.fromkeys(r["method"] for r in rows))
    print("| method | " + " | ".join(CAPABILITIES) + " | robot, as generated | robot, moves "
          "lifted |")
    print("|---" * (len(CAPABILITIES) + 3) + "|")
    for method in methods:
        own = [r for r in rows if r["method"] == method]
        cells = [capability_cell([r for r in own if member(r["setting"])],
                                 reordered=not name.startswith("re-targeting"))
                 for name, member in CAPABILITIES.items()]
        cells += [robot_cell(own, ""), robot_cell(own, "lifted_")]
        print(f"| {method} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()

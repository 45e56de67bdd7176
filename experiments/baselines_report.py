"""The baselines experiment's table and figures: per setting and method, errors with
bootstrap intervals, rates with Wilson intervals (``experiments.baselines``)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from scipy import stats

from experiments.outcome import Outcome, Table
from sim.envs.evaluate import CONFIDENCE, wilson_interval

BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 0  # the intervals are part of the table: the same for the same results


def wilson(successes: int, trials: int) -> tuple[float | None, float | None]:
    """Wilson 95 % interval of a rate (None, None without trials)."""
    if trials == 0:
        return None, None
    return wilson_interval(successes, trials)


def bootstrap_mean(values: Sequence[float]) -> tuple[float | None, float | None, float | None]:
    """Mean and its percentile-bootstrap 95 % interval (None without values; the interval
    of a single value is that value)."""
    data = np.asarray(values, dtype=np.float64)
    if data.size == 0:
        return None, None, None
    if data.size == 1 or np.ptp(data) == 0.0:
        return float(data.mean()), float(data.mean()), float(data.mean())
    result = stats.bootstrap((data,), np.mean, confidence_level=CONFIDENCE,
                             n_resamples=BOOTSTRAP_RESAMPLES, method="percentile",
                             rng=np.random.default_rng(BOOTSTRAP_SEED))
    interval = result.confidence_interval
    return float(data.mean()), float(interval.low), float(interval.high)


def condition_of(setting: str) -> str:
    """The training condition a setting stands for."""
    if setting.startswith("redundant-"):
        return f"redundant {setting.removeprefix('redundant-')} (Table 4.5 mix)"
    if setting.endswith("arbitrary"):
        return "arbitrary order, mixed"
    return "same order"


def _rate_cells(prefix: str, outcomes: Sequence[bool]) -> dict[str, Any]:
    low, high = wilson(sum(outcomes), len(outcomes))
    return {f"{prefix}successes": sum(outcomes), f"{prefix}executions": len(outcomes),
            f"{prefix}rate_lo": low, f"{prefix}rate_hi": high}


def method_record(setting: str, method: str, evaluations: Sequence[Mapping[str, Any]]
                  ) -> dict[str, Any]:
    """One table row: every split of a setting pooled for one method."""
    errors = [e for ev in evaluations for e in ev["errors"]]
    own = [e for ev in evaluations for e, same in zip(ev["errors"], ev["same_order"],
                                                       strict=True) if same]
    mean_all, lo_all, hi_all = bootstrap_mean(errors)
    mean_own, lo_own, hi_own = bootstrap_mean(own)
    events = [ok for ev in evaluations for ok in ev["events_correct"] if ok is not None]
    runs = [r for ev in evaluations for r in ev["runs"]]
    lifted = [r["lifted_success"] for r in runs if "lifted_success" in r]
    failures = ([ev["failed"] for ev in evaluations if ev.get("failed")]
                + [r["reason"] for r in runs if not r["success"]])
    fitted = [ev for ev in evaluations if not ev.get("failed")]
    return {
        "setting": setting, "condition": condition_of(setting), "method": method,
        "splits": len(evaluations), "failed_splits": len(evaluations) - len(fitted),
        "error_all_m": mean_all, "error_all_lo": lo_all, "error_all_hi": hi_all,
        "comparisons_all": len(errors),
        "error_own_order_m": mean_own, "error_own_order_lo": lo_own,
        "error_own_order_hi": hi_own, "comparisons_own_order": len(own),
        **_rate_cells("", [bool(r["success"]) for r in runs]),
        **(_rate_cells("lifted_", lifted) if lifted else
           {"lifted_successes": None, "lifted_executions": None, "lifted_rate_lo": None,
            "lifted_rate_hi": None}),
        "events_correct": sum(events) if events else None,
        "events_checked": len(events) if events else None,
        "fit_s": _mean_time(fitted, "fit"), "generate_s": _mean_time(fitted, "generate"),
        "first_failure": failures[0] if failures else "",
    }


def _mean_time(evaluations: Sequence[Mapping[str, Any]], what: str) -> float | None:
    times = [ev["seconds"][what] for ev in evaluations if np.isfinite(ev["seconds"][what])]
    return float(np.mean(times)) if times else None


def records(results: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Rows per setting (in task order) and method (in the order the tasks ran them)."""
    by_setting: dict[str, dict[str, list[Mapping[str, Any]]]] = {}
    for key in results:
        outcome = results[key]
        methods = by_setting.setdefault(outcome["setting"], {})
        for method, evaluation in outcome["methods"].items():
            if evaluation is not None:
                methods.setdefault(method, []).append(evaluation)
    return [method_record(setting, method, evaluations)
            for setting, methods in by_setting.items()
            for method, evaluations in methods.items()]


def _family(setting: str) -> str:
    for family in ("pour", "coffee", "jam", "redundant"):
        if setting.startswith(family):
            return "pouring" if family == "pour" else family
    return setting


def _shown_rate(row: Mapping[str, Any] | None) -> tuple[float, list[float]]:
    """The success rate a bar shows (lifted where the method has delicate segments) and its
    Wilson interval as error-bar lengths; nan without executions."""
    if row is None or not row["executions"]:
        return np.nan, [0.0, 0.0]
    prefix = "lifted_" if row["lifted_executions"] else ""
    rate = row[f"{prefix}successes"] / row[f"{prefix}executions"]
    return rate, [rate - row[f"{prefix}rate_lo"], row[f"{prefix}rate_hi"] - rate]


def bar_figure(rows: Sequence[Mapping[str, Any]], family: str):
    """Grouped bars for one task family: DTW error (all test people) and robot success
    (lifted where the method has delicate segments) per setting and method."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot

    settings = list(dict.fromkeys(r["setting"] for r in rows))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    figure, (top, bottom) = pyplot.subplots(2, 1, figsize=(max(6, 1.6 * len(settings) + 3), 7))
    width = 0.8 / len(methods)
    for m, method in enumerate(methods):
        errors, spans, rates, rate_spans = [], [], [], []
        for setting in settings:
            row = next((r for r in rows if r["setting"] == setting and r["method"] == method),
                       None)
            value = None if row is None else row["error_all_m"]
            errors.append(np.nan if value is None else value)
            spans.append([0.0, 0.0] if value is None else
                         [value - row["error_all_lo"], row["error_all_hi"] - value])
            rate, span = _shown_rate(row)
            rates.append(rate)
            rate_spans.append(span)
        x = np.arange(len(settings)) + (m - (len(methods) - 1) / 2) * width
        top.bar(x, errors, width, yerr=np.array(spans).T, label=method, capsize=2)
        bottom.bar(x, rates, width, yerr=np.array(rate_spans).T, label=method, capsize=2)
    for axes in (top, bottom):
        axes.set_xticks(np.arange(len(settings)), settings)
    top.set_ylabel("DTW position error (m)")
    bottom.set_ylabel("success on the RV-2A (Wilson 95 %)")
    bottom.set_ylim(0, 1.05)
    top.legend(fontsize=7, ncol=3)
    top.set_title(f"baselines, {family}: error (95 % bootstrap) and robot success")
    figure.tight_layout()
    return figure


def reduce(config: Any, results: Mapping[str, Any]) -> Outcome:
    """The comparison table and one grouped bar figure per task family."""
    rows = records(results)
    families = dict.fromkeys(_family(r["setting"]) for r in rows)
    figures = {f"bars-{family}": bar_figure([r for r in rows if _family(r["setting"])
                                             == family], family) for family in families}
    notes = (
        "Every method is fitted on the training split of Table 4.4 / Table 4.7 / Fig. 4.18 "
        "(same seeds, same demonstrations, same test environments, start and end poses) or "
        "on a Table 4.5 mix (tested in two-vessel same-order environments). error_all_m: "
        "mean DTW position error (m) against every test person, with a 95 % percentile "
        "bootstrap interval; error_own_order_m: only the test people whose order equals the "
        "order the method's own trajectory performs, judged from the trajectory (each tilt "
        "over 60 deg names the nearest vessel; coffee and jam have one order, so all). "
        "successes/executions: the generated trajectory executed as generated on the "
        f"simulated RV-2A (the first {config.executions} test environment(s) of the first "
        f"{config.executed_repetitions} repetition(s) of each setting and mix, and of jam) "
        "and scored from the physics; "
        "lifted_*: the same with the moves lifted over the props (sim.world.clearance), for "
        "methods that know their delicate segments (deduction, segment families, nearest "
        "with segments). Rates carry Wilson 95 % intervals. events_correct: generations "
        "whose events name the right objects in a right order (methods that name events). "
        "failed_splits: splits where the method could not fit or generate (first_failure "
        "says why). "
        "fit_s, generate_s: wall time here (not compared). Demonstrators' profile: "
        f"{config.profile or 'default'}.")
    summary = {f"{r['setting']} {r['method']}": (
        f"error {_m(r['error_all_m'])}, own order {_m(r['error_own_order_m'])}, robot "
        f"{r['successes']}/{r['executions']}" + (
            f" (lifted {r['lifted_successes']}/{r['lifted_executions']})"
            if r["lifted_executions"] else "")) for r in rows}
    return Outcome(Table.from_records(rows), figures, notes, summary)


def _m(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.3f} m"

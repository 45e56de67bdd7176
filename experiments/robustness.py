"""Robustness (beyond the dissertation): where the method breaks as people vary more.

Three sweeps of the 2-vessel pouring task (B then C, imposed order), each point ``repetitions``
random splits of ``count`` lab demonstrations with ``train`` of them for training:

* the variability scale ``k`` (``sim.demonstrators.profiles.Profile.scaled``: 0 is people
  identical but for the tracker, 1 is ``lab``);
* the share of redundant demonstrations (also pouring into D, at any place of the sequence);
* the number of training demonstrations;
* the tracker's metal field (``sim.demonstrators.field``), unmapped, on the lab people's
  tool and objects: its gradient (2 pi RMS / wavelength) from 0 to 0.3 at the ``stress``
  RMS (2.9 cm), and its RMS at the ``stress`` wavelength (0.6 m). A calibrated tracker's
  field stays under a gradient of 0.05 and 1 cm (Day et al. 1998, 2000); beyond is where
  the method breaks. These points also run the generated trajectory of ``robot_runs`` test
  demonstrations on the robot (robot success, strict scoring).

Each point reports the intention found as today (events covering V*'s actions name B then C)
and strictly (no event on a vessel V* does not pour into), and the DTW position error (m) of
the trajectories generated for the test demonstrations whose order matches.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from experiments.outcome import Outcome, Table
from experiments.plots import curves_figure
from experiments.protocol import evaluate_split, random_split
from experiments.registry import UNCHECKED, Experiment, register
from experiments.tasks import Task

NAME = "robustness"
_INTENDED = ("B", "C")


@dataclass(frozen=True)
class RobustnessConfig:
    """The three sweeps: every point of one sweep keeps the other two quantities at
    ``k = 1``, no redundant demonstrations and ``train`` training demonstrations."""

    seed: int = 0
    count: int = 18
    train: int = 8
    repetitions: int = 5
    scales: tuple[float, ...] = (0.0, 0.5, 1.0, 1.5, 2.0)
    redundant_shares: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75)
    train_sizes: tuple[int, ...] = (2, 3, 4, 5, 6, 8)
    max_tests: int | None = None
    field_gradients: tuple[float, ...] = (0.0, 0.025, 0.05, 0.1, 0.2, 0.3)
    field_rms: tuple[float, ...] = (0.0, 0.005, 0.01, 0.02, 0.029)
    robot_runs: int = 2  # per repetition of a field point: generated trajectories executed


FIELD_SWEEPS = ("gradient", "field_rms")


def _points(config: RobustnessConfig) -> list[tuple[str, float, float, int]]:
    """(sweep, k, redundant share, training size) of every point (the field sweeps carry
    their value in the last place's stead: see :func:`_field`)."""
    return ([("k", k, 0.0, config.train) for k in config.scales]
            + [("redundant", 1.0, share, config.train) for share in config.redundant_shares]
            + [("training", 1.0, 0.0, size) for size in config.train_sizes]
            + [("gradient", 1.0, 0.0, config.train) for _ in config.field_gradients]
            + [("field_rms", 1.0, 0.0, config.train) for _ in config.field_rms])


def _field(sweep: str, value: float) -> tuple[float, float]:
    """The field (RMS m, wavelength m) of a field sweep's point: a gradient at the stress RMS,
    or an RMS at the stress wavelength; (0, 1) for none."""
    from sim.demonstrators.field import STRESS_RMS, STRESS_WAVELENGTH

    if value <= 0.0:
        return 0.0, 1.0
    if sweep == "gradient":
        return STRESS_RMS, 2.0 * np.pi * STRESS_RMS / value
    return value, STRESS_WAVELENGTH


def point_key(sweep: str, value: float, repetition: int) -> str:
    """The task key of one repetition of one point."""
    return f"{sweep}-{value:g}/rep-{repetition}"


def _values(config: RobustnessConfig) -> list[float]:
    """The swept value of every point of :func:`_points`, in its order."""
    return ([float(k) for k in config.scales] + [float(s) for s in config.redundant_shares]
            + [float(n) for n in config.train_sizes] + [float(g) for g in config.field_gradients]
            + [float(r) for r in config.field_rms])


def make_tasks(config: RobustnessConfig) -> list[Task]:
    """One task per point and repetition."""
    tasks = []
    for (sweep, k, share, size), value in zip(_points(config), _values(config), strict=True):
        rms, wavelength = _field(sweep, value) if sweep in FIELD_SWEEPS else (0.0, 1.0)
        robot = config.robot_runs if sweep in FIELD_SWEEPS else 0
        tasks += [Task(NAME, point_key(sweep, value, rep),
                       "experiments.robustness:robustness_split",
                       {"k": k, "share": share, "train": size, "count": config.count,
                        "max_tests": config.max_tests, "field_rms": rms,
                        "field_wavelength": wavelength, "robot_runs": robot}, config.seed)
                  for rep in range(config.repetitions)]
    return tasks


def _people(k: float, field_rms: float = 0.0, field_wavelength: float = 1.0):
    """The lab people at scale ``k``, their tracker in an unmapped field of ``field_rms`` m
    at ``field_wavelength`` m (a ``stress-field`` profile when there is one)."""
    import dataclasses

    from sim.demonstrators.field import Field
    from sim.demonstrators.profiles import LAB

    people = LAB.scaled(k)
    if field_rms > 0.0:
        people = dataclasses.replace(people, name="stress-field",
                                     field=Field(field_rms, field_wavelength))
    return people


def _demonstrations(count: int, k: float, share: float, rng: np.random.Generator,
                    profile=None):
    """``count`` lab demonstrations of B then C at scale ``k`` (or by ``profile``), ``share``
    of them also pouring into D somewhere in the sequence (imported late: listing needs no
    simulator)."""
    from sim.demonstrators.pouring import (
        choose_order,
        pouring_demonstration,
        sample_pouring_environment,
    )
    from sim.demonstrators.redundant import redundant_anywhere

    profile = _people(k) if profile is None else profile
    redundant = int(round(share * count))
    plan = [(*_INTENDED, "D")] * redundant + [_INTENDED] * (count - redundant)
    demos = []
    for index in rng.permutation(count):
        env = sample_pouring_environment(rng)
        sequence = choose_order(env, plan[index], "same", rng)
        if len(sequence) > len(_INTENDED):
            sequence = redundant_anywhere(sequence, rng)
        demos.append(pouring_demonstration(env, sequence, rng, True, profile))
    return demos


def robustness_split(params: dict[str, Any], rng: np.random.Generator) -> dict[str, Any]:
    """Draw one point's demonstrations, deduce on a random training set, test the others;
    with ``robot_runs``, execute the trajectories generated for the first test
    demonstrations on the robot (field points)."""
    people = _people(params["k"], params.get("field_rms", 0.0),
                     params.get("field_wavelength", 1.0))
    demos = _demonstrations(params["count"], params["k"], params["share"], rng, people)
    train, rest = random_split(params["count"], params["train"], rng)
    split = evaluate_split(demos, train, rest, match_order=True, max_tests=params["max_tests"],
                           keep_deduction=params.get("robot_runs", 0) > 0)
    robot = [_on_robot(split, demos[index], people, rng)
             for index in split.test[:params.get("robot_runs", 0)]]
    return {"found": split.order == _INTENDED, "strict": split.strict and
            split.order == _INTENDED, "order": list(split.order),
            "errors": list(split.errors), "seconds": split.deduce_seconds, "robot": robot}


def _on_robot(split, human, people, rng: np.random.Generator) -> bool:
    """Whether the robot does the task with the trajectory generated for ``human``'s table
    (strict scoring; the scene's vessels where they stand, the trajectory as generated)."""
    from deduction import ordered_trajectory
    from experiments.execution import execute_generated, intended_targets
    from experiments.tasks import derived_seed

    if split.deduction is None:
        return False
    done = ordered_trajectory(split.deduction, dict(human.objects), human.poses[0],
                              human.poses[-1])  # the robot's joins, as robot-success runs it
    record = execute_generated("pouring", dict(human.objects), done.poses, human.rate,
                               intended_targets("pouring", human),
                               np.random.default_rng(derived_seed(int(rng.integers(2**31)),
                                                                  "robustness robot")),
                               delicate=done.delicate, on_background=done.on_background,
                               profile=people)
    return bool(record["success"])


_LABELS = {"k": "variability scale k (0: identical people, 1: lab)",
           "redundant": "share of redundant demonstrations (also pouring into D)",
           "training": "training demonstrations",
           "gradient": "tracker field gradient 2 pi RMS / wavelength (RMS 2.9 cm)",
           "field_rms": "tracker field RMS per axis, m (wavelength 0.6 m)"}


def _record(sweep: str, k: float, share: float, size: int, value: float,
            reps: list[dict[str, Any]]) -> dict[str, Any]:
    means = [float(np.mean(r["errors"])) for r in reps if r["errors"]]
    runs = [ok for r in reps for ok in r.get("robot", [])]
    record = {
        "sweep": sweep, "k": k, "redundant_share": share, "training": size,
        "repetitions": len(reps),
        "intention_found": sum(r["found"] for r in reps),
        "intention_found_strict": sum(r["strict"] for r in reps),
        "comparisons": sum(len(r["errors"]) for r in reps),
        "error_m": float(np.mean(means)) if means else None,
        "error_sd_m": float(np.std(means)) if means else None,
        "deduce_s": float(np.mean([r["seconds"] for r in reps])),
    }
    if sweep in FIELD_SWEEPS:
        rms, wavelength = _field(sweep, value)
        record.update({"field_rms_m": rms, "field_wavelength_m": wavelength,
                       "field_gradient": 2.0 * np.pi * rms / wavelength,
                       "robot_runs": len(runs), "robot_successes": sum(runs)})
    return record


def reduce(config: RobustnessConfig, results: Mapping[str, Any]) -> Outcome:
    """A table of every point and one figure per sweep."""
    records, figures = [], {}
    points = list(zip(_points(config), _values(config), strict=True))
    for sweep in ("k", "redundant", "training", *FIELD_SWEEPS):
        xs, found, strict, errors, spreads, robot = [], [], [], [], [], []
        for (_, k, share, size), value in (p for p in points if p[0][0] == sweep):
            reps = [results[point_key(sweep, value, r)] for r in range(config.repetitions)]
            records.append(_record(sweep, k, share, size, value, reps))
            xs.append(value)
            found.append(records[-1]["intention_found"] / len(reps))
            strict.append(records[-1]["intention_found_strict"] / len(reps))
            errors.append(np.nan if records[-1]["error_m"] is None else records[-1]["error_m"])
            spreads.append(np.nan if records[-1]["error_sd_m"] is None
                           else records[-1]["error_sd_m"])
            runs = records[-1].get("robot_runs", 0)
            robot.append(records[-1]["robot_successes"] / runs if runs else np.nan)
        if not xs:
            continue
        figure = curves_figure(xs, {"DTW error (m)": (errors, spreads)}, _LABELS[sweep],
                               "DTW position error (m)", f"Robustness: {_LABELS[sweep]}")
        twin = figure.axes[0].twinx()
        twin.plot(xs, found, "s--", color="tab:green", label="intention found")
        twin.plot(xs, strict, "^:", color="tab:red", label="found, strict")
        if sweep in FIELD_SWEEPS:
            twin.plot(xs, robot, "D-.", color="tab:purple", label="robot success")
        twin.set_ylim(-0.05, 1.05)
        twin.set_ylabel("share of repetitions (runs)")
        twin.legend(loc="lower right", fontsize=8)
        figures[f"robustness-{sweep}"] = figure
    notes = (
        "Beyond the dissertation. 2-vessel pouring (B then C, imposed order) by lab people "
        "(sim.demonstrators.profiles.LAB scaled by k); per point, random splits with the "
        "given number of training demonstrations, test data the others whose order matches "
        "the derived one. intention_found: the events covering V*'s actions name B then C; "
        "intention_found_strict: in addition no event of V* on a vessel it does not pour "
        "into. Sweeps: k at no redundant demonstrations; redundant share at k = 1; training "
        "size at k = 1 without redundant demonstrations; the tracker's metal field "
        "(sim.demonstrators.field, unmapped, on the tool and every object, positions and "
        "orientations) by its gradient at 2.9 cm RMS and by its RMS at a 0.6 m wavelength, "
        "at k = 1; a calibrated FASTRAK stays under 1 cm and a gradient of 0.05 (Day, Dumas "
        "& Murdoch 1998; Day et al. 2000). robot_successes of robot_runs: the trajectories "
        "generated for the first test demonstrations of each repetition, executed on the "
        "RV-2A as generated (the scene's vessels where they stand), strict scoring."
    )
    summary = {f"{r['sweep']} {value:g}": (
        f"found {r['intention_found']}/{r['repetitions']} (strict "
        f"{r['intention_found_strict']}), error "
        f"{'n/a' if r['error_m'] is None else format(r['error_m'], '.3f')} m"
        + (f", robot {r['robot_successes']}/{r['robot_runs']}" if "robot_runs" in r else ""))
        for r, (_, value) in zip(records, [p for s in ("k", "redundant", "training",
                                                        *FIELD_SWEEPS)
                                           for p in points if p[0][0] == s], strict=True)}
    return Outcome(Table.from_records(records), figures, notes, summary)


register(Experiment(
    name=NAME,
    summary="intention found, DTW error (and robot success) against variability k, redundant "
            "share, training size and the tracker field's gradient and RMS",
    full=RobustnessConfig(),
    quick=RobustnessConfig(count=5, train=3, repetitions=1, scales=(0.0, 1.0, 2.0),
                           redundant_shares=(0.0, 0.5), train_sizes=(2, 3), max_tests=2,
                           field_gradients=(0.0, 0.3), field_rms=(0.029,), robot_runs=1),
    make_tasks=make_tasks,
    reduce=reduce,
    tags=frozenset({"pouring", "deduction", "beyond"}),
    tolerances={"deduce_s": UNCHECKED},
))

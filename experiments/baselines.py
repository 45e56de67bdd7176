"""Baselines side by side: what a researcher would pick instead of the deduction, on the same
tasks, splits and physical scoring.

Every method of ``baselines`` (and the deduction through the same interface) is fitted on the
training split of Table 4.4 (pouring), Table 4.7 (coffee) or Fig. 4.18 (jam), with the same
seeds, environments and start and end poses, and on the redundant mixes of Table 4.5 (tested
in two-vessel environments). For each test demonstration's environment it generates a
trajectory; we report its DTW position error against that person (against all test people,
and against those whose order equals the order the trajectory itself performs, judged from
where it tilts), the physical outcome on the simulated RV-2A for the first ``executions``
environments of the first ``executed_repetitions`` repetitions (moves lifted over the props,
``sim.world.clearance``, for every method that knows its delicate segments, and without the
lift), whether the method's events name the right objects in the right order, and the fit
and generate times.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from deduction import Demonstration
from experiments.analysis import (
    derived_order,
    expected_derived_order,
    merged_order,
    tilt_angle,
)
from experiments.baselines_report import reduce
from experiments.baselines_splits import split_of
from experiments.execution import execute_generated, intended_targets
from experiments.paper import POURING_SETTINGS, setting_name
from experiments.registry import UNCHECKED, Experiment, register
from experiments.tasks import Task

NAME = "baselines"
POUR_TILT_DEG = 60.0  # a pour: tilt over 60 deg (the people's pours peak at 115-125 deg)
POUR_REACH = 0.09  # m: the vessel poured into lies 7-10 cm along the tilted tool's +z axis
# from the tool frame (measured on the virtual people's pours)
MIN_POUR_S = 0.2  # s: shorter tilts are passing swings, not pours
METHODS = ("deduction", "tp-gmm", "segment-dmp", "segment-dmp-oracle", "nearest-segments",
           "nearest-raw")


@dataclass(frozen=True)
class BaselinesConfig:
    """The comparison's sizes. ``profile`` is the demonstrators' people (None: the default
    that ``experiments.demos`` uses; "lab" once the demonstrators have it)."""

    seed: int = 0
    profile: str | None = None
    pouring: tuple[tuple[int, str], ...] = POURING_SETTINGS
    pouring_count: int = 18
    coffee_tasks: tuple[int, ...] = (1, 2)
    coffee_count: int = 22
    training: int = 8
    repetitions: int = 5
    jam_training: int = 10
    jam_new: int = 5
    mixes: tuple[tuple[int, int], ...] = ((1, 0), (1, 1), (2, 1), (2, 2))
    mix_repetitions: int = 5
    max_tests: int | None = None
    # Robot runs: the first `executions` test environments of repetitions below
    # `executed_repetitions` of every setting and mix, and of jam (25 runs a method and
    # lift). A pouring run is ~11 s of granule physics, 96 % of a split's time.
    executions: int = 1
    executed_repetitions: int = 2
    tpgmm_states: tuple[int, ...] = (4, 6, 8, 10, 13, 16, 20)
    hmm_states: tuple[int, ...] = (4, 6, 8, 10, 13, 16)


def make_tasks(config: BaselinesConfig, name: str = NAME) -> list[Task]:
    """One task per split of experiment ``name``: every method fitted and evaluated on it."""

    def executions(repetition: int) -> int:
        return config.executions if repetition < config.executed_repetitions else 0

    common = {"seed": config.seed, "training": config.training, "max_tests": config.max_tests,
              "profile": config.profile,
              "tpgmm_states": list(config.tpgmm_states),
              "hmm_states": list(config.hmm_states)}
    tasks = []
    for cups, order in config.pouring:
        for rep in range(config.repetitions):
            tasks.append(Task(name, f"{setting_name(cups, order)}/rep-{rep}",
                              "experiments.baselines:baseline_split",
                              {**common, "kind": "pouring", "cups": cups, "order": order,
                               "count": config.pouring_count, "repetition": rep,
                               "executions": executions(rep)}, config.seed))
    for task in config.coffee_tasks:
        for rep in range(config.repetitions):
            tasks.append(Task(name, f"coffee-{task}/rep-{rep}",
                              "experiments.baselines:baseline_split",
                              {**common, "kind": "coffee", "task": task,
                               "count": config.coffee_count, "repetition": rep,
                               "executions": executions(rep)}, config.seed))
    if config.jam_training:
        tasks.append(Task(name, "jam", "experiments.baselines:baseline_split",
                          {**common, "kind": "jam", "training": config.jam_training,
                           "new": config.jam_new, "executions": executions(0)}, config.seed))
    for three, four in config.mixes:
        for rep in range(config.mix_repetitions):
            tasks.append(Task(name, f"redundant-{three}+{four}/rep-{rep}",
                              "experiments.baselines:baseline_split",
                              {**common, "kind": "redundant", "three": three, "four": four,
                               "count": config.pouring_count, "repetition": rep,
                               "executions": executions(rep)}, config.seed))
    return tasks


def performed_order(poses: np.ndarray, objects: Mapping[str, Any], rate: float
                    ) -> tuple[str, ...]:
    """The vessels a pouring trajectory pours into, in order, judged from the trajectory:
    each run of at least ``MIN_POUR_S`` tilted over ``POUR_TILT_DEG`` names the object
    nearest (xy) to the point ``POUR_REACH`` along the tool's +z axis at most of its samples;
    consecutive repeats merged."""
    from scipy.spatial.transform import Rotation

    tilted = tilt_angle(poses) > POUR_TILT_DEG
    if not tilted.any():
        return ()
    axis = Rotation.from_quat(poses[:, 3:], scalar_first=True).apply([0.0, 0.0, 1.0])
    spout = poses[:, :2] + POUR_REACH * axis[:, :2]
    names = list(objects)
    places = np.array([objects[n][:2] for n in names])
    nearest = np.argmin(np.linalg.norm(places[None] - spout[:, None], axis=2), axis=1)
    edges = np.flatnonzero(np.diff(np.r_[0, tilted.astype(int), 0]))
    order = []
    for first, stop in zip(edges[::2], edges[1::2], strict=True):
        if stop - first >= MIN_POUR_S * rate:
            order.append(names[int(np.bincount(nearest[first:stop]).argmax())])
    return merged_order(order)


def make_methods(params: Mapping[str, Any]) -> dict[str, Any]:
    """The methods compared, by name."""
    from baselines import (
        DeductionMethod,
        MimicGenMethod,
        OracleSegmentDMPMethod,
        RawNearestMethod,
        SegmentDMPMethod,
        TPGMMMethod,
    )

    return {"deduction": DeductionMethod(),
            "tp-gmm": TPGMMMethod(candidates=tuple(params["tpgmm_states"])),
            "segment-dmp": SegmentDMPMethod(states=tuple(params["hmm_states"])),
            "segment-dmp-oracle": OracleSegmentDMPMethod(),
            "nearest-segments": MimicGenMethod(), "nearest-raw": RawNearestMethod()}


def largest_same_order(train: list[Demonstration]) -> list[Demonstration]:
    """The largest group of training demonstrations sharing one ground-truth order (ties:
    the order met first)."""
    groups: dict[tuple[str, ...], list[Demonstration]] = {}
    for demo in train:
        groups.setdefault(expected_derived_order(demo.labels), []).append(demo)
    return max(groups.values(), key=len)


def _events_correct(generation: Any, split: Mapping[str, Any]) -> bool | None:
    """Whether a generation's events name the task's objects in a right order: the events
    covering a ground-truth action of the demonstration whose timeline the trajectory
    follows (``analysis.derived_order``, as "intention found" everywhere), against the
    task's order (any order of the targets for arbitrary-order pouring; B, C for a mix)."""
    from deduction import Segment

    if generation.events is None or generation.source is None:
        return None
    source = split["train"][generation.source]
    named = derived_order([Segment(*event) for event in generation.events], source.labels)
    if "intended" in split:
        return named == split["intended"]
    expected = expected_derived_order(source.labels, split["background"])
    if split["setting"].endswith("arbitrary"):
        return sorted(named) == sorted(expected) and len(set(named)) == len(named)
    return named == expected


def evaluate(method: Any, train: list[Demonstration], split: Mapping[str, Any],
             params: Mapping[str, Any], rng: np.random.Generator) -> dict[str, Any]:
    """Fit ``method`` on ``train``, generate for every test environment, compare, execute.

    A method that cannot fit or generate (too few samples, a singular model) is a result,
    not a crash: its evaluation keeps the message under ``"failed"`` and no comparisons.
    """
    from deduction import dtw_position_error

    # wall times under "seconds" (the suite's determinism check skips that key)
    evaluation: dict[str, Any] = {"errors": [], "same_order": [], "events_correct": [],
                                  "seconds": {"fit": float("nan"), "generate": float("nan")},
                                  "runs": [], "failed": ""}
    tests = split["test"][: params["max_tests"]] if params["max_tests"] is not None \
        else split["test"]
    try:
        began = time.perf_counter()
        model = method.fit(train)
        evaluation["seconds"]["fit"] = time.perf_counter() - began
        generations, seconds = [], []
        for human in tests:
            began = time.perf_counter()
            generations.append(method.generate(model, dict(human.objects),
                                               np.array(human.poses[0]),
                                               np.array(human.poses[-1])))
            seconds.append(time.perf_counter() - began)
    except (ValueError, np.linalg.LinAlgError) as error:
        evaluation["failed"] = f"{method.name}: {error}"
        return evaluation
    evaluation["seconds"]["generate"] = float(np.mean(seconds)) if seconds else float("nan")
    for number, (human, generation) in enumerate(zip(tests, generations, strict=True)):
        evaluation["errors"].append(float(dtw_position_error(generation.poses[:, :3],
                                                             human.poses[:, :3])))
        if split["task"] == "pouring":
            performed = performed_order(generation.poses, human.objects, generation.rate)
            evaluation["same_order"].append(performed == expected_derived_order(human.labels))
        else:
            evaluation["same_order"].append(True)  # one order per task: every test person
        evaluation["events_correct"].append(_events_correct(generation, split))
        if number < params["executions"]:
            evaluation["runs"].append(_execute(split["task"], human, generation, rng,
                                               params.get("profile")))
    return evaluation


def _execute(task: str, human: Demonstration, generation, rng: np.random.Generator,
             profile: str | None = None) -> dict[str, Any]:
    """The generation on the robot as generated, and lifted when it has delicate segments
    (commanded as generated; the scene for ``profile``'s people, ``execute_generated``)."""
    objects, targets = dict(human.objects), intended_targets(task, human)
    plain = execute_generated(task, objects, generation.poses, generation.rate, targets, rng,
                              profile=profile)
    run = {"success": bool(plain["success"]), "reason": plain["reason"]}
    if generation.delicate:
        lifted = execute_generated(task, objects, generation.poses, generation.rate, targets,
                                   rng, delicate=list(generation.delicate),
                                   on_background=list(generation.on_background),
                                   profile=profile)
        run.update(lifted_success=bool(lifted["success"]), lifted_reason=lifted["reason"])
    return run


def baseline_split(params: dict[str, Any], rng: np.random.Generator) -> dict[str, Any]:
    """Every method on one split (TP-GMM also on the largest same-order subset of
    arbitrary-order training data)."""
    from experiments.protocol import _warm_up

    _warm_up()  # numba compiled before the deduction's fit is timed
    split = split_of(params, int(params["seed"]))
    results = {}
    for name, method in make_methods(params).items():
        results[name] = evaluate(method, split["train"], split, params, rng)
    if split["setting"].endswith("arbitrary"):
        subset = largest_same_order(split["train"])
        results["tp-gmm (largest same-order subset)"] = (
            evaluate(make_methods(params)["tp-gmm"], subset, split, params, rng)
            if len(subset) >= 2 else None)
    return {"setting": split["setting"], "methods": results,
            "training": len(split["train"])}


# The quick sizes, run by the test suite: the lab one executes on the robot in one split (the
# arbitrary order, where TP-GMM also fits its largest same-order subset), the tidy one fits and
# generates in both orders without robot runs (a pouring run is ~11 s of granule physics).
QUICK = BaselinesConfig(pouring=((2, "arbitrary"),), pouring_count=6,
                        coffee_tasks=(), training=4, repetitions=1, jam_training=0, mixes=(),
                        max_tests=2, executions=1, tpgmm_states=(4, 6, 8), hmm_states=(4, 6, 8))

register(Experiment(
    name=NAME,
    summary="baselines (TP-GMM, segment+DMP, nearest demonstration) beside the deduction",
    full=BaselinesConfig(),
    quick=QUICK,
    make_tasks=make_tasks,
    reduce=reduce,
    tags=frozenset({"baselines", "robot", "table"}),
    tolerances={"fit_s": UNCHECKED, "generate_s": UNCHECKED},
    extras=("baselines",),
))

# The same comparison on the tidy people, whose tracker has no field distortion: what each
# method does when the recordings are where the tool was (issue 11 asks for both profiles).
TIDY_NAME = f"{NAME}-tidy"


def make_tidy_tasks(config: BaselinesConfig) -> list[Task]:
    """The tasks of :data:`TIDY_NAME` (the same splits as ``baselines``)."""
    return make_tasks(config, TIDY_NAME)


register(Experiment(
    name=TIDY_NAME,
    summary="the same baselines on the tidy people (no tracker field distortion)",
    full=BaselinesConfig(profile="tidy"),
    quick=replace(QUICK, profile="tidy", pouring=((2, "same"), (2, "arbitrary")), executions=0),
    make_tasks=make_tidy_tasks,
    reduce=reduce,
    tags=frozenset({"baselines", "robot", "table"}),
    tolerances={"fit_s": UNCHECKED, "generate_s": UNCHECKED},
    extras=("baselines",),
))

"""Where a generated pour loses its granules: a trace of one execution on the robot.

Deduces one pouring or coffee setting, generates for one new environment (``--environment``),
executes it (or the person's own with ``--person``) and prints every ``--every`` seconds the
simulated time, vessel A's tilt and height, the tool's speed and acceleration, and the granules
in A, in the vessels and spilled so far; then the moments the spill grew. For coffee, the
spoon's tilt and bowl and where each spoonful's grains are. ``--pour-pace`` and
``--slow-tilt`` time the execution with other figures than ``sim.robot.retiming``'s.

    PYTHONPATH=$PWD .venv/bin/python tests/benchmarks/robot_carry_trace.py pour-2-same \
        --profile lab --set distortion=0 --environment 2 --joins own
"""

from __future__ import annotations

import argparse

import numpy as np
from robot_generated import (  # this folder is on the path when run as a script
    _profile,
    override_timing,
)

from deduction import deduce, ordered_trajectory
from experiments.demos import setting_demos, setting_seed, task_of
from experiments.execution import execute_generated, intended_targets
from experiments.tasks import derived_seed
from sim.poses import tilt_angle
from sim.task import scoring
from sim.world import props


class _Tracer:
    """A monitor that also records A's state and the granules' every ``every`` seconds."""

    def __init__(self, monitor, every: float) -> None:
        self.monitor, self.every, self.rows, self._next = monitor, every, [], 0.0
        self.last = None

    def observe(self, data) -> None:
        self.monitor.observe(data)
        if data.time < self._next:
            return
        self._next = data.time + self.every
        if isinstance(self.monitor, scoring.CoffeeMonitor):
            self.rows.append(_coffee_row(self.monitor, data))
            return
        scene, v = self.monitor.scene, props.VESSEL
        total = scene.granule_bodies.size
        in_a = int(scoring.granules_in(scene, data, scene.tool_body, v.outer_radius,
                                       v.height).sum())
        received = sum(self.monitor._received(data).values())
        position = data.xpos[scene.tool_body].copy()
        tilt = float(np.degrees(tilt_angle(data.xquat[scene.tool_body].copy())))
        self.rows.append((float(data.time), tilt, position, in_a, received,
                          total - in_a - received))

    def outcome(self, data):
        return self.monitor.outcome(data)

    def __getattr__(self, name):
        return getattr(self.monitor, name)


def _speed(rows: list, k: int) -> float:
    """The tool's mean speed (m/s) from traced row ``k - 1`` to row ``k`` (each row starts with
    its time and has the position third); 0 for the first."""
    if k == 0:
        return 0.0
    return float(np.linalg.norm(rows[k][2] - rows[k - 1][2]) / (rows[k][0] - rows[k - 1][0]))


def _coffee_row(monitor: scoring.CoffeeMonitor, data) -> tuple:
    """Time, the spoon's tilt and bowl position, and per spoonful taken so far its jar, the
    grains still within a bowl's radius of the bowl centre and those in cup B."""
    scene = monitor.scene
    bowl = data.xpos[scene.tool_body].copy()
    tilt = float(np.degrees(tilt_angle(data.xquat[scene.tool_body].copy())))
    reach = props.SPOON.bowl_radius + props.SPOON.bowl_depth
    spoonfuls = []
    for jar, bodies in monitor._spoonfuls:
        in_bowl = int((np.linalg.norm(data.xpos[bodies] - bowl, axis=1) < reach).sum())
        spoonfuls.append((jar, in_bowl, int(monitor._in_b(data, bodies).sum()), len(bodies)))
    return float(data.time), tilt, bowl, spoonfuls


def print_coffee_trace(rows: list) -> None:
    """One line per traced moment of a coffee execution (:func:`_coffee_row`): time, the
    spoon's tilt, bowl position and speed, and per spoonful ``jar bowl/B of n``."""
    print("   t s   tilt   x m    y m    z m  speed m/s  spoonfuls (jar: in bowl / in B of n)")
    for k, (t, tilt, position, spoonfuls) in enumerate(rows):
        speed = _speed(rows, k)
        held = "  ".join(f"{jar}: {bowl}/{in_b} of {n}" for jar, bowl, in_b, n in spoonfuls)
        print(f"{t:6.2f} {tilt:6.1f} {position[0]:6.3f} {position[1]:6.3f} {position[2]:5.3f} "
              f"{speed:8.2f}  {held}")


def trace_executions(every: float) -> list[_Tracer]:
    """From now on every execution's monitor records a trace every ``every`` seconds; returns
    the list that gets one :class:`_Tracer` per execution."""
    tracers: list[_Tracer] = []
    original = scoring.make_monitor

    def traced(scene, wanted):
        tracers.append(_Tracer(original(scene, wanted), every))
        return tracers[-1]

    scoring.make_monitor = traced
    return tracers


def print_trace(rows: list) -> None:
    """One line per traced moment (:class:`_Tracer` rows): time, A's tilt, position and speed,
    the granules in A, in the vessels and spilled, marked where the spill grew."""
    print("   t s   tilt   x m    y m    z m  speed m/s  in A  vessels  spilled")
    for k, (t, tilt, position, in_a, received, spilled) in enumerate(rows):
        speed = _speed(rows, k)
        grew = k and spilled > rows[k - 1][5]
        print(f"{t:6.2f} {tilt:6.1f} {position[0]:6.3f} {position[1]:6.3f} {position[2]:5.3f} "
              f"{speed:8.2f} {in_a:5d} {received:8d} "
              f"{spilled:7d}{'  <- spill' if grew else ''}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("setting")
    parser.add_argument("--profile", default="tidy")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE")
    parser.add_argument("--training", type=int, default=8)
    parser.add_argument("--environment", type=int, default=0)
    parser.add_argument("--joins", default="own")
    parser.add_argument("--person", action="store_true")
    parser.add_argument("--order-index", type=int, default=0,
                        help="the K-th allowed order of V*'s events (0: V*'s own)")
    parser.add_argument("--retiming", choices=("toppra", "uniform"), default="toppra")
    parser.add_argument("--every", type=float, default=0.1)
    parser.add_argument("--pour-pace", type=float, default=None,
                        help="instead of sim.robot.retiming.POUR_PACE")
    parser.add_argument("--slow-tilt", type=float, default=None, metavar="DEG",
                        help="the slow region from this tilt instead of the task's "
                             "(sim.task.replay.SLOW_TILTS)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    profile = _profile(args.profile, args.set)
    train = setting_demos(args.setting, args.training, setting_seed(args.seed, args.setting),
                          profile)
    result = deduce(list(train))
    humans = setting_demos(args.setting, args.environment + 1,
                           derived_seed(args.seed, "new environments", args.setting), profile)
    human = humans[args.environment]
    task = task_of(args.setting)
    targets = intended_targets(task, human)
    tracers = trace_executions(args.every)
    override_timing(args.pour_pace, args.slow_tilt)
    if args.person:
        poses, delicate, background = np.asarray(human.poses), None, ()
    else:
        order = list(result.precedence.allowed_orders())[args.order_index]
        done = ordered_trajectory(result, dict(human.objects), human.poses[0], human.poses[-1],
                                  order, True, "by-position", args.joins)
        print("order", order, "of events", [(e.obj, e.start, e.end) for e in result.events])
        poses, delicate, background = done.poses, done.delicate, done.on_background
        print("segments", [(s.obj, s.start, s.end) for s in done.segments])
    record = execute_generated(task, dict(human.objects), poses, human.rate, targets,
                               np.random.default_rng(args.seed), profile=profile,
                               delicate=delicate, on_background=background,
                               retiming=args.retiming)
    print(record.get("execution", {}).get("duration_s"), "s executed")
    print("outcome:", "OK" if record["success"] else "FAIL", record["reason"])
    print("objects", {k: [round(float(x), 3) for x in v[:2]] for k, v in human.objects.items()})
    (print_coffee_trace if task == "coffee" else print_trace)(tracers[-1].rows)


if __name__ == "__main__":
    main()

"""Physical task success, read from the simulated physics (not from the commanded path).

Each task has a monitor that sees the state after every 141 Hz command (``observe``) and
scores the end state (``outcome``):

- pouring: where the granules of vessel A ended: in each vessel, still in A, spilled.
- coffee: how many granules of each jar's kind ended in cup B, and whether the spoon's bowl
  circled inside B below its rim (stirring). The scoop is a model: a spoonful of the jar's
  granules is put into the bowl when it comes back up out of a jar's content; the carrying
  and tipping into B are physics (:class:`CoffeeMonitor`).
- jam: whether the knife's blade dipped into the jam in the jar, and which cells of the
  toast's top the loaded blade then swept in contact (within the jam layer's thickness).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from sim.poses import rotate
from sim.world import props
from sim.world.granules import set_granule
from sim.world.scene import Scene

# Pouring, judged as a person judges it (RLBench's pour_from_cup_to_cup counts success only
# when every particle is in the target; granules bounce off rims, so shares of A's granules):
# - POUR_MIN_IN_TARGETS: the intended vessels together hold at least 80 %: a pour that leaves
#   a fifth in A or on the table is not done.
# - POUR_MAX_SPILLED: at most 5 % (7 of 150) on the table, in no vessel and not in A: a few
#   bounced grains, not a pour beside the vessel.
# - POUR_MIN_SHARE: every intended vessel holds at least 5 % (8 of 150), a pour that clearly
#   reached it, not a few strays: the people share A unevenly among up to four vessels
#   (tilting further each time, sim/demonstrators/pouring.py), and on the RV-2A their
#   smallest share of four measured 9-12 %, so a higher floor would fail their own pours.
# - POUR_MAX_STRAY_SHARE: every other vessel at most 2 % (3 of 150), next to none: granules
#   bounce off rims and can hop into a neighbour without a pour.
POUR_MIN_IN_TARGETS = 0.80
POUR_MAX_SPILLED = 0.05
POUR_MIN_SHARE = 0.05
POUR_MAX_STRAY_SHARE = 0.02
ARRIVAL_EVERY = 5  # commands (35 ms at 141 Hz) between checks of the granules' first arrivals
# Coffee: every scoop counts (task 2 empties C into B twice: two arrivals of C, not one). A
# scoop arrives when at least 3 of its spoonful's 5 grains end in B (most of it; a person
# would not count a spoonful of which most fell beside the cup); unintended kinds hold at most
# 1 grain in B. Stirring: the bowl circles at least once (2 pi rad) in one stay inside B below
# the rim, swept about the centre of its path there (samples farther than 2 mm from it).
COFFEE_MIN_GRANULES = 3
COFFEE_MAX_STRAY = 1
STIR_MIN_ANGLE = 2.0 * np.pi  # rad
_STIR_MIN_RADIUS = 0.002  # m, closer to a stir's centre its angle is the tracker's noise
SPOONFUL = 5  # granules per scoop (a level teaspoon of 3 mm grains: one layer in the bowl)
# Where a spoonful rests in the bowl (tool frame, m): one grain on the axis and four around
# it, 0.2 mm above the bowl's floor (z = -4 mm, assets/props/spoon.xml).
_SPOONFUL_PLACES = np.array([[0.0, 0.0, 0.0], [0.0068, 0.0, 0.0], [-0.0068, 0.0, 0.0],
                             [0.0, 0.0068, 0.0], [0.0, -0.0068, 0.0]]) + [0.0, 0.0, -0.0008]
# Jam: the jam volume in the jar (assets/props/jam_jar.xml, geom "jam") and the layer on the
# blade: the blade spreads where its underside comes within the layer of the toast.
JAM_DEPTH = 0.03  # m, depth of the jam in the jar (assets/props/jam_jar.xml)
JAM_LAYER = 0.002  # m, jam on the blade (assumption: a spread layer is ~2 mm)
TOAST_CELLS = 20  # cells per toast edge: 5 mm cells
# Success: a fifth of the toast's top covered (a stated minimum; the experiments report the
# coverage beside the person's own spread too). The demonstrators' zigzags (4-6 strokes of 5-7
# cm with the blade within 2-4 mm of the toast) covered 0.21-0.48 on the RV-2A and 0.54-0.68
# with the knife moved exactly; a knife that misses the toast covers 0.
JAM_MIN_COVERAGE = 0.2
_BLADE_PROBES = (-0.5, -0.25, 0.0, 0.25)  # blade points tested for the dip, x / blade length


@dataclass(frozen=True)
class TaskOutcome:
    """Physical result of one execution.

    Attributes
    ----------
    task : str
        "pouring", "coffee" or "jam".
    success : bool
        Whether the task was done (criteria in the module constants).
    scores : Mapping[str, Any]
        JSON-able task scores (granule counts per vessel, coverage, ...).
    execution : Mapping[str, Any]
        JSON-able facts of the run (tracking error, speed violations, wall time).
    """

    task: str
    success: bool
    scores: Mapping[str, Any]
    execution: Mapping[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        """One flat JSON-able dict: task, success, the scores, and ``execution``."""
        return {"task": self.task, "success": self.success, **self.scores,
                "execution": dict(self.execution)}


def _to_local(position: np.ndarray, quaternion: np.ndarray, points: np.ndarray) -> np.ndarray:
    """World points (N, 3) in the frame at ``position`` (3,), ``quaternion`` (4,)."""
    conjugate = np.asarray(quaternion) * np.array([1.0, -1.0, -1.0, -1.0])
    return rotate(np.broadcast_to(conjugate, (len(points), 4)), points - position)


def _inside_round(local: np.ndarray, radius: float, height: float) -> np.ndarray:
    """Whether local points (N, 3) lie in the upright cylinder of ``radius``, ``height``."""
    return (np.hypot(local[:, 0], local[:, 1]) < radius) & (local[:, 2] > 0.0) & (
        local[:, 2] < height)


def _body_frame(data: mujoco.MjData, body: int) -> tuple[np.ndarray, np.ndarray]:
    return data.xpos[body].copy(), data.xquat[body].copy()


def granules_in(scene: Scene, data: mujoco.MjData, body: int, radius: float,
                height: float) -> np.ndarray:
    """Mask (G,) of the granules inside the round container ``body`` (cavity to its rim)."""
    points = data.xpos[scene.granule_bodies]
    return _inside_round(_to_local(*_body_frame(data, body), points), radius, height)


def pouring_success(received: Mapping[str, int], targets: Sequence[str], total: int,
                    spilled: int) -> bool:
    """The strict rule (module constants): the targets together hold POUR_MIN_IN_TARGETS of
    the ``total`` granules, each at least POUR_MIN_SHARE, every other vessel at most
    POUR_MAX_STRAY_SHARE, and at most POUR_MAX_SPILLED are ``spilled`` on the table
    (``received``: granules per vessel)."""
    in_targets = sum(received[t] for t in targets)
    delivered = all(received[t] >= POUR_MIN_SHARE * total for t in targets)
    clean = all(count <= POUR_MAX_STRAY_SHARE * total
                for name, count in received.items() if name not in targets)
    return bool(in_targets >= POUR_MIN_IN_TARGETS * total and delivered and clean
                and spilled <= POUR_MAX_SPILLED * total)


class PouringMonitor:
    """Scores a pour by the strict rule, and when the first granule reached each vessel."""

    def __init__(self, scene: Scene, targets: Sequence[str]) -> None:
        unknown = [t for t in targets if t not in scene.objects]
        if unknown or not targets:
            raise ValueError(f"pouring targets {list(targets)} must be some of "
                             f"{sorted(scene.objects)}")
        self.scene, self.targets = scene, tuple(dict.fromkeys(targets))
        self.arrivals: dict[str, float | None] = {name: None for name in sorted(scene.objects)}
        self._commands = 0

    def _received(self, data: mujoco.MjData) -> dict[str, int]:
        scene, v = self.scene, props.VESSEL
        return {name: int(granules_in(scene, data, scene.object_body(name), v.outer_radius,
                                      v.height).sum()) for name in sorted(scene.objects)}

    def observe(self, data: mujoco.MjData) -> None:
        """Every ARRIVAL_EVERY commands: the simulated time (s) a vessel first holds a granule."""
        self._commands += 1
        if self._commands % ARRIVAL_EVERY or self.scene.granule_bodies.size == 0:
            return
        waiting = [name for name, at in self.arrivals.items() if at is None]
        if waiting:
            for name, count in self._received(data).items():
                if count and self.arrivals[name] is None:
                    self.arrivals[name] = float(data.time)

    def outcome(self, data: mujoco.MjData) -> TaskOutcome:
        """Granules per vessel, still in A, spilled, first arrivals; success by the strict
        rule (``pouring_success``)."""
        scene, v = self.scene, props.VESSEL
        total = scene.granule_bodies.size
        received = self._received(data)
        in_a = int(granules_in(scene, data, scene.tool_body, v.outer_radius, v.height).sum())
        spilled = total - in_a - sum(received.values())
        off_table = int((data.xpos[scene.granule_bodies][:, 2] < -0.01).sum())
        return TaskOutcome(
            task="pouring",
            success=pouring_success(received, self.targets, total, spilled),
            scores={"targets": list(self.targets), "received": received,
                    "remaining_in_A": in_a, "spilled": spilled, "off_table": off_table,
                    "granules": total, "first_arrival_s": dict(self.arrivals)},
        )


class CoffeeMonitor:
    """Coffee making: spoonfuls taken from the jars, then scored in cup B with the stir.

    Scooping itself is a model (the jars' loose content is a contact-free volume): when the
    spoon's bowl centre, having dipped below a jar's content surface, comes back up through
    it, a spoonful of that jar's granules is put into the bowl, resting on its floor and
    moving with it; one spoonful per stay of the bowl over the jar (the bowl is full: a deep
    drag or a shaky hand crossing the surface again takes no second one). From there on it is
    physics: the grains ride in the bowl, fall out when it tips, land in cup B or spill. The
    score counts the grains of each kind in B at the end and the stir (the bowl circling
    inside B below its rim).
    """

    def __init__(self, scene: Scene, kinds: Sequence[str]) -> None:
        unknown = [k for k in kinds if k not in props.COFFEE_JARS]
        if unknown or not kinds:
            raise ValueError(f"coffee kinds {list(kinds)} must be some of {props.COFFEE_JARS}")
        # the scoops in order, repeats kept (task 2: C, C, D); ``kinds`` without repeats
        self.scene, self.plan, self.kinds = scene, tuple(kinds), tuple(dict.fromkeys(kinds))
        self._spoonfuls: list[tuple[str, np.ndarray]] = []  # (jar, granule bodies) per scoop
        self._arrived: list[float | None] = []  # simulated time a grain of scoop k entered B
        self._commands = 0
        self._bowl_in_b: list[np.ndarray] = []  # bowl centre in B's frame per command
        self._dipped: dict[str, bool] = {jar: False for jar in props.COFFEE_JARS}
        # a spoonful was taken in this stay of the bowl over the jar: the bowl is full, and
        # crossing the surface again before it leaves the jar (a deep drag, a shaky hand)
        # takes no second one
        self._filled: dict[str, bool] = {jar: False for jar in props.COFFEE_JARS}
        self.scoops: list[str] = []  # jars a spoonful was taken from, in order
        sources = np.array(scene.granule_sources)
        self._waiting = {jar: list(scene.granule_bodies[sources == jar])
                         for jar in props.COFFEE_JARS}
        self._velocity = np.zeros(6)

    def _take_spoonful(self, data: mujoco.MjData, jar: str) -> None:
        scene, waiting = self.scene, self._waiting[jar]
        count = min(SPOONFUL, len(waiting))
        if count == 0:
            return
        bowl_pos, bowl_quat = _body_frame(data, scene.tool_body)
        mujoco.mj_objectVelocity(scene.model, data, mujoco.mjtObj.mjOBJ_BODY, scene.tool_body,
                                 self._velocity, 0)
        world = bowl_pos + rotate(np.broadcast_to(bowl_quat, (count, 4)),
                                        _SPOONFUL_PLACES[:count])
        bodies = []
        for position in world:
            bodies.append(int(waiting.pop(0)))
            set_granule(scene.model, data, bodies[-1], position, self._velocity[3:])
        self.scoops.append(jar)
        self._spoonfuls.append((jar, np.array(bodies)))
        self._arrived.append(None)

    def _in_b(self, data: mujoco.MjData, bodies: np.ndarray) -> np.ndarray:
        """Mask of the granule ``bodies`` inside cup B (cavity to its rim)."""
        v = props.VESSEL
        local = _to_local(*_body_frame(data, self.scene.object_body("B")), data.xpos[bodies])
        return _inside_round(local, v.outer_radius, v.height)

    def observe(self, data: mujoco.MjData) -> None:
        """Take spoonfuls (see the class) and record the bowl centre relative to cup B."""
        scene = self.scene
        bowl = data.xpos[scene.tool_body][None, :]
        for jar in props.COFFEE_JARS:
            local = _to_local(*_body_frame(data, scene.object_body(jar)), bowl)[0]
            over = np.hypot(local[0], local[1]) < props.JAR.inner_radius
            below = over and local[2] < props.COFFEE_JAR_FILL
            if not over:
                self._filled[jar] = False  # the bowl left the jar: the next dip is a new scoop
            if self._dipped[jar] and not below:
                self._dipped[jar] = False
                if over and not self._filled[jar]:  # came up through the surface, in the jar
                    self._take_spoonful(data, jar)
                    self._filled[jar] = True
            elif below:
                self._dipped[jar] = True
        self._bowl_in_b.append(_to_local(*_body_frame(data, scene.object_body("B")), bowl)[0])
        self._commands += 1
        if self._commands % ARRIVAL_EVERY == 0:
            for k, (_, bodies) in enumerate(self._spoonfuls):
                if self._arrived[k] is None and self._in_b(data, bodies).any():
                    self._arrived[k] = float(data.time)

    def stir_angle(self) -> float:
        """Largest angle (rad) the bowl sweeps in one stay inside B, about the centre of its
        path in that stay: stirring is circling, wherever in the cup the circle lies (about
        B's axis, a small circle a few millimetres off it sweeps almost nothing)."""
        if not self._bowl_in_b:
            return 0.0
        local = np.array(self._bowl_in_b)
        v = props.VESSEL
        radial = np.hypot(local[:, 0], local[:, 1])
        inside = (radial < v.inner_radius) & (local[:, 2] > v.bottom) & (local[:, 2] < v.height)
        best = 0.0
        for stay in _runs(inside):
            offsets = local[stay, :2] - local[stay, :2].mean(axis=0)
            offsets = offsets[np.hypot(offsets[:, 0], offsets[:, 1]) >= _STIR_MIN_RADIUS]
            if len(offsets) < 2:
                continue
            turns = np.diff(np.arctan2(offsets[:, 1], offsets[:, 0]))
            swept = np.cumsum((turns + np.pi) % (2.0 * np.pi) - np.pi)
            best = max(best, float(np.abs(swept).max()))
        return best

    def outcome(self, data: mujoco.MjData) -> TaskOutcome:
        """Granules of each kind in B, the scoops that arrived in order, and the stir; success
        when every planned scoop arrived, in the plan's order, no other kind came in and the
        bowl stirred inside B."""
        scene, v = self.scene, props.VESSEL
        in_b = granules_in(scene, data, scene.object_body("B"), v.outer_radius, v.height)
        sources = np.array(scene.granule_sources)
        carried = {kind: int((in_b & (sources == kind)).sum()) for kind in props.COFFEE_JARS}
        angle = self.stir_angle()
        per_scoop = [int(self._in_b(data, bodies).sum()) for _, bodies in self._spoonfuls]
        arrived = sorted((at, k) for k, at in enumerate(self._arrived)
                         if at is not None and per_scoop[k] >= COFFEE_MIN_GRANULES)
        arrivals = [self._spoonfuls[k][0] for _, k in arrived]
        clean = all(carried[k] <= COFFEE_MAX_STRAY for k in props.COFFEE_JARS
                    if k not in self.kinds)
        stirred = angle >= STIR_MIN_ANGLE
        return TaskOutcome(
            task="coffee",
            success=bool(arrivals == list(self.plan) and clean and stirred),
            scores={"kinds": list(self.kinds), "plan": list(self.plan),
                    "scooped_from": list(self.scoops), "carried_into_B": carried,
                    "per_scoop_in_B": per_scoop, "arrivals": arrivals,
                    "arrival_s": [at for at, _ in arrived],
                    "stir_turns": angle / (2.0 * np.pi), "stirred": bool(stirred)},
        )


class JamMonitor:
    """Scores jam spreading: blade dipped into the jam, then the toast's top swept."""

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.loaded = False
        self.dip_step: int | None = None
        self.covered = np.zeros((TOAST_CELLS, TOAST_CELLS), dtype=bool)
        self.swept_unloaded = False  # the blade touched the toast before any jam
        self._steps = 0
        t = props.TOAST
        centres = (np.arange(TOAST_CELLS) + 0.5) / TOAST_CELLS - 0.5
        gx, gy = np.meshgrid(centres * t.size_x, centres * t.size_y, indexing="ij")
        self._cells = np.column_stack([gx.ravel(), gy.ravel(), np.full(gx.size, t.thickness)])
        k = props.KNIFE
        self._probes = np.array([[f * k.blade_length, 0.0, 0.0] for f in _BLADE_PROBES])
        self._blade = scene.geom_id("tool/knife_blade")
        self._toast = scene.geom_id("toast/toast")
        self._fromto = np.zeros(6)

    def observe(self, data: mujoco.MjData) -> None:
        """Check the dip into the jam and mark the toast cells the loaded blade sweeps."""
        scene, k = self.scene, props.KNIFE
        self._steps += 1
        blade_pos, blade_quat = _body_frame(data, scene.tool_body)
        if not self.loaded:
            probes = blade_pos + rotate(np.broadcast_to(blade_quat, (len(self._probes), 4)),
                                              self._probes)
            local = _to_local(*_body_frame(data, scene.object_body("jar")), probes)
            jar = props.JAR
            if _inside_round(local - [0.0, 0.0, jar.bottom], jar.inner_radius, JAM_DEPTH).any():
                self.loaded, self.dip_step = True, self._steps
        gap = mujoco.mj_geomDistance(scene.model, data, self._blade, self._toast,
                                     JAM_LAYER * 2, self._fromto)
        if gap > JAM_LAYER:
            return
        if not self.loaded:
            self.swept_unloaded = True
            return
        toast_pos, toast_quat = _body_frame(data, scene.object_body("toast"))
        world_cells = toast_pos + rotate(np.broadcast_to(toast_quat, (len(self._cells), 4)),
                                               self._cells)
        in_blade = _to_local(blade_pos, blade_quat, world_cells)
        under = ((np.abs(in_blade[:, 0]) <= 0.5 * k.blade_length)
                 & (np.abs(in_blade[:, 1]) <= 0.5 * k.blade_width)
                 & (np.abs(in_blade[:, 2]) <= 0.5 * k.blade_thickness + JAM_LAYER))
        self.covered |= under.reshape(self.covered.shape)

    @property
    def coverage(self) -> float:
        """Share of the toast's top cells covered with jam, 0..1."""
        return float(self.covered.mean())

    def outcome(self, data: mujoco.MjData) -> TaskOutcome:
        """Dipped, coverage; success when dipped and the coverage reaches the threshold."""
        return TaskOutcome(
            task="jam",
            success=bool(self.loaded and self.coverage >= JAM_MIN_COVERAGE),
            scores={"dipped": bool(self.loaded), "coverage": self.coverage,
                    "touched_toast_before_dip": bool(self.swept_unloaded)},
        )


Monitor = PouringMonitor | CoffeeMonitor | JamMonitor


def make_monitor(scene: Scene, targets: Sequence[str] | None = None) -> Monitor:
    """The monitor of ``scene.task``; ``targets`` are the intended vessels (pouring) or jar
    kinds (coffee, default C, D, E); jam has none."""
    if scene.task == "pouring":
        return PouringMonitor(scene, targets or ())
    if scene.task == "coffee":
        return CoffeeMonitor(scene, targets or props.COFFEE_JARS)
    return JamMonitor(scene)


def _runs(mask: np.ndarray) -> list[np.ndarray]:
    """Index arrays of the maximal runs of True in ``mask``, shape (N,) of bool."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], mask.astype(np.int8), [0]])))
    return [np.arange(start, end) for start, end in zip(edges[::2], edges[1::2], strict=True)]

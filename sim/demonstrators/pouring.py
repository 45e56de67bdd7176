"""The pouring demonstrator (dissertation section 4.2): vessel A held, poured into B..E.

A person picks vessel A up from where it stands, carries it beside each target in turn,
tips it briskly until its lip is over the target's opening, then slowly on past the angle
where the granules flow (a little further at each pour, so that every target gets a share
and the last pour empties A), sets it upright again, and finally puts it back. The pouring side
is the same in the world every time (a person at a table pours with the same hand to the
same side, and the method needs it: docs/method.md): the lip points to world -x, where the
RV-2A reaches vessel A best.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from deduction import Demonstration
from sim.demonstrators.motion import reach_duration
from sim.demonstrators.script import MotionScript
from sim.demonstrators.tracker import FASTRAK, record
from sim.poses import rotate, tool_quaternion
from sim.world.layout import POURING_REGION, POURING_SEPARATION, VESSEL_A_REGION, sample_separated
from sim.world.props import TASK_OBJECTS, VESSEL

VESSELS = TASK_OBJECTS["pouring"]  # ("B", "C", "D", "E"), section 4.2
ORDERS = ("same", "arbitrary")  # section 4.2
POUR_YAW = float(np.pi)  # rad, yaw of vessel A: its lip (+x) towards world -x
_LIP = np.array([VESSEL.outer_radius, 0.0, VESSEL.height])  # m, lip in vessel A's frame

# How the person pours (assumptions, chosen as a person pours and calibrated on Table 4.6).
_YAW_JITTER = float(np.radians(4.0))  # rad, spread of the pouring side between pours
# Tilts: of the granules of the scoring scene (150 of 4 mm, ~2 cm deep in A) a single pour
# to 92, 96, 100, 105 and 114 degrees let 0, 5, 25, 65 and 100 % run out (sim.task.replay's
# kinematic flange, the demonstration played 4x slower as the RV-2A replays it).
_TILT = (float(np.radians(116.0)), float(np.radians(124.0)))  # rad, the last pour: empty A
_SHARE_TILT = (float(np.radians(97.0)), float(np.radians(105.0)))  # rad, band of partial pours
_SHARE_JITTER = float(np.radians(1.0))  # rad, less than half a step of the shares
_POUR_SWEEP = (float(np.radians(15.0)), float(np.radians(20.0)))  # rad, tipped slowly at the end
_BEFORE_FLOW = float(np.radians(4.0))  # rad: the brisk part stops short of where A's rest runs
_LIP_OVER_CENTRE = (-0.012, 0.002)  # m, lip beyond the target's centre, along the pour
_LIP_ABOVE_RIM = (0.020, 0.030)  # m, lip height above the target's rim
_CARRY_ABOVE_RIM = (0.035, 0.050)  # m, bottom of A above the rims while it is upright
_LIFT_HEIGHT = (0.085, 0.10)  # m, via point over the resting place
_HOLD = (0.25, 0.45)  # s, the slow end of the tipping, while the granules run out
_FLOW_APPROACH = 0.6  # fraction of the tilt that places the hover (see _pour)
_HOVER_OFFSET = 0.10  # m, typical hover of A's axis behind a target (from the two above)
_TILT_TIME = 0.34  # s, mean time to tip
_UNTILT_TIME = 0.32  # s, mean time to set upright
_REACH_BASE, _REACH_PER_BIT = 0.06, 0.075  # s, s/bit: Fitts' law of the carrying reaches
_PICK_TIME = 0.22  # s, mean time of the lift from the table to the via point
_PLACE_TIME = 0.25  # s, mean time of the final set-down
_STILL = (0.0, 0.10)  # s, still before the pick-up and after the put-down
_PUT_BACK = 0.01  # m, how far from the pick-up place vessel A is put down, at most
# The RV-2A grasps vessel A from the side (sim/robot/grasps.py): its gripper, flange and wrist
# housing (radius 0.049 m, sim/robot/rv2a.py) stand out to ~0.21 m from A's axis, low down.
_HAND_REACH = 0.21  # m, from A's axis along its grasp direction
_HAND_CLEARANCE = VESSEL.outer_radius + 0.06  # m, vessel centre to that corridor's axis
_SHORTEST_ORDER = 0.85  # probability that an arbitrary order is the shortest route
_HESITATION = (0.02, 0.10)  # s, pause before each carry when keeping the same order
_DETOUR = (0.015, 0.05)  # m, sideways detour of a carry when keeping the same order


@dataclass(frozen=True)
class PouringEnvironment:
    """Where the vessels stand: ``objects`` B..E as (x, y, 0, 0), vessel A's place (x, y)."""

    objects: dict[str, tuple[float, float, float, float]]
    vessel_a: tuple[float, float]

    @property
    def rest_pose(self) -> np.ndarray:
        """Pose of vessel A standing at its place, shape (7,): where it is picked up."""
        return np.array([*self.vessel_a, 0.0, *tool_quaternion(POUR_YAW)])


def _hand_side_clear(points: np.ndarray) -> bool:
    """Whether no vessel stands where the hand (the RV-2A's wrist) reaches vessel A from.

    The flange axis runs along vessel A's +y (``sim/robot/grasps.py``), so gripper, flange and wrist
    stand on A's -y side: with the lip towards world -x, on world +y. The corridor starts at
    A's wall and runs ``_HAND_REACH`` out from A's axis that way.
    """
    grasp = -np.array([-np.sin(POUR_YAW), np.cos(POUR_YAW)])  # from A's axis to the wrist
    start = points[0] + grasp * VESSEL.outer_radius
    end = points[0] + grasp * _HAND_REACH
    for other in points[1:]:
        along = np.clip(np.dot(other - start, end - start) / np.dot(end - start, end - start),
                        0.0, 1.0)
        if np.linalg.norm(other - (start + along * (end - start))) < _HAND_CLEARANCE:
            return False
    return True


def sample_pouring_environment(rng: np.random.Generator) -> PouringEnvironment:
    """Five vessels at random in the pouring region, apart enough for a hand (section 4.2),
    and none on the side vessel A is grasped from."""
    regions = [VESSEL_A_REGION] + [POURING_REGION] * len(VESSELS)
    points = sample_separated(regions, 5, POURING_SEPARATION, rng)
    while not _hand_side_clear(points):
        points = sample_separated(regions, 5, POURING_SEPARATION, rng)
    objects = {name: (float(x), float(y), 0.0, 0.0)
               for name, (x, y) in zip(VESSELS, points[1:], strict=True)}
    return PouringEnvironment(objects, (float(points[0, 0]), float(points[0, 1])))


def _approach_point(env: PouringEnvironment, name: str) -> np.ndarray:
    """Where vessel A hovers beside target ``name`` before tipping, (x, y) m (nominal)."""
    x, y = env.objects[name][:2]
    return np.array([x - np.cos(POUR_YAW) * _HOVER_OFFSET, y - np.sin(POUR_YAW) * _HOVER_OFFSET])


def route_length(env: PouringEnvironment, order: Sequence[str]) -> float:
    """Horizontal length (m) of carrying A from its place over ``order`` and back."""
    points = [np.array(env.vessel_a)] + [_approach_point(env, n) for n in order]
    points.append(points[0])
    return float(sum(np.linalg.norm(b - a) for a, b in itertools.pairwise(points)))


def choose_order(env: PouringEnvironment, targets: Sequence[str], order: str,
                 rng: np.random.Generator) -> tuple[str, ...]:
    """The order of the pours: B, C, D, E as given (``"same"``), or a person's own choice
    (``"arbitrary"``): the shortest route with probability 0.85, any other order else."""
    if order not in ORDERS:
        raise ValueError(f"order must be one of {ORDERS}; got {order!r}")
    targets = tuple(targets)
    if order == "same":
        return targets
    orders = sorted(itertools.permutations(targets), key=lambda o: route_length(env, o))
    if len(orders) == 1 or rng.random() < _SHORTEST_ORDER:
        return orders[0]
    return orders[int(rng.integers(1, len(orders)))]


def _lip_at(lip: np.ndarray, yaw: float, tilt: float) -> np.ndarray:
    """Tool pose of vessel A tipped by ``tilt`` with its lip at ``lip`` (m), shape (7,)."""
    quaternion = tool_quaternion(yaw, tilt)
    return np.concatenate([lip - rotate(quaternion, _LIP), quaternion])


def _lip_point(env: PouringEnvironment, name: str, yaw: float,
               rng: np.random.Generator) -> np.ndarray:
    """Where the lip is while pouring into ``name``: over its opening, above its rim (m)."""
    x, y = env.objects[name][:2]
    lip = np.array([x, y, VESSEL.height + rng.uniform(*_LIP_ABOVE_RIM)])
    return lip + np.array([np.cos(yaw), np.sin(yaw), 0.0]) * rng.uniform(*_LIP_OVER_CENTRE)


def pour_tilt(index: int, count: int, rng: np.random.Generator) -> float:
    """Largest tilt (rad) of pour ``index`` (0-based) of ``count`` from one vessel A.

    A person sharing one vessel's content among several cups tips it a little further at each
    pour and empties it at the last (``_TILT``); the earlier pours stop within the band where
    the granules run out (``_SHARE_TILT``), the further the more has been poured already.
    """
    if index == count - 1:
        return float(rng.uniform(*_TILT))
    low, high = _SHARE_TILT
    return float(low + (high - low) * (index + 1) / count + rng.uniform(-1.0, 1.0) * _SHARE_JITTER)


def _pour(script: MotionScript, env: PouringEnvironment, name: str, tilt: float,
          flowing: float, rng: np.random.Generator, hesitant: bool) -> None:
    """Carry A over ``name`` from where the script is, and pour (labelled "pour:<name>")
    tipping it to ``tilt`` (rad); what is left in A begins to run at ``flowing`` (rad)."""
    yaw = POUR_YAW + rng.normal(0.0, _YAW_JITTER)
    lip = _lip_point(env, name, yaw, rng)
    upright_quaternion = tool_quaternion(yaw)
    carry_z = VESSEL.height + rng.uniform(*_CARRY_ABOVE_RIM)
    # Hovering where A's axis would be at 60 % of the tilt with the lip over the opening,
    # the lip stays over the opening from the flow angle on while A tips (checked in tests).
    arriving = _lip_at(lip, yaw, _FLOW_APPROACH * tilt)
    hover = np.concatenate([arriving[:2] + rng.normal(0.0, 0.002, 2), [carry_z],
                            upright_quaternion])
    start = script.pose
    distance = float(np.linalg.norm(hover[:3] - start[:3]))
    if hesitant:
        script.pause(rng.uniform(*_HESITATION))
    if distance > 0.05:
        middle = 0.5 * (start[:3] + hover[:3])
        middle[2] = max(start[2], hover[2]) + rng.uniform(0.005, 0.02)
        if hesitant:
            across = np.cross(hover[:3] - start[:3], [0.0, 0.0, 1.0])
            middle += across / max(np.linalg.norm(across), 1e-9) * rng.uniform(*_DETOUR) * (
                rng.choice([-1.0, 1.0]))
        blend = 0.5 * (start[3:] + hover[3:])
        script.reach(np.concatenate([middle, blend / np.linalg.norm(blend)]),
                     0.5 * reach_duration(distance, _REACH_BASE, _REACH_PER_BIT), via=True)
        script.reach(hover, 0.5 * reach_duration(distance, _REACH_BASE, _REACH_PER_BIT))
    else:
        script.reach(hover, reach_duration(distance, _REACH_BASE, _REACH_PER_BIT))
    with script.action(f"pour:{name}"):
        # Tip briskly to about where the granules begin to flow, then on slowly while they
        # run out (a fast turn past the flow angle would fling them beyond the target).
        brisk = min(tilt - rng.uniform(*_POUR_SWEEP), flowing - _BEFORE_FLOW)
        script.reach(_lip_at(lip, yaw, brisk), _TILT_TIME)
        held = _lip_at(lip + rng.normal(0.0, 0.0015, 3), yaw, tilt)
        script.reach(held, rng.uniform(*_HOLD), paced=False)
        back = np.concatenate([hover[:3] + rng.normal(0.0, 0.003, 3), upright_quaternion])
        back[2] = max(back[2], carry_z)
        script.reach(back, _UNTILT_TIME)


def pouring_demonstration(env: PouringEnvironment, order: Sequence[str],
                          rng: np.random.Generator, hesitant: bool = False) -> Demonstration:
    """One demonstration pouring into ``order`` in ``env``, labelled, as the FASTRAK records it.

    ``hesitant`` adds the pauses and detours of a person keeping an imposed order (section
    4.2.1: "human operator needs to pay more attentions to unnatural operating orders").
    """
    unknown = [name for name in order if name not in env.objects]
    if unknown:
        raise ValueError(f"no vessel {unknown[0]!r} to pour into; the vessels are "
                         f"{', '.join(env.objects)}")
    rest_yaw = POUR_YAW + rng.normal(0.0, _YAW_JITTER)
    rest = np.array([*env.vessel_a, 0.0, *tool_quaternion(rest_yaw)])
    script = MotionScript(rest, rng, reference=tool_quaternion(POUR_YAW))
    script.pause(rng.uniform(*_STILL))
    first = _approach_point(env, order[0])
    toward = (first - rest[:2]) / max(float(np.linalg.norm(first - rest[:2])), 1e-9)
    lift = np.concatenate([rest[:2] + 0.015 * toward, [rng.uniform(*_LIFT_HEIGHT)], rest[3:]])
    script.reach(lift, _PICK_TIME, via=True)
    flowing = _SHARE_TILT[0]  # what A holds begins to run here; later where the last pour ended
    for index, name in enumerate(order):
        tilt = pour_tilt(index, len(order), rng)
        _pour(script, env, name, tilt, flowing, rng, hesitant)
        flowing = tilt
    place = rest.copy()
    place[:2] += rng.uniform(-_PUT_BACK, _PUT_BACK, 2) / np.sqrt(2.0)
    above = np.concatenate([place[:2], [rng.uniform(*_LIFT_HEIGHT)], place[3:]])
    distance = float(np.linalg.norm(above[:3] - script.pose[:3]))
    script.reach(above, reach_duration(distance, _REACH_BASE, _REACH_PER_BIT), via=True)
    script.reach(place, _PLACE_TIME)
    script.pause(rng.uniform(*_STILL))
    poses, labels = record(script, rng)
    return Demonstration(poses, env.objects, FASTRAK.rate, labels)


def pouring(targets: Sequence[str] = ("B", "C"), order: str = "same", count: int = 18,
            rng: np.random.Generator | None = None, progress: bool = False
            ) -> list[Demonstration]:
    """``count`` pouring demonstrations of one setting, each in a fresh random environment.

    Parameters
    ----------
    targets : sequence of str
        The vessels poured into, in the imposed order: ("B", "C"), ("B", "C", "D") or
        ("B", "C", "D", "E") in the dissertation.
    order : {"same", "arbitrary"}
        Pour in ``targets`` order every time, or in the order the person chooses.
    count : int
        Number of demonstrations (18 per setting in section 4.2).
    rng : numpy.random.Generator
        The only source of randomness (required).
    progress : bool
        Show a progress bar.
    """
    if rng is None:
        raise ValueError("pouring needs an explicit numpy.random.Generator (rng=...)")
    if count < 1:
        raise ValueError(f"count must be at least 1; got {count}")
    if not targets or len(set(targets)) != len(targets):
        raise ValueError(f"targets must be distinct vessels; got {list(targets)}")
    demonstrations = []
    for _ in tqdm(range(count), desc="pouring", disable=not progress, leave=False):
        env = sample_pouring_environment(rng)
        sequence = choose_order(env, targets, order, rng)
        demonstrations.append(pouring_demonstration(env, sequence, rng, order == "same"))
    return demonstrations

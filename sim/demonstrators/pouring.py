"""The pouring demonstrator (dissertation section 4.2): vessel A held, poured into B..E.

A person picks vessel A up from where it stands, carries it beside each target in turn,
tips it briskly until its lip is over the target's opening, then slowly on past the angle
where the granules flow (a little further at each pour, so that every target gets a share
and the last pour empties A), sets it upright again, and finally puts it back. The pouring side
is about the same in the world every time (a person at a table pours with the same hand to
the same side, and the method needs it: docs/method.md): the lip points to world -x, where the
RV-2A reaches vessel A best. How much all this varies is the ``profile``
(``sim.demonstrators.profiles``): ``"tidy"`` people vary little; ``"lab"`` people pour from
where they stand, at their own pace, along their own routes, with pauses, shakes and
corrected mistakes.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from deduction import Demonstration
from deduction.console import with_progress
from sim.demonstrators.motion import reach_duration
from sim.demonstrators.profiles import (
    DEFAULT_PROFILE,
    TIDY,
    Profile,
    Spread,
    chance,
    integer,
    normal,
    profile_of,
    uniform,
)
from sim.demonstrators.script import MotionScript
from sim.demonstrators.tracker import FASTRAK, measure_objects, record
from sim.poses import rotate, tool_quaternion
from sim.world.layout import POURING_REGION, POURING_SEPARATION, VESSEL_A_REGION, sample_separated
from sim.world.props import TASK_OBJECTS, VESSEL

VESSELS = TASK_OBJECTS["pouring"]  # ("B", "C", "D", "E"), section 4.2
ORDERS = ("same", "arbitrary")  # section 4.2
POUR_YAW = float(np.pi)  # rad, yaw of vessel A: its lip (+x) towards world -x
_LIP = np.array([VESSEL.outer_radius, 0.0, VESSEL.height])  # m, lip in vessel A's frame

# How the person pours (assumptions, chosen as a person pours and calibrated on Table 4.6;
# what varies between people is in the profile, sim/demonstrators/profiles.py).
# Tilts: of the granules of the scoring scene (150 of 4 mm, ~2 cm deep in A) a single pour
# to 92, 96, 100, 105 and 114 degrees let 0, 5, 25, 65 and 100 % run out (sim.task.replay's
# kinematic flange, the demonstration played 4x slower as the RV-2A replays it): the last pour
# (``Profile.last_tilt``, 116-124 deg tidy) empties A.
_SHARE_TILT = (float(np.radians(97.0)), float(np.radians(105.0)))  # rad, band of partial pours
# The same measurements as a curve, (tilt in degrees, share of A run out): a person who shares
# A evenly (``Profile.even_shares``, lab) tips pour k of n to where k/n of it has run out,
# instead of spreading the pours evenly over _SHARE_TILT: with the even band the third of four
# pours (to 103 deg, where about half has run out, after 101 deg) gave the robot replaying
# people's own pours 1-3 of 150 granules, under the 5 % a target must get (3 of 10 runs).
_OUTFLOW = ((92.0, 0.0), (96.0, 0.05), (100.0, 0.25), (105.0, 0.65), (114.0, 1.0))
_POUR_SWEEP = (float(np.radians(15.0)), float(np.radians(20.0)))  # rad, tipped slowly at the end
_BEFORE_FLOW = float(np.radians(4.0))  # rad: the brisk part stops short of where A's rest runs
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
_REST_YAW_JITTER = float(np.radians(4.0))  # rad, largest spread of A's yaw where it stands
_NEIGHBOUR = 0.25  # m, along the carry's line: a vessel this far ahead of A's place is passed
# while A still rises from a low lift (measured: 0 of 180 lab demonstrations under a rim; the
# rim-to-rim 2 x 35 mm + 90 mm = 0.16 m, taken all round A, raised Table 4.4 errors ~15 %)
_IN_THE_WAY = 2 * VESSEL.outer_radius + 0.02  # m, off the carry's line: A's and their radii,
# plus the route's sideways bow (LAB_ROUTE_BEND, 20 mm)
_WRONG_PAUSE = Spread(0.1, 0.4)  # s, the halt after starting toward a wrong vessel (lab)
_REGRASP_PAUSE = Spread(0.2, 0.6)  # s, A set down for a new grip (lab)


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


@dataclass(frozen=True)
class Habit:
    """How one person pours, the same through a demonstration (lab people; zero for tidy).

    ``stance`` (rad) turns the pour side with where the person stands; ``carry`` (m) raises
    every carry (and so every hover before a pour); ``lip_height``, ``lip_along`` and
    ``lip_side`` (m) move where the lip is held over every target: up, along the pour,
    across it; ``approach`` (a share of the
    tilt, added to _FLOW_APPROACH) is how far back A waits before it is tipped.
    """

    stance: float = 0.0
    carry: float = 0.0
    lip_height: float = 0.0
    lip_along: float = 0.0
    lip_side: float = 0.0
    approach: float = 0.0

    @classmethod
    def draw(cls, rng: np.random.Generator, profile: Profile) -> Habit:
        """A person's habits from ``profile`` (no draw for a spread of one value)."""
        return cls(uniform(rng, profile.stance_yaw), uniform(rng, profile.carry_habit),
                   uniform(rng, profile.lip_height_habit), uniform(rng, profile.lip_along_habit),
                   uniform(rng, profile.lip_side_habit), uniform(rng, profile.approach_habit))


def _lift_height(env: PouringEnvironment, drawn: float, profile: Profile,
                 toward: Sequence[np.ndarray]) -> float:
    """How high A is lifted over its place (m): as drawn, or, with a vessel in the way of
    the carry to or from the points ``toward`` (x, y), at least
    ``profile.lift_over_neighbours`` over the rims: a person lifts A clear of a neighbour
    before carrying it over that way, and sets it down from there (lab people lift only 50-80
    mm, under the 90 mm rims: without this, 9 of 180 lab demonstrations ran A's bottom into
    a neighbour's rim). In the way: a vessel whose centre lies ahead of A's place, at most
    _NEIGHBOUR along the line to a point and _IN_THE_WAY across it."""
    if profile.lift_over_neighbours <= 0.0:
        return drawn
    place = np.array(env.vessel_a)
    for point in toward:
        direction = np.asarray(point, dtype=np.float64) - place
        length = float(np.linalg.norm(direction))
        if length < 1e-9:
            continue
        unit = direction / length
        for x, y, *_ in env.objects.values():
            offset = np.array([x, y]) - place
            along = float(offset @ unit)
            across = abs(float(offset[0] * unit[1] - offset[1] * unit[0]))
            if 0.0 < along <= _NEIGHBOUR and across <= _IN_THE_WAY:
                return max(drawn, VESSEL.height + profile.lift_over_neighbours)
    return drawn


def _emptying(lip: np.ndarray, yaw: float, tilt: float, profile: Profile) -> np.ndarray:
    """Where the lip is held at ``tilt`` (rad): past level (90 deg) the whole opening lets
    granules out and throws them along the pour, so a person emptying A draws it back
    towards themselves by ``profile.empty_shift`` per 30 deg past level (m; 0 for tidy)."""
    past = tilt - 0.5 * np.pi
    if profile.empty_shift == 0.0 or past <= 0.0:
        return lip
    back = profile.empty_shift * past / np.radians(30.0)
    return lip - np.array([np.cos(yaw), np.sin(yaw), 0.0]) * back


def _lip_point(env: PouringEnvironment, name: str, yaw: float, rng: np.random.Generator,
               profile: Profile, habit: Habit = Habit()) -> np.ndarray:
    """Where the lip is while pouring into ``name``: over its opening, above its rim (m)."""
    x, y = env.objects[name][:2]
    lip = np.array([x, y, VESSEL.height + uniform(rng, profile.lip_above_rim)
                    + habit.lip_height])
    lip = lip + np.array([np.cos(yaw), np.sin(yaw), 0.0]) * (
        uniform(rng, profile.lip_over_centre) + habit.lip_along)
    sideways = uniform(rng, profile.lip_sideways) + habit.lip_side
    return lip + np.array([-np.sin(yaw), np.cos(yaw), 0.0]) * sideways if sideways else lip


def pour_tilt(index: int, count: int, rng: np.random.Generator,
              profile: Profile = TIDY) -> float:
    """Largest tilt (rad) of pour ``index`` (0-based) of ``count`` from one vessel A.

    A person sharing one vessel's content among several cups tips it a little further at each
    pour and empties it at the last (``profile.last_tilt``); the earlier pours stop within the
    band where the granules run out (``_SHARE_TILT``), the further the more has been poured
    already (jittered by ``profile.share_jitter``, less than half a step of the shares tidy).
    With ``profile.even_shares`` (lab) pour k of n stops where k/n of A has run out
    (``_OUTFLOW``), so every target gets about an equal share.
    """
    if index == count - 1:
        return uniform(rng, profile.last_tilt)
    if profile.even_shares:
        degrees, shares = np.array(_OUTFLOW).T
        tilt = float(np.radians(np.interp((index + 1) / count, shares, degrees)))
        return tilt + float(rng.uniform(-1.0, 1.0)) * profile.share_jitter
    low, high = _SHARE_TILT
    return float(low + (high - low) * (index + 1) / count
                 + rng.uniform(-1.0, 1.0) * profile.share_jitter)


def _carry(script: MotionScript, goal: np.ndarray, rng: np.random.Generator, profile: Profile,
           hesitant: bool) -> None:
    """Carry A upright from where the script is to ``goal`` (pose, shape (7,)).

    Long carries pass through ``profile.via_points`` via points on an arc that rises by
    ``profile.arc_rise`` over the higher end (A's bottom stays over the rims) and bows
    sideways by ``profile.route_bend``: over or around the vessels in between. ``hesitant``
    adds the pause and the sideways detour of a person keeping an imposed order.
    """
    start = script.pose
    distance = float(np.linalg.norm(goal[:3] - start[:3]))
    if hesitant:
        script.pause(rng.uniform(*_HESITATION))
    if distance <= 0.05:
        script.reach(goal, reach_duration(distance, _REACH_BASE, _REACH_PER_BIT))
        return
    vias = integer(rng, profile.via_points)
    bend = uniform(rng, profile.route_bend)
    across = np.cross(goal[:3] - start[:3], [0.0, 0.0, 1.0])
    across /= max(float(np.linalg.norm(across)), 1e-9)
    detour = 0.0
    duration = reach_duration(distance, _REACH_BASE, _REACH_PER_BIT) / (vias + 1)
    for step in range(1, vias + 1):
        share = step / (vias + 1)
        bow = float(np.sin(np.pi * share))
        middle = (1.0 - share) * start[:3] + share * goal[:3]
        middle[2] = max(start[2], goal[2]) + uniform(rng, profile.arc_rise) * (
            bow if vias > 1 else 1.0)
        if hesitant and step == 1:
            detour = rng.uniform(*_DETOUR) * rng.choice([-1.0, 1.0])
        if detour or bend:
            middle = middle + across * (detour + bend) * bow
        blend = (1.0 - share) * start[3:] + share * goal[3:]
        script.reach(np.concatenate([middle, blend / np.linalg.norm(blend)]), duration, via=True)
    script.reach(goal, duration)


def _pour(script: MotionScript, env: PouringEnvironment, name: str, tilt: float,
          flowing: float, rng: np.random.Generator, hesitant: bool, profile: Profile = TIDY,
          habit: Habit = Habit(), wrong: str | None = None, emptying: bool = True) -> None:
    """Carry A over ``name`` from where the script is, and pour (labelled "pour:<name>")
    tipping it to ``tilt`` (rad); what is left in A begins to run at ``flowing`` (rad).
    Only the pour that empties A (``emptying``) may end in small shakes: a person sharing A
    among cups stops each partial pour when the cup has its share, and shakes the last grains
    out of A when it is to be empty.

    ``habit`` is how this person pours (:class:`Habit`); ``wrong`` names a
    vessel the carry first starts toward, stops and turns away from (not a pour).
    """
    yaw = POUR_YAW + habit.stance + normal(rng, profile.yaw_jitter)
    lip = _lip_point(env, name, yaw, rng, profile, habit)
    upright_quaternion = tool_quaternion(yaw)
    carry_z = VESSEL.height + uniform(rng, profile.carry_above_rim) + habit.carry
    # Hovering where A's axis would be at 60 % of the tilt with the lip over the opening,
    # the lip stays over the opening from the flow angle on while A tips (checked in tests).
    arriving = _lip_at(lip, yaw, (_FLOW_APPROACH + habit.approach) * tilt)
    hover = np.concatenate([arriving[:2] + normal(rng, profile.hover_noise, 2), [carry_z],
                            upright_quaternion])
    if wrong is not None:
        start = script.pose
        toward = np.concatenate([_approach_point(env, wrong), [carry_z], upright_quaternion])
        share = uniform(rng, profile.wrong_share)
        halted = np.concatenate([(1.0 - share) * start[:3] + share * toward[:3],
                                 start[3:] if share < 0.5 else upright_quaternion])
        halted[2] = max(start[2], carry_z)
        _carry(script, halted, rng, profile, hesitant=False)
        script.pause(uniform(rng, _WRONG_PAUSE))
    _carry(script, hover, rng, profile, hesitant)
    speed = uniform(rng, profile.tilt_speed)
    with script.action(f"pour:{name}"):
        # Tip briskly to about where the granules begin to flow, then on slowly while they
        # run out (a fast turn past the flow angle would fling them beyond the target).
        brisk = min(tilt - rng.uniform(*_POUR_SWEEP), flowing - _BEFORE_FLOW)
        script.reach(_lip_at(lip, yaw, brisk), _TILT_TIME * speed)
        held_lip = lip + rng.normal(0.0, 0.0015, 3)
        held = _lip_at(_emptying(held_lip, yaw, tilt, profile), yaw, tilt)
        script.reach(held, uniform(rng, profile.hold), paced=False)
        if chance(rng, profile.shake) and emptying:  # shakes to let the last grains out
            for _ in range(integer(rng, profile.shakes)):
                half = 0.5 * uniform(rng, profile.shake_time)
                shaken = tilt - uniform(rng, profile.shake_angle)
                script.reach(_lip_at(_emptying(held_lip, yaw, shaken, profile), yaw, shaken),
                             half, via=True, paced=False)
                script.reach(held, half, paced=False)
        back = np.concatenate([hover[:3] + normal(rng, profile.back_noise, 3),
                               upright_quaternion])
        back[2] = max(back[2], carry_z)
        script.reach(back, _UNTILT_TIME * speed)


def _mistakes(order: Sequence[str], env: PouringEnvironment, rng: np.random.Generator,
              profile: Profile) -> tuple[tuple[str, ...], dict[int, str]]:
    """A lab person's corrected mistakes in pouring ``order``: the pours as done (a top-up
    into a vessel already poured may follow) and, by pour index, a wrong vessel that pour's
    carry first starts toward."""
    sequence = tuple(order)
    if len(order) > 1 and chance(rng, profile.top_up):
        sequence += (order[int(rng.integers(0, len(order) - 1))],)
    wrong: dict[int, str] = {}
    if chance(rng, profile.wrong_start):
        index = int(rng.integers(0, len(sequence)))
        others = [v for v in env.objects if v != sequence[index]]
        wrong[index] = others[int(rng.integers(0, len(others)))]
    return sequence, wrong


def pouring_demonstration(env: PouringEnvironment, order: Sequence[str],
                          rng: np.random.Generator, hesitant: bool = False,
                          profile: str | Profile = DEFAULT_PROFILE) -> Demonstration:
    """One demonstration pouring into ``order`` in ``env``, labelled, as the FASTRAK records it.

    ``hesitant`` adds the pauses and detours of a person keeping an imposed order (section
    4.2.1: "human operator needs to pay more attentions to unnatural operating orders").
    ``profile`` ("tidy", "lab" or a ``sim.demonstrators.profiles.Profile``) says how varied
    the person is; a lab person may also start toward a wrong vessel (corrected, not a pour),
    set A down and grasp it anew, or top up a vessel already poured (a labelled pour).
    """
    profile = profile_of(profile)
    unknown = [name for name in order if name not in env.objects]
    if unknown:
        raise ValueError(f"no vessel {unknown[0]!r} to pour into; the vessels are "
                         f"{', '.join(env.objects)}")
    habit = Habit.draw(rng, profile)
    # A stands as it stands (within the tidy jitter, where the layout is reach-checked for
    # the grasp); the person turns it to their pour side on the way.
    rest_yaw = POUR_YAW + normal(rng, min(profile.yaw_jitter, _REST_YAW_JITTER))
    rest = np.array([*env.vessel_a, 0.0, *tool_quaternion(rest_yaw)])
    pauses = (profile.pause, (profile.pause_time.low, profile.pause_time.high))
    script = MotionScript(rest, rng, pace=uniform(rng, profile.pace),
                          reference=tool_quaternion(POUR_YAW),
                          pace_sigma=profile.movement_pace_sigma, pauses=pauses)
    script.pause(rng.uniform(*_STILL))
    sequence, wrong = _mistakes(order, env, rng, profile)
    first = _approach_point(env, order[0])
    toward = (first - rest[:2]) / max(float(np.linalg.norm(first - rest[:2])), 1e-9)
    heading = [first] + ([_approach_point(env, wrong[0])] if 0 in wrong else [])
    lift = np.concatenate([rest[:2] + 0.015 * toward,
                           [_lift_height(env, uniform(rng, profile.lift_height), profile,
                                         heading)],
                           rest[3:]])
    script.reach(lift, _PICK_TIME, via=not profile.lift_stop)
    if chance(rng, profile.regrasp):  # set A down again and take a better grip
        script.reach(rest, _PLACE_TIME)
        script.pause(uniform(rng, _REGRASP_PAUSE))
        script.reach(lift, _PICK_TIME, via=not profile.lift_stop)
    flowing = _SHARE_TILT[0]  # what A holds begins to run here; later where the last pour ended
    for index, name in enumerate(sequence):
        tilt = pour_tilt(index, len(sequence), rng, profile)
        _pour(script, env, name, tilt, flowing, rng, hesitant, profile, habit,
              wrong.get(index), emptying=index == len(sequence) - 1)
        flowing = tilt
    place = rest.copy()
    place[:2] += rng.uniform(-_PUT_BACK, _PUT_BACK, 2) / np.sqrt(2.0)
    above = np.concatenate([place[:2],
                            [_lift_height(env, uniform(rng, profile.lift_height), profile,
                                          [script.pose[:2]])],
                            place[3:]])
    distance = float(np.linalg.norm(above[:3] - script.pose[:3]))
    script.reach(above, reach_duration(distance, _REACH_BASE, _REACH_PER_BIT),
                 via=not profile.lift_stop)
    script.reach(place, _PLACE_TIME)
    script.pause(rng.uniform(*_STILL))
    poses, labels = record(script, rng, profile=profile)
    return Demonstration(poses, measure_objects(env.objects, rng, profile), FASTRAK.rate,
                         labels)


def pouring(targets: Sequence[str] = ("B", "C"), order: str = "same", count: int = 18,
            rng: np.random.Generator | None = None, progress: bool = False,
            profile: str | Profile = DEFAULT_PROFILE) -> list[Demonstration]:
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
    profile : {"tidy", "lab"} or Profile
        How varied the people are (``sim.demonstrators.profiles``).
    """
    profile = profile_of(profile)
    if rng is None:
        raise ValueError("pouring needs an explicit numpy.random.Generator (rng=...)")
    if count < 1:
        raise ValueError(f"count must be at least 1; got {count}")
    if not targets or len(set(targets)) != len(targets):
        raise ValueError(f"targets must be distinct vessels; got {list(targets)}")
    demonstrations = []
    for _ in with_progress(range(count), desc="pouring", enabled=progress):
        env = sample_pouring_environment(rng)
        sequence = choose_order(env, targets, order, rng)
        demonstrations.append(pouring_demonstration(env, sequence, rng, order == "same",
                                                    profile))
    return demonstrations

"""The coffee-making demonstrator (dissertation section 4.3): spoon A, cup B, jars C, D, E.

Task 1 scoops from C, D and E into B, then stirs in B; task 2 scoops from C, C and D into B,
then stirs. Each scoop dips the bowl below the jar's rim, drags it across and lifts it out
level; the spoon is then tipped over B to empty it ("pour:B") and finally stirs in circles
inside B, below its rim. The spoon's handle points about the same way in the world
throughout (back and to the right, towards a right hand), as the deduction needs (measured
here); a ``"lab"`` person (``sim.demonstrators.profiles``) holds it at their own yaw, scoops
to their own depth, stirs more or fewer circles, at their own pace, and pauses more.

Durations (chosen, the dissertation gives none for coffee): about 12 s for either task.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from deduction import Demonstration
from deduction.console import with_progress
from sim.demonstrators.motion import bounded_normal, move_duration
from sim.demonstrators.profiles import DEFAULT_PROFILE, Profile, integer, profile_of, uniform
from sim.demonstrators.script import MotionScript
from sim.demonstrators.tracker import FASTRAK, measure_objects, record
from sim.poses import tool_pose, tool_quaternion
from sim.world.layout import (
    COFFEE_AREA,
    COFFEE_JAR_PLACES,
    COFFEE_SEPARATION,
    sample_separated,
    segment_distance,
)
from sim.world.props import JAR, SPOON, VESSEL

TASK_SCOOPS = {1: ("C", "D", "E"), 2: ("C", "C", "D")}  # section 4.3
HANDLE_YAW = float(np.radians(-135.0))  # rad, spoon yaw: handle towards world -x, -y

# How the person handles the spoon (assumptions, as a person does it).
_YAW_JITTER = float(np.radians(4.0))  # rad, spread of the handle's yaw
_YAW_BOUND = float(np.radians(8.0))  # rad, largest deviation (the layout is reach-checked to it)
_REST_PITCH = float(np.radians(-20.0))  # rad: resting bowl down on the table, handle propped
# Bowl-centre heights of the spoon's first lift and of its last hover before the put-down: over
# a jar's rim (the first reach heads for one) and over cup B's (the last leaves B). Lifted to
# 70-100 mm instead, the bowl rose across jar C's rim and sank across B's: the RV-2A replaying
# lab people struck C in 2 of robot-success's 20 coffee-2 environments.
_LIFT_HEIGHT = (JAR.height + 0.03, JAR.height + 0.05)  # m
_PUT_BACK_HEIGHT = (VESSEL.height + 0.03, VESSEL.height + 0.05)  # m
_ENTRY_PITCH = float(np.radians(-48.0))  # rad, handle raised while the bowl enters a jar
_DRAG = (0.008, 0.013)  # m, bowl dragged away from the handle along the jar's bottom
_DRAG_PITCH = (float(np.radians(-42.0)), float(np.radians(-38.0)))  # rad, end of the drag
_LEVEL_PITCH = (float(np.radians(-18.0)), float(np.radians(-12.0)))  # rad, bowl carried level
_ABOVE_RIM = (0.020, 0.030)  # m, bowl centre over a rim when entering, leaving, emptying
_EMPTY_ROLL = (float(np.radians(100.0)), float(np.radians(130.0)))  # rad, tipping the bowl
_EMPTY_HOLD = (0.10, 0.25)  # s
_STIR_PITCH = (float(np.radians(-64.0)), float(np.radians(-60.0)))  # rad, spoon steep in B
_STIR_DEPTH = (0.022, 0.030)  # m, bowl centre below B's rim
_STIR_RADIUS = (0.005, 0.009)  # m, circle of the bowl centre (B's inner radius 0.031)
_STIR_PERIOD = (0.35, 0.50)  # s per circle
_STIR_POINTS = 8  # via points per circle
_REACH_BASE, _REACH_PER_BIT = 0.10, 0.09  # s, s/bit: Fitts' law of the carrying reaches
_DIP_TIME, _DRAG_TIME, _OUT_TIME = 0.30, 0.30, 0.30  # s, means
_TIP_TIME = 0.40  # s, mean time to tip the bowl over, and to turn it back
_STILL = (0.0, 0.10)  # s, still before the pick-up and after the put-down
_PUT_BACK = 0.01  # m, how far from the pick-up place the spoon is put down, at most
# The way from the resting spoon to the first jar may pass over cup B: the person then lifts
# the bowl over the cup (the spoon would otherwise knock it over).
_CUP_IN_THE_WAY = VESSEL.outer_radius + SPOON.bowl_radius + 0.02  # m, path to cup axis
_OVER_CUP = VESSEL.height + 0.05  # m, bowl-centre height carried over the cup


@dataclass(frozen=True)
class CoffeeEnvironment:
    """Cup B as the demonstration's object, the spoon's resting place, the fixed jars."""

    objects: dict[str, tuple[float, float, float, float]]
    spoon: tuple[float, float, float]  # x, y (m) of the resting bowl, yaw (rad)
    jars: dict[str, tuple[float, float, float, float]]

    @property
    def rest_pose(self) -> np.ndarray:
        """Pose of the spoon where it rests before it is picked up, shape (7,)."""
        x, y, yaw = self.spoon
        return tool_pose([x, y, _rest_height(_REST_PITCH)], yaw, _REST_PITCH)


def _rest_height(pitch: float) -> float:
    """Bowl-centre height of a spoon resting bowl down with the handle at ``pitch``, m."""
    return SPOON.bowl_depth * np.cos(pitch) + SPOON.bowl_radius * abs(np.sin(pitch))


def sample_coffee_environment(rng: np.random.Generator) -> CoffeeEnvironment:
    """Spoon A and cup B at random in the 0.21 m x 0.21 m area, jars at their places."""
    while True:
        bowl, cup = sample_separated(COFFEE_AREA, 2, COFFEE_SEPARATION, rng)
        yaw = HANDLE_YAW + bounded_normal(rng, _YAW_JITTER, _YAW_BOUND)
        end = bowl + SPOON.handle_end * np.array([np.cos(yaw), np.sin(yaw)])
        if segment_distance(cup, bowl, end) > VESSEL.outer_radius + SPOON.handle_width:
            break
    return CoffeeEnvironment({"B": (float(cup[0]), float(cup[1]), 0.0, 0.0)},
                             (float(bowl[0]), float(bowl[1]), float(yaw)),
                             dict(COFFEE_JAR_PLACES))


def _reach(script: MotionScript, pose: np.ndarray, profile: Profile, *,
           via: bool = False) -> None:
    """A carrying reach to ``pose`` paced by Fitts' law, sometimes after a short pause
    (``profile.tool_pause``: its probability and duration range, s)."""
    probability, duration = profile.tool_pause
    script.carry(pose, _REACH_BASE, _REACH_PER_BIT, (probability, (duration.low,
                                                                   duration.high)), via=via)


def _scoop(script: MotionScript, jar: str, place: tuple[float, ...],
           rng: np.random.Generator, profile: Profile, handle: float) -> None:
    """Move over jar ``jar`` and scoop from it (labelled "scoop:<jar>"), the handle at yaw
    ``handle`` (rad) but for the jitter."""
    yaw = handle + bounded_normal(rng, _YAW_JITTER, _YAW_BOUND)
    centre = np.array(place[:2])
    away = -np.array([np.cos(yaw), np.sin(yaw)])  # from the handle towards the bowl
    rim = JAR.height
    _reach(script, tool_pose([*centre, rim + rng.uniform(*_ABOVE_RIM)], yaw, _ENTRY_PITCH),
           profile)
    with script.action(f"scoop:{jar}"):
        depth = rim - uniform(rng, profile.scoop_depth)
        script.reach(tool_pose([*centre, depth], yaw, _ENTRY_PITCH), _DIP_TIME)
        dragged = centre + away * rng.uniform(*_DRAG)
        script.reach(tool_pose([*dragged, depth - 0.002], yaw, rng.uniform(*_DRAG_PITCH)),
                     _DRAG_TIME)
        script.reach(tool_pose([*dragged, rim + rng.uniform(*_ABOVE_RIM)], yaw,
                               rng.uniform(*_LEVEL_PITCH)), _OUT_TIME)


def _empty_into_cup(script: MotionScript, cup: np.ndarray, rng: np.random.Generator,
                    profile: Profile, handle: float) -> None:
    """Carry the full spoon over cup B and tip it out (labelled "pour:B")."""
    yaw = handle + bounded_normal(rng, _YAW_JITTER, _YAW_BOUND)
    pitch = rng.uniform(*_LEVEL_PITCH)
    over = [*(cup[:2] + rng.normal(0.0, 0.003, 2)), VESSEL.height + rng.uniform(*_ABOVE_RIM)]
    _reach(script, tool_pose(over, yaw, pitch), profile)
    with script.action("pour:B"):
        roll = rng.uniform(*_EMPTY_ROLL)
        script.reach(tool_pose(over, yaw, pitch, roll), _TIP_TIME)
        script.pause(rng.uniform(*_EMPTY_HOLD))
        script.reach(tool_pose(over, yaw, pitch), _TIP_TIME)


def _stir(script: MotionScript, cup: np.ndarray, rng: np.random.Generator, profile: Profile,
          handle: float) -> None:
    """Stir in circles inside cup B, below its rim (labelled "stir:B")."""
    yaw = handle + bounded_normal(rng, _YAW_JITTER, _YAW_BOUND)
    pitch = rng.uniform(*_STIR_PITCH)
    rim = VESSEL.height
    _reach(script, tool_pose([*cup[:2], rim + rng.uniform(*_ABOVE_RIM)], yaw, pitch), profile)
    with script.action("stir:B"):
        depth = rim - rng.uniform(*_STIR_DEPTH)
        radius = rng.uniform(*_STIR_RADIUS)
        start_angle = rng.uniform(0.0, 2.0 * np.pi)
        first = cup[:2] + radius * np.array([np.cos(start_angle), np.sin(start_angle)])
        script.reach(tool_pose([*first, depth], yaw, pitch), _DIP_TIME)
        circles = integer(rng, profile.stir_circles)
        period = rng.uniform(*_STIR_PERIOD)
        steps = circles * _STIR_POINTS
        for step in range(1, steps + 1):
            angle = start_angle + 2.0 * np.pi * step / _STIR_POINTS
            point = cup[:2] + radius * np.array([np.cos(angle), np.sin(angle)])
            script.reach(tool_pose([*point, depth + rng.normal(0.0, 0.001)], yaw, pitch),
                         period / _STIR_POINTS, via=step < steps, paced=False)
        script.reach(tool_pose([*cup[:2], rim + rng.uniform(*_ABOVE_RIM)], yaw, pitch),
                     _OUT_TIME)


def coffee_demonstration(env: CoffeeEnvironment, scoops: tuple[str, ...],
                         rng: np.random.Generator, profile: str | Profile = DEFAULT_PROFILE
                         ) -> Demonstration:
    """One coffee demonstration: scoop from each jar of ``scoops`` into B, then stir, by a
    person of ``profile`` ("tidy", "lab" or a ``Profile``)."""
    profile = profile_of(profile)
    unknown = [jar for jar in scoops if jar not in env.jars]
    if unknown:
        raise ValueError(f"no jar {unknown[0]!r}; the jars are {', '.join(env.jars)}")
    x, y, yaw = env.spoon
    rest = env.rest_pose
    handle = HANDLE_YAW + uniform(rng, profile.tool_yaw)
    pauses = (profile.pause, (profile.pause_time.low, profile.pause_time.high))
    script = MotionScript(rest, rng, pace=uniform(rng, profile.pace),
                          reference=tool_quaternion(HANDLE_YAW, _ENTRY_PITCH),
                          pace_sigma=profile.movement_pace_sigma, pauses=pauses)
    script.pause(rng.uniform(*_STILL))
    cup = np.array(env.objects["B"][:3])
    first_jar = np.array(env.jars[scoops[0]][:2])
    lift = rng.uniform(*_LIFT_HEIGHT)
    cup_in_the_way = segment_distance(cup[:2], np.array([x, y]), first_jar) < _CUP_IN_THE_WAY
    if cup_in_the_way:
        lift = max(lift, _OVER_CUP)
    script.reach(tool_pose([x, y, lift], yaw, _ENTRY_PITCH / 2), _OUT_TIME, via=True)
    if cup_in_the_way:  # carry the spoon over the cup at that height, then down to the jar
        over_jar = tool_pose([*first_jar, lift], yaw, _ENTRY_PITCH)
        script.reach(over_jar, move_duration(script.pose, over_jar, _REACH_BASE,
                                             _REACH_PER_BIT), via=True, paced=False)
    for jar in scoops:
        _scoop(script, jar, env.jars[jar], rng, profile, handle)
        _empty_into_cup(script, cup, rng, profile, handle)
    _stir(script, cup, rng, profile, handle)
    script.put_back(rest, _PUT_BACK, _PUT_BACK_HEIGHT,
                    lambda above: _reach(script, above, profile, via=True), _OUT_TIME)
    script.pause(rng.uniform(*_STILL))
    poses, labels = record(script, rng, profile=profile)
    return Demonstration(poses, measure_objects(env.objects, rng, profile), FASTRAK.rate,
                         labels)


def coffee(task: int = 1, count: int = 22, rng: np.random.Generator | None = None,
           progress: bool = False, profile: str | Profile = DEFAULT_PROFILE) -> list[Demonstration]:
    """``count`` demonstrations of coffee-making task 1 or 2, each with B and the spoon placed
    afresh (22 per task in section 4.3). ``rng`` is the only source of randomness;
    ``progress`` shows a progress bar; ``profile`` ("tidy" or "lab") how varied the people
    are (``sim.demonstrators.profiles``)."""
    profile = profile_of(profile)
    if task not in TASK_SCOOPS:
        raise ValueError(f"coffee task must be 1 or 2; got {task!r}")
    if rng is None:
        raise ValueError("coffee needs an explicit numpy.random.Generator (rng=...)")
    if count < 1:
        raise ValueError(f"count must be at least 1; got {count}")
    return [coffee_demonstration(sample_coffee_environment(rng), TASK_SCOOPS[task], rng,
                                 profile)
            for _ in with_progress(range(count), desc="coffee", enabled=progress)]

"""The fruit-jam demonstrator (dissertation section 4.4): knife, jam jar, toast.

The person picks the knife up, dips its blade into the jar and scoops jam out, spreads it on
the toast in a zigzag with the blade flat on the toast's top face, and puts the knife back.
The dip is made with the handle pointing the same way in the world every time; the zigzag
follows the toast's yaw (the deduction moves a training motion with an object's yaw). A
``"lab"`` person (``sim.demonstrators.profiles``) holds the knife at their own yaw, spreads
more or fewer strokes, at their own pace, and pauses more.

Durations (chosen, the dissertation gives none): about 5 s per demonstration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from deduction import Demonstration
from deduction.console import with_progress
from sim.demonstrators.motion import bounded_normal
from sim.demonstrators.profiles import DEFAULT_PROFILE, Profile, integer, profile_of, uniform
from sim.demonstrators.script import MotionScript
from sim.demonstrators.tracker import FASTRAK, measure_objects, record
from sim.poses import tool_axis, tool_pose, tool_quaternion
from sim.world.layout import (
    JAM_JAR_REGION,
    JAM_JAR_TOAST_SEPARATION,
    JAM_KNIFE_SEPARATION,
    JAM_REGION,
    JAM_TOAST_REGION,
    JAM_TOAST_YAW,
    sample_separated,
    segment_distance,
)
from sim.world.props import JAR, KNIFE, TOAST

HANDLE_YAW = float(np.radians(-120.0))  # rad, knife yaw: handle towards world -x, -y

# How the person handles the knife (assumptions, as a person does it).
_YAW_JITTER = float(np.radians(5.0))  # rad
_REST_PITCH = float(np.radians(-20.0))  # rad: resting blade tip on the table, handle propped
_LIFT_HEIGHT = (0.07, 0.10)  # m, blade centre after the pick-up
_DIP_PITCH = float(np.radians(-60.0))  # rad, handle raised steeply while the blade enters
_DIP_DEPTH = (0.054, 0.060)  # m, blade tip below the jar's rim: 8-14 mm into the 3 cm of jam
# (scoring), so that the recorded tip, within the tracker's millimetre, is well in it; 16 mm or
# more above the jar's bottom face
# The steep blade leans towards the handle by ~3 cm at the rim: the tip goes in off the
# jar's axis, away from the handle, so the blade passes the rim near the axis (with the tip
# on the axis it reached into the wall in 5 of 40 demonstrations, by up to 3 mm; now 0).
_DIP_OFFSET = 0.015  # m, blade tip from the jar's axis, away from the handle
_DIP_STAY = (0.08, 0.18)  # s, the blade rests in the jam before scooping
_SCOOP_SHIFT = (0.006, 0.012)  # m, tip moved away from the handle while scooping
_SCOOP_DEPTH = 0.02  # m, tip below the rim at the end of the scoop
_SCOOP_PITCH = (float(np.radians(-50.0)), float(np.radians(-44.0)))  # rad, end of the scoop
_OUT_PITCH = float(np.radians(-35.0))  # rad, handle pitch as the blade leaves the jar
_LEVEL_PITCH = (float(np.radians(-15.0)), float(np.radians(-10.0)))  # rad, then while carrying
_LEVEL_RISE = (0.02, 0.04)  # m, risen above the jar while levelling the blade
_LEVEL_TIME = 0.22  # s, mean
_TIP_ABOVE_RIM = (0.010, 0.020)  # m, blade tip over the rim when entering and leaving
_APPROACH_ABOVE_RIM = 0.04  # m, blade tip over the rim where the steep blade arrives
_LOWER_TIME = 0.15  # s, mean, from there down to the entry
_SPREAD_PITCH = (float(np.radians(-5.5)), float(np.radians(-2.5)))  # rad, blade nearly flat
_SPREAD_GAP = (0.002, 0.004)  # m, blade centre above the toast's top face
_HOVER = (0.02, 0.035)  # m, blade centre above the toast before and after spreading
_STROKE_HALF = (0.025, 0.035)  # m, half a stroke, across the blade
_STROKE_SPAN = (0.010, 0.020)  # m, how far the zigzag advances along the blade, either way
_STROKE_TIME = 0.28  # s, mean time per stroke
_REACH_BASE, _REACH_PER_BIT = 0.10, 0.09  # s, s/bit: Fitts' law of the carrying reaches
_DIP_TIME, _SCOOP_TIME, _OUT_TIME = 0.30, 0.30, 0.30  # s, means
_STILL = (0.0, 0.10)  # s, still before the pick-up and after the put-down
_PUT_BACK = 0.01  # m, how far from the pick-up place the knife is put down, at most


@dataclass(frozen=True)
class JamEnvironment:
    """Jar and toast as the demonstration's objects; the knife's resting place."""

    objects: dict[str, tuple[float, float, float, float]]
    knife: tuple[float, float, float]  # x, y (m) of the resting blade centre, yaw (rad)

    @property
    def rest_pose(self) -> np.ndarray:
        """Pose of the knife where it rests before it is picked up, shape (7,)."""
        x, y, yaw = self.knife
        return tool_pose([x, y, _rest_height(_REST_PITCH)], yaw, _REST_PITCH)


def _rest_height(pitch: float) -> float:
    """Blade-centre height of a knife resting on its blade tip, handle at ``pitch``, m."""
    return 0.5 * KNIFE.blade_length * abs(np.sin(pitch)) + 0.5 * KNIFE.blade_thickness


def sample_jam_environment(rng: np.random.Generator) -> JamEnvironment:
    """Knife, jar and toast at varied places, the toast at a varied yaw (section 4.4)."""
    toast_reach = 0.5 * np.hypot(TOAST.size_x, TOAST.size_y)
    while True:
        toast = JAM_TOAST_REGION.sample(rng)
        jar, blade = sample_separated([JAM_JAR_REGION, JAM_REGION], 2, JAM_KNIFE_SEPARATION,
                                      rng)
        yaw = HANDLE_YAW + rng.normal(0.0, _YAW_JITTER)
        end = blade + KNIFE.handle_end * np.array([np.cos(yaw), np.sin(yaw)])
        if (np.linalg.norm(jar - toast) >= JAM_JAR_TOAST_SEPARATION
                and np.linalg.norm(blade - toast) >= JAM_KNIFE_SEPARATION
                and segment_distance(jar, blade, end) > JAR.radius + 0.02
                and segment_distance(toast, blade, end) > toast_reach + 0.01):
            break
    toast_yaw = rng.uniform(-JAM_TOAST_YAW, JAM_TOAST_YAW)
    objects = {"jar": (float(jar[0]), float(jar[1]), 0.0, 0.0),
               "toast": (float(toast[0]), float(toast[1]), 0.0, float(toast_yaw))}
    return JamEnvironment(objects, (float(blade[0]), float(blade[1]), float(yaw)))


def _reach(script: MotionScript, pose: np.ndarray, profile: Profile, *,
           via: bool = False) -> None:
    """A carrying reach to ``pose`` paced by Fitts' law, sometimes after a short pause
    (``profile.tool_pause``: its probability and duration range, s)."""
    probability, duration = profile.tool_pause
    script.carry(pose, _REACH_BASE, _REACH_PER_BIT, (probability, (duration.low,
                                                                   duration.high)), via=via)


def _blade_at_tip(tip: np.ndarray, yaw: float, pitch: float) -> np.ndarray:
    """Knife pose whose blade tip is at ``tip`` (m), shape (7,)."""
    pose = tool_pose(np.zeros(3), yaw, pitch)
    pose[:3] = np.asarray(tip, dtype=np.float64) + 0.5 * KNIFE.blade_length * tool_axis(
        pose[3:], 0)
    return pose


def _scoop(script: MotionScript, jar: np.ndarray, rng: np.random.Generator, profile: Profile,
           own: float) -> None:
    """Dip the blade into the jar and scoop jam out (labelled "scoop:jar"); ``own`` (rad) is
    the person's own turn of the handle."""
    yaw = HANDLE_YAW + own + rng.normal(0.0, _YAW_JITTER)
    away = -np.array([np.cos(yaw), np.sin(yaw)])  # from the handle towards the blade tip
    rim = JAR.height
    centre = jar[:2] + away * _DIP_OFFSET + rng.normal(0.0, 0.002, 2)
    # From above, then down to the entry: steepening the blade on the way over lowers its
    # tip, which otherwise clipped the jar's rim on the near side.
    _reach(script, _blade_at_tip([*centre, rim + _APPROACH_ABOVE_RIM], yaw, _DIP_PITCH),
           profile, via=True)
    script.reach(_blade_at_tip([*centre, rim + rng.uniform(*_TIP_ABOVE_RIM)], yaw, _DIP_PITCH),
                 _LOWER_TIME)
    with script.action("scoop:jar"):
        script.reach(_blade_at_tip([*centre, rim - rng.uniform(*_DIP_DEPTH)], yaw, _DIP_PITCH),
                     _DIP_TIME)
        script.pause(rng.uniform(*_DIP_STAY))
        shifted = centre + away * rng.uniform(*_SCOOP_SHIFT)
        script.reach(_blade_at_tip([*shifted, rim - _SCOOP_DEPTH], yaw,
                                   rng.uniform(*_SCOOP_PITCH)), _SCOOP_TIME)
        script.reach(_blade_at_tip([*shifted, rim + rng.uniform(*_TIP_ABOVE_RIM)], yaw,
                                   _OUT_PITCH), _OUT_TIME)


def _spread(script: MotionScript, toast: tuple[float, ...], rng: np.random.Generator,
            profile: Profile, own: float) -> None:
    """Spread on the toast in a zigzag, the blade flat on its top (labelled "spread:toast")."""
    x, y, _, toast_yaw = toast
    yaw = toast_yaw + HANDLE_YAW + own + rng.normal(0.0, 0.5 * _YAW_JITTER)
    along = np.array([np.cos(yaw), np.sin(yaw)])  # the blade's axis, towards the handle
    across = np.array([-along[1], along[0]])
    centre = np.array([x, y]) + rng.normal(0.0, 0.004, 2)
    top = TOAST.thickness
    strokes = integer(rng, profile.strokes)
    half, span = rng.uniform(*_STROKE_HALF), rng.uniform(*_STROKE_SPAN)
    pitch = rng.uniform(*_SPREAD_PITCH)
    points = [centre + across * half * (1 if k % 2 else -1) + along * span * (2 * k / strokes - 1)
              for k in range(strokes + 1)]
    _reach(script, tool_pose([*points[0], top + rng.uniform(*_HOVER)], yaw, pitch), profile)
    with script.action("spread:toast"):
        gap = rng.uniform(*_SPREAD_GAP)
        script.reach(tool_pose([*points[0], top + gap], yaw, pitch), _DIP_TIME)
        for index, point in enumerate(points[1:], start=1):
            z = top + gap + rng.normal(0.0, 0.0005)
            script.reach(tool_pose([*point, z], yaw, pitch), _STROKE_TIME,
                         via=index < strokes)
        script.reach(tool_pose([*points[-1], top + rng.uniform(*_HOVER)], yaw, pitch),
                     _DIP_TIME)


def jam_demonstration(env: JamEnvironment, rng: np.random.Generator,
                      profile: str | Profile = DEFAULT_PROFILE) -> Demonstration:
    """One fruit-jam demonstration in ``env``, labelled, as the FASTRAK records it, by a
    person of ``profile`` ("tidy", "lab" or a ``Profile``)."""
    profile = profile_of(profile)
    x, y, yaw = env.knife
    rest = env.rest_pose
    own = uniform(rng, profile.tool_yaw)
    pauses = (profile.pause, (profile.pause_time.low, profile.pause_time.high))
    script = MotionScript(rest, rng, pace=uniform(rng, profile.pace),
                          reference=tool_quaternion(HANDLE_YAW, _OUT_PITCH),
                          pace_sigma=profile.movement_pace_sigma, pauses=pauses)
    script.pause(rng.uniform(*_STILL))
    script.reach(tool_pose([x, y, rng.uniform(*_LIFT_HEIGHT)], yaw, _OUT_PITCH), _OUT_TIME,
                 via=True)
    _scoop(script, np.array(env.objects["jar"][:3]), rng, profile, own)
    # Level the blade while rising from the jar: a steep knife near the robot's base folds
    # its elbow to the J3 limit (IK maps of the knife grasp).
    risen = script.pose.copy()
    risen[2] += rng.uniform(*_LEVEL_RISE)
    risen[3:] = tool_quaternion(HANDLE_YAW + own + bounded_normal(rng, _YAW_JITTER,
                                                                  2 * _YAW_JITTER),
                                rng.uniform(*_LEVEL_PITCH))
    script.reach(risen, _LEVEL_TIME, via=True)
    _spread(script, env.objects["toast"], rng, profile, own)
    script.put_back(rest, _PUT_BACK, _LIFT_HEIGHT,
                    lambda above: _reach(script, above, profile, via=True), _OUT_TIME)
    script.pause(rng.uniform(*_STILL))
    poses, labels = record(script, rng, profile=profile)
    return Demonstration(poses, measure_objects(env.objects, rng, profile), FASTRAK.rate,
                         labels)


def jam(count: int = 10, rng: np.random.Generator | None = None, progress: bool = False,
        profile: str | Profile = DEFAULT_PROFILE) -> list[Demonstration]:
    """``count`` fruit-jam demonstrations, each with knife, jar and toast placed afresh (ten
    in section 4.4). ``rng`` is the only source of randomness; ``progress`` shows a progress
    bar; ``profile`` ("tidy" or "lab") how varied the people are
    (``sim.demonstrators.profiles``)."""
    profile = profile_of(profile)
    if rng is None:
        raise ValueError("jam needs an explicit numpy.random.Generator (rng=...)")
    if count < 1:
        raise ValueError(f"count must be at least 1; got {count}")
    return [jam_demonstration(sample_jam_environment(rng), rng, profile)
            for _ in with_progress(range(count), desc="jam", enabled=progress)]

"""How varied the virtual people are: the ``lab`` (v4, the default), ``tidy`` and ``stress``
profiles.

``lab`` is people as a lab records them (v4, calibrated on Table 4.4 and 4.6 only,
docs/calibration.md): each demonstration at its own overall pace, standing where they like,
carrying at their own height along varied routes, holding the lip their own way, with
pauses, small shakes, corrected mistakes and tracker artefacts; their tracker reads at Table
4.1's accuracy with no metal field. ``tidy`` is the idealised people (little varied, for
regression; they empty and share A as the lab people do). ``stress`` is the lab people with a
strong unmapped metal field on their tracker (``sim.demonstrators.field.STRESS``).

Every spread is a :class:`Spread` (a uniform range, unit in the constant's comment), a normal
``sigma`` or a probability. :meth:`Profile.scaled` multiplies every spread of a profile around
its mean by ``k`` (the robustness sweep): ``k = 0`` gives people who are identical but for the
tracker's noise and the hand's tremor, ``k = 1`` the profile itself. The draw helpers
(:func:`uniform`, :func:`normal`, :func:`chance`, :func:`integer`) take nothing from the
generator when a spread is empty, which keeps a profile's stream independent of the spreads
it does not have.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from sim.demonstrators.field import (
    NO_FIELD,
    REALISTIC_GRADIENT,
    REALISTIC_RMS,
    Field,
)
from sim.demonstrators.field import STRESS as STRESS_FIELD

PROFILES = ("lab", "tidy", "stress")
#: The people of every command, environment and experiment unless asked for others (v4 lab).
DEFAULT_PROFILE = "lab"


@dataclass(frozen=True)
class Spread:
    """A uniform range ``[low, high]`` (the unit is the one of the constant holding it)."""

    low: float
    high: float

    def __post_init__(self) -> None:
        if not self.low <= self.high:
            raise ValueError(f"a spread needs low <= high; got [{self.low}, {self.high}]")

    @property
    def mean(self) -> float:
        """The middle of the range."""
        return 0.5 * (self.low + self.high)

    def scaled(self, k: float) -> Spread:
        """The range shrunk (k < 1) or widened (k > 1) around its mean."""
        half = 0.5 * (self.high - self.low) * k
        return Spread(self.mean - half, self.mean + half)


def fixed(value: float) -> Spread:
    """A spread that is one value (drawn without touching the generator)."""
    return Spread(value, value)


def _deg(low: float, high: float) -> Spread:
    return Spread(float(np.radians(low)), float(np.radians(high)))


# --- lab: pouring (section 4.2) -------------------------------------------------------------
# Overall pace of a demonstration, factor on every duration. The dissertation's similar
# function matches a motion done "from 1/2 to 2 times" as fast (chapter 3); people in a lab
# differ by well under that: 0.6-1.0x lets two demonstrations' motions differ by up to 1.7x
# (2x with the per-movement pace on top). The centre (0.8: lab people move faster than tidy
# ones between their pauses, holds and mistakes) is calibrated on Table 4.6's times.
LAB_PACE = Spread(0.6, 1.0)  # factor on durations, per demonstration
LAB_MOVEMENT_PACE_SIGMA = 0.25  # log-normal spread of each movement's pace on top (as tidy)
# Standing direction: a person's pour side is where they stand, not the approach direction;
# it shifts from one demonstration to the next by +-15 degrees (a step to either side; the
# method moves motions with a vessel's position and yaw only, round vessels have yaw 0, and
# the RV-2A's grasp of A from the side stays reachable within it: at +-20 degrees 1 of 24
# demonstrations reached J5's limit).
LAB_STANCE_YAW = _deg(-17.0, 17.0)  # rad, per demonstration (v3 +-15; v4 calibrated on Table
# 4.4: the pour's geometry turns about the target with it at no cost in path; the robot's
# reach bounds it: at +-20 deg the people's own poses kept 3.6 deg of joint margin, at
# +-29 deg one of 20 was out of reach, sim.demonstrators.feasibility.robot_demand)
LAB_YAW_JITTER = float(np.radians(6.0))  # rad, sigma of the pour side between pours (tidy 4;
# 10 in d048a49: A swung round between pours, Table 4.6's 2-cup paths 16-17 % long)
# Where the lip is held over a target: a person's habit (the same at every pour of a
# demonstration) plus a per-pour spread. Along the pour -24..6 mm, across it +-12 mm in all:
# the lip stays within 27 mm of the centre, inside the target's 31 mm opening. A person
# watches the stream land, and the stream flies on along the pour from the lip, so a habit
# lies short of the centre rather than beyond it: with +-15 mm (lab constants of d048a49) the
# robot replaying people's own pours spilled 8-15 of 150 granules beyond the far rim in a
# quarter of the demonstrations, with -12..+4 mm in none of 10 (2 cups, arbitrary order).
LAB_LIP_OVER_CENTRE = Spread(-0.012, 0.002)  # m, per pour, beyond the target's centre (as tidy)
LAB_LIP_ALONG_HABIT = Spread(-0.012, 0.004)  # m, per person, added along the pour
LAB_LIP_SIDEWAYS = Spread(-0.004, 0.004)  # m, per pour, across the pour (tidy 0)
LAB_LIP_SIDE_HABIT = Spread(-0.010, 0.010)  # m, per person, across the pour (v3 +-8 mm; with
# the per-pour +-4 mm the lip stays 14 mm of the centre across, inside the 31 mm opening)
LAB_LIP_ABOVE_RIM = Spread(0.015, 0.030)  # m, per pour, lip height over the rim (tidy 20-30 mm)
LAB_LIP_HEIGHT_HABIT = Spread(0.0, 0.030)  # m, per person, added: some hold the lip higher
# (v3 0-25 mm; at most 60 mm over the rim in all, under the drop where granules bounced out)
# (up to 40 mm in d048a49: granules dropped 6-7 cm onto the rim bounced out)
# Carry height: people lift a full vessel clear of the others, some (a habit) higher than
# needed; a per-person height costs no path between pours, a per-pour one does.
LAB_CARRY_ABOVE_RIM = Spread(0.02, 0.04)  # m, per pour, bottom of A over the rims (tidy 35-50;
# v3 20-35 mm)
LAB_CARRY_HABIT = Spread(0.0, 0.12)  # m, per person, added to every carry: how high a person
# lifts a full vessel clear of the others, from just over the rims to a hand's breadth
# higher (v4, calibrated on Table 4.4: the people's carries against a generated move are
# most of its error; it costs Table 4.6's path twice per pour, down to the lip and up again:
# 0-140 mm made the 2-cup paths 20-23 % long, 0-120 mm 14-15 %; v3 0-30 mm)
LAB_LIFT_HEIGHT = Spread(0.05, 0.10)  # m, A over its place after the pick-up (tidy 85-100 mm;
# 70-110 mm in d048a49: with the routes' bends Table 4.6's paths came out 15-21 % long;
# v3 50-80 mm)
# A person lifts a full vessel off the table and only then carries it (and sets it down from
# above its place): the lift's top is a stop. Passed through as a via point (tidy, v3) its
# velocity comes from the carry after it: with v4's higher carries the pick-up's curve dipped
# A's bottom up to 24 mm into the table in 12 of 120 demonstrations (the robot replaying one
# pressed A into the table, tracking error 5.5 deg, 81 granules spilled).
LAB_LIFT_STOP = True
LAB_LIFT_OVER_NEIGHBOURS = 0.01  # m, the least height of A's bottom over the rims when A is
# lifted (and set down) beside a neighbouring vessel (tidy 0: no such rule; their lifts of
# 85-100 mm mostly clear the 90 mm rims anyway)
LAB_VIA_POINTS = Spread(1, 2)  # via points of a carry, inclusive integers (tidy 1)
LAB_ROUTE_BEND = Spread(-0.03, 0.03)  # m, sideways bow of a carry's arc (tidy 0: straight;
# +-30 mm in d048a49, v3 +-20; it costs path as its square: +-80 mm made paths 6 % longer)
LAB_ARC_RISE = Spread(0.0, 0.02)  # m, rise of a carry's arc over its ends (tidy 5-20 mm)
LAB_HOVER_NOISE = 0.008  # m, sigma of the hover before tipping (tidy 2 mm; 10 in d048a49; v3 6:
# per pour, it costs path: 15 mm with 10 mm below made the 2-cup paths 20 % long)
LAB_BACK_NOISE = 0.006  # m, sigma of where A is set upright after a pour (tidy 3 mm; v3 4)
# How far back A waits before it is tipped: a person's habit, a share of the tilt added to
# pouring._FLOW_APPROACH (0.6): 0.35-0.85, from close over the target to well back; the lip
# arrives over the opening at the brisk tilt either way (v4, calibrated on Table 4.4).
LAB_APPROACH_HABIT = Spread(-0.25, 0.25)  # share of the pour's tilt, per person
LAB_TILT_SPEED = Spread(1.0, 1.5)  # factor on the time to tip and to set upright (tidy 1)
LAB_LAST_TILT = _deg(118.0, 128.0)  # rad, tilt of the pour that empties A (tidy 116-124;
# from 112 deg, as in d048a49, a fifth of A could stay in it: a person tips until it is empty)
# Emptying A, the whole opening lets granules out past level and throws them on along the
# pour; a person draws A back towards themselves as they tip it further, 20 mm per 30 degrees
# past level (measured here: with 0 mm the robot replaying a person's last pour threw 20-70
# of 150 granules beyond the far rim; 20 mm lands them inside, 30 mm pulls A's body into the
# target's rim). Tidy people keep the lip where it is (0).
LAB_EMPTY_SHIFT = 0.02  # m per 30 degrees past level
LAB_EVEN_SHARES = True  # pour k of n stops where k/n of A has run out (sim.demonstrators.
# pouring._OUTFLOW; tidy people spread the partial pours evenly over 97-105 deg, which gave the
# third of four pours 1-3 % on the robot: a person looking into the vessels shares evenly)
LAB_SHARE_JITTER = float(np.radians(1.0))  # rad, jitter of the partial pours' tilt (as tidy;
# 2 degrees in d048a49 left a vessel with fewer than 5 % of A: people watch the stream)
LAB_HOLD = Spread(0.15, 0.45)  # s, the slow end of the tipping (tidy 0.25-0.45; v3 0.2-0.6:
# Table 4.6's times had room, v4's higher carries take longer)
LAB_SHAKE = 0.15  # probability that the pour emptying A ends in small shakes (people shake the
# last grains out; a partial pour shaken let out more than its share: tests/benchmarks/
# pour_share_spread.py)
LAB_SHAKE_ANGLE = _deg(2.0, 5.0)  # rad, how far each shake turns A back
LAB_SHAKES = Spread(1, 3)  # shakes, inclusive integers
LAB_SHAKE_TIME = Spread(0.12, 0.2)  # s per shake (back and forth): ~3-4 Hz wrist shakes
# Pauses: a person stops now and then, before any movement, in the middle of a pour too.
LAB_PAUSE = 0.06  # probability of a pause before a movement that starts from rest
LAB_PAUSE_TIME = Spread(0.1, 0.4)  # s
# Mistakes (rates per demonstration; a lab records a few in every dozen demonstrations).
LAB_WRONG_START = 0.05  # a carry starts toward a wrong vessel and is corrected
LAB_WRONG_SHARE = Spread(0.25, 0.55)  # how far toward the wrong vessel before turning
LAB_REGRASP = 0.03  # A is set down again just after the pick-up and grasped anew
LAB_TOP_UP = 0.05  # a last, topping-up pour into a vessel already poured
# --- lab: coffee (4.3) and jam (4.4) --------------------------------------------------------
# The spoon's and knife's yaw: a person's own grip, held through the demonstration. The
# layouts are reach-checked for the tidy bound (8 deg): lab people stay within 10 deg.
LAB_TOOL_YAW = _deg(-7.0, 7.0)  # rad, per demonstration
LAB_SCOOP_DEPTH = Spread(0.014, 0.028)  # m, spoon bowl below a jar's rim (tidy 18-26 mm)
LAB_STIR_CIRCLES = Spread(2, 6)  # inclusive integers (tidy 2-4)
LAB_STROKES = Spread(3, 8)  # zigzag strokes of spreading jam, inclusive (tidy 4-6)
LAB_TOOL_PAUSE = (0.35, Spread(0.05, 0.5))  # probability and duration (s) before a reach
# --- lab: FASTRAK artefacts -----------------------------------------------------------------
# An electromagnetic tracker near metal (the table frame, the robot) shows rare spikes (a
# sample off by centimetres) and held samples (the last value repeated while the field is
# disturbed). Rates per sample at 30 Hz: one spike per ~60 s and one hold per ~30 s; small
# enough (3-10 mm) that the RV-2A replaying a person's recording is not slowed much more.
LAB_SPIKE_RATE = 1.0 / 1800.0  # per sample
LAB_SPIKE_SIZE = Spread(0.003, 0.010)  # m
LAB_HOLD_RATE = 1.0 / 900.0  # per sample
LAB_HOLD_SAMPLES = Spread(1, 3)  # inclusive integers
# No metal field (v4): the lab people's tracker reads at Table 4.1's accuracy, tool and objects
# (sim.demonstrators.tracker). A realistic field is optional (``Profile.field``, at most
# field.REALISTIC_RMS and field.REALISTIC_GRADIENT, sources in sim/demonstrators/field.py);
# the field of versions 2-3 (2.9 cm RMS at 0.6 m, gradient 0.3) is the ``stress`` profile.


@dataclass(frozen=True)
class Profile:
    """The variability of one kind of virtual people.

    Spreads (:class:`Spread`) are uniform ranges; ``*_sigma``/``*_noise``/``*_jitter`` are
    normal standard deviations; probabilities are per movement, pour or demonstration as
    their constants say (module constants ``LAB_*``). Units: m, rad, s, factors.
    """

    name: str
    pace: Spread = fixed(1.0)
    movement_pace_sigma: float = 0.25
    stance_yaw: Spread = fixed(0.0)
    yaw_jitter: float = float(np.radians(4.0))
    lip_over_centre: Spread = Spread(-0.012, 0.002)
    lip_sideways: Spread = fixed(0.0)
    lip_along_habit: Spread = fixed(0.0)
    lip_side_habit: Spread = fixed(0.0)
    lip_height_habit: Spread = fixed(0.0)
    carry_habit: Spread = fixed(0.0)
    approach_habit: Spread = fixed(0.0)
    lip_above_rim: Spread = Spread(0.020, 0.030)
    carry_above_rim: Spread = Spread(0.035, 0.050)
    lift_height: Spread = Spread(0.085, 0.10)
    lift_over_neighbours: float = 0.0
    lift_stop: bool = False
    via_points: Spread = fixed(1)
    route_bend: Spread = fixed(0.0)
    arc_rise: Spread = Spread(0.005, 0.02)
    hover_noise: float = 0.002
    back_noise: float = 0.003
    tilt_speed: Spread = fixed(1.0)
    last_tilt: Spread = _deg(116.0, 124.0)
    empty_shift: float = 0.0
    even_shares: bool = False
    share_jitter: float = float(np.radians(1.0))
    hold: Spread = Spread(0.25, 0.45)
    shake: float = 0.0
    shake_angle: Spread = fixed(0.0)
    shakes: Spread = fixed(1)
    shake_time: Spread = fixed(0.15)
    pause: float = 0.0
    pause_time: Spread = fixed(0.0)
    wrong_start: float = 0.0
    wrong_share: Spread = fixed(0.4)
    regrasp: float = 0.0
    top_up: float = 0.0
    redundant_anywhere: bool = False
    tool_yaw: Spread = fixed(0.0)
    scoop_depth: Spread = Spread(0.018, 0.026)
    stir_circles: Spread = Spread(2, 4)
    strokes: Spread = Spread(4, 6)
    tool_pause: tuple[float, Spread] = (0.3, Spread(0.05, 0.20))
    spike_rate: float = 0.0
    spike_size: Spread = fixed(0.0)
    hold_rate: float = 0.0
    hold_samples: Spread = fixed(1)
    field: Field = NO_FIELD
    k: float = 1.0

    def __post_init__(self) -> None:
        if not self.name.startswith("stress") and not self.field.realistic:
            raise ValueError(
                f"profile {self.name!r}: a field of {self.field.rms} m RMS and gradient "
                f"{self.field.gradient:.3f} is beyond a calibrated tracker's (at most "
                f"{REALISTIC_RMS} m and {REALISTIC_GRADIENT}); only a profile named "
                f"'stress...' may carry one")

    def scaled(self, k: float) -> Profile:
        """This profile with every person's spread multiplied by ``k`` around its mean.

        Ranges shrink or widen around their middle, sigmas and the probabilities of pauses,
        shakes and mistakes are multiplied by ``k`` (capped at 1). The tracker's artefacts,
        the order of redundant pours and how a person empties A (``empty_shift``, a
        technique every lab person shares) are not a person's spread and stay as they are.
        """
        if not np.isfinite(k) or k < 0:
            raise ValueError(f"the variability scale k must be finite and >= 0; got {k}")
        changes: dict[str, object] = {"k": self.k * k}
        for field in dataclasses.fields(self):
            name, value = field.name, getattr(self, field.name)
            if name in _NOT_A_PERSON or name in ("name", "k"):
                continue
            if isinstance(value, Spread):
                changes[name] = value.scaled(k)
            elif name in _PROBABILITIES:
                changes[name] = min(1.0, value * k)
            elif name == "tool_pause":
                changes[name] = (min(1.0, value[0] * k), value[1].scaled(k))
            elif isinstance(value, float):
                changes[name] = value * k
        return dataclasses.replace(self, **changes)


_PROBABILITIES = ("shake", "pause", "wrong_start", "regrasp", "top_up")
_NOT_A_PERSON = ("redundant_anywhere", "empty_shift", "even_shares", "lift_over_neighbours",
                 "lift_stop",
                 "spike_rate", "spike_size", "hold_rate", "hold_samples",
                 "field")

#: The idealised people: little varied, no mistakes, no field. They empty A and share it as a
#: careful person does (``empty_shift``, ``even_shares``, the lab's technique): without it (v3)
#: the robot replaying their own pours spilled 19 and 26 granules of 150 (against the 5 %
#: limit, 7) in 5 of 10 demonstrations of ``python -m sim.demonstrators pouring --cups 2
#: --order arbitrary --count 10 --seed 11`` (issue 26), the last pour's granules thrown
#: beyond the far rim as the lab people's were before they drew A back (LAB_EMPTY_SHIFT).
TIDY = Profile("tidy", empty_shift=LAB_EMPTY_SHIFT, even_shares=LAB_EVEN_SHARES)
LAB = Profile(
    "lab", pace=LAB_PACE, movement_pace_sigma=LAB_MOVEMENT_PACE_SIGMA,
    stance_yaw=LAB_STANCE_YAW, yaw_jitter=LAB_YAW_JITTER, lip_over_centre=LAB_LIP_OVER_CENTRE,
    lip_sideways=LAB_LIP_SIDEWAYS,
    lip_along_habit=LAB_LIP_ALONG_HABIT, lip_side_habit=LAB_LIP_SIDE_HABIT,
    lip_height_habit=LAB_LIP_HEIGHT_HABIT, carry_habit=LAB_CARRY_HABIT,
    approach_habit=LAB_APPROACH_HABIT,
    lip_above_rim=LAB_LIP_ABOVE_RIM, carry_above_rim=LAB_CARRY_ABOVE_RIM,
    lift_height=LAB_LIFT_HEIGHT, lift_over_neighbours=LAB_LIFT_OVER_NEIGHBOURS,
    lift_stop=LAB_LIFT_STOP,
    via_points=LAB_VIA_POINTS, route_bend=LAB_ROUTE_BEND, arc_rise=LAB_ARC_RISE,
    hover_noise=LAB_HOVER_NOISE, back_noise=LAB_BACK_NOISE, tilt_speed=LAB_TILT_SPEED,
    last_tilt=LAB_LAST_TILT, empty_shift=LAB_EMPTY_SHIFT, even_shares=LAB_EVEN_SHARES,
    share_jitter=LAB_SHARE_JITTER,
    hold=LAB_HOLD, shake=LAB_SHAKE,
    shake_angle=LAB_SHAKE_ANGLE, shakes=LAB_SHAKES, shake_time=LAB_SHAKE_TIME,
    pause=LAB_PAUSE, pause_time=LAB_PAUSE_TIME, wrong_start=LAB_WRONG_START,
    wrong_share=LAB_WRONG_SHARE, regrasp=LAB_REGRASP, top_up=LAB_TOP_UP,
    redundant_anywhere=True, tool_yaw=LAB_TOOL_YAW, scoop_depth=LAB_SCOOP_DEPTH,
    stir_circles=LAB_STIR_CIRCLES, strokes=LAB_STROKES, tool_pause=LAB_TOOL_PAUSE,
    spike_rate=LAB_SPIKE_RATE, spike_size=LAB_SPIKE_SIZE, hold_rate=LAB_HOLD_RATE,
    hold_samples=LAB_HOLD_SAMPLES,
)
#: The lab people with the metal field of versions 2-3 (field.STRESS: 2.9 cm RMS at 0.6 m,
#: gradient 0.3, unmapped): beyond any calibrated tracker, where the method breaks.
STRESS = dataclasses.replace(LAB, name="stress", field=STRESS_FIELD)


def profile_of(profile: str | Profile) -> Profile:
    """The profile named ``profile`` ("lab", "tidy" or "stress"), or ``profile`` itself."""
    if isinstance(profile, Profile):
        return profile
    known = {"tidy": TIDY, "lab": LAB, "stress": STRESS}
    if profile not in known:
        raise ValueError(f"unknown profile {profile!r}; the profiles are {', '.join(PROFILES)}")
    return known[profile]


def uniform(rng: np.random.Generator, spread: Spread) -> float:
    """A value of ``spread``; its one value, without a draw, when it is a single value."""
    if spread.low == spread.high:
        return float(spread.low)
    return float(rng.uniform(spread.low, spread.high))


def integer(rng: np.random.Generator, spread: Spread) -> int:
    """An integer of the inclusive range ``spread`` (rounded ends), without a draw if single."""
    low, high = round(spread.low), round(spread.high)
    if low >= high:
        return int(low)
    return int(rng.integers(low, high + 1))


def normal(rng: np.random.Generator, sigma: float, size: int | None = None
           ) -> float | np.ndarray:
    """A normal deviate (or ``size`` of them) of spread ``sigma``; zero without a draw if 0."""
    if sigma == 0.0:
        return 0.0 if size is None else np.zeros(size)
    if size is None:
        return float(rng.normal(0.0, sigma))
    return rng.normal(0.0, sigma, size)


def chance(rng: np.random.Generator, probability: float) -> bool:
    """True with ``probability``; False without a draw when it is 0."""
    if probability <= 0.0:
        return False
    return bool(rng.random() < probability)

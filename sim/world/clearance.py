"""Lifting a generated trajectory's move motions clear of the props in their way.

A generated trajectory (docs/method.md, eqs. 3.1-3.3) joins the delicate motions by cubic Hermite
curves in pose space. Those move motions know nothing of the other objects: in a new
environment the straight-ish curve from the tool's rest pose to the first pour, or between
two pours, often runs the held vessel through a vessel standing between them (the person
lifted the cup over it; the curve of V*'s timing does not). On the robot that is a collision
that knocks props over and stalls the arm.

:func:`lift_moves` adds a vertical bump to every move sample (never to a delicate motion):
``z(t) += h * s(tau)``, with ``s`` a smooth plateau that is 0 with zero slope at both ends
of the move, so positions and velocities where the moves meet the delicate motions are
unchanged and the trajectory stays C1 (moves shorter than :data:`MIN_LIFTED_SAMPLES` are
left as they are: they have no room for a smooth rise). ``h`` is the smallest lift that
brings the lowest point of the tool ``clearance`` above every prop box the tool overlaps
horizontally.
Props that a corner of the tool stands over, lower than their top plus ``clearance``, at the
move's own end poses are the objects it works on there (leaving one pour, arriving at the
next); they are not obstacles of that move. (With the tool's footprint and lowest point
instead, a spoon starting to scoop from a jar, its handle over cup B beside it, took B for
the object worked on, and the move before it ran the spoon through B's rim: coffee task 2,
lab people, new environment 2, tracking error 50 deg.) The rim of a hollow object worked on
(a vessel, a jar: :attr:`PropBox.opening`) is in the way all the same: the tool enters it
over the rim, every corner outside the opening passing ``clearance`` above its top. Without
that, the move from the resting spoon to jar C ran the bowl across C's rim 2-6 mm below it,
the spoon caught there (wrist over its speed limit, tracking error 13 deg) and the first scoop
was lost: coffee task 1, tidy people, 7 of 20 new environments of robot-success (20 of 20
succeed with the rim passed over, `tests/benchmarks/robot_generated.py coffee-1 --profile
tidy --environments 20`).

The table is in the way of every move: no tool corner and no wrist point goes below its top
(or, where a move's fixed end is already lower, as the wrist's hull beside a standing vessel
is, below that end). The cubic from the rest pose to a first delicate motion that starts by
going down overshoots: in robustness's zero-field repetition 4 (lab people, 2-cup pouring) the
generated trajectory's first move took vessel A 6 cm below the table top, A and link5 struck
the table and the robot ran 25-30 deg behind its commands
(``tests/benchmarks/robustness_robot_failures.py gradient-0/rep-4``).

A move that starts from the tool's rest pose (the trajectory's first sample) or ends in it
(its last) is a pick-up or a set-down, and a person lifts a full vessel off the table before
carrying it (``sim.demonstrators.profiles.LAB_LIFT_STOP``). Lifted, such a move first rises
and only then goes sideways (:func:`sideways_share`): its horizontal offset from the rest
pose is scaled by a weight that stays 0 until the lift has risen halfway. Without it the tool
went sideways while still low and the lift, sized only where it has risen
(:data:`_RAMP_FLOOR`), misses a vessel standing beside the rest pose. At the rest pose a prop
is the one worked on only if the tool stands in it: one standing within ``clearance`` of it
was taken for the object worked on and not cleared, and the RV-2A knocked vessel A into it
and threw 41 of 150 granules out (4-cup pouring, arbitrary order, lab people,
``tests/benchmarks/robot_carry_trace.py pour-4-arbitrary --profile lab --environment 0``).

The RV-2A's wrist is passed over the props as the tool is (:func:`wrist_corners`), the objects
worked on at the move's ends included: vessel A is held from the side at mid-height, so the
wrist stands 10-20 cm beside an upright A at the height of the other vessels' walls. Before,
only the tool was: every generated lab pouring failure of robot-success at 42e95ba that was
traced (2-cup same order, new environments 10 and 16; 3-cup arbitrary, 5) was link5 striking
a vessel's wall during the pick-up (B's, the vessel poured into next, or a neighbour's),
throwing 37-77 granules out; all three succeed with the wrist passed over
(``tests/benchmarks/robot_carry_trace.py``).

:func:`scene_obstacles` and :func:`tool_corners` read the geometry from a compiled scene;
:func:`lift_moves_in_scene` does it all for a task scene (``sim.world.scene.build_scene``).
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from sim.poses import rotate

if TYPE_CHECKING:  # sim.world.scene imports nothing from here; the hint only
    from sim.world.scene import Scene

TABLE_TOP = 0.0  # m, the table top's height (sim/world/props.py: the plane z = 0)
CLEARANCE = 0.02  # m, lowest tool point above a prop's top while passing over it (assumption)
MAX_LIFT = 0.2  # m, largest lift of a move (assumption: keeps the tool in the RV-2A's reach)
RAMP = 0.25  # fraction of a move's duration over which the lift rises (and, at its end, falls)
_RAMP_FLOOR = 0.3  # the lift is sized only where the plateau has risen to this fraction
MIN_LIFTED_SAMPLES = 6  # moves shorter than this (0.2 s at 30 Hz) barely travel: never lifted
WRIST_BODIES = ("link6", "link5")  # the RV-2A's wrist (assets/rv2a/rv2a.xml): J6's link, which
# holds the tool rigidly, and J5's, which turns about J6's axis against the tool
_WRIST_TURNS = 16  # link5's corners are taken at this many turns of J6 (a hull for every q6)


@dataclass(frozen=True)
class PropBox:
    """A prop as a world-frame axis-aligned box (from its collision geoms).

    Attributes
    ----------
    name : str
        The object's name in the demonstrations.
    low, high : tuple of float
        Box corners ``(x, y, z)``, metres; ``high[2]`` is the prop's top.
    opening : float, optional
        Radius of the open top of a hollow round prop (a vessel, a jar), around the box's
        centre, metres; None for a solid prop. A tool may enter the opening of the object it
        works on, never cross its rim low (:func:`lift_moves`).
    """

    name: str
    low: tuple[float, float, float]
    high: tuple[float, float, float]
    opening: float | None = None


@dataclass(frozen=True)
class LiftedMoves:
    """A trajectory with its move motions lifted.

    Attributes
    ----------
    poses : ndarray, shape (L, 7)
        The trajectory; delicate motions unchanged.
    moves : tuple of (int, int)
        Each move's first and last free sample (those outside every delicate motion).
    lifts : tuple of float
        Height added at the plateau of each move, metres (0 where nothing was in the way).
    capped : tuple of bool
        Per move: the needed lift exceeded :data:`MAX_LIFT` and was cut to it.
    freed : tuple of (int, int)
        The delicate motions on the background that ran the tool into a prop not fixed to the
        world, lifted as moves (:func:`lift_moves`).
    """

    poses: np.ndarray
    moves: tuple[tuple[int, int], ...]
    lifts: tuple[float, ...]
    capped: tuple[bool, ...]
    freed: tuple[tuple[int, int], ...] = ()


def move_ranges(length: int, delicate: Sequence[tuple[int, int]]) -> list[tuple[int, int]]:
    """The free samples of a trajectory of ``length`` samples, as inclusive ranges.

    Parameters
    ----------
    length : int
        Samples of the trajectory.
    delicate : sequence of (start, end)
        Inclusive sample ranges of the delicate motions, in time order, not overlapping.

    Returns
    -------
    list of (first, last)
        Every maximal run of samples outside the delicate motions (empty moves left out).
    """
    ranges, cursor = [], 0
    for start, end in sorted((int(s), int(e)) for s, e in delicate):
        if not 0 <= start <= end < length:
            raise ValueError(f"delicate motion {start}..{end} lies outside samples 0..{length - 1}")
        if start < cursor:
            raise ValueError(f"delicate motion {start}..{end} overlaps the one before it")
        if start > cursor:
            ranges.append((cursor, start - 1))
        cursor = end + 1
    if cursor < length:
        ranges.append((cursor, length - 1))
    return ranges


def plateau(count: int, before: bool, after: bool) -> np.ndarray:
    """The lift profile ``s`` over the ``count`` samples of one move, values in [0, 1].

    The profile is 0, with zero slope, at the poses that must not move: the delicate
    motion's sample just before the move (``before``) or, at the trajectory's start, the
    move's own first sample, where the tool rests; likewise ``after`` at the end. It rises
    by smoothstep over :data:`RAMP` of the time between them and is 1 in between.
    """
    # times of the samples as fractions of the span between the fixed poses around them
    first = -1 if before else 0
    last = count if after else count - 1
    span = max(last - first, 1)
    tau = (np.arange(count) - first) / span
    u = np.clip(np.minimum(tau, 1.0 - tau) / RAMP, 0.0, 1.0)
    return u * u * (3.0 - 2.0 * u)


def sideways_share(profile: np.ndarray, before: bool, after: bool) -> np.ndarray:
    """The share of a move's horizontal offset from a rest end kept at each sample.

    Parameters
    ----------
    profile : ndarray, shape (n,)
        The move's lift profile (:func:`plateau`).
    before, after : bool
        As for :func:`plateau`: False where the move starts (ends) at the tool's rest pose.

    Returns
    -------
    ndarray, shape (n,)
        1 where the move is not near a rest end; from a rest end, 0 until the profile has
        risen to a half, then up to 1 by smoothstep as the profile reaches 1 (zero slope at
        both ends of that rise, so the move stays C1).
    """
    share = np.ones(len(profile))
    if len(profile) == 0:
        return share
    rise = np.clip((profile - 0.5) / 0.5, 0.0, 1.0)
    rise = rise * rise * (3.0 - 2.0 * rise)
    top = np.flatnonzero(profile >= 1.0)
    first_top = int(top[0]) if len(top) else len(profile) // 2
    last_top = int(top[-1]) if len(top) else len(profile) // 2
    if not before:
        share[:first_top] = rise[:first_top]
    if not after:
        share[last_top + 1:] = rise[last_top + 1:]
    return share


def _grown(box: PropBox, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """The horizontal corners (low, high), shape (2,) each, of ``box`` grown by ``margin`` (m)."""
    return np.array(box.low[:2]) - margin, np.array(box.high[:2]) + margin


def _works_on(corners: np.ndarray, box: PropBox, margin: float, clearance: float) -> bool:
    """Whether the tool, its corners at ``corners`` (shape (P, 3), world), works on the prop
    of ``box``: some corner stands over the box grown by ``margin`` lower than its top plus
    ``clearance``. Corners, not the tool's footprint and lowest point: a spoon scooping in
    one jar reaches with its handle over the cup beside it, high above that cup's rim."""
    low, high = _grown(box, margin)
    over = np.all((corners[:, :2] >= low) & (corners[:, :2] <= high), axis=1)
    return bool(np.any(over & (corners[:, 2] < box.high[2] + clearance)))


def _lowest_over_rim(world: np.ndarray, shift: np.ndarray, box: PropBox,
                     margin: float) -> np.ndarray:
    """Per sample: the lowest of the points ``world`` (shape (n, P, 3), moved sideways by
    ``shift``, shape (n, 2)) that stand over the rim of the hollow prop ``box``: within the
    box grown by ``margin`` and outside its opening; ``inf`` where none does."""
    xy = world[..., :2] + shift[:, None, :]
    low, high = _grown(box, margin)
    centre = 0.5 * (np.array(box.low[:2]) + np.array(box.high[:2]))
    over = np.all((xy >= low) & (xy <= high), axis=-1)
    over &= np.linalg.norm(xy - centre, axis=-1) > box.opening
    return np.where(over, world[..., 2], np.inf).min(axis=1)


def _overlapping(points_xy_low: np.ndarray, points_xy_high: np.ndarray, box: PropBox,
                 margin: float) -> np.ndarray:
    """Per sample: the tool's horizontal extent overlaps ``box`` grown by ``margin``."""
    low, high = _grown(box, margin)
    return np.all((points_xy_high >= low) & (points_xy_low <= high), axis=1)


def lift_moves(
    poses: np.ndarray,
    delicate: Sequence[tuple[int, int]],
    corners: np.ndarray,
    obstacles: Sequence[PropBox],
    clearance: float = CLEARANCE,
    wrist: np.ndarray | None = None,
    floor: float | None = TABLE_TOP,
    on_background: Sequence[tuple[int, int]] = (),
    fixed: Collection[str] = (),
) -> LiftedMoves:
    """Raise the move motions of ``poses`` over the props in their way.

    Parameters
    ----------
    poses : ndarray, shape (L, 7)
        Tool poses ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternions).
    delicate : sequence of (start, end)
        Inclusive sample ranges of the delicate motions (``Deduction.segments``); these
        samples are never changed.
    corners : ndarray, shape (P, 3)
        Points bounding the held tool, in the tool frame (:func:`tool_corners`), metres.
    obstacles : sequence of PropBox
        The props standing in the scene (:func:`scene_obstacles`).
    clearance : float
        Height of the tool's lowest point above a prop's top when passing over it, metres.
    wrist : ndarray, shape (W, 3), optional
        Points bounding the arm's wrist in the tool frame (:func:`wrist_corners`): passed over
        the props as the tool is, the objects worked on at a move's ends included (the tool
        enters them there, the wrist never does).
    floor : float or None
        Height of the table top, metres: every move keeps the tool and the wrist above it (no
        lower than at the move's own ends); None: no table.
    on_background : sequence of (start, end)
        Those of ``delicate`` that act on the background (the world frame). The world carries
        the table and the props fixed to it, never a prop that moves with the environment: a
        background piece that runs the tool into one (a corner over it lower than its top)
        does not act on it, it stands where ``V*``'s environment had no prop, and it is lifted
        as a move (``LiftedMoves.freed``). Tidy people, 4-cup same: ``V*``'s lift-off from its
        own rest place took vessel A 3 mm into a vessel's rim in 3 of 20 new environments
        and threw 15 and 22 granules out in two of them (docs/robot.md s.4). Into it, not
        within ``clearance`` above it: the lab people's coffee-2 ``V*`` scoops in jar C on the
        background with the spoon's handle 7-18 mm over cup B's rim in 4 of 10 environments,
        and lifting that scoop lost it.
    fixed : collection of str
        Names of the props fixed to the world (the coffee jars): a background piece may act on
        them.

    The object worked on at a move's end is not in the tool's way, but the rim of a hollow
    one is (:attr:`PropBox.opening`): every tool corner over its rim (outside the opening,
    within the box grown by ``clearance``) passes ``clearance`` above its top, so the tool
    enters it over the rim and never through it.

    Returns
    -------
    LiftedMoves
    """
    poses = np.asarray(poses, dtype=np.float64)
    if poses.ndim != 2 or poses.shape[1] != 7:
        raise ValueError(f"poses must have shape (L, 7); got {poses.shape}")
    corners = np.asarray(corners, dtype=np.float64).reshape(-1, 3)
    out = poses.copy()
    # world positions of the tool's corners at every sample, shape (L, P, 3)
    world = poses[:, None, :3] + rotate(poses[:, None, 3:], corners[None, :, :])
    spans = [(int(start), int(end)) for start, end in delicate]
    unknown = [span for span in on_background if tuple(span) not in spans]
    if unknown:
        raise ValueError(f"on_background {unknown} must be delicate motions; delicate: {spans}")
    fixed_names = set(fixed)
    movable = [box for box in obstacles if box.name not in fixed_names]
    freed = tuple((int(start), int(end)) for start, end in on_background
                  if any(_works_on(world[k], box, 0.0, 0.0)
                         for k in range(int(start), int(end) + 1) for box in movable))
    moves = move_ranges(len(poses), [span for span in spans if span not in freed])
    lifts, capped = [], []
    parts = [_extent(world)]  # per part: lowest point and horizontal extent per sample
    if wrist is not None and len(wrist):
        wrist = np.asarray(wrist, dtype=np.float64).reshape(-1, 3)
        parts.append(_extent(poses[:, None, :3] + rotate(poses[:, None, 3:], wrist[None])))
    for first, last in moves:
        samples = np.arange(first, last + 1)
        if len(samples) < MIN_LIFTED_SAMPLES:  # no room for a smooth rise and fall
            lifts.append(0.0)
            capped.append(False)
            continue
        ends = [first - 1 if first > 0 else first, last + 1 if last < len(poses) - 1 else last]
        before, after = first > 0, last < len(poses) - 1
        profile = plateau(len(samples), before=before, after=after)
        sized = profile >= _RAMP_FLOOR
        rest_end = not (before and after)
        # a pick-up or set-down rises first (module docstring): positions with the sideways
        # part held back near the rest end, used to size the lift and, if lifted, applied
        share = sideways_share(profile, before, after)
        sideways = _sideways_positions(poses, samples, share, before) if rest_end \
            else poses[samples, :2]
        shift = sideways - poses[samples, :2]
        # while the tool rises off its rest pose, only a prop it would really enter is in
        # the way (the rest pose itself is clear): the margin applies once it goes sideways
        near_rest = share < 1.0
        needed = 0.0
        if floor is not None:  # the table: no part of the tool or the wrist below its top
            for lowest, _, _ in parts:
                # lower than the table at the move's own fixed ends (the wrist's hull beside
                # a vessel standing on it): no lower than there
                top = min(floor, float(lowest[ends].min()))
                needed = max(needed, _lift_needed(lowest[samples], top, sized, profile))
        # a piece's end works on a prop the tool overlaps within the clearance; the rest
        # pose works on one only if the tool stands in it (a neighbour within 2 cm is not)
        margins = (clearance if before else 0.0, clearance if after else 0.0)
        for box in obstacles:
            worked_on = any(_works_on(world[end], box, margin, clearance)
                            for end, margin in zip(ends, margins, strict=True))
            # the object worked on just before or after this move is in the way of the wrist
            # only: the tool itself enters it there
            for lowest, xy_low, xy_high in parts[1:] if worked_on else parts:
                move_low, move_high = xy_low[samples] + shift, xy_high[samples] + shift
                over = np.where(near_rest, _overlapping(move_low, move_high, box, 0.0),
                                _overlapping(move_low, move_high, box, clearance))
                needed = max(needed, _lift_needed(lowest[samples], box.high[2] + clearance,
                                                  over & sized, profile))
            if worked_on and box.opening is not None:  # the tool over its rim, not into it
                rim = _lowest_over_rim(world[samples], shift, box, clearance)
                needed = max(needed, _lift_needed(rim, box.high[2] + clearance,
                                                  np.isfinite(rim) & sized, profile))
        lift = min(needed, MAX_LIFT)
        lifts.append(lift)
        capped.append(needed > MAX_LIFT)
        if lift > 0.0:
            out[samples, :2] = sideways
        out[samples, 2] += lift * profile
    return LiftedMoves(out, tuple(moves), tuple(lifts), tuple(capped), freed)


def _lift_needed(lowest: np.ndarray, top: float, where: np.ndarray,
                 profile: np.ndarray) -> float:
    """The smallest lift (m) whose plateau ``profile`` (per sample of a move, shape (n,))
    brings points of lowest height ``lowest`` (m, shape (n,)) up to ``top`` (m) at the
    samples where ``where`` holds; 0 where none does or all are clear."""
    if not where.any():
        return 0.0
    return max(0.0, float(np.max((top - lowest[where]) / profile[where])))


def _extent(world: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lowest height and horizontal extent (low, high) per sample of points ``world``,
    shape (L, P, 3)."""
    return world[..., 2].min(axis=1), world[..., :2].min(axis=1), world[..., :2].max(axis=1)


def _sideways_positions(poses: np.ndarray, samples: np.ndarray, share: np.ndarray,
                        before: bool) -> np.ndarray:
    """The move's horizontal positions, shape (n, 2), with the offset from each rest end
    scaled by ``share`` (:func:`sideways_share`)."""
    xy = poses[samples, :2]
    rest = np.where((np.arange(len(samples)) < len(samples) / 2)[:, None] & (not before),
                    poses[samples[0], :2], poses[samples[-1], :2])
    near_rest = share < 1.0
    out = xy.copy()
    out[near_rest] = rest[near_rest] + share[near_rest, None] * (xy - rest)[near_rest]
    return out


def drop_lifts(lifted: LiftedMoves, original: np.ndarray, unreachable: np.ndarray
               ) -> LiftedMoves:
    """``lifted`` with every lifted move that holds an unreachable sample put back as it was.

    The lift is a precaution the props ask for; the arm's reach comes first: a move that the
    lift carries out of reach (a joint limit near the rest pose, measured for the knife's
    set-down in the fruit-jam task) is executed as generated.

    Parameters
    ----------
    lifted : LiftedMoves
        :func:`lift_moves`' result for ``original``.
    original : ndarray, shape (L, 7)
        The trajectory before lifting.
    unreachable : ndarray of bool, shape (L,)
        The samples of ``lifted.poses`` the arm cannot reach.

    Returns
    -------
    LiftedMoves
        With those moves' lifts 0 (``lifted`` itself when no lifted move holds one).
    """
    poses, lifts = lifted.poses.copy(), list(lifted.lifts)
    for index, (first, last) in enumerate(lifted.moves):
        if lifts[index] > 0.0 and np.any(unreachable[first:last + 1]):
            poses[first:last + 1] = original[first:last + 1]
            lifts[index] = 0.0
    if lifts == list(lifted.lifts):
        return lifted
    return LiftedMoves(poses, lifted.moves, tuple(lifts), lifted.capped, lifted.freed)


def _geom_corners(model: mujoco.MjModel, geom: int) -> np.ndarray:
    """The 8 corners of a geom's bounding box in its own frame, shape (8, 3)."""
    centre, half = model.geom_aabb[geom, :3], model.geom_aabb[geom, 3:]
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return centre + signs * half


def _colliding_geoms(model: mujoco.MjModel, body: int) -> np.ndarray:
    geoms = np.flatnonzero(model.geom_bodyid == body)
    return geoms[(model.geom_contype[geoms] | model.geom_conaffinity[geoms]) != 0]


def tool_corners(model: mujoco.MjModel, tool_body: int) -> np.ndarray:
    """Corners of the bounding boxes of the tool body's collision geoms, in the body's frame.

    Returns
    -------
    ndarray, shape (8 G, 3)
        Metres, for the ``G`` collision geoms of ``tool_body``.
    """
    points = []
    for geom in _colliding_geoms(model, tool_body):
        local = _geom_corners(model, geom)
        quaternion = np.broadcast_to(model.geom_quat[geom], (len(local), 4))
        points.append(model.geom_pos[geom] + rotate(quaternion, local))
    if not points:
        raise ValueError(f"body {model.body(tool_body).name!r} has no collision geoms")
    return np.vstack(points)


def wrist_corners(model: mujoco.MjModel, tool_body: int) -> np.ndarray:
    """Points bounding the RV-2A's wrist (:data:`WRIST_BODIES`) in the held tool's frame.

    The wrist holds the tool rigidly (link6), so its place in the tool's frame is fixed, but
    link5 turns about J6's axis against it: its corners are taken at :data:`_WRIST_TURNS`
    turns of that axis, a hull for every ``q6``. Vessel A is held from the side (sim/robot/
    grasps.py), so an upright A carries the wrist beside it at its mid-height, where the
    other vessels' walls are.

    Returns
    -------
    ndarray, shape (P, 3)
        Metres; empty (shape (0, 3)) for a scene without the robot.
    """
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) for b in range(model.nbody)]
    wrist = {}
    for body, name in enumerate(names):
        for wanted in WRIST_BODIES:
            if name is not None and (name == wanted or name.endswith("/" + wanted)):
                wrist[wanted] = body
    if set(wrist) != set(WRIST_BODIES):
        return np.zeros((0, 3))
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    hand = wrist["link6"]

    def in_frame(body: int, points_world: np.ndarray) -> np.ndarray:
        rotation = data.xmat[body].reshape(3, 3)
        return (points_world - data.xpos[body]) @ rotation

    def geom_points(body: int) -> np.ndarray:
        corners = [data.geom_xpos[g] + _geom_corners(model, g) @ data.geom_xmat[g].reshape(3, 3).T
                   for g in _colliding_geoms(model, body)]
        return np.vstack(corners) if corners else np.zeros((0, 3))

    own = in_frame(hand, geom_points(hand))  # link6's geoms, in link6's frame
    turning = in_frame(hand, geom_points(wrist["link5"]))  # link5's, at this q6
    # link5's corners turned about link6's z (J6's axis through link6's origin), pushed out
    # to the polygon that circumscribes their circle
    turns = np.linspace(0.0, 2.0 * np.pi, _WRIST_TURNS, endpoint=False)[:, None]
    radius = np.hypot(turning[:, 0], turning[:, 1])[None, :] / np.cos(np.pi / _WRIST_TURNS)
    angle = np.arctan2(turning[:, 1], turning[:, 0])[None, :] + turns
    hull = np.stack([radius * np.cos(angle), radius * np.sin(angle),
                     np.broadcast_to(turning[:, 2], angle.shape)], axis=-1).reshape(-1, 3)
    points_hand = np.vstack([own, hull])
    # link6's frame to the tool body's frame
    world = data.xpos[hand] + points_hand @ data.xmat[hand].reshape(3, 3).T
    return in_frame(tool_body, world)


def scene_obstacles(model: mujoco.MjModel, bodies: dict[str, int],
                    openings: dict[str, float | None] | None = None) -> list[PropBox]:
    """World boxes of the props ``bodies`` (name -> body id) where the model places them,
    with the radius of each hollow one's open top from ``openings`` (name -> m; a name
    missing or None: solid)."""
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    boxes = []
    for name, body in bodies.items():
        corners = [data.geom_xpos[g] + _geom_corners(model, g) @ data.geom_xmat[g].reshape(3, 3).T
                   for g in _colliding_geoms(model, body)]
        if not corners:
            continue
        points = np.vstack(corners)
        boxes.append(PropBox(name, tuple(points.min(axis=0)), tuple(points.max(axis=0)),
                             (openings or {}).get(name)))
    return boxes


def lift_moves_in_scene(scene: Scene, poses: np.ndarray, delicate: Sequence[tuple[int, int]],
                        clearance: float = CLEARANCE,
                        on_background: Sequence[tuple[int, int]] = ()) -> LiftedMoves:
    """:func:`lift_moves` over the props of ``scene``, for the tool it holds.

    Parameters
    ----------
    scene : sim.world.scene.Scene
        A task scene (with or without the robot and granules: only the props' and the held
        tool's collision geoms are read).
    poses, delicate, clearance, on_background
        As for :func:`lift_moves` (the table top at :data:`TABLE_TOP`; the props fixed to the
        world are the scene's ``fixed_objects``).
    """
    obstacles = scene_obstacles(scene.model,
                                {name: scene.object_body(name) for name in scene.objects},
                                {name: scene.opening(name) for name in scene.objects})
    return lift_moves(poses, delicate, tool_corners(scene.model, scene.tool_body), obstacles,
                      clearance, wrist_corners(scene.model, scene.tool_body),
                      on_background=on_background, fixed=scene.fixed_objects)

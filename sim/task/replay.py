"""Execute a tool-pose trajectory in a task scene and score it from the physics.

:func:`execute_and_score` is what the experiments and the gymnasium environments call for
generated trajectories; :func:`replay` runs one demonstration of a dataset file
(``python -m sim replay FILE.npz --demo K``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from deduction import load_demonstrations, load_metadata
from sim.robot import grasps
from sim.robot.execution import execute, set_configuration
from sim.robot.joint_trajectory import JointTrajectory, TrajectoryUnreachableError
from sim.robot.resampling import COMMAND_RATE, resample_poses
from sim.robot.retiming import POUR_TILT, SPOON_EMPTY_TILT, retime
from sim.robot.rv2a import HOME, MAX_JOINT_SPEED
from sim.robot.trajectory import stretch_to_speed_limits, tool_to_joint_trajectory
from sim.task import recording, scoring
from sim.task.captions import label_events
from sim.world import clearance, layout, props
from sim.world import scene as scenes

SETTLE_BEFORE = 0.25  # s held still at the first pose: the granules settle in their containers
SETTLE_AFTER = 0.6  # s held still at the last pose: poured granules land and come to rest
MAX_SLOWDOWN = 4.0  # largest uniform slow-down of a trajectory for the joint speed limits
_SPEED_MARGIN = 1.1  # commanded peak speeds end 10 % below the limits (servo lag)
_JITTER = 0.0002  # m, largest random shift of a granule's start (with an rng), < lattice gap
_MOVE_MIN_DISTANCE = 0.12  # m, a moved target stands at least this far from where it was
_MOVE_TRIES = 2000
_MOVE_MARGIN = 0.10  # m, moved targets may stand this far outside the task's placement region
TASK_REGIONS = {"pouring": layout.POURING_REGION, "coffee": layout.COFFEE_AREA,
                "jam": layout.JAM_REGION}
SLOW_TILTS = {"pouring": POUR_TILT, "coffee": SPOON_EMPTY_TILT}  # rad, per task whose tool
# lets granules out when tipped past it, so that stretch runs at 1/POUR_PACE of the person's
# pace: vessel A's pours, and the spoon's emptying into cup B. At the person's own pace a spoon
# emptied at 100 deg for 0.3 s left 3 of its 5 grains in the bowl
# (tests/benchmarks/baselines_trace.py coffee-1/rep-0 --experiment baselines-tidy: the scoop of
# E arrived with 2, under COFFEE_MIN_GRANULES); at 1/4 all 5 fell into B. The knife (jam)
# carries no granules


def slow_tilt_of(task: str) -> float | None:
    """The tilt (rad) past which ``task``'s tool is emptying and its execution slowed
    (:data:`SLOW_TILTS`, ``sim.robot.retiming``); None where nothing is emptied."""
    return SLOW_TILTS.get(task)


def fixed_props(task: str) -> dict[str, tuple[float, float, float, float]]:
    """Props that never move in ``task`` (the coffee jars at their places, sim/world/layout.py)."""
    return dict(layout.COFFEE_JAR_PLACES) if task == "coffee" else {}


def _hold(trajectory: JointTrajectory, before: float, after: float) -> JointTrajectory:
    period = 1.0 / COMMAND_RATE
    n_before, n_after = int(round(before / period)), int(round(after / period))
    q = np.vstack([np.repeat(trajectory.q[:1], n_before, 0), trajectory.q,
                   np.repeat(trajectory.q[-1:], n_after, 0)])
    qd = np.vstack([np.zeros((n_before, 6)), trajectory.qd, np.zeros((n_after, 6))])
    return JointTrajectory(times=np.arange(len(q)) * period, q=q, qd=qd)


def speed_limit_scale(trajectory: JointTrajectory) -> float:
    """Slow-down factor (1 to 4) that brings every commanded joint speed within Table 4.2."""
    ratio = float((np.abs(trajectory.qd) / MAX_JOINT_SPEED).max()) * _SPEED_MARGIN
    return float(np.clip(ratio, 1.0, MAX_SLOWDOWN))


RETIMINGS = ("toppra", "uniform")


def commanded_joints(poses: np.ndarray, rate: float, tool_in_flange: object,
                     seed: np.ndarray = HOME, slow_to_limits: bool = True,
                     retiming: str = "toppra", slow_tilt: float | None = None
                     ) -> tuple[JointTrajectory, float]:
    """The RV-2A commands that move the held tool along ``poses`` (L, 7) at ``rate`` Hz.

    With ``slow_to_limits``: ``retiming="toppra"`` (default) time-parameterises the path with
    TOPP-RA under Table 4.2's joint speeds, the joint accelerations and the tool's acceleration
    bound, never faster than ``rate`` and, where the tool is tipped past ``slow_tilt`` (rad),
    at most 1/POUR_PACE of it (``sim.robot.retiming``); ``"uniform"`` (the former way)
    slows the whole trajectory down uniformly (at most MAX_SLOWDOWN times,
    :func:`speed_limit_scale`). Either way, what is still too fast for Table 4.2 is then slowed
    down locally (``sim.robot.trajectory.stretch_to_speed_limits``), to 1/_SPEED_MARGIN of the
    limits. Returns the commands and the factor by which the execution is longer than
    ``(L - 1) / rate``.
    """
    if retiming not in RETIMINGS:
        raise ValueError(f"retiming must be one of {RETIMINGS}; got {retiming!r}")
    if slow_to_limits and retiming == "toppra":
        joints = retime(poses, rate, tool_in_flange, seed, slow_tilt=slow_tilt)
        joints = stretch_to_speed_limits(joints, MAX_JOINT_SPEED / _SPEED_MARGIN)
        return joints, joints.duration / ((len(poses) - 1) / rate)
    joints = tool_to_joint_trajectory(poses, rate, tool_in_flange, seed)
    if not slow_to_limits:
        return joints, 1.0
    time_scale = speed_limit_scale(joints)
    if time_scale > 1.0:
        joints = tool_to_joint_trajectory(poses, rate, tool_in_flange, seed,
                                          slow_down=time_scale)
    return stretch_to_speed_limits(joints, MAX_JOINT_SPEED / _SPEED_MARGIN), time_scale


def _pad_poses(poses: np.ndarray, before: float, after: float) -> np.ndarray:
    n_before, n_after = int(round(before * COMMAND_RATE)), int(round(after * COMMAND_RATE))
    return np.vstack([np.repeat(poses[:1], n_before, 0), poses, np.repeat(poses[-1:], n_after, 0)])


def execute_and_score(
    task: str,
    objects: Mapping[str, Sequence[float]],
    tool_trajectory: np.ndarray,
    rate: float,
    *,
    targets: Sequence[str] | None = None,
    rng: np.random.Generator | None = None,
    seed: int | None = None,
    video: str | Path | None = None,
    video_size: tuple[int, int] | None = None,
    events: Sequence[tuple[int, int, str]] | None = None,
    watch: float | None = None,
    robot: bool = True,
    slow_to_limits: bool = True,
    delicate: Sequence[tuple[int, int]] | None = None,
    on_background: Sequence[tuple[int, int]] = (),
    progress: bool = False,
    retiming: str = "toppra",
) -> scoring.TaskOutcome:
    """Run a tool trajectory on the RV-2A in the task's scene and score the physics.

    Parameters
    ----------
    task : str
        "pouring", "coffee" or "jam".
    objects : Mapping[str, (x, y, z, yaw)]
        Environment state (the demonstration objects; fixed props are added), m and rad.
    tool_trajectory : np.ndarray, shape (L, 7)
        Tool poses ``x, y, z, qw, qx, qy, qz`` at ``rate`` (tool frames of sim/robot/grasps.py).
    rate : float
        Sampling rate of ``tool_trajectory``, Hz.
    targets : sequence of str, optional
        Intended vessels (pouring; required) or jar kinds scooped (coffee; default C, D, E).
    rng : numpy.random.Generator, optional
        Shifts the granules' start positions by up to 0.2 mm; None starts them on the lattice.
    seed : int, optional
        Instead of ``rng``: ``numpy.random.default_rng(seed)``.
    video : path, optional
        Write an mp4 of the run (``sim.world.render.video_recorder``: the overview camera,
        the figures' colours, a caption line with the current event and the time); without
        the ``video`` extra or offscreen GL the run goes on without it, with a warning
        (``sim.task.recording``).
    video_size : (width, height), optional
        Frame size of the video, px; at least and by default 640x480.
    events : sequence of (start, end, text), optional
        Inclusive sample ranges of ``tool_trajectory`` and their captions
        (``sim.task.captions``); without them the caption shows only the time.
    watch : float, optional
        Show the run in MuJoCo's interactive viewer at ``watch`` times real time
        (``sim.world.viewer``; refused where no display exists).
    robot : bool
        Execute on the RV-2A (IK, servos). False moves the flange kinematically along the
        trajectory (a mocap body), for scoring without the arm; the tool then passes through
        the props (MuJoCo does not collide two bodies without degrees of freedom) while the
        granules still collide with both, and moving granules are not carried by friction.
    slow_to_limits : bool
        With the robot, time the trajectory so that no joint is commanded faster than Table
        4.2 allows, as a position-controlled arm replaying a human demonstration must
        (:func:`commanded_joints` with ``retiming``); the execution's length over the
        trajectory's is reported as ``execution["time_scale"]``.
    retiming : str
        ``"toppra"`` (default: TOPP-RA under joint speeds and accelerations and the tool's
        acceleration, never faster than ``rate``, pours and the spoon's empties at most
        1/POUR_PACE of it, :func:`slow_tilt_of`) or
        ``"uniform"`` (the former uniform slow-down, at most MAX_SLOWDOWN times).
    delicate : sequence of (start, end), optional
        Inclusive sample ranges of the delicate motions: the moves between them are lifted
        over the props in their way (``sim.world.clearance.lift_moves``); None: nothing lifted.
    on_background : sequence of (start, end)
        Those of ``delicate`` on the background, lifted as moves where they run the tool into
        a prop not fixed to the world (``execution["freed_background"]``).
    progress : bool
        Show a progress bar.

    Returns
    -------
    scoring.TaskOutcome
        Success, scores and, with the robot, tracking error and speed violations.
    """
    if rng is None and seed is not None:
        rng = np.random.default_rng(seed)
    poses = np.asarray(tool_trajectory, dtype=np.float64)
    if poses.ndim != 2 or poses.shape[1] != 7 or len(poses) < 2:
        raise ValueError(f"tool_trajectory must have shape (L, 7), L >= 2; got {poses.shape}")
    scene = scenes.build_scene(task, objects, fixed=fixed_props(task), robot=robot)
    model = scene.model
    lifted, generated = None, poses
    if delicate is not None:
        lifted = clearance.lift_moves_in_scene(scene, poses, delicate,
                                               on_background=on_background)
        poses = lifted.poses
    data = mujoco.MjData(model)
    monitor = scoring.make_monitor(scene, targets)
    recorder = recording.start_recording(scene, video, video_size)  # None (warned) if none
    viewer = None
    if watch is not None:
        from sim.world.render import object_colours
        from sim.world.viewer import LiveViewer

        viewer = LiveViewer(model, data, colours=object_colours(scene), captions=[],
                            speed=watch)

    def observe(_: int, __: mujoco.MjModel, state: mujoco.MjData) -> None:
        monitor.observe(state)
        if recorder is not None:
            recorder.observe(state)
        if viewer is not None and viewer.is_running:
            viewer.sync(state)

    def caption(time_scale: float) -> None:
        from sim.task.captions import execution_captions

        captions = execution_captions(events or [], rate, time_scale=time_scale,
                                      offset=SETTLE_BEFORE)
        for shown in (recorder, viewer):
            if shown is not None:
                shown.captions = captions


    execution: dict[str, Any]
    if robot:
        def command(tool_poses: np.ndarray) -> tuple[JointTrajectory, float]:
            return commanded_joints(tool_poses, rate, scene.tool.tool_in_flange, HOME,
                                    slow_to_limits, retiming, slow_tilt_of(task))

        try:
            commanded, time_scale = command(poses)
        except TrajectoryUnreachableError as error:
            # a lift that carries a move out of reach is dropped (clearance.drop_lifts)
            per_sample = len(error.report.reachable) == len(poses)  # TOPP-RA's IK: per sample
            kept = None if lifted is None or not per_sample else clearance.drop_lifts(
                lifted, generated, ~error.report.reachable)
            if kept is None or kept is lifted:
                raise
            lifted, poses = kept, kept.poses
            commanded, time_scale = command(poses)
        caption(time_scale)
        joints = _hold(commanded, SETTLE_BEFORE, SETTLE_AFTER)
        set_configuration(model, data, joints.q[0])
        _start_granules(scene, data, rng)
        result = execute(model, data, joints, callback=observe, progress=progress)
        execution = {
            "time_scale": time_scale,
            "duration_s": round(commanded.duration, 3),
            "tracking_rms_deg": float(result.tracking_rms_deg.max()),
            "tracking_max_deg": float(result.tracking_max_deg.max()),
            "speed_violations": [str(v) for v in result.speed_violations],
            "wall_time_s": result.wall_time,
        }
    else:
        _, resampled = resample_poses(poses, rate, COMMAND_RATE)
        flanges = grasps.flange_pose_from_tool(
            _pad_poses(resampled, SETTLE_BEFORE, SETTLE_AFTER), scene.tool)
        substeps = int(round(1.0 / (COMMAND_RATE * model.opt.timestep)))
        caption(1.0)
        scenes.set_mocap_flange(scene, data, flanges[0])
        _start_granules(scene, data, rng)
        for step in range(1, len(flanges)):
            scenes.set_mocap_flange(scene, data, flanges[step])
            mujoco.mj_step(model, data, nstep=substeps)
            observe(step, model, data)
        execution = {}
    if viewer is not None:
        viewer.close()
    if lifted is not None:
        execution["move_lifts_m"] = [round(lift, 4) for lift in lifted.lifts]
        execution["freed_background"] = [list(span) for span in lifted.freed]
    if recording.finish_recording(recorder, video) is not None:
        execution["video"] = str(video)
    outcome = monitor.outcome(data)
    return scoring.TaskOutcome(outcome.task, outcome.success, outcome.scores, execution)


def _start_granules(scene: scenes.Scene, data: mujoco.MjData,
                    rng: np.random.Generator | None) -> None:
    scenes.place_granules(scene, data)
    if rng is not None and scene.granule_bodies.size:
        model = scene.model
        for body in scene.granule_bodies:
            address = model.jnt_qposadr[model.body_jntadr[body]]
            data.qpos[address : address + 3] += rng.uniform(-_JITTER, _JITTER, 3)
        mujoco.mj_forward(model, data)


def intended_targets(task: str, metadata: Mapping[str, Any], labels: Sequence[str] | None
                     ) -> list[str] | None:
    """What one demonstration intends: the vessels poured into (pouring) or the jars scooped
    from, every scoop in order (coffee; task 2: C, C, D); None for jam.

    The demonstration's own labels (``"pour:B"``, ``"scoop:C"``) decide first, as a file may
    mix settings (redundant pours); without labels the metadata's ``targets`` (pouring) or
    ``scoops`` (coffee, as ``sim.demonstrators`` writes them).
    """
    if task == "jam":
        return None
    names = props.TASK_OBJECTS["pouring"] if task == "pouring" else props.COFFEE_JARS
    action = "pour" if task == "pouring" else "scoop"
    runs = [label for k, label in enumerate(labels or ())
            if k == 0 or label != labels[k - 1]]  # one entry per labelled action
    found = [label.split(":", 1)[1] for label in runs if label.startswith(action + ":")]
    if task == "coffee":  # every scoop, in order (task 2 scoops C twice)
        picked = [name for name in found if name in names]
    else:
        picked = [name for name in dict.fromkeys(found) if name in names]
    if picked:
        return picked
    listed = metadata.get("targets" if task == "pouring" else "scoops") or ()
    if task == "coffee":
        return [str(name) for name in listed if str(name) in names] or None
    return [str(name) for name in dict.fromkeys(listed) if str(name) in names] or None


def move_targets(task: str, objects: Mapping[str, Sequence[float]], targets: Sequence[str] | None,
                 rng: np.random.Generator) -> dict[str, tuple[float, float, float, float]]:
    """The environment with the intended target objects moved elsewhere on the table.

    They land in the task's placement region (sim/world/layout.py) grown by 0.1 m on every side.

    Pouring moves the target vessels; coffee moves cup B; jam moves the jar and the toast.
    Each moved object lands at least 0.12 m from where any moved object stood (so that no
    target takes another's place under the trajectory) and clear of every other object
    (sim/world/layout.py separations).
    """
    moving = {"pouring": list(targets or ()), "coffee": ["B"], "jam": ["jar", "toast"]}[task]
    separation = {"pouring": layout.POURING_SEPARATION, "coffee": layout.COFFEE_SEPARATION,
                  "jam": layout.JAM_JAR_TOAST_SEPARATION}[task]
    inner = TASK_REGIONS[task]
    region = layout.Rectangle(inner.x_min - _MOVE_MARGIN, inner.x_max + _MOVE_MARGIN,
                              inner.y_min - _MOVE_MARGIN, inner.y_max + _MOVE_MARGIN)
    moved = {name: tuple(float(v) for v in pose) for name, pose in objects.items()}
    others = [np.array(p[:2]) for n, p in moved.items() if n not in moving]
    others += [np.array(p[:2]) for p in fixed_props(task).values()]
    vacated = [np.array(moved[name][:2]) for name in moving]  # where the trajectory acts
    for name in moving:
        for _ in range(_MOVE_TRIES):
            xy = region.sample(rng)
            if all(np.linalg.norm(xy - v) >= _MOVE_MIN_DISTANCE for v in vacated) and all(
                    np.linalg.norm(xy - o) >= separation for o in others):
                break
        else:
            raise ValueError(f"could not move object {name!r} of the {task} scene elsewhere "
                             f"in {region}")
        moved[name] = (float(xy[0]), float(xy[1]), moved[name][2], moved[name][3])
        others.append(xy)
    return moved


def replay(path: str | Path, demo: int, *, move: bool = False, video: str | Path | None = None,
           seed: int = 0, robot: bool = True, progress: bool = False,
           video_size: tuple[int, int] | None = None, watch: float | None = None,
           task: str | None = None, targets: Sequence[str] | None = None) -> dict[str, Any]:
    """Execute demonstration ``demo`` of a dataset file on the robot and score it.

    ``video`` writes an mp4 (``video_size`` px) and ``watch`` shows the run in the interactive
    viewer at that many times real time, both captioned with the demonstration's labelled
    actions. ``task`` and ``targets`` stand in for the file's metadata (a CSV file has none) or
    override it. Returns the JSON-able outcome (``success``, the task's scores, the execution
    facts with ``video`` when one was written, the file, demonstration index, the
    environment used).
    """
    metadata = load_metadata(path)  # a CSV has none: task and targets from the arguments
    if task is not None:
        metadata["task"] = task
    task = metadata.get("task")
    if task not in grasps.TASKS:
        raise ValueError(f"{path}: metadata 'task' must be one of {', '.join(grasps.TASKS)}; "
                         f"got {task!r} (give it with --task)")
    if targets is not None:
        allowed = props.TASK_OBJECTS["pouring"] if task == "pouring" else props.COFFEE_JARS
        unknown = [name for name in targets if name not in allowed]
        if task == "jam" or unknown:
            raise ValueError(f"--targets {','.join(targets)}: {task} targets are "
                             f"{', '.join(allowed) if task != 'jam' else 'not given'}")
        metadata["targets" if task == "pouring" else "scoops"] = list(targets)
    demonstrations = load_demonstrations(path)
    if not 0 <= demo < len(demonstrations):
        raise ValueError(f"{path} holds demonstrations 0..{len(demonstrations) - 1}; "
                         f"got --demo {demo}")
    chosen = demonstrations[demo]
    expected = set(props.TASK_OBJECTS[task])
    if set(chosen.objects) != expected:
        raise ValueError(f"{path}: demonstration {demo} has objects "
                         f"{', '.join(sorted(chosen.objects))}; a {task} scene needs "
                         f"{', '.join(sorted(expected))}")
    labels = None if chosen.labels is None else [str(s) for s in chosen.labels]
    wanted = intended_targets(task, metadata, None if targets is not None else labels)
    if task == "pouring" and not wanted:
        raise ValueError(f"{path}: demonstration {demo} names no pouring targets (metadata "
                         "'targets' or 'pour:<vessel>' labels); give them with --targets")
    objects = dict(chosen.objects)
    if move:
        objects = move_targets(task, objects, wanted, np.random.default_rng(seed))
    outcome = execute_and_score(task, objects, np.asarray(chosen.poses), chosen.rate,
                                targets=wanted, rng=np.random.default_rng(seed), video=video,
                                video_size=video_size, watch=watch,
                                events=label_events(labels, task) if labels else None,
                                robot=robot, progress=progress)
    return {**outcome.as_dict(), "file": str(path), "demo": demo, "moved_targets": move,
            "objects": {k: list(v) for k, v in objects.items()}}

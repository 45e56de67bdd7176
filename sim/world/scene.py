"""Compose a task's MuJoCo scene from an environment state.

A scene is the task's world file (``assets/scenes/<task>.xml``: options, lights, cameras,
table), the RV-2A attached at the origin (or, without the robot, a mocap body carrying the
flange site), the props attached at their poses and the held tool attached to the flange site
with its grasp offset (``sim/robot/grasps.py``). Granules are free spheres (``sim.world.granules``);
:func:`place_granules` puts them into their containers wherever those are once the robot stands
at its start.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

# Offscreen rendering (sim/world/render.py) needs the GL backend chosen before mujoco is imported;
# EGL works on the CPU here and without a display. An explicit MUJOCO_GL is kept.
os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np

from sim.poses import rotate, yaw_quaternion
from sim.robot import grasps
from sim.world import props
from sim.world.granules import (
    COFFEE_GRANULES_PER_JAR,
    GRANULE_RGBA,
    GRANULE_SPIN_DAMPING,
    POURING_GRANULES,
    add_granules,
    cavity_lattice,
    damp_granule_spin,
    set_granule,
)

__all__ = [
    "ASSETS",
    "COFFEE_GRANULES_PER_JAR",
    "FLANGE_SITE",
    "GRANULE_SPIN_DAMPING",
    "MOCAP_BODY",
    "POURING_GRANULES",
    "RESERVE_SHELF_Z",
    "ROBOT_FILE",
    "TOOL_PREFIX",
    "TOOL_SITE",
    "Scene",
    "SceneError",
    "build_scene",
    "cavity_lattice",
    "place_granules",
    "set_granule",
    "set_mocap_flange",
]

ASSETS = Path(__file__).resolve().parents[2] / "assets"
ROBOT_FILE = ASSETS / "rv2a" / "rv2a.xml"  # included by assets/scenes/<task>.xml
FLANGE_SITE = "flange"  # shared conventions: the RV-2A's tool-flange site
MOCAP_BODY = "flange_mocap"  # carries the flange site in scenes without the robot
TOOL_PREFIX = "tool/"
TOOL_SITE = "tool/frame"  # site at the held tool's frame (the poses of the demonstrations)

# Prop file and top body of every kind of object, and which kind each object name is.
_PROP_BODIES = {
    "vessel": "vessel",
    "coffee_jar": "coffee_jar",
    "jam_jar": "jam_jar",
    "toast": "toast",
    "spoon": "spoon",
    "knife": "knife",
}
_OBJECT_KINDS = {
    "pouring": {"B": "vessel", "C": "vessel", "D": "vessel", "E": "vessel"},
    "coffee": {"B": "vessel", "C": "coffee_jar", "D": "coffee_jar", "E": "coffee_jar"},
    "jam": {"jar": "jam_jar", "toast": "toast"},
}
_TOOL_KINDS = {"pouring": "vessel", "coffee": "spoon", "jam": "knife"}
# Radius of the open top of every hollow kind (sim/world/props.py), m; the toast is solid.
_OPENINGS = {"vessel": props.VESSEL.inner_radius, "coffee_jar": props.JAR.inner_radius,
             "jam_jar": props.JAR.inner_radius}

RESERVE_SHELF_Z = -0.5  # m, top of the shelf the waiting granules rest on (under the table)
_RESERVE_PITCH = 0.012  # m between waiting granules (they never touch each other)
_ROBOT_CONTYPE, _ROBOT_CONAFFINITY = 2, 1  # assets/rv2a/rv2a.xml collision class


class SceneError(ValueError):
    """A scene that cannot be built from the given task and environment state."""


@dataclass(frozen=True, eq=False)
class Scene:
    """A compiled task scene and the names that the scoring and rendering need.

    Attributes
    ----------
    task : str
        "pouring", "coffee" or "jam".
    model : mujoco.MjModel
        The compiled model.
    objects : Mapping[str, tuple[float, float, float, float]]
        Pose ``(x, y, z, yaw)`` of every prop in the scene (demonstration objects and fixed
        props), m and rad.
    tool : grasps.HeldTool
        The held tool.
    has_robot : bool
        True when the RV-2A is in the scene, False when a mocap body carries the flange.
    granule_bodies : np.ndarray, shape (G,)
        Body ids of the granules.
    granule_sources : tuple[str, ...], length G
        The container each granule starts in ("A" is the held vessel).
    fixed_objects : frozenset[str]
        Names of the props fixed to the world (``build_scene``'s ``fixed``: the coffee jars),
        not moved with the environment.
    """

    task: str
    model: mujoco.MjModel
    objects: Mapping[str, tuple[float, float, float, float]]
    tool: grasps.HeldTool
    has_robot: bool
    granule_bodies: np.ndarray
    granule_sources: tuple[str, ...]
    fixed_objects: frozenset[str] = frozenset()

    @property
    def tool_body(self) -> int:
        """Body id of the held tool."""
        return self.model.body(TOOL_PREFIX + _TOOL_KINDS[self.task]).id

    def object_body(self, name: str) -> int:
        """Body id of the prop called ``name`` in the demonstrations."""
        if name not in self.objects:
            raise SceneError(
                f"no object {name!r} in the {self.task} scene; objects: {sorted(self.objects)}"
            )
        kind = _OBJECT_KINDS[self.task][name]
        return self.model.body(f"{name}/{_PROP_BODIES[kind]}").id

    def opening(self, name: str) -> float | None:
        """Radius (m) of the open top of the prop called ``name``, around its axis; None for
        a solid prop (the toast)."""
        self.object_body(name)  # refuses an unknown name
        return _OPENINGS.get(_OBJECT_KINDS[self.task][name])

    def geom_id(self, name: str) -> int:
        """Id of the geom called ``name`` (e.g. ``"tool/knife_blade"``, ``"toast/toast"``)."""
        return self.model.geom(name).id


def _load_prop(kind: str) -> mujoco.MjSpec:
    return mujoco.MjSpec.from_file(str(ASSETS / "props" / f"{kind}.xml"))




def _check_objects(task: str, objects: Mapping[str, object]) -> dict[str, tuple]:
    expected = set(_OBJECT_KINDS[task])
    unknown = set(objects) - expected
    if unknown:
        raise SceneError(
            f"the {task} scene has no objects {sorted(unknown)}; its objects are "
            f"{sorted(expected)}"
        )
    checked = {}
    for name, pose in objects.items():
        values = np.asarray(pose, dtype=np.float64)
        if values.shape != (4,) or not np.isfinite(values).all():
            raise SceneError(f"object {name!r} needs a finite pose (x, y, z, yaw); got {pose!r}")
        checked[name] = tuple(float(v) for v in values)
    return checked


def build_scene(
    task: str,
    objects: Mapping[str, object],
    *,
    fixed: Mapping[str, object] | None = None,
    robot: bool = True,
    granules: bool = True,
    coffee_granules_per_jar: int = COFFEE_GRANULES_PER_JAR,
) -> Scene:
    """Build and compile the scene of ``task`` in the environment ``objects``.

    Parameters
    ----------
    task : str
        "pouring", "coffee" or "jam".
    objects : Mapping[str, (x, y, z, yaw)]
        The environment state of a demonstration (its ``objects``), m and rad.
    fixed : Mapping[str, (x, y, z, yaw)], optional
        Props that never move (the coffee jars C, D, E); merged under ``objects``. Every
        object of the task must be given by one of the two.
    robot : bool
        Attach the RV-2A (``assets/rv2a/rv2a.xml``); otherwise a mocap body carries the
        flange site (for scoring tests that need no arm).
    granules : bool
        Add the task's granules (150 in vessel A for pouring; three kinds in C, D, E for
        coffee). Call :func:`place_granules` on the data before simulating.
    coffee_granules_per_jar : int
        Granules of each kind in the coffee task.
    """
    tool = grasps.held_tool(task)
    state = _check_objects(task, {**(fixed or {}), **objects})
    missing = set(_OBJECT_KINDS[task]) - set(state)
    if missing:
        raise SceneError(f"the {task} scene needs poses for objects {sorted(missing)}")
    if robot:
        spec = mujoco.MjSpec.from_file(str(ASSETS / "scenes" / f"{task}.xml"))
        flange = spec.site(FLANGE_SITE)
        if flange is None:
            raise SceneError(f"{ROBOT_FILE} has no site {FLANGE_SITE!r}")
    else:
        spec = mujoco.MjSpec.from_file(str(ASSETS / "scenes" / "lab.xml"))
        carrier = spec.worldbody.add_body(name=MOCAP_BODY, mocap=True, pos=[0.3, 0.0, 0.3])
        flange = carrier.add_site(name=FLANGE_SITE, size=[0.005, 0.005, 0.005])

    tool_kind = _TOOL_KINDS[task]
    held = flange.attach_body(_load_prop(tool_kind).body(_PROP_BODIES[tool_kind]), TOOL_PREFIX, "")
    held.pos = list(tool.tool_in_flange.position)
    held.quat = list(tool.tool_in_flange.quaternion)
    held.add_site(name=TOOL_SITE, size=[0.004, 0.004, 0.004], group=4)
    for geom in held.geoms:  # like the robot's links: touch the world, not the arm
        geom.contype, geom.conaffinity = _ROBOT_CONTYPE, _ROBOT_CONAFFINITY

    for name, (x, y, z, yaw) in state.items():
        kind = _OBJECT_KINDS[task][name]
        frame = spec.worldbody.add_frame(pos=[x, y, z], quat=yaw_quaternion(yaw).tolist())
        spec.attach(_load_prop(kind), prefix=f"{name}/", frame=frame)

    if task == "coffee":
        for jar in props.COFFEE_JARS:
            spec.geom(f"{jar}/content").rgba = list(GRANULE_RGBA[jar])
        spec.worldbody.add_geom(name="reserve_shelf", type=mujoco.mjtGeom.mjGEOM_BOX,
                                size=[0.3, 0.3, 0.01], pos=[0.3, 0.0, RESERVE_SHELF_Z - 0.01],
                                rgba=[0.3, 0.3, 0.3, 1])
    names, sources = add_granules(spec, task, coffee_granules_per_jar) if granules else ([], [])
    try:
        model = spec.compile()
    except ValueError as error:
        raise SceneError(f"the {task} scene does not compile: {error}") from error
    granule_bodies = np.array([model.body(name).id for name in names], dtype=np.int64)
    damp_granule_spin(model, granule_bodies)
    return Scene(
        task=task,
        model=model,
        objects=state,
        tool=tool,
        has_robot=robot,
        granule_bodies=granule_bodies,
        granule_sources=tuple(sources),
        fixed_objects=frozenset(fixed or ()),
    )


def place_granules(scene: Scene, data: mujoco.MjData) -> None:
    """Put every granule where a run starts, at rest: vessel A's into A (at A's current pose),
    the coffee jars' on the waiting shelf.

    The robot (or the mocap flange) must already stand where the run starts; this calls
    ``mj_forward`` first to know where the containers are and again afterwards.
    """
    model = scene.model
    mujoco.mj_forward(model, data)
    for row, source in enumerate(dict.fromkeys(scene.granule_sources)):
        mask = np.array([s == source for s in scene.granule_sources])
        bodies = scene.granule_bodies[mask]
        radius = float(model.geom_size[model.body_geomadr[bodies[0]], 0])
        if source == "A":
            container = scene.tool_body
            local = cavity_lattice(props.VESSEL.inner_radius, props.VESSEL.bottom, radius,
                                   bodies.size)
            if local[-1, 2] + radius > props.VESSEL.height:
                raise SceneError(f"{bodies.size} granules of radius {radius} m overflow "
                                 f"vessel {source!r}")
            world = data.xpos[container] + rotate(data.xquat[container], local)
        else:  # a coffee jar's granules wait on the shelf, one row per jar
            column = np.arange(bodies.size)
            world = np.column_stack([0.1 + _RESERVE_PITCH * column,
                                     np.full(bodies.size, -0.1 + 0.05 * row),
                                     np.full(bodies.size, RESERVE_SHELF_Z + radius)])
        for body, position in zip(bodies, world, strict=True):
            set_granule(model, data, int(body), position, np.zeros(3))
    mujoco.mj_forward(model, data)


def set_mocap_flange(scene: Scene, data: mujoco.MjData, flange_pose: np.ndarray) -> None:
    """Move the mocap flange (scenes built with ``robot=False``) to a 7-vector pose."""
    if scene.has_robot:
        raise SceneError("this scene has the robot; its flange moves with the joints")
    mocap = scene.model.body(MOCAP_BODY).mocapid[0]
    data.mocap_pos[mocap] = flange_pose[:3]
    data.mocap_quat[mocap] = flange_pose[3:]

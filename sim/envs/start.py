"""Where an episode starts: a table sampled as the demonstrators do, that the robot can start on.

The demonstrators place the objects for a person; the RV-2A, holding the tool where it rests,
must also reach that pose and not stand inside a prop. A sampled table is kept when the
resting tool pose has an IK solution (nearest the ``home`` keyframe) and, with the arm there,
no robot or held-tool geom penetrates a prop by more than :data:`PROP_PENETRATION` or the
table by more than :data:`TABLE_PENETRATION`; otherwise the next table is drawn from the same
generator, so a seed still fixes the episode.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from sim import demonstrators
from sim.robot import grasps
from sim.robot.execution import set_configuration
from sim.robot.inverse_kinematics import UnreachableError, inverse_kinematics
from sim.robot.rv2a import HOME
from sim.world import scene as scenes

# Deepest contacts of the arm allowed at the start. The hand grasping vessel A at mid-height
# dips up to ~3.5 mm into the table top; a forearm through a vessel goes 1-3 cm deep (and
# throws the arm and the granules about at the first step), two overlapping 4 mm walls ~4 mm.
TABLE_PENETRATION = 0.005  # m
PROP_PENETRATION = 0.001  # m
TABLE_BODY = "table"  # assets/props/table.xml
# Tables tried before giving up. Before 29f9bd9 kept vessel A's grasp side clear, about half
# of the pouring tables put the forearm through a vessel; now hardly any is refused.
START_TRIES = 50
ROBOT_ROOT = "base_link"  # the RV-2A's base body; the held tool hangs below its flange
ENVIRONMENT_TYPES = {"pouring": demonstrators.PouringEnvironment,
                      "coffee": demonstrators.CoffeeEnvironment,
                      "jam": demonstrators.JamEnvironment}


@dataclass(frozen=True, eq=False)
class Start:
    """A feasible start: the table, its compiled scene and the robot's joint angles (rad)."""

    environment: demonstrators.Environment
    scene: scenes.Scene
    q: np.ndarray
    refused: int  # tables refused before this one


def robot_penetrations(model: mujoco.MjModel, data: mujoco.MjData) -> list[str]:
    """Contacts (after ``mj_forward``) where a robot or held-tool geom is deeper in a prop or
    the table than allowed, as ``"link4 in C/vessel by 0.0135 m"``."""
    root, table = model.body(ROBOT_ROOT).id, model.body(TABLE_BODY).id
    found = []
    for contact in data.contact[: data.ncon]:
        bodies = model.geom_bodyid[[contact.geom1, contact.geom2]]
        ours = model.body_rootid[bodies] == root
        if not ours.any() or ours.all():
            continue
        robot, other = bodies if ours[0] else bodies[::-1]
        allowed = TABLE_PENETRATION if other == table else PROP_PENETRATION
        if contact.dist < -allowed:
            found.append(f"{model.body(robot).name} in {model.body(other).name} by "
                         f"{-contact.dist:.4f} m")
    return found


def sample_start(task: str, build: Callable[[dict], scenes.Scene], rng: np.random.Generator,
                 environment: demonstrators.Environment | None = None) -> Start:
    """Draw tables of ``task`` from ``rng`` until one is a feasible start (module docstring).

    Parameters
    ----------
    task : str
        "pouring", "coffee" or "jam".
    build : callable(objects) -> scenes.Scene
        Composes the scene of a table's objects (the environment's granule options).
    rng : numpy.random.Generator
        The only source of randomness.
    environment : demonstrators.Environment, optional
        A given table (e.g. a demonstration's) instead of sampled ones; it must be feasible.

    Raises
    ------
    sim.robot.kinematics.UnreachableError
        When none of :data:`START_TRIES` tables (or the given one) is feasible; says why the
        last one was not.
    """
    tool = grasps.held_tool(task)
    expected = ENVIRONMENT_TYPES[task]
    if environment is not None and not isinstance(environment, expected):
        raise TypeError(f"a {task} episode starts on a {expected.__name__}; got "
                        f"{type(environment).__name__}")
    reason, given = "", environment
    for refused in range(1 if given is not None else START_TRIES):
        environment = given if given is not None else demonstrators.sample_environment(task, rng)
        try:
            q = inverse_kinematics(grasps.flange_pose_from_tool(environment.rest_pose, tool), HOME)
        except UnreachableError as error:
            reason = f"resting tool out of reach: {error}"
            continue
        scene = build(dict(environment.objects))
        data = mujoco.MjData(scene.model)
        set_configuration(scene.model, data, q)
        inside = robot_penetrations(scene.model, data)
        if not inside:
            return Start(environment, scene, q, refused)
        reason = "the arm at the resting tool stands in a prop: " + "; ".join(inside[:3])
    if given is not None:
        raise UnreachableError(f"the given {task} table is not a feasible start: {reason}")
    raise UnreachableError(f"no feasible {task} table in {START_TRIES} samples; the last: {reason}")

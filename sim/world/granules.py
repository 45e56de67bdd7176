"""The granules: free spheres of vessel A's content (pouring) and of the coffee jars' kinds.

:func:`add_granules` adds a task's granules to its scene spec (none for jam), parked in a block
under the table; :func:`damp_granule_spin` damps their rotation in the compiled model.
:func:`cavity_lattice` stacks granule centres in a round cavity without overlap and
:func:`set_granule` puts one granule at a position and velocity; ``sim.world.scene.place_granules``
uses them to put every granule where a run starts. Sizes and densities are ``sim/world/props.py``'s.
"""

from __future__ import annotations

import mujoco
import numpy as np

from sim.world import props

POURING_GRANULES = 150  # measured here: 150 spheres of 4 mm ran without leaks
# Coffee: each jar's loose content is a contact-free volume (a spoon cannot scoop 6 mm spheres
# from a layer of them: a physical trial carried 1 granule in 3 scoops); its granules wait on
# a shelf under the table until sim/task/scoring.py puts a spoonful into the bowl. Enough for the
# two scoops from one jar of coffee-making task 2, with room to spare.
COFFEE_GRANULES_PER_JAR = 15
# Granule kinds: (container, colour). Pouring has one kind, in the held vessel A.
GRANULE_RGBA = {
    "A": (0.2, 0.45, 0.9, 1.0),  # the content poured
    "C": (0.3, 0.17, 0.08, 1.0),  # coffee
    "D": (0.97, 0.97, 0.97, 1.0),  # sugar
    "E": (0.95, 0.85, 0.55, 1.0),  # creamer
}
GRANULE_SPIN_DAMPING = 1e-7  # N m s/rad: a spin decays in ~17 ms (implicitfast integrates it)
_LATTICE_GAP = 0.0008  # m between neighbouring granules when placed (no initial overlap)


def add_granules(spec: mujoco.MjSpec, task: str, per_jar: int) -> tuple[list[str], list[str]]:
    """Add the task's granules as free spheres; returns their body names and sources."""
    counts = {"pouring": {"A": POURING_GRANULES}, "jam": {}}.get(
        task, {jar: per_jar for jar in props.COFFEE_JARS})
    grain = props.GRANULE if task == "pouring" else props.COFFEE_GRANULE
    names, sources = [], []
    for source, count in counts.items():
        for index in range(count):
            name = f"granule/{source}/{index}"
            # Compiled in a compact block under the table; place_granules moves them.
            body = spec.worldbody.add_body(name=name, pos=[0.01 * (index % 20),
                                                           0.01 * (index // 20), -0.3])
            body.add_freejoint()
            body.add_geom(
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[grain.radius, 0, 0],
                density=grain.density,
                rgba=list(GRANULE_RGBA[source]),
                # Free-flowing grains (sugar, rice): with friction 0.5 a half-full vessel A
                # held nothing back until 115 degrees and then emptied at once.
                friction=[0.2, 0.005, 0.0005],
                condim=6,  # rolling friction slows spilled grains (many still roll off the table)
                solref=[0.005, 1.0],
            )
            names.append(name)
            sources.append(source)
    return names, sources


def damp_granule_spin(model: mujoco.MjModel, bodies: np.ndarray) -> None:
    """Damp the granules' rotation (not their motion). A 4 mm grain has a rotational inertia
    of ~2e-9 kg m^2; its rolling-friction rows are then so ill-conditioned that 10 CG
    iterations let grains held still in vessel A spin up and fly out (up to 15 % of them,
    tests/test_envs_pouring.py). A free joint's damping applies to all six dofs, so it is set
    on the three rotational ones of the compiled model."""
    for body in bodies:
        dof = model.jnt_dofadr[model.body_jntadr[body]]
        model.dof_damping[dof + 3 : dof + 6] = GRANULE_SPIN_DAMPING


def cavity_lattice(
    inner_radius: float, floor: float, granule_radius: float, count: int
) -> np.ndarray:
    """Centres for ``count`` granules stacked in a round cavity, in the container's frame.

    Parameters
    ----------
    inner_radius, floor, granule_radius : float
        Cavity radius, height of its floor above the container's origin, granule radius (m).
    count : int
        Number of centres.

    Returns
    -------
    np.ndarray, shape (count, 3)
        Staggered square layers from the floor up, no two closer than ``2 granule_radius``.
    """
    pitch = 2.0 * granule_radius + _LATTICE_GAP
    limit = inner_radius - granule_radius - _LATTICE_GAP
    steps = np.arange(-int(limit / pitch) - 1, int(limit / pitch) + 2) * pitch
    points: list[np.ndarray] = []
    layer = 0
    while len(points) < count:
        shift = 0.5 * pitch * (layer % 2)
        gx, gy = np.meshgrid(steps + shift, steps + shift)
        inside = np.hypot(gx, gy) <= limit
        z = floor + granule_radius + _LATTICE_GAP + layer * pitch
        points.extend(np.column_stack([gx[inside], gy[inside], np.full(inside.sum(), z)]))
        layer += 1
    return np.array(points[:count])


def set_granule(model: mujoco.MjModel, data: mujoco.MjData, body: int, position: np.ndarray,
                velocity: np.ndarray) -> None:
    """Put a granule's free body at ``position`` (3,) m moving at ``velocity`` (3,) m/s."""
    joint = model.body_jntadr[body]
    address, dof = model.jnt_qposadr[joint], model.jnt_dofadr[joint]
    data.qpos[address : address + 3] = position
    data.qpos[address + 3 : address + 7] = (1.0, 0.0, 0.0, 0.0)
    data.qvel[dof : dof + 3] = velocity
    data.qvel[dof + 3 : dof + 6] = 0.0

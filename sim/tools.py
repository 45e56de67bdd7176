"""Geometry contract of the held tools and the tabletop props.

Every dimension the scenes, the demonstrators and the scoring share lives here, in metres,
with where it comes from. The dissertation (chapter 4) names the objects but gives no
dimensions; the values below are the team's starting contract (shared conventions) and,
where that is silent, assumptions marked as such.

Frames
------
World: +z up, table top the plane z = 0, the RV-2A base at the origin facing +x.
An object pose ``(x, y, z, yaw)`` is the centre of the object's bottom face and its yaw.

Held tools (the pose in a demonstration is the pose of this frame):

- vessel A: origin at the centre of its bottom, +z along its axis towards the opening,
  +x the direction it pours to (the rim point on +x is the lip). Pouring tilts +z towards
  +x, a positive rotation about the tool's +y.
- spoon: origin at the bowl centre, +x along the handle from the bowl to the handle end,
  +z normal to the bowl's opening.
- knife: origin at the centre of the blade, +x along the blade towards the handle,
  +z normal to the flat of the blade.

Grasp offsets
-------------
``tool_in_flange`` is the pose of the tool frame in the RV-2A flange frame (flange site,
its +z out of the flange). The robot holds the tool rigidly, so
``flange_pose = tool_pose * inverse(tool_in_flange)`` (:func:`flange_pose_from_tool`).

- Vessel A is held from the side at mid-height with the flange axis along the vessel's
  +y: the pour axis is the flange axis, so a pour is a rotation of joint 6 alone. With the
  arm reaching forward (flange +z along world +x) the vessel pours towards world -y.
- Spoon and knife are held near the end of the handle; the flange axis runs along the
  handle towards the working end (tool -x), bent down through the flat by the tool's
  handle bend (knife 10 degrees, spoon 0), the tool's +z near the flange's +x.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Gripper: the RV-2A of the dissertation carries a two-finger hand; its size is not given.
GRIPPER_DEPTH = 0.06  # m, flange face to the grasp point between the fingertips (assumption)

_SQRT_HALF = float(np.sqrt(0.5))


def quaternion_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a ⊗ b`` of (w, x, y, z) quaternions, shapes (..., 4) -> (..., 4)."""
    aw, ax, ay, az = np.moveaxis(np.asarray(a, dtype=np.float64), -1, 0)
    bw, bx, by, bz = np.moveaxis(np.asarray(b, dtype=np.float64), -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


def rotate(quaternion: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """Rotate ``vector`` (..., 3) by unit ``quaternion`` (..., 4); returns (..., 3)."""
    q = np.asarray(quaternion, dtype=np.float64)
    v = np.asarray(vector, dtype=np.float64)
    w, u = q[..., :1], q[..., 1:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pose product ``a * b`` of 7-vector poses, shapes (..., 7) -> (..., 7)."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    position = a[..., :3] + rotate(a[..., 3:], b[..., :3])
    return np.concatenate([position, quaternion_multiply(a[..., 3:], b[..., 3:])], axis=-1)


def invert(pose: np.ndarray) -> np.ndarray:
    """Inverse of 7-vector poses, shape (..., 7) -> (..., 7)."""
    pose = np.asarray(pose, dtype=np.float64)
    conjugate = pose[..., 3:] * np.array([1.0, -1.0, -1.0, -1.0])
    return np.concatenate([-rotate(conjugate, pose[..., :3]), conjugate], axis=-1)


@dataclass(frozen=True)
class Pose:
    """A rigid transform: position (m) and unit quaternion ``(w, x, y, z)``."""

    position: tuple[float, float, float]
    quaternion: tuple[float, float, float, float]

    def as_array(self) -> np.ndarray:
        """The pose as a 7-vector ``x, y, z, qw, qx, qy, qz``, shape (7,)."""
        return np.array(self.position + self.quaternion, dtype=np.float64)


@dataclass(frozen=True)
class Vessel:
    """A round cup, hollow: a cylinder bottom and a ring of box walls.

    Attributes
    ----------
    outer_radius, height, wall, bottom : float
        Metres. ``height`` from the bottom face to the rim; ``wall`` the wall thickness;
        ``bottom`` the thickness of the base plate.
    wall_segments : int
        Number of box walls approximating the round wall (MuJoCo collides meshes by their
        convex hull, so a hollow cup is built from primitives; shared/DESIGN.md).
    """

    outer_radius: float = 0.035  # m, shared conventions
    height: float = 0.09  # m, shared conventions
    wall: float = 0.004  # m, shared conventions
    bottom: float = 0.004  # m, assumption: as thick as the wall
    wall_segments: int = 8  # shared/DESIGN.md: 8 box walls suffice for 4 mm granules
    mass: float = 0.08  # kg, assumption: a light plastic cup

    @property
    def inner_radius(self) -> float:
        """Radius of the cavity, m."""
        return self.outer_radius - self.wall


@dataclass(frozen=True)
class Jar:
    """A round jar standing on the table: the coffee jars C, D, E and the jam jar.

    Jars are open at the top (no lid in the tasks). Hollow like the vessels.
    """

    radius: float = 0.04  # m, shared conventions
    height: float = 0.08  # m, shared conventions
    wall: float = 0.004  # m, assumption: as the vessels
    bottom: float = 0.004  # m, assumption
    wall_segments: int = 12  # more walls than a cup: the wider opening holds 4 mm granules
    mass: float = 0.3  # kg, assumption: glass; heavy so a touching spoon does not tip it

    @property
    def inner_radius(self) -> float:
        """Radius of the cavity, m."""
        return self.radius - self.wall


@dataclass(frozen=True)
class Spoon:
    """A coffee spoon: a shallow round bowl at one end of a straight flat handle."""

    length: float = 0.16  # m, overall, shared conventions
    bowl_radius: float = 0.018  # m, shared conventions
    bowl_depth: float = 0.008  # m, assumption: a teaspoon's bowl
    handle_width: float = 0.01  # m, assumption
    handle_thickness: float = 0.003  # m, assumption

    @property
    def handle_length(self) -> float:
        """From the bowl's rim to the handle end, m."""
        return self.length - 2.0 * self.bowl_radius

    @property
    def handle_end(self) -> float:
        """Distance from the bowl centre (tool origin) to the handle end along +x, m."""
        return self.length - self.bowl_radius


@dataclass(frozen=True)
class Knife:
    """A table knife: a flat rectangular blade and a round handle in line."""

    blade_length: float = 0.10  # m, shared conventions
    blade_width: float = 0.02  # m, shared conventions
    blade_thickness: float = 0.002  # m, assumption
    handle_length: float = 0.10  # m, shared conventions
    handle_radius: float = 0.008  # m, assumption

    @property
    def handle_end(self) -> float:
        """Distance from the blade centre (tool origin) to the handle end along +x, m."""
        return 0.5 * self.blade_length + self.handle_length


@dataclass(frozen=True)
class Toast:
    """A slice of toast lying flat; its yaw matters (square, the edges are the x/y axes)."""

    size_x: float = 0.10  # m, shared conventions
    size_y: float = 0.10  # m, shared conventions
    thickness: float = 0.012  # m, shared conventions


@dataclass(frozen=True)
class Table:
    """The table: a box whose top face is the plane z = 0, centred in front of the robot."""

    size_x: float = 1.0  # m, assumption: reaches past the 0.621 m reach (Table 4.2)
    size_y: float = 1.4  # m, assumption
    thickness: float = 0.04  # m, assumption
    centre_x: float = 0.3  # m, assumption: the robot stands near the back edge


@dataclass(frozen=True)
class Granule:
    """One grain of the granular content (pouring water stand-in, coffee, sugar, milk)."""

    radius: float = 0.004  # m, shared/DESIGN.md (150 spheres of 4 mm ran without leaks)
    density: float = 1000.0  # kg/m^3, assumption: light grains, ~0.27 g each


@dataclass(frozen=True)
class HeldTool:
    """A tool the robot holds for a whole task and where the flange holds it.

    Attributes
    ----------
    name : str
        Body name of the tool in the scenes (not an object of the demonstrations).
    geometry : Vessel | Spoon | Knife
        Its dimensions.
    tool_in_flange : Pose
        Pose of the tool frame in the flange frame.
    """

    name: str
    geometry: Vessel | Spoon | Knife
    tool_in_flange: Pose


VESSEL = Vessel()
JAR = Jar()
SPOON = Spoon()
KNIFE = Knife()
TOAST = Toast()
TABLE = Table()
GRANULE = Granule()
# Coffee, sugar and creamer grains: smaller than the pouring granules so that the spoon's
# 18 mm bowl holds several (assumption; real grains are far smaller than any we can simulate).
COFFEE_GRANULE = Granule(radius=0.003)

# Vessel A from the side, at mid-height. Tool axes in flange axes: tool x = flange y,
# tool y = flange z, tool z = flange x, the 120-degree turn about (1, 1, 1).
# The vessel's bottom centre lies half a height down the vessel axis (flange -x) from the
# grasp point, and the grasp point lies GRIPPER_DEPTH + radius out along the flange axis.
VESSEL_A = HeldTool(
    name="vessel_A",
    geometry=VESSEL,
    tool_in_flange=Pose(
        position=(-0.5 * VESSEL.height, 0.0, GRIPPER_DEPTH + VESSEL.outer_radius),
        quaternion=(0.5, 0.5, 0.5, 0.5),
    ),
)

# Spoon and knife: held 2 cm from the handle end (assumption), the handle leaving the
# fingers at a bend to the flange axis, downwards from the wrist. The knife's 10 degrees keep
# the wrist (link 5) off the table while the blade lies flat on the toast (in line, it struck
# the table in every jam demonstration); 20 degrees and more drove the wrist through its
# singularity during the dip (joint 4 flips). The spoon is held in line: its demonstrations
# never bring the bowl flat near the table, and a bend only raised its joint speeds.
_HANDLE_GRIP = 0.02  # m, from the handle end to the middle of the fingertips (assumption)
KNIFE_HANDLE_BEND = float(np.radians(10.0))  # rad, knife handle against the flange axis
SPOON_HANDLE_BEND = 0.0  # rad, spoon handle in line with the flange axis


def _handle_grasp(grip_x: float, grip_z: float, bend: float) -> Pose:
    """Grasp offset of a handled tool held at ``(grip_x, 0, grip_z)`` of its tool frame.

    The flange axis, in tool axes, is ``(-cos bend, 0, -sin bend)``: towards the working end
    and down through the tool's flat. Tool axes in flange axes are a turn of
    ``pi/2 + bend`` about the flange's y axis (tool z = flange x when ``bend`` is 0).
    """
    turn = 0.5 * np.pi + bend
    quaternion = (float(np.cos(turn / 2)), 0.0, float(np.sin(turn / 2)), 0.0)
    axis_in_tool = np.array([-np.cos(bend), 0.0, -np.sin(bend)])
    flange_in_tool = np.array([grip_x, 0.0, grip_z]) - GRIPPER_DEPTH * axis_in_tool
    position = -rotate(np.array(quaternion), flange_in_tool)
    return Pose(tuple(float(v) for v in position), quaternion)  # type: ignore[arg-type]


SPOON_HANDLE_Z = 0.004  # m, handle mid-plane above the bowl centre (assets/props/spoon.xml)
KNIFE_HANDLE_Z = KNIFE.handle_radius - 0.5 * KNIFE.blade_thickness  # m, handle axis height
SPOON_TOOL = HeldTool(
    name="spoon",
    geometry=SPOON,
    tool_in_flange=_handle_grasp(SPOON.handle_end - _HANDLE_GRIP, SPOON_HANDLE_Z,
                                  SPOON_HANDLE_BEND),
)
KNIFE_TOOL = HeldTool(
    name="knife",
    geometry=KNIFE,
    tool_in_flange=_handle_grasp(KNIFE.handle_end - _HANDLE_GRIP, KNIFE_HANDLE_Z,
                                  KNIFE_HANDLE_BEND),
)

TASKS = ("pouring", "coffee", "jam")
HELD_TOOLS = {"pouring": VESSEL_A, "coffee": SPOON_TOOL, "jam": KNIFE_TOOL}
# Objects named in the demonstrations of each task (shared conventions).
TASK_OBJECTS = {
    "pouring": ("B", "C", "D", "E"),
    "coffee": ("B",),
    "jam": ("jar", "toast"),
}
# Top of the loose content of a coffee jar (assets/props/coffee_jar.xml, a contact-free
# volume): 15 mm below the rim, where the demonstrator dips the spoon's bowl (18-28 mm below
# the rim, sim/demonstrators/coffee.py).
COFFEE_JAR_FILL = 0.065  # m above the jar's bottom face
COFFEE_JARS = ("C", "D", "E")  # fixed places in sim/layout.py, the background object


def held_tool(task: str) -> HeldTool:
    """The tool the robot holds in ``task`` ("pouring", "coffee" or "jam")."""
    try:
        return HELD_TOOLS[task]
    except KeyError:
        raise ValueError(f"unknown task {task!r}; the tasks are {', '.join(TASKS)}") from None


def flange_pose_from_tool(tool_poses: np.ndarray, tool: HeldTool) -> np.ndarray:
    """Flange poses that put the held tool at ``tool_poses``, shapes (..., 7) -> (..., 7)."""
    return compose(tool_poses, invert(tool.tool_in_flange.as_array()))


def tool_pose_from_flange(flange_poses: np.ndarray, tool: HeldTool) -> np.ndarray:
    """Tool poses for the flange at ``flange_poses``, shapes (..., 7) -> (..., 7)."""
    return compose(flange_poses, tool.tool_in_flange.as_array())

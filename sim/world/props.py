"""Dimensions of the tabletop props and the held tools' bodies: what the scenes, the
demonstrators and the scoring share about the objects.

Metres throughout, each with where it comes from. The dissertation (chapter 4) names the
objects but gives no dimensions; the values below are the team's starting contract (shared
conventions) and, where that is silent, assumptions marked as such. How the robot holds a tool
is apart, in :mod:`sim.robot.grasps`.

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
"""

from __future__ import annotations

from dataclasses import dataclass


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
        convex hull, so a hollow cup is built from primitives; measured here).
    """

    outer_radius: float = 0.035  # m, shared conventions
    height: float = 0.09  # m, shared conventions
    wall: float = 0.004  # m, shared conventions
    bottom: float = 0.004  # m, assumption: as thick as the wall
    wall_segments: int = 8  # measured here: 8 box walls suffice for 4 mm granules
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

    radius: float = 0.004  # m, measured here (150 spheres of 4 mm ran without leaks)
    density: float = 1000.0  # kg/m^3, assumption: light grains, ~0.27 g each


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

SPOON_HANDLE_Z = 0.004  # m, handle mid-plane above the bowl centre (assets/props/spoon.xml)
KNIFE_HANDLE_Z = KNIFE.handle_radius - 0.5 * KNIFE.blade_thickness  # m, handle axis height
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
COFFEE_JARS = ("C", "D", "E")  # fixed places in sim/world/layout.py, the background object



"""Where things stand on the table: regions for random placements and the fixed jar places.

Every region was chosen from IK maps of the RV-2A (``sim.robot.kinematics.reachable``) holding each
task's tool with the grasp of ``sim/robot/grasps.py`` in the orientations its demonstrator uses;
``tests/test_layout.py`` and the demonstrator tests check the tool poses over them. Positions
are metres in the world frame (robot base at the origin, facing +x, table top z = 0).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sim.world.props import JAR, TOAST, VESSEL

_PLACEMENT_TRIES = 200  # fresh starts of the sequential placement before giving up
_CANDIDATES_PER_OBJECT = 50  # candidate points per object and start


@dataclass(frozen=True)
class Rectangle:
    """An axis-aligned area of the table top, metres."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    def __post_init__(self) -> None:
        if not (self.x_min < self.x_max and self.y_min < self.y_max):
            raise ValueError(f"empty rectangle {self}")

    @property
    def centre(self) -> tuple[float, float]:
        """Centre ``(x, y)``, m."""
        return 0.5 * (self.x_min + self.x_max), 0.5 * (self.y_min + self.y_max)

    def contains(self, xy: np.ndarray) -> np.ndarray:
        """Whether points lie inside, shape (..., 2) -> (...)."""
        xy = np.asarray(xy, dtype=np.float64)
        return ((xy[..., 0] >= self.x_min) & (xy[..., 0] <= self.x_max)
                & (xy[..., 1] >= self.y_min) & (xy[..., 1] <= self.y_max))

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        """A uniformly random point ``(x, y)``, shape (2,)."""
        return np.array([rng.uniform(self.x_min, self.x_max), rng.uniform(self.y_min, self.y_max)])


# Pouring (section 4.2: five vessels placed at random on the table). Vessel A pours towards
# world -x (its lip towards the robot), the direction whose IK map is widest; it stands
# 0.07 m beyond a target in +x while it pours, still inside the RV-2A's reach.
POURING_REGION = Rectangle(0.25, 0.39, -0.31, 0.13)
# Vessel A's own place: 5 cm further out, where it stands nearer the spots it pours
# from (0.1 m beyond each target in +x).
VESSEL_A_REGION = Rectangle(0.30, 0.42, -0.29, 0.08)
# Centre distance between vessels: two outer radii plus a hand's gap (assumption).
POURING_SEPARATION = 2 * VESSEL.outer_radius + 0.03  # m

# Coffee (section 4.3): spoon A and cup B at random in a 0.21 m x 0.21 m area; jars C, D, E
# at places that never change.
COFFEE_AREA = Rectangle(0.43, 0.64, -0.08, 0.13)  # m, 0.21 x 0.21 (section 4.3)
COFFEE_JAR_PLACES: dict[str, tuple[float, float, float, float]] = {
    "C": (0.48, 0.25, 0.0, 0.0),
    "D": (0.58, 0.25, 0.0, 0.0),
    "E": (0.53, 0.335, 0.0, 0.0),
}
# Bowl of the resting spoon to cup B: clear of the cup and of its own handle (assumption).
COFFEE_SEPARATION = VESSEL.outer_radius + 0.05  # m

# Fruit jam (section 4.4): knife, jar and toast at varied places; the toast's yaw varies by
# up to 20 degrees either way. Spreading with the blade flat, the knife held at its handle's
# end (sim/world/props.py) puts the RV-2A's wrist low and close to the base: the IK maps leave only
# a small area for the toast; the jar and the resting knife have a larger one.
JAM_TOAST_REGION = Rectangle(0.29, 0.37, -0.06, 0.06)
JAM_REGION = Rectangle(0.44, 0.54, -0.10, 0.26)  # the resting knife
# The jar: dipping the knife steeply into it bends the RV-2A's wrist nearly straight (J5
# within 15 degrees of 0, a singularity) beyond y = 0.12 m.
JAM_JAR_REGION = Rectangle(0.44, 0.56, -0.12, 0.10)
JAM_TOAST_YAW = float(np.radians(20.0))  # rad, largest |yaw| of the toast (assumption)
# Centre distances: jar to toast clear of both with a gap; knife blade clear of both.
JAM_JAR_TOAST_SEPARATION = JAR.radius + np.hypot(TOAST.size_x, TOAST.size_y) / 2 + 0.02  # m
JAM_KNIFE_SEPARATION = 0.11  # m, resting blade centre to jar or toast centre (assumption)


def segment_distance(point: np.ndarray, start: np.ndarray, end: np.ndarray) -> float:
    """Distance (m) from ``point`` to the segment ``start``-``end`` (all (x, y), m): how
    close a lying handle comes to something standing on the table."""
    point, start, end = (np.asarray(v, dtype=np.float64) for v in (point, start, end))
    span = end - start
    along = np.clip(np.dot(point - start, span) / max(float(np.dot(span, span)), 1e-18), 0, 1)
    return float(np.linalg.norm(point - (start + along * span)))


def sample_separated(region: Rectangle | Sequence[Rectangle], count: int,
                     separation: float | list[list[float]],
                     rng: np.random.Generator) -> np.ndarray:
    """``count`` random points, pairwise at least ``separation`` apart.

    Parameters
    ----------
    region : Rectangle, or a sequence of ``count`` of them
        Where the points lie: one region for all, or one per point.
    count : int
    separation : float or (count, count) nested list
        Minimum centre distance in m, one for all pairs or one per pair.
    rng : numpy.random.Generator

    Returns
    -------
    numpy.ndarray, shape (count, 2)

    Raises
    ------
    ValueError
        When no such layout turns up in many tries (the region is too small).
    """
    limits = np.broadcast_to(np.asarray(separation, dtype=np.float64), (count, count))
    regions = [region] * count if isinstance(region, Rectangle) else list(region)
    if len(regions) != count:
        raise ValueError(f"{len(regions)} regions for {count} objects")
    low = np.array([[r.x_min, r.y_min] for r in regions])
    high = np.array([[r.x_max, r.y_max] for r in regions])
    for _ in range(_PLACEMENT_TRIES):
        points = np.empty((count, 2))
        for placed in range(count):
            candidates = rng.uniform(low[placed], high[placed], size=(_CANDIDATES_PER_OBJECT, 2))
            gaps = np.linalg.norm(candidates[:, None, :] - points[None, :placed], axis=-1)
            fits = np.flatnonzero((gaps >= limits[placed, :placed]).all(axis=1))
            if fits.size == 0:
                break
            points[placed] = candidates[fits[0]]
        else:
            return points
    raise ValueError(f"could not place {count} objects {separation} m apart in {region} in "
                     f"{_PLACEMENT_TRIES} tries: the region is too small for them")


def placement_region(task: str, name: str) -> Rectangle:
    """The region where object ``name`` of ``task`` is placed at random.

    Moving an object to a new random place (a new environment) should draw from here: the
    toast has a region of its own, apart from the jar's (and its yaw stays within
    ``JAM_TOAST_YAW``).
    """
    regions = {("pouring", vessel): POURING_REGION for vessel in ("B", "C", "D", "E")}
    regions |= {("coffee", "B"): COFFEE_AREA, ("jam", "jar"): JAM_JAR_REGION,
                ("jam", "toast"): JAM_TOAST_REGION}
    try:
        return regions[task, name]
    except KeyError:
        known = ", ".join(f"{t}:{n}" for t, n in regions)
        raise ValueError(f"no placement region for object {name!r} of task {task!r}; there are "
                         f"{known}") from None

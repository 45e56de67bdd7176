"""A magnetic tracker's static metal field: where it moves and how it turns what it measures.

An electromagnetic tracker (the dissertation's Polhemus FASTRAK, Table 4.1) measures the
field of its transmitter; metal nearby (a table frame, the robot) bends that field, and the
tracker then reports a sensor a little away from where it is and a little turned. The error
is *static* (the metal does not move: the same place reads the same error every time),
*smooth* over tens of centimetres, and it acts on positions and orientations together
(Nixon, McCallum, Fright & Price, "The effects of metals and interfering fields on
electromagnetic trackers", Presence 7(2):204-218, 1998). It acts on every sensor: the held
tool and each object a lab measures with its own sensor (section 4.2 measured the vessels
with the same tracker).

How large it is in a lab (the limits of a *realistic* field here):

* Day, Dumas & Murdoch, "Evaluation of a long-range transmitter system for magnetic tracking
  of body segments", J. Biomech. 31:957-961, 1998: errors under 2 % of the measured distance
  within about 60-70 cm of the transmitter; a tracker must be calibrated in each new place.
* Day, Murdoch & Dumas, "Calibration of position and angular data from a magnetic tracking
  device", J. Biomech. 33:1039-1045, 2000: in a 1.6 x 0.8 x 1.4 m volume, after calibration,
  under 1.2 cm up to 1.2 m from the standard transmitter (1.8 cm up to 1.8 m for the
  long-range one, which section 4.1 used), up to 5 cm only beyond.

So a realistic field over a table is at most about REALISTIC_RMS (1 cm RMS per axis), and its
*gradient* (how much it stretches space, about 2 pi RMS / wavelength for a smooth field) at
most REALISTIC_GRADIENT (0.05: 2 % of the distance is a gradient of 0.02, a field of 1 cm
that changes over a 1.2 m volume one of 0.05). What hurts the method is the gradient, not
the RMS: between a vessel and the tool 0.1-0.2 m from it the field moves the one against the
other by the gradient times that lever arm. The ``stress`` field (STRESS_RMS at
STRESS_WAVELENGTH, gradient 0.30, the lab people's field of versions 2 and 3) is beyond any
calibrated tracker: kept to show where the method breaks (``experiments robustness``).

Model: per axis a sum of three plane waves of one wavelength (fixed directions and phases:
one lab, one field), scaled to ``rms`` per axis over space; the orientation is turned by the
field's local rotation, half the curl of the displacement (the rotation a smooth deformation
of space carries; assumption: Nixon et al. measured both errors together, not their ratio).
A lab that *maps* its field (``Field.mapped``) inverts it on every recording, tool and
objects, before anything learns from them (``sim.demonstrators.tracker.corrected``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from sim.poses import exp_map, quaternion_multiply

REALISTIC_RMS = 0.01  # m per axis: Day et al. 2000, under 1.2 cm after calibration
REALISTIC_GRADIENT = 0.05  # 2 pi RMS / wavelength: Day et al. 1998 (2 %) and 2000 (see above)
STRESS_RMS = 0.029  # m per axis: the lab field of versions 2-3 (calibrated Table 4.4 then)
STRESS_WAVELENGTH = 0.6  # m: gradient 2 pi 0.029 / 0.6 = 0.30
INVERSE_TOLERANCE = 1e-7  # m: the inversion iterates until no position moves more than this
INVERSE_MAX_ITERATIONS = 200  # a field whose gradient nears 1 cannot be inverted this way

# The plane waves: (unit wave direction, phase in rad) per axis, three waves per axis; the
# values are arbitrary but fixed (one lab, one field; the field of versions 2-3).
_WAVES = tuple(
    tuple((np.array(direction, dtype=np.float64) / np.linalg.norm(direction), phase)
          for direction, phase in axis)
    for axis in (
        (((1.0, 0.3, 0.2), 0.4), ((-0.4, 1.0, 0.1), 2.1), ((0.6, -0.7, 0.5), 4.0)),
        (((0.2, 1.0, -0.3), 1.3), ((1.0, -0.5, 0.2), 5.2), ((-0.7, -0.6, 0.4), 3.1)),
        (((0.8, 0.8, 0.3), 0.9), ((-1.0, 0.2, 0.4), 2.7), ((0.3, -1.0, -0.2), 5.9)),
    ))


@dataclass(frozen=True)
class Field:
    """A static metal field of a tracker: ``rms`` (m per axis over space; 0: no field),
    ``wavelength`` (m) and whether the lab ``mapped`` it (and corrects every recording)."""

    rms: float = 0.0
    wavelength: float = 1.0
    mapped: bool = False

    def __post_init__(self) -> None:
        if not (np.isfinite(self.rms) and self.rms >= 0.0):
            raise ValueError(f"a field's RMS must be finite and >= 0 m; got {self.rms}")
        if not (np.isfinite(self.wavelength) and self.wavelength > 0.0):
            raise ValueError(f"a field's wavelength must be > 0 m; got {self.wavelength}")

    @property
    def present(self) -> bool:
        """Whether there is a field at all."""
        return self.rms > 0.0

    @property
    def gradient(self) -> float:
        """How much the field stretches space: 2 pi RMS / wavelength (dimensionless)."""
        return 2.0 * np.pi * self.rms / self.wavelength

    @property
    def realistic(self) -> bool:
        """Within a calibrated tracker's figures (REALISTIC_RMS and REALISTIC_GRADIENT)."""
        return self.rms <= REALISTIC_RMS + 1e-12 and self.gradient <= REALISTIC_GRADIENT + 1e-12


NO_FIELD = Field()
STRESS = Field(STRESS_RMS, STRESS_WAVELENGTH)


def _phases(positions: np.ndarray, field: Field) -> tuple[float, np.ndarray, np.ndarray]:
    """Wave number (rad/m), and per axis and wave the phase (L, 3, 3) and direction (3, 3, 3)."""
    number = 2.0 * np.pi / field.wavelength
    directions = np.array([[d for d, _ in axis] for axis in _WAVES])  # (axis, wave, 3)
    offsets = np.array([[p for _, p in axis] for axis in _WAVES])  # (axis, wave)
    phase = number * np.einsum("lc,awc->law", positions, directions) + offsets
    return number, phase, directions


def _scale(field: Field) -> float:
    return field.rms * np.sqrt(2.0 / len(_WAVES[0]))


def displacement(positions: np.ndarray, field: Field) -> np.ndarray:
    """Where the field moves a sensor at ``positions``: (L, 3) -> (L, 3) m."""
    positions = np.asarray(positions, dtype=np.float64)
    if not field.present:
        return np.zeros_like(positions)
    _, phase, _ = _phases(positions, field)
    return np.sin(phase).sum(axis=2) * _scale(field)


def jacobian(positions: np.ndarray, field: Field) -> np.ndarray:
    """The field's gradient d displacement_a / d x_b at ``positions``: (L, 3) -> (L, 3, 3)."""
    positions = np.asarray(positions, dtype=np.float64)
    if not field.present:
        return np.zeros((len(positions), 3, 3))
    number, phase, directions = _phases(positions, field)
    return np.einsum("law,awb->lab", np.cos(phase), directions) * number * _scale(field)


def rotation(positions: np.ndarray, field: Field) -> np.ndarray:
    """How the field turns a sensor at ``positions``: its local rotation, half the curl of
    the displacement, as rotation vectors (L, 3) -> (L, 3) rad."""
    grad = jacobian(positions, field)
    curl = np.stack([grad[:, 2, 1] - grad[:, 1, 2], grad[:, 0, 2] - grad[:, 2, 0],
                     grad[:, 1, 0] - grad[:, 0, 1]], axis=1)
    return 0.5 * curl


def distort(poses: np.ndarray, field: Field) -> np.ndarray:
    """Poses (L, 7) as the tracker reads them in ``field``: each position moved by the field
    and each orientation turned by it, both taken where the sensor is. A copy."""
    poses = np.array(poses, dtype=np.float64)
    if not field.present:
        return poses
    where = poses[:, :3].copy()
    poses[:, :3] += displacement(where, field)
    turned = quaternion_multiply(exp_map(rotation(where, field)), poses[:, 3:])
    poses[:, 3:] = turned / np.linalg.norm(turned, axis=1, keepdims=True)
    return poses


def _invert_positions(recorded: np.ndarray, field: Field) -> np.ndarray:
    world = recorded.copy()
    for _ in range(INVERSE_MAX_ITERATIONS):
        step = recorded - displacement(world, field)
        moved = float(np.abs(step - world).max(initial=0.0))
        world = step
        if moved <= INVERSE_TOLERANCE:
            return world
    raise ValueError(f"the tracker field ({field.rms} m RMS, wavelength {field.wavelength} m, "
                     f"gradient {field.gradient:.2f}) cannot be inverted by fixed-point "
                     f"iteration: it is too strong for its wavelength")


def undistort(poses: np.ndarray, field: Field) -> np.ndarray:
    """The world poses (L, 7) a tracker in ``field`` read as ``poses``: the inverse of
    :func:`distort` (positions by fixed-point iteration to INVERSE_TOLERANCE, then the
    field's turn taken off each orientation). A copy; unchanged without a field."""
    poses = np.array(poses, dtype=np.float64)
    if not field.present:
        return poses
    world = _invert_positions(poses[:, :3], field)
    turned = quaternion_multiply(exp_map(-rotation(world, field)), poses[:, 3:])
    poses[:, :3] = world
    poses[:, 3:] = turned / np.linalg.norm(turned, axis=1, keepdims=True)
    return poses


ObjectPoses = dict[str, tuple[float, float, float, float]]


def distort_objects(objects: Mapping[str, Sequence[float]], field: Field) -> ObjectPoses:
    """Object poses (x, y, z, yaw) as their sensors read them in ``field``: x and y moved by
    the field, yaw turned by its rotation about z; z stays (an object stands on the table,
    whose height a lab knows)."""
    return _objects(objects, field, forward=True)


def undistort_objects(objects: Mapping[str, Sequence[float]], field: Field) -> ObjectPoses:
    """The inverse of :func:`distort_objects`: where the objects read as ``objects`` stand."""
    return _objects(objects, field, forward=False)


def _objects(objects: Mapping[str, Sequence[float]], field: Field, forward: bool
             ) -> ObjectPoses:
    names = list(objects)
    if not field.present or not names:
        return {name: tuple(float(v) for v in objects[name]) for name in names}
    poses = np.array([objects[name] for name in names], dtype=np.float64)
    where = poses[:, :3].copy()
    if forward:
        moved = where + displacement(where, field)
        turn = rotation(where, field)[:, 2]
    else:
        moved = where.copy()
        for _ in range(INVERSE_MAX_ITERATIONS):  # x, y only: z is the table's
            step = where[:, :2] - displacement(moved, field)[:, :2]
            change = float(np.abs(step - moved[:, :2]).max(initial=0.0))
            moved[:, :2] = step
            if change <= INVERSE_TOLERANCE:
                break
        else:
            raise ValueError(f"the tracker field ({field.rms} m RMS, wavelength "
                             f"{field.wavelength} m) cannot be inverted at the objects")
        turn = -rotation(moved, field)[:, 2]
    out = poses.copy()
    out[:, :2] = moved[:, :2]
    out[:, 3] = poses[:, 3] + turn
    return {name: tuple(float(v) for v in row) for name, row in zip(names, out, strict=True)}

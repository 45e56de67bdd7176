"""Checks of what a user hands the ToolHandling environments: constructor arguments, the
``options`` of ``reset`` and a given table. Each refusal is one line naming the argument or
the object (a TypeError for a wrong type, a ValueError for a wrong value).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

import numpy as np

from sim.envs.actions import ACTION_TYPES
from sim.world import layout

CAMERAS = ("overview", "front", "top")  # the videos' free camera (sim.world.render), the lab's
# Commands per environment step: 1 (141 Hz) to 141 (1 Hz); beyond, a step would outlast a second
MAX_FRAME_SKIP = 141
OBSERVATION_DTYPES = ("float64", "float32")
MIN_IMAGE_SIDE = 16  # px, sim.world.render.FrameRecorder's smallest frame
# pixels: sim.world.render grows the offscreen buffer of its render-time model copy to any
# frame size; past 4096 (a 4K frame) a size is taken for a typo rather than a wish.
MAX_WIDTH, MAX_HEIGHT = 4096, 4096
RESET_OPTIONS = ("environment",)  # the keys reset(options=...) knows
# A given table may stand this far outside the region its objects are sampled from (as far
# as sim.task.replay.move_targets moves targets for a new environment); farther is a typo,
# a unit slip or another frame, and the observation would leave its space.
PLACEMENT_MARGIN = 0.10  # m
TABLE_TOP_TOLERANCE = 0.05  # m, largest |z| of an object standing on the table top
_REST_REGIONS = {"pouring": ("vessel A's place", layout.VESSEL_A_REGION),
                 "coffee": ("the resting spoon", layout.COFFEE_AREA),
                 "jam": ("the resting knife", layout.JAM_REGION)}


def real(name: str, value: Any) -> float:
    """``value`` as a finite float; TypeError unless a real number (not a bool), ValueError
    unless finite."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number; got {type(value).__name__} {value!r}")
    if not math.isfinite(float(value)):
        raise ValueError(f"{name} must be finite; got {value!r}")
    return float(value)


def flag(name: str, value: Any) -> bool:
    """``value`` as a bool; TypeError unless it is one."""
    if not isinstance(value, bool | np.bool_):
        raise TypeError(f"{name} must be True or False; got {type(value).__name__} {value!r}")
    return bool(value)


def pixels(name: str, value: Any, most: int) -> int:
    """A frame size in pixels from 1 to ``most``."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an int (pixels); got {type(value).__name__} {value!r}")
    if not 1 <= int(value) <= most:
        raise ValueError(f"{name} must be from 1 to {most} pixels; got {value}")
    return int(value)


def check_frame_skip(value: Any) -> int:
    """Commands per step, an int from 1 to :data:`MAX_FRAME_SKIP`."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise TypeError(f"frame_skip must be an int (141 Hz commands per step); got "
                        f"{type(value).__name__} {value!r}")
    if not 1 <= int(value) <= MAX_FRAME_SKIP:
        raise ValueError(f"frame_skip must be from 1 to {MAX_FRAME_SKIP} commands per step "
                         f"(141 Hz to 1 Hz); got {value}")
    return int(value)


def check_observation_dtype(value: Any) -> np.dtype:
    """``"float64"`` or ``"float32"`` (or the numpy dtype) as a numpy dtype."""
    try:  # np.dtype(None) is float64: None is refused, not taken for the default
        dtype = None if value is None or isinstance(value, bool) else np.dtype(value)
    except TypeError:
        dtype = None
    if dtype is None or dtype.name not in OBSERVATION_DTYPES:
        raise ValueError(f"observation_dtype must be one of {OBSERVATION_DTYPES}; got {value!r}")
    return dtype


def check_image_size(value: Any) -> tuple[int, int] | None:
    """None or (width, height) pixels of the image observation, each 16 to 4096."""
    if value is None:
        return None
    if (not isinstance(value, tuple | list) or len(value) != 2):
        raise TypeError(f"image_size must be None or (width, height) in pixels; got {value!r}")
    width, height = (pixels(f"image_size[{i}]", v, most)
                     for i, (v, most) in enumerate(zip(value, (MAX_WIDTH, MAX_HEIGHT),
                                                       strict=True)))
    if min(width, height) < MIN_IMAGE_SIDE:
        raise ValueError(f"image_size must be at least {MIN_IMAGE_SIDE}x{MIN_IMAGE_SIDE} "
                         f"pixels; got {width}x{height}")
    return width, height


def check_common(*, action_type: Any, joint_speed_limit: Any, success_reward: Any,
                 render_mode: Any, render_modes: list[str], width: Any, height: Any,
                 camera: Any, frame_skip: Any = 1, observation_dtype: Any = "float64",
                 image_size: Any = None) -> dict[str, Any]:
    """The constructor arguments every environment shares, checked and converted."""
    if action_type not in ACTION_TYPES:
        raise ValueError(f"action_type must be one of {ACTION_TYPES}; got {action_type!r}")
    if render_mode is not None and render_mode not in render_modes:
        raise ValueError(f"render_mode must be None or one of {render_modes}; "
                         f"got {render_mode!r}")
    if camera not in CAMERAS:
        raise ValueError(f"camera must be one of {CAMERAS}; got {camera!r}")
    return {"action_type": action_type,
            "joint_speed_limit": flag("joint_speed_limit", joint_speed_limit),
            "success_reward": real("success_reward", success_reward),
            "render_mode": render_mode, "camera": camera,
            "width": pixels("width", width, MAX_WIDTH),
            "height": pixels("height", height, MAX_HEIGHT),
            "frame_skip": check_frame_skip(frame_skip),
            "observation_dtype": check_observation_dtype(observation_dtype),
            "image_size": check_image_size(image_size)}


def given_environment(options: Any) -> Any:
    """The table ``reset(options=...)`` asks for, or None; refuses what is not a mapping of
    known keys."""
    if options is None:
        return None
    if not isinstance(options, Mapping):
        raise TypeError(f"reset options must be a dict (or None), e.g. "
                        f"{{'environment': table}}; got {type(options).__name__} {options!r}")
    unknown = [key for key in options if key not in RESET_OPTIONS]
    if unknown:
        raise ValueError(f"reset options {unknown} unknown; the options are {RESET_OPTIONS}")
    return options.get("environment")


def check_table(task: str, environment: Any, object_names: tuple[str, ...],
                expected: type) -> None:
    """Refuse a given table that is not an ``expected`` (TypeError), or whose objects are
    not those of ``task``, not finite, or outside their placement region grown by
    :data:`PLACEMENT_MARGIN` (ValueError naming the object)."""
    if not isinstance(environment, expected):
        raise TypeError(f"a {task} episode starts on a {expected.__name__}; got "
                        f"{type(environment).__name__}")
    objects = environment.objects
    if set(objects) != set(object_names):
        raise ValueError(f"the given {task} table has objects {sorted(objects)}; a {task} "
                         f"table has {list(object_names)}")
    for name, pose in objects.items():
        values = np.asarray(pose)
        if values.shape != (4,) or not np.isreal(values).all():
            raise ValueError(f"object {name!r} of the given table: pose must be x, y, z, yaw; "
                             f"got {pose!r}")
        x, y, z, yaw = values.astype(np.float64)
        if not np.isfinite([x, y, z, yaw]).all():
            raise ValueError(f"object {name!r} of the given table: non-finite pose {pose!r}")
        _inside(f"object {name!r}", (x, y), layout.placement_region(task, name))
        if abs(z) > TABLE_TOP_TOLERANCE:
            raise ValueError(f"object {name!r} of the given table stands at z = {z:.3f} m; "
                             f"objects stand on the table top (|z| <= {TABLE_TOP_TOLERANCE} m)")
    rest = np.asarray(environment.rest_pose, dtype=np.float64)
    label, region = _REST_REGIONS[task]
    if rest.shape != (7,) or not np.isfinite(rest).all():
        raise ValueError(f"{label} of the given table: non-finite pose {rest!r}")
    _inside(label, rest[:2], region)


def _inside(label: str, xy: Any, region: layout.Rectangle) -> None:
    x, y = (float(v) for v in xy)
    m = PLACEMENT_MARGIN
    if not (region.x_min - m <= x <= region.x_max + m
            and region.y_min - m <= y <= region.y_max + m):
        raise ValueError(
            f"{label} of the given table at x={x:.3f}, y={y:.3f} m lies outside its placement "
            f"region x {region.x_min - m:.2f}..{region.x_max + m:.2f}, y "
            f"{region.y_min - m:.2f}..{region.y_max + m:.2f} m (sim/world/layout.py, grown by "
            f"{m} m)")

"""The observation space of the ToolHandling environments (a ``gymnasium.spaces.Dict``).

Every number is float64 by default or float32 on request (``observation_dtype``); the optional
camera image (``image_size``) is uint8. The table of keys is in the environments' docstrings
(``sim/envs/docs.py``).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

TABLE_SPAN = 2.0  # m, bound of every world coordinate in the observation (reach 0.621 m)
JOINT_SPAN = 2 * np.pi  # rad, bound of the joint angles (Table 4.2's largest is 200 deg)
IMAGE_KEY = "image"


def observation_space(objects: int, progress: int, dtype: np.dtype | type = np.float64,
                      image_size: tuple[int, int] | None = None) -> spaces.Dict:
    """The observation space of an environment with ``objects`` demonstration objects and
    ``progress`` task shares; with ``image_size`` = (width, height) px also ``"image"``,
    (height, width, 3) uint8."""
    rows = (objects, 1)
    span = TABLE_SPAN
    boxes = {
        "joint_pos": spaces.Box(-JOINT_SPAN, JOINT_SPAN, shape=(6,), dtype=dtype),
        "joint_vel": spaces.Box(-np.inf, np.inf, shape=(6,), dtype=dtype),
        "tool_pose": spaces.Box(np.r_[[-span] * 3, [-1.0] * 4], np.r_[[span] * 3, [1.0] * 4],
                                dtype=dtype),
        "object_poses": spaces.Box(np.tile([-span, -span, -span, -np.pi], rows),
                                   np.tile([span, span, span, np.pi], rows), dtype=dtype),
        "progress": spaces.Box(0.0, 1.0, shape=(progress,), dtype=dtype),
    }
    if image_size is not None:
        width, height = image_size
        boxes[IMAGE_KEY] = spaces.Box(0, 255, shape=(height, width, 3), dtype=np.uint8)
    return spaces.Dict(boxes)


def cast(values: dict[str, np.ndarray], dtype: np.dtype) -> dict[str, np.ndarray]:
    """The float64 observation ``values`` in ``dtype``. Rounding to float32 is monotone, so a
    value inside a bound stays inside the float32 bound the space holds."""
    if dtype == np.float64:
        return values
    return {key: value.astype(dtype) for key, value in values.items()}

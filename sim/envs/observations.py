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
    dtype = np.dtype(dtype)
    span = TABLE_SPAN

    def box(low, high, shape=None) -> spaces.Box:  # bounds made in dtype: no precision warning
        low = np.broadcast_to(np.asarray(low, dtype=dtype), shape or np.shape(low))
        high = np.broadcast_to(np.asarray(high, dtype=dtype), shape or np.shape(high))
        return spaces.Box(low.copy(), high.copy(), dtype=dtype)

    boxes = {
        "joint_pos": box(-JOINT_SPAN, JOINT_SPAN, (6,)),
        "joint_vel": box(-np.inf, np.inf, (6,)),
        "tool_pose": box(np.r_[[-span] * 3, [-1.0] * 4], np.r_[[span] * 3, [1.0] * 4]),
        "object_poses": box(np.tile([-span, -span, -span, -np.pi], (objects, 1)),
                            np.tile([span, span, span, np.pi], (objects, 1))),
        "progress": box(0.0, 1.0, (progress,)),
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

"""Watching an execution live in MuJoCo's interactive viewer (``mujoco.viewer.launch_passive``).

The physics runs in the caller's thread; :meth:`LiveViewer.sync` shows the current state and
waits so that the simulated clock runs at ``speed`` times real time. The viewer shows a copy
of the model with the figures' colours (:func:`sim.world.render.display_model`), from the
:data:`sim.world.render.OVERVIEW` camera to begin with (drag to look around), with the
current event and the time in its top-left corner. Where no display exists the viewer is
refused with one line (:class:`DisplayUnavailable`).
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Mapping, Sequence

import mujoco
import numpy as np

from sim.world.render import (
    OVERVIEW_AZIMUTH,
    OVERVIEW_DISTANCE,
    OVERVIEW_ELEVATION,
    OVERVIEW_LOOKAT,
    Caption,
    RenderError,
    caption_at,
    display_model,
)

_LAG_LIMIT = 0.25  # s: when the physics falls this far behind real time the clock restarts
# A closed window's thread tears down its GL context and GLFW window; opening the next one
# (a new episode's model) before it finished crashed X under Xvfb (measured here), so close()
# waits for it, up to this long.
_CLOSE_TIMEOUT = 10.0  # s


class DisplayUnavailable(RenderError):
    """There is no display to open an interactive viewer on."""


def require_display() -> None:
    """Raise :class:`DisplayUnavailable` (one line) where no window can be opened."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                 or os.environ.get("WAYLAND_DISPLAY")):
        raise DisplayUnavailable("no display for the interactive viewer (DISPLAY is not set); "
                                 "run it in a desktop session (or under xvfb-run), or write a "
                                 "video instead")


class LiveViewer:
    """An interactive window showing ``data`` of ``model`` as the caller steps it.

    Parameters
    ----------
    model, data : mujoco.MjModel, mujoco.MjData
        The simulation the caller steps (neither is changed by the viewer).
    colours : Mapping[int, ndarray (4,)], optional
        Geom id -> RGBA to show (:func:`sim.world.render.object_colours`).
    captions : sequence of Caption, optional
        Events on the clock of ``data.time`` to show in the corner with the time.
    speed : float
        Simulated seconds per real second (1: real time; 0: as fast as the physics runs).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, *,
                 colours: Mapping[int, np.ndarray] | None = None,
                 captions: Sequence[Caption] | None = None, speed: float = 1.0) -> None:
        if speed < 0:
            raise ValueError(f"speed must be non-negative; got {speed}")
        require_display()
        import mujoco.viewer

        before = set(threading.enumerate())
        try:
            self._handle = mujoco.viewer.launch_passive(display_model(model, 1, 1, colours),
                                                        data, show_left_ui=False,
                                                        show_right_ui=False)
        except Exception as error:  # GLFW cannot open a window: one line, no traceback
            raise DisplayUnavailable(f"cannot open the interactive viewer: {error}") from error
        self._threads = [t for t in threading.enumerate() if t not in before]
        camera = self._handle.cam
        camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        camera.lookat[:] = OVERVIEW_LOOKAT
        camera.distance, camera.azimuth = OVERVIEW_DISTANCE, OVERVIEW_AZIMUTH
        camera.elevation = OVERVIEW_ELEVATION
        self.captions = None if captions is None else tuple(captions)
        self.speed, self.frames = float(speed), 0
        self._start: tuple[float, float] | None = None  # (wall clock, data.time) at the start

    @property
    def is_running(self) -> bool:
        """False once the user closed the window (or :meth:`close` was called)."""
        return self._handle.is_running()

    def sync(self, data: mujoco.MjData) -> None:
        """Show the current state of ``data``; wait to keep ``speed`` times real time."""
        if self.captions is not None:
            self._handle.set_texts((None, mujoco.mjtGridPos.mjGRID_TOPLEFT,
                                    caption_at(self.captions, data.time),
                                    f"t = {data.time:.2f} s"))
        self._handle.sync()
        self.frames += 1
        if self.speed <= 0:
            return
        now = time.perf_counter()
        if self._start is None:
            self._start = (now, data.time)
            return
        ahead = (data.time - self._start[1]) / self.speed - (now - self._start[0])
        if ahead > 0:
            time.sleep(ahead)
        elif ahead < -_LAG_LIMIT:
            self._start = (now, data.time)

    def close(self) -> None:
        """Close the window and wait until its thread has let go of it (safe to call twice)."""
        self._handle.close()
        for thread in self._threads:
            thread.join(_CLOSE_TIMEOUT)

    def __enter__(self) -> LiveViewer:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

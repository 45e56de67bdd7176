"""Offscreen frames and mp4 videos of an execution.

Rendering runs on the CPU with ``MUJOCO_GL=egl`` (Mesa llvmpipe; measured here): the lab's
``<quality>`` settings and shadow-free lights keep a 150-granule frame at ~8 ms at 320x240.
Set ``MUJOCO_GL`` before mujoco is first imported; :func:`ensure_gl` sets ``egl`` when nothing
was chosen, for a process that has not yet imported mujoco.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402  (after MUJOCO_GL is chosen)

DEFAULT_CAMERA = "front"  # assets/scenes/lab.xml
VIDEO_FPS = 141.0 / 5  # Hz: a frame every 5th 141 Hz command, 28.2 frames per second


def _use_egl_without_display() -> None:
    """Use EGL when mujoco was imported before any MUJOCO_GL was set and there is no display.

    mujoco picks its GL backend when it is first imported; a process that imported it before
    ``MUJOCO_GL`` was set (as a test session does) would otherwise try GLFW and fail without
    a display. An explicit choice (``MUJOCO_GL`` set before the import) is left alone.
    """
    from mujoco.rendering.classic import gl_context

    chosen = getattr(gl_context, "_MUJOCO_GL", None)
    if chosen == "" and os.environ.get("MUJOCO_GL") == "egl" and not os.environ.get("DISPLAY"):
        from mujoco.egl import GLContext

        gl_context.GLContext = GLContext


class RenderError(RuntimeError):
    """No OpenGL context could be made, or a frame or video could not be written."""


class FrameRecorder:
    """Renders frames of a model from a named camera, e.g. every few command steps.

    Parameters
    ----------
    model : mujoco.MjModel
        The compiled scene.
    width, height : int
        Frame size in pixels (at most the model's offscreen buffer, 640x480 in the lab).
    camera : str
        Camera name ("front" or "top" in the lab).
    every : int
        Keep a frame on every ``every``-th call of :meth:`observe`.
    """

    def __init__(self, model: mujoco.MjModel, width: int = 320, height: int = 240,
                 camera: str = DEFAULT_CAMERA, every: int = 5) -> None:
        if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0:
            names = [model.camera(i).name for i in range(model.ncam)]
            raise RenderError(f"no camera {camera!r} in the model; cameras: {names}")
        if every < 1:
            raise ValueError(f"every must be at least 1; got {every}")
        _use_egl_without_display()
        try:
            self._renderer = mujoco.Renderer(model, height=height, width=width)
        except Exception as error:  # mujoco raises RuntimeError or a GL-specific error
            raise RenderError(
                f"cannot render offscreen with MUJOCO_GL={os.environ.get('MUJOCO_GL')!r}: "
                f"{error}. On a machine without a display use MUJOCO_GL=egl (or osmesa) set "
                "before mujoco is imported."
            ) from error
        self.camera, self.every = camera, every
        self.frames: list[np.ndarray] = []
        self._calls = 0

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """One frame of the current state, shape (height, width, 3) uint8."""
        self._renderer.update_scene(data, camera=self.camera)
        return self._renderer.render().copy()

    def observe(self, data: mujoco.MjData) -> None:
        """Keep a frame on every ``every``-th call."""
        if self._calls % self.every == 0:
            self.frames.append(self.render(data))
        self._calls += 1

    def close(self) -> None:
        """Free the GL context."""
        self._renderer.close()


def write_video(frames: list[np.ndarray], path: str | Path, fps: float = VIDEO_FPS) -> Path:
    """Write frames (each (H, W, 3) uint8) as an mp4 (H.264) at ``fps``; returns the path."""
    if not frames:
        raise RenderError(f"no frames to write to {path}")
    try:
        import imageio.v2 as imageio
    except ImportError as error:
        raise RenderError("writing video needs the 'video' extra: pip install -e '.[video]'"
                          ) from error
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        with imageio.get_writer(path, fps=fps, codec="libx264", macro_block_size=8) as writer:
            for frame in frames:
                writer.append_data(frame)
    except Exception as error:
        raise RenderError(f"could not write video {path}: {error}") from error
    return path

"""What the ToolHandling environments show: ``rgb_array`` frames, image observations, the viewer.

Frames look as the command-line videos do (``sim.world.render.video_recorder``) without the
caption bar: the task's objects in the figures' colours (``sim.world.render.OBJECT_COLOURS``,
B yellow, C green, ...), the floor and walls round the table, and by default the videos'
:data:`~sim.world.render.OVERVIEW` camera looking at the middle of the episode's props. All of
it is decided on the render-time copy of the model that ``sim.world.render`` makes
(:func:`sim.world.render.display_model`): the physics model is never changed.

A frame is rendered once per state: ``render()`` after ``step`` returns the frame already
made for the image observation when both use the same size and camera. The environments get
``render`` and the image observation from :class:`EnvironmentFrames`.
"""

from __future__ import annotations

from typing import Any

import gymnasium
import mujoco
import numpy as np

from sim.world import scene as scenes

# sim.world.scene parks the granules far below the table until place_granules, so a compiled
# model's extent (which scales the clipping planes) reaches ~150 m and the near plane cuts
# the table out of the view; frames use the extent of the scene without granules (~2 m).
VIEW_EXTENT = 2.0  # m
DEFAULT_SIZE = (640, 480)  # px, width x height: the videos' size (sim.world.render.VIDEO_SIZE)


class SceneFrames:
    """Frames of one episode's scene from one camera at one size, each state rendered once.

    Parameters
    ----------
    scene : sim.world.scene.Scene
        The episode's compiled scene (not changed).
    width, height : int
        Frame size, pixels (at least 16 each, ``sim.world.render.FrameRecorder``).
    camera : str
        ``"overview"`` (the videos' camera) or a camera of the lab (``"front"``, ``"top"``).
    """

    def __init__(self, scene: scenes.Scene, width: int, height: int, camera: str) -> None:
        from sim.world.render import OVERVIEW, FrameRecorder, object_colours, scene_lookat

        lookat = scene_lookat(scene) if camera == OVERVIEW else None
        extra = {} if lookat is None else {"lookat": lookat}
        self.size, self.camera = (width, height), camera
        self._recorder = FrameRecorder(scene.model, width, height, camera,
                                       colours=object_colours(scene), surroundings=True,
                                       max_extent=VIEW_EXTENT, **extra)
        self._model = scene.model
        self._state: int | None = None
        self._frame: np.ndarray | None = None

    def frame(self, data: mujoco.MjData, state: int) -> np.ndarray:
        """The frame (height, width, 3) uint8 of ``data``, rendered once per ``state`` number
        (the caller counts its states; a copy is returned)."""
        if self._frame is None or state != self._state:
            mujoco.mj_camlight(self._model, data)  # a step updates only the kinematics
            self._frame, self._state = self._recorder.render(data), state
        return self._frame.copy()

    def close(self) -> None:
        """Free the GL context."""
        self._recorder.close()


class EnvironmentFrames:
    """``render()``, the image observation and the viewer of a ToolHandling environment.

    The environment (``sim.envs.base.ToolHandlingEnv``) holds ``scene``, ``data``,
    ``render_mode``, ``width``, ``height``, ``camera``, ``image_size`` and ``_state`` (the
    number of the physics state, advanced by every command).
    """

    scene: Any
    data: Any
    render_mode: str | None
    width: int
    height: int
    camera: str
    image_size: tuple[int, int] | None
    _state: int
    _frames: SceneFrames | None = None
    _image_frames: SceneFrames | None = None
    _viewer: Any = None

    def render(self) -> np.ndarray | None:
        """An RGB frame (height, width, 3) uint8 from ``camera`` (``"rgb_array"``,
        ``sim.envs.frames``: the figures' colours, floor and walls); the state shown in MuJoCo's
        interactive viewer at real time (``"human"``, then None; reset and step call it); None
        without a render mode."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode; pass "
                                  "render_mode='rgb_array' to gymnasium.make")
            return None
        if self.scene is None or self.data is None:
            raise gymnasium.error.ResetNeeded("call reset() before render()")
        if self.render_mode == "human":
            return self._show()
        if self._frames is None:
            self._frames = self._scene_frames((self.width, self.height))
        return self._frames.frame(self.data, self._state)

    def _image(self) -> np.ndarray:
        """The image observation: the camera at ``image_size``, (height, width, 3) uint8."""
        if (self.render_mode == "rgb_array" and self.image_size == (self.width, self.height)):
            return self.render()  # one render serves both
        if self._image_frames is None:
            self._image_frames = self._scene_frames(self.image_size)
        return self._image_frames.frame(self.data, self._state)

    def _scene_frames(self, size: tuple[int, int]) -> SceneFrames:
        return SceneFrames(self.scene, size[0], size[1], self.camera)

    def _show(self) -> None:
        """Sync the interactive viewer of this episode's model (opened at its first frame)."""
        if self._viewer is None:
            from sim.world.render import object_colours
            from sim.world.viewer import LiveViewer

            self._viewer = LiveViewer(self.scene.model, self.data,
                                      colours=object_colours(self.scene))
        if self._viewer.is_running:  # the user may close the window; the episode goes on
            self._viewer.sync(self.data)
        return None

    def _close_frames(self) -> None:
        for name in ("_frames", "_image_frames", "_viewer"):
            opened = getattr(self, name)
            if opened is not None:
                opened.close()
                setattr(self, name, None)

    def close(self) -> None:
        """Free the renderers' GL contexts and the viewer (safe to call twice)."""
        self._close_frames()

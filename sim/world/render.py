"""Offscreen frames and mp4 videos of an execution, as a person wants to watch them.

Rendering runs on the CPU with ``MUJOCO_GL=egl`` (Mesa llvmpipe; measured here): the lab's
``<quality>`` settings and shadow-free lights keep a 150-granule frame at ~8 ms at 320x240.
Set ``MUJOCO_GL`` before mujoco is first imported; importing this module sets ``egl`` when
nothing was chosen, for a process that has not yet imported mujoco.

What a video shows is decided at render time only, so that neither the physics model nor the
asset files (whose hashes are part of the results' code fingerprint) change: the recorder
renders a *copy* of the compiled model (:func:`display_model`) in which the task's objects
carry the figures' colours (:data:`OBJECT_COLOURS`) and the offscreen buffer is as large as
the frames; the :data:`OVERVIEW` camera is a free camera of this module that frames the table
and the arm; a floor and two walls are added to the rendered scene (not to the model) in place
of the black void; and a caption line (the current event and the time) is drawn on each frame.
"""

from __future__ import annotations

import copy
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402  (after MUJOCO_GL is chosen)

if TYPE_CHECKING:
    from sim.world.scene import Scene

DEFAULT_CAMERA = "front"  # assets/scenes/lab.xml
OVERVIEW = "overview"  # the free camera below, the videos' default
VIDEO_FPS = 141.0 / 5  # Hz: a frame every 5th 141 Hz command, 28.2 frames per second
VIDEO_SIZE = (640, 480)  # px, width x height of videos unless asked for more
# The overview camera: looking at the middle of the props' region (sim/world/layout.py,
# x 0.2-0.5 m) from the robot's front right, so that the arm is seen from the side and the
# props stand in front of it; distance and height chosen on frames of pours (the arm at its
# tallest and the near vessels stay in the 45 degree view).
OVERVIEW_LOOKAT = (0.30, 0.0, 0.20)  # m, world; videos move it halfway to their props' centre
OVERVIEW_DISTANCE = 1.35  # m
OVERVIEW_AZIMUTH = 125.0  # deg, about world z from +x
OVERVIEW_ELEVATION = -25.0  # deg
# The figures' colours (experiments/plots.py OBJECT_COLOURS, matplotlib's gold and tab:
# palette; tests/test_render.py checks they agree): B yellow, C green, D blue, E purple; jam:
# jar green, toast blue. Coffee's jars C, D, E keep their letters' colours.
OBJECT_COLOURS: dict[str, str] = {"B": "#ffd700", "C": "#2ca02c", "D": "#1f77b4",
                                  "E": "#9467bd", "jar": "#2ca02c", "toast": "#1f77b4"}
OBJECT_ALPHA = 0.8  # the vessels stay a little transparent: the granules inside show
# Surroundings drawn into every frame: (half sizes, centre, rgba) of boxes, m. The floor lies
# a table's height (0.75 m) below the top (z = 0); the walls stand behind the robot and left.
_SURROUNDINGS = (
    ((4.0, 4.0, 0.01), (0.3, 0.0, -0.76), (0.78, 0.78, 0.80, 1.0)),
    ((0.01, 4.0, 2.0), (-1.5, 0.0, 0.5), (0.88, 0.90, 0.93, 1.0)),
    ((4.0, 0.01, 2.0), (0.3, 2.5, 0.5), (0.85, 0.87, 0.90, 1.0)),
)
CAPTION_HEIGHT = 0.06  # of the frame height: the caption bar at the bottom
_MAX_SCENE_GEOMS = 10000  # mujoco.Renderer's default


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


@dataclass(frozen=True)
class Caption:
    """Text shown while the frame clock is in [start, end], seconds of ``data.time``."""

    start: float
    end: float
    text: str


def rgba(colour: str, alpha: float = 1.0) -> np.ndarray:
    """RGBA (4,) in [0, 1] of a ``#rrggbb`` colour."""
    value = colour.lstrip("#")
    if len(value) != 6:
        raise ValueError(f"colour must be '#rrggbb'; got {colour!r}")
    return np.array([int(value[i : i + 2], 16) / 255.0 for i in (0, 2, 4)] + [alpha])


def object_geoms(scene: Scene, name: str) -> np.ndarray:
    """Ids of the geoms of object ``name`` (its body and the bodies below it), (G,)."""
    model, top = scene.model, scene.object_body(name)
    bodies = [top] + [b for b in range(model.nbody) if _descends(model, b, top)]
    return np.flatnonzero(np.isin(model.geom_bodyid, bodies))


def _descends(model: mujoco.MjModel, body: int, ancestor: int) -> bool:
    while body > 0:
        body = int(model.body_parentid[body])
        if body == ancestor:
            return True
    return False


def object_colours(scene: Scene, alpha: float = OBJECT_ALPHA) -> dict[int, np.ndarray]:
    """Geom id -> RGBA (4,) of every geom of the scene's objects named in the figures."""
    colours: dict[int, np.ndarray] = {}
    for name in scene.objects:
        if name in OBJECT_COLOURS:
            for geom in object_geoms(scene, name):
                colours[int(geom)] = rgba(OBJECT_COLOURS[name], alpha)
    return colours


def display_model(model: mujoco.MjModel, width: int, height: int,
                  colours: Mapping[int, np.ndarray] | None = None,
                  max_extent: float | None = None) -> mujoco.MjModel:
    """A copy of ``model`` to render from: geoms recoloured, offscreen buffer of the frames.

    The copy has the same sizes as ``model``, so it renders the ``MjData`` of ``model``;
    ``model`` itself is not changed. ``max_extent`` (m) caps the copy's ``stat.extent``, which
    scales the clipping planes: granules parked far below the table until they are placed
    (``sim.world.scene.place_granules``) stretch a compiled model's extent to ~150 m, and the
    near plane then cuts the table out of the view.
    """
    shown = copy.copy(model)
    if max_extent is not None:
        shown.stat.extent = min(float(shown.stat.extent), max_extent)
    shown.vis.global_.offwidth = max(int(shown.vis.global_.offwidth), width)
    shown.vis.global_.offheight = max(int(shown.vis.global_.offheight), height)
    for geom, colour in (colours or {}).items():
        shown.geom_rgba[geom] = colour
        shown.geom_matid[geom] = -1  # the colour, not a material's
    return shown


def scene_lookat(scene: Scene) -> tuple[float, float, float]:
    """Where the overview camera of ``scene`` looks: halfway from :data:`OVERVIEW_LOOKAT` to
    the centre of the scene's props (coffee's jars stand further out than the vessels)."""
    if not scene.objects:
        return OVERVIEW_LOOKAT
    centre = np.mean([pose[:2] for pose in scene.objects.values()], axis=0)
    x, y = (np.asarray(OVERVIEW_LOOKAT[:2]) + centre) / 2.0
    return float(x), float(y), OVERVIEW_LOOKAT[2]


def overview_camera(lookat: Sequence[float] = OVERVIEW_LOOKAT) -> mujoco.MjvCamera:
    """The :data:`OVERVIEW` free camera, looking at ``lookat`` (m, world)."""
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = lookat
    camera.distance, camera.azimuth = OVERVIEW_DISTANCE, OVERVIEW_AZIMUTH
    camera.elevation = OVERVIEW_ELEVATION
    return camera


def add_surroundings(scene: mujoco.MjvScene) -> None:
    """Append the floor and walls to a rendered scene (after ``mjv_updateScene``)."""
    for size, centre, colour in _SURROUNDINGS:
        if scene.ngeom >= scene.maxgeom:
            return
        mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_BOX,
                            np.array(size), np.array(centre), np.eye(3).ravel(),
                            np.array(colour, dtype=np.float32))
        scene.ngeom += 1


def caption_at(captions: Sequence[Caption], time: float) -> str:
    """The text of the caption showing at ``time`` (s), "" when none."""
    for caption in captions:
        if caption.start <= time <= caption.end:
            return caption.text
    return ""


def draw_caption(frame: np.ndarray, text: str, time: float) -> np.ndarray:
    """``frame`` (H, W, 3) uint8 with a caption bar at the bottom: ``text`` left, time right."""
    from PIL import Image, ImageDraw, ImageFont

    image = Image.fromarray(frame)
    height = max(12, int(round(CAPTION_HEIGHT * frame.shape[0])))
    draw = ImageDraw.Draw(image, "RGBA")
    top = frame.shape[0] - height
    draw.rectangle([0, top, frame.shape[1], frame.shape[0]], fill=(20, 20, 24, 200))
    font = ImageFont.load_default(size=int(height * 0.7))
    margin = height // 3
    draw.text((margin, top + height / 2), text, fill=(255, 255, 255), font=font, anchor="lm")
    draw.text((frame.shape[1] - margin, top + height / 2), f"t = {time:5.2f} s",
              fill=(255, 255, 255), font=font, anchor="rm")
    return np.asarray(image)


class FrameRecorder:
    """Renders frames of a model from a camera, e.g. every few command steps.

    Parameters
    ----------
    model : mujoco.MjModel
        The compiled scene (not changed: frames come from :func:`display_model`'s copy).
    width, height : int
        Frame size in pixels, any size the GL context allows.
    camera : str
        :data:`OVERVIEW` or a camera of the model ("front" or "top" in the lab).
    every : int
        Keep a frame on every ``every``-th call of :meth:`observe`.
    colours : Mapping[int, ndarray (4,)], optional
        Geom id -> RGBA to show (:func:`object_colours`); None keeps the model's colours.
    surroundings : bool
        Draw the floor and walls (:func:`add_surroundings`).
    captions : sequence of Caption, optional
        With it, every frame carries a caption bar: the event at ``data.time`` and the time.
    lookat : (x, y, z), optional
        Where the :data:`OVERVIEW` camera looks, m (default :data:`OVERVIEW_LOOKAT`).
    max_extent : float, optional
        Cap of the rendered copy's ``stat.extent``, m (:func:`display_model`).
    """

    def __init__(self, model: mujoco.MjModel, width: int = 320, height: int = 240,
                 camera: str = DEFAULT_CAMERA, every: int = 5,
                 colours: Mapping[int, np.ndarray] | None = None, surroundings: bool = False,
                 captions: Sequence[Caption] | None = None,
                 lookat: Sequence[float] = OVERVIEW_LOOKAT,
                 max_extent: float | None = None) -> None:
        if camera != OVERVIEW and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA,
                                                    camera) < 0:
            names = [OVERVIEW] + [model.camera(i).name for i in range(model.ncam)]
            raise RenderError(f"no camera {camera!r} in the model; cameras: {names}")
        if every < 1:
            raise ValueError(f"every must be at least 1; got {every}")
        if width < 16 or height < 16:
            raise ValueError(f"frames must be at least 16x16 pixels; got {width}x{height}")
        _use_egl_without_display()
        try:
            self._renderer = mujoco.Renderer(display_model(model, width, height, colours,
                                                           max_extent),
                                             height=height, width=width,
                                             max_geom=_MAX_SCENE_GEOMS)
        except Exception as error:  # mujoco raises RuntimeError or a GL-specific error
            raise RenderError(
                f"cannot render offscreen with MUJOCO_GL={os.environ.get('MUJOCO_GL')!r}: "
                f"{error}. On a machine without a display use MUJOCO_GL=egl (or osmesa) set "
                "before mujoco is imported."
            ) from error
        self.camera, self.every, self.surroundings = camera, every, surroundings
        self.lookat = tuple(float(v) for v in lookat)
        self.captions: tuple[Caption, ...] | None = None if captions is None else tuple(captions)
        self.frames: list[np.ndarray] = []
        self._calls = 0

    def render(self, data: mujoco.MjData) -> np.ndarray:
        """One frame of the current state, shape (height, width, 3) uint8."""
        camera = overview_camera(self.lookat) if self.camera == OVERVIEW else self.camera
        self._renderer.update_scene(data, camera=camera)
        if self.surroundings:
            add_surroundings(self._renderer.scene)
        frame = self._renderer.render().copy()
        if self.captions is not None:
            frame = draw_caption(frame, caption_at(self.captions, data.time), data.time)
        return frame

    def observe(self, data: mujoco.MjData) -> None:
        """Keep a frame on every ``every``-th call."""
        if self._calls % self.every == 0:
            self.frames.append(self.render(data))
        self._calls += 1

    def close(self) -> None:
        """Free the GL context."""
        self._renderer.close()


def video_recorder(scene: Scene, size: tuple[int, int] = VIDEO_SIZE,
                   captions: Sequence[Caption] = ()) -> FrameRecorder:
    """The recorder of the videos: :data:`OVERVIEW`, the figures' colours, surroundings and
    a caption bar, ``size`` = (width, height) px (at least :data:`VIDEO_SIZE`)."""
    width, height = size
    if width < VIDEO_SIZE[0] or height < VIDEO_SIZE[1]:
        raise ValueError(f"video size must be at least {VIDEO_SIZE[0]}x{VIDEO_SIZE[1]}; got "
                         f"{width}x{height}")
    return FrameRecorder(scene.model, width, height, OVERVIEW, colours=object_colours(scene),
                         surroundings=True, captions=captions, lookat=scene_lookat(scene))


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

"""The optional video of an execution: recorded when it can be, skipped with a warning if not.

A video is a by-product: a missing ``video`` extra (imageio, imageio-ffmpeg), a machine
without offscreen GL or a failed write costs the video only, never the execution or its
score (:mod:`sim.extras`).
"""

from __future__ import annotations

import warnings
from pathlib import Path

from sim import extras
from sim.world.scene import Scene


class VideoWarning(UserWarning):
    """A requested video could not be recorded or written; the run went on without it."""


def start_recording(scene: Scene, video: str | Path | None,
                    size: tuple[int, int] | None = None):
    """The video recorder (``sim.world.render.video_recorder``, ``size`` px, default 640x480)
    of ``scene`` for ``video``, or None when no video was asked for or none can be made (then
    with a warning that names ``video``)."""
    if video is None:
        return None
    if not extras.available("video"):
        extras.warn_missing("video", f"no video {video}")
        return None
    from sim.world.render import VIDEO_SIZE, RenderError, video_recorder

    try:
        return video_recorder(scene, size or VIDEO_SIZE)
    except RenderError as error:
        warnings.warn(f"no video {video}: {error}", VideoWarning, stacklevel=2)
        return None


def finish_recording(recorder, video: str | Path | None) -> Path | None:
    """Write the recorder's frames to ``video`` and free it; the path, or None (warned)."""
    if recorder is None or video is None:
        return None
    from sim.world.render import RenderError, write_video

    try:
        return write_video(recorder.frames, video)
    except RenderError as error:
        warnings.warn(f"no video {video}: {error}", VideoWarning, stacklevel=2)
        return None
    finally:
        recorder.close()

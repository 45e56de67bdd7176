"""Tests of offscreen rendering and video writing (sim/world/render.py)."""

from __future__ import annotations

import os
import subprocess
import sys

import mujoco
import numpy as np
import pytest

from sim.world import render, scene

JAM = {"jar": (0.45, 0.15, 0, 0), "toast": (0.48, -0.06, 0, 0.0)}


@pytest.fixture(scope="module")
def jam_scene() -> scene.Scene:
    return scene.build_scene("jam", JAM, granules=False)


def test_frames_show_the_scene_and_change_with_the_state(jam_scene: scene.Scene) -> None:
    model = jam_scene.model
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    recorder = render.FrameRecorder(model, width=160, height=120)
    first = recorder.render(data)
    data.qpos[0] += 0.8  # turn the robot about joint 1
    mujoco.mj_forward(model, data)
    second = recorder.render(data)
    recorder.close()
    assert first.shape == (120, 160, 3) and first.dtype == np.uint8
    assert first.std() > 10  # not a blank image
    assert np.abs(first.astype(int) - second.astype(int)).mean() > 1


def test_a_scene_with_granules_is_not_clipped_away() -> None:
    # Granules compiled far away once stretched the model's extent, and with it every
    # camera's near plane, until the robot and the props vanished from the frames.
    objects = {"B": (0.30, 0.10, 0, 0), "C": (0.30, -0.10, 0, 0), "D": (0.38, 0.0, 0, 0),
               "E": (0.25, -0.28, 0, 0)}
    built = scene.build_scene("pouring", objects)
    data = mujoco.MjData(built.model)
    mujoco.mj_resetDataKeyframe(built.model, data, 0)
    scene.place_granules(built, data)
    recorder = render.FrameRecorder(built.model, width=160, height=120, camera="top")
    frame = recorder.render(data).astype(int)
    recorder.close()
    table = (frame[..., 0] > frame[..., 2] + 30)  # brown table top (red well above blue)
    white = frame.min(axis=2) > 170  # the robot's white links
    assert table.mean() > 0.5 and white.mean() > 0.02


def test_observe_keeps_every_nth_frame_and_video_has_them(jam_scene: scene.Scene,
                                                          tmp_path: object) -> None:
    data = mujoco.MjData(jam_scene.model)
    mujoco.mj_forward(jam_scene.model, data)
    recorder = render.FrameRecorder(jam_scene.model, width=160, height=120, every=3)
    for _ in range(10):
        recorder.observe(data)
    recorder.close()
    assert len(recorder.frames) == 4  # calls 0, 3, 6, 9
    path = render.write_video(recorder.frames, tmp_path / "clip.mp4")  # type: ignore[operator]
    import imageio.v2 as imageio

    with imageio.get_reader(path) as reader:
        frames = [frame for frame in reader]
    assert len(frames) == 4 and frames[0].shape == (120, 160, 3)


def test_unknown_camera_names_the_cameras(jam_scene: scene.Scene) -> None:
    with pytest.raises(render.RenderError, match="front"):
        render.FrameRecorder(jam_scene.model, camera="ceiling")


def test_no_frames_is_an_error(tmp_path: object) -> None:
    with pytest.raises(render.RenderError, match="no frames"):
        render.write_video([], tmp_path / "empty.mp4")  # type: ignore[operator]


def test_missing_gl_gives_a_clear_error() -> None:
    code = ("import mujoco; from sim.world import render; "
            "render.FrameRecorder(mujoco.MjModel.from_xml_string("
            "'<mujoco><worldbody><camera name=\"front\"/></worldbody></mujoco>'))")
    environment = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    environment["MUJOCO_GL"] = "glfw"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            env=environment, timeout=60)
    assert result.returncode != 0
    assert "RenderError" in result.stderr and "MUJOCO_GL=egl" in result.stderr


# --- what a person watches: colours, camera, caption (render time only) -----------------
POURING = {"B": (0.30, 0.10, 0, 0), "C": (0.30, -0.10, 0, 0), "D": (0.38, 0.0, 0, 0),
           "E": (0.25, -0.28, 0, 0)}


def test_object_colours_are_the_figures_colours() -> None:
    from matplotlib.colors import to_rgb

    from experiments.plots import OBJECT_COLOURS

    for name, colour in render.OBJECT_COLOURS.items():
        assert np.allclose(render.rgba(colour)[:3], to_rgb(OBJECT_COLOURS[name]), atol=1 / 255)


def test_video_frames_colour_the_vessels_without_touching_the_model() -> None:
    built = scene.build_scene("pouring", POURING, granules=False)
    model = built.model
    before = model.geom_rgba.copy(), model.vis.global_.offwidth
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    mujoco.mj_forward(model, data)
    recorder = render.video_recorder(built, (800, 600),
                                     [render.Caption(0.0, 1.0, "pour into C")])
    frame = recorder.render(data).astype(int)
    recorder.close()
    assert frame.shape == (600, 800, 3)
    assert np.array_equal(model.geom_rgba, before[0]) and model.vis.global_.offwidth == before[1]
    # Gold B: red and green high, blue low; purple E: blue above green. Both visible.
    gold = (frame[..., 0] > 150) & (frame[..., 1] > 120) & (frame[..., 2] < 80)
    purple = (frame[..., 2] > frame[..., 1] + 40) & (frame[..., 0] > frame[..., 1] + 20)
    assert gold.sum() > 200 and purple.sum() > 200
    bar = frame[-int(render.CAPTION_HEIGHT * 600):]
    assert (bar.max(axis=2) > 200).mean() > 0.005  # white text on the dark bar
    assert np.median(bar) < 60
    with pytest.raises(ValueError, match="at least 640x480"):
        render.video_recorder(built, (320, 240))


def test_the_caption_follows_the_clock() -> None:
    captions = [render.Caption(0.0, 1.0, "pour into B"), render.Caption(1.5, 2.0, "pour into C")]
    assert render.caption_at(captions, 0.5) == "pour into B"
    assert render.caption_at(captions, 1.2) == ""
    assert render.caption_at(captions, 2.0) == "pour into C"
    blank = np.zeros((480, 640, 3), np.uint8)
    one, other = render.draw_caption(blank, "pour into B", 1.0), render.draw_caption(
        blank, "pour into C", 1.0)
    assert one.shape == blank.shape and np.any(one != other)
    assert not np.any(one[: 480 - int(render.CAPTION_HEIGHT * 480) - 1])  # only the bar


def test_the_overview_looks_halfway_to_the_props() -> None:
    built = scene.build_scene("jam", JAM, granules=False, robot=False)
    x, y, z = render.scene_lookat(built)
    assert (x, y) == pytest.approx(((0.30 + 0.465) / 2, (0.0 + 0.045) / 2))
    assert z == render.OVERVIEW_LOOKAT[2]

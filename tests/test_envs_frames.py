"""What the environments show (sim/envs/frames.py): frames as the videos look, RecordVideo,
image observations."""

from __future__ import annotations

import gymnasium
import mujoco
import numpy as np
import pytest

import sim  # noqa: F401
from sim.envs.frames import DEFAULT_SIZE, VIEW_EXTENT
from sim.envs.pouring import PouringEnv
from sim.world import render


def object_pixels(env: PouringEnv, name: str) -> np.ndarray:
    """Mask (H, W) of the pixels where the overview camera sees object ``name`` (segmentation
    rendering of the same render-time copy of the model)."""
    scene, (width, height) = env.scene, (env.width, env.height)
    model = render.display_model(scene.model, width, height, max_extent=VIEW_EXTENT)
    renderer = mujoco.Renderer(model, height=height, width=width)
    renderer.enable_segmentation_rendering()
    mujoco.mj_forward(scene.model, env.data)
    renderer.update_scene(env.data, camera=render.overview_camera(render.scene_lookat(scene)))
    ids = renderer.render()
    renderer.close()
    geoms = render.object_geoms(scene, name)
    return (ids[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM)) & np.isin(ids[..., 0], geoms)


def test_frames_are_640x480_from_the_overview_with_a_floor_by_default() -> None:
    env = PouringEnv(render_mode="rgb_array", granules=False)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (DEFAULT_SIZE[1], DEFAULT_SIZE[0], 3) and frame.dtype == np.uint8
    assert (env.width, env.height, env.camera) == (640, 480, "overview")
    # the floor and walls (grey, ~200) fill the frame where the lab's void was black
    assert np.mean(frame.max(axis=2) < 20) < 0.05
    again = env.render()
    np.testing.assert_array_equal(frame, again)  # the same state renders the same frame
    env.close()


def test_record_video_writes_a_legible_640x480_video_where_b_and_c_differ(tmp_path) -> None:
    imageio = pytest.importorskip("imageio.v2", reason="needs the 'video' extra")
    pytest.importorskip("moviepy", reason="gymnasium's RecordVideo needs the 'video' extra")
    env = gymnasium.make("ToolHandling/Pouring-v2", render_mode="rgb_array", granules=False,
                         frame_skip=5)
    recorded = gymnasium.wrappers.RecordVideo(env, str(tmp_path), episode_trigger=lambda e: True)
    observation, info = recorded.reset(seed=2)
    for _ in range(4):
        observation, *_ , info = recorded.step(info["command"])
    b_mask, c_mask = (object_pixels(env.unwrapped, name) for name in ("B", "C"))
    recorded.close()
    videos = sorted(tmp_path.glob("*.mp4"))
    assert len(videos) == 1
    reader = imageio.get_reader(videos[0])
    assert reader.get_meta_data()["fps"] == pytest.approx(141 / 5, abs=0.05)
    frames = [frame for frame in reader]
    reader.close()
    assert len(frames) == 5 and frames[-1].shape == (480, 640, 3)
    assert b_mask.sum() > 200 and c_mask.sum() > 200  # both vessels in view
    last = frames[-1].astype(float)
    b, c = last[b_mask].mean(axis=0), last[c_mask].mean(axis=0)
    # B gold (#ffd700), C green (#2ca02c): B far redder than C, C greener than it is red
    assert b[0] - c[0] > 60, (b, c)
    assert c[1] - c[0] > 30 and b[2] < b[0] - 60, (b, c)


def test_the_image_observation_is_the_camera_frame() -> None:
    env = PouringEnv(granules=False, image_size=(96, 72), camera="front")
    observation, info = env.reset(seed=1)
    image = observation["image"]
    assert image.shape == (72, 96, 3) and image.dtype == np.uint8
    assert env.observation_space.contains(observation)
    moved = info["command"] + np.radians([20, 0, 0, 0, 0, 0])
    for _ in range(30):
        observation, *_ = env.step(moved)
    assert np.abs(observation["image"].astype(int) - image).mean() > 0.5  # the arm moved
    env.close()
    seen = PouringEnv(granules=False, render_mode="rgb_array", width=96, height=72,
                      image_size=(96, 72), camera="front")
    first, _ = seen.reset(seed=1)
    np.testing.assert_array_equal(first["image"], seen.render())  # one render serves both
    np.testing.assert_array_equal(first["image"], image)
    seen.close()


def test_no_image_without_image_size() -> None:
    env = PouringEnv(granules=False)
    observation, _ = env.reset(seed=0)
    assert "image" not in observation and "image" not in env.observation_space.spaces

"""sim.task.recording: a video when one can be made; without it a warning, and the run goes on."""

from __future__ import annotations

import pytest
from hidden_imports import hide

from sim import extras
from sim.task import recording
from sim.world import scene as scenes


def test_no_video_asked_no_recorder() -> None:
    assert recording.start_recording(None, None) is None  # type: ignore[arg-type]
    assert recording.finish_recording(None, "x.mp4") is None


def test_without_the_video_extra_no_recorder_and_one_warning(monkeypatch) -> None:
    monkeypatch.setattr(extras, "_warned", set())
    hide(monkeypatch, "imageio")
    scene = scenes.build_scene("jam", {"jar": (0.5, 0.0, 0.0, 0.0),
                                       "toast": (0.33, 0.0, 0.0, 0.0)})
    with pytest.warns(extras.MissingExtraWarning, match="no video run.mp4.*'video' extra"):
        assert recording.start_recording(scene, "run.mp4") is None
    assert recording.start_recording(scene, "again.mp4") is None  # warned once only


def test_a_video_that_cannot_be_written_costs_only_the_video() -> None:
    class Recorder:
        frames: list = []  # nothing recorded: write_video refuses
        closed = False

        def close(self) -> None:
            Recorder.closed = True

    with pytest.warns(recording.VideoWarning, match="no video out.mp4"):
        assert recording.finish_recording(Recorder(), "out.mp4") is None
    assert Recorder.closed

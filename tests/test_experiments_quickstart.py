import json
from pathlib import Path

import pytest
from hidden_imports import hide

from deduction import load_demonstrations, load_metadata
from deduction.console import configure_logging
from experiments.quickstart import quickstart
from sim import extras


def test_quickstart_runs_end_to_end_and_writes_what_it_says(tmp_path: Path, capsys,
                                                            monkeypatch):
    """Asked for a video without the 'video' extra (hidden: CI has every extra), it warns
    once, still executes and scores the task, and lists only the files it wrote."""
    monkeypatch.setattr(extras, "_warned", set())
    hide(monkeypatch, "imageio", "imageio_ffmpeg")
    configure_logging()  # as the command line does (alone, this test had no handler)
    (tmp_path / ".outcome.json.k1ll3d.tmp").touch()  # left by a quickstart killed mid-write
    with pytest.warns(extras.MissingExtraWarning, match="quickstart.mp4.*'video' extra") as seen:
        result = quickstart(tmp_path, seed=0, video=True)
    assert len([w for w in seen if issubclass(w.category, extras.MissingExtraWarning)]) == 1
    out = capsys.readouterr().out
    for step in ("1. Demonstrating", "2. Deducing", "3. Generating", "4. Executing", "5. Wrote"):
        assert step in out
    assert ("TASK SUCCEEDED" in out) == result.success
    assert "not executable" not in out and "quickstart.mp4" not in out
    assert sorted(result.files) == sorted(p.name for p in tmp_path.iterdir())
    # the learned precedence (same-order pouring: B before C) and the planned order
    assert "learned precedence" in out and "must come before: " in out
    assert "shortest allowed order [0, 1" in out
    assert "quickstart.mp4" not in result.files
    outcome = json.loads((tmp_path / "outcome.json").read_text())
    assert outcome["intention_found"] == result.intention_found
    assert outcome["robot"]["success"] == result.success
    assert outcome["robot"]["granules"] > 0 and "received" in outcome["robot"]  # scored
    assert outcome["dtw_error_m"] == result.dtw_error_m > 0
    demos = load_demonstrations(tmp_path / "demonstrations.npz")
    assert len(demos) == 5 and load_metadata(tmp_path / "demonstrations.npz")["task"] == "pouring"

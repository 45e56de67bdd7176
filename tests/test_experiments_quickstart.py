import json
from pathlib import Path

from deduction import load_demonstrations, load_metadata
from experiments.quickstart import quickstart


def test_quickstart_runs_end_to_end_and_writes_what_it_says(tmp_path: Path, capsys):
    result = quickstart(tmp_path, seed=0, video=False)
    out = capsys.readouterr().out
    for step in ("1. Demonstrating", "2. Deducing", "3. Generating", "4. Executing", "5. Wrote"):
        assert step in out
    assert ("TASK SUCCEEDED" in out) == result.success
    # the learned precedence (same-order pouring: B before C) and the planned order
    assert "learned precedence" in out and "must come before: " in out
    assert "shortest allowed order [0, 1" in out
    for name in result.files:
        assert (tmp_path / name).is_file(), name
    assert "quickstart.mp4" not in result.files
    outcome = json.loads((tmp_path / "outcome.json").read_text())
    assert outcome["intention_found"] == result.intention_found
    assert outcome["robot"]["success"] == result.success
    assert outcome["dtw_error_m"] == result.dtw_error_m > 0
    demos = load_demonstrations(tmp_path / "demonstrations.npz")
    assert len(demos) == 5 and load_metadata(tmp_path / "demonstrations.npz")["task"] == "pouring"

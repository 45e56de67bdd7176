"""sim.datafiles: the layout of a demonstration file and its metadata (none for a CSV)."""

from __future__ import annotations

import numpy as np

from deduction import save_demonstrations
from deduction.io import save_demonstration_csv
from sim.datafiles import demonstration_format, file_metadata
from sim.demonstrators.jam import jam


def test_format_follows_the_loader() -> None:
    assert demonstration_format("a/b.csv") == "csv" == demonstration_format("B.CSV")
    assert demonstration_format("a/b.npz") == "npz"


def test_metadata_of_both_layouts(tmp_path) -> None:
    demos = jam(1, np.random.default_rng(0))
    save_demonstrations(tmp_path / "j.npz", demos, metadata={"task": "jam", "seed": 3})
    save_demonstration_csv(tmp_path / "j.csv", demos[0])
    assert file_metadata(tmp_path / "j.npz") == {"task": "jam", "seed": 3}
    assert file_metadata(tmp_path / "j.csv") == {}

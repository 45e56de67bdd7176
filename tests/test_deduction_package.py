"""Tests of the deduction package as a whole: its public API and its dependency boundary."""

import subprocess
import sys

import deduction


def test_public_api_of_spec():
    for name in ("Demonstration", "Segment", "Deduction", "deduce", "generate",
                 "dtw_position_error", "save_demonstrations", "load_demonstrations"):  # fmt: skip
        assert name in deduction.__all__ and hasattr(deduction, name)


def test_importing_deduction_loads_no_mujoco_sim_or_experiments():
    code = (
        "import sys, deduction; "
        "bad = [m for m in sys.modules if m.split('.')[0] in ('mujoco', 'dm_control', 'sim', "
        "'experiments', 'gymnasium')]; print(','.join(bad))"
    )
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True).stdout.strip()  # fmt: skip
    assert loaded == ""

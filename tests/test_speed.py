"""Joint-speed reports against Table 4.2 (sim/robot/speed.py)."""

from __future__ import annotations

import numpy as np
import pytest

from sim.robot.speed import speed_violations


def test_speed_violations_name_the_joint_count_and_peak() -> None:
    qd = np.zeros((50, 6))
    qd[20:23, 1] = np.deg2rad([160.0, 200.0, 155.0])  # J2 limit 150 deg/s
    qd[40, 5] = -np.deg2rad(320.0)  # J6 limit 330 deg/s: fine
    violations = speed_violations(qd)
    assert len(violations) == 1
    assert violations[0].joint == 2
    assert violations[0].samples == 3
    assert violations[0].first_sample == 20
    assert violations[0].peak_speed == pytest.approx(np.deg2rad(200.0))
    assert "J2" in str(violations[0])

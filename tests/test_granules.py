"""Granule placement helpers (sim/granules.py)."""

from __future__ import annotations

import numpy as np

from sim import granules, tools


def test_cavity_lattice_packs_without_overlap_inside_the_wall() -> None:
    radius, inner = 0.004, tools.VESSEL.inner_radius
    points = granules.cavity_lattice(inner, tools.VESSEL.bottom, radius, 150)
    assert points.shape == (150, 3)
    gaps = np.linalg.norm(points[:, None] - points[None], axis=2) + np.eye(150)
    assert gaps.min() >= 2 * radius
    assert np.hypot(points[:, 0], points[:, 1]).max() <= inner - radius
    assert points[:, 2].min() >= tools.VESSEL.bottom + radius

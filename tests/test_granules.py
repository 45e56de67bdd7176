"""Granule placement helpers (sim/world/granules.py)."""

from __future__ import annotations

import numpy as np

from sim.world import granules, props


def test_cavity_lattice_packs_without_overlap_inside_the_wall() -> None:
    radius, inner = 0.004, props.VESSEL.inner_radius
    points = granules.cavity_lattice(inner, props.VESSEL.bottom, radius, 150)
    assert points.shape == (150, 3)
    gaps = np.linalg.norm(points[:, None] - points[None], axis=2) + np.eye(150)
    assert gaps.min() >= 2 * radius
    assert np.hypot(points[:, 0], points[:, 1]).max() <= inner - radius
    assert points[:, 2].min() >= props.VESSEL.bottom + radius

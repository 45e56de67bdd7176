"""Prop dimensions (sim/world/props.py)."""

from __future__ import annotations

import pytest

from sim.world import props


def test_dimensions_follow_the_shared_conventions() -> None:
    assert props.VESSEL.outer_radius == 0.035 and props.VESSEL.height == 0.09
    assert props.VESSEL.inner_radius == pytest.approx(0.031)
    assert props.JAR.radius == 0.04 and props.JAR.height == 0.08
    assert props.SPOON.length == 0.16 and props.SPOON.bowl_radius == 0.018
    assert props.KNIFE.blade_length == 0.10 and props.KNIFE.handle_length == 0.10
    assert (props.TOAST.size_x, props.TOAST.size_y, props.TOAST.thickness) == (0.1, 0.1, 0.012)
    assert props.GRANULE.radius < props.VESSEL.inner_radius / 4

"""Table layout: regions, separated placements, fixed jar places, all within the RV-2A's reach."""

import numpy as np
import pytest

from sim.poses import tool_pose
from sim.robot.grasps import KNIFE_TOOL, SPOON_TOOL, VESSEL_A
from sim.robot.kinematics import reachable
from sim.world.layout import (
    COFFEE_AREA,
    COFFEE_JAR_PLACES,
    JAM_JAR_REGION,
    JAM_REGION,
    JAM_TOAST_REGION,
    JAM_TOAST_YAW,
    POURING_REGION,
    POURING_SEPARATION,
    VESSEL_A_REGION,
    Rectangle,
    sample_separated,
)
from sim.world.props import JAR, VESSEL


def _corners(region: Rectangle) -> np.ndarray:
    return np.array([[x, y] for x in (region.x_min, region.x_max)
                     for y in (region.y_min, region.y_max)] + [region.centre])


def test_rectangle_contains_its_samples_and_refuses_empty():
    region = Rectangle(0.1, 0.2, -0.1, 0.3)
    rng = np.random.default_rng(0)
    points = np.array([region.sample(rng) for _ in range(200)])
    assert region.contains(points).all()
    assert not region.contains(np.array([0.25, 0.0]))
    assert region.centre == pytest.approx((0.15, 0.1))
    with pytest.raises(ValueError, match="empty"):
        Rectangle(0.2, 0.1, 0.0, 1.0)


def test_separated_samples_keep_their_distance():
    rng = np.random.default_rng(1)
    for _ in range(30):
        points = sample_separated(POURING_REGION, 5, POURING_SEPARATION, rng)
        distances = np.linalg.norm(points[:, None] - points[None], axis=-1)
        assert distances[~np.eye(5, dtype=bool)].min() >= POURING_SEPARATION
        assert POURING_REGION.contains(points).all()


def test_impossible_layouts_say_so():
    with pytest.raises(ValueError, match="could not place 5 objects"):
        sample_separated(Rectangle(0.0, 0.05, 0.0, 0.05), 5, 0.1, np.random.default_rng(0))


def test_coffee_area_is_the_dissertations_and_clear_of_the_jars():
    assert COFFEE_AREA.x_max - COFFEE_AREA.x_min == pytest.approx(0.21)
    assert COFFEE_AREA.y_max - COFFEE_AREA.y_min == pytest.approx(0.21)
    corners = _corners(COFFEE_AREA)
    for name, (x, y, z, yaw) in COFFEE_JAR_PLACES.items():
        assert z == 0.0 and yaw == 0.0
        nearest = np.hypot(np.clip(x, COFFEE_AREA.x_min, COFFEE_AREA.x_max) - x,
                           np.clip(y, COFFEE_AREA.y_min, COFFEE_AREA.y_max) - y)
        assert nearest > JAR.radius + VESSEL.outer_radius, name
        assert not COFFEE_AREA.contains(corners[:1] * 0 + [x, y]).any()
    places = np.array([p[:2] for p in COFFEE_JAR_PLACES.values()])
    gaps = np.linalg.norm(places[:, None] - places[None], axis=-1)
    assert gaps[~np.eye(3, dtype=bool)].min() > 2 * JAR.radius


@pytest.mark.parametrize("z, pitch, shift", [(0.0, 0.0, 0.0), (0.13, 0.0, 0.0), (0.13, 0.0, 0.1),
                                             (0.17, np.radians(120.0), 0.07)])
def test_vessel_a_is_reachable_over_the_pouring_region(z, pitch, shift):
    # Vessel A stands anywhere in the region; it hovers up to 0.1 m and pours 0.07 m beyond a
    # target in +x (its lip towards -x).
    points = _corners(POURING_REGION) + [shift, 0.0]
    if shift == 0.0:  # where vessel A itself stands
        points = np.concatenate([points, _corners(VESSEL_A_REGION)])
    poses = np.array([tool_pose([x, y, z], np.pi, pitch) for x, y in points])
    report = reachable(poses, VESSEL_A.tool_in_flange)
    assert report.all_reachable, report.summary()


def test_the_coffee_jars_can_be_scooped_from_with_the_spoon():
    from sim.demonstrators.coffee import HANDLE_YAW

    poses = [tool_pose([x, y, z], HANDLE_YAW, np.radians(pitch))
             for x, y, _, _ in COFFEE_JAR_PLACES.values()
             for z, pitch in ((0.055, -48.0), (0.055, -40.0), (0.105, -15.0))]
    report = reachable(np.array(poses), SPOON_TOOL.tool_in_flange)
    assert report.all_reachable, report.summary()


def test_the_knife_reaches_the_jam_regions():
    from sim.demonstrators.jam import HANDLE_YAW

    flat = [tool_pose([x, y, 0.015], HANDLE_YAW + yaw, np.radians(-4.0))
            for x, y in _corners(JAM_TOAST_REGION) for yaw in (-JAM_TOAST_YAW, JAM_TOAST_YAW)]
    dip = [tool_pose([x, y, z], HANDLE_YAW, np.radians(pitch))
           for x, y in _corners(JAM_JAR_REGION) for z, pitch in ((0.06, -60.0), (0.12, -35.0))]
    dip += [tool_pose([x, y, 0.018], HANDLE_YAW, np.radians(-20.0))  # the resting knife
            for x, y in _corners(JAM_REGION)]
    report = reachable(np.array(flat + dip), KNIFE_TOOL.tool_in_flange)
    assert report.all_reachable, report.summary()


def test_placement_regions_per_object():
    from sim.world.layout import placement_region

    assert placement_region("jam", "toast") is JAM_TOAST_REGION
    assert placement_region("jam", "jar") is JAM_JAR_REGION
    assert placement_region("coffee", "B") is COFFEE_AREA
    assert placement_region("pouring", "E") is POURING_REGION
    with pytest.raises(ValueError, match="jam:toast"):
        placement_region("coffee", "C")


def test_one_region_per_object():
    near, far = Rectangle(0.0, 0.1, 0.0, 0.1), Rectangle(1.0, 1.1, 0.0, 0.1)
    points = sample_separated([near, far, near], 3, 0.02, np.random.default_rng(2))
    assert near.contains(points[[0, 2]]).all() and far.contains(points[1])
    with pytest.raises(ValueError, match="2 regions for 3 objects"):
        sample_separated([near, far], 3, 0.02, np.random.default_rng(2))


def test_segment_distance_hand_cases():
    from sim.world.layout import segment_distance

    assert segment_distance([0.0, 1.0], [-1.0, 0.0], [1.0, 0.0]) == pytest.approx(1.0)
    assert segment_distance([3.0, 4.0], [-1.0, 0.0], [0.0, 0.0]) == pytest.approx(5.0)
    assert segment_distance([2.0, 0.0], [1.0, 1.0], [1.0, 1.0]) == pytest.approx(np.sqrt(2.0))

"""The pouring demonstrator: labels agree with the motion, Table 4.6, reach, determinism."""

import itertools

import numpy as np
import pytest

from sim.demonstrators.labels import actions, label_runs
from sim.demonstrators.motion import path_length
from sim.demonstrators.pouring import (
    POUR_YAW,
    choose_order,
    pouring,
    pouring_demonstration,
    route_length,
    sample_pouring_environment,
)
from sim.demonstrators.profiles import TIDY
from sim.poses import rotate, tilt_angle, tool_axis
from sim.robot.grasps import VESSEL_A
from sim.robot.kinematics import reachable
from sim.world.props import GRANULE, VESSEL

TARGETS = {2: ("B", "C"), 3: ("B", "C", "D"), 4: ("B", "C", "D", "E")}
# Table 4.6: mean path length (m) and demonstration time (s).
TABLE_4_6 = {
    (2, "same"): (1.017, 3.450),
    (2, "arbitrary"): (0.973, 3.452),
    (3, "same"): (1.436, 4.900),
    (3, "arbitrary"): (1.320, 4.569),
    (4, "same"): (1.776, 6.396),
    (4, "arbitrary"): (1.523, 5.856),
}
FLOW_TILT = np.radians(90.0)  # granules flow past ~90-110 degrees (issue 3)
LIP = np.array([VESSEL.outer_radius, 0.0, VESSEL.height])


@pytest.fixture(scope="module")
def demos():
    return {
        (cups, order): pouring(TARGETS[cups], order, 4, np.random.default_rng(cups), profile="tidy")
        for cups in TARGETS
        for order in ("same", "arbitrary")
    }


def test_every_demo_pours_into_exactly_its_targets(demos):
    for (cups, order), group in demos.items():
        for demo in group:
            done = actions(demo)
            assert [a for a, _ in done] == ["pour"] * cups
            if order == "same":
                assert [t for _, t in done] == list(TARGETS[cups])
            else:
                assert sorted(t for _, t in done) == list(TARGETS[cups])
            assert demo.object_names == ("B", "C", "D", "E")
            assert demo.rate == 30.0


def test_the_tilt_passes_the_flow_angle_only_inside_pour_labels(demos):
    for group in demos.values():
        for demo in group:
            tilt = tilt_angle(demo.poses[:, 3:])
            outside = demo.labels == ""
            assert tilt[outside].max() < np.radians(60.0)
            peaks = []
            for run in label_runs(demo.labels):
                held = tilt[run.start : run.end + 1] > FLOW_TILT
                peaks.append(tilt[run.start : run.end + 1].max())
                assert held.sum() >= 6  # tipped past the flow angle for 0.2 s or more
            # Shared out: each pour tips further, the last one empties vessel A.
            assert np.radians(96.0) < peaks[0] and peaks[-1] > np.radians(115.0)
            assert max(peaks) < np.radians(130.0)
            assert (np.diff(peaks) > 0).all()


def test_the_lip_is_over_the_target_opening_while_tipped(demos):
    for group in demos.values():
        for demo in group:
            tilt = tilt_angle(demo.poses[:, 3:])
            lip = demo.poses[:, :3] + rotate(
                demo.poses[:, 3:], np.broadcast_to(LIP, (demo.length, 3))
            )
            for run in label_runs(demo.labels):
                target = np.array(demo.objects[run.target][:2])
                tipped = np.arange(run.start, run.end + 1)[
                    tilt[run.start : run.end + 1] > FLOW_TILT
                ]
                off_centre = np.linalg.norm(lip[tipped, :2] - target, axis=1)
                # past level the person draws the lip back towards themselves while A empties
                # through its whole opening (Profile.empty_shift, tidy and lab): by that much
                drawn = TIDY.empty_shift * np.clip(tilt[tipped] - 0.5 * np.pi, 0.0, None) / (
                    np.pi / 6)
                assert (off_centre - drawn).max() < VESSEL.inner_radius - GRANULE.radius
                assert (lip[tipped, 2] > VESSEL.height).all()


def test_the_pouring_side_is_the_same_in_the_world(demos):
    directions = []
    for group in demos.values():
        for demo in group:
            tilt = tilt_angle(demo.poses[:, 3:])
            lip_axis = tool_axis(demo.poses[tilt > FLOW_TILT, 3:], 2)[:, :2]  # the opening
            directions.append(np.arctan2(lip_axis[:, 1], lip_axis[:, 0]))
    spread = np.angle(np.exp(1j * (np.concatenate(directions) - POUR_YAW)))
    assert np.abs(spread).max() < np.radians(20.0)


def test_vessel_a_clears_the_other_rims_while_carried(demos):
    for group in demos.values():
        for demo in group:
            bottom = demo.poses[:, :3]
            for name, (x, y, _, _) in demo.objects.items():
                near = np.linalg.norm(bottom[:, :2] - [x, y], axis=1) < 2 * VESSEL.outer_radius
                assert (bottom[near, 2] > VESSEL.height).all(), name


def test_starts_and_ends_standing_at_its_place(demos):
    for group in demos.values():
        for demo in group:
            for pose in (demo.poses[0], demo.poses[-1]):
                assert abs(pose[2]) < 0.004 and tilt_angle(pose[3:]) < np.radians(1.0)
            assert np.linalg.norm(demo.poses[0, :2] - demo.poses[-1, :2]) < 0.015


def test_every_sample_is_reachable_by_the_rv2a(demos):
    for (cups, order), group in demos.items():
        for index, demo in enumerate(group):
            report = reachable(demo.poses, VESSEL_A.tool_in_flange)
            assert report.all_reachable, f"{cups} {order} #{index}: {report.summary()}"


def test_table_4_6_calibration():
    measured = {}
    for (cups, order), (length, duration) in TABLE_4_6.items():
        group = pouring(TARGETS[cups], order, 40, np.random.default_rng(100 + cups), profile="tidy")
        measured[cups, order] = (
            np.mean([path_length(d.poses[:, :3]) for d in group]),
            np.mean([d.duration for d in group]),
        )
        assert measured[cups, order][0] == pytest.approx(length, rel=0.15), (cups, order)
        assert measured[cups, order][1] == pytest.approx(duration, rel=0.15), (cups, order)
    for cups in (3, 4):  # clearly apart in Table 4.6 (2 cups: 4 %, see the paired test)
        assert measured[cups, "arbitrary"][0] < measured[cups, "same"][0], cups


@pytest.mark.parametrize("cups", [2, 3, 4])
def test_arbitrary_order_is_shorter_on_the_same_tables(cups):
    rng = np.random.default_rng(200 + cups)
    lengths = {"same": [], "arbitrary": []}
    for _ in range(40):
        env = sample_pouring_environment(rng)
        for order in lengths:
            sequence = choose_order(env, TARGETS[cups], order, rng)
            demo = pouring_demonstration(env, sequence, rng, hesitant=order == "same",
                                         profile="tidy")
            lengths[order].append(path_length(demo.poses[:, :3]))
    assert np.mean(lengths["arbitrary"]) < np.mean(lengths["same"])


def test_arbitrary_order_is_usually_the_shortest_route():
    rng = np.random.default_rng(7)
    shortest = 0
    for _ in range(200):
        env = sample_pouring_environment(rng)
        chosen = choose_order(env, TARGETS[4], "arbitrary", rng)
        best = min(route_length(env, o) for o in itertools.permutations(TARGETS[4]))
        shortest += route_length(env, chosen) == pytest.approx(best)
    assert 0.75 < shortest / 200 < 0.97


def test_same_seed_same_demonstrations_other_seed_other():
    a = pouring(("B", "C"), "same", 2, np.random.default_rng(11))
    b = pouring(("B", "C"), "same", 2, np.random.default_rng(11))
    c = pouring(("B", "C"), "same", 2, np.random.default_rng(12))
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x.poses, y.poses)
        np.testing.assert_array_equal(x.labels, y.labels)
        assert dict(x.objects) == dict(y.objects)
    assert not np.array_equal(a[0].poses[:50], c[0].poses[:50])


def test_bad_requests_are_refused():
    with pytest.raises(ValueError, match="explicit numpy.random.Generator"):
        pouring(("B", "C"), "same", 1)
    with pytest.raises(ValueError, match="order must be one of"):
        pouring(("B", "C"), "random", 1, np.random.default_rng(0))
    with pytest.raises(ValueError, match="no vessel 'F'"):
        pouring(("B", "F"), "same", 1, np.random.default_rng(0))
    with pytest.raises(ValueError, match="distinct"):
        pouring(("B", "B"), "same", 1, np.random.default_rng(0))
    with pytest.raises(ValueError, match="count"):
        pouring(("B", "C"), "same", 0, np.random.default_rng(0))


def test_nothing_stands_on_the_side_vessel_a_is_grasped_from():
    rng = np.random.default_rng(17)
    for _ in range(100):
        env = sample_pouring_environment(rng)
        a = np.array(env.vessel_a)
        for x, y, _, _ in env.objects.values():
            beside = (a[1] < y < a[1] + 0.21) and abs(x - a[0]) < VESSEL.outer_radius + 0.06
            assert not beside  # the wrist comes down on world +y of A (lip towards -x)


def test_emptying_a_draws_the_lip_back_past_level_for_lab_and_tidy_people():
    from sim.demonstrators.pouring import _emptying
    from sim.demonstrators.profiles import LAB, TIDY, Profile

    assert TIDY.empty_shift == LAB.empty_shift  # tidy people empty A as the lab's (issue 26)
    PLAIN = Profile("plain")  # without the technique the lip stays where it is

    lip, yaw = np.array([0.3, -0.1, 0.12]), np.pi + 0.2
    lip_direction = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    for tilt in np.radians([60.0, 90.0, 120.0]):
        np.testing.assert_array_equal(_emptying(lip, yaw, tilt, PLAIN), lip)
    np.testing.assert_array_equal(_emptying(lip, yaw, np.radians(80.0), LAB), lip)
    drawn = _emptying(lip, yaw, np.radians(120.0), LAB) - lip
    assert LAB.empty_shift > 0.0
    np.testing.assert_allclose(drawn, -LAB.empty_shift * lip_direction, atol=1e-12)
    half = _emptying(lip, yaw, np.radians(105.0), LAB) - lip
    np.testing.assert_allclose(half, 0.5 * drawn, atol=1e-12)


def test_lab_and_tidy_people_share_a_evenly_by_the_outflow_curve_plain_over_the_band():
    from sim.demonstrators.pouring import _OUTFLOW, _SHARE_TILT, pour_tilt
    from sim.demonstrators.profiles import LAB, TIDY, Profile

    assert TIDY.even_shares and LAB.even_shares
    PLAIN = Profile("plain")  # without even shares: spread over the band
    degrees, shares = np.array(_OUTFLOW).T
    for count in (2, 3, 4):
        lab = [pour_tilt(k, count, np.random.default_rng(k), LAB) for k in range(count - 1)]
        tidy = [pour_tilt(k, count, np.random.default_rng(k), PLAIN) for k in range(count - 1)]
        for k, (ours, theirs) in enumerate(zip(lab, tidy, strict=True)):
            even = np.radians(np.interp((k + 1) / count, shares, degrees))
            band = _SHARE_TILT[0] + (_SHARE_TILT[1] - _SHARE_TILT[0]) * (k + 1) / count
            assert abs(ours - even) <= LAB.share_jitter + 1e-12  # k/n of A has run out
            assert abs(theirs - band) <= PLAIN.share_jitter + 1e-12
        assert np.all(np.diff(lab) > 0.0)  # further at each pour
    # four cups: the third pour goes to where three quarters have run out, past 105 deg
    third = pour_tilt(2, 4, np.random.default_rng(0), LAB.scaled(0.0))
    assert np.degrees(third) == pytest.approx(105.0 + 9.0 * 10.0 / 35.0)


def test_lab_people_lift_a_clear_of_its_neighbours():
    """Lab people lift A only 50-80 mm, under the rims: beside a neighbour they lift it over
    the rims first (without that rule 9 of 180 such demonstrations ran A's bottom into one)."""
    from sim.demonstrators.profiles import LAB
    from sim.demonstrators.tracker import world_from_tracker

    for cups, targets in TARGETS.items():
        for order in ("same", "arbitrary"):
            for demo in pouring(targets, order, 30, np.random.default_rng([7, cups, len(order)]),
                                profile="lab"):
                bottom = world_from_tracker(np.asarray(demo.poses), LAB)[:, :3]  # the world
                for name, (x, y, _, _) in demo.objects.items():
                    near = np.linalg.norm(bottom[:, :2] - [x, y], axis=1) < 2 * VESSEL.outer_radius
                    assert (bottom[near, 2] > VESSEL.height).all(), (cups, order, name)


def test_vessel_a_never_goes_through_the_table():
    """Lab people lift A off the table before they carry it (Profile.lift_stop): passed
    through as a via point, the pick-up of v4's higher carries dipped A up to 24 mm into it."""
    import dataclasses

    from sim.demonstrators.profiles import LAB

    for profile in ("lab", "tidy"):
        for cups, targets in TARGETS.items():
            for demo in pouring(targets, "arbitrary", 12, np.random.default_rng(cups),
                                profile=profile):
                assert demo.poses[:, 2].min() > -0.003  # the tracker's error, no more
    through = dataclasses.replace(LAB, lift_stop=False)
    lows = [demo.poses[:, 2].min() for cups, targets in TARGETS.items()
            for demo in pouring(targets, "arbitrary", 40, np.random.default_rng(cups),
                                profile=through)]
    assert min(lows) < -0.01  # the rule is what keeps A above the table


def _shakes(tilt: np.ndarray, threshold: float) -> int:
    """How often ``tilt`` (rad) rises again by ``threshold`` after falling by it."""
    count, peak, trough, falling = 0, tilt[0], tilt[0], False
    for value in tilt[1:]:
        if not falling:
            peak = max(peak, value)
            if peak - value > threshold:
                falling, trough = True, value
        else:
            trough = min(trough, value)
            if value - trough > threshold:
                count, falling, peak = count + 1, False, value
    return count


def test_only_the_pour_that_empties_a_ends_in_shakes():
    import dataclasses

    from sim.demonstrators.profiles import Spread, fixed

    shaky = dataclasses.replace(TIDY, name="shaky", shake=1.0, shakes=fixed(3),
                                shake_angle=Spread(np.radians(4.0), np.radians(5.0)),
                                shake_time=fixed(0.2))
    for demo in pouring(("B", "C", "D"), "same", 4, np.random.default_rng(3), profile=shaky):
        tilt = tilt_angle(np.asarray(demo.poses)[:, 3:])
        pours = [run for run in label_runs(demo.labels) if run.action == "pour"]
        counts = [_shakes(tilt[run.start:run.end + 1], np.radians(1.5)) for run in pours]
        assert counts[:-1] == [0] * (len(pours) - 1)  # partial pours: no shake
        assert counts[-1] >= 2  # the last, emptying A: the person's shakes

"""Tests of sim.world.clearance: lifting move motions over the props in their way."""

from __future__ import annotations

import numpy as np
import pytest

from deduction.moves import hermite_curve
from sim.poses import rotate
from sim.task import replay
from sim.world import clearance
from sim.world import scene as scenes

_UPRIGHT = np.array([1.0, 0.0, 0.0, 0.0])
_POINT = np.zeros((1, 3))  # a tool that is a single point at its frame's origin


def _line(length: int, x0: float, x1: float, z: float) -> np.ndarray:
    poses = np.zeros((length, 7))
    poses[:, 0] = np.linspace(x0, x1, length)
    poses[:, 2] = z
    poses[:, 3:] = _UPRIGHT
    return poses


def _box(name: str, x0: float, x1: float, top: float) -> clearance.PropBox:
    return clearance.PropBox(name, (x0, -0.05, 0.0), (x1, 0.05, top))


def test_move_ranges_are_the_samples_outside_the_delicate_motions() -> None:
    assert clearance.move_ranges(20, [(3, 5), (6, 9), (15, 19)]) == [(0, 2), (10, 14)]
    assert clearance.move_ranges(5, []) == [(0, 4)]
    assert clearance.move_ranges(5, [(0, 4)]) == []
    with pytest.raises(ValueError, match="outside samples"):
        clearance.move_ranges(5, [(3, 5)])
    with pytest.raises(ValueError, match="overlaps"):
        clearance.move_ranges(10, [(2, 5), (4, 7)])


def test_plateau_starts_flat_at_fixed_poses_and_reaches_one() -> None:
    profile = clearance.plateau(21, before=True, after=True)
    assert profile.max() == pytest.approx(1.0)
    assert profile[10] == pytest.approx(1.0)
    assert profile[0] < 0.1 and profile[-1] < 0.1  # one sample after a fixed pose
    assert np.all(np.diff(profile[:6]) > 0)  # rising, then flat
    resting = clearance.plateau(21, before=False, after=False)
    assert resting[0] == 0.0 and resting[-1] == 0.0  # the tool rests on those samples


def test_a_move_through_a_prop_is_lifted_over_it_and_delicate_samples_stay() -> None:
    poses = _line(40, 0.0, 1.0, 0.01)
    delicate = [(0, 4), (35, 39)]
    obstacle = _box("E", 0.45, 0.55, 0.09)
    lifted = clearance.lift_moves(poses, delicate, _POINT, [obstacle], clearance=0.02)
    assert lifted.moves == ((5, 34),)
    assert lifted.lifts[0] > 0.1 - 0.01 and not lifted.capped[0]
    np.testing.assert_array_equal(lifted.poses[:5], poses[:5])
    np.testing.assert_array_equal(lifted.poses[35:], poses[35:])
    np.testing.assert_array_equal(lifted.poses[:, [0, 1, 3, 4, 5, 6]],
                                  poses[:, [0, 1, 3, 4, 5, 6]])  # only z changes
    over = (lifted.poses[:, 0] >= 0.45 - 0.02) & (lifted.poses[:, 0] <= 0.55 + 0.02)
    assert np.all(lifted.poses[over, 2] >= 0.09 + 0.02 - 1e-12)
    # C1 where the move meets a delicate motion: the first step changes by a small fraction
    step_before, step_after = np.diff(poses[4:6, 2])[0], np.diff(lifted.poses[4:6, 2])[0]
    assert abs(step_after - step_before) < 0.05 * lifted.lifts[0]


def test_a_background_piece_that_runs_into_a_movable_prop_is_lifted_as_a_move() -> None:
    poses = _line(40, 0.0, 1.0, 0.05)
    delicate = [(0, 4), (15, 25), (35, 39)]  # 15-25 on the background, through E at x 0.5
    prop = _box("E", 0.45, 0.55, 0.09)
    kept = clearance.lift_moves(poses, delicate, _POINT, [prop], clearance=0.02)
    assert kept.freed == () and kept.moves == ((5, 14), (26, 34))
    np.testing.assert_array_equal(kept.poses[15:26], poses[15:26])  # a delicate motion stays
    lifted = clearance.lift_moves(poses, delicate, _POINT, [prop], clearance=0.02,
                                  on_background=[(15, 25)])
    assert lifted.freed == ((15, 25),) and lifted.moves == ((5, 34),)
    over = (poses[:, 0] >= 0.45) & (poses[:, 0] <= 0.55)
    assert np.all(lifted.poses[over, 2] >= 0.09 + 0.02 - 1e-9)  # over E's top
    fixed = clearance.lift_moves(poses, delicate, _POINT, [prop], clearance=0.02,
                                 on_background=[(15, 25)], fixed=("E",))
    assert fixed.freed == ()  # a prop fixed to the world: the piece may act on it
    np.testing.assert_array_equal(fixed.poses[15:26], poses[15:26])
    clear = clearance.lift_moves(_line(40, 0.0, 1.0, 0.2), delicate, _POINT, [prop],
                                 clearance=0.02, on_background=[(15, 25)])
    assert clear.freed == ()  # high over E: in nothing's way
    grazing = clearance.lift_moves(_line(40, 0.0, 1.0, 0.1), delicate, _POINT, [prop],
                                   clearance=0.02, on_background=[(15, 25)])
    assert grazing.freed == ()  # 1 cm over E's top, within the clearance: not into it
    with pytest.raises(ValueError, match="must be delicate motions"):
        clearance.lift_moves(poses, delicate, _POINT, [prop], on_background=[(14, 25)])


def test_a_scene_frees_background_pieces_in_its_movable_props_only() -> None:
    from sim.world.layout import COFFEE_JAR_PLACES

    coffee = scenes.build_scene("coffee", {"B": (0.50, -0.05, 0.0, 0.0)},
                                fixed=COFFEE_JAR_PLACES, robot=False, granules=False)
    assert coffee.fixed_objects == frozenset(COFFEE_JAR_PLACES)  # the jars, not cup B
    assert scenes.build_scene("pouring", {"B": (0.3, -0.2, 0, 0), "C": (0.4, 0, 0, 0),
                                          "D": (0.3, 0.2, 0, 0), "E": (0.45, -0.3, 0, 0)},
                              robot=False, granules=False).fixed_objects == frozenset()
    boxes = {box.name: box for box in clearance.scene_obstacles(
        coffee.model, {name: coffee.object_body(name) for name in coffee.objects},
        {name: coffee.opening(name) for name in coffee.objects})}
    for name, freed in (("C", ()), ("B", ((10, 19),))):
        x, y = coffee.objects[name][:2]
        top = boxes[name].high[2]
        poses = np.tile(np.r_[x, y, top + 0.3, _UPRIGHT], (30, 1))
        poses[10:20, 2] = top - 0.005  # the spoon's bowl 5 mm below the prop's top
        lifted = clearance.lift_moves_in_scene(coffee, poses, [(10, 19)],
                                               on_background=[(10, 19)])
        assert lifted.freed == freed, name


def test_a_move_that_dips_below_the_table_is_lifted_to_its_top() -> None:
    # a pick-up from the rest pose on the table (z = 0) whose curve dips 6 cm into it before
    # the first delicate motion, as a cubic into a descending piece does
    poses = _line(30, 0.0, 0.3, 0.0)
    poses[:12, 2] = -0.06 * np.sin(np.linspace(0.0, np.pi, 12))
    poses[12:, 2] = 0.0
    delicate = [(12, 20)]
    lifted = clearance.lift_moves(poses, delicate, _POINT, [])
    assert lifted.lifts[0] >= 0.055
    assert lifted.poses[:12, 2].min() >= -0.06 * 0.35  # only the unsized ramp may dip
    sized = clearance.plateau(12, before=False, after=True) >= 0.3
    assert np.all(lifted.poses[:12][sized, 2] >= -1e-12)
    np.testing.assert_array_equal(lifted.poses[12:21], poses[12:21])
    # without the table the move stays as it is
    free = clearance.lift_moves(poses, delicate, _POINT, [], floor=None)
    np.testing.assert_array_equal(free.poses, poses)


def test_a_move_need_not_rise_above_its_own_ends_over_the_table() -> None:
    # the whole move 1 cm below the table top, ends included (the wrist's hull beside a
    # standing vessel): nothing to lift
    poses = _line(40, 0.0, 1.0, -0.01)
    lifted = clearance.lift_moves(poses, [(0, 4), (35, 39)], _POINT, [])
    assert lifted.lifts == (0.0,)
    # dipping further than its ends is lifted back to their level
    poses[15:25, 2] = -0.05  # on the plateau of the lift
    lifted = clearance.lift_moves(poses, [(0, 4), (35, 39)], _POINT, [])
    assert lifted.lifts[0] == pytest.approx(0.04)


def test_nothing_in_the_way_leaves_the_trajectory_as_it_is() -> None:
    poses = _line(40, 0.0, 1.0, 0.2)  # above the prop
    beside = clearance.PropBox("D", (0.45, 0.3, 0.0), (0.55, 0.4, 0.09))  # beside the path
    lifted = clearance.lift_moves(poses, [(0, 4), (35, 39)], _POINT,
                                  [_box("E", 0.45, 0.55, 0.09), beside])
    np.testing.assert_array_equal(lifted.poses, poses)
    assert lifted.lifts == (0.0,)


def test_the_object_worked_on_at_a_move_end_is_no_obstacle_of_that_move() -> None:
    poses = _line(40, 0.0, 0.5, 0.05)  # ends inside the prop's box, below its top: a pour
    worked_on = _box("B", 0.45, 0.55, 0.09)
    lifted = clearance.lift_moves(poses, [(0, 4), (35, 39)], _POINT, [worked_on])
    np.testing.assert_array_equal(lifted.poses, poses)
    above = _line(40, 0.0, 0.6, 0.0)  # over the prop from sample 28 on
    above[34:, 2] = 0.2  # arrives above the prop, coming through it low
    lifted = clearance.lift_moves(above, [(0, 4), (35, 39)], _POINT, [worked_on])
    assert lifted.lifts[0] > 0.0


def test_a_tool_enters_a_hollow_object_worked_on_over_its_rim() -> None:
    # a jar (rim 0.08 m, opening 0.036 m) worked on at the move's end: the tool arrives at its
    # centre just below the rim, and on the way it crossed the rim lower still (the spoon
    # lost its first scoop so: coffee task 1, tidy people, 7 of 20 new environments)
    poses = _line(40, 0.0, 0.5, 0.07)
    poses[:, 0] = np.minimum(np.linspace(0.0, 0.75, 40), 0.5)  # over the centre from 27 on
    solid = clearance.PropBox("C", (0.46, -0.04, 0.0), (0.54, 0.04, 0.08))
    hollow = clearance.PropBox("C", solid.low, solid.high, opening=0.036)
    delicate = [(0, 4), (35, 39)]
    assert clearance.lift_moves(poses, delicate, _POINT, [solid]).lifts == (0.0,)
    lifted = clearance.lift_moves(poses, delicate, _POINT, [hollow], clearance=0.02)
    assert lifted.lifts[0] > 0.0
    out = lifted.poses
    over_rim = ((out[:, 0] >= 0.46 - 0.02) & (np.abs(out[:, 0] - 0.5) > 0.036)
                & (np.arange(40) >= 5) & (np.arange(40) < 35))
    assert over_rim.any() and np.all(out[over_rim, 2] >= 0.08 + 0.02 - 1e-12)
    np.testing.assert_array_equal(out[35:], poses[35:])  # the piece inside it stays
    # coming over the rim high already, nothing to lift
    high = poses.copy()
    high[5:35, 2] = 0.15
    assert clearance.lift_moves(high, delicate, _POINT, [hollow]).lifts == (0.0,)


def test_a_pick_up_beside_a_prop_rises_before_it_goes_sideways() -> None:
    # from the rest pose on the table (sample 0) past a prop that stands right beside it:
    # lifted only where the lift has risen, the tool used to cross the prop's corner low
    poses = _line(40, 0.0, 1.0, 0.0)
    poses[:, 2] = np.linspace(0.0, 0.15, 40)  # rising along the way, as a timed move does
    neighbour = _box("C", 0.04, 0.14, 0.09)
    lifted = clearance.lift_moves(poses, [(35, 39)], _POINT, [neighbour], clearance=0.02)
    assert lifted.moves == ((0, 34),) and lifted.lifts[0] > 0.0
    out = lifted.poses
    over = (out[:, 0] >= 0.04 - 0.02) & (out[:, 0] <= 0.14 + 0.02)
    assert over.any() and np.all(out[over, 2] >= 0.09 + 0.02 - 1e-12)  # over it at every sample
    np.testing.assert_array_equal(out[0], poses[0])  # the rest pose and the piece stay
    np.testing.assert_array_equal(out[35:], poses[35:])
    share = clearance.sideways_share(clearance.plateau(35, before=False, after=True),
                                     before=False, after=True)
    assert share[0] == 0.0 and share[-1] == 1.0 and np.all(np.diff(share) >= 0)
    # the same path with the prop elsewhere keeps its timing sideways: nothing to rise for
    away = clearance.lift_moves(poses, [(35, 39)], _POINT, [_box("C", 2.0, 2.1, 0.09)])
    np.testing.assert_array_equal(away.poses, poses)


def test_a_long_tool_reaching_over_a_prop_at_the_move_end_does_not_work_on_it() -> None:
    # a long spoon: its bowl (the frame's origin) low, its handle 25 cm back and 10 cm up; the
    # move ends with the bowl at x = 0.6 and the handle over the cup at 0.30-0.38, high above it
    spoon = np.array([[0.0, 0.0, 0.0], [-0.25, 0.0, 0.10]])
    poses = _line(40, 0.0, 0.6, 0.05)
    poses[35:, 0] = 0.6
    cup = _box("B", 0.30, 0.38, 0.09)
    lifted = clearance.lift_moves(poses, [(0, 4), (35, 39)], spoon, [cup], clearance=0.02)
    assert lifted.lifts[0] > 0.0  # the move before it ran the bowl through the cup's rim
    world_x = lifted.poses[:, 0]
    over = (world_x >= 0.30 - 0.02) & (world_x <= 0.38 + 0.02) & (np.arange(40) < 35)
    assert np.all(lifted.poses[over, 2] >= 0.09 + 0.02 - 1e-12)
    # with the bowl in the cup at the end, the cup is the object worked on
    into = poses.copy()
    into[30:, 0] = 0.34
    kept = clearance.lift_moves(into, [(0, 4), (35, 39)], spoon, [cup], clearance=0.02)
    assert kept.lifts == (0.0,)


_WRIST = np.array([[0.0, -0.15, 0.02], [0.0, -0.10, 0.08]])  # beside the tool, as A is held


def test_the_wrist_beside_the_tool_is_passed_over_a_prop_too() -> None:
    # the tool's path passes beside the prop; the wrist's runs through it
    poses = _line(40, 0.0, 1.0, 0.0)
    beside = clearance.PropBox("D", (0.45, -0.17, 0.0), (0.55, -0.08, 0.09))
    delicate = [(0, 4), (35, 39)]
    assert clearance.lift_moves(poses, delicate, _POINT, [beside]).lifts == (0.0,)
    lifted = clearance.lift_moves(poses, delicate, _POINT, [beside], wrist=_WRIST)
    assert lifted.lifts[0] > 0.0
    over = (lifted.poses[:, 0] >= 0.45 - 0.02) & (lifted.poses[:, 0] <= 0.55 + 0.02)
    assert np.all(lifted.poses[over, 2] + _WRIST[:, 2].min() >= 0.09 + 0.02 - 1e-12)


def test_the_wrist_is_passed_over_the_object_worked_on_at_the_move_end() -> None:
    # the tool ends in B (worked on, never in its own way); on the way the wrist, low beside
    # it, crosses B's wall (the RV-2A's link5 struck B's rim so and threw 69 granules out)
    poses = _line(40, 0.0, 0.5, 0.05)
    poses[:, 1] = np.linspace(0.15, 0.0, 40)  # coming in sideways: the wrist sweeps over B
    worked_on = clearance.PropBox("B", (0.3, -0.05, 0.0), (0.55, 0.05, 0.09))
    delicate = [(0, 4), (35, 39)]
    assert clearance.lift_moves(poses, delicate, _POINT, [worked_on]).lifts == (0.0,)
    lifted = clearance.lift_moves(poses, delicate, _POINT, [worked_on], wrist=_WRIST)
    assert lifted.lifts[0] > 0.0


def test_the_wrist_of_the_rv2a_stands_beside_vessel_a() -> None:
    objects = {"B": (0.3, -0.2, 0.0, 0.3), "C": (0.4, 0.0, 0.0, 0.0),
               "D": (0.3, 0.2, 0.0, 0.0), "E": (0.45, -0.3, 0.0, 0.0)}
    with_robot = scenes.build_scene("pouring", objects, granules=False)
    wrist = clearance.wrist_corners(with_robot.model, with_robot.tool_body)
    tool = clearance.tool_corners(with_robot.model, with_robot.tool_body)
    off_axis = np.hypot(wrist[:, 0], wrist[:, 1])
    # held from the side at mid-height (sim/robot/grasps.py): beyond A's wall, at A's height
    assert off_axis.min() > np.abs(tool[:, :2]).max()
    assert wrist[:, 2].min() < 0.09 and wrist[:, 2].max() > 0.0
    without = scenes.build_scene("pouring", objects, robot=False, granules=False)
    assert clearance.wrist_corners(without.model, without.tool_body).shape == (0, 3)


def test_a_move_between_two_pieces_keeps_its_sideways_timing() -> None:
    share = clearance.sideways_share(clearance.plateau(30, before=True, after=True),
                                     before=True, after=True)
    np.testing.assert_array_equal(share, np.ones(30))


def test_a_move_too_short_for_a_smooth_rise_is_not_lifted() -> None:
    poses = _line(40, 0.0, 1.0, 0.0)
    short = (17, 17 + clearance.MIN_LIFTED_SAMPLES - 2)  # the samples between two pieces
    lifted = clearance.lift_moves(poses, [(0, short[0] - 1), (short[1] + 1, 39)], _POINT,
                                  [_box("E", 0.4, 0.6, 0.09)])
    assert lifted.moves == (short,) and lifted.lifts == (0.0,)
    np.testing.assert_array_equal(lifted.poses, poses)


def test_the_lift_is_capped() -> None:
    poses = _line(40, 0.0, 1.0, 0.0)
    tower = _box("E", 0.45, 0.55, 1.0)
    lifted = clearance.lift_moves(poses, [(0, 4), (35, 39)], _POINT, [tower])
    assert lifted.capped == (True,) and lifted.lifts == (clearance.MAX_LIFT,)


def test_lift_moves_refuses_bad_poses() -> None:
    with pytest.raises(ValueError, match=r"shape \(L, 7\)"):
        clearance.lift_moves(np.zeros((5, 3)), [], _POINT, [])


def test_scene_geometry_bounds_the_vessels() -> None:
    objects = {"B": (0.3, -0.2, 0.0, 0.3), "C": (0.4, 0.0, 0.0, 0.0),
               "D": (0.3, 0.2, 0.0, 0.0), "E": (0.45, -0.3, 0.0, 0.0)}
    scene = scenes.build_scene("pouring", objects, robot=False, granules=False)
    boxes = clearance.scene_obstacles(scene.model,
                                      {name: scene.object_body(name) for name in objects},
                                      {name: scene.opening(name) for name in objects})
    assert [box.name for box in boxes] == ["B", "C", "D", "E"]
    assert all(box.opening == pytest.approx(0.031) for box in boxes)  # 0.035 - 0.004 m
    for box in boxes:
        x, y = objects[box.name][:2]
        assert box.low[0] < x < box.high[0] and box.low[1] < y < box.high[1]
        assert box.high[2] == pytest.approx(0.09, abs=1e-6)  # sim/world/props.py Vessel.height
        assert 0.069 < box.high[0] - box.low[0] < 0.09  # 2 x 0.035 m, a little more yawed
    corners = clearance.tool_corners(scene.model, scene.tool_body)
    assert corners[:, 2].min() == pytest.approx(0.0, abs=1e-9)
    assert corners[:, 2].max() == pytest.approx(0.09, abs=1e-9)
    assert np.abs(corners[:, :2]).max() == pytest.approx(0.035, abs=2e-3)


@pytest.fixture(scope="module")
def crossing() -> tuple[dict, np.ndarray, list[tuple[int, int]]]:
    """A person's 2-vessel pour whose approach to B is replaced by the Hermite move of
    eq. 3.3 (as a generated trajectory has it), with vessel E standing in that move's way."""
    from sim.demonstrators.pouring import pouring

    demo = pouring(("B", "C"), "same", count=1, rng=np.random.default_rng(0))[0]
    poses = np.array(demo.poses)
    first_pour = int(np.flatnonzero(np.asarray(demo.labels) == "pour:B")[0])
    poses[: first_pour + 1] = hermite_curve(poses[0], np.zeros(7), poses[first_pour],
                                            poses[first_pour + 1] - poses[first_pour],
                                            0, first_pour)
    objects = dict(demo.objects)
    middle = poses[first_pour // 2, :2]
    objects["E"] = (float(middle[0]), float(middle[1]), 0.0, 0.0)
    return objects, poses, [(first_pour, len(poses) - 1)]


def test_the_crossing_move_runs_through_the_prop_unless_lifted(crossing) -> None:
    objects, poses, delicate = crossing
    scene = scenes.build_scene("pouring", objects, robot=False, granules=False)
    boxes = clearance.scene_obstacles(scene.model, {"E": scene.object_body("E")})
    corners = clearance.tool_corners(scene.model, scene.tool_body)

    def lowest_over_e(trajectory: np.ndarray) -> float:
        world = trajectory[:, None, :3] + rotate(trajectory[:, None, 3:], corners[None])
        low, high = world[..., :2].min(axis=1), world[..., :2].max(axis=1)
        over = np.all((high >= boxes[0].low[:2]) & (low <= boxes[0].high[:2]), axis=1)
        return float(world[over][..., 2].min())

    assert lowest_over_e(poses) < boxes[0].high[2]  # the held vessel passes through E
    lifted = clearance.lift_moves(poses, delicate, corners, boxes)
    assert lowest_over_e(lifted.poses) >= boxes[0].high[2] + clearance.CLEARANCE - 1e-9


def test_the_robot_pours_after_the_lifted_move_and_fails_without(crossing) -> None:
    objects, poses, delicate = crossing
    knocked = replay.execute_and_score("pouring", objects, poses, 30.0, targets=["B", "C"],
                                       seed=0)
    assert not knocked.success and knocked.scores["spilled"] > 75, knocked.scores
    done = replay.execute_and_score("pouring", objects, poses, 30.0, targets=["B", "C"],
                                    seed=0, delicate=delicate)
    assert done.success, done.scores
    assert done.execution["move_lifts_m"][0] > 0.0
    assert done.scores["received"]["E"] == 0


def test_drop_lifts_puts_back_only_the_moves_out_of_reach() -> None:
    poses = _line(60, 0.0, 1.0, 0.0)
    props = [_box("E", 0.2, 0.3, 0.09), _box("F", 0.7, 0.8, 0.09)]
    lifted = clearance.lift_moves(poses, [(0, 4), (28, 32), (55, 59)], _POINT, props)
    assert lifted.moves == ((5, 27), (33, 54)) and min(lifted.lifts) > 0.0
    unreachable = np.zeros(60, dtype=bool)
    unreachable[40] = True  # in the second move
    kept = clearance.drop_lifts(lifted, poses, unreachable)
    np.testing.assert_array_equal(kept.poses[:33], lifted.poses[:33])
    np.testing.assert_array_equal(kept.poses[33:], poses[33:])
    assert kept.lifts == (lifted.lifts[0], 0.0)
    unreachable[:] = False
    unreachable[2] = True  # in a delicate motion: no lift to drop
    assert clearance.drop_lifts(lifted, poses, unreachable) is lifted

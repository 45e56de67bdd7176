"""Tests of the physical task scoring (sim/task/scoring.py).

The pouring and jam runs move the held tool kinematically (``robot=False``) along trajectories
written here, so that they test the scoring and the granule physics, not the arm; the robot
runs of the demonstrators' own trajectories are in tests/test_replay.py.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim.poses import quaternion_multiply, rotate
from sim.robot import grasps
from sim.task import scoring
from sim.task.replay import execute_and_score, move_targets
from sim.world import props, scene
from sim.world.layout import COFFEE_JAR_PLACES

POURING = {"B": (0.30, 0.12, 0, 0), "C": (0.30, -0.10, 0, 0), "D": (0.40, 0.02, 0, 0),
           "E": (0.25, -0.30, 0, 0)}
JAM = {"jar": (0.45, 0.15, 0, 0), "toast": (0.48, -0.06, 0, 0.0)}
RATE = 30.0  # Hz


def _quaternion(yaw: float, pitch: float) -> np.ndarray:
    """Turn about world z by yaw, then about the tool's y by pitch (w, x, y, z)."""
    return quaternion_multiply(np.array([np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]),
                                     np.array([np.cos(pitch / 2), 0, np.sin(pitch / 2), 0]))


def _keyframes(keys: list[tuple[float, np.ndarray, float, float]]) -> np.ndarray:
    """Smooth-step path through (time s, position, yaw, pitch) keys, sampled at RATE."""
    times = np.array([k[0] for k in keys])
    poses = []
    for t in np.arange(0.0, times[-1] + 1e-9, 1.0 / RATE):
        j = min(int(np.searchsorted(times, t, side="right")) - 1, len(keys) - 2)
        u = (t - times[j]) / (times[j + 1] - times[j])
        u = u * u * (3 - 2 * u)
        position = (1 - u) * keys[j][1] + u * keys[j + 1][1]
        yaw = (1 - u) * keys[j][2] + u * keys[j + 1][2]
        pitch = (1 - u) * keys[j][3] + u * keys[j + 1][3]
        poses.append(np.concatenate([position, _quaternion(yaw, pitch)]))
    return np.array(poses)


def _pour_trajectory(rest: tuple[float, float], pours: list[tuple[str, float]]) -> np.ndarray:
    """Vessel A lifted, carried over each (vessel, tilt deg) and tipped towards world -x."""
    lip = np.array([props.VESSEL.outer_radius, 0.0, props.VESSEL.height])
    yaw = np.pi

    def bottom(name: str, lip_height: float, tilt: float) -> np.ndarray:
        x, y = POURING[name][:2]
        # While tipped the lip stays 2.5 cm short of the target's centre, over its near half: the
        # granules leave across the whole opening, which overhangs the lip (lip beyond the
        # centre spilled most of them).
        beyond = -0.025 * (tilt > 0)
        return (np.array([x - beyond, y, lip_height])
                - rotate(_quaternion(yaw, tilt), lip))

    start = np.array([*rest, 0.0])
    keys = [(0.0, start, yaw, 0.0), (0.3, start, yaw, 0.0),
            (0.9, start + [0, 0, 0.12], yaw, 0.0)]
    t = 0.9
    for name, tilt_deg in pours:
        tilt = np.radians(tilt_deg)
        keys += [(t + 1.0, bottom(name, 0.20, 0.0), yaw, 0.0),
                 (t + 2.4, bottom(name, 0.10, tilt), yaw, tilt),
                 (t + 3.0, bottom(name, 0.10, tilt), yaw, tilt),
                 (t + 3.6, bottom(name, 0.20, 0.0), yaw, 0.0)]
        t += 3.6
    keys += [(t + 1.0, start + [0, 0, 0.12], yaw, 0.0), (t + 1.6, start, yaw, 0.0)]
    return _keyframes(keys)


@pytest.fixture(scope="module")
def two_pours() -> np.ndarray:
    # 100 degrees tips out part of the content (the flow starts near 90 degrees with A half
    # full), 135 degrees the rest.
    return _pour_trajectory((0.40, -0.22), [("B", 100.0), ("C", 135.0)])


def test_pouring_into_the_intended_vessels_is_scored_strictly(two_pours: np.ndarray) -> None:
    outcome = execute_and_score("pouring", POURING, two_pours, RATE, targets=["B", "C"],
                                robot=False)
    received, spilled = outcome.scores["received"], outcome.scores["spilled"]
    assert received["B"] >= 8 and received["C"] >= 8
    assert received["D"] + received["E"] <= 3
    total = received["B"] + received["C"] + received["D"] + received["E"]
    assert total + outcome.scores["remaining_in_A"] + spilled == 150
    # this crude kinematic pour (lip 2.5 cm short of the centre, no slow tip) sprays a share
    # over the rims: every target got its share, yet a person would not call it done
    assert spilled > scoring.POUR_MAX_SPILLED * 150
    assert not outcome.success
    without_spill = scoring.pouring_success(received, ["B", "C"], 150, 0)
    assert without_spill == (total >= scoring.POUR_MIN_IN_TARGETS * 150)
    # The same end state fails when a vessel that got nothing was intended, or when a
    # vessel that got a share was not.
    assert not scoring.pouring_success(received, ["B", "C", "D"], 150, 0)
    assert not scoring.pouring_success(received, ["B"], 150, 0)
    # the first granules reached B, then C, then no other vessel
    arrivals = outcome.scores["first_arrival_s"]
    assert 0.0 < arrivals["B"] < arrivals["C"]
    assert arrivals["D"] is None and arrivals["E"] is None


# The strict pouring rule, each with a case that passes and one that fails (150 granules).
@pytest.mark.parametrize(("received", "spilled", "passes", "rule"), [
    ({"B": 60, "C": 62, "D": 0, "E": 0}, 3, True, "122 of 150 in the targets (81 %)"),
    ({"B": 58, "C": 60, "D": 0, "E": 0}, 3, False, "118 in the targets (79 %): < 80 %"),
    ({"B": 70, "C": 60, "D": 0, "E": 0}, 7, True, "7 spilled (4.7 %)"),
    ({"B": 70, "C": 60, "D": 0, "E": 0}, 8, False, "8 spilled (5.3 %): > 5 %"),
    ({"B": 8, "C": 117, "D": 0, "E": 0}, 0, True, "B 8 (5.3 %): the least share"),
    ({"B": 7, "C": 118, "D": 0, "E": 0}, 0, False, "B 7 (4.7 %): < 5 %"),
    ({"B": 60, "C": 62, "D": 3, "E": 3}, 0, True, "3 strays in D and E each (2 %)"),
    ({"B": 60, "C": 62, "D": 4, "E": 0}, 0, False, "4 strays in D (2.7 %): > 2 %"),
])
def test_the_strict_pouring_rule(received: dict[str, int], spilled: int, passes: bool,
                                 rule: str) -> None:
    assert scoring.pouring_success(received, ["B", "C"], 150, spilled) is passes, rule


def test_pouring_fails_when_the_targets_stand_elsewhere(two_pours: np.ndarray) -> None:
    moved = move_targets("pouring", POURING, ["B", "C"], np.random.default_rng(3))
    outcome = execute_and_score("pouring", moved, two_pours, RATE, targets=["B", "C"],
                                robot=False)
    assert not outcome.success
    assert outcome.scores["received"]["B"] + outcome.scores["received"]["C"] < 8
    assert outcome.scores["spilled"] > 100


def _jam_trajectory(dip: bool = True) -> np.ndarray:
    """Knife: dip the blade tip into the jar (handle raised 60 deg), then zigzag on the toast."""
    jar = np.array(JAM["jar"][:3])
    toast = np.array(JAM["toast"][:3])
    yaw, steep = np.pi, -np.radians(60.0)  # handle towards world -x
    flat_z = props.TOAST.thickness + 0.5 * props.KNIFE.blade_thickness + 0.001
    rest = np.array([0.40, -0.25, 0.05])
    keys = [(0.0, rest, yaw, 0.0), (0.6, rest + [0, 0, 0.08], yaw, 0.0)]
    t = 0.6
    if dip:
        keys += [(t + 1.0, jar + [0, 0, 0.14], yaw, steep),
                 (t + 1.8, jar + [0, 0, 0.06], yaw, steep),
                 (t + 2.6, jar + [0, 0, 0.14], yaw, steep)]
        t += 2.6
    keys.append((t + 1.0, toast + [-0.03, 0.04, 0.03], yaw, 0.0))
    t += 1.0
    for k, x in enumerate((-0.03, -0.01, 0.01, 0.03)):  # strokes across the blade (world y)
        y = 0.04 if k % 2 == 0 else -0.04
        keys += [(t + 0.3, toast + [x, y, flat_z], yaw, 0.0),
                 (t + 1.0, toast + [x, -y, flat_z], yaw, 0.0)]
        t += 1.0
    keys += [(t + 0.6, toast + [0.03, 0.0, 0.05], yaw, 0.0), (t + 1.4, rest, yaw, 0.0)]
    return _keyframes(keys)


def test_jam_dipped_and_spread_covers_the_toast() -> None:
    outcome = execute_and_score("jam", JAM, _jam_trajectory(), RATE, robot=False)
    assert outcome.scores["dipped"]
    assert outcome.scores["coverage"] > 0.6
    assert outcome.success


def test_jam_without_a_dip_spreads_nothing() -> None:
    outcome = execute_and_score("jam", JAM, _jam_trajectory(dip=False), RATE, robot=False)
    assert not outcome.scores["dipped"]
    assert outcome.scores["touched_toast_before_dip"]
    assert outcome.scores["coverage"] == 0.0
    assert not outcome.success


def test_jam_fails_when_jar_and_toast_stand_elsewhere() -> None:
    moved = move_targets("jam", JAM, None, np.random.default_rng(0))
    outcome = execute_and_score("jam", moved, _jam_trajectory(), RATE, robot=False)
    assert outcome.scores["coverage"] < 0.05
    assert not outcome.success


def _coffee_state() -> tuple[scene.Scene, mujoco.MjData]:
    built = scene.build_scene("coffee", {"B": (0.50, -0.05, 0, 0)}, fixed=COFFEE_JAR_PLACES,
                              robot=False)
    return built, mujoco.MjData(built.model)


def _move_spoon(built: scene.Scene, data: mujoco.MjData, bowl: np.ndarray) -> None:
    pose = np.concatenate([bowl, _quaternion(-3 * np.pi / 4, -np.radians(70.0))])
    scene.set_mocap_flange(built, data, grasps.flange_pose_from_tool(pose, built.tool))
    mujoco.mj_kinematics(built.model, data)


def _circle(monitor: scoring.CoffeeMonitor, built: scene.Scene, data: mujoco.MjData,
            centre: np.ndarray, turns: float) -> None:
    for angle in np.linspace(0.0, 2 * np.pi * turns, int(60 * turns)):
        _move_spoon(built, data, centre + [0.008 * np.cos(angle), 0.008 * np.sin(angle), 0.0])
        monitor.observe(data)


def _scoop(monitor: scoring.CoffeeMonitor, built: scene.Scene, data: mujoco.MjData,
           jar: str) -> None:
    """Dip the bowl into ``jar``'s content and out: the monitor puts a spoonful in the bowl."""
    taken = len(monitor.scoops)
    place = np.array(COFFEE_JAR_PLACES[jar][:3])
    for height in (0.12, 0.09, 0.06, 0.05, 0.06, 0.09, 0.12):
        _move_spoon(built, data, place + [0, 0, height])
        monitor.observe(data)
        if len(monitor.scoops) > taken:
            return
    raise AssertionError(f"no spoonful from {jar}")


def _empty_into_b(monitor: scoring.CoffeeMonitor, built: scene.Scene, data: mujoco.MjData,
                  count: int) -> None:
    """Put ``count`` grains of the last spoonful on B's floor (as if tipped there), the rest
    beside B, and let the monitor see them arrive."""
    centre = np.array(built.objects["B"][:3])
    _, bodies = monitor._spoonfuls[-1]
    for k, body in enumerate(bodies):
        angle = 2 * np.pi * (k + 5 * len(monitor.scoops)) / 20
        where = centre + ([0.02 * np.cos(angle), 0.02 * np.sin(angle), 0.01] if k < count
                          else [0.15, 0.03 * k, 0.01])
        address = built.model.jnt_qposadr[built.model.body_jntadr[body]]
        data.qpos[address:address + 3] = where
    mujoco.mj_kinematics(built.model, data)
    _move_spoon(built, data, centre + [0.0, 0.0, 0.15])
    for _ in range(scoring.ARRIVAL_EVERY):
        data.time += 0.01
        monitor.observe(data)


def test_coffee_needs_every_scoop_in_order_and_a_stir_inside_b() -> None:
    built, data = _coffee_state()
    scene.place_granules(built, data)
    monitor = scoring.CoffeeMonitor(built, ["C", "C", "D"])  # task 2
    for jar in ("C", "C", "D"):
        _scoop(monitor, built, data, jar)
        _empty_into_b(monitor, built, data, scoring.COFFEE_MIN_GRANULES)
    _circle(monitor, built, data, np.array([0.50, -0.05, 0.05]), 2.5)
    outcome = monitor.outcome(data)
    assert outcome.scores["carried_into_B"]["C"] == 2 * scoring.COFFEE_MIN_GRANULES
    assert outcome.scores["arrivals"] == ["C", "C", "D"]
    assert outcome.scores["per_scoop_in_B"] == [scoring.COFFEE_MIN_GRANULES] * 3
    assert outcome.scores["stir_turns"] == pytest.approx(2.5, abs=0.05)
    assert outcome.success


def test_coffee_fails_when_a_scoop_does_not_arrive() -> None:
    # task 2 wants C twice: one C arriving, however full, is not two
    built, data = _coffee_state()
    scene.place_granules(built, data)
    monitor = scoring.CoffeeMonitor(built, ["C", "C", "D"])
    for jar, count in (("C", 5), ("C", scoring.COFFEE_MIN_GRANULES - 1), ("D", 5)):
        _scoop(monitor, built, data, jar)
        _empty_into_b(monitor, built, data, count)
    _circle(monitor, built, data, np.array([0.50, -0.05, 0.05]), 2.0)
    outcome = monitor.outcome(data)
    assert outcome.scores["arrivals"] == ["C", "D"]
    assert not outcome.success


def test_coffee_fails_when_the_scoops_arrive_out_of_order() -> None:
    built, data = _coffee_state()
    scene.place_granules(built, data)
    monitor = scoring.CoffeeMonitor(built, ["C", "D", "E"])
    for jar in ("D", "C", "E"):
        _scoop(monitor, built, data, jar)
        _empty_into_b(monitor, built, data, 5)
    _circle(monitor, built, data, np.array([0.50, -0.05, 0.05]), 2.0)
    outcome = monitor.outcome(data)
    assert outcome.scores["arrivals"] == ["D", "C", "E"]
    assert not outcome.success


def test_a_small_stir_off_b_axis_counts_its_turns() -> None:
    """Circling 5 mm round a point 7 mm off B's axis (B's axis outside the circle)."""
    built, data = _coffee_state()
    scene.place_granules(built, data)
    monitor = scoring.CoffeeMonitor(built, ["C"])
    centre = np.array([*built.objects["B"][:2], 0.0]) + [0.007, 0.0, 0.065]
    noise = np.random.default_rng(0)
    for angle in np.linspace(0.0, 2 * np.pi * 2.0, 120):
        point = centre + [0.005 * np.cos(angle), 0.005 * np.sin(angle), 0.0]
        _move_spoon(built, data, point + noise.normal(0.0, 0.0005, 3))
        monitor.observe(data)
    assert monitor.stir_angle() / (2 * np.pi) == pytest.approx(2.0, abs=0.1)


def test_coffee_stirring_above_the_rim_or_elsewhere_is_no_stir() -> None:
    built, data = _coffee_state()
    scene.place_granules(built, data)
    monitor = scoring.CoffeeMonitor(built, ["C"])
    _circle(monitor, built, data, np.array([0.50, -0.05, 0.12]), 2.0)  # above B's rim
    _circle(monitor, built, data, np.array([0.40, 0.05, 0.05]), 2.0)  # beside B
    _scoop(monitor, built, data, "C")
    _empty_into_b(monitor, built, data, 5)
    outcome = monitor.outcome(data)
    assert outcome.scores["arrivals"] == ["C"]
    assert outcome.scores["stir_turns"] < 0.1
    assert not outcome.success


def test_a_dip_into_a_jar_puts_a_spoonful_of_its_kind_into_the_bowl() -> None:
    built, data = _coffee_state()
    scene.place_granules(built, data)
    monitor = scoring.CoffeeMonitor(built, ["D"])
    jar = np.array(COFFEE_JAR_PLACES["D"][:3])
    for height in (0.12, 0.09, 0.06, 0.05, 0.06, 0.09, 0.12):  # into D's content and out
        _move_spoon(built, data, jar + [0, 0, height])
        monitor.observe(data)
        if monitor.scoops:  # the spoonful appears as the bowl comes up out of the content
            break
    assert monitor.scoops == ["D"]
    mujoco.mj_kinematics(built.model, data)
    bowl_pos, bowl_quat = data.xpos[built.tool_body], data.xquat[built.tool_body]
    conjugate = bowl_quat * np.array([1, -1, -1, -1])
    sources = np.array(built.granule_sources)
    local = rotate(np.broadcast_to(conjugate, (len(sources), 4)),
                         data.xpos[built.granule_bodies] - bowl_pos)
    in_bowl = (np.hypot(local[:, 0], local[:, 1]) < props.SPOON.bowl_radius) & (
        np.abs(local[:, 2]) < props.SPOON.bowl_depth)
    assert in_bowl.sum() == scoring.SPOONFUL
    assert set(sources[in_bowl]) == {"D"}
    for height in (0.12, 0.05, 0.12):  # beside the jars: no content there, no spoonful
        _move_spoon(built, data, np.array([0.40, 0.05, height]))
        monitor.observe(data)
    assert monitor.scoops == ["D"]


def test_crossing_the_surface_again_in_one_stay_over_a_jar_is_one_scoop() -> None:
    built, data = _coffee_state()
    scene.place_granules(built, data)
    monitor = scoring.CoffeeMonitor(built, ["C", "C"])
    jar = np.array(COFFEE_JAR_PLACES["C"][:3])
    # a deep drag that comes up through the content surface twice without leaving the jar
    for height in (0.12, 0.05, 0.09, 0.05, 0.09, 0.12):
        _move_spoon(built, data, jar + [0, 0, height])
        monitor.observe(data)
    assert monitor.scoops == ["C"]
    _move_spoon(built, data, jar + [0.10, 0.0, 0.12])  # out of the jar, and back for more
    monitor.observe(data)
    for height in (0.12, 0.05, 0.12):
        _move_spoon(built, data, jar + [0, 0, height])
        monitor.observe(data)
    assert monitor.scoops == ["C", "C"]


def test_monitors_refuse_unknown_targets() -> None:
    built, _ = _coffee_state()
    with pytest.raises(ValueError, match="C, D, E|'C', 'D', 'E'"):
        scoring.CoffeeMonitor(built, ["Z"])
    pouring = scene.build_scene("pouring", POURING, robot=False, granules=False)
    with pytest.raises(ValueError, match="B"):
        scoring.PouringMonitor(pouring, ["Q"])

import numpy as np
import pytest

from experiments.robot_success import TARGET_RATE, RobotConfig, make_tasks, reduce


def _run(success: bool, reason: str = "", control: bool | None = None,
         literal: bool | None = None) -> dict:
    run = {"task": "pouring", "success": success, "reason": reason}
    if control is not None:
        run["human_trajectory_success"] = control
    if literal is not None:
        run["spec_moves_success"] = literal
    return run


def test_tasks_carry_the_jam_training_size():
    tasks = {t.key: t for t in make_tasks(RobotConfig())}
    assert len(tasks) == 9
    assert tasks["jam"].params["training"] == 10 and tasks["pour-2-same"].params["training"] == 8
    assert tasks["coffee-1"].params["demo_seed"] != tasks["coffee-2"].params["demo_seed"]
    assert tasks["jam"].params["baseline"] and tasks["jam"].params["environments"] == 20
    # the robot's joins, and the cubic ones beside; eq. 3.3's unlifted form only on request
    assert tasks["jam"].params["joins"] == "own" and tasks["jam"].params["other_joins"] == "cubic"
    assert not tasks["jam"].params["spec_moves"]


def test_reduce_rates_against_the_target_and_says_why():
    config = RobotConfig(environments=10, settings=("pour-2-same", "coffee-1", "pour-3-same"),
                         orders=False)
    results = {
        "pour-2-same": {"order": ["B", "C"], "correct": True,
                        "runs": [_run(True, literal=False)] * 9
                        + [_run(False, "B got 2/150", literal=False)]},
        "pour-3-same": {"order": ["B", "C", "D"], "correct": True,
                        "runs": [_run(False, "spilled 140", control=True)] * 10},
        "coffee-1": {"order": ["background", "B"], "correct": False,
                     "runs": [_run(True, control=False)] * 5
                     + [_run(False, "stir_angle 1.2", control=False)] * 5},
    }
    outcome = reduce(config, results)
    assert outcome.table.column("success_rate") == [0.9, 0.5, 0.0]
    assert outcome.table.column("meets_target") == [True, False, False]
    assert TARGET_RATE == 0.9
    assert "coffee-1" in outcome.notes and "stir_angle 1.2" in outcome.notes
    assert "deduced intention is wrong" in outcome.notes
    assert "pour-2-same**" not in outcome.notes
    assert outcome.table.column("human_trajectory_successes") == [None, 0, 10]
    assert outcome.table.column("spec_moves_successes") == [0, None, None]
    assert "generated trajectory itself fails physically" in outcome.notes
    assert "also fails the person's own trajectory (0/10" in outcome.notes


def _pour(success, order, observed, received, path=1.0, seconds=10.0):
    return {"task": "pouring", "success": success, "reason": "" if success else "B got 2",
            "targets": ["B", "C"], "received": received, "spilled": 1,
            "order": order, "expected_order": ["B", "C"] if order[0] == 0 else ["C", "B"],
            "observed_order": observed, "order_verified": observed == (
                ["B", "C"] if order[0] == 0 else ["C", "B"]),
            "path_length_m": path, "duration_s": seconds}


def test_reduce_reports_every_order_with_wilson_intervals_and_amounts():
    config = RobotConfig(environments=4, settings=("pour-2-arbitrary", "coffee-1"))
    person = {"task": "pouring", "success": True, "reason": "",
              "received": {"B": 60, "C": 80, "D": 0, "E": 0}, "spilled": 0, "duration_s": 8.0}
    vstar = {**_pour(True, [0, 1], ["B", "C"], {"B": 30, "C": 110, "D": 0, "E": 0}),
             "execution": {"time_scale": 1.5}}
    other = _pour(False, [1, 0], ["C", "B"], {"B": 140, "C": 2, "D": 0, "E": 0}, 1.2, 12.0)
    planned = _pour(True, [1, 0], ["C", "B"], {"B": 70, "C": 70, "D": 0, "E": 0}, 0.8, 9.0)
    emptied = {**_pour(False, [1, 0], ["C"], {"B": 0, "C": 150, "D": 0, "E": 0}),
               "granules": 150}
    runs = [{**vstar, "random": other, "random_own": emptied, "planned": planned,
             "planned_differs": True, "person": person, "human_trajectory_success": True}] * 3 + [
            {**vstar, "random": other, "planned": vstar, "planned_differs": False,
             "person": person, "human_trajectory_success": True}]
    coffee = {"task": "coffee", "success": True, "reason": "", "plan": ["C", "D", "E"],
              "carried_into_B": {"C": 4, "D": 5, "E": 5}, "arrivals": ["C", "D", "E"],
              "order": [0, 1], "expected_order": ["C", "D", "E"],
              "observed_order": ["C", "D", "E"], "order_verified": True,
              "path_length_m": 2.0, "duration_s": 30.0}
    results = {
        "pour-2-arbitrary": {"order": ["B", "C"], "correct": True, "task": "pouring",
                             "relations": [], "allowed_orders": 2, "runs": runs},
        "coffee-1": {"order": ["background", "B"], "correct": True, "task": "coffee",
                     "relations": [[0, 1]], "allowed_orders": 1,
                     "runs": [{**coffee, "random": None, "planned": coffee,
                               "planned_differs": False}] * 4},
    }
    table = reduce(config, results).table
    assert table.column("random_order") == ["0/4 (0.00-0.49)", "n/a: only V*'s order allowed"]
    assert table.column("random_order_verified") == [4, None]
    assert table.column("random_order_own_motions") == ["0/3 (0.00-0.56)", "n/a"]
    assert table.column("random_own_largest_share") == [1.0, None]
    assert table.column("planned_order") == ["4/4 (0.51-1.00)", "4/4 (0.51-1.00)"]
    assert table.column("planned_differs") == [3, 0]
    assert table.column("planned_order_verified") == [4, 4]
    assert table.column("precedence") == ["none", "0<1"]
    assert table.column("path_m_planned")[0] == pytest.approx((3 * 0.8 + 1.0) / 4)
    assert table.column("time_s_vstar")[0] == pytest.approx(10.0)
    assert table.column("success_ci_low")[0] == pytest.approx(0.5101, abs=1e-3)
    assert table.column("human_trajectory") == ["4/4 (0.51-1.00)", "n/a"]
    # V*'s 10 s against the person's 8 s; the timing stretched V*'s own length by 1.5
    assert table.column("duration_ratio_max") == [pytest.approx(1.25), None]
    assert table.column("time_scale_max") == [pytest.approx(1.5), None]
    notes = reduce(config, results).notes
    # amounts beside the person's: V* gave B half of the person's 60
    assert "| pour-2-arbitrary | V* | 4 | in_B 30, in_C 110" in notes
    assert "least target share of the person's 0.50" in notes
    assert "| pour-2-arbitrary | person | 4 | in_B 60, in_C 80" in notes


def test_the_tidy_run_asks_the_tidy_people_in_the_same_settings_and_environments():
    from experiments import catalog

    lab, tidy = catalog.get("robot-success"), catalog.get("robot-success-tidy")
    lab_tasks, tidy_tasks = lab.make_tasks(lab.full), tidy.make_tasks(tidy.full)
    assert [t.key for t in lab_tasks] == [t.key for t in tidy_tasks]
    assert {t.experiment for t in tidy_tasks} == {"robot-success-tidy"}
    assert {t.params["profile"] for t in lab_tasks} == {None}  # the experiments' default: lab
    assert {t.params["profile"] for t in tidy_tasks} == {"tidy"}
    strip = ("profile",)
    assert ([{k: v for k, v in t.params.items() if k not in strip} for t in lab_tasks]
            == [{k: v for k, v in t.params.items() if k not in strip} for t in tidy_tasks])


def test_execute_setting_draws_the_people_of_its_profile(monkeypatch):
    from experiments import catalog, robot_success

    drawn = []

    class Drawn(Exception):
        pass

    def setting_demos(setting, count, seed, profile="lab"):
        drawn.append(profile)
        raise Drawn

    monkeypatch.setattr(robot_success, "setting_demos", setting_demos)
    for name, profile in (("robot-success", "lab"), ("robot-success-tidy", "tidy")):
        experiment = catalog.get(name)
        task = experiment.make_tasks(experiment.quick)[0]
        with pytest.raises(Drawn):
            robot_success.execute_setting(task.params, None)
        assert drawn[-1] == profile


def test_the_persons_own_run_draws_from_a_stream_the_generated_runs_do_not_touch(monkeypatch):
    from types import SimpleNamespace

    from experiments import catalog, robot_success

    human = SimpleNamespace(objects={"B": (0.4, 0.0, 0.0, 0.0)}, poses=np.zeros((3, 7)),
                            rate=30.0, labels=("B",))
    result = SimpleNamespace(validating_index=0, events=(), precedence=SimpleNamespace(
        relations=(), together=(), allowed_orders=lambda: iter([()]), __str__=lambda: ""))
    monkeypatch.setattr(robot_success, "setting_demos", lambda *a, **k: [human, human])
    monkeypatch.setattr(robot_success, "timed_deduce", lambda demos: (result, 0.0))
    monkeypatch.setattr(robot_success, "derived_order", lambda *a: ("B",))
    monkeypatch.setattr(robot_success, "expected_derived_order", lambda *a: ("B",))
    monkeypatch.setattr(robot_success, "intended_targets", lambda *a: ["B"])
    monkeypatch.setattr(robot_success, "arrival_order", lambda *a: ["B"])
    draws = {}

    def generated(task, result, human, targets, order, motions, rng, **named):
        rng.random(draws["generated"])  # a generated run using the shared stream
        return {"success": True, "reason": ""}

    def person(task, objects, poses, rate, targets, rng, **named):
        draws.setdefault("person", []).append(float(rng.random()))
        return {"success": True, "reason": "", "execution": {}}

    monkeypatch.setattr(robot_success, "_run_order", generated)
    monkeypatch.setattr(robot_success, "execute_generated", person)
    experiment = catalog.get("robot-success")
    params = {**experiment.make_tasks(experiment.quick)[0].params, "orders": False,
              "other_joins": None, "spec_moves": False, "baseline": True}
    seen = []
    for count in (1, 7):
        draws.clear()
        draws["generated"] = count
        robot_success.execute_setting(params, np.random.default_rng(0))
        seen.append(draws["person"])
    assert seen[0] == seen[1]  # the generated runs' draws never move the person's
    assert seen[0][0] != seen[0][1]  # and each environment has a stream of its own

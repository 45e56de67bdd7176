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
    assert tasks["jam"].params["spec_moves"] and tasks["jam"].params["baseline"]


def test_reduce_rates_against_the_target_and_says_why():
    config = RobotConfig(environments=10, settings=("pour-2-same", "coffee-1", "pour-3-same"))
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

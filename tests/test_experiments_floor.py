"""The person-against-person floor of Table 4.4."""

import numpy as np

from experiments.floor import floor_errors, floor_task


def test_the_floor_is_deterministic_and_grows_with_how_varied_people_are():
    from sim.demonstrators.profiles import LAB

    errors = floor_errors(2, "same", 3, "lab", np.random.default_rng(1))
    assert errors == floor_errors(2, "same", 3, "lab", np.random.default_rng(1))
    assert len(errors) == 3 and all(0.0 < e < 0.2 for e in errors)
    identical = floor_errors(2, "same", 3, LAB.scaled(0.0), np.random.default_rng(1))
    assert np.mean(identical) < 0.5 * np.mean(errors)  # only the tracker tells them apart


def test_the_task_reports_every_profile():
    floor = floor_task({"cups": 2, "order": "arbitrary", "pairs": 2,
                        "profiles": ["lab", "tidy"]}, np.random.default_rng(3))
    assert set(floor) == {"lab", "tidy"} and floor["lab"] > floor["tidy"] > 0.0

import pytest

from experiments.paper import (
    POURING_SETTINGS,
    TABLE_4_4_ERROR_M,
    TABLE_4_5_SUCCESSES,
    TABLE_4_6,
    TABLE_4_7_ERROR_M,
    setting_name,
    targets_for,
)


def test_quoted_tables_cover_every_setting():
    assert set(TABLE_4_4_ERROR_M) == set(TABLE_4_6) == set(POURING_SETTINGS)
    assert TABLE_4_6[(4, "same")] == (1.776, 6.396)
    assert TABLE_4_5_SUCCESSES == {(1, 0): 9, (1, 1): 9, (2, 1): 8, (2, 2): 8}
    assert all(v is None for v in TABLE_4_7_ERROR_M.values())  # garbled in the source


def test_targets_and_names():
    assert targets_for(3) == ("B", "C", "D")
    assert setting_name(2, "same") == "pour-2-same"
    with pytest.raises(ValueError, match="2, 3 or 4 cups"):
        targets_for(5)


def test_role_note_names_the_calibration_targets_and_calls_the_rest_predictions() -> None:
    from experiments.paper import CALIBRATION_TARGETS, LAB_CONSTANTS_COMMIT, role_note

    target = role_note("table-4.4", "lab")
    assert "Calibration target" in target and LAB_CONSTANTS_COMMIT in target
    prediction = role_note("table-4.5", "lab")
    assert "prediction" in prediction and "Calibration target" not in prediction
    assert all(name in prediction for name in CALIBRATION_TARGETS)
    assert "not calibrated" in role_note("table-4.4", "tidy")

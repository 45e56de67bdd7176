"""The dissertation's own numbers, for the "dissertation" column beside ours.

Quoted from the dissertation *Intention Deduction by Demonstration for Tool-Handling Tasks*
(chapter 4). Where the text is garbled the value is None and the tables print
"n/a (illegible in source)".
"""

from __future__ import annotations

ILLEGIBLE = "n/a (illegible in source)"

#: The six pouring settings of section 4.2: (number of cups, order).
POURING_SETTINGS: tuple[tuple[int, str], ...] = (
    (2, "same"), (2, "arbitrary"), (3, "same"), (3, "arbitrary"), (4, "same"), (4, "arbitrary"),
)

#: Table 4.4, average DTW position error (m) between generated and human trajectories.
TABLE_4_4_ERROR_M: dict[tuple[int, str], float] = {
    (2, "same"): 0.052, (2, "arbitrary"): 0.051,
    (3, "same"): 0.049, (3, "arbitrary"): 0.049,
    (4, "same"): 0.052, (4, "arbitrary"): 0.045,
}

#: Table 4.5, successes out of 10 tests for (3-vessel, 4-vessel) redundant demonstrations
#: among 8 (the rest 2-vessel demonstrations).
TABLE_4_5_SUCCESSES: dict[tuple[int, int], int] = {(1, 0): 9, (1, 1): 9, (2, 1): 8, (2, 2): 8}

#: Table 4.6, (mean path length in m, mean demonstration time in s).
TABLE_4_6: dict[tuple[int, str], tuple[float, float]] = {
    (2, "same"): (1.017, 3.450), (2, "arbitrary"): (0.973, 3.452),
    (3, "same"): (1.436, 4.900), (3, "arbitrary"): (1.320, 4.569),
    (4, "same"): (1.776, 6.396), (4, "arbitrary"): (1.523, 5.856),
}

#: Table 4.7, coffee-making tasks 1 and 2: the error values are garbled in the seed text.
TABLE_4_7_ERROR_M: dict[int, float | None] = {1: None, 2: None}


def targets_for(cups: int) -> tuple[str, ...]:
    """The vessels poured into in a setting with ``cups`` cups: ("B", "C", ...)."""
    if not 2 <= cups <= 4:
        raise ValueError(f"the pouring settings have 2, 3 or 4 cups; got {cups}")
    return ("B", "C", "D", "E")[:cups]


def setting_name(cups: int, order: str) -> str:
    """The short name of a pouring setting, e.g. ``"pour-2-same"``."""
    return f"pour-{cups}-{order}"


#: The commit that fixed the ``lab`` people's constants (``sim/demonstrators/profiles.py``),
#: calibrated on the two targets below before any prediction was run (issue 10).
LAB_CONSTANTS_COMMIT = "544342f"  # lab v4: 015cf41 + shakes only when emptying A (v3: a1f0518)

#: The only numbers the ``lab`` people were tuned to: everything else is a prediction.
CALIBRATION_TARGETS: dict[str, str] = {
    "table-4.4": "the DTW error of each of the six pouring settings, within +-20 % of the "
                 "dissertation's",
    "table-4.6": "the path lengths and times of the six pouring settings, within 15 %",
}


def role_note(name: str, profile: str) -> str:
    """Markdown: which of an experiment's numbers are calibration targets, which predictions."""
    people = f"People of the `{profile}` profile"
    if profile != "lab":
        return f"{people}: not calibrated on anything; every number is as the people give it."
    commit = (f"(v4, constants of commit {LAB_CONSTANTS_COMMIT}, calibrated on Table 4.4 and "
              "4.6 with the tracker at Table 4.1's accuracy and no metal field before any v4 "
              "prediction ran, docs/calibration.md)")
    if name in CALIBRATION_TARGETS:
        return (f"{people} {commit}. Calibration target: {CALIBRATION_TARGETS[name]}; the "
                "other columns are predictions.")
    return (f"{people} {commit}. Every number here is a prediction: the people were calibrated "
            f"only on {' and '.join(sorted(CALIBRATION_TARGETS))}, never on this experiment.")

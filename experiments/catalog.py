"""Imports every module that registers an experiment; ``ORDER`` is the order of ``list``."""

from experiments import (
    coffee,  # noqa: F401  table-4.7
    jam,  # noqa: F401  fig-4.18
    pouring,  # noqa: F401  table-4.4, fig-4.8, fig-4.9
    redundant,  # noqa: F401  table-4.5
    robot_success,  # noqa: F401  robot-success
    table_4_6,  # noqa: F401  table-4.6
)

#: The order ``list`` and ``all`` use (the dissertation's order), whatever the import order.
ORDER = ("table-4.4", "fig-4.8", "fig-4.9", "table-4.5", "table-4.6", "table-4.7", "fig-4.18",
    "robot-success")

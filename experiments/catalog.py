"""Imports every module that registers an experiment, in the order ``list`` shows them."""

from experiments import pouring  # noqa: F401  table-4.4, fig-4.8, fig-4.9
from experiments import redundant  # noqa: F401  table-4.5
from experiments import table_4_6  # noqa: F401  table-4.6
from experiments import coffee  # noqa: F401  table-4.7
from experiments import jam  # noqa: F401  fig-4.18
from experiments import robot_success  # noqa: F401  robot-success

#: The order ``list`` and ``all`` use (the dissertation's order), whatever the import order.
ORDER = ("table-4.4", "fig-4.8", "fig-4.9", "table-4.5", "table-4.6", "table-4.7", "fig-4.18",
         "robot-success")

"""Imports every module that registers an experiment, in the order ``list`` shows them."""

from experiments import table_4_6  # noqa: F401

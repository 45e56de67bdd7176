"""Experiments reproducing chapter 4 of the dissertation.

A tagged registry of experiments (one per table or figure; ``experiments.catalog`` lists
them), executors (a local process pool by default, Ray optionally), atomic results with
resume, and the command line::

    python -m experiments list
    python -m experiments run NAME [--quick] [--executor ray --address ADDRESS]
    python -m experiments all [--quick]
    python -m experiments check
    python -m experiments quickstart
"""

from experiments.outcome import Outcome, Table
from experiments.registry import Experiment, RegistryError, Tolerance, register
from experiments.tasks import Task, TaskResult, derived_seed, run_task

__all__ = [
    "Experiment",
    "Outcome",
    "RegistryError",
    "Table",
    "Task",
    "TaskResult",
    "Tolerance",
    "derived_seed",
    "register",
    "run_task",
]

"""Bad inputs of ``python -m sim.envs.example``: refused before any demonstration with exit
status 2 and one ``error:`` line naming the argument."""

from __future__ import annotations

import pytest

from sim.envs import example

CASES = [
    (["--demos", "1"], "--demos: 1 is less than 2"),
    (["--demos", "0"], "--demos"),
    (["--demos", "four"], "--demos"),
    (["--count", "0"], "--count"),
    (["--count", "-1"], "--count"),
    (["--seed", "-1"], "--seed"),
    (["--seed", "0.5"], "--seed"),
    (["--cups", "5"], "--cups"),
    (["--cups", "0"], "--cups"),
    (["--task", "sweeping"], "--task"),
    (["--order", "backwards"], "--order"),
    (["--coffee-task", "3"], "--coffee-task"),
    (["--frobnicate"], "--frobnicate"),
]


def _refuse(*args, **kwargs):
    raise AssertionError("work started before the arguments were checked")


@pytest.mark.parametrize("arguments, culprit", CASES, ids=[" ".join(a) for a, _ in CASES])
def test_a_bad_argument_is_refused_before_any_work(capsys, monkeypatch, arguments, culprit):
    monkeypatch.setattr(example, "run", _refuse)
    assert example.main(arguments) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert culprit in lines[0]


def test_help_exits_0(capsys):
    assert example.main(["--help"]) == 0
    assert "--debug" in capsys.readouterr().out

"""sim.envs.arguments: the checks behind the environments' one-line refusals (their use per
environment: tests/test_envs_bad_inputs.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim.envs import arguments


@pytest.mark.parametrize("value, error", [(math.nan, ValueError), (-math.inf, ValueError),
                                          ("2", TypeError), (True, TypeError), (None, TypeError)])
def test_real_refuses(value, error) -> None:
    with pytest.raises(error, match="reward"):
        arguments.real("reward", value)


def test_real_flag_pixels_accept_and_convert() -> None:
    assert arguments.real("r", np.float32(0.5)) == 0.5 and arguments.real("r", 3) == 3.0
    assert arguments.flag("f", np.bool_(False)) is False
    assert arguments.pixels("w", np.int64(640), 640) == 640
    with pytest.raises(TypeError, match="f must be True or False"):
        arguments.flag("f", 1)
    with pytest.raises(ValueError, match="w must be from 1 to 640"):
        arguments.pixels("w", 641, 640)


def test_given_environment() -> None:
    assert arguments.given_environment(None) is None
    assert arguments.given_environment({}) is None
    assert arguments.given_environment({"environment": "t"}) == "t"
    with pytest.raises(TypeError, match="reset options must be a dict"):
        arguments.given_environment([1, 2])
    with pytest.raises(ValueError, match="'seed'"):
        arguments.given_environment({"seed": 1})

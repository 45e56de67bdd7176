import numpy as np
import pytest
from demo_factory import pouring_demonstrations

from baselines import (
    DeductionMethod,
    Generation,
    Method,
    MimicGenMethod,
    OracleSegmentDMPMethod,
    RawNearestMethod,
    SegmentDMPMethod,
    TPGMMMethod,
)


def test_every_method_and_the_deduction_satisfy_the_interface():
    for method in (DeductionMethod(), TPGMMMethod(), SegmentDMPMethod(),
                   OracleSegmentDMPMethod(), MimicGenMethod(), RawNearestMethod()):
        assert isinstance(method, Method), method
    assert len({m.name for m in (DeductionMethod(), TPGMMMethod(), SegmentDMPMethod(),
                                 OracleSegmentDMPMethod(), MimicGenMethod(),
                                 RawNearestMethod())}) == 6


def test_the_deduction_adapter_returns_the_deductions_trajectory_and_events():
    from deduction import deduce, generate, ordered_trajectory

    demos = pouring_demonstrations(np.random.default_rng(0), 3)
    method = DeductionMethod()
    model = method.fit(demos)
    human = demos[1]
    generation = method.generate(model, human.objects, human.poses[0], human.poses[-1])
    expected = generate(deduce(demos), dict(human.objects), human.poses[0], human.poses[-1])
    np.testing.assert_allclose(generation.poses, expected)
    done = ordered_trajectory(model, dict(human.objects), human.poses[0], human.poses[-1])
    assert generation.delicate == tuple((s.start, s.end) for s in done.segments)
    assert generation.on_background == done.on_background
    faithful = DeductionMethod(joins="faithful").generate(model, human.objects, human.poses[0],
                                                          human.poses[-1])
    assert faithful.delicate == tuple((s.start, s.end) for s in model.segments)
    assert [e[2] for e in generation.events] == [e.obj for e in model.events]
    assert generation.source == model.validating_index


def test_a_generation_refuses_bad_poses_and_normalises_quaternions():
    with pytest.raises(ValueError, match="shape"):
        Generation(np.zeros((1, 7)), 30.0)
    with pytest.raises(ValueError, match="non-finite"):
        Generation(np.full((3, 7), np.nan), 30.0)
    generation = Generation(np.tile([0.0, 0, 0, 2, 0, 0, 0], (3, 1)), 30.0)
    np.testing.assert_allclose(generation.poses[:, 3], 1.0)


def test_baselines_never_import_the_simulator():
    import ast
    from pathlib import Path

    root = Path(__file__).resolve().parents[1] / "baselines"
    for path in sorted(root.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([node.module or ""] if isinstance(node, ast.ImportFrom) else
                     [a.name for a in node.names] if isinstance(node, ast.Import) else [])
            for name in names:
                assert name.split(".")[0] not in ("sim", "mujoco", "experiments"), (path, name)

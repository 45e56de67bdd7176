"""Benchmark of the exact deduction: wall time and peak memory against size.

Run ``python tests/benchmarks/bench_deduction.py`` (``--quick`` for a short check). Every size
runs in a fresh subprocess, so its peak resident memory is its own; numba's compilation is done
(and cached) before the timed calls. Printed: the median wall time over ``--repeats`` runs, the
peak RSS, and E*/L of the chosen demonstration; then the plain dynamic program of the slow
reference (tests/spec_reference.py) against the fast path on one size where it finishes.

Targets (issue 2): the 4-cup size (R = 8 demonstrations of about 6 s at 30 Hz, S = 5 objects)
in at most 60 s and 4 GB; time about quadratic in R (dissertation Fig. 4.9).
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent)]

TARGET_SECONDS = 60.0  # issue 2: full deduce at the 4-cup size
TARGET_MEMORY_GB = 4.0  # issue 2
SAMPLES_PER_SECOND = 30.0  # Hz, FASTRAK


def demonstrations(count: int, seconds: float, seed: int, cups: int = 4):
    """Synthetic 4-cup pouring demonstrations (``synthetic_pouring``), about ``seconds`` long."""
    from synthetic_pouring import pouring_demonstrations

    return pouring_demonstrations(count, np.random.default_rng(seed), cups, seconds)


def measure(count: int, seconds: float, seed: int, repeats: int, cups: int) -> dict:
    """Time ``deduce`` in this process (called in a child); returns the figures."""
    from deduction import deduce

    demos = demonstrations(count, seconds, seed, cups)
    deduce(demos[:2])  # compile (or load the numba cache) outside the timing
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = deduce(demos)
        times.append(time.perf_counter() - start)
    return {
        "R": count,
        "L": round(float(np.mean([d.length for d in demos])), 1),
        "S": len(result.object_names),
        "median_s": statistics.median(times),
        "peak_gb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20,
        "error": result.error,
    }


def in_child(count: int, seconds: float, seed: int, repeats: int, cups: int = 4) -> dict:
    """Run :func:`measure` in a fresh interpreter so that peak memory is per size."""
    code = (
        f"import json, sys; sys.path[:0] = {[str(HERE), str(HERE.parent)]!r}; "
        f"import bench_deduction as b; "
        f"print(json.dumps(b.measure({count}, {seconds}, {seed}, {repeats}, {cups})))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], check=True, capture_output=True, text=True
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def plain_program_ratio(seed: int) -> dict:
    """The slow reference's plain dynamic program against the fast path on one small size."""
    import spec_reference

    from deduction import deduce

    demos = demonstrations(3, 1.1, seed, cups=1)
    deduce(demos)
    start = time.perf_counter()
    fast = deduce(demos)
    fast_s = time.perf_counter() - start
    start = time.perf_counter()
    plain = spec_reference.deduce(demos)
    plain_s = time.perf_counter() - start
    agree = np.allclose(fast.scores, plain.scores, rtol=1e-9, atol=0)
    return {"R": 3, "L": float(np.mean([d.length for d in demos])), "fast_s": fast_s,
            "plain_s": plain_s, "ratio": plain_s / fast_s, "same_optimum": bool(agree)}  # fmt: skip


def _row(figures: dict) -> str:
    return (
        f"R={figures['R']:>2}  L={figures['L']:>6.1f}  S={figures['S']}  "
        f"median {figures['median_s']:7.2f} s  peak {figures['peak_gb']:5.2f} GB  "
        f"E*/L {figures['error']:.5f}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    repeats = 1 if args.quick else args.repeats
    print("full 4-cup size (R = 8, ~6 s at 30 Hz, S = 5):")
    full = in_child(8, 6.0, args.seed, repeats)
    print("  " + _row(full))
    verdict = full["median_s"] <= TARGET_SECONDS and full["peak_gb"] <= TARGET_MEMORY_GB
    print(f"  target {TARGET_SECONDS:.0f} s / {TARGET_MEMORY_GB:.0f} GB: "
          f"{'met' if verdict else 'NOT met'}")  # fmt: skip
    print("demonstrations R (L ~ 180):")
    counts = (2, 4) if args.quick else (2, 4, 6, 8)
    by_count = [in_child(r, 6.0, args.seed, repeats) for r in counts]
    for figures in by_count:
        print("  " + _row(figures))
    base = by_count[0]["median_s"]
    print("  time / time(R=2): " + ", ".join(
        f"R={f['R']}: {f['median_s'] / base:.1f} (R²/4 = {f['R'] ** 2 / 4:.0f})" for f in by_count
    ))  # fmt: skip
    print("length L (R = 8):")
    durations = (2.0, 4.0) if args.quick else (2.0, 4.0, 6.0, 8.0, 10.0)
    for seconds in durations:
        print("  " + _row(in_child(8, seconds, args.seed, repeats)))
    print("plain dynamic program of the slow reference against the fast path:")
    ratio = plain_program_ratio(args.seed)
    print(f"  R={ratio['R']} L={ratio['L']:.0f} S=2: plain {ratio['plain_s']:.1f} s, fast "
          f"{ratio['fast_s']:.3f} s, ratio {ratio['ratio']:.0f}x, same optimum: "
          f"{ratio['same_optimum']}")  # fmt: skip


if __name__ == "__main__":
    main()

"""Benchmark of the exact deduction: wall time and peak memory against size.

Run ``python tests/benchmarks/bench_deduction.py`` (``--quick`` for a short check, ``--ray`` to
add R = 16, L ~ 600 on a local Ray instance, ``--slowed-lab`` to add the lab people's 4-cup set
of seed 0 slowed down to L ~ 600, a harder long set than the synthetic one). Every size runs in
a fresh subprocess, so its peak resident memory is its own; numba's compilation is done (and
cached) before the timed calls.
Inputs come from fixed seeds: synthetic 4-cup pouring (``synthetic_pouring``), and, when the
simulator is importable, the virtual people of ``sim.demonstrators`` (called through its CLI):
4-cup sets of both orders, seeds 0-2, of the ``lab`` profile (the issue's target) and of the
``tidy`` one (the CLI's default, labelled as such), each with its spread and 3 s verdict.
Printed: medians over ``--repeats`` runs (fewer for sizes whose runs exceed 90 s) of wall and
CPU time (all threads; on a shared machine CPU time of one worker is the steadier figure), peak
RSS, E*/L of the chosen demonstration; fitted
exponents of time in L and in R; two threads against one; the slow reference's plain dynamic
program (tests/spec_reference.py) against the fast path on one size where it finishes.

Targets (issue 13), on this 2-core machine with about one core of throughput:
- R = 8, L ~ 600 (20 s at 30 Hz), S = 5: at most 60 s and 4 GB;
- the 4-cup size (R = 8, L ~ 180): at most 3 s, synthetic and the lab people's sets (worst seed;
  the lab sets with one worker and with deduce's default workers, one after the other);
- time in L (120 .. 600) growing as L^2.5 or less; in R (2 .. 16) no worse than R(R-1).

Targets (issue 29), ``--rates`` (a tracker's own rate; inputs from ``tracker_rates``):
- R = 8, L ~ 2400 (20 s at 120 Hz): at most 60 s and 4 GB peak with deduce's defaults;
- L ~ 1250 (20 s at 60 Hz): at most 15 s; time in L over 300 .. 2400 growing as L^2.2 or less
  (the same 20 s synthetic recordings at 15, 30, 60 and 120 Hz); nothing slower at 30 Hz;
- rows of the virtual people's lab 4-cup set recorded anew at 30, 60 and 120 Hz, and of the
  30 Hz set upsampled (``--slowed-lab`` with ``--rates``: the slowed set upsampled to 60 Hz).
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path[:0] = [str(HERE), str(HERE.parent)]

TARGET_LONG_SECONDS = 60.0  # issue 13: R = 8, L ~ 600
TARGET_SHORT_SECONDS = 3.0  # issue 13: R = 8, L ~ 180
TARGET_MEMORY_GB = 4.0
TARGET_LENGTH_EXPONENT = 2.5
TARGET_RATE_SECONDS = {1250: 15.0, 2400: 60.0}  # issue 29: L ~ 1250 (60 Hz), L ~ 2400 (120 Hz)
TARGET_RATE_EXPONENT = 2.2  # issue 29: time in L over 300 .. 2400
RATE_SECONDS = 20.0  # s: the recordings of the rate sizes (L = 20 s x rate)
RATES = (15.0, 30.0, 60.0, 120.0)  # Hz: L ~ 300, 600, 1200, 2400
SAMPLES_PER_SECOND = 30.0  # Hz, FASTRAK
SEEDS = (1, 2, 3, 4, 5)  # the 4-cup spread
SIM_SEEDS = (0, 1, 2)  # the virtual people's 4-cup spread
# sim.demonstrators --profile: lab (the experiments' default, the issue's target) and tidy (the
# CLI's default, kept for comparison with earlier figures)
SIM_PROFILES = ("lab", "tidy")
ORDERS = ("same", "arbitrary")  # sim.demonstrators --order
SIM_TIMEOUT = 900  # s, for generating one set with the simulator's CLI
REPEAT_BUDGET_SECONDS = 90.0  # no further repeat of a size once its runs took this long


def demonstrations(count: int, seconds: float, seed: int, cups: int = 4):
    """Synthetic 4-cup pouring demonstrations (``synthetic_pouring``), about ``seconds`` long."""
    from synthetic_pouring import pouring_demonstrations

    return pouring_demonstrations(count, np.random.default_rng(seed), cups, seconds)


def measure(source: dict, repeats: int, workers: int, use_ray: bool = False) -> dict:
    """Time ``deduce`` in this process (called in a child); returns the figures.

    ``source`` is ``{"count", "seconds", "seed"}`` (synthetic) or ``{"file"}`` (an .npz set);
    ``workers`` 0 is deduce's default.
    """
    from deduction import deduce, load_demonstrations

    if "file" in source:
        demos = load_demonstrations(source["file"])
    else:
        demos = demonstrations(source["count"], source["seconds"], source["seed"])
    if "rate" in source:  # the same recordings at another tracker rate
        from tracker_rates import upsampled

        demos = upsampled(demos, source["rate"])
    options: dict = {"progress": False}
    if workers:
        options["workers"] = workers
    executor = None
    if use_ray:
        from deduction.distributed import RayExecutor

        executor = RayExecutor()
        options["executor"] = executor
        deduce(demos[:3], **options)  # workers import and compile outside the timing
    deduce(demos[:2], workers=1, progress=False)  # compile (or load the cache) outside the timing
    times, cpu = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), _cpu_seconds()
        result = deduce(demos, **options)
        times.append(time.perf_counter() - start)
        cpu.append(_cpu_seconds() - start_cpu)
        if sum(times) > REPEAT_BUDGET_SECONDS:  # a long size: fewer runs (printed)
            break
    if executor is not None:
        executor.close()
    if not workers:
        from deduction.parallel import default_workers
        from deduction.progress import estimated_seconds

        lengths = [d.length for d in demos]
        workers = default_workers(len(demos), estimated_seconds(lengths, len(result.object_names)))
    return {
        "workers": "ray" if use_ray else workers,
        "R": len(demos),
        "L": round(float(np.mean([d.length for d in demos])), 1),
        "rate": demos[0].rate,
        "S": len(result.object_names),
        "median_s": statistics.median(times),
        "cpu_s": statistics.median(cpu),
        "runs": len(times),
        "peak_gb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20,
        "error": result.error,
    }


def _cpu_seconds() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def in_child(source: dict, repeats: int, workers: int = 1, use_ray: bool = False) -> dict:
    """Run :func:`measure` in a fresh interpreter so that peak memory is per size."""
    code = (
        f"import json, sys; sys.path[:0] = {[str(HERE), str(HERE.parent)]!r}; "
        f"import bench_deduction as b; "
        f"print(json.dumps(b.measure({source!r}, {repeats}, {workers}, {use_ray})))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], check=True, capture_output=True, text=True
    ).stdout
    return json.loads(out.strip().splitlines()[-1])


def synthetic(count: int, seconds: float, seed: int = SEEDS[0]) -> dict:
    """A synthetic source of ``count`` demonstrations of about ``seconds`` s."""
    return {"count": count, "seconds": seconds, "seed": seed}


def simulated_sets(
    folder: Path, seeds: tuple[int, ...], profile: str, order: str
) -> list[tuple[int, Path]]:
    """4-cup sets of the simulator's virtual people of one profile and order, by seed.

    ``profile`` is ``sim.demonstrators``' ``--profile`` (``tidy``, its default, or ``lab``);
    ``order`` its ``--order`` (``same`` or ``arbitrary``). None when sim is unavailable.
    """
    sets = []
    for seed in seeds:
        out = folder / f"pour4-{profile}-{order}-{seed}.npz"
        command = [sys.executable, "-m", "sim.demonstrators", "pouring", "--cups", "4",
                   "--order", order, "--count", "8", "--seed", str(seed), "--profile", profile,
                   "--out", str(out)]  # fmt: skip
        try:
            subprocess.run(command, cwd=ROOT, check=True, capture_output=True, text=True,
                           timeout=SIM_TIMEOUT)  # fmt: skip
        except (subprocess.SubprocessError, OSError) as error:
            detail = getattr(error, "stderr", "") or str(error)
            print(f"  sim.demonstrators unavailable ({detail.strip().splitlines()[-1:]}); "
                  "skipping the virtual people's sets")  # fmt: skip
            return []
        sets.append((seed, out))
    return sets


SLOWED_SAMPLES = 600  # issue 13: a 20 s recording at 30 Hz


def slowed_set(source: Path, out: Path, samples: float = SLOWED_SAMPLES) -> Path:
    """The demonstrations of ``source`` played slower, so that their mean length is
    ``samples``: each coordinate (position and quaternion components) linearly interpolated
    at the new samples, quaternions renormalised; objects and rate kept (a slower person, the
    same tracker). Written to ``out`` (npz)."""
    from deduction import Demonstration, load_demonstrations, save_demonstrations

    demos = load_demonstrations(source)
    factor = samples / float(np.mean([len(d.poses) for d in demos]))
    slowed = []
    for demo in demos:
        length = len(demo.poses)
        times = np.linspace(0.0, length - 1.0, int(round((length - 1) * factor)) + 1)
        poses = np.column_stack([np.interp(times, np.arange(length), demo.poses[:, k])
                                 for k in range(7)])  # fmt: skip
        poses[:, 3:] /= np.linalg.norm(poses[:, 3:], axis=1, keepdims=True)
        slowed.append(Demonstration(poses, demo.objects, demo.rate))
    save_demonstrations(out, slowed)
    return out


def slowed_lab(folder: Path) -> None:
    """Print one worker and two on the lab people's same-order 4-cup set of seed 0 slowed to
    L ~ SLOWED_SAMPLES, against the 60 s / 4 GB target (one run each: about a minute)."""
    sets = simulated_sets(folder, SIM_SEEDS[:1], "lab", "same")
    if not sets:
        return
    path = slowed_set(sets[0][1], folder / "pour4-lab-same-0-slowed.npz")
    print(f"lab people, same order, seed {SIM_SEEDS[0]}, slowed to L ~ {SLOWED_SAMPLES}:")
    for workers in (1, 2):
        figures = in_child({"file": str(path)}, 1, workers=workers)
        print(f"  {workers} worker{'s' if workers > 1 else ''}: " + _row(figures) + "  "
              + long_target(figures["median_s"], figures["peak_gb"]))


def long_target(seconds: float, peak_gb: float) -> str:
    """The verdict on the long size's target: at most TARGET_LONG_SECONDS and
    TARGET_MEMORY_GB."""
    met = seconds <= TARGET_LONG_SECONDS and peak_gb <= TARGET_MEMORY_GB
    return f"target {TARGET_LONG_SECONDS:.0f} s / {TARGET_MEMORY_GB:.0f} GB: {_verdict(met)}"


def spread_summary(figures: list[dict]) -> str:
    """Median, min and max over seeds of wall and CPU time, and the 3 s verdict (worst seed)."""
    wall = [f["median_s"] for f in figures]
    cpu = [f["cpu_s"] for f in figures]
    return (
        f"over seeds: median {statistics.median(wall):.2f} s, min {min(wall):.2f}, max "
        f"{max(wall):.2f} (cpu median {statistics.median(cpu):.2f}, min {min(cpu):.2f}, max "
        f"{max(cpu):.2f}); target {TARGET_SHORT_SECONDS:.0f} s: "
        f"{_verdict(max(wall) <= TARGET_SHORT_SECONDS)} (worst seed, wall), "
        f"{_verdict(max(cpu) <= TARGET_SHORT_SECONDS)} (worst seed, cpu)"
    )


def simulated_spread(folder: Path, seeds: tuple[int, ...], profile: str, repeats: int,
                     default_workers: bool = False) -> None:
    """Print the rows and the spread over seeds of one profile's 4-cup sets, per order: one
    worker, and with ``default_workers`` also deduce's default (two threads when a core is
    idle), each set measured both ways one after the other."""
    for order in ORDERS:
        sets = simulated_sets(folder, seeds, profile, order)
        if not sets:
            return
        print(f"  {profile} people, {order} order:")
        figures, defaults = [], []
        for seed, path in sets:
            figures.append(in_child({"file": str(path)}, repeats))
            print(f"    seed {seed}: " + _row(figures[-1]))
            if default_workers:
                defaults.append(in_child({"file": str(path)}, repeats, workers=0))
                print(f"    seed {seed}: " + _row(defaults[-1])
                      + f"  (deduce's default, threads: {defaults[-1]['workers']})")
        print("    one worker " + spread_summary(figures))
        if default_workers:
            print("    deduce's default " + spread_summary(defaults))


def rate_sizes(folder: Path, slowed: bool, repeats: int) -> None:
    """Print the issue-29 sizes: the same 20 s synthetic recordings at every rate of RATES (one
    worker and deduce's default), the fitted exponent in L over them, the virtual people's lab
    set recorded anew at 30, 60 and 120 Hz and upsampled from 30 Hz, each against its target.

    The synthetic sizes run in ``repeats`` rounds, every size once a round (each run in its own
    child), and each size's figure is its median over the rounds. Rounds, not repeats of one
    size: this shared machine's throughput changes by 30-60 % over minutes, and a slow spell
    during one size alone moved the exponent by up to 0.3; within a round every size sees about
    the same machine. Each round's own exponent is printed too."""
    from tracker_rates import FASTRAK_RATE, HIGH_RATES, recorded_anew

    print(f"tracker rates: the same {RATE_SECONDS:.0f} s synthetic recordings (R = 8) at "
          f"{', '.join(f'{r:.0f}' for r in RATES)} Hz (upsampled from 30 Hz), {repeats} "
          f"rounds:")
    runs: dict[str, list[list[dict]]] = {"1 worker": [], "deduce's default": []}
    for round_ in range(repeats):
        for label, workers in (("1 worker", 1), ("deduce's default", 0)):
            figures = [in_child({**synthetic(8, RATE_SECONDS), "rate": rate}, 1, workers)
                       for rate in RATES]
            runs[label].append(figures)
            lengths = [f["L"] for f in figures]
            print(f"  round {round_ + 1}, {label}: "
                  + ", ".join(f"{f['median_s']:.2f}" for f in figures) + " s; wall ~ L^"
                  f"{fitted_exponent(lengths, [f['median_s'] for f in figures]):.2f}",
                  flush=True)
    for label, rounds in runs.items():
        rows = [_median_figures([r[k] for r in rounds]) for k in range(len(RATES))]
        for rate, row in zip(RATES, rows, strict=True):
            print(f"  {rate:5.0f} Hz, {label + ':':17s} " + _row(row)
                  + (f" (threads: {row['workers']})  " + _rate_target(row)
                     if label != "1 worker" else ""))
        lengths = [f["L"] for f in rows]
        wall = fitted_exponent(lengths, [f["median_s"] for f in rows])
        cpu = fitted_exponent(lengths, [f["cpu_s"] for f in rows])
        print(f"  {label}: wall time ~ L^{wall:.2f}, cpu time ~ L^{cpu:.2f} over L = "
              f"{lengths[0]:.0f} .. {lengths[-1]:.0f}, medians of {len(rounds)} rounds "
              f"(target {TARGET_RATE_EXPONENT} or less: wall "
              f"{_verdict(wall <= TARGET_RATE_EXPONENT)}, cpu "
              f"{_verdict(cpu <= TARGET_RATE_EXPONENT)})")
    print("  the virtual people (lab, same order, seed 0), recorded anew and upsampled:")
    try:
        base = recorded_anew(folder / "lab-30.npz", FASTRAK_RATE, SIM_SEEDS[0])
    except ImportError as error:
        print(f"    sim unavailable ({error}); skipping")
        return
    for rate in HIGH_RATES:
        anew = recorded_anew(folder / f"lab-{rate:.0f}.npz", rate, SIM_SEEDS[0])
        for label, source in (("recorded anew", {"file": str(anew)}),
                              ("upsampled    ", {"file": str(base), "rate": rate})):
            figures = in_child(source, 1, workers=0)
            print(f"    {rate:5.0f} Hz {label}, deduce's default: " + _row(figures))
    if slowed:
        sets = simulated_sets(folder, SIM_SEEDS[:1], "lab", "same")
        if sets:
            path = slowed_set(sets[0][1], folder / "lab-same-0-slowed.npz")
            figures = in_child({"file": str(path), "rate": HIGH_RATES[0]}, 1, workers=0)
            print(f"    slowed to L ~ {SLOWED_SAMPLES} at 30 Hz, upsampled to "
                  f"{HIGH_RATES[0]:.0f} Hz, deduce's default: " + _row(figures))


def _rate_target(figures: dict) -> str:
    """The verdict of an issue-29 size on its target (the nearest of TARGET_RATE_SECONDS within
    a quarter of its L), or '' for sizes without one."""
    for length, seconds in TARGET_RATE_SECONDS.items():
        if abs(figures["L"] - length) <= 0.25 * length:
            met = figures["median_s"] <= seconds and figures["peak_gb"] <= TARGET_MEMORY_GB
            return (f"target L ~ {length}: {seconds:.0f} s / {TARGET_MEMORY_GB:.0f} GB: "
                    f"{_verdict(met)}")
    return ""


def _median_figures(runs: list[dict]) -> dict:
    """One size's figures over several runs: median times, the largest peak, runs counted."""
    return {**runs[0], "median_s": statistics.median(f["median_s"] for f in runs),
            "cpu_s": statistics.median(f["cpu_s"] for f in runs), "runs": len(runs),
            "peak_gb": max(f["peak_gb"] for f in runs)}


def fitted_exponent(x: list[float], y: list[float]) -> float:
    """Slope of log y against log x (least squares)."""
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def plain_program_ratio(seed: int) -> dict:
    """The slow reference's plain dynamic program against the fast path on one small size."""
    import spec_reference

    from deduction import deduce

    demos = demonstrations(3, 1.1, seed, cups=1)
    deduce(demos, workers=1)
    start = time.perf_counter()
    fast = deduce(demos, workers=1)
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
        f"median {figures['median_s']:7.2f} s (cpu {figures['cpu_s']:7.2f} s, "
        f"{figures['runs']} runs)  peak {figures['peak_gb']:5.2f} GB  E*/L {figures['error']:.5f}"
    )


def _verdict(met: bool) -> str:
    return "met" if met else "NOT met"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--ray", action="store_true", help="also R = 16, L ~ 600 on local Ray")
    parser.add_argument("--no-sim", action="store_true", help="skip the simulator's sets")
    parser.add_argument("--slowed-lab", action="store_true",
                        help="also the lab people's 4-cup set of seed 0 slowed to L ~ 600")
    parser.add_argument("--rates", action="store_true",
                        help="also the issue-29 sizes at 15-120 Hz (L ~ 300 .. 2400)")
    parser.add_argument("--only-rates", action="store_true",
                        help="the issue-29 sizes only (implies --rates)")
    args = parser.parse_args()
    repeats = 1 if args.quick else args.repeats
    if args.only_rates:
        with tempfile.TemporaryDirectory() as folder:
            rate_sizes(Path(folder), args.slowed_lab and not args.no_sim, repeats)
        return
    seeds = SEEDS[:2] if args.quick else SEEDS

    print("4-cup size (R = 8, ~6 s at 30 Hz, S = 5), one worker, synthetic, seeds", seeds)
    spread = [in_child(synthetic(8, 6.0, seed), repeats) for seed in seeds]
    for seed, figures in zip(seeds, spread, strict=True):
        print(f"  seed {seed}: " + _row(figures))
    print("  " + spread_summary(spread))
    if not args.no_sim:
        sim_seeds = SIM_SEEDS[:2] if args.quick else SIM_SEEDS
        print("4-cup sets of the simulator's virtual people (R = 8, S = 5), one worker (lab: "
              "also deduce's default), seeds", sim_seeds)  # fmt: skip
        with tempfile.TemporaryDirectory() as folder:
            for profile in SIM_PROFILES:
                simulated_spread(Path(folder), sim_seeds, profile, repeats,
                                 default_workers=profile == "lab")

    print("length L (R = 8), one worker:")
    durations = (4.0, 8.0) if args.quick else (4.0, 8.0, 12.0, 16.0, 20.0)
    by_length = [in_child(synthetic(8, seconds), repeats) for seconds in durations]
    for figures in by_length:
        print("  " + _row(figures))
    lengths = [f["L"] for f in by_length]
    exponent = fitted_exponent(lengths, [f["median_s"] for f in by_length])
    cpu_exponent = fitted_exponent(lengths, [f["cpu_s"] for f in by_length])
    print(f"  fitted wall time ~ L^{exponent:.2f}, cpu time ~ L^{cpu_exponent:.2f} (target "
          f"{TARGET_LENGTH_EXPONENT} or less: {_verdict(exponent <= TARGET_LENGTH_EXPONENT)})")

    print("demonstrations R (L ~ 180), one worker:")
    counts = (2, 4, 8) if args.quick else (2, 4, 8, 16)
    by_count = [spread[0] if r == 8 else in_child(synthetic(r, 6.0), repeats) for r in counts]
    for figures in by_count:
        print("  " + _row(figures))
    exponent = fitted_exponent(counts, [f["median_s"] for f in by_count])
    cpu_exponent = fitted_exponent(counts, [f["cpu_s"] for f in by_count])
    pairs = fitted_exponent(counts, [r * (r - 1) for r in counts])
    print(f"  fitted wall time ~ R^{exponent:.2f}, cpu time ~ R^{cpu_exponent:.2f}; R(R-1) over "
          f"these R ~ R^{pairs:.2f}: {_verdict(exponent <= pairs)}")  # fmt: skip

    print("two worker threads against one (deduce's default: two when a core is idle):")
    for label, one in (("4-cup", spread[0]), ("long", by_length[-1])):
        source = synthetic(8, 6.0 if label == "4-cup" else durations[-1])
        two = in_child(source, repeats, workers=2)
        print(f"  {label}: " + _row(two) + "  (2 workers)")
        print(f"    time(1 worker) / time(2 workers) = {one['median_s'] / two['median_s']:.2f}")
        if label == "long":
            fastest = min(one["median_s"], two["median_s"])
            print("    " + long_target(fastest, two["peak_gb"]))

    if args.slowed_lab and not args.no_sim:
        with tempfile.TemporaryDirectory() as folder:
            slowed_lab(Path(folder))

    if args.rates:
        with tempfile.TemporaryDirectory() as folder:
            rate_sizes(Path(folder), args.slowed_lab and not args.no_sim, repeats)

    if args.ray:
        print("R = 16, L ~ 600 on a local Ray instance (one task per validating demonstration):")
        print("  " + _row(in_child(synthetic(16, 20.0), 1, use_ray=True)))

    print("plain dynamic program of the slow reference against the fast path:")
    ratio = plain_program_ratio(SEEDS[0])
    print(f"  R={ratio['R']} L={ratio['L']:.0f} S=2: plain {ratio['plain_s']:.1f} s, fast "
          f"{ratio['fast_s']:.3f} s, ratio {ratio['ratio']:.0f}x, same optimum: "
          f"{ratio['same_optimum']}")  # fmt: skip


if __name__ == "__main__":
    main()

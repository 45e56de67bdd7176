"""Probe every command line of sim and experiments and every ToolHandling environment with
bad or edge-case inputs, and print the tally of issue 15: tried, refused cleanly, tracebacks,
silently accepted (and ran on past the time limit).

    PYTHONPATH=$PWD .venv/bin/python tests/benchmarks/probe_cli_inputs.py [--timeout 60]
        [--only sim.demonstrators,env] [--skip-slow] [--list]

Each command-line probe runs in a fresh interpreter (``python -c`` with the packages named in
the probe hidden from import, as a missing optional extra would be), so a probe of older
code that computes instead of refusing is stopped after ``--timeout`` seconds. The
environment probes run in one interpreter through the public gymnasium API.

A probe counts as

- ``refused``: non-zero exit (a raised exception of the expected type for an environment),
  no traceback, and the message names the culprit; ``one-line`` says how many of those
  followed the convention exactly (one ``error: ...`` line, exit status 2);
- ``handled``: a probe of something that must still work (a CSV replay with ``--task``, a
  missing video extra, a 0-sample demonstration left out of ``stats``) did;
- ``traceback``: a raw traceback (an environment: an unexpected exception type);
- ``unclear``: refused without a traceback but the message does not name the culprit;
- ``silent``: accepted (exit 0, or no exception) with wrong or missing results;
- ``timeout``: still running after ``--timeout`` seconds without refusing (the quickstart
  probe, a whole run, gets at least 300 s).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

BLOCKER = """
import importlib.abc, os, runpy, sys
_hidden = tuple(n for n in os.environ.get("PROBE_HIDE", "").split(",") if n)
class _Hide(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in _hidden:
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
sys.meta_path.insert(0, _Hide())
sys.argv = sys.argv[1:]
runpy.run_module(sys.argv[0], run_name="__main__", alter_sys=True)
"""
UNWRITABLE = "/proc/no-such-folder"  # nothing can be created under /proc, even as root


@dataclass(frozen=True)
class Probe:
    """One command line: ``module`` run with ``argv`` ({d} the data folder); ``culprit`` is
    what a clean refusal names; ``accept`` a check of a run that may succeed (then it is
    no bad input but a feature that must still work, e.g. without an extra)."""

    entry: str
    argv: tuple[str, ...]
    culprit: str
    hide: tuple[str, ...] = ()
    slow: bool = False
    accept: str = ""  # "quickstart-no-video", "replay-csv", "stats-no-empty", "replay-no-video",
    # "deduce-glob", "deduce-jitter", "warned" (exit 0 with a warning naming the culprit)


@dataclass
class Outcome:
    probe: str
    kind: str
    one_line: bool = False
    detail: str = ""
    seconds: float = 0.0
    extra: dict = field(default_factory=dict)


def _probes() -> list[Probe]:
    d = "{d}"
    good, out = f"{d}/jam.npz", f"{d}/new.npz"
    demo = "sim.demonstrators"
    jam = ("jam", "--count", "1")
    probes = [Probe(demo, a, c) for a, c in [
        ((*jam, "--seed", "-1", "--out", out), "--seed"),
        ((*jam, "--seed", "x", "--out", out), "--seed"),
        (("jam", "--count", "0", "--out", out), "--count"),
        (("jam", "--count", "-3", "--out", out), "--count"),
        ((*jam, "--out", f"{d}/folder"), "folder"),
        ((*jam, "--out", f"{d}/new.csv"), "new.csv"),
        ((*jam, "--out", f"{d}/new"), "new"),
        ((*jam, "--out", f"{UNWRITABLE}/x.npz"), "/proc"),
        ((*jam, "--out", f"{d}/a-file/x.npz"), "a-file"),
        (("pouring", "--cups", "5", "--order", "same", "--out", out), "--cups"),
        (("pouring", "--cups", "2", "--order", "backwards", "--out", out), "--order"),
        (("coffee", "--coffee-task", "3", "--out", out), "--coffee-task"),
        (("redundant", "--mix", "9+9", "--out", out), "--mix"),
        (("plot", f"{d}/missing.npz", "--out", f"{d}/p.png"), "missing.npz"),
        (("plot", f"{d}/folder", "--out", f"{d}/p.png"), "folder"),
        (("plot", good, "--index", "-1", "--out", f"{d}/p.png"), "--index"),
        (("plot", good, "--index", "7", "--out", f"{d}/p.png"), "7"),
        (("plot", good, "--out", f"{d}/p.txt"), "p.txt"),
        (("plot", good, "--out", f"{d}/folder"), "folder"),
        (("plot", f"{d}/empty.npz", "--out", f"{d}/p.png"), "empty.npz"),
        (("stats", f"{d}/missing.npz"), "missing.npz"),
        (("stats", f"{d}/empty.npz"), "empty.npz"),
        (("stats", f"{d}/text.npz"), "text.npz"),
        (("stats", f"{d}/folder"), "folder"),
        (("calibration", "--count", "0"), "--count"),
        (("calibration", "--seed", "-5"), "--seed"),
    ]]
    probes.append(Probe(demo, ("stats", f"{d}/zero.npz"), "demonstration 0",
                        accept="stats-no-empty"))
    replay = ("replay", good, "--demo", "0")
    csv = ("replay", f"{d}/one.csv", "--demo", "0")
    probes += [Probe("sim", a, c) for a, c in [
        (("replay", f"{d}/missing.npz", "--demo", "0"), "missing.npz"),
        (("replay", f"{d}/folder", "--demo", "0"), "folder"),
        (("replay", f"{d}/empty.npz", "--demo", "0"), "empty.npz"),
        (("replay", f"{d}/text.npz", "--demo", "0"), "text.npz"),
        (("replay", good, "--demo", "-1"), "--demo"),
        (("replay", good, "--demo", "9"), "--demo"),
        (("replay", good), "--demo"),
        ((*replay, "--seed", "-1"), "--seed"),
        ((*replay, "--video", f"{d}/folder"), "folder"),
        ((*replay, "--video", f"{d}/v.avi"), "v.avi"),
        ((*replay, "--video", f"{d}/a-file/v.mp4"), "a-file"),
        ((*replay, "--video", f"{UNWRITABLE}/v.mp4"), "/proc"),
        (csv, "--task"),
        ((*csv, "--task", "pouring", "--targets", "B,Z"), "--targets"),
    ]]
    probes.append(Probe("sim", (*csv, "--task", "pouring", "--targets", "B,C", "--no-robot"),
                        "task", accept="replay-csv"))
    probes.append(Probe("sim", (*replay, "--no-robot", "--video", f"{d}/run.mp4"), "video",
                        hide=("imageio", "imageio_ffmpeg"), accept="replay-no-video"))
    example = "sim.envs.example"
    probes += [Probe(example, a, c) for a, c in [
        (("--demos", "1"), "--demos"), (("--demos", "0"), "--demos"),
        (("--count", "0"), "--count"), (("--count", "-1"), "--count"),
        (("--seed", "-1"), "--seed"), (("--cups", "5"), "--cups"), (("--cups", "0"), "--cups"),
        (("--task", "sweeping"), "--task"), (("--coffee-task", "3"), "--coffee-task"),
    ]]
    run = ("run", "table-4.4", "--no-progress", "--quick")
    probes += [Probe("experiments", a, c, hide=h) for a, c, h in [
        (("run", "table-0.0", "--workers", "1"), "table-0.0", ()),
        ((*run, "--workers", "0"), "--workers", ()),
        ((*run, "--workers", "-2"), "--workers", ()),
        ((*run, "--out", f"{d}/a-file"), "a-file", ()),
        ((*run, "--out", f"{UNWRITABLE}/results"), "/proc", ()),
        ((*run, "--executor", "ray"), "ray", ("ray",)),
        ((*run, "--address", "ray://head:10001"), "--address", ()),
        (("all", "--quick", "--no-progress", "--out", f"{UNWRITABLE}/results"), "/proc", ()),
        (("all", "--quick", "--out", f"{d}/a-file"), "a-file", ()),
        (("check", "table-0.0"), "table-0.0", ()),
        (("list", "--tag", "no-such-tag"), "no-such-tag", ()),
        (("quickstart", "--seed", "-1", "--out", f"{d}/qs"), "--seed", ()),
        (("quickstart", "--out", f"{d}/a-file"), "a-file", ()),
    ]]
    # issue 28: own recordings through python -m deduction, the robomimic export
    rec = ("deduce", f"{d}/rec/demo0.csv", f"{d}/rec/demo1.csv")
    probes += [Probe("deduction", a, c) for a, c in [
        (("deduce", f"{d}/mm/demo0.csv", f"{d}/rec/demo1.csv"), "millimetres?"),
        (("deduce", f"{d}/deg/demo0.csv", f"{d}/rec/demo1.csv"), "degrees?"),
        (("deduce", f"{d}/huge/demo0.csv", f"{d}/rec/demo1.csv"), "1e+308"),
        (("deduce", f"{d}/jitter/demo0.csv", f"{d}/rec/demo1.csv"), "--resample"),
        (("deduce", f"{d}/rec/demo0.objects.csv", f"{d}/rec/demo1.csv"), "demo0.csv"),
        (("generate", f"{d}/result.json", "--objects", f"{d}/spun.objects.csv", "--start",
          "0.3,-0.25,0,1,0,0,0", "--end", "0.3,-0.25,0,1,0,0,0", "--out", f"{d}/t.csv"),
         "1e+300"),
        (("generate", f"{d}/result.json", "--objects", f"{d}/rec/demo0.objects.csv", "--start",
          "1e308,0,0,1,0,0,0", "--end", "0.3,-0.25,0,1,0,0,0", "--out", f"{d}/t.csv"),
         "--start"),
    ]]
    probes += [
        Probe("deduction", (*rec, f"{d}/rec/demo0.objects.csv", f"{d}/rec/demo1.objects.csv"),
              "side file", accept="deduce-glob"),
        Probe("deduction", ("deduce", f"{d}/jitter/demo0.csv", f"{d}/rec/demo1.csv",
                            "--resample", "30"), "jitter", accept="deduce-jitter"),
        Probe("deduction", ("generate", f"{d}/result.json", "--objects",
                            f"{d}/extra.objects.csv", "--start", "0.3,-0.25,0,1,0,0,0", "--end",
                            "0.3,-0.25,0,1,0,0,0", "--out", f"{d}/t.csv"), "'F'",
              accept="warned"),
    ]
    probes += [Probe("sim.envs.export", a, c) for a, c in [
        (("tool-handling/none/people-v0", f"{d}/x.hdf5"), "tool-handling/none/people-v0"),
        (("tool-handling/none/people-v0", f"{d}/x.txt"), "x.txt"),
    ]]
    probes.append(Probe("experiments", ("quickstart", "--out", f"{d}/quickstart"), "video",
                        hide=("imageio", "imageio_ffmpeg"), slow=True,
                        accept="quickstart-no-video"))
    return probes


def _make_data(folder: Path, python: str, env: dict[str, str]) -> None:
    """The files the probes read: a good jam file, a CSV pour, broken ones, a 0-sample one."""
    code = f"""
import json, numpy as np
from pathlib import Path
from deduction import save_demonstrations
from deduction.io import FORMAT, save_demonstration_csv
from sim.demonstrators.jam import jam
from sim.demonstrators.pouring import pouring
d = Path({str(folder)!r})
save_demonstrations(d / "jam.npz", jam(1, np.random.default_rng(0)), metadata={{"task": "jam"}})
save_demonstration_csv(d / "one.csv", pouring(("B", "C"), "same", 1, np.random.default_rng(1))[0])
poses = np.zeros((10, 7)); poses[:, 3] = 1; poses[:, 0] = np.linspace(0, 0.1, 10)
np.savez(d / "zero.npz", format=np.array(FORMAT), rate=np.array(30.0),
         object_names=np.array(["B"]), lengths=np.array([0, 10]), poses=poses,
         objects=np.zeros((2, 1, 4)), metadata=np.array(json.dumps({{"task": "pouring"}})))
"""
    subprocess.run([python, "-c", code], env=env, check=True, capture_output=True)
    _make_recordings(folder, python, env)
    (folder / "empty.npz").write_bytes(b"")
    (folder / "text.npz").write_text("t,x,y\n0,1,2\n")
    (folder / "a-file").write_text("not a folder")
    (folder / "folder").mkdir()


def _make_recordings(folder: Path, python: str, env: dict[str, str]) -> None:
    """Own recordings (issue 28): a good folder rec/ of two CSV pours with their side files,
    copies of demo0 in millimetres, with a yaw in degrees, a position of 1e308 m, jittered
    times; a deduction result and tables for generate (an extra object, a yaw of 1e300)."""
    code = f"""
import numpy as np
from pathlib import Path
from deduction import deduce, save_deduction
from deduction.io import load_demonstration_csv, save_demonstration_csv
from sim.demonstrators.pouring import pouring
d = Path({str(folder)!r})
demos = pouring(("B", "C"), "same", 2, np.random.default_rng(3))
for k, demo in enumerate(demos):
    save_demonstration_csv(d / "rec" / f"demo{{k}}.csv", demo)
save_deduction(d / "result.json", deduce(demos))
def edited(name, column, change, side=None):
    lines = (d / "rec" / "demo0.csv").read_text().splitlines()
    rows = [lines[0]] + [",".join(change(i, c, v) for c, v in enumerate(row.split(",")))
                         for i, row in enumerate(lines[1:])]
    (d / name).mkdir(exist_ok=True)
    (d / name / "demo0.csv").write_text("\\n".join(rows) + "\\n")
    (d / name / "demo0.objects.csv").write_text(side or (d / "rec" / "demo0.objects.csv"
                                                          ).read_text())
edited("mm", 1, lambda i, c, v: repr(float(v) * 1000) if c in (1, 2, 3) else v)
edited("huge", 1, lambda i, c, v: "1e308" if (i, c) == (4, 1) else v)
edited("jitter", 0, lambda i, c, v: repr(float(v) + (0.002 if i % 3 == 1 else 0.0))
       if c == 0 else v)
objects = (d / "rec" / "demo0.objects.csv").read_text().splitlines()
degrees = [objects[0]] + [",".join(row.split(",")[:4] + ["90.0"]) for row in objects[1:]]
edited("deg", 0, lambda i, c, v: v, "\\n".join(degrees) + "\\n")
(d / "extra.objects.csv").write_text("\\n".join(objects + ["F,0.3,0.2,0.0,0.0"]) + "\\n")
spun = [objects[0], ",".join(objects[1].split(",")[:4] + ["1e300"])] + objects[2:]
(d / "spun.objects.csv").write_text("\\n".join(spun) + "\\n")
"""
    subprocess.run([python, "-c", code], env=env, check=True, capture_output=True)


def _classify(probe: Probe, status: int | None, out: str, err: str, folder: Path) -> Outcome:
    name = f"{probe.entry} {' '.join(probe.argv)}".replace("{d}/", "")
    if status is None:
        return Outcome(name, "timeout", detail="no refusal within the time limit")
    lines = [line for line in err.strip().splitlines() if line.strip()]
    if probe.accept:
        return _check_accepted(probe, name, status, out, err, folder)
    if "Traceback" in err:
        return Outcome(name, "traceback", detail=lines[-1][:160] if lines else "")
    if status == 0:
        return Outcome(name, "silent", detail="exit 0")
    message = err.replace(str(folder) + "/", "")
    one_line = status == 2 and len(lines) == 1 and lines[0].startswith("error: ")
    kind = "refused" if probe.culprit in message else "unclear"
    return Outcome(name, kind, one_line, (lines[-1] if lines else "")[:160])


def _check_accepted(probe: Probe, name: str, status: int, out: str, err: str,
                    folder: Path) -> Outcome:
    """Probes of a feature that must still work (a CSV, a missing extra, an empty demo)."""
    if "Traceback" in err:
        return Outcome(name, "traceback", detail=err.strip().splitlines()[-1][:160])
    if probe.accept in ("deduce-glob", "deduce-jitter", "warned"):
        said = {"deduce-glob": "skipped 2 objects side file(s)",
                "deduce-jitter": "jitter up to", "warned": "warning: "}[probe.accept]
        told = out + err  # log lines go to standard output (deduction.console)
        ok = status == 0 and said in told and (probe.accept != "warned" or probe.culprit in told)
        return Outcome(name, "handled" if ok else ("unclear" if status else "silent"), ok,
                       said if ok else f"exit {status}: {(err.strip().splitlines() or [''])[-1]}")
    if probe.accept == "stats-no-empty":
        if status == 2 and probe.culprit in err:
            return Outcome(name, "refused", len(err.strip().splitlines()) == 1, err.strip())
        ok = status == 0 and "left out: demonstrations 0" in out
        return Outcome(name, "handled" if ok else "silent", ok,
                       "left out and said so" if ok else "averaged in a 0-sample demonstration")
    if probe.accept == "replay-csv":
        try:
            result = json.loads(out)
            ok = status == 0 and result["task"] == "pouring" and result["targets"] == ["B", "C"]
        except (json.JSONDecodeError, KeyError, TypeError):
            ok = False
        return Outcome(name, "handled" if ok else ("unclear" if status else "silent"), ok,
                       "replayed" if ok else (err.strip().splitlines() or [""])[-1][:160])
    if probe.accept == "replay-no-video":
        try:
            result = json.loads(out)
            ok = status == 0 and "video" not in result["execution"]
        except (json.JSONDecodeError, KeyError, TypeError):
            ok = False
        ok = ok and not (folder / "run.mp4").exists() and "'video' extra" in err
        return Outcome(name, "handled" if ok else ("unclear" if status else "silent"), ok,
                       "scored, warned, no video" if ok else f"exit {status}")
    # quickstart-no-video: it must run and score, warn, and not claim the video
    claims_video = "quickstart.mp4" in out.split("5. Wrote")[-1]
    not_run = "not executable" in out
    ok = status in (0, 3) and not claims_video and not not_run and "'video' extra" in err
    detail = ("scored, warned, no video claimed" if ok else
              f"exit {status}; robot not run: {not_run}; claims quickstart.mp4: {claims_video}")
    return Outcome(name, "handled" if ok else "silent", ok, detail)


ENV_PROBES = r"""
import dataclasses, json, math, warnings
import gymnasium, numpy as np
import sim
from sim import demonstrators
from sim.envs import COFFEE_ID, FRUIT_JAM_ID, POURING_ID
IDS = {"pouring": POURING_ID, "coffee": COFFEE_ID, "jam": FRUIT_JAM_ID}
LIGHT = {"pouring": {"granules": False}, "coffee": {"granules_per_jar": 0}, "jam": {}}
def report(name, kind, detail=""):
    print(json.dumps({"probe": name, "kind": kind, "detail": str(detail)[:160]}), flush=True)
class Wrong(Exception):
    pass
def expect(name, call, errors, culprit):
    try:
        call()
    except Wrong as error:
        report(name, "silent", error)
    except errors as error:
        named = culprit in str(error) and "\n" not in str(error)
        report(name, "refused" if named else "unclear", f"{type(error).__name__}: {error}")
    except Exception as error:
        report(name, "traceback", f"{type(error).__name__}: {error}")
    else:
        report(name, "silent", "accepted")
def table(task, **moved):
    e = demonstrators.sample_environment(task, np.random.default_rng(0))
    return dataclasses.replace(e, objects=dict(e.objects) | moved)
for task, env_id in IDS.items():
    for argument, value in [("success_reward", math.nan), ("success_reward", math.inf),
            ("success_reward", "1"), ("width", 0), ("width", 10000), ("height", 2.5),
            ("camera", "side"), ("joint_speed_limit", "yes"), ("frame_skip", 0),
            ("frame_skip", 2.5), ("observation_dtype", "float16"), ("image_size", (8, 8)),
            ("image_size", 64)]:
        expect(f"{task} {argument}={value!r}",
               lambda: gymnasium.make(env_id, **LIGHT[task], **{argument: value}).reset(seed=0),
               (TypeError, ValueError), argument)
    env = gymnasium.make(env_id, **LIGHT[task])
    expect(f"{task} reset(options=[1, 2])", lambda: env.reset(seed=0, options=[1, 2]),
           (TypeError, ValueError), "options")
    expect(f"{task} reset(options={{'enviroment': ...}})",
           lambda: env.reset(seed=0, options={"enviroment": None}), (TypeError, ValueError),
           "enviroment")
    far = {"pouring": "C", "coffee": "B", "jam": "toast"}[task]
    def far_table():
        given = table(task, **{far: (50.0, 0.0, 0.0, 0.0)})
        observation, _ = env.reset(seed=0, options={"environment": given})
        if not env.observation_space.contains(observation):
            raise Wrong("accepted; the observation lies outside the observation space")
    expect(f"{task} table with {far} 50 m away", far_table, (TypeError, ValueError), far)
# steps after termination (FruitJam; success forced from the first step)
env = gymnasium.make(IDS["jam"])
_, info = env.reset(seed=1)
inner = env.unwrapped
real = inner._assess
def done(outcome):
    a = real(outcome)
    return type(a)(a.progress, a.potential, True, a.scores)
inner._assess = done
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    env.step(info["command"])
    rewards, terminated = [], []
    for _ in range(20):
        _, r, t, _, info = env.step(info["command"])
        rewards.append(r); terminated.append(t)
warned = [w for w in caught if "terminated" in str(w.message)]
if sum(rewards) == 0 and all(terminated) and len(warned) == 1:
    report("jam 20 steps after terminated=True", "refused", "no reward, terminated, one warning")
else:
    report("jam 20 steps after terminated=True", "silent",
           f"rewards {sum(rewards):g}, terminated {all(terminated)}, warnings {len(warned)}")
"""


def run(python: str, timeout: float, only: set[str], skip_slow: bool) -> list[Outcome]:
    """Run the probes; returns their outcomes (also printed as they come)."""
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    env.pop("TOOL_HANDLING_DEBUG", None)
    outcomes: list[Outcome] = []
    with tempfile.TemporaryDirectory(prefix="probe-") as tmp:
        folder = Path(tmp)
        _make_data(folder, python, env)
        for probe in _probes():
            if (only and probe.entry not in only) or (skip_slow and probe.slow):
                continue
            argv = [a.replace("{d}", str(folder)) for a in probe.argv]
            began = time.perf_counter()
            try:
                done = subprocess.run([python, "-c", BLOCKER, probe.entry, *argv], env={
                    **env, "PROBE_HIDE": ",".join(probe.hide)}, capture_output=True, text=True,
                    timeout=max(timeout, 300.0) if probe.slow else timeout, cwd=folder)
                status, out, err = done.returncode, done.stdout, done.stderr
            except subprocess.TimeoutExpired:
                status, out, err = None, "", ""
            outcome = _classify(probe, status, out, err, folder)
            outcome.seconds = time.perf_counter() - began
            outcomes.append(outcome)
            _print(outcome)
        if not only or "env" in only:
            done = subprocess.run([python, "-c", ENV_PROBES], env=env, capture_output=True,
                                  text=True, timeout=max(timeout, 600), cwd=folder)
            for line in done.stdout.splitlines():
                if line.startswith("{"):
                    record = json.loads(line)
                    outcome = Outcome("env " + record["probe"], record["kind"],
                                      record["kind"] == "refused", record["detail"])
                    outcomes.append(outcome)
                    _print(outcome)
            if done.returncode:
                print(done.stderr.strip().splitlines()[-1:], file=sys.stderr)
    return outcomes


def _print(outcome: Outcome) -> None:
    print(f"{outcome.kind:9s} {'1' if outcome.one_line else ' '} {outcome.seconds:5.1f}s  "
          f"{outcome.probe[:70]:70s}  {outcome.detail[:110]}", flush=True)


def tally(outcomes: list[Outcome]) -> str:
    """The tally line of issue 15, with the one-line convention count."""
    counts = Counter(o.kind for o in outcomes)
    cli = [o for o in outcomes if not o.probe.startswith("env ")]
    refusals = [o for o in cli if o.kind == "refused"]
    return (f"tried {len(outcomes)}: refused cleanly {counts['refused']} "
            f"({sum(o.one_line for o in refusals)} of them on the command line as one 'error:' "
            f"line, exit 2), handled correctly {counts['handled']} (of the probes of what must "
            f"still work), tracebacks {counts['traceback']}, "
            f"silently accepted {counts['silent']}, unclear messages {counts['unclear']}, "
            f"ran past the time limit {counts['timeout']}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per probe")
    parser.add_argument("--only", default="", help="entry points, comma-separated (env too)")
    parser.add_argument("--skip-slow", action="store_true", help="skip the quickstart probe")
    parser.add_argument("--python", default=sys.executable)
    parser.add_argument("--list", action="store_true", help="list the probes and exit")
    args = parser.parse_args()
    if args.list:
        for probe in _probes():
            print(probe.entry, " ".join(probe.argv))
        return
    outcomes = run(args.python, args.timeout, {s for s in args.only.split(",") if s},
                   args.skip_slow)
    print(tally(outcomes))


if __name__ == "__main__":
    main()

"""Tests of deduction.cli (``python -m deduction``): deduce and generate end to end, bad input."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from benchmarks.synthetic_pouring import pouring_demonstrations as realistic_pours
from demo_factory import pouring_demonstrations

from deduction import (
    deduce,
    generate,
    load_deduction,
    load_demonstration_csv,
    load_demonstrations,
    load_metadata,
    save_demonstration_csv,
    save_demonstrations,
)
from deduction.cli import main, parse_pose
from deduction.recordings import resampled
from deduction.serialization import same_deduction

ROOT = Path(__file__).resolve().parent.parent
REST = "0.3,-0.25,0.0,1,0,0,0"


@pytest.fixture(scope="module")
def pour_file(tmp_path_factory):
    folder = tmp_path_factory.mktemp("pour")
    demos = realistic_pours(3, np.random.default_rng(0), targets=2, duration=2.5)
    return save_demonstrations(folder / "pour.npz", demos), demos


@pytest.fixture(scope="module")
def deduced(pour_file, tmp_path_factory):
    """``deduce`` run once through main() with --json and --plot; its outputs."""
    path, demos = pour_file
    folder = tmp_path_factory.mktemp("deduced")
    status = main(["deduce", str(path), "--json", str(folder / "r.json"),
                   "--plot", str(folder / "plot.png")])
    return status, folder, demos


def _run(capsys, argv):
    status = main(argv)
    out, err = capsys.readouterr()
    return status, out, err


def _objects_csv(path, objects):
    lines = ["name,x,y,z,yaw"] + [f"{n},{','.join(repr(v) for v in p)}" for n, p in objects.items()]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_deduce_writes_the_result_and_the_plot(deduced):
    status, folder, demos = deduced
    assert status == 0
    assert same_deduction(load_deduction(folder / "r.json"), deduce(demos))
    assert (folder / "plot.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_deduce_prints_the_validating_demonstration_events_and_error(pour_file, capsys):
    path, demos = pour_file
    status, out, err = _run(capsys, ["deduce", str(path)])
    result = deduce(demos)
    assert status == 0
    assert f"V*: {result.validating_index} ({path} #{result.validating_index})" in out
    assert f"E*/L = {result.error:.6g}" in out
    for event in result.events:
        assert f"{event.start / result.rate:8.2f} s - {event.end / result.rate:8.2f} s" in out
        assert f"samples {event.start}..{event.end}" in out
    assert "R = 3 demonstrations" in out and "L = " in out and "S = 5 objects" in out
    assert "deduced in" in out and "compiling" in out


def test_csv_files_resampled_give_the_deduction_of_the_resampled(tmp_path, capsys):
    demos = pouring_demonstrations(np.random.default_rng(1), 3, names=("B", "C"), rate=20.0)
    files = [str(save_demonstration_csv(tmp_path / f"d{i}.csv", d)) for i, d in enumerate(demos)]
    status, _, _ = _run(capsys, ["deduce", *files, "--resample", "10",
                                 "--json", str(tmp_path / "r.json")])
    assert status == 0
    expected = deduce([resampled(load_demonstration_csv(f), 10.0) for f in files])
    back = load_deduction(tmp_path / "r.json")
    assert same_deduction(back, expected) and back.rate == 10.0


def test_a_frame_about_z_changes_no_score(tmp_path, capsys):
    demos = pouring_demonstrations(np.random.default_rng(2), 3, names=("B", "C"))
    path = str(save_demonstrations(tmp_path / "p.npz", demos))
    turn = 0.8
    frame = f"0.5,-0.3,0.7,{math.cos(turn / 2)},0,0,{math.sin(turn / 2)}"
    _run(capsys, ["deduce", path, "--no-background", "--json", str(tmp_path / "a.json")])
    _run(capsys, ["deduce", path, "--no-background", "--frame", frame,
                  "--tool-offset", "0,0,0,1,0,0,0", "--json", str(tmp_path / "b.json")])
    plain, framed = load_deduction(tmp_path / "a.json"), load_deduction(tmp_path / "b.json")
    np.testing.assert_allclose(framed.scores, plain.scores, rtol=1e-7)
    assert framed.segments == plain.segments
    yaw = framed.validating.objects["B"][3] - plain.validating.objects["B"][3]
    assert math.remainder(yaw - turn, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)


def test_generate_round_trips_through_the_csv_loader(deduced, tmp_path, capsys):
    _, folder, _ = deduced
    objects = {"B": (0.31, 0.12, 0.0, 0.0), "C": (0.44, -0.17, 0.01, 0.2),
               "D": (0.36, 0.22, 0.0, 0.0), "E": (0.46, 0.02, 0.0, 0.0)}
    new = _objects_csv(tmp_path / "new.csv", objects)
    end = "0.28,-0.2,0.02,0.9950041652780258,0.0998334166468282,0,0"
    status, out, _ = _run(capsys, ["generate", str(folder / "r.json"), "--objects", str(new),
                                   "--start", REST, "--end", end,
                                   "--out", str(tmp_path / "traj.csv")])
    assert status == 0 and "traj.objects.csv" in out
    result = load_deduction(folder / "r.json")
    expected = generate(result, objects, parse_pose(REST, "start"), parse_pose(end, "end"))
    written = load_demonstration_csv(tmp_path / "traj.csv")
    assert written.poses.tobytes() == expected.tobytes()
    assert written.rate == result.rate
    assert dict(written.objects) == objects


def test_generate_joins_faithful_is_eq_3_3(deduced, tmp_path, capsys):
    _, folder, _ = deduced
    objects = {"B": (0.31, 0.12, 0.0, 0.0), "C": (0.44, -0.17, 0.01, 0.2),
               "D": (0.36, 0.22, 0.0, 0.0), "E": (0.46, 0.02, 0.0, 0.0)}
    new = _objects_csv(tmp_path / "new.csv", objects)
    status, _, _ = _run(capsys, ["generate", str(folder / "r.json"), "--objects", str(new),
                                 "--start", REST, "--end", REST, "--joins", "faithful",
                                 "--out", str(tmp_path / "traj.csv")])
    assert status == 0
    result = load_deduction(folder / "r.json")
    expected = generate(result, objects, parse_pose(REST, "start"), parse_pose(REST, "end"),
                        joins="faithful")
    written = load_demonstration_csv(tmp_path / "traj.csv")
    assert written.poses.shape == (result.validating.length, 7)
    np.testing.assert_allclose(written.poses, expected, atol=1e-12)


def test_generate_to_npz_carries_metadata(deduced, tmp_path, capsys):
    _, folder, _ = deduced
    new = _objects_csv(tmp_path / "new.csv", {n: (0.3 + 0.04 * k, 0.05 * k, 0.0, 0.0)
                                              for k, n in enumerate("BCDE")})
    status, _, _ = _run(capsys, ["generate", str(folder / "r.json"), "--objects", str(new),
                                 "--start", REST, "--end", REST, "--out", str(tmp_path / "t.npz"),
                                 "--metadata", '{"task": "pouring", "targets": ["B", "C"]}'])
    assert status == 0
    assert load_metadata(tmp_path / "t.npz") == {"task": "pouring", "targets": ["B", "C"]}
    assert len(load_demonstrations(tmp_path / "t.npz")) == 1


def _one_error_line(err):
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert "Traceback" not in err
    return lines[0]


def test_missing_and_misnamed_files_exit_2_naming_them(pour_file, tmp_path, capsys):
    path, _ = pour_file
    status, _, err = _run(capsys, ["deduce", str(path), str(tmp_path / "gone.npz")])
    assert status == 2 and "gone.npz: no such file" in _one_error_line(err)
    status, _, err = _run(capsys, ["deduce", str(path).replace(".npz", ".csv")])
    assert status == 2 and "pour.csv: no such file" in _one_error_line(err)
    wrong = tmp_path / "demos.txt"
    wrong.write_text("t,x\n")
    status, _, err = _run(capsys, ["deduce", str(path), str(wrong)])
    assert status == 2 and "demos.txt" in _one_error_line(err) and ".npz or .csv" in err
    binary = tmp_path / "binary.csv"
    binary.write_bytes(bytes(range(256)) * 4)
    status, _, err = _run(capsys, ["deduce", str(path), str(binary)])
    assert status == 2 and "binary.csv" in _one_error_line(err)


def test_output_names_are_checked_before_any_work(pour_file, tmp_path, capsys):
    path, _ = pour_file
    status, _, err = _run(capsys, ["deduce", str(path), "--plot", str(tmp_path / "p.jpg")])
    assert status == 2 and "p.jpg" in _one_error_line(err) and "deducing" not in err
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    status, _, err = _run(capsys, ["deduce", str(path), "--json", str(blocker / "r.json")])
    assert status == 2 and "cannot write in" in _one_error_line(err) and "deducing" not in err


@pytest.mark.parametrize("start", ["1,2", "0,0,0,1,0,0,x", "0,0,0,2,0,0,0", "0,0,0,nan,0,0,0",
                                   "1e308,0,0,1,0,0,0", "300,-250,50,1,0,0,0"])
def test_a_bad_start_exits_2_naming_the_option(deduced, tmp_path, capsys, start):
    _, folder, _ = deduced
    new = _objects_csv(tmp_path / "new.csv", {"B": (0.3, 0.1, 0.0, 0.0)})
    assert main(["generate", str(folder / "r.json"), "--objects", str(new), "--start", start,
                 "--end", REST, "--out", str(tmp_path / "t.csv")]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert "argument --start" in line and ("norm" in line or repr(start) in line
                                           or "millimetres?" in line)
    assert not (tmp_path / "t.csv").exists()


def test_a_corrupted_result_exits_2_naming_the_file_and_field(deduced, tmp_path, capsys):
    _, folder, _ = deduced
    new = _objects_csv(tmp_path / "new.csv", {n: (0.3, 0.0, 0.0, 0.0) for n in "BCDE"})
    cut = tmp_path / "cut.json"
    cut.write_text((folder / "r.json").read_text()[:500])
    args = ["--objects", str(new), "--start", REST, "--end", REST, "--out", str(tmp_path / "t.csv")]
    status, _, err = _run(capsys, ["generate", str(cut), *args])
    assert status == 2 and "cut.json: not valid JSON" in _one_error_line(err)
    document = json.loads((folder / "r.json").read_text())
    document["segments"][0][2] = "nowhere"
    edited = tmp_path / "edited.json"
    edited.write_text(json.dumps(document))
    status, _, err = _run(capsys, ["generate", str(edited), *args])
    line = _one_error_line(err)
    assert status == 2 and "edited.json" in line and "'nowhere'" in line


def test_an_object_missing_from_the_new_table_is_named(deduced, tmp_path, capsys):
    _, folder, _ = deduced
    result = load_deduction(folder / "r.json")
    needed = sorted({s.obj for s in result.segments} - {"background"})
    new = _objects_csv(tmp_path / "few.csv", {"Z": (0.3, 0.0, 0.0, 0.0)})
    status, _, err = _run(capsys, ["generate", str(folder / "r.json"), "--objects", str(new),
                                   "--start", REST, "--end", REST,
                                   "--out", str(tmp_path / "t.csv")])
    line = _one_error_line(err)
    assert status == 2 and "few.csv" in line and repr(needed[0]) in line


def test_deduction_errors_name_the_file_of_the_demonstration(tmp_path, capsys):
    demos = pouring_demonstrations(np.random.default_rng(3), 2, names=("B",))
    first = save_demonstration_csv(tmp_path / "a.csv", demos[0])
    other = save_demonstration_csv(tmp_path / "b.csv", demos[1].with_objects({"Q": (0, 0, 0, 0)}))
    status, _, err = _run(capsys, ["deduce", str(first), str(other)])
    assert status == 2 and "demonstration 1 (" in _one_error_line(err) and "b.csv" in err


def test_debug_shows_the_traceback(tmp_path, monkeypatch):
    with pytest.raises(ValueError, match="gone.npz"):
        main(["deduce", str(tmp_path / "gone.npz"), str(tmp_path / "gone.npz"), "--debug"])
    monkeypatch.setenv("TOOL_HANDLING_DEBUG", "1")
    with pytest.raises(ValueError, match="gone.npz"):
        main(["deduce", str(tmp_path / "gone.npz")])


def test_module_entry_point_help_and_exit_status(tmp_path):
    def run(*args):
        return subprocess.run([sys.executable, "-m", "deduction", *args], cwd=ROOT,
                              capture_output=True, text=True)

    shown = run("--help")
    assert shown.returncode == 0 and "examples:" in shown.stdout
    assert "--resample" in run("deduce", "--help").stdout
    failed = run("deduce", str(tmp_path / "none.csv"), str(tmp_path / "none.csv"))
    assert failed.returncode == 2 and failed.stderr.startswith("error: ")
    assert "none.csv" in failed.stderr and "Traceback" not in failed.stderr


def test_the_command_line_loads_no_sim_mujoco_or_plotting_until_asked():
    code = (
        "import sys, deduction.cli, deduction.recordings, deduction.plotting; "
        "bad = [m for m in sys.modules if m.split('.')[0] in ('mujoco', 'dm_control', 'sim', "
        "'experiments', 'gymnasium', 'matplotlib') or m.startswith('scipy.spatial')]; "
        "print(','.join(bad))"
    )
    loaded = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                            text=True, check=True).stdout.strip()
    assert loaded == ""


# --- own recordings: side files, uneven times, unit and convention slips (issue 28) ---------


def _recordings(folder, demos, edit=None):
    """Each demonstration as <folder>/demo<k>.csv plus its side file, poses edited by ``edit``
    (a function of the (L, 7) poses and the objects); the pose files' paths."""
    paths = []
    for k, demo in enumerate(demos):
        poses, objects = np.array(demo.poses), dict(demo.objects)
        if edit is not None:
            poses, objects = edit(poses, objects)
        lines = ["t,x,y,z,qw,qx,qy,qz"] + [
            ",".join([repr(i / demo.rate)] + [repr(float(v)) for v in pose])
            for i, pose in enumerate(poses)]
        path = folder / f"demo{k}.csv"
        path.write_text("\n".join(lines) + "\n")
        _objects_csv(folder / f"demo{k}.objects.csv", objects)
        paths.append(path)
    return paths


@pytest.fixture(scope="module")
def recorded_pours():
    return realistic_pours(3, np.random.default_rng(5), targets=2, duration=2.5)


def test_a_glob_of_a_recordings_folder_skips_the_side_files(recorded_pours, tmp_path, capsys):
    _recordings(tmp_path, recorded_pours)
    given = sorted(str(p) for p in tmp_path.glob("*.csv"))  # what rec/*.csv expands to
    assert len(given) == 6
    status, out, err = _run(capsys, ["deduce", *given, "--json", str(tmp_path / "r.json")])
    assert status == 0, err
    assert "skipped 3 objects side file(s)" in out and "demo0.objects.csv" in out
    assert same_deduction(load_deduction(tmp_path / "r.json"), deduce(recorded_pours))
    status, _, err = _run(capsys, ["deduce", str(tmp_path / "demo0.objects.csv"),
                                   str(tmp_path / "demo1.csv"), str(tmp_path / "demo2.csv")])
    line = _one_error_line(err)
    assert status == 2 and "demo0.objects.csv: the objects side file of" in line
    assert "demo0.csv" in line


def _jittered(demo, rng, jitter):
    """The recording a tracker with ``jitter`` s of timing noise makes of ``demo``: times
    k / rate + U(-jitter, jitter), poses interpolated at those times; (times, poses)."""
    times = np.arange(demo.length) / demo.rate
    noisy = times + rng.uniform(-jitter, jitter, demo.length)
    noisy[0], noisy[-1] = times[0], times[-1]
    poses = np.empty((demo.length, 7))
    for k in range(7):
        poses[:, k] = np.interp(noisy, times, np.asarray(demo.poses)[:, k])
    poses[:, 3:] /= np.linalg.norm(poses[:, 3:], axis=1, keepdims=True)
    return noisy, poses


def test_jittered_times_resample_onto_a_uniform_grid_and_the_jitter_is_reported(tmp_path,
                                                                                  capsys):
    rng = np.random.default_rng(6)
    demos = [resampled(d, 120.0) for d in realistic_pours(3, rng, targets=2, duration=2.5)]
    files = []
    for k, demo in enumerate(demos):
        times, poses = _jittered(demo, rng, 0.002)
        lines = ["t,x,y,z,qw,qx,qy,qz"] + [",".join(repr(float(v)) for v in [t, *pose])
                                           for t, pose in zip(times, poses, strict=True)]
        (tmp_path / f"j{k}.csv").write_text("\n".join(lines) + "\n")
        _objects_csv(tmp_path / f"j{k}.objects.csv", dict(demo.objects))
        files.append(str(tmp_path / f"j{k}.csv"))
    status, _, err = _run(capsys, ["deduce", *files])
    line = _one_error_line(err)
    assert status == 2 and "not at a constant rate" in line and "--resample HZ" in line
    status, out, err = _run(capsys, ["deduce", *files, "--resample", "30",
                                     "--json", str(tmp_path / "r.json")])
    assert status == 0, err
    assert out.count("jitter up to") == 3 and "uniform 30 Hz grid" in out
    assert re.search(r"around 8\.\d+ ms \(1[12]\d\.?\d* Hz\)", out), out
    back = load_deduction(tmp_path / "r.json")
    expected = deduce([resampled(d, 30.0) for d in demos])
    assert back.rate == 30.0 and back.validating.length == expected.validating.length
    assert [s.obj for s in back.segments] == [s.obj for s in expected.segments]
    np.testing.assert_allclose(back.scores, expected.scores, rtol=0.15, atol=0.01)


def test_times_that_go_back_are_refused_also_with_resample(recorded_pours, tmp_path, capsys):
    path = _recordings(tmp_path, recorded_pours[:1])[0]
    lines = path.read_text().splitlines()
    lines[5] = ",".join(["0.01"] + lines[5].split(",")[1:])
    path.write_text("\n".join(lines) + "\n")
    status, _, err = _run(capsys, ["deduce", str(path), str(path), "--resample", "30"])
    line = _one_error_line(err)
    assert status == 2 and "line 6" in line and "must increase" in line


@pytest.mark.parametrize("mistake, words", [
    ("millimetres", ("demo0.csv", "millimetres?", "divide by 1000")),
    ("object millimetres", ("demo0.objects.csv", "'B'", "millimetres?")),
    ("yaw degrees", ("demo0.objects.csv", "degrees?", "π/180")),
    ("absurd position", ("demo0.csv", "1e+308")),
    ("absurd yaw", ("demo0.objects.csv", "'B'", "1e+300")),
])
def test_a_unit_mistake_is_refused_in_one_line_naming_the_fix(recorded_pours, tmp_path, capsys,
                                                              mistake, words):
    def edit(poses, objects):
        if mistake == "millimetres":
            poses[:, :3] *= 1000.0
        elif mistake == "object millimetres":
            objects["B"] = tuple(float(v) for v in np.array(objects["B"]) * [1e3, 1e3, 1e3, 1])
        elif mistake == "yaw degrees":
            objects["B"] = (*objects["B"][:3], 90.0)
        elif mistake == "absurd position":
            poses[3, 0] = 1e308
        else:
            objects["B"] = (*objects["B"][:3], 1e300)
        return poses, objects

    first = _recordings(tmp_path, recorded_pours[:1], edit)
    others = [str(save_demonstration_csv(tmp_path / f"demo{k}.csv", demo))
              for k, demo in enumerate(recorded_pours[1:], start=1)]
    status, _, err = _run(capsys, ["deduce", str(first[0]), *others])
    line = _one_error_line(err)
    assert status == 2
    for word in words:
        assert word in line, line


def test_positions_beyond_a_tracker_reach_are_warned(recorded_pours, tmp_path, capsys):
    def far(poses, objects):
        poses[:, 0] += 4.0  # a tracker whose origin stands 4 m away (or a slip): warned, run
        return poses, {n: (p[0] + 4.0, *p[1:]) for n, p in objects.items()}

    files = [str(p) for p in _recordings(tmp_path, recorded_pours, far)]
    status, out, _ = _run(capsys, ["deduce", *files])
    assert status == 0
    warnings = [line for line in out.splitlines() if line.startswith("warning: ")]
    assert len(warnings) == 3 and all("centimetres or millimetres?" in w for w in warnings)


def _turned(rests_yaw, tilt):
    """Quaternions (w, x, y, z) of a yaw about z times a fixed tilt about x."""
    yaw = np.array([[math.cos(a / 2), 0.0, 0.0, math.sin(a / 2)] for a in rests_yaw])
    t = np.array([math.cos(tilt / 2), math.sin(tilt / 2), 0.0, 0.0])
    w = yaw[:, 0] * t[0] - yaw[:, 1:] @ t[1:]
    v = yaw[:, :1] * t[1:] + t[0] * yaw[:, 1:] + np.cross(yaw[:, 1:], t[1:])
    return np.column_stack([w, v])


def test_scalar_last_quaternions_are_warned(recorded_pours, tmp_path, capsys):
    # every recording's tool rests with its own yaw, the sensor mounted tilted 60 degrees
    def sensor(yaw, swap):
        def edit(poses, objects):
            poses[:, 3:] = _turned(np.full(len(poses), yaw), math.radians(60.0))
            if swap:
                poses[:, 3:] = poses[:, [4, 5, 6, 3]]  # written x, y, z, w
            return poses, objects
        return edit

    for swap in (False, True):
        files = []
        for k, (demo, yaw) in enumerate(zip(recorded_pours, (0.0, 0.7, -0.9), strict=True)):
            folder = tmp_path / f"{swap}{k}"
            folder.mkdir()
            files += [str(p) for p in _recordings(folder, [demo], sensor(yaw, swap))]
        status, out, _ = _run(capsys, ["deduce", *files])
        assert status == 0
        warned = [line for line in out.splitlines() if "scalar-last" in line]
        assert len(warned) == int(swap), out
    assert warned[0].startswith("warning: ") and "qw,qx,qy,qz" in warned[0]


def test_an_error_far_above_the_peoples_is_warned(tmp_path, capsys):
    from benchmarks.probe_inputs import demonstration as random_walk

    demos = [random_walk(60, seed) for seed in range(3)]  # unrelated paths: E*/L about 0.8
    path = save_demonstrations(tmp_path / "walks.npz", demos)
    status, out, err = _run(capsys, ["deduce", str(path), "--min-duration", "0.3"])
    assert status == 0
    warned = [line for line in out.splitlines() if line.startswith("warning: E*/L")]
    assert len(warned) == 1 and "far above" in warned[0] and "qw first" in warned[0]
    quiet = _run(capsys, ["deduce", str(save_demonstrations(
        tmp_path / "pours.npz", realistic_pours(3, np.random.default_rng(0), targets=2,
                                                duration=2.5)))])[1]
    assert "warning" not in quiet


def test_generate_warns_an_extra_object_and_refuses_absurd_or_degree_inputs(deduced, tmp_path,
                                                                            capsys):
    _, folder, _ = deduced
    result = load_deduction(folder / "r.json")
    table = {name: pose for name, pose in result.validating.objects.items()
             if name != "background"}
    args = ["--start", REST, "--end", REST, "--out", str(tmp_path / "t.csv")]
    extra = _objects_csv(tmp_path / "extra.csv", {**table, "F": (0.3, 0.2, 0.0, 0.0)})
    status, out, _ = _run(capsys, ["generate", str(folder / "r.json"), "--objects", str(extra),
                                   *args])
    warned = [line for line in out.splitlines() if line.startswith("warning: ")]
    assert status == 0 and len(warned) == 1
    assert "extra.csv" in warned[0] and "'F'" in warned[0]
    for name, pose, words in (("far.csv", (1e308, 0.0, 0.0, 0.0), ("far.csv", "1e+308")),
                              ("spun.csv", (0.3, 0.2, 0.0, 1e300), ("spun.csv", "1e+300")),
                              ("deg.csv", (0.3, 0.2, 0.0, 45.0), ("deg.csv", "degrees?"))):
        first = next(iter(table))
        bad = _objects_csv(tmp_path / name, {**table, first: pose})
        status, _, err = _run(capsys, ["generate", str(folder / "r.json"), "--objects",
                                       str(bad), *args])
        line = _one_error_line(err)
        assert status == 2 and all(word in line for word in words), line

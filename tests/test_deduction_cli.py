"""Tests of deduction.cli (``python -m deduction``): deduce and generate end to end, bad input."""

import json
import math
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


@pytest.mark.parametrize("start", ["1,2", "0,0,0,1,0,0,x", "0,0,0,2,0,0,0", "0,0,0,nan,0,0,0"])
def test_a_bad_start_exits_2_naming_the_option(deduced, tmp_path, capsys, start):
    _, folder, _ = deduced
    new = _objects_csv(tmp_path / "new.csv", {"B": (0.3, 0.1, 0.0, 0.0)})
    assert main(["generate", str(folder / "r.json"), "--objects", str(new), "--start", start,
                 "--end", REST, "--out", str(tmp_path / "t.csv")]) == 2
    line = _one_error_line(capsys.readouterr().err)
    assert "argument --start" in line and ("norm" in line or repr(start) in line)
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

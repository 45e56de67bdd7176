"""Every bad input refused with one clear line, nothing silently wrong (issue 15).

The bad inputs are those of ``tests/benchmarks/probe_inputs.py`` (which prints the tally):
one parametrised suite per entry point, each asserting the exception type and that its
one-line message names the culprit. Then property-based tests that random bytes and random
arrays either load or raise the project's own error, and the file and format details.
"""

from __future__ import annotations

import os
import stat
import zipfile
from pathlib import Path

import numpy as np
import pytest
from benchmarks import probe_inputs
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from deduction import (
    Demonstration,
    DemonstrationError,
    DemonstrationFileError,
    DemonstrationTypeError,
    demonstration_format,
    load_demonstration_csv,
    load_demonstrations,
    load_metadata,
    save_demonstration_csv,
    save_demonstrations,
)
from deduction.io import atomic_write, plain_open_mode

PROBES = probe_inputs.probes()


def _entry(name: str) -> list:
    return [pytest.param(p, id=p.name) for p in PROBES if p.entry == name]


def _assert_refused(probe: probe_inputs.Probe, folder: Path) -> None:
    with pytest.raises(probe.expected) as caught:
        probe.run(folder)
    message = str(caught.value)
    assert "\n" not in message, message
    for culprit in probe.culprit:
        assert culprit in message, f"{culprit!r} not in {message!r}"
    for wrong in probe.wrong:
        assert wrong not in message, f"{wrong!r} in {message!r}"


@pytest.mark.parametrize("probe", _entry("load"))
def test_loaders_refuse_bad_files_naming_them(probe, tmp_path):
    _assert_refused(probe, tmp_path)


@pytest.mark.parametrize("probe", _entry("Demonstration"))
def test_demonstration_refuses_bad_arguments(probe, tmp_path):
    _assert_refused(probe, tmp_path)


@pytest.mark.parametrize("probe", _entry("deduce"))
def test_deduce_refuses_bad_arguments(probe, tmp_path):
    _assert_refused(probe, tmp_path)


@pytest.mark.parametrize("probe", _entry("generate"))
def test_generate_refuses_bad_arguments(probe, tmp_path):
    _assert_refused(probe, tmp_path)


@pytest.mark.parametrize("probe", _entry("save"))
def test_savers_refuse_what_they_cannot_keep(probe, tmp_path):
    _assert_refused(probe, tmp_path)


@pytest.mark.parametrize("name", ["zip bomb (560 MB of zeros)", "header declaring 10^10 samples"])
def test_oversize_archives_are_refused_before_allocating(name, tmp_path):
    (probe,) = [p for p in PROBES if p.name == name]
    outcome = probe_inputs.classify(probe, tmp_path)
    assert outcome.kind == "refused", outcome
    assert outcome.peak < 16 * 2**20, outcome


@pytest.mark.parametrize("valid", [pytest.param(v, id=v.name) for v in probe_inputs.valid_inputs()])
def test_valid_inputs_survive_unchanged(valid, tmp_path):
    assert valid.run(tmp_path)


def test_the_probe_tally_is_clean():
    bad, good = probe_inputs.run_all()
    assert bad["refused"] == sum(bad.values()) == len(PROBES)
    assert good["kept"] == sum(good.values())


# --- property-based: load or refuse, never anything else -----------------------------------


def _load_or_refuse(path: Path) -> None:
    try:
        demos = load_demonstrations(path)
    except DemonstrationFileError as error:
        assert "\n" not in str(error) and str(path) in str(error)
    else:
        assert demos and all(isinstance(d, Demonstration) for d in demos)


FAST = settings(max_examples=200, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip


@FAST
@given(data=st.binary(max_size=600), suffix=st.sampled_from([".npz", ".csv"]))
def test_random_bytes_load_or_raise_the_projects_error(data, suffix, tmp_path):
    path = tmp_path / f"random{suffix}"
    path.write_bytes(data)
    _load_or_refuse(path)


@FAST
@given(data=st.binary(max_size=400), keep=st.integers(0, 2000))
def test_damaged_archives_load_or_raise_the_projects_error(data, keep, tmp_path):
    """A valid archive cut short, or with random bytes spliced in."""
    path = probe_inputs.npz(tmp_path, "damaged.npz")
    original = path.read_bytes()
    keep = min(keep, len(original))
    path.write_bytes(original[:keep] + data + original[keep + len(data):])
    _load_or_refuse(path)


_DTYPES = st.sampled_from(["<f8", "<f4", "<i8", "<u2", "<c16", "?", "<U4", "|S3", "O"])
_ARRAYS = st.builds(
    lambda dtype, shape: (dtype, shape),
    _DTYPES,
    hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=4),
)


def _array(dtype: str, shape: tuple[int, ...], rng: np.random.Generator) -> np.ndarray:
    values = rng.normal(size=shape)
    if dtype == "O":
        return np.array(values.tolist() if shape else values.item(), dtype=object)
    if dtype in ("<U4", "|S3"):
        return values.round(1).astype(dtype)
    return values.astype(dtype)


@FAST
@given(
    members=st.dictionaries(st.sampled_from(list(probe_inputs.layout()) + ["metadata", "x"]),
                            _ARRAYS, max_size=8),  # fmt: skip
    seed=st.integers(0, 2**32 - 1),
    base=st.booleans(),
)
def test_random_arrays_load_or_raise_the_projects_error(members, seed, base, tmp_path):
    """Random dtypes and shapes under the layout's keys, over a valid file or alone."""
    rng = np.random.default_rng(seed)
    arrays = dict(probe_inputs.layout()) if base else {}
    arrays.update({key: _array(dtype, shape, rng) for key, (dtype, shape) in members.items()})
    path = tmp_path / "arrays.npz"
    np.savez(path, **arrays)
    _load_or_refuse(path)
    try:
        assert isinstance(load_metadata(path), dict)
    except DemonstrationFileError:
        pass


_FIELD = st.one_of(st.floats(allow_nan=True).map(repr), st.text(max_size=6),
                   st.sampled_from(["", "nan", "1+2j", "0", "1", "-1", "\"", ","]))  # fmt: skip


@FAST
@given(
    rows=st.lists(st.lists(_FIELD, max_size=10), max_size=8),
    side=st.lists(st.lists(_FIELD, max_size=6), max_size=4),
    text=st.text(max_size=80),
)
def test_random_csv_loads_or_raises_the_projects_error(rows, side, text, tmp_path):
    lines = ["t,x,y,z,qw,qx,qy,qz,label"] + [",".join(r) for r in rows] + [text]
    path = tmp_path / "random.csv"
    path.write_text("\n".join(lines), encoding="utf-8", errors="surrogatepass")
    (tmp_path / "random.objects.csv").write_text(
        "\n".join(["name,x,y,z,yaw"] + [",".join(r) for r in side]), encoding="utf-8",
        errors="surrogatepass")  # fmt: skip
    _load_or_refuse(path)


# --- details --------------------------------------------------------------------------------


def test_atomic_write_gives_0644_under_umask_022(tmp_path):
    previous = os.umask(0o022)
    try:
        path = atomic_write(tmp_path / "out.txt", lambda tmp: tmp.write_text("x"))
        assert stat.S_IMODE(os.stat(path).st_mode) == 0o644
        demos = save_demonstrations(tmp_path / "d.npz", [probe_inputs.demonstration()])
        assert stat.S_IMODE(os.stat(demos).st_mode) == 0o644
        csv_path = save_demonstration_csv(tmp_path / "d.csv", probe_inputs.demonstration())
        assert stat.S_IMODE(os.stat(csv_path).st_mode) == 0o644
        assert stat.S_IMODE(os.stat(tmp_path / "d.objects.csv").st_mode) == 0o644
    finally:
        os.umask(previous)


def test_atomic_write_keeps_the_mode_of_a_replaced_file(tmp_path):
    path = tmp_path / "kept.txt"
    path.write_text("old")
    os.chmod(path, 0o600)
    atomic_write(path, lambda tmp: tmp.write_text("new"))
    assert path.read_text() == "new" and plain_open_mode(path) == 0o600


def test_format_is_told_by_content_then_by_name(tmp_path):
    demo = probe_inputs.demonstration()
    archive = save_demonstrations(tmp_path / "a.npz", [demo, demo])
    table = save_demonstration_csv(tmp_path / "b.csv", demo)
    assert demonstration_format(archive) == "npz" and demonstration_format(table) == "csv"
    renamed = tmp_path / "b.dat"
    renamed.write_bytes(table.read_bytes())
    assert demonstration_format(renamed) == "csv"
    odd = tmp_path / "a.data"
    odd.write_bytes(archive.read_bytes())
    assert demonstration_format(odd) == "npz" and len(load_demonstrations(odd)) == 2
    (tmp_path / "c.csv").write_text("anything")
    assert demonstration_format(tmp_path / "c.csv") == "csv"  # the CSV reader says what is wrong
    (tmp_path / "c.npz").write_text("anything")
    with pytest.raises(DemonstrationFileError, match=r"c\.npz: not a demonstration file"):
        demonstration_format(tmp_path / "c.npz")


@pytest.mark.parametrize("rate", [30.0, 30000 / 1001, 1 / 0.0083, 100.0 / 3, 7.5, 1000.0])
def test_csv_round_trip_keeps_the_rate_exactly(rate, tmp_path):
    demo = probe_inputs.demonstration(25, rate=rate)
    assert load_demonstration_csv(save_demonstration_csv(tmp_path / "r.csv", demo)).rate == rate


def test_csv_rate_of_hand_written_times(tmp_path):
    lines = ["t,x,y,z,qw,qx,qy,qz"] + [f"{k / 30:.6f},0,0,{k / 100},1,0,0,0" for k in range(31)]
    (tmp_path / "h.csv").write_text("\n".join(lines) + "\n")
    (tmp_path / "h.objects.csv").write_text("name,x,y,z,yaw\n B ,0,0,0,0\n")
    demo = load_demonstration_csv(tmp_path / "h.csv")
    assert demo.rate == 30.0 and demo.object_names == ("B",)


def test_duplicate_names_in_a_side_file_name_the_line(tmp_path):
    save_demonstration_csv(tmp_path / "d.csv", probe_inputs.demonstration())
    side = tmp_path / "d.objects.csv"
    side.write_text(side.read_text() + "B,1,1,1,1\n")
    with pytest.raises(DemonstrationFileError, match=r"d\.objects\.csv: line 4: object 'B' is "
                       r"listed twice \(first on line 2\)"):  # fmt: skip
        load_demonstrations(tmp_path / "d.csv")


def test_type_errors_are_also_the_projects_value_errors():
    with pytest.raises(DemonstrationTypeError) as caught:
        Demonstration(probe_inputs.poses(4) + 1j, {})
    assert isinstance(caught.value, TypeError) and isinstance(caught.value, DemonstrationError)
    assert isinstance(caught.value, ValueError)


def test_real_numbers_of_any_kind_are_accepted():
    poses = probe_inputs.poses(4)
    as_objects = np.array(poses.tolist(), dtype=object)
    demo = Demonstration(as_objects, {"B": [np.float32(0.5), 1, np.int64(2), 0.0]},
                         rate=np.float32(30.0))  # fmt: skip
    np.testing.assert_array_equal(demo.poses, Demonstration(poses, {}).poses)
    assert demo.objects["B"] == (0.5, 1.0, 2.0, 0.0) and demo.rate == 30.0
    assert Demonstration(poses, {}, rate=np.array(20)).rate == 20.0


def test_stored_archives_with_integer_poses_and_bytes_names_load(tmp_path):
    arrays = probe_inputs.layout(object_names=np.array([b"B", b"C"]), rate=np.array(30),
                                 lengths=np.array([10, 12], dtype=np.uint16))  # fmt: skip
    arrays["poses"] = np.tile(np.array([0, 0, 0, 1, 0, 0, 0], dtype=np.int32), (22, 1))
    arrays["poses"][:, 0] = np.arange(22)
    path = tmp_path / "ints.npz"
    np.savez(path, **arrays)
    demos = load_demonstrations(path)
    assert [d.length for d in demos] == [10, 12] and demos[0].object_names == ("B", "C")


def test_expansion_limit_counts_the_file_size(tmp_path, monkeypatch):
    """An archive may expand MAX_EXPANSION times its size beyond the floor, no more."""
    path = probe_inputs.npz(tmp_path, "z.npz", poses=np.zeros((22, 7)) + [0, 0, 0, 1, 0, 0, 0])
    monkeypatch.setattr("deduction.files.npz_members.EXPANSION_FLOOR", 0)
    monkeypatch.setattr("deduction.files.npz_members.MAX_EXPANSION", 1)
    with pytest.raises(DemonstrationFileError, match="zip bomb"):
        load_demonstrations(path)
    monkeypatch.setattr("deduction.files.npz_members.MAX_EXPANSION", 1000)
    assert len(load_demonstrations(path)) == 2
    with zipfile.ZipFile(path) as archive:
        assert sum(i.file_size for i in archive.infolist()) > path.stat().st_size


def test_csv_reader_refuses_an_archive_naming_the_right_reader(tmp_path):
    demo = probe_inputs.demonstration()
    path = save_demonstrations(tmp_path / "a.npz", [demo, demo])
    renamed = tmp_path / "a.csv"
    renamed.write_bytes(path.read_bytes())
    with pytest.raises(DemonstrationFileError, match=r"a\.csv: an \.npz archive.*load_demonstr"):
        load_demonstration_csv(renamed)
    assert len(load_demonstrations(renamed)) == 2  # told by content


def test_many_object_names_are_checked_in_linear_time(tmp_path):
    names = np.array([f"o{k}" for k in range(20000)] + ["o7"])
    path = probe_inputs.npz(tmp_path, object_names=names, objects=np.zeros((2, len(names), 4)))
    with pytest.raises(DemonstrationFileError, match=r"'o7' appears twice .*objects 7 and 20000"):
        load_demonstrations(path)

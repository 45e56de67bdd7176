"""Probe the deduction package with bad inputs and print the tally (issue 15).

Run ``python tests/benchmarks/probe_inputs.py`` (``-v`` lists every probe and its message).
Every probe hands one bad input to one entry point (the loaders, ``Demonstration``, ``deduce``,
``generate``, the savers) and is classified:

- ``refused``: an exception of the expected kind whose message is one line naming the culprit
  (the file, and the array, demonstration, line, sample, object or argument);
- ``misleading``: the expected kind, but the message does not name the culprit, names a wrong
  one ("pickled data" for a text file) or spans lines;
- ``traceback``: any other exception (``EOFError``, ``BadZipFile``, ``MemoryError``...); one
  of the wrong kind that is the project's own or names the culprit counts as misleading;
- ``accepted``: no exception: the bad input went through silently;
- ``resource``: whatever the outcome, more than ``MEMORY_LIMIT`` bytes were allocated.

Then a few valid inputs that must survive unchanged (CSV round trips of the rate and of odd
object names, file modes): ``kept``, ``changed`` or ``refused``.

The tally before the fix (issue 15) comes from the package as it was, e.g.::

    git archive 4368c54 deduction | tar -x -C /tmp/base
    PYTHONPATH=/tmp/base python tests/benchmarks/probe_inputs.py

The probes only use names that existed then. ``tests/test_io_bad_inputs.py`` runs the same
probes and requires every one to be ``refused`` and every valid input ``kept``.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import sys
import tempfile
import tracemalloc
import warnings
import zipfile
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import numpy.lib.format as npy_format

from deduction import (
    Demonstration,
    DemonstrationError,
    DemonstrationFileError,
    deduce,
    generate,
    load_demonstration_csv,
    load_demonstrations,
    load_metadata,
    save_demonstration_csv,
    save_demonstrations,
)
from deduction.io import atomic_write, load_recording_csv

MEMORY_LIMIT = 64 * 2**20  # bytes a probe may allocate (tracemalloc sees numpy's arrays)
RATE = 30.0
FORMAT = "tool-handling-demonstrations/1"
LENGTHS = (10, 12)
NAMES = ("B", "C")
VALUE, TYPE, FILE = (ValueError,), (TypeError,), (DemonstrationFileError,)


@dataclass(frozen=True)
class Probe:
    """One bad input: ``run(folder)`` must raise one of ``expected`` naming ``culprit``.

    ``culprit`` holds substrings that must all appear in the message; ``wrong`` substrings
    that must not (a misleading diagnosis).
    """

    entry: str
    name: str
    run: Callable[[Path], object]
    expected: tuple[type[BaseException], ...]
    culprit: tuple[str, ...]
    wrong: tuple[str, ...] = ()


@dataclass(frozen=True)
class Valid:
    """A valid input: ``run(folder)`` returns True when it survived unchanged."""

    name: str
    run: Callable[[Path], bool]


@dataclass
class Outcome:
    """What a probe did."""

    kind: str
    message: str = ""
    peak: int = 0
    extra: dict[str, str] = field(default_factory=dict)


def probe_maker(entry: str, kinds: tuple[type[BaseException], ...] | None = None
                ) -> Callable[..., Probe]:  # fmt: skip
    """``probe(name, run, [kinds,] *culprit, wrong=())``: probes of one entry point.

    ``kinds`` is given here, or per probe as the argument after ``run`` when it is None.
    """

    def make(name: str, run: Callable[[Path], object], *rest, wrong: tuple[str, ...] = ()
             ) -> Probe:  # fmt: skip
        expected, culprit = (rest[0], rest[1:]) if kinds is None else (kinds, rest)
        return Probe(entry, name, run, expected, tuple(culprit), tuple(wrong))

    return make


# --- inputs ---------------------------------------------------------------------------------


def poses(length: int, seed: int = 0) -> np.ndarray:
    """A smooth random tool path with unit quaternions, shape (length, 7)."""
    rng = np.random.default_rng(seed)
    out = np.zeros((length, 7))
    out[:, :3] = np.cumsum(rng.normal(scale=0.01, size=(length, 3)), axis=0)
    quaternions = np.tile([1.0, 0.0, 0.0, 0.0], (length, 1)) + rng.normal(
        scale=0.05, size=(length, 4)
    )
    out[:, 3:] = quaternions / np.linalg.norm(quaternions, axis=1, keepdims=True)
    return out


def demonstration(length: int = 10, seed: int = 0, rate: float = RATE) -> Demonstration:
    """A valid demonstration with objects B and C."""
    return Demonstration(poses(length, seed), {"B": (0.3, 0.1, 0.0, 0.2), "C": (0.4, -0.1, 0, 0)},
                         rate)  # fmt: skip


def layout(**changes: object) -> dict[str, object]:
    """The arrays of a valid two-demonstration ``.npz``, with ``changes`` (None drops one)."""
    total = sum(LENGTHS)
    arrays: dict[str, object] = {
        "format": np.array(FORMAT),
        "rate": np.array(RATE),
        "object_names": np.array(NAMES),
        "lengths": np.array(LENGTHS, dtype=np.int64),
        "poses": poses(total),
        "objects": np.zeros((len(LENGTHS), len(NAMES), 4)),
        "labels": np.array([""] * total),
    }
    arrays.update(changes)
    return {k: v for k, v in arrays.items() if v is not None}


def npz(folder: Path, name: str = "probe.npz", compressed: bool = True, **changes) -> Path:
    """Write :func:`layout` with ``changes`` to ``folder / name`` (object arrays allowed)."""
    path = folder / name
    (np.savez_compressed if compressed else np.savez)(path, **layout(**changes))
    return path


def load_npz(**changes) -> Callable[[Path], object]:
    """A probe body: write a changed layout, then load it."""
    return lambda folder: load_demonstrations(npz(folder, **changes))


def write(folder: Path, name: str, data: bytes | str) -> Path:
    path = folder / name
    path.write_bytes(data.encode() if isinstance(data, str) else data)
    return path


def csv_text(length: int = 6, rate: float = RATE) -> list[str]:
    """Lines of a valid pose CSV."""
    lines = ["t,x,y,z,qw,qx,qy,qz"]
    for k, pose in enumerate(poses(length)):
        lines.append(",".join([repr(k / rate)] + [repr(float(v)) for v in pose]))
    return lines


OBJECTS_CSV = "name,x,y,z,yaw\nB,0.3,0.1,0.0,0.2\nC,0.4,-0.1,0.0,0.0\n"


def load_csv(pose_lines: list[str] | bytes | None = None, objects: str | bytes = OBJECTS_CSV,
             name: str = "probe.csv") -> Callable[[Path], object]:  # fmt: skip
    """A probe body: write a pose CSV and its side file, then load it."""

    def run(folder: Path) -> object:
        body = pose_lines if pose_lines is not None else csv_text()
        data = body if isinstance(body, bytes) else "\n".join(body) + "\n"
        path = write(folder, name, data)
        write(folder, Path(name).stem + ".objects.csv", objects)
        return load_demonstrations(path)

    return run


def load_csv_path(folder: Path, pose_lines: list[str], objects: str = OBJECTS_CSV,
                  name: str = "probe.csv") -> Path:
    """Write a pose CSV and its side file; the pose file's path."""
    path = write(folder, name, "\n".join(pose_lines) + "\n")
    write(folder, Path(name).stem + ".objects.csv", objects)
    return path


def edit_line(number: int, column: int, value: str) -> list[str]:
    """Valid pose CSV lines with field ``column`` of line ``number`` (1-based) set."""
    lines = csv_text()
    fields = lines[number - 1].split(",")
    fields[column] = value
    lines[number - 1] = ",".join(fields)
    return lines


def npy_member(header_shape: tuple[int, ...], dtype: str, data: bytes) -> bytes:
    """An ``.npy`` byte string whose header declares ``header_shape`` over ``data``."""
    buffer = io.BytesIO()
    npy_format.write_array_header_1_0(
        buffer, {"descr": dtype, "fortran_order": False, "shape": header_shape}
    )
    return buffer.getvalue() + data


def forged_npz(folder: Path, name: str, members: dict[str, bytes | np.ndarray],
               compression: int = zipfile.ZIP_STORED) -> Path:  # fmt: skip
    """An archive of raw members (bytes as they are, arrays through ``numpy.save``)."""
    path = folder / name
    with zipfile.ZipFile(path, "w", compression) as archive:
        for key, value in members.items():
            if isinstance(value, np.ndarray):
                buffer = io.BytesIO()
                np.save(buffer, value)
                value = buffer.getvalue()
            archive.writestr(f"{key}.npy", value)
    return path


def huge_header(folder: Path) -> object:
    """'poses' declares 10^10 samples over 22 samples' bytes (MemoryError when trusted)."""
    arrays = layout()
    members = {k: v for k, v in arrays.items() if isinstance(v, np.ndarray)}
    data = np.asarray(arrays["poses"]).tobytes()
    members["poses"] = npy_member((10**10, 7), "<f8", data)
    return load_demonstrations(forged_npz(folder, "huge.npz", members))


def zip_bomb(folder: Path) -> object:
    """A small archive whose 'poses' inflate to 560 MB of zeros (lengths do not match)."""
    rows = 10_000_000
    path = folder / "bomb.npz"
    arrays = layout()
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=9) as archive:
        for key, value in arrays.items():
            if key == "poses":
                continue
            buffer = io.BytesIO()
            np.save(buffer, value)
            archive.writestr(f"{key}.npy", buffer.getvalue())
        with archive.open("poses.npy", "w", force_zip64=True) as member:
            member.write(npy_member((rows, 7), "<f8", b""))
            chunk = bytes(2**20)
            left = rows * 7 * 8
            while left:
                member.write(chunk[: min(left, len(chunk))])
                left -= min(left, len(chunk))
    return load_demonstrations(path)


def truncated(folder: Path) -> object:
    path = npz(folder, "cut.npz")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    return load_demonstrations(path)


def corrupted_crc(folder: Path) -> object:
    path = npz(folder, "crc.npz", compressed=False)
    data = bytearray(path.read_bytes())
    at = data.find(b"poses.npy") + 400
    data[at] ^= 0xFF
    path.write_bytes(bytes(data))
    return load_demonstrations(path)


def npy_renamed(folder: Path) -> object:
    path = folder / "single.npz"
    with open(path, "wb") as handle:
        np.save(handle, poses(5))
    return load_demonstrations(path)


def directory(name: str) -> Callable[[Path], object]:
    def run(folder: Path) -> object:
        (folder / name).mkdir()
        return load_demonstrations(folder / name)

    return run


def structured_poses(folder: Path) -> object:
    table = np.zeros(sum(LENGTHS), dtype=[("x", "f8"), ("rest", "f8", (6,))])
    return load_demonstrations(npz(folder, poses=table))


def object_array(key: str, value: list) -> Callable[[Path], object]:
    return load_npz(**{key: np.array(value, dtype=object)})


def loader_probes() -> list[Probe]:
    """Bad files for ``load_demonstrations``."""
    total = sum(LENGTHS)
    probe = probe_maker("load", FILE)
    return [
        probe("lengths 0 and 22", load_npz(lengths=np.array([0, total])), "probe.npz",
              "demonstration 0"),
        probe("lengths 1 and 21", load_npz(lengths=np.array([1, total - 1])), "probe.npz",
              "demonstration 0"),
        probe("negative lengths", load_npz(lengths=np.array([-5, total + 5])), "probe.npz",
              "demonstration 0", wrong=("add up",)),
        probe("lengths not adding up", load_npz(lengths=np.array([10, 5])), "probe.npz",
              "lengths"),
        probe("lengths of floats", load_npz(lengths=np.array([10.0, 12.0])), "probe.npz",
              "lengths"),
        probe("lengths of text", load_npz(lengths=np.array(["10", "12"])), "probe.npz",
              "lengths"),
        probe("lengths 2-D", load_npz(lengths=np.array([[10, 12]])), "probe.npz", "lengths"),
        probe("no demonstrations", load_npz(lengths=np.zeros(0, dtype=int),
              poses=np.zeros((0, 7)), objects=np.zeros((0, 2, 4)), labels=np.array([], str)),
              "probe.npz", "demonstrations"),  # fmt: skip
        probe("duplicate object names", load_npz(object_names=np.array(["A", "A"])),
              "probe.npz", "'A'"),
        probe("object names of ints", load_npz(object_names=np.array([1, 2])), "probe.npz",
              "object_names"),
        probe("object names 2-D", load_npz(object_names=np.array([["B", "C"]])), "probe.npz",
              "object_names"),
        probe("empty object name", load_npz(object_names=np.array(["B", ""])), "probe.npz",
              "object"),
        probe("rate as text", load_npz(rate=np.array("30")), "probe.npz", "rate"),
        probe("complex rate", load_npz(rate=np.array(30 + 1j)), "probe.npz", "rate"),
        probe("boolean rate", load_npz(rate=np.array(True)), "probe.npz", "rate"),
        probe("two rates", load_npz(rate=np.array([30.0, 60.0])), "probe.npz", "rate"),
        probe("rate 0", load_npz(rate=np.array(0.0)), "probe.npz", "rate"),
        probe("rate NaN", load_npz(rate=np.array(np.nan)), "probe.npz", "rate"),
        probe("complex poses", load_npz(poses=poses(total) + 0.5j), "probe.npz", "poses"),
        probe("boolean poses", load_npz(poses=np.ones((total, 7), bool)), "probe.npz",
              "poses"),
        probe("text poses", load_npz(poses=poses(total).astype(str)), "probe.npz", "poses"),
        probe("structured poses", structured_poses, "probe.npz", "poses"),
        probe("poses (N, 6)", load_npz(poses=poses(total)[:, :6]), "probe.npz", "poses"),
        probe("poses 1-D", load_npz(poses=poses(total)[:, 0]), "probe.npz", "poses"),
        probe("NaN pose", load_npz(poses=np.where(np.arange(total)[:, None] == 13, np.nan,
              poses(total))), "probe.npz", "demonstration 1", "sample 3"),  # fmt: skip
        probe("quaternion norm 2", load_npz(poses=poses(total) * [1, 1, 1, 2, 2, 2, 2]),
              "probe.npz", "demonstration 0", "sample 0"),
        probe("pickled object poses", object_array("poses", poses(total).tolist()),
              "probe.npz", "poses"),
        probe("pickled object labels", object_array("labels", [""] * total), "probe.npz",
              "labels"),
        probe("objects wrong shape", load_npz(objects=np.zeros((2, 3, 4))), "probe.npz",
              "objects"),
        probe("complex objects", load_npz(objects=np.zeros((2, 2, 4)) + 1j), "probe.npz",
              "objects"),
        probe("NaN object pose", load_npz(objects=np.full((2, 2, 4), np.nan)), "probe.npz",
              "'B'"),
        probe("labels wrong length", load_npz(labels=np.array([""] * 5)), "probe.npz",
              "labels"),
        probe("labels of ints", load_npz(labels=np.zeros(total, int)), "probe.npz", "labels"),
        probe("format missing", load_npz(format=None), "probe.npz", "format"),
        probe("other format", load_npz(format=np.array("something/2")), "probe.npz",
              "format"),
        probe("format of ints", load_npz(format=np.array(7)), "probe.npz", "format"),
        probe("poses missing", load_npz(poses=None), "probe.npz", "poses"),
        probe("empty file", lambda f: load_demonstrations(write(f, "empty.npz", b"")),
              "empty.npz"),
        probe("truncated zip", truncated, "cut.npz"),
        probe("corrupted member", corrupted_crc, "crc.npz", "poses"),
        probe(".npy renamed .npz", npy_renamed, "single.npz", ".npy"),
        probe("text file named .npz", lambda f: load_demonstrations(write(f, "t.npz", "hello")),
              "t.npz", wrong=("pickle",)),
        probe("random bytes named .npz",
              lambda f: load_demonstrations(write(f, "r.npz", bytes(range(256)))), "r.npz",
              wrong=("pickle",)),
        probe("empty zip archive",
              lambda f: load_demonstrations(forged_npz(f, "z.npz", {})), "z.npz", "format"),
        probe("directory named .npz", directory("d.npz"), "d.npz", "directory",
              wrong=("no such",)),
        probe("directory named .csv", directory("d.csv"), "d.csv", "directory",
              wrong=("no such",)),
        probe("missing file", lambda f: load_demonstrations(f / "absent.npz"), "absent.npz",
              "no such file"),
        probe("header declaring 10^10 samples", huge_header, "huge.npz", "poses"),
        probe("zip bomb (560 MB of zeros)", zip_bomb, "bomb.npz"),
        probe("header shape smaller than data",
              lambda f: load_demonstrations(forged_npz(f, "small.npz", {
                  **{k: v for k, v in layout().items() if k != "poses"},  # type: ignore[misc]
                  "poses": npy_member((5, 7), "<f8", poses(total).tobytes())})),
              "small.npz", "poses"),  # fmt: skip
        *csv_probes(),
        Probe("load", "metadata not JSON", lambda f: load_metadata(
            npz(f, metadata=np.array("{not json"))), FILE, ("probe.npz", "metadata")),
        Probe("load", "metadata of a text file",
              lambda f: load_metadata(write(f, "m.npz", "hello")), FILE, ("m.npz",),
              ("pickle",)),
    ]


def csv_probes() -> list[Probe]:
    """Bad files for ``load_demonstrations`` on the CSV layout."""
    lines = csv_text()
    header_only, one = lines[:1], lines[:2]
    probe = probe_maker("load", FILE)
    latin = ("\n".join(lines) + "\n").encode() + "0.2,0,0,0,1,0,0,0,é\n".encode("latin-1")
    return [
        probe("Latin-1 pose file", load_csv(latin), "probe.csv", "UTF-8"),
        probe("Latin-1 side file",
              load_csv(objects="name,x,y,z,yaw\nBé,0,0,0,0\n".encode("latin-1")),
              "probe.objects.csv", "UTF-8"),
        probe("binary pose file", load_csv(bytes(range(256)) * 4), "probe.csv"),
        probe("oversize field", load_csv(lines + ["1" * 200_000]), "probe.csv", "line 8"),
        probe("empty CSV", load_csv(b""), "probe.csv"),
        probe("header only", load_csv(header_only), "probe.csv", "samples"),
        probe("one sample", load_csv(one), "probe.csv", "samples"),
        probe("duplicate object in side file",
              load_csv(objects=OBJECTS_CSV + "B,0,0,0,0\n"), "probe.objects.csv", "'B'"),
        probe("side file missing", lambda f: load_demonstrations(
            write(f, "lone.csv", "\n".join(lines) + "\n")), "lone.objects.csv"),
        probe("side file short row", load_csv(objects="name,x,y,z,yaw\nB,0,0\n"),
              "probe.objects.csv", "line 2"),
        probe("side file NaN", load_csv(objects="name,x,y,z,yaw\nB,0,nan,0,0\n"),
              "probe.objects.csv", "'B'"),
        probe("side file empty name", load_csv(objects="name,x,y,z,yaw\n,0,0,0,0\n"),
              "probe.objects.csv", "line 2"),
        probe("side file text pose", load_csv(objects="name,x,y,z,yaw\nB,0,abc,0,0\n"),
              "probe.objects.csv", "line 2"),
        probe("short pose row", load_csv(lines[:3] + ["0.1,0,0,0"] + lines[4:]), "probe.csv",
              "line 4"),
        probe("long pose row", load_csv(lines[:3] + [lines[3] + ",1,2"] + lines[4:]),
              "probe.csv", "line 4"),
        probe("text in pose", load_csv(edit_line(3, 2, "abc")), "probe.csv", "line 3"),
        probe("complex in pose", load_csv(edit_line(3, 2, "1+2j")), "probe.csv", "line 3"),
        probe("time NaN", load_csv(edit_line(4, 0, "nan")), "probe.csv", "line 4"),
        probe("times decreasing", load_csv(edit_line(4, 0, "-1")), "probe.csv", "line"),
        probe("all times equal", load_csv([lines[0]] + [",".join(["0"] + ln.split(",")[1:])
              for ln in lines[1:]]), "probe.csv", "rate"),  # fmt: skip
        probe("quaternion norm 2", load_csv(edit_line(5, 4, "2.0")), "probe.csv", "line 5",
              "sample 3"),
        probe("NaN pose", load_csv(edit_line(5, 1, "nan")), "probe.csv", "line 5", "sample 3"),
        probe("blank lines, then a bad row", load_csv(lines[:2] + ["", ""] + [lines[2] + "x"]
              + lines[3:]), "probe.csv", "line 5"),  # fmt: skip
        # issue 28: absurd magnitudes, uneven times
        probe("position of 1e308 m", load_csv(edit_line(4, 1, "1e308")), "probe.csv",
              "line 4", "1e+308 m"),
        probe("side file yaw 1e300", load_csv(objects="name,x,y,z,yaw\nB,0.3,0,0,1e300\n"),
              "probe.objects.csv", "'B'", "1e+300"),
        probe("side file position 1e308", load_csv(objects="name,x,y,z,yaw\nB,1e308,0,0,0\n"),
              "probe.objects.csv", "'B'", "1e+308"),
        probe("jittered times", load_csv(edit_line(4, 0, repr(2 / RATE + 0.002))), "probe.csv",
              "line 4", "--resample"),
        probe("recording with times going back", lambda f: load_recording_csv(load_csv_path(
            f, edit_line(4, 0, "0.01"))), "probe.csv", "line 4", "increase"),
    ]


def demonstration_probes() -> list[Probe]:
    """Bad arguments for ``Demonstration``."""
    good = poses(6)
    objects = {"B": (0.3, 0.1, 0.0, 0.0)}
    either = VALUE + TYPE

    def demo(p=good, o=objects, r=RATE):  # noqa: ANN001, ANN202
        return lambda folder: Demonstration(p, o, r)

    probe = probe_maker("Demonstration")
    return [
        probe("complex poses", demo(p=good + 1j), either, "poses"),
        probe("poses as text array", demo(p=good.astype(str)), either, "poses"),
        probe("poses as text lists", demo(p=[["0"] * 7] * 3), either, "poses"),
        probe("boolean poses", demo(p=np.ones((3, 7), bool)), either, "poses"),
        probe("poses None", demo(p=None), either, "poses"),
        probe("ragged poses", demo(p=[[0] * 7, [0] * 6]), either, "poses"),
        probe("no samples", demo(p=np.zeros((0, 7))), VALUE, "sample"),
        probe("complex object pose", demo(o={"B": (0.3 + 1j, 0, 0, 0)}), either, "'B'"),
        probe("text object pose", demo(o={"B": ("0.3", "0", "0", "0")}), either, "'B'"),
        probe("object pose None", demo(o={"B": None}), either, "'B'"),
        probe("objects as a list", demo(o=[("B", (0, 0, 0, 0))]), either, "objects"),
        probe("object name an int", demo(o={3: (0, 0, 0, 0)}), either, "3"),
        probe("rate as text", demo(r="30"), either, "rate"),
        probe("complex rate", demo(r=30 + 0j), either, "rate"),
        probe("boolean rate", demo(r=True), either, "rate"),
        probe("rate None", demo(r=None), either, "rate"),
        probe("negative rate", demo(r=-30.0), VALUE, "rate"),
        probe("infinite rate", demo(r=np.inf), VALUE, "rate"),
        probe("labels of ints", lambda f: Demonstration(good, objects, RATE, labels=range(6)),
              either, "labels"),
        probe("labels holding None", lambda f: Demonstration(good, objects, RATE,
              labels=["pour:B"] * 5 + [None]), either, "labels"),  # fmt: skip
    ]


@contextlib.contextmanager
def _quiet() -> Iterator[None]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


_DEDUCED: list = []


def deduced():  # noqa: ANN201
    """A small deduction to generate from (computed once)."""
    if not _DEDUCED:
        demos = [demonstration(12, seed) for seed in range(3)]
        _DEDUCED.append((demos, deduce(demos, min_duration=0.1)))
    return _DEDUCED[0]


def deduce_probes() -> list[Probe]:
    """Bad arguments for ``deduce``."""
    short = demonstration(2, 1)
    probe = probe_maker("deduce")
    demos = lambda: [demonstration(12, seed) for seed in range(3)]  # noqa: E731
    return [
        probe("a generator", lambda f: deduce(d for d in demos()), TYPE, "sequence"),
        probe("None", lambda f: deduce(None), TYPE, "sequence"),
        probe("one Demonstration, not a list", lambda f: deduce(demos()[0]), TYPE, "sequence"),
        probe("a text", lambda f: deduce("abc"), TYPE, "sequence"),
        probe("a list holding a text", lambda f: deduce([demos()[0], "x"]), TYPE,
              "demonstration 1"),
        probe("min_duration as text", lambda f: deduce(demos(), min_duration="0.3"), TYPE,
              "min_duration"),
        probe("min_duration None", lambda f: deduce(demos(), min_duration=None), TYPE,
              "min_duration"),
        probe("min_duration NaN", lambda f: deduce(demos(), min_duration=np.nan), VALUE,
              "min_duration"),
        probe("min_duration negative", lambda f: deduce(demos(), min_duration=-1), VALUE,
              "min_duration"),
        probe("background as text", lambda f: deduce(demos(), background="no"), TYPE,
              "background"),
        probe("workers 1.5", lambda f: deduce(demos(), workers=1.5), TYPE, "workers"),
        probe("demonstration shorter than m", lambda f: deduce([demos()[0], short]), VALUE,
              "demonstration 1"),
        probe("one demonstration", lambda f: deduce(demos()[:1]), VALUE, "at least 2"),
        probe("different rates", lambda f: deduce([demos()[0], demonstration(12, 2, 60.0)]),
              VALUE, "demonstration 1"),
        probe("a position of 1e308 m", lambda f: deduce([demos()[0], Demonstration(
            poses(12, 1) + [0, 1e308, 0, 0, 0, 0, 0], demos()[0].objects, RATE)]), VALUE,
            "demonstration 1", "sample 0", "1e+308"),  # fmt: skip
        probe("an object yaw of 1e300", lambda f: deduce([demos()[0], demos()[1].with_objects(
            {"B": (0.3, 0.1, 0.0, 1e300), "C": (0.4, -0.1, 0, 0)})]), VALUE,
            "demonstration 1", "'B'", "1e+300"),  # fmt: skip
        probe("npz with a position of 1e308 m", lambda f: load_demonstrations(npz(
            f, poses=poses(sum(LENGTHS)) + [1e308, 0, 0, 0, 0, 0, 0])), FILE, "probe.npz",
            "demonstration 0", "1e+308"),  # fmt: skip
    ]


def generate_probes() -> list[Probe]:
    """Bad arguments for ``generate``."""

    def gen(result=None, objects=None, start=None, end=None, keep=()):  # noqa: ANN001, ANN202
        def run(folder: Path) -> object:
            demos, deduction = deduced()
            values = {"result": deduction, "objects": dict(demos[0].objects),
                      "start": demos[0].poses[0], "end": demos[0].poses[-1]}  # fmt: skip
            given = {"result": result, "objects": objects, "start": start, "end": end}
            values.update({k: v for k, v in given.items() if k in keep})
            return generate(values["result"], values["objects"], values["start"], values["end"])

        return run

    probe = probe_maker("generate")
    pose = poses(1)[0]
    return [
        probe("result None", gen(keep=("result",)), TYPE, "result"),
        probe("result a dict", gen(result={}, keep=("result",)), TYPE, "result"),
        probe("objects None", gen(keep=("objects",)), TYPE, "objects"),
        probe("objects a list", gen(objects=[0, 0, 0, 0], keep=("objects",)), TYPE,
              "objects"),
        probe("start None", gen(keep=("start",)), TYPE, "start"),
        probe("start as text", gen(start="abc", keep=("start",)), TYPE, "start"),
        probe("start complex", gen(start=pose + 1j, keep=("start",)), TYPE, "start"),
        probe("start of 3 values", gen(start=[0, 0, 0], keep=("start",)), VALUE, "start"),
        probe("start NaN", gen(start=pose * np.nan, keep=("start",)), VALUE, "start"),
        probe("start quaternion norm 2", gen(start=pose * [1, 1, 1, 2, 2, 2, 2],
              keep=("start",)), VALUE, "start"),  # fmt: skip
        probe("end of 8 values", gen(end=list(pose) + [0], keep=("end",)), VALUE, "end"),
        probe("end None", gen(keep=("end",)), TYPE, "end"),
        probe("object pose complex", gen(objects={"B": (0.3 + 1j, 0, 0, 0), "C": (0, 0, 0, 0)},
              keep=("objects",)), TYPE, "'B'"),  # fmt: skip
        probe("object pose text", gen(objects={"B": "abcd", "C": (0, 0, 0, 0)},
              keep=("objects",)), TYPE, "'B'"),  # fmt: skip
        probe("object at 1e308 m", gen(objects={"B": (1e308, 0, 0, 0), "C": (0.4, 0, 0, 0)},
              keep=("objects",)), VALUE, "'B'", "1e+308"),  # fmt: skip
        probe("object yaw 1e300", gen(objects={"B": (0.3, 0, 0, 1e300), "C": (0.4, 0, 0, 0)},
              keep=("objects",)), VALUE, "'B'", "1e+300"),  # fmt: skip
        probe("start at 1e308 m", gen(start=[1e308, 0, 0, 1, 0, 0, 0], keep=("start",)), VALUE,
              "start", "1e+308"),
    ]


def save_probes() -> list[Probe]:
    """Bad arguments for the savers."""
    spaced = demonstration().with_objects({" B": (0, 0, 0, 0), "C ": (0, 0, 0, 0)})
    return [
        Probe("save", "CSV name with surrounding spaces",
              lambda f: save_demonstration_csv(f / "s.csv", spaced), VALUE, ("' B'", "s.")),
        Probe("save", ".npz saved as .txt",
              lambda f: save_demonstrations(f / "s.txt", [demonstration()]), VALUE, ("s.txt",)),
        Probe("save", "no demonstrations", lambda f: save_demonstrations(f / "s.npz", []),
              VALUE, ("s.npz",)),
        Probe("save", "metadata not JSON-serialisable", lambda f: save_demonstrations(
            f / "s.npz", [demonstration()], metadata={"a": np.zeros(2)}), TYPE,
            ("s.npz", "metadata")),  # fmt: skip
        Probe("save", "metadata a list", lambda f: save_demonstrations(
            f / "s.npz", [demonstration()], metadata=["task"]), TYPE, ("s.npz", "metadata")),
    ]


def probes() -> list[Probe]:
    """Every bad input."""
    return [*loader_probes(), *demonstration_probes(), *deduce_probes(), *generate_probes(),
            *save_probes()]  # fmt: skip


# --- valid inputs that must survive --------------------------------------------------------


def _csv_rate(rate: float) -> Callable[[Path], bool]:
    def run(folder: Path) -> bool:
        path = save_demonstration_csv(folder / "rate.csv", demonstration(40, rate=rate))
        return load_demonstration_csv(path).rate == rate

    return run


def _csv_names(folder: Path) -> bool:
    names = {"a,b": (1, 0, 0, 0), 'say "hi"': (2, 0, 0, 0), "two\nlines": (3, 0, 0, 0),
             "é": (4, 0, 0, 0)}  # fmt: skip
    path = save_demonstration_csv(folder / "names.csv", demonstration().with_objects(names))
    return dict(load_demonstration_csv(path).objects) == {
        k: tuple(float(x) for x in v) for k, v in names.items()}  # fmt: skip


def _mode(
    make: Callable[[Path], Path], expected: int, umask: int = 0o022
) -> Callable[[Path], bool]:
    def run(folder: Path) -> bool:
        previous = os.umask(umask)
        try:
            return (os.stat(make(folder)).st_mode & 0o777) == expected
        finally:
            os.umask(previous)

    return run


def _replace_keeps_mode(folder: Path) -> Path:
    path = folder / "kept.txt"
    path.write_text("old")
    os.chmod(path, 0o640)
    return atomic_write(path, lambda tmp: tmp.write_text("new"))


def _bom_csv(folder: Path) -> bool:
    path = write(folder, "bom.csv", ("\ufeff" + "\n".join(csv_text()) + "\n").encode())
    write(folder, "bom.objects.csv", OBJECTS_CSV)
    return load_demonstrations(path)[0].length == 6


def valid_inputs() -> list[Valid]:
    """Inputs that must load or round-trip unchanged."""
    return [
        Valid("CSV round trip of rate 29.97002997", _csv_rate(30000 / 1001)),
        Valid("CSV round trip of rate 120.48192771", _csv_rate(1 / 0.0083)),
        Valid("CSV round trip of rate 30", _csv_rate(30.0)),
        Valid("CSV names with comma, quotes, newline, accent", _csv_names),
        Valid("CSV with a byte-order mark", _bom_csv),
        Valid("metadata of a CSV demonstration is {}", lambda f: load_metadata(
            save_demonstration_csv(f / "m.csv", demonstration())) == {}),
        Valid("atomic_write: 0644 under umask 022", _mode(
            lambda f: atomic_write(f / "new.txt", lambda t: t.write_text("x")), 0o644)),
        Valid("atomic_write: 0640 under umask 027", _mode(
            lambda f: atomic_write(f / "new.txt", lambda t: t.write_text("x")), 0o640, 0o027)),
        Valid("atomic_write keeps a replaced file's 0640", _mode(_replace_keeps_mode, 0o640)),
        Valid("save_demonstrations: 0644 under umask 022", _mode(
            lambda f: save_demonstrations(f / "s.npz", [demonstration()]), 0o644)),
    ]


# --- running -------------------------------------------------------------------------------


def classify(probe: Probe, folder: Path) -> Outcome:
    """Run one probe in ``folder`` and say what it did."""
    tracemalloc.start()
    try:
        with _quiet():
            probe.run(folder)
    except BaseException as error:  # noqa: BLE001 - a probe classifies whatever escapes
        if isinstance(error, KeyboardInterrupt):
            raise
        message = str(error)
        named = all(c in message for c in probe.culprit)
        if not isinstance(error, probe.expected):  # the wrong kind: misleading when it says why
            kind = "misleading" if named or isinstance(error, DemonstrationError) else "traceback"
        elif "\n" in message or not named or any(w in message for w in probe.wrong):
            kind = "misleading"
        else:
            kind = "refused"
        outcome = Outcome(kind, f"{type(error).__name__}: {message}")
    else:
        outcome = Outcome("accepted")
    finally:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    outcome.peak = peak
    if peak > MEMORY_LIMIT:
        outcome.kind = "resource"
    return outcome


def check_valid(valid: Valid, folder: Path) -> Outcome:
    """Run one valid input: ``kept``, ``changed`` or ``refused`` (any exception)."""
    try:
        with _quiet():
            kept = valid.run(folder)
    except Exception as error:  # noqa: BLE001
        return Outcome("refused", f"{type(error).__name__}: {error}")
    return Outcome("kept" if kept else "changed")


def run_all(verbose: bool = False) -> tuple[Counter, Counter]:
    """Run every probe and valid input in fresh folders; print them when ``verbose``."""
    bad, good = Counter(), Counter()
    for probe in probes():
        with tempfile.TemporaryDirectory() as folder:
            outcome = classify(probe, Path(folder))
        bad[outcome.kind] += 1
        if verbose:
            line = " ".join(outcome.message.split())[:150]
            print(f"{outcome.kind:10} {probe.entry:13} {probe.name:38} {outcome.peak / 2**20:6.1f}"
                  f" MB  {line}")  # fmt: skip
    for valid in valid_inputs():
        with tempfile.TemporaryDirectory() as folder:
            outcome = check_valid(valid, Path(folder))
        good[outcome.kind] += 1
        if verbose:
            print(f"{outcome.kind:10} {'valid':13} {valid.name:52} {outcome.message[:100]}")
    return bad, good


def main(argv: list[str] | None = None) -> int:
    """Print the tally; exit status 0 when every probe is refused and every valid input kept."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="list every probe")
    arguments = parser.parse_args(argv)
    bad, good = run_all(arguments.verbose)
    tried = sum(bad.values())
    print(f"bad inputs tried {tried}: refused cleanly {bad['refused']}, misleading message "
          f"{bad['misleading']}, tracebacks {bad['traceback']}, silently accepted "
          f"{bad['accepted']}, over {MEMORY_LIMIT // 2**20} MB {bad['resource']}")  # fmt: skip
    print(f"valid inputs tried {sum(good.values())}: kept {good['kept']}, changed "
          f"{good['changed']}, refused {good['refused']}")  # fmt: skip
    return 0 if bad["refused"] == tried and good["kept"] == sum(good.values()) else 1


if __name__ == "__main__":
    sys.exit(main())

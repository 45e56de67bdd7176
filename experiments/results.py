"""Writing results atomically, the resume cache, and the provenance of every run.

Layout of ``<root>/<experiment>/``::

    table.csv      the table, full precision (what ``check`` compares)
    table.md       the same table for reading, with the notes
    <figure>.png   figures
    config.json    written last: config, seed, size, package versions (and how they compare
                   with the lock file constraints.txt), task digests, files
    _partial/      one pickle per finished task, keyed by the code fingerprint and the task
                   digest (gitignored): resume

Every file goes through a temporary file in the same folder and ``os.replace``, so a reader
never sees half a file; ``config.json`` comes last, so a folder with a ``config.json`` whose
``files`` all exist is a complete run.
"""

from __future__ import annotations

import csv
import dataclasses
import datetime
import hashlib
import io
import json
import pickle
import platform
import subprocess
import warnings
from collections.abc import Mapping
from importlib import metadata
from pathlib import Path
from typing import Any

from deduction.io import atomic_write
from experiments.outcome import Outcome, Table, format_cell
from experiments.tasks import Task, TaskResult

CONFIG_FILE = "config.json"
PARTIAL_DIR = "_partial"
_PACKAGES = ("numpy", "numba", "mujoco", "dm-control", "gymnasium", "matplotlib",
             "tool-handling-intention", "ray")


def atomic_write_text(path: Path, text: str) -> Path:
    """Write a text file atomically."""
    return atomic_write(path, lambda tmp: tmp.write_text(text))


def code_fingerprint(root: Path) -> str:
    """SHA-256 of the code and assets that shape results (``experiments``, ``deduction``,
    ``baselines``, ``sim`` sources and the MJCF files): cached task results of other code are
    not reused."""
    digest = hashlib.sha256()
    files = [p for package in ("experiments", "deduction", "baselines", "sim") for p in
             sorted((root / package).rglob("*.py"))] + sorted((root / "assets").rglob("*.xml"))
    for path in files:
        digest.update(str(path.relative_to(root)).encode())
        try:
            digest.update(path.read_bytes())
        except OSError:  # a file removed while we read the tree
            continue
    return digest.hexdigest()[:16]


class CacheWarning(UserWarning):
    """A cached task result could not be used; the task runs again."""


def remove_stale_temporaries(folder: Path) -> list[Path]:
    """Delete the ``.<name>.*.tmp`` files that ``atomic_write`` leaves when a run is killed
    mid-write, in ``folder`` and its ``_partial`` cache; returns those removed.

    Only for a folder no other run is writing to (a run owns its results folder).
    """
    stale = [*folder.glob(".*.tmp"), *(folder / PARTIAL_DIR).glob("*/.*.tmp")]
    removed = []
    for path in stale:
        try:
            path.unlink()
        except FileNotFoundError:
            continue
        removed.append(path)
    return removed


class PartialCache:
    """Finished task results under ``<folder>/_partial/<code>/<digest>.pkl``: what a rerun of
    the same code skips."""

    def __init__(self, folder: Path, code: str) -> None:
        self.folder = folder / PARTIAL_DIR / code

    def _path(self, task: Task) -> Path:
        return self.folder / f"{task.digest}.pkl"

    def load(self, task: Task) -> TaskResult | None:
        """The cached result of ``task``, or None: then the task is recomputed. An unreadable
        cache file (truncated, or pickled from a module or class that no longer exists) is
        also None, with a warning naming the task."""
        path = self._path(task)
        if not path.is_file():
            return None
        try:
            with open(path, "rb") as handle:
                result = pickle.load(handle)
        except Exception as error:  # noqa: BLE001  (unpickling raises anything: recompute)
            warnings.warn(f"task {task.key!r}: cached result {path} unreadable "
                          f"({type(error).__name__}: {error}); recomputing it", CacheWarning,
                          stacklevel=2)
            return None
        return result if isinstance(result, TaskResult) and result.digest == task.digest else None

    def store(self, task: Task, result: TaskResult) -> None:
        """Cache a finished result atomically."""
        def write(tmp: Path) -> None:
            with open(tmp, "wb") as handle:
                pickle.dump(result, handle, protocol=pickle.HIGHEST_PROTOCOL)

        atomic_write(self._path(task), write)


def table_csv(table: Table) -> str:
    """The table as CSV, floats at full precision (``repr``), None as empty."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(table.columns)
    for row in table.rows:
        writer.writerow(["" if c is None else repr(c) if isinstance(c, float) else c
                         for c in row])
    return buffer.getvalue()


def read_table_csv(path: Path) -> Table:
    """Read a ``table.csv`` back: numbers as floats, empty cells as None, text as str."""
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    if not rows:
        raise ValueError(f"{path}: empty table")

    def parse(cell: str) -> str | float | None:
        if cell == "":
            return None
        try:
            return float(cell)
        except ValueError:
            return cell

    return Table(tuple(rows[0]), tuple(tuple(parse(c) for c in row) for row in rows[1:]))


def table_markdown(table: Table, title: str, notes: str = "") -> str:
    """The table as a Markdown page with a title and notes."""
    lines = [f"# {title}", "", "| " + " | ".join(table.columns) + " |",
             "|" + "---|" * len(table.columns)]
    lines += ["| " + " | ".join(format_cell(c) for c in row) + " |" for row in table.rows]
    if notes:
        lines += ["", notes.strip()]
    return "\n".join(lines) + "\n"


def package_versions(lock: Mapping[str, str] | None = None) -> dict[str, str]:
    """Versions of Python, of the packages that shape the results and of every package the
    lock file names (``lock``, from :func:`locked_versions`)."""
    versions = {"python": platform.python_version()}
    for name in sorted({*_PACKAGES, *(lock or {})}):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


def locked_versions(path: Path) -> dict[str, str]:
    """``{name: version}`` of a pip constraints file's ``name==version`` lines (names in
    lower case, ``_`` as ``-``); comments, blank lines and environment markers are skipped."""
    locked = {}
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        line = line.split("#", 1)[0].split(";", 1)[0].strip()
        if not line:
            continue
        name, separator, version = line.partition("==")
        if not separator or not version.strip():
            raise ValueError(f"{path}, line {number}: not name==version: {line!r}")
        locked[name.strip().lower().replace("_", "-")] = version.strip()
    return locked


def versions_and_lock(path: Path) -> tuple[dict[str, str], dict[str, Any]]:
    """The installed versions (:func:`package_versions`, every locked package among them) and
    how they compare with the lock file at ``path``: its name, whether every locked package is
    installed at its locked version, and the differences. The file is read once."""
    if not path.is_file():
        return package_versions(), {"file": path.name, "matches": False, "missing": True}
    locked = locked_versions(path)
    installed = package_versions(locked)
    differences = {name: {"locked": version, "installed": installed[name]}
                   for name, version in sorted(locked.items()) if installed[name] != version}
    return installed, {"file": path.name, "matches": not differences, "differences": differences}


def lock_report(path: Path) -> dict[str, Any]:
    """The comparison with the lock file of :func:`versions_and_lock`."""
    return versions_and_lock(path)[1]


def git_commit(folder: Path) -> str:
    """The commit of the working tree that ran (``+dirty`` when it had local changes)."""
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=folder, capture_output=True,
                                text=True, check=True, timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--", "experiments"],
                               cwd=folder, capture_output=True, text=True, timeout=10).stdout
        return commit + ("+dirty" if dirty.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def config_json(config: Any) -> dict[str, Any]:
    """A frozen config dataclass as a JSON-able dict."""
    return json.loads(json.dumps(dataclasses.asdict(config)))


def write_outcome(
    folder: Path,
    title: str,
    outcome: Outcome,
    provenance: Mapping[str, Any],
) -> list[Path]:
    """Write the table, figures and finally ``config.json`` into ``folder``; return the paths."""
    import matplotlib

    matplotlib.use("Agg")
    written: list[Path] = []
    if outcome.table is not None:
        written.append(atomic_write_text(folder / "table.csv", table_csv(outcome.table)))
        written.append(atomic_write_text(
            folder / "table.md", table_markdown(outcome.table, title, outcome.notes)))
    elif outcome.notes:
        written.append(atomic_write_text(folder / "notes.md", f"# {title}\n\n{outcome.notes}\n"))
    for stem, figure in outcome.figures.items():
        written.append(atomic_write(
            folder / f"{stem}.png", lambda tmp, f=figure: f.savefig(tmp, format="png", dpi=110)))
        import matplotlib.pyplot as plt

        plt.close(figure)
    record = dict(provenance)
    record["files"] = sorted(p.name for p in written)
    record["summary"] = dict(outcome.summary)
    record["written_utc"] = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    written.append(atomic_write_text(
        folder / CONFIG_FILE, json.dumps(record, indent=2, sort_keys=True, default=str) + "\n"))
    return written


def read_config(folder: Path) -> dict[str, Any] | None:
    """The ``config.json`` of a complete run in ``folder``, or None if there is none."""
    path = folder / CONFIG_FILE
    if not path.is_file():
        return None
    try:
        record = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError):
        return None
    if not all((folder / name).is_file() for name in record.get("files", [])):
        return None
    return record

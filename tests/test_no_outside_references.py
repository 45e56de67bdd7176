"""The repository points to no file outside itself.

Every tracked text file (``git ls-files``) is searched for references to a shared folder beside
the repository or to a specification file that is not in it; the method is written down in
``docs/method.md`` and the dissertation is cited by title and author. The patterns are built
from pieces so that this file does not match itself.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
# A shared folder beside the repository and anything below it; the old contract (now
# docs/method.md) and design notes, neither of which is in the repository.
PATTERNS = ("shared" + "/", ".." + "/shared", "SPEC" + ".md", "DESIGN" + ".md")
BINARY_SNIFF = 8192  # bytes read to decide whether a file is text (no NUL byte)


def tracked_files() -> list[Path]:
    """Files tracked by git in this repository, as absolute paths."""
    try:
        listing = subprocess.run(
            ["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True
        ).stdout
    except (OSError, subprocess.CalledProcessError) as error:
        pytest.skip(f"not a git checkout ({error})")
    return [ROOT / name for name in listing.decode().split("\0") if name]


def _text(path: Path) -> str | None:
    try:
        data = path.read_bytes()
    except OSError:  # listed but absent (deleted in the work tree)
        return None
    if b"\0" in data[:BINARY_SNIFF]:
        return None
    return data.decode("utf-8", errors="replace")


def _shown(path: Path) -> str:
    return str(path.relative_to(ROOT)) if path.is_relative_to(ROOT) else str(path)


def outside_references(files: list[Path]) -> list[str]:
    """``path:line: text`` for every line of ``files`` holding one of ``PATTERNS``."""
    found = []
    lowered = tuple(p.lower() for p in PATTERNS)
    for path in files:
        text = _text(path)
        if text is None:
            continue
        for number, line in enumerate(text.splitlines(), start=1):
            if any(p in line.lower() for p in lowered):
                found.append(f"{_shown(path)}:{number}: {line.strip()}")
    return found


def test_the_search_finds_a_reference(tmp_path):
    planted = tmp_path / "note.md"
    planted.write_text("fine\nsee ../" + "shared" + "/" + "SPEC" + ".md\n")
    (tmp_path / "blob.bin").write_bytes(b"\0" + b"shared" + b"/")
    hits = outside_references([planted, tmp_path / "blob.bin"])
    assert len(hits) == 1 and ":2:" in hits[0]


def test_no_tracked_file_points_outside_the_repository():
    hits = outside_references(tracked_files())
    assert not hits, "files point outside the repository:\n" + "\n".join(hits)

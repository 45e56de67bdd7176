"""What a Minari dataset of the environments says about itself: per-step infos, the control
rate, the objects, the people, the code and its authors (``sim/envs/dataset.py``).

Per-step infos (``episode.infos``, T + 1 entries: the reset's, then every step's) keep what a
learner filters or weights by, as fixed-shape arrays: ``success`` (bool), ``time`` (s since the
reset, 141 Hz commands), ``commands`` (commands of the step, 0 at the reset), ``speed_limited``
and ``reachable`` (bool), ``command`` (6,) rad, and ``reward_terms/<term>`` (float, 0 at the
reset). ``info["scores"]`` (variable-length lists of the physical scoring) is left out.

The code permalink is absolute: ``<homepage>/blob/<commit>/sim/envs/dataset.py`` when the
installed distribution declares a GitHub or GitLab homepage (``[project.urls]`` of
pyproject.toml), the homepage itself for another host, else the ``file://`` URL of this
checkout's ``sim/envs/dataset.py`` with ``#commit=<hash>``; the commit is also
``code_commit`` in the metadata. The authors and their e-mail come from the distribution's
metadata (pyproject.toml's ``authors``), else :data:`FALLBACK_AUTHOR`.
"""

from __future__ import annotations

import importlib.metadata
import subprocess
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim.robot.resampling import COMMAND_RATE

DISTRIBUTION = "tool-handling-intention"  # pyproject.toml name
FALLBACK_AUTHOR = f"{DISTRIBUTION} contributors"
_REQUIRED = ("mujoco", "gymnasium", DISTRIBUTION)  # pinned in the metadata
_SOURCE = Path(__file__).resolve().parent / "dataset.py"
_ROOT = Path(__file__).resolve().parents[2]
_HOMEPAGE_LABELS = ("homepage", "repository", "source", "source code", "code")
_FORGES = ("https://github.com/", "https://gitlab.com/")
PEOPLE_PROFILE = "tidy"  # the people of sim.envs.rollout (the demonstrators' default profile)


def _distribution() -> importlib.metadata.PackageMetadata | None:
    try:
        return importlib.metadata.metadata(DISTRIBUTION)
    except importlib.metadata.PackageNotFoundError:
        return None


def code_commit(root: Path = _ROOT) -> str | None:
    """The git commit of the checkout the code runs from (None outside git)."""
    try:
        out = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True,
                             text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None


def homepage(metadata: Mapping[str, Any] | None = None) -> str | None:
    """The project's homepage from its distribution's ``Project-URL`` (or ``Home-page``)."""
    found = _distribution() if metadata is None else metadata
    if found is None:
        return None
    for entry in found.get_all("Project-URL") or []:
        label, _, url = entry.partition(",")
        if label.strip().lower() in _HOMEPAGE_LABELS and url.strip():
            return url.strip().rstrip("/")
    page = found.get("Home-page")
    return page.rstrip("/") if page else None


def code_permalink(commit: str | None, page: str | None) -> str:
    """An absolute link to the recording code at ``commit`` (module docstring)."""
    relative = _SOURCE.relative_to(_ROOT).as_posix()
    if page and page.startswith(_FORGES):
        return f"{page}/blob/{commit or 'HEAD'}/{relative}"
    if page:
        return page
    return _SOURCE.as_uri() + (f"#commit={commit}" if commit else "")


def authors() -> tuple[str, str | None]:
    """(author names, e-mail or None) from the distribution's metadata."""
    found = _distribution()
    names = (found.get("Author") if found else None) or None
    email = (found.get("Author-email") if found else None) or None
    if email and not names:  # "Name <mail>" entries: pyproject authors with an email
        names = ", ".join(part.split("<")[0].strip() for part in email.split(","))
    return names or FALLBACK_AUTHOR, email


def requirements() -> list[str]:
    """``name==version`` of the packages a user needs to make the environment again."""
    found = []
    for name in _REQUIRED:
        try:
            found.append(f"{name}=={importlib.metadata.version(name)}")
        except importlib.metadata.PackageNotFoundError:
            continue
    return found


def step_info(info: Mapping[str, Any], terms: Sequence[str]) -> dict[str, Any]:
    """The fixed-shape per-step info of an environment's ``info`` (module docstring)."""
    given = info.get("reward_terms", {})
    return {
        "success": bool(info["success"]),
        "time": float(info["time"]),
        "commands": int(info.get("commands", 0)),
        "speed_limited": bool(info.get("speed_limited", False)),
        "reachable": bool(info.get("reachable", True)),
        "command": np.asarray(info["command"], dtype=np.float64),
        "reward_terms": {term: float(given.get(term, 0.0)) for term in terms},
    }


def episode_infos(infos: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Minari's infos of one episode: a dict of arrays (T + 1 rows) from the reset's and the
    steps' ``info`` dicts; every step's reward terms, 0 where a step had none."""
    terms = list(dict.fromkeys(t for info in infos for t in info.get("reward_terms", {})))
    rows = [step_info(info, terms) for info in infos]
    return {
        "success": np.array([r["success"] for r in rows]),
        "time": np.array([r["time"] for r in rows]),
        "commands": np.array([r["commands"] for r in rows], dtype=np.int64),
        "speed_limited": np.array([r["speed_limited"] for r in rows]),
        "reachable": np.array([r["reachable"] for r in rows]),
        "command": np.stack([r["command"] for r in rows]),
        "reward_terms": {t: np.array([r["reward_terms"][t] for r in rows]) for t in terms},
    }


def dataset_metadata(env: Any, task: str, policy: str, variant: Mapping[str, Any],
                     commit: str | None) -> dict[str, Any]:
    """The metadata keys a dataset adds to Minari's own (JSON-able)."""
    unwrapped = env.unwrapped
    return {
        "task": task,
        "variant": dict(variant),
        "policy": policy,
        "people_profile": PEOPLE_PROFILE,
        "command_rate": COMMAND_RATE,
        "frame_skip": int(unwrapped.frame_skip),
        "control_rate": float(unwrapped.control_rate),
        "object_names": list(unwrapped.object_names),
        "object_poses_columns": ["x", "y", "z", "yaw"],
        "tool_pose_columns": ["x", "y", "z", "qw", "qx", "qy", "qz"],
        "progress_names": list(unwrapped.progress_names),
        "observation_dtype": unwrapped.observation_dtype.name,
        "code_commit": commit,
        "infos": "success, time, commands, speed_limited, reachable, command, reward_terms/*"
                 " (sim/envs/dataset_metadata.py)",
    }

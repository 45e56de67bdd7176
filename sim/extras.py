"""The optional extras of pyproject.toml: whether one is installed, and a warning when not.

A missing extra costs only its own feature: code that would use it asks :func:`available`
first and, when the extra is missing, calls :func:`warn_missing` (one warning per extra and
process) and goes on without the feature; a command whose only purpose is the feature (the
Ray executor) refuses with :func:`require`'s one-line error instead.
"""

from __future__ import annotations

import importlib
import warnings

# extra -> (the modules it provides, what it is for); keep in step with pyproject.toml.
EXTRAS: dict[str, tuple[tuple[str, ...], str]] = {
    "video": (("imageio", "imageio_ffmpeg", "moviepy"),
              "mp4 videos of executions and gymnasium's RecordVideo"),
    "distributed": (("ray",), "the Ray executor"),
    "datasets": (("minari", "h5py"), "Minari datasets of the environments"),
    "robomimic": (("robomimic", "torch"), "loading the robomimic export with robomimic"),
    "baselines": (("gmr", "movement_primitives", "pytransform3d", "hmmlearn"),
                  "the baseline methods and the baselines experiment"),
}
_warned: set[str] = set()


class MissingExtraError(RuntimeError):
    """An optional extra that a requested feature needs is not installed."""


class MissingExtraWarning(UserWarning):
    """An optional extra is not installed; its feature is skipped."""


def missing_modules(extra: str) -> list[str]:
    """The modules of ``extra`` that cannot be imported (empty when it is installed)."""
    modules, _ = EXTRAS[extra]
    missing = []
    for name in modules:
        try:
            importlib.import_module(name)
        except ImportError:
            missing.append(name)
    return missing


def available(extra: str) -> bool:
    """Whether every module of the optional extra ``extra`` can be imported."""
    return not missing_modules(extra)


def install_hint(extra: str) -> str:
    """``"pip install -e '.[extra]'"``."""
    return f"pip install -e '.[{extra}]'"


def message(extra: str) -> str:
    """One line: what is missing and how to install it."""
    _, purpose = EXTRAS[extra]
    missing = ", ".join(missing_modules(extra)) or "nothing"
    return (f"the '{extra}' extra ({purpose}) is not installed ({missing} not importable): "
            f"{install_hint(extra)}")


def warn_missing(extra: str, skipped: str) -> None:
    """Warn, once per process and extra, that ``skipped`` is left out for lack of ``extra``."""
    if extra in _warned:
        return
    _warned.add(extra)
    warnings.warn(f"{skipped}: {message(extra)}", MissingExtraWarning, stacklevel=2)


def require(extra: str, feature: str) -> None:
    """Raise :class:`MissingExtraError` (one line naming ``feature``) unless ``extra`` is there."""
    if not available(extra):
        raise MissingExtraError(f"{feature}: {message(extra)}")

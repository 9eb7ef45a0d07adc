"""Where a result came from: the source commit and the versions it ran with.

Every run record (training runs, benchmarks) stamps these, from one place.
"""

from __future__ import annotations

import platform
import subprocess
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path

REPOSITORY = Path(__file__).resolve().parents[1]
VERSIONED_PACKAGES = ("park_env", "stable_baselines3", "torch", "gymnasium", "highway-env", "numpy")


def git_sha(short: bool = False) -> str | None:
    """The checkout's HEAD commit (``+dirty`` with uncommitted changes to tracked files), or
    None outside a git checkout (an installed package)."""
    try:
        sha = _git("rev-parse", "--short" if short else "--verify", "HEAD")
        dirty = _git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.CalledProcessError):
        return None
    return sha + ("+dirty" if dirty else "")


def _git(*args: str) -> str:
    done = subprocess.run(
        ["git", *args], cwd=REPOSITORY, capture_output=True, text=True, check=True
    )
    return done.stdout.strip()


def versions(packages: Sequence[str] = VERSIONED_PACKAGES) -> dict[str, str | None]:
    """Python's version and each installed package's (None where it is not installed)."""
    out: dict[str, str | None] = {"python": platform.python_version()}
    for name in packages:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out

"""The code version recorded in every output (package version and git commit)."""

from __future__ import annotations

import functools
import subprocess
from pathlib import Path

from cloudsig import __version__


@functools.lru_cache(maxsize=1)
def code_version() -> dict[str, str]:
    """``{"cloudsig": version, "git": commit}``; the commit is ``"unknown"`` outside a checkout."""
    root = Path(__file__).resolve().parents[2]
    try:
        commit = subprocess.run(
            ["git", "-C", str(root), "rev-parse", "HEAD"],
            capture_output=True, text=True, check=True, timeout=5,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        commit = "unknown"
    return {"cloudsig": __version__, "git": commit}

"""Shared fixtures: the repository root, the default feature parameters, small clouds, and one
run of the small workflow configuration that several test modules read."""

from __future__ import annotations

import contextlib
import fcntl
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SMALL_CONFIG = "tests/configs/small.yaml"


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def default_config() -> dict:
    return yaml.safe_load((ROOT / "config.yaml").read_text(encoding="utf-8"))


@pytest.fixture()
def feature_params(default_config) -> dict:
    """Feature parameters of config.yaml with fewer bins (fast, same code paths)."""
    from cloudsig.features.extraction import feature_params as sections

    params = sections(default_config)
    for entry in params["descriptors"].values():
        entry["bins"] = 32
    return params


@pytest.fixture(scope="session")
def chair_points() -> np.ndarray:
    from cloudsig.data.generator import generate_object
    from cloudsig.data.sampling import sample_surface

    return sample_surface(generate_object("chair", 7), 2000, np.random.default_rng(7))


def session_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The temporary folder of the whole test session: under pytest-xdist (``make test`` runs
    the suite on several workers), the parent of the workers' own folders, which they share."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base


@contextlib.contextmanager
def exclusive(lock_path: Path) -> Iterator[None]:
    """Hold an exclusive lock on ``lock_path`` (created if missing) for the ``with`` block."""
    with open(lock_path, "a", encoding="utf-8") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


@pytest.fixture(scope="session")
def small_workflow_run(tmp_path_factory) -> Path:
    """``snakemake -j2`` (every default target) on the small configuration in a copy of the
    workflow, run once per test session, whatever the number of workers: the first worker to
    need it runs it while the others wait on a lock. Its log is ``first_run.log``.

    Read it only: a test that changes files or re-runs Snakemake works on a copy
    (``workflow_copy.clone_run``).
    """
    from workflow_copy import copy_workflow

    shared = session_folder(tmp_path_factory)
    target, failure = shared / "small_run" / "run", shared / "small_run.failed"
    with exclusive(shared / "small_run.lock"):
        if failure.exists():
            raise AssertionError(failure.read_text(encoding="utf-8"))
        if (target / "first_run.log").exists():
            return target
        copy_workflow(target)
        command = [sys.executable, "-m", "snakemake", "-j2", "--configfile", SMALL_CONFIG]
        result = subprocess.run(command, cwd=target, capture_output=True, text=True, timeout=1500, check=False)
        if result.returncode != 0:
            message = f"the small workflow run failed:\n{result.stdout[-4000:]}\n{result.stderr[-4000:]}"
            failure.write_text(message, encoding="utf-8")
            raise AssertionError(message)
        (target / "first_run.log").write_text(result.stdout + result.stderr, encoding="utf-8")
    return target

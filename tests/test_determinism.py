"""Determinism: a fixed seed gives byte-identical matrices whatever ``-j``.

Four runs of the small configuration in temporary copies of the repository:

* ``j2``: ``snakemake -j2`` of every default target (the session's ``small_workflow_run``);
* ``j1``: ``-j1`` up to both feature matrices and the learning summary, with an overlay that
  restates the default seed (keeping it);
* ``seed7``: ``-j2`` up to the matrices with the overlay ``seed: 7``;
* ``batch1``: ``-j2`` up to the matrices with one object a job (``execution.objects_per_job: 1``).

``j1`` and ``j2`` give byte-identical Parquet (and ARFF) matrices and identical learning
summaries except the timing columns (:data:`cloudsig.learning.study.TIMING_COLUMNS`); ``seed7`` gives
different matrices; ``batch1`` gives byte-identical matrices to ``j2``'s default batches.
"""

from __future__ import annotations

import io
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml
from workflow_copy import copy_workflow

from cloudsig.learning.study import TIMING_COLUMNS

pytestmark = pytest.mark.slow

SMALL = "tests/configs/small.yaml"
VECTORS = ("fourier_polynomial", "gaussian_sinusoid_polynomial")
MATRICES = [f"results/matrices/{v}.{ext}" for v in VECTORS for ext in ("parquet", "arff")]
SUMMARY = "results/learning/summary.csv"


def run_copy(repo_root: Path, target: Path, jobs: int, targets: list[str], overlay: str | None = None) -> Path:
    target.mkdir(parents=True)
    copy_workflow(target)
    configs = [SMALL]
    if overlay is not None:
        (target / "tests/configs/overlay.yaml").write_text(overlay)
        configs.append("tests/configs/overlay.yaml")
    command = [sys.executable, "-m", "snakemake", f"-j{jobs}", *targets, "--configfile", *configs]
    result = subprocess.run(command, cwd=target, capture_output=True, text=True, timeout=1500)
    assert result.returncode == 0, f"{' '.join(command)} failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}"
    return target


@pytest.fixture(scope="module")
def runs(repo_root, tmp_path_factory, small_workflow_run) -> dict[str, Path]:
    base = tmp_path_factory.mktemp("determinism")
    default_seed = yaml.safe_load((repo_root / "config.yaml").read_text())["seed"]
    return {
        "j2": small_workflow_run,
        "j1": run_copy(repo_root, base / "j1", 1, [*MATRICES, SUMMARY], overlay=f"seed: {default_seed}\n"),
        "seed7": run_copy(repo_root, base / "seed7", 2, MATRICES, overlay="seed: 7\n"),
        "batch1": run_copy(repo_root, base / "batch1", 2, MATRICES, overlay="execution: {objects_per_job: 1}\n"),
    }


@pytest.mark.parametrize("path", MATRICES)
def test_matrices_are_byte_identical_for_j1_and_j2(runs, path):
    assert (runs["j1"] / path).read_bytes() == (runs["j2"] / path).read_bytes()


@pytest.mark.parametrize("path", MATRICES)
def test_matrices_are_byte_identical_for_any_batch_size(runs, path):
    """One object a job (24 jobs per stage) against the default batches (2 per stage)."""
    assert (runs["batch1"] / path).read_bytes() == (runs["j2"] / path).read_bytes()


def test_learning_summary_is_identical_except_timings(runs):
    j1, j2 = (pd.read_csv(runs[name] / SUMMARY) for name in ("j1", "j2"))
    assert list(j1.columns) == list(j2.columns) and set(TIMING_COLUMNS) <= set(j1.columns)
    kept = [c for c in j1.columns if c not in TIMING_COLUMNS]
    pd.testing.assert_frame_equal(j1[kept], j2[kept], check_exact=True)
    # and as text, so no rounding in the comparison hides a difference
    text = [j[kept].to_csv(index=False) for j in (j1, j2)]
    raw = [pd.read_csv(runs[n] / SUMMARY, dtype=str)[kept].to_csv(index=False) for n in ("j1", "j2")]
    assert text[0] == text[1] and raw[0] == raw[1]


def test_seed_change_changes_the_matrices(runs):
    for vector in VECTORS:
        path = f"results/matrices/{vector}.parquet"
        assert (runs["seed7"] / path).read_bytes() != (runs["j2"] / path).read_bytes()
        seed7 = pd.read_parquet(io.BytesIO((runs["seed7"] / path).read_bytes()))
        default = pd.read_parquet(runs["j2"] / path)
        assert list(seed7.columns) == list(default.columns)
        assert list(seed7["object_id"]) == list(default["object_id"])  # same objects ...
        numeric = [c for c in default.columns if c.startswith(("D1.", "A1.", "V2.", "poly."))]
        assert not seed7[numeric].equals(default[numeric])  # ... different features

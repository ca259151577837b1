"""Faults on purpose: a full disk while a result is written, and a second run on a locked folder.

(A truncated or hand-edited cache entry: tests/test_features.py; a model file from another
release: tests/test_predict.py; corrupted inputs: tests/test_fuzz.py and tests/test_robustness.py.)
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from workflow_copy import copy_workflow

from cloudsig.errors import CloudsigError

SMALL = "tests/configs/small.yaml"


@contextlib.contextmanager
def small_tmpfs(folder: Path, size: str = "64k"):
    """``folder`` as a tmpfs of ``size`` (root only); skips the test where it cannot be mounted."""
    folder.mkdir(parents=True, exist_ok=True)
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(folder)],
                             capture_output=True, text=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.strip()}")
    try:
        yield folder
    finally:
        subprocess.run(["umount", "-l", str(folder)], check=False)


def _matrix(rows: int = 300, columns: int = 263) -> pd.DataFrame:
    rng = np.random.default_rng(0)
    frame = pd.DataFrame(rng.normal(size=(rows, columns)), columns=[f"a{i}" for i in range(columns)])
    frame.insert(0, "object_id", [f"o{i}" for i in range(rows)])
    return frame


def test_a_full_disk_while_writing_a_matrix_or_a_model_leaves_nothing(tmp_path):
    from sklearn.ensemble import RandomForestClassifier

    from cloudsig.features.matrices import write_parquet
    from cloudsig.recognizer.persistence import save_model

    with small_tmpfs(tmp_path / "results") as results:
        target = results / "matrices" / "fourier_polynomial.parquet"
        with pytest.raises(CloudsigError, match=f"{target}: no space left on the device while writing it"):
            write_parquet(_matrix(), target, {"stage": "matrix"})
        model = RandomForestClassifier(n_estimators=30, random_state=0).fit(
            np.random.default_rng(1).normal(size=(200, 20)), np.arange(200) % 5)
        with pytest.raises(CloudsigError, match="nothing was written"):
            save_model(results / "models" / "fp.skops", model, {"vector": "fourier_polynomial"})
        assert sorted(p.name for p in results.rglob("*") if p.is_file()) == []  # no partial, no temp file


@pytest.mark.slow
def test_a_full_disk_in_the_matrix_rule_is_one_line_and_no_matrix(tmp_path):
    workdir = copy_workflow(tmp_path / "run")
    target = "results/matrices/gaussian_sinusoid_polynomial.parquet"
    command = [sys.executable, "-m", "snakemake", target, "-j2", "--configfile", SMALL]  # targets first:
    upstream = subprocess.run(command + ["--omit-from", "matrix"], cwd=workdir,  # the options take lists
                              capture_output=True, text=True, timeout=600)
    assert upstream.returncode == 0, upstream.stderr[-3000:]
    with small_tmpfs(workdir / "results" / "matrices", size="16k"):
        run = subprocess.run(command, cwd=workdir, capture_output=True, text=True, timeout=600)
        out = run.stdout + run.stderr
        assert run.returncode != 0
        assert "cloudsig error in rule matrix: " in out and "no space left on the device" in out, out[-3000:]
        assert not (workdir / target).exists()
        assert not [p for p in (workdir / "results/matrices").iterdir() if p.name.endswith(".tmp")]


@pytest.mark.slow
def test_a_second_run_on_a_running_folder_is_refused_by_the_lock(tmp_path):
    """Snakemake locks the working folder: a second run that has work to do stops at once and
    says the folder is locked; the first run goes on undisturbed. (A second run with nothing to
    do just says so.)"""
    workdir = copy_workflow(tmp_path / "run")
    options = ["-j1", "--configfile", SMALL]
    first = subprocess.Popen([sys.executable, "-m", "snakemake", "results/learning/summary.csv", *options],
                             cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline = time.monotonic() + 300  # safety limits, not timings: a loaded machine plans slowly
        locks = workdir / ".snakemake" / "locks"
        while not (locks.is_dir() and any(locks.iterdir())):
            assert first.poll() is None and time.monotonic() < deadline, "the first run never took its lock"
            time.sleep(0.2)
        second = subprocess.run([sys.executable, "-m", "snakemake", "results/learning/summary.csv", *options],
                                cwd=workdir, capture_output=True, text=True, timeout=300)
        assert second.returncode != 0
        # Refused either by the lock or, when the first run's jobs are already running, by their
        # outputs being marked incomplete (Snakemake checks those before it locks): both stop
        # the second run before it executes anything.
        said = second.stdout + second.stderr
        assert "Directory cannot be locked" in said or "IncompleteFilesException" in said, said[-2000:]
        assert first.poll() is None
    finally:
        first.terminate()
        first.wait(120)

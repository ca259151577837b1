"""The small end-to-end configuration on a real (one-node, localhost) SLURM cluster.

Runs ``tests/configs/small.yaml`` twice in temporary copies of the repository: once locally
(``--workflow-profile profiles/default``) and once through ``--workflow-profile profiles/slurm`` (per-object jobs
grouped), and checks that both give the same feature matrices and learning summary (timing
columns aside) and that the work really went through SLURM.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

pytestmark = [pytest.mark.cluster, pytest.mark.slow]

SMALL = "tests/configs/small.yaml"
VECTORS = ("fourier_polynomial", "gaussian_sinusoid_polynomial")
TIMING_COLUMNS = ("build_time_s", "cv_time_s")
#: What the comparison needs (the figures, impact analyses and models are left out: each SLURM
#: job starts its own Snakemake, so every extra job costs seconds of start-up on a 2-core box).
TARGETS = [
    "results/learning/summary.csv",
    *(f"results/matrices/{v}.{ext}" for v in VECTORS for ext in ("parquet", "arff")),
]


def _copy_repo(repo_root: Path, target: Path) -> Path:
    target.mkdir(parents=True, exist_ok=True)
    for name in ("Snakefile", "config.yaml", "workflow", "envs", "profiles", "tests/configs"):
        source = repo_root / name
        destination = target / name
        destination.parent.mkdir(parents=True, exist_ok=True)
        (shutil.copytree if source.is_dir() else shutil.copy)(source, destination)
    return target


def _snakemake(workdir: Path, args: list[str], env: dict[str, str], timeout: int) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "snakemake", *args, "--configfile", SMALL]
    result = subprocess.run(command, cwd=workdir, capture_output=True, text=True, timeout=timeout, env=env)
    if result.returncode != 0:
        raise AssertionError(f"{' '.join(command)} failed:\n{result.stdout[-5000:]}\n{result.stderr[-5000:]}")
    return result


@pytest.fixture(scope="module")
def runs(slurm_cluster, repo_root, tmp_path_factory):
    base = tmp_path_factory.mktemp("cluster")
    local = _copy_repo(repo_root, base / "local")
    slurm = _copy_repo(repo_root, base / "slurm")
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}:{os.environ.get('PATH', '')}"}
    _snakemake(local, ["--workflow-profile", "profiles/default", *TARGETS], env, timeout=900)
    slurm_env = {**env, "SLURM_CONF": slurm_cluster["SLURM_CONF"],
                 "PATH": f"{slurm_cluster['bin']}:{env['PATH']}"}
    result = _snakemake(
        slurm,
        [
            "--workflow-profile", "profiles/slurm",
            # the test cluster: partition "debug", no accounting database (job status from
            # squeue, which MinJobAge=600 keeps answering), quick status checks
            "--default-resources", "slurm_partition=debug", "mem_mb=1000", "runtime=30",
            "--slurm-status-command", "squeue",
            "--slurm-init-seconds-before-status-checks", "2",
            "--latency-wait", "10",
            *TARGETS,
        ],
        slurm_env,
        timeout=1500,
    )
    return {"local": local, "slurm": slurm, "log": result.stdout + result.stderr, "env": slurm_env}


def test_jobs_ran_through_slurm_grouped(runs):
    log = runs["log"]
    submitted = log.count("has been submitted with SLURM jobid")
    assert submitted > 0, log[-3000:]
    # the per-object jobs (cloud + features of the 24 objects' 2 batches) went as one SLURM job
    assert "group_per_object" in log
    total = int(re.search(r"^total\s+(\d+)$", log, re.M).group(1))
    per_object = sum(int(n) for n in re.findall(r"^(?:cloud|features)_b_\w+\s+(\d+)$", log, re.M))
    assert per_object == 4, per_object
    assert submitted <= total - per_object + 1, f"{submitted} SLURM jobs for {total} jobs"


@pytest.mark.parametrize("vector", VECTORS)
def test_matrices_equal_local_run(runs, vector):
    local = pd.read_parquet(runs["local"] / f"results/matrices/{vector}.parquet")
    slurm = pd.read_parquet(runs["slurm"] / f"results/matrices/{vector}.parquet")
    pd.testing.assert_frame_equal(local, slurm)
    assert (runs["local"] / f"results/matrices/{vector}.arff").read_bytes() == \
        (runs["slurm"] / f"results/matrices/{vector}.arff").read_bytes()


def test_learning_summary_equals_local_run(runs):
    local = pd.read_csv(runs["local"] / "results/learning/summary.csv")
    slurm = pd.read_csv(runs["slurm"] / "results/learning/summary.csv")
    drop = [c for c in TIMING_COLUMNS if c in local.columns]
    models = yaml.safe_load((runs["local"] / SMALL).read_text())["learning"]["models"]
    assert len(local) == len(VECTORS) * len(models)
    pd.testing.assert_frame_equal(local.drop(columns=drop), slurm.drop(columns=drop))


def test_every_target_built_and_nothing_left(runs):
    result = _snakemake(runs["slurm"], ["-n", "--workflow-profile", "profiles/slurm", *TARGETS], runs["env"], timeout=300)
    assert "Nothing to be done" in result.stdout + result.stderr

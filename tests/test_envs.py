"""The jobs' conda environment file (envs/cloudsig.yaml): what it pins, and a plain venv built
from its pip list (conda and mamba cannot be installed on the reference machine, README) that
runs a job's code with cloudsig taken from the repository, as the jobs' glue takes it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

#: What only the `snakemake` process or the tests need, never a job.
NOT_FOR_JOBS = {"snakemake-executor-plugin-slurm", "snakemake-executor-plugin-slurm-jobstep", "pytest",
                "pytest-xdist", "execnet"}


def _name(requirement: str) -> str:
    return requirement.split(";")[0].split("==")[0].strip().lower()


def env_pip_list(repo_root: Path) -> list[str]:
    env = yaml.safe_load((repo_root / "envs/cloudsig.yaml").read_text())
    (pip,) = [d["pip"] for d in env["dependencies"] if isinstance(d, dict)]
    return pip


def test_the_env_pins_what_requirements_pins_for_the_jobs_and_installs_no_path(repo_root):
    pins = [line.strip() for line in (repo_root / "requirements.txt").read_text().splitlines()
            if line.strip() and not line.startswith("#")]
    expected = [p for p in pins if _name(p) not in NOT_FOR_JOBS]
    pip = env_pip_list(repo_root)
    assert sorted(pip) == sorted(expected)
    assert not [p for p in pip if p.startswith(("-", ".")) or "/" in p]


@pytest.mark.slow
def test_a_venv_built_from_the_env_file_runs_a_jobs_code(repo_root, tmp_path):
    venv = tmp_path / "env"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=300)
    python = venv / "bin" / "python"
    install = subprocess.run([str(python), "-m", "pip", "install", "-q", "--disable-pip-version-check",
                              *env_pip_list(repo_root)], capture_output=True, text=True, timeout=1500)
    if install.returncode != 0 and "No matching distribution" in install.stderr + install.stdout:
        pytest.skip(f"the package index is not reachable: {install.stderr[-500:]}")
    assert install.returncode == 0, install.stderr[-3000:]
    job = (
        "import sys; sys.path.insert(0, 'workflow/scripts'); import _glue\n"
        "import cloudsig, numpy as np\n"
        "from cloudsig.features.extraction import extract_features\n"
        "from cloudsig.config import packaged_defaults\n"
        "import cloudsig.learning.study, cloudsig.figures.reports, cloudsig.data.scan, snakemake.script\n"
        "from cloudsig.features.extraction import feature_params\n"
        "points = np.random.default_rng(0).normal(size=(3000, 3))\n"
        "doc = extract_features(points, feature_params(packaged_defaults()), 1)\n"
        "print(cloudsig.__file__, len(doc['descriptors']))\n"
    )
    result = subprocess.run([str(python), "-c", job], cwd=repo_root, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    where, n_descriptors = result.stdout.split()
    assert Path(where).resolve().is_relative_to((repo_root / "src").resolve()) and n_descriptors == "10"

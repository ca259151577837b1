"""Copy the workflow into a temporary folder, for tests that run Snakemake in isolation."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: What a copy of the workflow needs: the Snakefile, the default config, the rules and scripts
#: and the conda environment the rules name (plus, usually, the test configurations).
WORKFLOW_FILES = ("Snakefile", "config.yaml", "workflow", "envs")


def copy_workflow(target: Path, with_tests: bool = True) -> Path:
    """Copy the workflow (and ``tests/``) into ``target`` for a run in isolation."""
    import shutil

    target.mkdir(parents=True, exist_ok=True)
    for name in WORKFLOW_FILES + (("tests",) if with_tests else ()):
        source = ROOT / name
        (shutil.copytree if source.is_dir() else shutil.copy)(source, target / name)
    return target

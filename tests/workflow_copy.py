"""Copy the workflow into a temporary folder, for tests that run Snakemake in isolation, and
copy a finished run for tests that change it."""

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


def clone_run(source: Path, target: Path) -> Path:
    """A copy of a workflow run, Snakemake's metadata included, with the files' times kept
    (``copy2``), so Snakemake sees the copy as up to date exactly where the source was."""
    import shutil

    shutil.copytree(source, target, symlinks=True)
    return target

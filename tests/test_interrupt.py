"""Interrupted and resumed runs.

The small configuration is run in temporary copies of the repository. One copy runs the cloud
stage once; it is cloned (with ``.snakemake/``, mtimes preserved) into an uninterrupted
reference and into two runs that are killed part-way through the feature stage, once by
SIGINT (Ctrl-C: the whole process group) and once by SIGKILL of the process group. Then
``snakemake -j2 --rerun-incomplete`` finishes each (after SIGKILL, which leaves Snakemake's
directory lock behind, preceded by Snakemake's ``--unlock``), and the feature matrices must be
byte-identical to the reference's, while the feature JSONs that had finished before the kill
keep their mtimes (they are not recomputed).
"""

from __future__ import annotations

import base64
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from workflow_copy import clone_run, copy_workflow

pytestmark = pytest.mark.slow

SMALL = "tests/configs/small.yaml"
MATRICES = [
    "results/matrices/fourier_polynomial.parquet",
    "results/matrices/gaussian_sinusoid_polynomial.parquet",
]
N_OBJECTS = 24  # 6 classes x 4 objects in tests/configs/small.yaml
#: Small batches (about 2 objects a job), so some feature jobs finish before the kill.
OVERLAY = "tests/configs/interrupt.yaml"
CONFIGS = (SMALL, OVERLAY)


def snakemake(workdir: Path, *args: str, timeout: int = 900) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "snakemake", "-j2", *args, "--configfile", *CONFIGS]
    result = subprocess.run(command, cwd=workdir, capture_output=True, text=True, timeout=timeout)
    assert result.returncode == 0, f"snakemake {' '.join(args)} failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}"
    return result


def incomplete_outputs(workdir: Path) -> set[str]:
    """Outputs Snakemake has marked incomplete (its markers are base64-encoded output paths)."""
    folder = workdir / ".snakemake/incomplete"
    found = set()
    for path in folder.rglob("*") if folder.exists() else []:
        if path.is_file() and path.name != "migration_underway":
            parts = [p.lstrip("@") for p in path.relative_to(folder).parts]
            try:
                found.add(base64.urlsafe_b64decode("".join(parts)).decode())
            except ValueError:
                continue
    return found


def feature_jsons(workdir: Path) -> dict[str, int]:
    return {p.name: p.stat().st_mtime_ns for p in sorted((workdir / "results/features").glob("*.json"))}


def batches_of(workdir: Path) -> list[set[str]]:
    """The feature batches, as sets of JSON file names."""
    from cloudsig.batches import batch_objects

    ids = [p.stem for p in (workdir / "results/clouds").glob("*.ply")]
    return [{f"{o}.json" for o in batch.objects} for batch in batch_objects(ids, 2)]


@pytest.fixture(scope="module")
def clouds(repo_root, tmp_path_factory) -> Path:
    """A copy of the repository whose cloud stage is done (the features stage not started)."""
    target = tmp_path_factory.mktemp("interrupt") / "clouds"
    target.mkdir()
    copy_workflow(target)
    (target / OVERLAY).write_text("execution: {objects_per_job: 2}\n")
    cloud_rules = [rule for rule in snakemake(target, "--list-rules").stdout.split() if rule.startswith("cloud_")]
    snakemake(target, *MATRICES, "--until", *cloud_rules)
    assert len(list((target / "results/clouds").glob("*.ply"))) == N_OBJECTS
    assert not (target / "results/features").exists()
    return target


def clone(source: Path, name: str) -> Path:
    return clone_run(source, source.parent / name)


@pytest.fixture(scope="module")
def reference(clouds) -> Path:
    workdir = clone(clouds, "reference")
    snakemake(workdir, *MATRICES)
    return workdir


def _default_sigint() -> None:
    """Give the run Ctrl-C's default disposition: a shell starts background commands with SIGINT
    ignored, and Python keeps an inherited SIG_IGN, so under ``nohup cmd &`` Snakemake would
    never see the SIGINT the test sends."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interrupt_during_features(workdir: Path, sig: int, after: int = 8) -> subprocess.Popen:
    """Start the run up to the matrices; send ``sig`` to its process group once ``after`` feature
    JSONs exist (part-way through the feature jobs, a dozen batches of about 2 objects)."""
    log = open(workdir / "interrupted.log", "w")
    command = [sys.executable, "-m", "snakemake", "-j2", *MATRICES, "--configfile", *CONFIGS]
    process = subprocess.Popen(command, cwd=workdir, stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                               preexec_fn=_default_sigint)
    deadline = time.monotonic() + 600
    features = workdir / "results/features"
    while time.monotonic() < deadline:
        if process.poll() is not None:
            pytest.fail(f"run ended before it could be interrupted:\n{(workdir / 'interrupted.log').read_text()[-3000:]}")
        if features.exists() and len(list(features.glob("*.json"))) >= after:
            break
        time.sleep(0.1)
    else:
        pytest.fail("feature stage did not start in time")
    os.killpg(process.pid, sig)
    try:
        process.wait(timeout=120)
    finally:
        if process.poll() is None:  # pragma: no cover - only when snakemake hangs on SIGINT
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
        log.close()
    if sig == signal.SIGKILL:  # orphaned grandchildren would still be in the group: wait for them
        for _ in range(100):
            try:
                os.killpg(process.pid, 0)
            except ProcessLookupError:
                break
            time.sleep(0.1)
    return process


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL], ids=["SIGINT", "SIGKILL"])
def test_interrupted_run_resumes_to_identical_matrices(clouds, reference, sig):
    workdir = clone(clouds, f"killed_{signal.Signals(sig).name}")
    process = interrupt_during_features(workdir, sig)
    assert process.returncode != 0
    present = feature_jsons(workdir)
    incomplete = incomplete_outputs(workdir)
    finished = {name: mtime for name, mtime in present.items() if f"results/features/{name}" not in incomplete}
    assert 0 < len(finished) < N_OBJECTS, (len(present), sorted(incomplete))
    for name in present:  # atomic outputs: whatever exists is a whole JSON document
        json.loads((workdir / "results/features" / name).read_text())
    assert not any((workdir / path).exists() for path in MATRICES)

    if sig == signal.SIGKILL:
        # A killed Snakemake cannot release its lock on the working directory: the next run
        # refuses to start and says so; `--unlock` (Snakemake's documented recovery) releases it.
        locked = subprocess.run(
            [sys.executable, "-m", "snakemake", "-j2", *MATRICES, "--rerun-incomplete", "--configfile", *CONFIGS],
            cwd=workdir, capture_output=True, text=True, timeout=300,
        )
        assert locked.returncode != 0 and "--unlock" in locked.stdout + locked.stderr
        snakemake(workdir, *MATRICES, "--unlock")
    result = snakemake(workdir, *MATRICES, "--rerun-incomplete")
    after = feature_jsons(workdir)
    assert len(after) == N_OBJECTS
    recomputed = sorted(name for name, mtime in finished.items() if after[name] != mtime)
    assert recomputed == [], f"finished before the kill but recomputed: {recomputed}"
    # only the batches with an unfinished object ran again
    stats = re.findall(r"^features_b_\w+\s+(\d+)$", result.stdout + result.stderr, flags=re.M)
    unfinished = {name for name in after if name not in finished}
    assert 0 < len(stats) < len(batches_of(workdir)), stats
    assert len(stats) == sum(1 for batch in batches_of(workdir) if batch & unfinished), stats
    for path in MATRICES:
        assert (workdir / path).read_bytes() == (reference / path).read_bytes(), path
    assert incomplete_outputs(workdir) == set()
    if sig == signal.SIGINT:  # every job could clean up: no temporary file is left behind
        assert [p for p in (workdir / "results").rglob("*.tmp")] == []

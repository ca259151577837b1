"""The workflow benchmark: per-stage wall time, CPU time and peak memory of a finished
``snakemake`` run (its ``benchmark:`` files under ``<results>/benchmarks/rules``, the timings
the jobs record themselves, the Snakemake log) and where the run's core time went
(:func:`workflow_summary`; ``tools/bench-workflow.py``). Every function is given the folders
it reads.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

# the Snakemake log's lines: a time stamp, a job's rule and id, a job done
_STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
_RULE = re.compile(r"^(?:local)?(?:rule|checkpoint) (\w+):$")
_JOBID = re.compile(r"^\s+jobid: (\d+)$")
_FINISHED = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)")
_FINISHED_OLD = re.compile(r"^Finished job (\d+)\.$")


def parse_snakemake_log(path: str | Path) -> dict[str, Any]:
    """Job start/finish times (1 s resolution) from a Snakemake log (``.snakemake/log/*.log``)."""
    stamp: datetime | None = None
    first: datetime | None = None
    last: datetime | None = None
    pending_rule: str | None = None
    jobs: dict[int, dict[str, Any]] = {}
    for line in Path(path).read_text(encoding="utf-8", errors="replace").splitlines():
        m = _STAMP.match(line)
        if m:
            stamp = datetime.strptime(m.group(1), "%a %b %d %H:%M:%S %Y")
            first = first or stamp
            last = stamp
            continue
        m = _RULE.match(line)
        if m:
            pending_rule = m.group(1)
            continue
        m = _JOBID.match(line)
        if m and pending_rule is not None and stamp is not None:
            jobs.setdefault(int(m.group(1)), {"rule": pending_rule, "start": stamp})
            pending_rule = None
            continue
        m = _FINISHED.match(line) or _FINISHED_OLD.match(line)
        if m and stamp is not None:
            job = jobs.setdefault(int(m.group(1)), {"rule": m.groupdict().get("rule") or "?", "start": stamp})
            job["end"] = stamp
    done = {k: v for k, v in jobs.items() if "end" in v}
    elapsed = (last - first).total_seconds() if first and last else None
    return {
        "elapsed_s": elapsed,
        "jobs": done,
        "job_seconds": sum((v["end"] - v["start"]).total_seconds() for v in done.values()),
    }


def _rule_of(tsv: Path, root: Path) -> str:
    rel = tsv.relative_to(root)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def read_rule_benchmarks(results: str | Path) -> list[dict[str, Any]]:
    """One row per benchmark file under ``<results>/benchmarks/rules``: rule, job, s, cpu_time, max_rss."""
    import pandas as pd

    root = Path(results) / "benchmarks" / "rules"
    rows = []
    for tsv in sorted(root.rglob("*.tsv")):
        try:
            frame = pd.read_csv(tsv, sep="\t", na_values=["NA", "-"])
        except (OSError, ValueError):
            continue
        if frame.empty:
            continue
        row = frame.mean(numeric_only=True)
        rows.append({
            "rule": _rule_of(tsv, root),
            "job": str(tsv.relative_to(root).with_suffix("")),
            "wall_s": float(row.get("s", np.nan)),
            "cpu_s": float(row.get("cpu_time", np.nan)),
            "max_rss_mb": float(row.get("max_rss", np.nan)),
            "mean_load": float(row.get("mean_load", np.nan)),
            "mtime": tsv.stat().st_mtime,
        })
    return rows


def recorded_compute(results: str | Path) -> dict[str, dict[str, float]]:
    """Computing time the jobs recorded themselves, per rule and job.

    ``features``: the timings in each feature JSON (only descriptors computed, not cache hits);
    ``model_run``: build + cross-validation time in each metrics JSON.
    """
    results = Path(results)
    out: dict[str, dict[str, float]] = {"features": {}, "model_run": {}}
    for path in sorted((results / "features").glob("*.json")):
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        features = doc.get("features")
        if not features:
            continue
        seconds = sum(features.get("timings_s", {}).values())
        for entry in features.get("descriptors", {}).values():
            if entry.get("computed", True):
                seconds += sum(entry.get("timings_s", {}).values())
        out["features"][f"features/{path.stem}"] = seconds
    for path in sorted((results / "learning" / "runs").glob("*/*.json")):
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        seconds = float(doc.get("build_time_s", 0.0)) + float(doc.get("cv_time_s", 0.0))
        out["model_run"][f"model_run/{path.parent.name}.{path.stem}"] = seconds
    return out


def per_batch(per_object: Mapping[str, float], batch_jobs: Sequence[str]) -> dict[str, float]:
    """Per-object computing (``features/<object>``) summed into the batch jobs that computed it
    (``features/b_<first object>``, :mod:`cloudsig.batches`): a batch holds the sorted objects
    from its first object up to the next batch's first."""
    from cloudsig.batches import batch_name

    folder = "features/"
    starts = {str(job)[len(folder):]: str(job) for job in batch_jobs}
    totals: dict[str, float] = {}
    current = None
    for key in sorted(per_object):
        object_id = key[len(folder):]
        current = starts.get(batch_name(object_id), current)
        if current is not None:
            totals[current] = totals.get(current, 0.0) + per_object[key]
    return totals


def null_job_seconds(n_jobs: int = 12, python: str | None = None) -> dict[str, float]:
    """Start-up cost of one ``script:`` job that does nothing but import what a per-object job imports.

    Runs a throw-away Snakemake workflow of ``n_jobs`` such jobs with ``-j1`` in a temp folder.
    Returns the median benchmark wall time of a job (``job_s``: Python start, Snakemake's script
    preamble, the imports) and the workflow elapsed time per job (``scheduled_s``: plus
    Snakemake's own bookkeeping between jobs).
    """
    import pandas as pd

    python = python or sys.executable
    with tempfile.TemporaryDirectory(prefix="cloudsig-nulljob-") as tmp:
        root = Path(tmp)
        (root / "Snakefile").write_text(
            f'rule all:\n    input: expand("out/{{i}}.txt", i=range({int(n_jobs)}))\n\n'
            'rule null:\n    output: "out/{i}.txt"\n    benchmark: "bench/{i}.tsv"\n'
            '    script: "null.py"\n',
            encoding="utf-8",
        )
        (root / "null.py").write_text(
            "import cloudsig.features.extraction, cloudsig.data.io, cloudsig.features.fitting  # what a per-object job imports\n"
            "open(snakemake.output[0], 'w').write('ok\\n')\n",
            encoding="utf-8",
        )
        started = time.perf_counter()
        proc = subprocess.run([python, "-m", "snakemake", "-j1", "-q"], cwd=root, capture_output=True,
                              text=True, timeout=600, check=False)
        elapsed = time.perf_counter() - started
        if proc.returncode != 0:
            raise RuntimeError(f"null-job workflow failed:\n{proc.stderr[-3000:]}")
        walls = [float(pd.read_csv(f, sep="\t")["s"].iloc[0]) for f in sorted((root / "bench").glob("*.tsv"))]
    return {"job_s": float(np.median(walls)), "scheduled_s": elapsed / n_jobs, "n_jobs": int(n_jobs)}


def workflow_summary(
    results: str | Path,
    log: str | Path | None = None,
    cores: int = 2,
    elapsed_s: float | None = None,
    null_job: Mapping[str, float] | None = None,
) -> dict[str, Any]:
    """Per-stage wall/CPU/memory of a finished run and where its core time went.

    Shares of the run's core time (``cores`` x elapsed): **computing** (what the jobs recorded
    themselves — feature and model timings — and, for rules that record nothing, their benchmark
    wall time less the start-up of one job: the median of wall minus recorded computing over
    this run's feature jobs, else the null job's), **job start-up** (the rest of the jobs' benchmark
    wall time: Python, Snakemake's script preamble, imports, reading and writing files) and
    **scheduling / idle** (core time in no job's benchmark: Snakemake's bookkeeping between
    jobs, waiting for dependencies, a core left idle). ``elapsed_s`` defaults to the log's first
    and last time stamps.
    """
    import pandas as pd

    jobs = pd.DataFrame(read_rule_benchmarks(results))
    if jobs.empty:
        raise FileNotFoundError(f"no benchmark files under {Path(results) / 'benchmarks' / 'rules'}")
    recorded = recorded_compute(results)
    recorded["features"] = per_batch(recorded["features"], jobs.loc[jobs["rule"] == "features", "job"])
    # Start-up of one job under this run's own conditions (load, file system): the median of
    # benchmark wall minus recorded computing over the per-object feature jobs (the shortest
    # jobs that record their computing); without those, the null job's.
    overhead = [row["wall_s"] - recorded["features"][row["job"]] for _, row in jobs.iterrows()
                if row["rule"] == "features" and row["job"] in recorded["features"]]
    if overhead:
        startup, startup_source = max(0.0, float(np.median(overhead))), "features jobs of this run"
    elif null_job:
        startup, startup_source = float(null_job["job_s"]), "null job"
    else:
        startup, startup_source = 0.0, "none"

    def compute_of(row: pd.Series) -> tuple[float, str]:
        table = recorded.get(row["rule"], {})
        if row["job"] in table:
            return min(table[row["job"]], row["wall_s"]), "recorded"
        return max(0.0, row["wall_s"] - startup), "estimated"

    computed = jobs.apply(compute_of, axis=1, result_type="expand")
    jobs["compute_s"], jobs["compute_source"] = computed[0], computed[1]
    stages = (
        jobs.groupby("rule", sort=False)
        .agg(jobs=("job", "size"), wall_s=("wall_s", "sum"), wall_mean_s=("wall_s", "mean"),
             wall_max_s=("wall_s", "max"), cpu_s=("cpu_s", "sum"), compute_s=("compute_s", "sum"),
             max_rss_mb=("max_rss_mb", "max"), mean_rss_mb=("max_rss_mb", "mean"),
             mean_load=("mean_load", "mean"),
             compute_source=("compute_source", lambda s: "/".join(sorted(set(s)))))
        .reset_index()
    )
    order = ["manifest", "contact_sheet", "cloud", "features", "matrix", "invariance_object", "invariance",
             "stacking_base_layer", "model_run",
             "learning_summary", "best_models", "attribute_selection", "impact_analysis", "final_model"]
    stages["_order"] = [order.index(r) if r in order else len(order) for r in stages["rule"]]
    stages = stages.sort_values(["_order", "rule"]).drop(columns="_order").reset_index(drop=True)

    parsed = parse_snakemake_log(log) if log else None
    if elapsed_s is None and parsed is not None:
        elapsed_s = parsed["elapsed_s"]
    job_wall = float(jobs["wall_s"].sum())
    compute = float(jobs["compute_s"].sum())
    summary: dict[str, Any] = {
        "results": str(results),
        "log": str(log) if log else None,
        "cores": int(cores),
        "n_jobs": int(len(jobs)),
        "job_wall_s": job_wall,
        "compute_s": compute,
        "compute_recorded_s": float(jobs.loc[jobs["compute_source"] == "recorded", "compute_s"].sum()),
        "cpu_s_sampled": float(jobs["cpu_s"].sum(skipna=True)),
        "null_job": dict(null_job) if null_job else None,
        "startup_per_job_s": startup,
        "startup_source": startup_source,
        "compute_share_of_job_wall": compute / job_wall if job_wall else None,
    }
    if parsed is not None:
        summary["log_job_s"] = parsed["job_seconds"]
        summary["log_jobs"] = len(parsed["jobs"])
    if elapsed_s:
        slots = cores * float(elapsed_s)
        summary.update({
            "elapsed_s": float(elapsed_s),
            "core_s": slots,
            "share_computing": compute / slots,
            "share_startup": (job_wall - compute) / slots,
            "share_scheduling_idle": max(0.0, slots - job_wall) / slots,
            "parallel_efficiency": job_wall / slots,
        })
    return {"stages": stages, "jobs": jobs, "summary": summary}


def latest_snakemake_log(workdir: str | Path) -> Path | None:
    """The newest ``.snakemake/log/*.snakemake.log`` of a working directory (None if none)."""
    logs = sorted(Path(workdir, ".snakemake", "log").glob("*.snakemake.log"), key=lambda p: p.stat().st_mtime)
    return logs[-1] if logs else None

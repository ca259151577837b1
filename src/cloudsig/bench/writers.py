"""Writing benchmark results: the workflow summary (CSV, JSON, figure) and its stage table as
Markdown, and a benchmark table as CSV."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from cloudsig.bench.common import TARGET_COMPUTE_SHARE, machine
from cloudsig.bench.plots import plot_workflow


def write_workflow_summary(result: Mapping[str, Any], out: Path) -> str:
    """Write ``workflow_stages.csv``, ``workflow_jobs.csv``, ``workflow_summary.json`` and the
    figure; return the stage table as Markdown."""
    out.mkdir(parents=True, exist_ok=True)
    stages, summary = result["stages"], result["summary"]
    stages.to_csv(out / "workflow_stages.csv", index=False, float_format="%.3f")
    result["jobs"].to_csv(out / "workflow_jobs.csv", index=False, float_format="%.3f")
    (out / "workflow_summary.json").write_text(json.dumps({**summary, "machine": machine()}, indent=1),
                                               encoding="utf-8")
    plot_workflow(result, out / "workflow_stages.png")
    return stage_table_markdown(result)


def stage_table_markdown(result: Mapping[str, Any]) -> str:
    stages, s = result["stages"], result["summary"]
    lines = ["| stage | jobs | wall s (sum) | wall s (mean / max) | CPU s (sum, sampled) | computing s | peak RSS MB |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for _, r in stages.iterrows():
        lines.append(f"| {r['rule']} | {r['jobs']} | {r['wall_s']:.1f} | {r['wall_mean_s']:.2f} / {r['wall_max_s']:.2f} "
                     f"| {r['cpu_s']:.1f} | {r['compute_s']:.1f} ({r['compute_source']}) | {r['max_rss_mb']:.0f} |")
    lines.append(f"| **all** | {s['n_jobs']} | {s['job_wall_s']:.1f} | | {s['cpu_s_sampled']:.1f} | {s['compute_s']:.1f} | |")
    if s.get("core_s"):
        lines.append("")
        lines.append(f"Start-up per job: {s['startup_per_job_s']:.2f} s ({s['startup_source']}"
                     + (f"; null job {s['null_job']['job_s']:.2f} s" if s.get("null_job") else "") + ").")
        lines.append(f"Elapsed {s['elapsed_s']:.0f} s on {s['cores']} cores = {s['core_s']:.0f} core-s: "
                     f"computing {s['share_computing']:.0%}, job start-up {s['share_startup']:.0%}, "
                     f"scheduling / idle {s['share_scheduling_idle']:.0%} "
                     f"(target: computing >= {TARGET_COMPUTE_SHARE:.0%}).")
    return "\n".join(lines)


def _save(frame, path: Path) -> None:
    frame.to_csv(path, index=False, float_format="%.5f")

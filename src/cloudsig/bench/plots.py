"""The benchmark figures: per-object step times, time and memory against points or population,
and the workflow's stages and time shares (matplotlib, Agg, imported on first use)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from cloudsig.bench.common import (
    STEP_GROUPS,
    TARGET_COMPUTE_SHARE,
    TARGET_PEAK_MB_1M,
    TARGET_SECONDS_1M,
    step_groups,
)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_objects(frame, path: Path) -> None:
    plt = _pyplot()
    groups = frame.apply(lambda r: step_groups(r.to_dict()), axis=1, result_type="expand")
    fig, ax = plt.subplots(figsize=(6.5, 3.2))
    bottom = np.zeros(len(frame))
    for name in STEP_GROUPS:
        ax.bar(frame["object"], groups[name], bottom=bottom, label=name)
        bottom += groups[name].to_numpy()
    ax.set_ylabel("seconds per object")
    ax.set_title(f"Feature extraction per object ({int(frame['n_points'].iloc[0])} points)")
    ax.tick_params(axis="x", rotation=30)
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def plot_scaling(rows, step_rows, x: str, path: Path, title: str, targets: bool) -> None:
    import pandas as pd

    plt = _pyplot()
    frame = pd.DataFrame(rows).sort_values(x)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.5, 3.6))
    a1.loglog(frame[x], frame["total_s"], "k-o", label="total")
    for name in STEP_GROUPS:
        col = frame[f"{name}_s"].clip(lower=1e-5)
        a1.loglog(frame[x], col, "-", marker=".", label=name)
    xs = frame[x].to_numpy(float)
    ref = frame["total_s"].iloc[-1] * xs / xs[-1]
    a1.loglog(xs, ref, ":", color="grey", label="linear")
    if targets:
        a1.axhline(TARGET_SECONDS_1M, color="r", lw=0.8, ls="--", label="target at 1e6")
    a1.set_xlabel(x.replace("_", " "))
    a1.set_ylabel("seconds")
    a1.legend(fontsize=7)
    a1.set_title(title, fontsize=9)
    a2.semilogx(frame[x], frame["peak_rss_mb"], "k-o", label="peak RSS (whole)")
    if step_rows:
        steps = pd.DataFrame(step_rows)
        steps = steps[steps["peak_rss_mb"].notna()] if "peak_rss_mb" in steps else steps
        kinds = steps["step"].where(~steps["step"].str.endswith(".distribution"), "distributions (max)")
        peaks = steps.assign(kind=kinds).groupby([x, "kind"])["peak_rss_mb"].max().unstack()
        for name in peaks.columns:
            a2.semilogx(peaks.index, peaks[name], "-", marker=".", label=name)
    if targets:
        a2.axhline(TARGET_PEAK_MB_1M, color="r", lw=0.8, ls="--", label="target at 1e6")
    a2.set_xlabel(x.replace("_", " "))
    a2.set_ylabel("peak resident memory (MB)")
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def plot_workflow(result: Mapping[str, Any], path: Path) -> None:
    plt = _pyplot()
    stages, summary = result["stages"], result["summary"]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), gridspec_kw={"width_ratios": [3, 3, 1.4]})
    y = np.arange(len(stages))
    axes[0].barh(y - 0.2, stages["wall_s"], 0.4, label="job wall (sum)")
    axes[0].barh(y + 0.2, stages["compute_s"], 0.4, label="computing (sum)")
    axes[0].set_yticks(y, [f"{r} ({n})" for r, n in zip(stages["rule"], stages["jobs"])], fontsize=7)
    axes[0].invert_yaxis()
    axes[0].set_xlabel("seconds")
    axes[0].legend(fontsize=7)
    axes[0].set_title("time per stage", fontsize=9)
    axes[1].barh(y, stages["max_rss_mb"], 0.6, color="tab:purple")
    axes[1].set_yticks(y, stages["rule"], fontsize=7)
    axes[1].invert_yaxis()
    axes[1].set_xlabel("peak RSS of a job (MB, sampled)")
    axes[1].set_title("memory per stage", fontsize=9)
    if summary.get("core_s"):
        shares = [summary["share_computing"], summary["share_startup"], summary["share_scheduling_idle"]]
        bottom = 0.0
        for share, label, color in zip(shares, ("computing", "job start-up", "scheduling / idle"),
                                        ("tab:green", "tab:orange", "tab:grey")):
            axes[2].bar([0], [share], bottom=bottom, color=color, label=f"{label} {share:.0%}")
            bottom += share
        axes[2].axhline(TARGET_COMPUTE_SHARE, color="r", ls="--", lw=0.8)
        axes[2].set_xticks([])
        axes[2].set_ylim(0, 1)
        axes[2].set_title(f"{summary['cores']} cores x {summary['elapsed_s']:.0f} s", fontsize=9)
        axes[2].legend(fontsize=6, loc="lower center", bbox_to_anchor=(0.5, -0.45))
    else:
        axes[2].axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)

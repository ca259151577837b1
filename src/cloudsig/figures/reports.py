"""The figures of the signature reports beyond the dissertation: coefficient stability (per
descriptor and fit family) and the population x bins ablation. Their tables are written by
:mod:`cloudsig.features.stability` and :mod:`cloudsig.learning.ablation`."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from cloudsig.features.stability import family_rank
from cloudsig.figures.style import pyplot, save_figure


def plot_stability(groups: Any, output: str, style: Mapping[str, Any] | None = None) -> None:
    """Noise share per descriptor, one bar per fit family (lower is more stable)."""
    plt = pyplot(style)
    descriptors = list(dict.fromkeys(groups["descriptor"]))
    families = sorted(set(groups["family"]), key=family_rank)
    width = 0.8 / max(len(families), 1)
    fig, ax = plt.subplots(figsize=(7.5, 3.6), constrained_layout=True)
    for k, family in enumerate(families):
        sub = groups[groups["family"] == family].set_index("descriptor")
        values = [float(sub.at[d, "noise_share"]) if d in sub.index else np.nan for d in descriptors]
        ax.bar(np.arange(len(descriptors)) + (k - (len(families) - 1) / 2) * width, values, width, label=family)
    ax.set_xticks(np.arange(len(descriptors)), descriptors)
    ax.set_ylabel("median noise share (re-sampling / total variance)")
    ax.set_ylim(0, 1)
    ax.legend(title="fit family", fontsize="small", ncols=min(len(families), 5))
    ax.set_title("Coefficient stability: the share of each attribute's variance that is re-sampling noise")
    save_figure(fig, [output], style)


def plot_ablation(frame: Any, output: str, style: Mapping[str, Any] | None = None) -> None:
    """Accuracy against the population, one line per bin count, one panel per vector; and the
    feature-stage cost per object."""
    plt = pyplot(style)
    vectors = list(dict.fromkeys(frame["vector"]))
    fig, axes = plt.subplots(1, len(vectors) + 1, figsize=(3.6 * (len(vectors) + 1), 3.4),
                             constrained_layout=True, squeeze=False)
    for ax, vector in zip(axes[0], vectors):
        sub = frame[frame["vector"] == vector]
        for bins, line in sub.groupby("bins"):
            line = line.sort_values("sampling_rate")
            ax.plot(line["sampling_rate"], line["accuracy"], marker="o", label=f"{bins} bins")
        ax.set_xscale("log")
        ax.set_xlabel("population (tuples per point)")
        ax.set_ylabel(f"accuracy ({sub['model'].iloc[0]})")
        ax.set_title(vector.replace("_", " "), fontsize="medium")
        ax.legend(fontsize="small")
    cost_ax = axes[0][-1]
    cost = frame.drop_duplicates(["sampling_rate", "bins"])
    for bins, line in cost.groupby("bins"):
        line = line.sort_values("sampling_rate")
        cost_ax.plot(line["sampling_rate"], line["feature_seconds_per_object"], marker="s", label=f"{bins} bins")
    cost_ax.set_xscale("log")
    cost_ax.set_xlabel("population (tuples per point)")
    cost_ax.set_ylabel("feature stage, s per object (1 core)")
    cost_ax.set_title("cost", fontsize="medium")
    cost_ax.legend(fontsize="small")
    fig.suptitle("Population and bins of the shape distributions")
    save_figure(fig, [output], style)

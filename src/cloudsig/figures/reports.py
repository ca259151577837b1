"""The figures of the signature reports beyond the dissertation: coefficient stability (per
descriptor and fit family) and the population x bins ablation. Their tables are written by
:mod:`cloudsig.features.stability` and :mod:`cloudsig.learning.analyses.ablation`."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from cloudsig.features.stability import family_rank
from cloudsig.learning.analyses.ablation import setting_name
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
    """Accuracy against the population, one line per bin count, one panel per vector, each
    point with its 95 % interval from the cross-validation folds (where the table has one), the
    reference setting ringed and the one-standard-error choice starred; and the feature-stage
    cost per object.

    The lines of a panel are nudged apart along the (log) population axis so that their
    intervals do not hide each other."""
    plt = pyplot(style)
    vectors = list(dict.fromkeys(frame["vector"]))
    has_ci = {"accuracy_ci_low", "accuracy_ci_high"} <= set(frame.columns)
    fig, axes = plt.subplots(1, len(vectors) + 1, figsize=(3.6 * (len(vectors) + 1), 3.6),
                             constrained_layout=True, squeeze=False)
    all_bins = sorted(set(int(b) for b in frame["bins"]))
    nudge = {b: 1.06 ** (k - (len(all_bins) - 1) / 2) for k, b in enumerate(all_bins)}
    for ax, vector in zip(axes[0], vectors):
        sub = frame[frame["vector"] == vector]
        for bins, line in sub.groupby("bins"):
            line = line.sort_values("sampling_rate")
            x = line["sampling_rate"].to_numpy(dtype=float) * nudge[int(bins)]
            y = line["accuracy"].to_numpy(dtype=float)
            if has_ci:
                err = np.vstack([y - line["accuracy_ci_low"].to_numpy(dtype=float),
                                 line["accuracy_ci_high"].to_numpy(dtype=float) - y])
                ax.errorbar(x, y, yerr=np.where(np.isfinite(err), err, 0.0), marker="o", capsize=3,
                            label=f"{bins} bins")
            else:
                ax.plot(x, y, marker="o", label=f"{bins} bins")
            if "reference" in line.columns:
                ref = np.array([setting_name(r, bins) == named for r, named in
                                zip(line["sampling_rate"], line["reference"])], dtype=bool)
                ax.scatter(x[ref], y[ref], s=140, facecolors="none",
                           edgecolors="black", zorder=3)
            if "recommended" in line.columns:
                chosen = line["recommended"].astype(bool).to_numpy()
                ax.scatter(x[chosen], y[chosen], s=110, marker="*", color="black", zorder=4)
        ax.set_xscale("log")
        ax.set_xlabel("population (tuples per point)")
        bars = ", bars: 95 % CI over the folds" if has_ci else ""
        ax.set_ylabel(f"accuracy ({sub['model'].iloc[0]}{bars})", fontsize="small")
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
    caption = ("Population and bins of the shape distributions"
               + ("\nbars: 95 % interval (corrected resampled SE over the CV folds); ring: the reference "
                  "setting; star: the one-SE choice" if has_ci else ""))
    fig.suptitle(caption, fontsize="medium")
    save_figure(fig, [output], style)

"""The signature reports beyond the dissertation: coefficient stability (per descriptor and
fit family) and the population x bins ablation, as Markdown tables and figures."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from cloudsig.figures.style import pyplot, save_figure
from cloudsig.figures.tables import to_markdown

#: Fit families in the order the report lists them.
FAMILY_ORDER = ("gauss", "sin", "fourier", "poly", "symmetry")


def stability_markdown(table: Any, groups: Any, rows: Any, settings: Mapping[str, Any]) -> str:
    """The stability report as Markdown: how it was measured, the per-family medians and the
    per-descriptor table."""
    from cloudsig.features.stability import family_summary

    n_objects = rows["object_id"].nunique()
    n_classes = rows["class"].nunique()
    intro = (
        f"{n_objects} objects of {n_classes} classes, {int(settings['n_repeats'])} re-computations "
        "each (a new seed for the shape distributions' tuples and a random rotation each time). "
        "Per attribute, on ranks: noise share = variance between the repeats of one object / "
        "total; class share = variance between class means / total; Fisher ratio = mean square "
        "between classes / mean square within objects. Medians over each group's attributes; "
        "'noisier' counts the attributes whose noise share exceeds their class share."
    )
    families = family_summary(table).sort_values("family", key=lambda s: s.map(_family_rank))
    return "\n".join(
        [
            "# Coefficient stability",
            "",
            intro,
            "",
            to_markdown(_rounded(families), title="By fit family"),
            to_markdown(_rounded(groups), title="By descriptor and fit family"),
        ]
    )


def _family_rank(family: str) -> int:
    return FAMILY_ORDER.index(family) if family in FAMILY_ORDER else len(FAMILY_ORDER)


def _rounded(frame: Any) -> Any:
    out = frame.copy()
    for column in ("noise_share", "class_share"):
        out[column] = out[column].round(3)
    out["fisher_ratio"] = out["fisher_ratio"].round(2)
    return out


def plot_stability(groups: Any, output: str, style: Mapping[str, Any] | None = None) -> None:
    """Noise share per descriptor, one bar per fit family (lower is more stable)."""
    plt = pyplot(style)
    descriptors = list(dict.fromkeys(groups["descriptor"]))
    families = sorted(set(groups["family"]), key=_family_rank)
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


def ablation_markdown(frame: Any) -> str:
    """The ablation as Markdown: accuracy per (population, bins) and vector, with the cost."""
    columns = ["sampling_rate", "bins", "vector", "model", "accuracy", "weighted_roc_area",
               "n_objects", "n_excluded", "feature_seconds_per_object", "load_average"]
    shown = frame[columns].copy()
    shown["accuracy"] = shown["accuracy"].round(3)
    shown["weighted_roc_area"] = shown["weighted_roc_area"].round(3)
    shown["feature_seconds_per_object"] = shown["feature_seconds_per_object"].round(3)
    shown["load_average"] = shown["load_average"].round(2)
    note = ("sampling_rate: tuples per point (0.5 = the dissertation's 50 %). "
            "feature_seconds_per_object: the ten distributions and their curve fits of one object, "
            "one core, measured at the load average shown (the 1-minute load when the job ended).")
    return to_markdown(shown, title="Population x bins ablation", note=note)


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

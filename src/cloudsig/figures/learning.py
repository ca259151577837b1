"""Chapter 5 figures: model comparisons (5.1-5.9), attribute subtraction and singleton training
(5.10-5.17), and beyond the dissertation the best model's confusion matrix and the invariance
report."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from cloudsig.catalog.figures import (
    GROUP_LABELS,
    MODEL_FAMILIES,
    MODEL_LABELS,
    VECTOR_LABELS,
    describe,
    family_boundaries,
    metric_label,
)
from cloudsig.figures.style import colors, pyplot, save_figure

__all__ = ["plot_confusion", "plot_impact", "plot_invariance", "plot_model_bars"]

Paths = Sequence[str | os.PathLike[str]]


def _scale(metric: str) -> float:
    return 100.0 if metric == "accuracy" else 1.0


def _std(values: Any) -> np.ndarray | None:
    """Error-bar half-widths, or None when there is no spread (one CV repeat)."""
    v = np.asarray(values, dtype=float)
    if not np.any(np.isfinite(v) & (v > 0)):
        return None
    return np.where(np.isfinite(v), v, 0.0)


def plot_model_bars(summary: Any, models: Sequence[str], metric: str, title: str, outputs: Paths,
                    style: Mapping[str, Any] | None = None, vectors: Sequence[str] | None = None) -> None:
    """Grouped bars: one group per model, one bar per feature vector (Figures 5.1-5.9).

    ``summary`` is ``results/learning/summary.csv`` as a DataFrame. Error bars show the standard
    deviation over CV repeats (``<metric>_std``) when there is more than one repeat.
    """
    plt = pyplot(style)
    vecs = list(vectors) if vectors is not None else list(dict.fromkeys(summary["vector"]))
    scale = _scale(metric)
    width = 0.8 / max(len(vecs), 1)
    width_in = min(11.0, max(5.0, 0.4 * len(models) * max(len(vecs), 1) + 2.0))
    fig, ax = plt.subplots(figsize=(width_in, 4.4), constrained_layout=True)
    x = np.arange(len(models))
    palette = colors(style, len(vecs))
    values_all = []
    for k, (vector, color) in enumerate(zip(vecs, palette)):
        rows = summary[summary["vector"] == vector].set_index("model")
        vals = np.array([float(rows.at[m, metric]) if m in rows.index else np.nan for m in models]) * scale
        std_col = f"{metric}_std"
        std = None
        if std_col in rows.columns:
            std = _std([float(rows.at[m, std_col]) * scale if m in rows.index else np.nan for m in models])
        pos = x - 0.4 + width * (k + 0.5)
        bars = ax.bar(pos, vals, width * 0.95, color=color, label=describe(VECTOR_LABELS, vector),
                      yerr=std, capsize=3 if std is not None else 0, ecolor="black")
        ax.bar_label(bars, labels=[("" if not np.isfinite(v) else (f"{v:.1f}" if scale > 1 else f"{v:.3f}"))
                                   for v in vals], fontsize="x-small", padding=2, rotation=90 if len(models) > 6 else 0)
        values_all.extend(vals[np.isfinite(vals)])
    family = {m: f for f, members in MODEL_FAMILIES.items() for m in members}
    for i in range(1, len(models)):  # dotted lines between primitive / bagging / boosting / stacking
        if family.get(models[i]) != family.get(models[i - 1]):
            ax.axvline(i - 0.5, color="0.6", ls=":", lw=0.8)
    ax.set_xticks(x, [describe(MODEL_LABELS, m) for m in models], rotation=30 if len(models) > 3 else 0,
                  ha="right" if len(models) > 3 else "center")
    ax.set_ylabel(metric_label(metric))
    ax.set_xlabel("model")
    top = 100.0 if scale > 1 else 1.0
    if metric == "weighted_roc_auc" and values_all:
        ax.set_ylim(max(0.0, min(values_all) - 0.1), 1.04)
    else:
        ax.set_ylim(0, top * 1.08)
    fig.suptitle(title)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=max(len(vecs), 1), fontsize="small",
              frameon=False)
    save_figure(fig, outputs, style)


def plot_impact(table: Any, metric: str, title: str, outputs: Paths, style: Mapping[str, Any] | None = None) -> None:
    """Attribute subtraction or singleton training of one vector (Figures 5.10-5.17).

    ``table`` is ``results/impact/{vector}/{analysis}.csv``: one bar per attribute group, the
    dashed line is the best model on the full vector.
    """
    plt = pyplot(style)
    scale = _scale(metric)
    groups = list(table["group"])
    vals = table[metric].to_numpy(dtype=float) * scale
    full = float(table[f"full_{metric}"].iloc[0]) * scale if f"full_{metric}" in table.columns else np.nan
    std = _std(table[f"{metric}_std"].to_numpy(dtype=float) * scale) if f"{metric}_std" in table.columns else None
    change = vals - full
    palette = colors(style, 2)
    bar_colors = [palette[0] if (not np.isfinite(c) or c >= 0) else palette[1] for c in change]
    fig, ax = plt.subplots(figsize=(7.0, 4.2), constrained_layout=True)
    x = np.arange(len(groups))
    bars = ax.bar(x, vals, color=bar_colors, yerr=std, capsize=3 if std is not None else 0)
    ax.bar_label(bars, labels=[f"{v:.1f}" if scale > 1 else f"{v:.3f}" for v in vals], fontsize="x-small", padding=2)
    ax.bar_label(bars, labels=[(f"{c:+.1f}" if scale > 1 else f"{c:+.3f}") if np.isfinite(c) else "" for c in change],
                 label_type="center", fontsize="x-small",
                 bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8})
    from matplotlib.patches import Patch

    handles = [Patch(color=palette[0], label="≥ full vector"), Patch(color=palette[1], label="< full vector")]
    if np.isfinite(full):
        handles.insert(0, ax.axhline(full, color="black", ls="--", lw=1,
                                     label=f"full vector: {full:.1f}" if scale > 1 else f"full vector: {full:.3f}"))
    ax.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, fontsize="small", frameon=False)
    ax.set_xticks(x, [describe(GROUP_LABELS, g) for g in groups], rotation=30, ha="right")
    ax.set_xlabel("attribute group " + ("removed" if "subtraction" in str(table["analysis"].iloc[0]) else "used alone"))
    ax.set_ylabel(metric_label(metric))
    if metric == "weighted_roc_auc":
        low = np.nanmin(np.append(vals, full))
        ax.set_ylim(max(0.0, low - 0.1), 1.08)
    else:
        ax.set_ylim(0, 108)
    fig.suptitle(title)
    ax.grid(axis="y", alpha=0.3)
    save_figure(fig, outputs, style)


def plot_confusion(labels: Sequence[str], matrix: Any, order: Sequence[str], title: str, outputs: Paths,
                   style: Mapping[str, Any] | None = None, synthetic: bool = True) -> None:
    """Confusion matrix (rows true, columns predicted), rows normalized to recall, classes in
    ``order`` with the generator's confusable families outlined."""
    plt = pyplot(style)
    cm = np.asarray(matrix, dtype=float)
    index = {str(c): i for i, c in enumerate(labels)}
    order = [c for c in order if c in index]
    sel = [index[c] for c in order]
    cm = cm[np.ix_(sel, sel)]
    totals = cm.sum(axis=1, keepdims=True)
    norm = np.divide(cm, totals, out=np.zeros_like(cm), where=totals > 0)
    n = len(order)
    side = max(4.5, 0.17 * n + 2.5)
    fig, ax = plt.subplots(figsize=(side + 1.0, side), constrained_layout=True)
    image = ax.imshow(norm, cmap=plt.rcParams["image.cmap"], vmin=0, vmax=1, interpolation="nearest")
    fig.colorbar(image, ax=ax, shrink=0.7, label="share of the true class's objects")
    names = [c.replace("_", " ") for c in order]
    small = "xx-small" if n > 30 else "x-small"
    ax.set_xticks(np.arange(n), names, rotation=90, fontsize=small)
    ax.set_yticks(np.arange(n), names, fontsize=small)
    if n <= 20:
        for i in range(n):
            for j in range(n):
                if cm[i, j]:
                    ax.text(j, i, f"{int(cm[i, j])}", ha="center", va="center", fontsize="x-small",
                            color="white" if norm[i, j] < 0.5 else "black")
    if synthetic:
        for family, lo, hi in family_boundaries(order):
            if hi - lo < 2:
                continue
            ax.add_patch(plt.Rectangle((lo - 0.5, lo - 0.5), hi - lo, hi - lo, fill=False, ec="tab:red", lw=1.0))
    ax.set_xlabel("predicted class")
    ax.set_ylabel("true class")
    accuracy = np.trace(cm) / cm.sum() if cm.sum() else float("nan")
    ax.set_title(f"{title}\naccuracy {100 * accuracy:.1f} % ({int(np.trace(cm))} of {int(cm.sum())}); "
                 "red boxes: confusable families" if synthetic else f"{title}\naccuracy {100 * accuracy:.1f} %")
    save_figure(fig, outputs, style)


def plot_invariance(report: Any, outputs: Paths, style: Mapping[str, Any] | None = None) -> None:
    """The measured invariance report (``results/reports/invariance.csv``) as a heat map.

    One panel per alignment (none / pca); rows are the feature groups, columns the median
    relative change under translation, scaling and rotation and the shuffle noise floor
    (largest change a pure re-ordering of the points causes). A tick marks a change within
    the report's noise rule (median <= 2 x shuffle max).
    """
    plt = pyplot(style)
    aligns = list(dict.fromkeys(report["align"]))
    transforms = [t for t in ("translation", "scaling", "rotation") if f"{t}_median" in report.columns]
    columns = [f"{t}_median" for t in transforms] + (["shuffle_max"] if "shuffle_max" in report.columns else [])
    groups = sorted(set(report["group"]), key=_group_key)
    height = max(3.5, 0.24 * len(groups) + 1.8)
    fig, axes = plt.subplots(1, len(aligns), figsize=(4.4 * len(aligns) + 1.2, height), squeeze=False,
                             constrained_layout=True)
    values = np.log10(np.maximum(report[columns].to_numpy(dtype=float), 1e-12))
    # Changes below 1e-4 count as none: the colour scale starts there.
    vmin, vmax = max(float(np.nanmin(values)), -4.0), float(np.nanmax(values))
    image = None
    for ax, align in zip(axes[0], aligns):
        sub = report[report["align"] == align].set_index("group").reindex(groups)
        data = np.log10(np.maximum(sub[columns].to_numpy(dtype=float), 1e-12))
        image = ax.imshow(data, aspect="auto", cmap=plt.rcParams["image.cmap"], vmin=vmin, vmax=vmax)
        for i, group in enumerate(groups):
            for j, column in enumerate(columns):
                raw = sub.at[group, column]
                if not np.isfinite(raw):
                    continue
                ok = column != "shuffle_max" and bool(sub.at[group, column.replace("_median", "_within_noise")])
                ax.text(j, i, f"{raw:.1e}" + (" ✓" if ok else ""), ha="center", va="center",
                        fontsize="xx-small", color="white" if data[i, j] < (vmin + vmax) / 2 else "black")
        ax.set_xticks(np.arange(len(columns)), [c.replace("_median", "").replace("_", " ") for c in columns])
        ax.set_yticks(np.arange(len(groups)), groups, fontsize="x-small")
        ax.set_title(f"alignment: {align}")
        ax.set_xlabel("transform (median relative change) / noise floor")
    axes[0][0].set_ylabel("feature group")
    if image is not None:
        fig.colorbar(image, ax=axes[0].tolist(), shrink=0.6, label="log10 relative change")
    fig.suptitle("Measured invariance of the features (✓: within 2 × the shuffle noise floor)")
    save_figure(fig, outputs, style)


def _group_key(group: str) -> tuple[int, str]:
    from cloudsig.catalog.descriptors import DESCRIPTOR_NAMES as DESCRIPTORS

    head = group.split(".")[0]
    fixed = ["bounding_box", "size_class", "symmetry", "poly_surface"]
    if head in fixed:
        return fixed.index(head), group
    if head in DESCRIPTORS:
        return 10 + DESCRIPTORS.index(head), group
    return 100, group

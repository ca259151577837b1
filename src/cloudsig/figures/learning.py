"""Chapter 5 figures: model comparisons (5.1-5.9), attribute subtraction and singleton training
(5.10-5.17), and beyond the dissertation the best model's confusion matrix and the invariance
report.

Every bar of a score carries its 95 % interval where the results hold one (the corrected
resampled t interval over the CV folds, binomial for hold-out), so that a gap between two bars
can be read against the folds' own spread; the impact figures also star the groups whose
change against the full vector is significant.
"""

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

__all__ = [
    "interval_note",
    "metric_intervals",
    "plot_confusion",
    "plot_impact",
    "plot_invariance",
    "plot_model_bars",
    "significant_changes",
]

Paths = Sequence[str | os.PathLike[str]]


def _scale(metric: str) -> float:
    return 100.0 if metric == "accuracy" else 1.0


#: Where a frame keeps each metric's per-(repeat, fold) values (as the run metrics name them).
FOLD_COLUMNS = {"accuracy": "fold_accuracies", "weighted_roc_auc": "fold_weighted_roc_auc"}

#: Where an impact table keeps the p-value of each metric's change against the full vector.
CHANGE_P_COLUMNS = {"accuracy": "change_p_value", "weighted_roc_auc": "roc_change_p_value"}

#: The level below which a change against the full vector counts as significant.
SIGNIFICANCE_LEVEL = 0.05

#: The coverage of the error bars' intervals (the runs' ``accuracy_ci_*`` are 95 % intervals).
INTERVAL_LEVEL = 0.95
_DEFAULT_NOTE = f"error bars: {100 * INTERVAL_LEVEL:.0f} % interval of each value"


def interval_note(evaluation: Mapping[str, Any] | None, metric: str) -> str:
    """What the error bars of ``metric`` are under the configuration's ``evaluation`` section,
    as the figures print it (e.g. "95 % interval, corrected resampled t over 10 folds").

    Cross-validation: the Nadeau-Bengio corrected t interval over the ``k x r`` folds.
    Hold-out: the accuracy's binomial interval over the test objects; the ROC area has no
    fold spread there, so no bars and an empty note.
    """
    evaluation = evaluation or {}
    level = f"{100 * INTERVAL_LEVEL:.0f} % interval"
    if str(evaluation.get("protocol", "cv")) != "cv":
        return f"error bars: {level}, binomial over the test objects" if metric == "accuracy" else ""
    cv = evaluation.get("cv", {}) or {}
    folds, repeats = int(cv.get("folds", 10)), int(cv.get("repeats", 1))
    over = f"{folds} folds" if repeats == 1 else f"{folds} folds × {repeats} repeats"
    return f"error bars: {level}, corrected resampled t over {over}"


def _fold_values(cell: Any) -> list[float]:
    """The finite per-fold values of one cell: a list (per repeat, per fold) or its JSON text."""
    import json

    if isinstance(cell, str):
        try:
            cell = json.loads(cell.replace("nan", "NaN"))
        except ValueError:
            return []
    if cell is None or np.isscalar(cell):
        return []
    flat = np.asarray([v for rep in cell for v in (rep if np.ndim(rep) else [rep])], dtype=float)
    return [float(v) for v in flat if np.isfinite(v)]


def metric_intervals(frame: Any, metric: str,
                     alpha: float = 1 - INTERVAL_LEVEL) -> tuple[np.ndarray, np.ndarray] | None:
    """Per row of ``frame``, the low and high end of the ``1 - alpha`` interval of ``metric``
    (in the metric's own units, NaN where a row has none), or None when the frame has no
    source of intervals at all (an old summary or impact table: the figure then has no bars).

    The sources, in order: the ``{metric}_ci_low`` / ``{metric}_ci_high`` columns (what
    ``run_model`` wrote: the corrected resampled t interval over the folds, binomial for
    hold-out); else the per-fold values (``fold_accuracies`` / ``fold_weighted_roc_auc``) with
    ``test_train_ratio``, whose Nadeau-Bengio corrected t interval is centred on the row's value
    (as ``run_model`` centres the accuracy's). A single fold gives no spread, hence NaN.
    """
    low_col, high_col = f"{metric}_ci_low", f"{metric}_ci_high"
    if low_col in frame.columns and high_col in frame.columns:
        return frame[low_col].to_numpy(dtype=float), frame[high_col].to_numpy(dtype=float)
    fold_col = FOLD_COLUMNS.get(metric)
    if fold_col is None or fold_col not in frame.columns or "test_train_ratio" not in frame.columns:
        return None
    from cloudsig.learning.metrics.uncertainty import mean_estimate

    low, high = [], []
    for value, cell, ratio in zip(frame[metric], frame[fold_col], frame["test_train_ratio"]):
        values = _fold_values(cell)
        if len(values) < 2 or not np.isfinite(float(ratio)) or not np.isfinite(float(value)):
            low.append(np.nan)
            high.append(np.nan)
            continue
        estimate = mean_estimate(values, float(ratio), alpha)
        half = estimate.ci_high - estimate.mean
        low.append(float(value) - half)
        high.append(float(value) + half)
    return np.asarray(low, dtype=float), np.asarray(high, dtype=float)


def _error_bars(values: np.ndarray, intervals: tuple[np.ndarray, np.ndarray] | None,
                scale: float) -> np.ndarray | None:
    """Matplotlib's asymmetric ``yerr`` (2 x n: below, above) of bars at ``values`` (already
    scaled) for ``intervals`` in the metric's units, clipped to [0, 100] % or [0, 1]; rows
    without an interval get no bar. None when no row has one."""
    if intervals is None:
        return None
    low = np.clip(np.asarray(intervals[0], dtype=float) * scale, 0.0, scale)
    high = np.clip(np.asarray(intervals[1], dtype=float) * scale, 0.0, scale)
    known = np.isfinite(low) & np.isfinite(high) & np.isfinite(values)
    if not known.any():
        return None
    below = np.where(known, np.maximum(values - low, 0.0), 0.0)
    above = np.where(known, np.maximum(high - values, 0.0), 0.0)
    return np.vstack([below, above])


def plot_model_bars(summary: Any, models: Sequence[str], metric: str, title: str, outputs: Paths,
                    style: Mapping[str, Any] | None = None, vectors: Sequence[str] | None = None,
                    note: str | None = None) -> None:
    """Grouped bars: one group per model, one bar per feature vector (Figures 5.1-5.9).

    ``summary`` is ``results/learning/summary.csv`` as a DataFrame. Error bars show each
    value's 95 % interval from :func:`metric_intervals`: for the accuracy the summary's
    ``accuracy_ci_low`` / ``accuracy_ci_high`` (asymmetric where clipped at 0 or 100 %); for the
    ROC area a ``weighted_roc_auc_ci_low`` / ``_ci_high`` pair or the per-fold values
    ``fold_weighted_roc_auc`` with ``test_train_ratio`` where the frame has them, and no bars
    otherwise (the summary today carries neither). A summary without any of those columns (made
    before the intervals existed) plots without bars. ``note`` (:func:`interval_note`) says at
    the figure's foot what the bars are; without it a generic "95 % interval" note.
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
    any_bars = False
    for k, (vector, color) in enumerate(zip(vecs, palette)):
        rows = summary[summary["vector"] == vector].drop_duplicates("model").set_index("model").reindex(models)
        vals = rows[metric].to_numpy(dtype=float) * scale
        yerr = _error_bars(vals, metric_intervals(rows, metric), scale)
        any_bars = any_bars or yerr is not None
        pos = x - 0.4 + width * (k + 0.5)
        bars = ax.bar(pos, vals, width * 0.95, color=color, label=describe(VECTOR_LABELS, vector),
                      yerr=yerr, capsize=3 if yerr is not None else 0, ecolor="black")
        ax.bar_label(bars, labels=[("" if not np.isfinite(v) else (f"{v:.1f}" if scale > 1 else f"{v:.3f}"))
                                   for v in vals], fontsize="x-small", padding=2, rotation=90 if len(models) > 6 else 0)
        values_all.extend(vals[np.isfinite(vals)])
        if yerr is not None:
            values_all.extend((vals - yerr[0])[np.isfinite(vals)])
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
    if any_bars:
        fig.supxlabel(note or _DEFAULT_NOTE, fontsize="x-small")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=max(len(vecs), 1), fontsize="small",
              frameon=False)
    save_figure(fig, outputs, style)


def significant_changes(table: Any, metric: str, level: float = SIGNIFICANCE_LEVEL) -> np.ndarray:
    """Per group of an impact table, whether its change of ``metric`` against the full vector
    is significant: the paired corrected resampled t-test's p-value (``change_p_value`` for the
    accuracy, ``roc_change_p_value`` for the ROC area) below ``level``. All False where the
    table has no such column (an old table, or the ROC area, which is not tested) or a group's
    p-value is NaN (hold-out: no folds to pair)."""
    column = CHANGE_P_COLUMNS.get(metric)
    if column is None or column not in table.columns:
        return np.zeros(len(table), dtype=bool)
    p = table[column].to_numpy(dtype=float)
    return np.isfinite(p) & (p < level)


def plot_impact(table: Any, metric: str, title: str, outputs: Paths, style: Mapping[str, Any] | None = None,
                note: str | None = None) -> None:
    """Attribute subtraction or singleton training of one vector (Figures 5.10-5.17).

    ``table`` is ``results/impact/{vector}/{analysis}.csv``: one bar per attribute group, the
    dashed line is the best model on the full vector. Error bars: each group's 95 % interval
    (:func:`metric_intervals`, the table's ``accuracy_ci_low`` / ``accuracy_ci_high``; none for
    the ROC area, whose interval the table does not carry, nor for an old table). A star after a
    group's name marks a change against the full vector that the paired corrected resampled
    t-test on the same folds finds significant (:func:`significant_changes`); the legend says so
    whenever a group has one. ``note`` (:func:`interval_note`) says at the figure's foot what the
    bars are.
    """
    plt = pyplot(style)
    scale = _scale(metric)
    groups = list(table["group"])
    vals = table[metric].to_numpy(dtype=float) * scale
    full = float(table[f"full_{metric}"].iloc[0]) * scale if f"full_{metric}" in table.columns else np.nan
    yerr = _error_bars(vals, metric_intervals(table, metric), scale)
    significant = significant_changes(table, metric)
    change = vals - full
    palette = colors(style, 2)
    bar_colors = [palette[0] if (not np.isfinite(c) or c >= 0) else palette[1] for c in change]
    fig, ax = plt.subplots(figsize=(7.0, 4.2), constrained_layout=True)
    x = np.arange(len(groups))
    bars = ax.bar(x, vals, color=bar_colors, yerr=yerr, capsize=3 if yerr is not None else 0, ecolor="black")
    ax.bar_label(bars, labels=[f"{v:.1f}" if scale > 1 else f"{v:.3f}" for v in vals], fontsize="x-small", padding=2)
    ax.bar_label(bars, labels=[(f"{c:+.1f}" if scale > 1 else f"{c:+.3f}") if np.isfinite(c) else "" for c in change],
                 label_type="center", fontsize="x-small",
                 bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.8})
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [Patch(color=palette[0], label="≥ full vector"), Patch(color=palette[1], label="< full vector")]
    if np.isfinite(full):
        handles.insert(0, ax.axhline(full, color="black", ls="--", lw=1,
                                     label=f"full vector: {full:.1f}" if scale > 1 else f"full vector: {full:.3f}"))
    if significant.any():
        handles.append(Line2D([], [], ls="none", marker="$*$", color="black", markersize=7,
                              label=f"change vs. full vector significant (p < {SIGNIFICANCE_LEVEL:g}, "
                                    "corrected resampled t-test)"))
    ax.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 1.0),
              ncol=2 if len(handles) == 4 else min(len(handles), 3), fontsize="small", frameon=False)
    ax.set_xticks(x, [describe(GROUP_LABELS, g) + (" *" if star else "") for g, star in zip(groups, significant)],
                  rotation=30, ha="right")
    ax.set_xlabel("attribute group " + ("removed" if "subtraction" in str(table["analysis"].iloc[0]) else "used alone"))
    ax.set_ylabel(metric_label(metric))
    if metric == "weighted_roc_auc":
        low = np.nanmin(np.append(vals - (yerr[0] if yerr is not None else 0.0), full))
        ax.set_ylim(max(0.0, low - 0.1), 1.08)
    else:
        ax.set_ylim(0, 108)
    fig.suptitle(title)
    if yerr is not None:
        fig.supxlabel(note or _DEFAULT_NOTE, fontsize="x-small")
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


def plot_reliability(confidence: Mapping[str, Any], outputs: Paths, style: Mapping[str, Any] | None = None,
                     test: Mapping[str, Any] | None = None) -> None:
    """The recognizer's reliability diagram: per bin of the top probability, the accuracy
    against the mean top probability, before and after calibration (out-of-fold training
    rows), and on the test split where there is one; the "unknown" threshold as a line."""
    plt = pyplot(style)
    fig, ax = plt.subplots(figsize=(4.8, 4.6), constrained_layout=True)
    ax.plot([0, 1], [0, 1], color="0.6", lw=0.8, ls="--", label="perfectly calibrated")
    series = [("reliability_raw", confidence, "raw, out of fold", "o", "ece_raw"),
              ("reliability", confidence, "calibrated, out of fold", "s", "ece")]
    if test is not None:
        series.append(("reliability", test, "calibrated, test split", "^", "ece"))
    for key, source, label, marker, ece in series:
        bins = source.get(key) or []
        if not bins:
            continue
        x = [b["confidence"] for b in bins]
        y = [b["accuracy"] for b in bins]
        ax.plot(x, y, marker=marker, lw=1.0, label=f"{label} (ECE {source[ece]:.3f})")
    ax.axvline(float(confidence["threshold"]), color="tab:red", lw=0.8,
               label=f"'unknown' below {float(confidence['threshold']):.2f}")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.set_xlabel("top probability (bin mean)")
    ax.set_ylabel("accuracy in the bin")
    ax.set_title("recognizer: reliability")
    ax.legend(fontsize="x-small", loc="upper left")
    save_figure(fig, outputs, style)

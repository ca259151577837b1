"""Chapter 3 figures: instances per class (3.1), per size class (3.2), per symmetry degree (3.3)."""

from __future__ import annotations

import os
from collections import Counter
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from cloudsig.features.geometry import SIZE_CLASSES
from cloudsig.figures.style import colors, pyplot, save_figure

__all__ = ["plot_class_counts", "plot_size_classes", "plot_symmetry_histogram"]

Paths = Sequence[str | os.PathLike[str]]


def plot_class_counts(counts: Mapping[str, int], outputs: Paths, style: Mapping[str, Any] | None = None,
                      number: str = "") -> None:
    """Figure 3.1: number of instances of each class, horizontal bars (Table 3.1's order kept).

    Horizontal bars keep 50 class names readable without rotation or overlap.
    """
    plt = pyplot(style)
    names = list(counts)
    values = np.array([counts[n] for n in names], dtype=float)
    height = max(3.0, 0.19 * len(names) + 1.2)
    fig, ax = plt.subplots(figsize=(6.4, height), constrained_layout=True)
    y = np.arange(len(names))
    ax.barh(y, values, color=colors(style, 1)[0], height=0.75)
    ax.set_yticks(y, [n.replace("_", " ") for n in names])
    ax.invert_yaxis()
    ax.margins(y=0.005)
    for yi, v in zip(y, values):
        ax.text(v + 0.2, yi, f"{int(v)}", va="center", fontsize="x-small")
    ax.set_xlabel("number of instances")
    ax.set_ylabel("object class")
    ax.set_xlim(0, values.max() * 1.1 + 1 if len(values) else 1)
    ax.set_title(f"{_prefix(number)}Instances per class ({int(values.sum())} objects, {len(names)} classes)")
    ax.grid(axis="x", alpha=0.3)
    save_figure(fig, outputs, style)


def plot_size_classes(size_classes: Sequence[str], outputs: Paths, thresholds_cm3: Sequence[float] | None = None,
                      style: Mapping[str, Any] | None = None, number: str = "") -> None:
    """Figure 3.2: number of objects in each of the five size classes (Table 4.2)."""
    plt = pyplot(style)
    counts = Counter(size_classes)
    values = [counts.get(c, 0) for c in SIZE_CLASSES]
    labels = [c.replace("_", " ") for c in SIZE_CLASSES]
    if thresholds_cm3 is not None and len(thresholds_cm3) == 4:
        bounds = [0.0, *thresholds_cm3, None]
        labels = [
            f"{lab}\n{_fmt(bounds[i])}–{_fmt(bounds[i + 1]) if bounds[i + 1] is not None else '∞'} cm³"
            for i, lab in enumerate(labels)
        ]
    fig, ax = plt.subplots(figsize=(6.4, 3.8), constrained_layout=True)
    bars = ax.bar(np.arange(5), values, color=colors(style, 5))
    ax.bar_label(bars, fontsize="small")
    ax.set_xticks(np.arange(5), labels)
    ax.set_xlabel("size class (bounding-box volume)")
    ax.set_ylabel("number of objects")
    ax.set_ylim(0, max(values + [1]) * 1.15)
    ax.set_title(f"{_prefix(number)}Objects per size class ({sum(values)} objects)")
    save_figure(fig, outputs, style)


def _prefix(number: str) -> str:
    return f"Figure {number}: " if number else ""


def _fmt(value: float | None) -> str:
    if value is None:
        return "∞"
    return f"{value:,.0f}" if value < 1e6 else f"{value:.0e}".replace("e+0", "e")


def plot_symmetry_histogram(values: Sequence[float], outputs: Paths, style: Mapping[str, Any] | None = None,
                            number: str = "") -> None:
    """Figure 3.3: histogram of the degree of symmetry (0..13 symmetric directions)."""
    plt = pyplot(style)
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    fig, ax = plt.subplots(figsize=(6.4, 3.8), constrained_layout=True)
    edges = np.arange(-0.5, 14.0, 1.0)  # one bin per whole degree; averaged degrees round in
    ax.hist(v, bins=edges, color=colors(style, 1)[0], edgecolor="white")
    ax.set_xticks(np.arange(0, 14))
    ax.set_xlim(-0.5, 13.5)
    ax.set_xlabel("degree of symmetry (symmetric directions of 13, averaged over rotations)")
    ax.set_ylabel("number of objects")
    mean = float(v.mean()) if len(v) else float("nan")
    ax.axvline(mean, color="black", ls="--", lw=1, label=f"mean {mean:.2f}")
    ax.legend()
    ax.set_title(f"{_prefix(number)}Objects per degree of symmetry ({len(v)} objects)")
    save_figure(fig, outputs, style)

"""Figures drawn from a per-object feature document (Chapter 4, Figures 4.8-4.58)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from cloudsig.catalog.descriptors import DESCRIPTORS, FIT_FAMILIES, curve_order

MODEL_COLORS = {"gauss": "tab:green", "sin": "tab:green", "fourier": "tab:red"}


def fit_label(model: str, n_coefficients: int) -> str:
    """A curve fit's legend label with its order, e.g. ``Gaussian (8)``."""
    return f"{FIT_FAMILIES[model].label} ({curve_order(model, n_coefficients)})"


def draw_distribution(ax: Any, descriptor: str, entry: Mapping[str, Any]) -> None:
    """One descriptor on ``ax``: histogram as blue dots, each fit as a curve with R² in the legend."""
    from cloudsig.features.fitting import evaluate

    edges = np.asarray(entry["histogram"]["edges"])
    centers = 0.5 * (edges[:-1] + edges[1:])
    ax.plot(centers, entry["histogram"]["probabilities"], "o", ms=2.5, color="tab:blue", label="distribution")
    fine = np.linspace(edges[0], edges[-1], 400)
    for model, fit in entry["fits"].items():
        if fit["status"] == "failed":
            continue
        coefficients = np.array([np.nan if c is None else c for c in fit["coefficients"]], dtype=float)
        ax.plot(
            fine,
            evaluate(model, coefficients, fine),
            color=MODEL_COLORS[model],
            lw=1.2,
            label=f"{fit_label(model, len(coefficients))} R²={fit['r2']:.3f}",
        )
    ax.set_title(descriptor)
    ax.set_xlabel(DESCRIPTORS[descriptor].axis_label)
    ax.set_ylabel("probability per bin")
    ax.legend(fontsize="x-small", loc="best")


def plot_distributions(features: Mapping[str, Any], output: str | Path, title: str = "") -> None:
    """All ten distributions of one object (2 × 5 panels) with both fits overlaid."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    descriptors = features["descriptors"]
    fig, axes = plt.subplots(2, 5, figsize=(17, 6.5), constrained_layout=True)
    for ax, (name, entry) in zip(axes.T.ravel(), descriptors.items()):
        draw_distribution(ax, name, entry)
    fig.suptitle(f"Shape distributions and their fits — {title}")
    Path(output).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, dpi=110)
    plt.close(fig)

"""Chapter 4 figures of the example objects: views with the bounding box (4.2-4.6), the ten
distributions with their fits (4.8-4.58) and the Poly(5,5) surface (4.59-4.63)."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cloudsig.figures.style import pyplot, save_figure

__all__ = ["plot_distribution", "plot_poly_surface", "plot_views", "subsample"]

Paths = Sequence[str | os.PathLike[str]]

#: Points drawn per scatter (a deterministic subsample; the full cloud is used for the box).
MAX_SCATTER = 5000

_BOX_EDGES = [(0, 1), (1, 3), (3, 2), (2, 0), (4, 5), (5, 7), (7, 6), (6, 4), (0, 4), (1, 5), (2, 6), (3, 7)]


def subsample(points: ArrayLike, n: int = MAX_SCATTER, seed: int = 0) -> NDArray[np.float64]:
    """At most ``n`` rows of ``points``, chosen without replacement by ``default_rng(seed)``."""
    p = np.asarray(points, dtype=np.float64)
    if len(p) <= n:
        return p
    return p[np.sort(np.random.default_rng(seed).choice(len(p), n, replace=False))]


def _box_corners(lo: NDArray[np.float64], hi: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.array([[(hi if (k >> a) & 1 else lo)[a] for a in range(3)] for k in range(8)])


def plot_views(points_m: ArrayLike, title: str, outputs: Paths, style: Mapping[str, Any] | None = None) -> None:
    """3-D scatter and XY, XZ, YZ views of one cloud (mm) with its bounding box (Figures 4.2-4.6).

    Length, width and height of the box are the extents along x, y and z (4.3.2); each view
    draws the box's projection and its two side lengths.
    """
    plt = pyplot(style)
    p = np.asarray(points_m, dtype=np.float64) * 1000.0
    lo, hi = p.min(axis=0), p.max(axis=0)
    size = hi - lo
    shown = subsample(p)
    cmap = plt.rcParams["image.cmap"]
    fig = plt.figure(figsize=(10.5, 8.0), layout="constrained")
    fig.get_layout_engine().set(wspace=0.12)  # room for the 3-D panel's z label
    ax3 = fig.add_subplot(2, 2, 1, projection="3d")
    ax3.scatter(*shown.T, s=0.6, c=shown[:, 2], cmap=cmap, depthshade=False, rasterized=True)
    corners = _box_corners(lo, hi)
    for a, b in _BOX_EDGES:
        ax3.plot(*corners[[a, b]].T, color="tab:red", lw=0.9)
    ax3.set_box_aspect(tuple(np.maximum(size, size.max() * 0.02)))
    ax3.set_xlabel("x (mm)")
    ax3.set_ylabel("y (mm)")
    ax3.set_zlabel("z (mm)", labelpad=9)
    ax3.set_title("3-D scatter with bounding box")
    names = ("length", "width", "height")
    for k, (i, j) in enumerate(((0, 1), (0, 2), (1, 2))):
        ax = fig.add_subplot(2, 2, k + 2)
        ax.scatter(shown[:, i], shown[:, j], s=0.4, c=shown[:, 3 - i - j], cmap=cmap, rasterized=True)
        ax.add_patch(plt.Rectangle((lo[i], lo[j]), size[i], size[j], fill=False, ec="tab:red", lw=1.0))
        ax.set_aspect("equal", adjustable="datalim")
        axis = "xyz"
        ax.set_xlabel(f"{axis[i]} (mm) — {names[i]} {size[i]:.1f} mm")
        ax.set_ylabel(f"{axis[j]} (mm) — {names[j]} {size[j]:.1f} mm")
        ax.set_title(f"{axis[i].upper()}{axis[j].upper()} view")
    fig.suptitle(f"{title}\nbounding box (red) {size[0]:.1f} × {size[1]:.1f} × {size[2]:.1f} mm "
                 "(length × width × height); colour: the coordinate not shown")
    save_figure(fig, outputs, style)


def plot_distribution(descriptor: str, entry: Mapping[str, Any], title: str, outputs: Paths,
                      style: Mapping[str, Any] | None = None, number: str = "") -> None:
    """One descriptor of one object: histogram as dots, the Gaussian or Sinusoid fit and the
    Fourier fit as curves with R² in the legend (Figures 4.8-4.58; :func:`cloudsig.figures.plots.draw_distribution`)."""
    from cloudsig.figures.plots import draw_distribution

    plt = pyplot(style)
    fig, ax = plt.subplots(figsize=(5.6, 3.8), constrained_layout=True)
    draw_distribution(ax, descriptor, entry)
    hist = entry["histogram"]
    prefix = f"Figure {number}: " if number else ""
    ax.set_title(f"{prefix}{descriptor} of {title}\n({hist.get('n_samples', '?')} samples, "
                 f"{len(hist['probabilities'])} bins)")
    ax.legend(fontsize="small", loc="best")
    ax.grid(alpha=0.25)
    save_figure(fig, outputs, style)


def _footprint(x: NDArray[np.float64], y: NDArray[np.float64], gx: NDArray[np.float64],
               gy: NDArray[np.float64], reach: int = 2) -> NDArray[np.bool_]:
    """Grid nodes (rows y, columns x) with a point of the cloud within ``reach`` grid cells."""
    ix = np.clip(np.searchsorted(gx, x), 0, len(gx) - 1)
    iy = np.clip(np.searchsorted(gy, y), 0, len(gy) - 1)
    hit = np.zeros((len(gy), len(gx)), dtype=bool)
    hit[iy, ix] = True
    out = hit.copy()
    for dy in range(-reach, reach + 1):
        for dx in range(-reach, reach + 1):
            out |= np.roll(np.roll(hit, dy, axis=0), dx, axis=1)
    return out


def plot_poly_surface(normalized: ArrayLike, coefficients: Sequence[float | None], r2: float | None,
                      title: str, outputs: Paths, style: Mapping[str, Any] | None = None,
                      grid: int = 60, number: str = "") -> None:
    """The normalized cloud with its fitted Poly(5,5) surface ``z = p(x, y)`` (Figures 4.59-4.63).

    The surface is drawn over the cloud's x-y footprint (grid cells with a point within two
    cells) and masked where it leaves the cloud's z-range by more than a quarter of that range
    (a degree-5 polynomial grows fast away from the data).
    """
    from cloudsig.features.fitting import evaluate_poly

    plt = pyplot(style)
    p = np.asarray(normalized, dtype=np.float64)
    shown = subsample(p, 4000)
    coeffs = np.array([np.nan if c is None else c for c in coefficients], dtype=float)
    (x0, y0, z0), (x1, y1, z1) = p.min(axis=0), p.max(axis=0)
    gx, gy = np.meshgrid(np.linspace(x0, x1, grid), np.linspace(y0, y1, grid))
    gz = evaluate_poly(coeffs, gx, gy)
    margin = 0.25 * max(z1 - z0, 1e-9)
    covered = _footprint(p[:, 0], p[:, 1], gx[0], gy[:, 0])
    gz = np.where((gz < z0 - margin) | (gz > z1 + margin) | ~np.isfinite(gz) | ~covered, np.nan, gz)
    fig = plt.figure(figsize=(10.5, 4.8), constrained_layout=True)
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.scatter(*shown.T, s=0.5, color="tab:blue", alpha=0.5, depthshade=False, rasterized=True,
               label="points (normalized)")
    ax.plot_surface(gx, gy, gz, cmap=plt.rcParams["image.cmap"], alpha=0.55, linewidth=0, rstride=1, cstride=1)
    ax.set_xlabel("x (l)")
    ax.set_ylabel("y (l)")
    ax.set_zlabel("z (l)")
    r2_text = "n/a" if r2 is None or not np.isfinite(r2) else f"{r2:.3f}"
    ax.set_title(f"points and Poly(5,5) surface, R² = {r2_text}")
    ax.legend(loc="upper left", fontsize="x-small")
    # Residual view: z of the points against the surface at their (x, y).
    ax2 = fig.add_subplot(1, 2, 2)
    zhat = evaluate_poly(coeffs, shown[:, 0], shown[:, 1])
    ax2.scatter(shown[:, 2], zhat, s=0.8, color="tab:blue", alpha=0.5, rasterized=True)
    lim = (min(z0, np.nanmin(zhat)), max(z1, np.nanmax(zhat)))
    ax2.plot(lim, lim, color="tab:red", lw=1, label="z = p(x, y)")
    ax2.set_xlabel("z of the point (l)")
    ax2.set_ylabel("surface p(x, y) at the point (l)")
    ax2.set_title("fitted against measured z")
    ax2.legend(fontsize="x-small")
    prefix = f"Figure {number}: " if number else ""
    fig.suptitle(f"{prefix}Poly(5,5) surface of {title} (normalized cloud, cube side l)")
    save_figure(fig, outputs, style)

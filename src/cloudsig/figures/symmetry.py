"""Figures 4.64-4.66: the 26 directions of the spherical ray-based degree of symmetry, and one
symmetric and one non-symmetric direction of a real cloud (4.3.5)."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cloudsig.figures.style import pyplot, save_figure

__all__ = ["choose_directions", "closest_direction", "plot_direction", "plot_directions", "ray_direction"]

Paths = Sequence[str | os.PathLike[str]]

_KINDS = (("face normal", range(0, 3), "tab:blue"), ("edge diagonal", range(3, 9), "tab:orange"),
          ("body diagonal", range(9, 13), "tab:green"))


def plot_directions(outputs: Paths, style: Mapping[str, Any] | None = None,
                    title: str = "13 critical directions (solid) and their 13 mirrors (dashed)") -> None:
    """Figure 4.64: the 13 critical directions (solid arrows) and their mirrors (dashed) of a
    cube: 3 face normals, 6 edge diagonals, 4 body diagonals (``CRITICAL_DIRECTIONS``)."""
    from cloudsig.features.symmetry import CRITICAL_DIRECTIONS

    plt = pyplot(style)
    fig = plt.figure(figsize=(6.4, 6.0), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    # The cube [-1, 1]^3: each direction, scaled, ends on a face centre, edge midpoint or corner.
    for a in (-1, 1):
        for b in (-1, 1):
            for axis in range(3):
                seg = np.zeros((2, 3))
                seg[:, axis] = (-1, 1)
                seg[:, (axis + 1) % 3] = a
                seg[:, (axis + 2) % 3] = b
                ax.plot(*seg.T, color="0.35", lw=0.8)
    for label, rows, color in _KINDS:
        for n, i in enumerate(rows):
            d = CRITICAL_DIRECTIONS[i] * np.sqrt(np.count_nonzero(CRITICAL_DIRECTIONS[i]))
            ax.quiver(0, 0, 0, *d, color=color, lw=1.6, arrow_length_ratio=0.12,
                      label=f"{label} (solid)" if n == 0 else None)
            ax.plot(*np.stack([np.zeros(3), -d]).T, color=color, lw=1.3, ls="--",
                    label=f"{label} mirror (dashed)" if n == 0 else None)
            ax.scatter(*(-d), color=color, s=8, marker="o")
            ax.text(*(d * 1.08), str(i + 1), fontsize="x-small", color=color)
    ax.set_box_aspect((1, 1, 1))
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.pane.fill = False
    ax.grid(False)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.legend(loc="upper left", fontsize="x-small", ncol=1)
    ax.set_title(title)
    save_figure(fig, outputs, style)


def ray_direction(details: Any, rotation: int, direction: int) -> NDArray[np.float64]:
    """Unit ray ``u`` of critical direction ``direction`` in rotation ``rotation`` of
    :func:`cloudsig.features.symmetry.symmetry_details` (rotating the cloud equals rotating the rays back)."""
    from cloudsig.features.symmetry import CRITICAL_DIRECTIONS, ROTATION_AXIS, rotation_matrix

    return CRITICAL_DIRECTIONS[direction] @ rotation_matrix(ROTATION_AXIS, float(details.angles_rad[rotation]))


def choose_directions(details: Any) -> tuple[tuple[int, int] | None, tuple[int, int] | None]:
    """``(rotation, direction)`` of a symmetric and of a non-symmetric direction, or None.

    Symmetric: the one with the smallest extension difference among those where both rays meet
    the cloud; non-symmetric: the one with the largest difference. The first rotation is
    preferred; later ones are searched only when it has no such direction.
    """
    diff = np.abs(details.extension_pos - details.extension_neg)
    hit = (details.index_pos >= 0) & (details.index_neg >= 0)

    def pick(mask: NDArray[np.bool_], best: str) -> tuple[int, int] | None:
        for k in range(mask.shape[0]):
            cand = np.flatnonzero(mask[k])
            if len(cand):
                j = cand[np.argmin(diff[k, cand])] if best == "min" else cand[np.argmax(diff[k, cand])]
                return k, int(j)
        return None

    return pick(details.symmetric & hit, "min"), pick(~details.symmetric, "max")


def closest_direction(details: Any, symmetric: bool) -> tuple[int, int]:
    """The ``(rotation, direction)`` nearest to being symmetric (or, with ``symmetric=False``,
    the most asymmetric) over all rotations: a stand-in when :func:`choose_directions` finds none."""
    diff = np.abs(details.extension_pos - details.extension_neg)
    flat = int(np.argmin(diff) if symmetric else np.argmax(diff))
    k, j = np.unravel_index(flat, diff.shape)
    return int(k), int(j)


def _perpendicular(u: NDArray[np.float64]) -> NDArray[np.float64]:
    e = np.eye(3)[int(np.argmin(np.abs(u)))]
    v = e - (e @ u) * u
    return v / np.linalg.norm(v)


def plot_direction(points: ArrayLike, details: Any, rotation: int, direction: int, title: str,
                   outputs: Paths, style: Mapping[str, Any] | None = None) -> None:
    """Figures 4.65 / 4.66: one direction and its mirror in the 2-D plane through the ray.

    Grey: the cloud projected on the plane spanned by the ray ``u`` and a perpendicular ``v``.
    Blue: points inside the small spheres (radius ``rs``) where the ray and its mirror leave the
    cloud. Red: the extension points (largest distance near each ray). The difference of the two
    extensions is drawn on the ray from the centre: green inside the small sphere around the
    centre (the direction counts as symmetric), dark outside.
    """
    plt = pyplot(style)
    p = np.asarray(points, dtype=np.float64)
    x = p - details.centre
    u = ray_direction(details, rotation, direction)
    v = _perpendicular(u)
    rs = float(details.small_radius)
    ext_pos = float(details.extension_pos[rotation, direction])
    ext_neg = float(details.extension_neg[rotation, direction])
    i_pos = int(details.index_pos[rotation, direction])
    i_neg = int(details.index_neg[rotation, direction])
    symmetric = bool(details.symmetric[rotation, direction])
    a, b = x @ u, x @ v
    fig, ax = plt.subplots(figsize=(6.4, 6.0), constrained_layout=True)
    ax.scatter(a, b, s=0.5, color="0.7", alpha=0.5, rasterized=True, label="cloud (projected)")
    for ext, index, sign in ((ext_pos, i_pos, 1.0), (ext_neg, i_neg, -1.0)):
        if index < 0:
            continue
        centre = x[index]
        inside = np.linalg.norm(x - centre, axis=1) <= rs
        ax.scatter(a[inside], b[inside], s=4, color="tab:blue",
                   label="points in the small sphere" if sign > 0 else None)
        ax.add_patch(plt.Circle((centre @ u, centre @ v), rs, fill=False, ec="tab:blue", lw=0.8))
        ax.scatter([centre @ u], [centre @ v], s=40, color="tab:red", zorder=5,
                   label="extension along the ray / its mirror" if sign > 0 else None)
    reach = 1.1 * float(details.radius)
    ax.plot([0, reach], [0, 0], color="black", lw=1.0, label="critical direction (solid)")
    ax.plot([0, -reach], [0, 0], color="black", lw=1.0, ls="--", label="mirror (dashed)")
    difference = ext_pos - ext_neg
    ax.add_patch(plt.Circle((0, 0), rs, fill=False, ec="tab:green" if symmetric else "black", lw=1.0, ls=":"))
    ax.scatter([difference], [0], s=60, marker="D", color="tab:green" if symmetric else "black", zorder=6,
               label=f"difference {difference:+.3f} l ({'inside' if symmetric else 'outside'} rs = {rs:.3f} l)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("along the ray u (l)")
    ax.set_ylabel("perpendicular v (l)")
    kind = "symmetric" if symmetric else "non-symmetric"
    ax.set_title(f"{title}\n{kind} direction {direction + 1} (rotation {np.rad2deg(details.angles_rad[rotation]):.0f}°)\n"
                 f"extensions {ext_pos:.3f} l and {ext_neg:.3f} l")
    ax.legend(loc="lower left", fontsize="x-small")
    save_figure(fig, outputs, style)

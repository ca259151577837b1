"""Contact sheet of the default dataset: one 3-D point-scatter panel per class (Section 3.5).

The dissertation shows its objects as 3-D scatter views of their point clouds (Figures 4.2 to
4.6). This figure does the same for one instance of every class, so a reader can check at a
glance that the procedural classes look like what they are named and have real-world sizes.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.atomic import atomic_write
from cloudsig.data.mesh import Mesh

__all__ = ["contact_sheet"]


def _sample_points(mesh: Mesh, n: int, rng: np.random.Generator) -> NDArray[np.float64]:
    """``n`` points uniform on the surface: area-weighted triangle choice, barycentric fold."""
    areas = mesh.triangle_areas()
    tri = rng.choice(len(areas), size=n, p=areas / areas.sum())
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1.0
    u[flip], v[flip] = 1.0 - u[flip], 1.0 - v[flip]
    a, b, c = (mesh.vertices[mesh.faces[tri, k]] for k in range(3))
    return a + u[:, None] * (b - a) + v[:, None] * (c - a)


def _panel_points(geometry: Any, n: int, rng: np.random.Generator) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The points drawn in a panel and the points that bound it.

    A mesh is sampled on its surface (``n`` points); a point cloud (a dataset of scans, as
    ModelNet's ``.pcd`` files) is drawn as it is, thinned at random to ``n`` points if larger.
    """
    if isinstance(geometry, Mesh):
        return _sample_points(geometry, n, rng), geometry.vertices
    points = np.asarray(geometry.points, dtype=np.float64)
    if len(points) <= n:
        return points, points
    return points[np.sort(rng.choice(len(points), size=n, replace=False))], points


def _size_label(extent: NDArray[np.float64]) -> str:
    """Bounding-box size in the most readable unit (mm below 10 cm, cm below 1 m, else m)."""
    biggest = float(extent.max())
    unit, factor = ("mm", 1e3) if biggest < 0.1 else (("cm", 1e2) if biggest < 1.0 else ("m", 1.0))
    return " x ".join(f"{x * factor:.3g}" for x in extent) + f" {unit}"


def contact_sheet(
    meshes_by_class: Mapping[str, Any],
    path_png: str | os.PathLike[str],
    path_pdf: str | os.PathLike[str] | None = None,
    points_per_object: int = 1500,
    seed: int = 0,
    columns: int = 10,
) -> None:
    """Draw one 3-D scatter panel per class (equal axis aspect, title = class and bbox size).

    ``meshes_by_class`` maps a class to a :class:`~cloudsig.data.mesh.Mesh` or a point cloud (any
    object with ``points``). Mesh points are sampled area-weighted with ``default_rng(seed)``. Writes the PNG
    (110 dpi) and, if given, a PDF, each atomically. Uses the Agg backend; nothing is shown.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not meshes_by_class:
        raise ValueError("contact_sheet needs at least one mesh")
    rng = np.random.default_rng(seed)
    names = list(meshes_by_class)
    cols = min(columns, len(names))
    rows = -(-len(names) // cols)
    fig = plt.figure(figsize=(2.6 * cols, 2.7 * rows))
    for k, name in enumerate(names):
        pts, bounds = _panel_points(meshes_by_class[name], points_per_object, rng)
        lo, hi = bounds.min(axis=0), bounds.max(axis=0)
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        ax.scatter(pts[:, 0], pts[:, 1], pts[:, 2], s=0.6, c=pts[:, 2], cmap="viridis",
                   depthshade=False, linewidths=0)  # fmt: skip
        center, half = (lo + hi) / 2, (hi - lo).max() / 2
        ax.set_xlim(center[0] - half, center[0] + half)
        ax.set_ylim(center[1] - half, center[1] + half)
        ax.set_zlim(center[2] - half, center[2] + half)
        ax.set_box_aspect((1, 1, 1))
        ax.view_init(elev=20, azim=-60)
        ax.set_axis_off()
        ax.set_title(f"{name}\n{_size_label(hi - lo)}", fontsize=8, pad=0)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.0, top=0.96, wspace=0.0, hspace=0.15)
    with atomic_write(path_png, "wb") as handle:
        fig.savefig(handle, format="png", dpi=110)
    if path_pdf is not None:
        with atomic_write(path_pdf, "wb") as handle:
            fig.savefig(handle, format="pdf")
    plt.close(fig)

"""Occupancy and depth images along the principal axes (beyond the dissertation).

The shape distributions of 4.3.5 are histograms of distances, angles, areas and volumes between
random points: they keep no trace of *where* on the object the mass lies. A view-based
descriptor in the spirit of the light-field descriptor (Chen et al., "On visual similarity
based 3D model retrieval", Eurographics 2003) keeps it: the cloud, centred, aligned on its
principal axes with the signs fixed by the third moment
(:func:`cloudsig.features.geometry.principal_axes`) and scaled into the cube ``[-1/2, 1/2]^3``
(:func:`cloudsig.features.geometry.normalize`), is projected on the three principal planes.
On each plane a ``grid`` x ``grid`` image of the square ``[-1/2, 1/2]^2`` holds, per cell,

- the *occupancy*: the share of the points that fall in it (the image sums to one), and
- the *depth*: the extent of those points along the third axis (0 for an empty cell),

so ``6 grid^2`` values in all, in the order plane (xy, xz, yz), image (occupancy, depth), row,
column. The alignment makes them invariant to translation, rotation and scale, up to the
sign choices when a third moment vanishes.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["PLANES", "view_document", "view_images", "view_names"]

#: The principal planes, as the axes each keeps (x: the axis of largest variance).
PLANES = (("xy", (0, 1, 2)), ("xz", (0, 2, 1)), ("yz", (1, 2, 0)))


def view_images(points: NDArray[np.float64], grid: int = 8) -> NDArray[np.float64]:
    """The occupancy and depth images of a cloud on its three principal planes (module doc).

    ``points`` is any (n, 3) cloud with at least two distinct points; it is normalized and
    aligned here. Returns ``6 grid^2`` values (:func:`view_names` names them).
    """
    from cloudsig.features.geometry import normalize

    if grid < 1:
        raise ValueError("grid must be >= 1")
    aligned = normalize(points, cube_side=1.0, align="pca")
    cells = np.clip(((aligned + 0.5) * grid).astype(np.int64), 0, grid - 1)
    images = []
    for _, (u, v, w) in PLANES:
        index = cells[:, u] * grid + cells[:, v]
        occupancy = np.bincount(index, minlength=grid * grid) / len(aligned)
        top = np.full(grid * grid, -np.inf)
        bottom = np.full(grid * grid, np.inf)
        np.maximum.at(top, index, aligned[:, w])
        np.minimum.at(bottom, index, aligned[:, w])
        depth = np.where(occupancy > 0, top - bottom, 0.0)
        images += [occupancy, depth]
    return np.concatenate(images)


def view_names(grid: int = 8) -> list[str]:
    """The attribute names of :func:`view_images`: ``view_<plane>_<occ|depth>_<row>_<col>``."""
    return [f"view_{plane}_{kind}_{r}_{c}" for plane, _ in PLANES for kind in ("occ", "depth")
            for r in range(grid) for c in range(grid)]


def view_document(points: NDArray[np.float64], params: Mapping[str, Any], digits: int | None) -> dict[str, Any]:
    """The ``views`` entry of a feature document: the grid and the images' values, rounded like
    every stored feature (:mod:`cloudsig.precision`)."""
    from cloudsig.precision import stored_value

    grid = int(params["grid"])
    return {"params": {"grid": grid}, "values": [stored_value(float(v), digits) for v in view_images(points, grid)]}

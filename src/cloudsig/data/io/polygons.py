"""Polygon faces to triangles, vectorized: what the OFF, PLY and OBJ readers share."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def fan_triangles(counts: NDArray[np.integer], indices: NDArray[np.integer]) -> NDArray[np.int64]:
    """Fan-triangulate polygons given as corner counts and their concatenated corner indices.

    Polygon ``p`` with corners ``i0 .. ik-1`` becomes the ``k - 2`` triangles ``(i0, ij, ij+1)``;
    polygons with fewer than three corners add nothing. ``indices`` must hold ``counts.sum()``
    values (the caller checks it).
    """
    counts = np.asarray(counts, dtype=np.int64)
    indices = np.asarray(indices, dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]]) if len(counts) else np.zeros(0, np.int64)
    n_triangles = np.maximum(counts - 2, 0)
    if not n_triangles.sum():
        return np.zeros((0, 3), np.int64)
    polygon = np.repeat(np.arange(len(counts)), n_triangles)
    first = np.concatenate([[0], np.cumsum(n_triangles)[:-1]])
    j = np.arange(int(n_triangles.sum())) - np.repeat(first, n_triangles) + 1
    base = starts[polygon]
    return np.column_stack([indices[base], indices[base + j], indices[base + j + 1]])

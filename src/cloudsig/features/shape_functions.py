"""Shape functions split by the surface: inside, outside or mixed (beyond the dissertation).

The dissertation's descriptors (4.3.5) are global distributions of distances, angles, areas and
volumes between random points. They do not say whether the line between two points runs through
the object or through the air beside it, which separates, for example, a mug from a glass of the
same size. The Ensemble of Shape Functions (ESF; Wohlkinger and Vincze, "Ensemble of shape
functions for 3D object classification", ROBIO 2011) adds that split. This module computes an
ESF-style descriptor on a voxel grid of the normalized cloud:

1. the cloud's points mark the occupied voxels of a ``grid``\\ :sup:`3` grid over the cube
   ``[-l/2, l/2]^3`` of :func:`cloudsig.features.geometry.normalize` (coarser for sparse clouds,
   :func:`effective_grid`); one dilation closes the gaps between the samples of a surface;
2. the empty voxels that a flood fill from the grid's border cannot reach are the interior, so
   the *solid* is the occupied voxels and the interior (ESF itself has only occupied and free
   voxels; this is the geometric reading recorded in docs/deviations.md);
3. for random triples of points, each of the three lines is *inside* when every voxel it passes
   (its two end voxels aside) is solid, *outside* when none is, and *mixed* otherwise; its
   *ratio* is the share of solid voxels along it;
4. ten histograms of ``bins`` bins each: the lines' lengths (D2), the angle at the triple's first
   point (A3, classed by the opposite line) and the square root of the triangle's area (D3,
   inside or outside when all three lines are, mixed otherwise), each split three ways and
   normalized over its three parts together, and the ratio of every line.

A convex solid's lines are all inside; two separate parts give outside and mixed lines.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.features.binning import bin_counts

__all__ = [
    "LINE_CLASSES",
    "SHAPE_FUNCTION_NAMES",
    "effective_grid",
    "line_classes",
    "shape_function_histograms",
    "shape_function_names",
    "solid_voxels",
]

#: How a line between two surface points lies: through the solid, through the air, or both.
LINE_CLASSES = ("in", "out", "mixed")

#: The ten histograms, in the order of the feature vector.
SHAPE_FUNCTION_NAMES = (
    *(f"D2_{c}" for c in LINE_CLASSES),
    *(f"A3_{c}" for c in LINE_CLASSES),
    *(f"D3_{c}" for c in LINE_CLASSES),
    "ratio",
)

#: Largest square root of a triangle's area inside the sphere of radius l/2: the equilateral
#: triangle inscribed in it, area (3 sqrt(3) / 4) (l/2)^2.
#: The object's random stream for the triples: after the ten descriptors' streams 0 to 9
#: (:func:`cloudsig.features.extraction.descriptor_seed`), so turning the shape functions on
#: changes no other feature.
SHAPE_FUNCTION_STREAM = 10

#: Lines classified at once (bounds the memory of the samples along them).
_LINES_PER_BLOCK = 8192

_SQRT_AREA_MAX = float(np.sqrt(3.0 * np.sqrt(3.0) / 16.0))


def effective_grid(grid: int, n_points: int) -> int:
    """The grid a cloud of ``n_points`` is voxelized on: ``grid``, but never finer than
    sqrt(n_points / 4) voxels a side (at least 4), so that a surface sampled that sparsely
    still closes after one dilation (1 024 points: 16 voxels; 10 000 points: 50)."""
    return int(max(4, min(int(grid), int(np.sqrt(n_points / 4.0)))))


def _voxel_index(points: NDArray[np.float64], grid: int, cube_side: float) -> NDArray[np.int64]:
    """Voxel of each point in the ``grid``^3 grid over ``[-l/2, l/2]^3`` (clipped to the grid)."""
    scaled = (np.asarray(points, dtype=np.float64) / cube_side + 0.5) * grid
    return np.clip(np.floor(scaled).astype(np.int64), 0, grid - 1)


def solid_voxels(points: NDArray[np.float64], grid: int, cube_side: float = 1.0) -> NDArray[np.bool_]:
    """The solid of a normalized cloud on a ``grid``^3 grid: the occupied voxels, dilated once
    (26 neighbours) to close the gaps between surface samples, and every empty voxel that a
    6-connected flood fill from outside the grid cannot reach (the interior)."""
    from scipy import ndimage

    occupied = np.zeros((grid + 2,) * 3, dtype=bool)  # one empty voxel of padding all round
    index = _voxel_index(points, grid, cube_side) + 1
    occupied[index[:, 0], index[:, 1], index[:, 2]] = True
    occupied = ndimage.binary_dilation(occupied, structure=np.ones((3, 3, 3), dtype=bool))
    empty_parts, _ = ndimage.label(~occupied)  # 6-connectivity
    exterior = empty_parts == empty_parts[0, 0, 0]  # the padding is always empty and connected
    return ~exterior[1:-1, 1:-1, 1:-1]


def line_classes(
    starts: NDArray[np.float64],
    ends: NDArray[np.float64],
    solid: NDArray[np.bool_],
    cube_side: float = 1.0,
) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Class (an index into :data:`LINE_CLASSES`) and solid ratio of each line ``starts[i]`` to
    ``ends[i]``.

    Each line is sampled at half-voxel steps (the same number of samples for every line, enough
    for the longest); samples closer than one voxel to either end are left out, since the end
    voxels are on the surface by construction. A line with no sample left (shorter than two
    voxels) lies on the surface: inside, ratio 1.
    """
    grid = solid.shape[0]
    voxel = cube_side / grid
    n_samples = 2 * grid  # half-voxel steps over the longest line, the sphere's diameter l
    t = (np.arange(n_samples) + 0.5) / n_samples
    classes = np.empty(len(starts), dtype=np.int64)
    ratio = np.empty(len(starts), dtype=np.float64)
    for first in range(0, len(starts), _LINES_PER_BLOCK):  # bounded memory: blocks of lines
        block = slice(first, first + _LINES_PER_BLOCK)
        delta = ends[block] - starts[block]
        length = np.sqrt(np.einsum("ij,ij->i", delta, delta))
        along = t[None, :] * length[:, None]
        kept = (along >= voxel) & (length[:, None] - along >= voxel)
        samples = starts[block, None, :] + t[None, :, None] * delta[:, None, :]
        index = _voxel_index(samples.reshape(-1, 3), grid, cube_side).reshape(len(delta), n_samples, 3)
        inside = solid[index[..., 0], index[..., 1], index[..., 2]]
        n_kept = kept.sum(axis=1)
        n_inside = (inside & kept).sum(axis=1)
        classes[block] = np.where(n_inside == n_kept, 0, np.where(n_inside == 0, 1, 2))
        ratio[block] = np.where(n_kept > 0, n_inside / np.maximum(n_kept, 1), 1.0)
    return classes, ratio


def _split_histogram(values: NDArray[np.float64], classes: NDArray[np.int64], bins: int,
                     upper: float) -> list[NDArray[np.float64]]:
    """Three histograms of ``values`` on ``[0, upper]``, one per class, normalized together so
    that all three sum to 1 (each part's mass is the share of its class)."""
    clipped = np.clip(values, 0.0, upper)
    parts = [bin_counts(clipped[classes == c], 0.0, upper, bins).astype(np.float64) for c in range(3)]
    total = max(len(values), 1)
    return [part / total for part in parts]


def shape_function_histograms(
    points: NDArray[np.float64],
    rng: np.random.Generator,
    n_triples: int = 20000,
    grid: int = 32,
    bins: int = 16,
    cube_side: float = 1.0,
) -> dict[str, NDArray[np.float64]]:
    """The ten ESF-style histograms (:data:`SHAPE_FUNCTION_NAMES`) of a normalized cloud.

    ``points`` are normalized into the sphere of radius ``cube_side / 2``
    (:func:`cloudsig.features.geometry.normalize`), so every length is in cube sides and the
    histograms do not depend on the object's size or position. ``n_triples`` random triples of
    distinct points give ``3 n_triples`` lines (D2 and ratio) and ``n_triples`` angles and areas.
    """
    from cloudsig.features.distributions import sample_tuples

    p = np.asarray(points, dtype=np.float64)
    solid = solid_voxels(p, effective_grid(grid, len(p)), cube_side)
    triples = sample_tuples(len(p), 3, n_triples, rng)
    a, b, c = (p[triples[:, k]] for k in range(3))
    starts = np.concatenate([a, b, c])
    ends = np.concatenate([b, c, a])
    classes, ratio = line_classes(starts, ends, solid, cube_side)
    lengths = np.linalg.norm(ends - starts, axis=1) / cube_side
    ab, bc, ca = np.split(classes, 3)
    u, v = b - a, c - a
    cosine = np.einsum("ij,ij->i", u, v) / np.maximum(np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1), 1e-300)
    angle = np.arccos(np.clip(cosine, -1.0, 1.0))
    sqrt_area = np.sqrt(0.5 * np.linalg.norm(np.cross(u, v), axis=1)) / cube_side
    triangle = np.where((ab == 0) & (bc == 0) & (ca == 0), 0, np.where((ab == 1) & (bc == 1) & (ca == 1), 1, 2))
    histograms = [
        *_split_histogram(lengths, classes, bins, 1.0),
        *_split_histogram(angle, bc, bins, float(np.pi)),
        *_split_histogram(sqrt_area, triangle, bins, _SQRT_AREA_MAX),
        bin_counts(np.clip(ratio, 0.0, 1.0), 0.0, 1.0, bins) / max(len(ratio), 1),
    ]
    return dict(zip(SHAPE_FUNCTION_NAMES, histograms, strict=True))


def shape_function_names(bins: int) -> list[str]:
    """Attribute names of the shape-function histograms: ``esf.<histogram>.<bin>``."""
    return [f"esf.{name}.{k}" for name in SHAPE_FUNCTION_NAMES for k in range(bins)]


def shape_function_document(
    points: NDArray[np.float64], params: Mapping[str, Any], object_seed: int, cube_side: float,
    digits: int | None,
) -> dict[str, Any]:
    """The ``shape_functions`` entry of a feature document: the parameters and the ten
    histograms' values (rounded like every stored feature), from the object's own seed."""
    from cloudsig.precision import stored_value

    histograms = shape_function_histograms(
        points, np.random.default_rng([int(object_seed), SHAPE_FUNCTION_STREAM]), int(params["n_triples"]), int(params["grid"]),
        int(params["bins"]), cube_side,
    )
    return {
        "params": {key: params[key] for key in ("n_triples", "grid", "bins")},
        "histograms": {name: [stored_value(float(v), digits) for v in values] for name, values in histograms.items()},
    }

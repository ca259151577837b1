"""Bounding box, size class and normalization of a point cloud (dissertation 4.3.2-4.3.4).

The feature-extraction flow (Fig. 4.1) runs, in order: bounding box (4.3.2), size
classification (4.3.3) on the box volume, normalization (4.3.4) - centre of geometry to the
origin, then one uniform scale into a fixed-size cube - and finally the descriptors (4.3.5).
Inputs are metres; only numpy is imported at module level.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cloudsig.catalog.descriptors import SIZE_CLASSES as CATALOG_SIZE_CLASSES
from cloudsig.errors import BadInputError, ConfigError

__all__ = [
    "SIZE_CLASSES",
    "DEFAULT_SIZE_THRESHOLDS_CM3",
    "as_points",
    "bounding_box",
    "bbox_volume_cm3",
    "size_class",
    "principal_axes",
    "normalize",
]

#: The five size classes of Table 4.2, smallest first.
SIZE_CLASSES: tuple[str, ...] = CATALOG_SIZE_CLASSES

#: Lower bounds (cm^3) of small, medium, large and very large (Table 4.2). A box volume ``v``
#: belongs to class ``i`` when ``thresholds[i-1] <= v < thresholds[i]`` (lower bound inclusive).
DEFAULT_SIZE_THRESHOLDS_CM3: tuple[float, ...] = (200.0, 1_000.0, 100_000.0, 10_000_000.0)

_CM3_PER_M3 = 1.0e6


def as_points(points: ArrayLike, source: str = "", min_points: int = 1) -> NDArray[np.float64]:
    """Return ``points`` as a C-contiguous ``(n, 3)`` float64 array, or raise.

    Raises
    ------
    BadInputError
        If the array is not ``(n, 3)``, has fewer than ``min_points`` rows, or holds a
        non-finite coordinate.
    """
    p = np.ascontiguousarray(points, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise BadInputError(source, f"points must have shape (n, 3), got {p.shape}")
    if p.shape[0] < min_points:
        raise BadInputError(source, f"need at least {min_points} point(s), got {p.shape[0]}")
    if not np.isfinite(p).all():
        raise BadInputError(source, "points contain NaN or infinite coordinates")
    return p


def bounding_box(points: ArrayLike, source: str = "") -> NDArray[np.float64]:
    """Axis-aligned bounding box ``[length, width, height]`` of a cloud (4.3.2).

    Length, width and height are the extents (max - min) along x, y and z of the cloud *as
    given* (no re-orientation), in the cloud's units.

    Returns
    -------
    ndarray, shape (3,)
    """
    p = as_points(points, source)
    return p.max(axis=0) - p.min(axis=0)


def bbox_volume_cm3(bbox_m: ArrayLike) -> float:
    """Volume in cm^3 of a box whose three side lengths are given in metres (4.3.3)."""
    b = np.asarray(bbox_m, dtype=np.float64).reshape(3)
    return float(np.prod(b) * _CM3_PER_M3)


def size_class(
    volume_cm3: float,
    thresholds: tuple[float, ...] | list[float] = DEFAULT_SIZE_THRESHOLDS_CM3,
) -> str:
    """Size class of a box volume in cm^3 (Table 4.2, 4.3.3).

    very small < 200 <= small < 1 000 <= medium < 100 000 <= large < 10^7 <= very large.
    Lower bounds are inclusive; volumes above the table's 5 * 10^7 are still very large.

    Raises
    ------
    ConfigError
        If ``thresholds`` is not four strictly increasing positive numbers.
    ValueError
        If ``volume_cm3`` is negative or not finite.
    """
    t = np.asarray(thresholds, dtype=np.float64)
    if t.shape != (len(SIZE_CLASSES) - 1,) or not np.all(np.isfinite(t)):
        raise ConfigError("size_thresholds_cm3", f"need {len(SIZE_CLASSES) - 1} finite numbers")
    if t[0] <= 0 or np.any(np.diff(t) <= 0):
        raise ConfigError("size_thresholds_cm3", "thresholds must be positive and increasing")
    v = float(volume_cm3)
    if not np.isfinite(v) or v < 0:
        raise ValueError(f"volume must be a finite non-negative number, got {volume_cm3!r}")
    return SIZE_CLASSES[int(np.searchsorted(t, v, side="right"))]


def principal_axes(centred: NDArray[np.float64]) -> NDArray[np.float64]:
    """Proper rotation whose rows are the principal axes of a centred cloud (for 4.3.4).

    Rows are eigenvectors of the covariance sorted by decreasing eigenvalue. The signs of the
    first two axes make the third central moment of the coordinate along them non-negative
    (ties at zero: the largest-magnitude component of the axis is made positive); the third
    axis is their cross product, so ``det = +1``. ``centred @ R.T`` gives the aligned cloud.
    """
    cov = centred.T @ centred / max(len(centred), 1)
    _, vecs = np.linalg.eigh(cov)  # ascending eigenvalues, columns
    axes = vecs[:, ::-1].T.copy()  # rows, decreasing eigenvalue
    coords = centred @ axes[:2].T
    skew = np.einsum("ij,ij,ij->j", coords, coords, coords)
    scale = np.abs(coords).max(initial=0.0) ** 3 * len(centred)
    for k in range(2):
        if abs(skew[k]) <= 1e-12 * scale:  # no skew: fix the sign on the axis itself
            flip = axes[k, np.argmax(np.abs(axes[k]))] < 0
        else:
            flip = skew[k] < 0
        if flip:
            axes[k] = -axes[k]
    axes[2] = np.cross(axes[0], axes[1])
    return axes


def normalize(
    points: ArrayLike,
    cube_side: float = 1.0,
    align: Literal["none", "pca"] = "none",
    source: str = "",
) -> NDArray[np.float64]:
    """Normalize a cloud: centre of geometry to the origin, one uniform scale (4.3.4).

    Steps: (1) CoG = arithmetic mean of the points; (2) translate the CoG to the origin;
    (3) scale uniformly into the fixed cube ``[-l/2, l/2]^3`` (``l = cube_side``). The scale
    makes the enclosing sphere centred at the CoG (radius = largest distance to the CoG) the
    sphere inscribed in the cube, radius ``l/2``; the cloud then fits the cube and the scale
    factor does not depend on the cloud's orientation (see docs/deviations.d/features.md).

    With ``align="pca"`` the centred cloud is first rotated onto its principal axes
    (:func:`principal_axes`), largest variance along x.

    Raises
    ------
    BadInputError
        If the points are invalid or all identical (radius 0).
    """
    if not (np.isfinite(cube_side) and cube_side > 0):
        raise ConfigError("cube_side", f"must be a positive number, got {cube_side!r}")
    if align not in ("none", "pca"):
        raise ConfigError("align", f"must be 'none' or 'pca', got {align!r}")
    p = as_points(points, source)
    centred = p - p.mean(axis=0)
    radius = float(np.sqrt(np.einsum("ij,ij->i", centred, centred).max()))
    magnitude = float(np.abs(p).max())
    if radius <= 1e-12 * magnitude or radius == 0.0:
        raise BadInputError(source, "all points identical: cannot normalize")
    if align == "pca":
        centred = centred @ principal_axes(centred).T
    return centred * (0.5 * cube_side / radius)

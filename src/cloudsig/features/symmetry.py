"""Spherical ray-based degree of symmetry (dissertation 4.3.5, "Degree of Symmetricity").

Rays leave the centre of geometry (CoG) along 13 critical directions of a cube (Fig. 4.64)
and their 13 mirrors. Along each ray the extension of the cloud is the largest distance to the
CoG among the points that lie within a small radius ``rs`` of the ray (steps 1-3); a direction
counts as symmetric when its extension and its mirror's differ by at most ``rs`` (steps 4-6).
The degree is the number of symmetric directions (0..13, step 7), averaged over copies of the
cloud rotated about the CoG (steps 8-9). Only numpy is imported at module level.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cloudsig.errors import BadInputError, ConfigError
from cloudsig.features.geometry import as_points
from cloudsig.rotations import axis_angle_matrix as rotation_matrix

__all__ = [
    "CRITICAL_DIRECTIONS",
    "ROTATION_AXIS",
    "SymmetryDetails",
    "rotation_matrix",
    "symmetry_details",
    "degree_of_symmetry",
]


def _critical_directions() -> NDArray[np.float64]:
    faces = np.eye(3)
    edges = np.array(
        [[1, 1, 0], [1, -1, 0], [1, 0, 1], [1, 0, -1], [0, 1, 1], [0, 1, -1]], dtype=np.float64
    ) / np.sqrt(2.0)
    corners = np.array(
        [[1, 1, 1], [1, 1, -1], [1, -1, 1], [1, -1, -1]], dtype=np.float64
    ) / np.sqrt(3.0)
    d = np.vstack([faces, edges, corners])
    d.setflags(write=False)
    return d


#: The 13 critical directions of Fig. 4.64 (unit rows): 3 face normals, 6 edge diagonals and 4
#: body diagonals of a cube. Their mirrors are ``-CRITICAL_DIRECTIONS``.
CRITICAL_DIRECTIONS: NDArray[np.float64] = _critical_directions()

#: Axis of the step-8 rotations: (1, 2, 3)/sqrt(14), so every rotation moves all coordinates.
ROTATION_AXIS: NDArray[np.float64] = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)
ROTATION_AXIS.setflags(write=False)


@dataclass(frozen=True, eq=False)
class SymmetryDetails:
    """Per-rotation, per-direction results of the spherical ray-based symmetry analysis.

    Attributes
    ----------
    degree : float
        Average over rotations of the number of symmetric directions (step 9).
    per_rotation : ndarray (k,)
        Number of symmetric directions for each rotation (step 7).
    angles_rad : ndarray (k,)
        Rotation angles about :data:`ROTATION_AXIS` (step 8).
    radius : float
        Enclosing-sphere radius ``R`` (largest distance to the CoG).
    small_radius : float
        ``rs = sphere_fraction * R``: the ray tube radius and the symmetry tolerance.
    extension_pos, extension_neg : ndarray (k, 13)
        Extension along ``u`` and along its mirror ``-u`` (0 where no point is near the ray).
    index_pos, index_neg : ndarray (k, 13) int
        Index of the point giving the extension, ``-1`` where there is none.
    symmetric : ndarray (k, 13) bool
        ``|extension_pos - extension_neg| <= small_radius`` (steps 5-6).
    centre : ndarray (3,)
        CoG the rotations are about.
    """

    degree: float
    per_rotation: NDArray[np.float64]
    angles_rad: NDArray[np.float64]
    radius: float
    small_radius: float
    extension_pos: NDArray[np.float64]
    extension_neg: NDArray[np.float64]
    index_pos: NDArray[np.int64]
    index_neg: NDArray[np.int64]
    symmetric: NDArray[np.bool_]
    centre: NDArray[np.float64]


_CHUNK = 1 << 15


def _ray_extensions(
    x: NDArray[np.float64],
    dist: NDArray[np.float64],
    d2: NDArray[np.float64],
    dirs: NDArray[np.float64],
    rs: float,
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.float64], NDArray[np.int64]]:
    """Largest distance (and its point index) near each ray ``dirs`` and each mirror ``-dirs``.

    Returns ``(best_pos, index_pos, best_neg, index_neg)``, best ``-1`` where no point is near.
    Points count when their projection on the ray is positive and their perpendicular
    distance to it is at most ``rs`` (steps 1-3). Both signs share one projection and one
    perpendicular test (the mirror's projection is the exact negation). Chunked over points
    to bound memory.
    """
    n_dirs = dirs.shape[0]
    best = {+1: np.full(n_dirs, -1.0), -1: np.full(n_dirs, -1.0)}
    index = {+1: np.zeros(n_dirs, dtype=np.int64), -1: np.zeros(n_dirs, dtype=np.int64)}
    cols = np.arange(n_dirs)
    rs2 = rs * rs
    for start in range(0, len(x), _CHUNK):
        sl = slice(start, start + _CHUNK)
        proj = x[sl] @ dirs.T  # (m, 13 k)
        tube = (d2[sl, None] - proj * proj) <= rs2
        dist_col = dist[sl, None]
        for sign, side in ((+1, proj > 0), (-1, proj < 0)):
            score = np.where(side & tube, dist_col, -1.0)
            i = score.argmax(axis=0)
            s = score[i, cols]
            better = s > best[sign]
            best[sign][better] = s[better]
            index[sign][better] = i[better] + start
    return best[+1], index[+1], best[-1], index[-1]


def symmetry_details(
    points: ArrayLike,
    sphere_fraction: float = 0.05,
    rotation_deg: float = 15.0,
    n_rotations: int = 4,
    source: str = "",
) -> SymmetryDetails:
    """Spherical ray-based degree of symmetry with all intermediate results (4.3.5).

    For rotation ``k = 0 .. n_rotations-1`` the cloud is rotated by ``k * rotation_deg``
    about :data:`ROTATION_AXIS` through the CoG (equivalently the 26 rays are rotated the
    other way). For each critical direction ``u`` and its mirror: points with positive
    projection on the ray and perpendicular distance ``<= rs`` to it are "near the ray"; the
    largest distance to the CoG among them is the extension (0 if there is none). ``u``
    counts when the two extensions differ by at most ``rs``.

    Raises
    ------
    BadInputError
        Invalid points or all points identical (R = 0).
    """
    if not (np.isfinite(sphere_fraction) and 0 < sphere_fraction < 1):
        raise ConfigError("sphere_fraction", f"must be in (0, 1), got {sphere_fraction!r}")
    if not np.isfinite(rotation_deg):
        raise ConfigError("rotation_deg", f"must be finite, got {rotation_deg!r}")
    if int(n_rotations) != n_rotations or n_rotations < 1:
        raise ConfigError("n_rotations", f"must be a positive integer, got {n_rotations!r}")
    p = as_points(points, source)
    centre = p.mean(axis=0)
    x = p - centre
    d2 = np.einsum("ij,ij->i", x, x)
    radius = float(np.sqrt(d2.max()))
    if radius <= 1e-12 * float(np.abs(p).max()) or radius == 0.0:
        raise BadInputError(source, "all points identical: no symmetry to measure")
    rs = sphere_fraction * radius
    dist = np.sqrt(d2)

    k = int(n_rotations)
    angles = np.deg2rad(rotation_deg) * np.arange(k)
    # Rotating the cloud by R equals rotating the rays by R^T: u_rot = R^T u, i.e. rows U @ R.
    dirs = np.concatenate([CRITICAL_DIRECTIONS @ rotation_matrix(ROTATION_AXIS, a) for a in angles])
    best_pos, idx_pos, best_neg, idx_neg = _ray_extensions(x, dist, d2, dirs, rs)
    ext_pos = np.maximum(best_pos, 0.0).reshape(k, 13)
    ext_neg = np.maximum(best_neg, 0.0).reshape(k, 13)
    index_pos = np.where(best_pos < 0, -1, idx_pos).reshape(k, 13)
    index_neg = np.where(best_neg < 0, -1, idx_neg).reshape(k, 13)
    symmetric = np.abs(ext_pos - ext_neg) <= rs
    per_rotation = symmetric.sum(axis=1).astype(np.float64)
    return SymmetryDetails(
        degree=float(per_rotation.mean()),
        per_rotation=per_rotation,
        angles_rad=angles,
        radius=radius,
        small_radius=rs,
        extension_pos=ext_pos,
        extension_neg=ext_neg,
        index_pos=index_pos.astype(np.int64),
        index_neg=index_neg.astype(np.int64),
        symmetric=symmetric,
        centre=centre,
    )


def degree_of_symmetry(
    points: ArrayLike,
    sphere_fraction: float = 0.05,
    rotation_deg: float = 15.0,
    n_rotations: int = 4,
    return_details: bool = False,
    source: str = "",
) -> float | SymmetryDetails:
    """Degree of symmetry in [0, 13] of a (normalized) cloud (4.3.5, steps 1-9).

    Returns the average over ``n_rotations`` rotations of the number of the 13 critical
    directions whose extension equals its mirror's within ``sphere_fraction * R``; with
    ``return_details=True`` the full :class:`SymmetryDetails` instead. The result is invariant
    to translation and uniform scale (the CoG and ``R`` are taken from the cloud itself).
    """
    details = symmetry_details(points, sphere_fraction, rotation_deg, n_rotations, source)
    return details if return_details else details.degree

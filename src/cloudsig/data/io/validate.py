"""Validation of loaded geometry: :func:`validate_mesh` and :func:`validate_points`."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError
from cloudsig.pointsets import has_distinct_points

#: Largest coordinate (metres) accepted: squared distances, areas and cubed volumes of larger
#: coordinates overflow float64, so every descriptor would be infinite or NaN.
MAX_COORDINATE = 1e100


def _check_coordinates(coords: NDArray[np.float64], source: str, what: str) -> None:
    if coords.ndim != 2 or coords.shape[1] != 3:
        raise BadInputError(source, f"{what} must have shape (n, 3), got {coords.shape}")
    if len(coords) == 0:
        raise BadInputError(source, f"empty: no {what}")
    finite = np.isfinite(coords).all(axis=1)
    if not finite.all():
        raise BadInputError(
            source, f"{int((~finite).sum())} {what} have NaN or infinite coordinates"
        )
    largest = float(np.abs(coords).max())
    if largest > MAX_COORDINATE:
        raise BadInputError(
            source,
            f"coordinates too large: |coordinate| up to {largest:.3g} m, above {MAX_COORDINATE:.0e} m "
            "(distances, areas and volumes would overflow)",
        )


def validate_mesh(mesh: Mesh, source: str) -> None:
    """Raise :class:`BadInputError` if ``mesh`` cannot be sampled into a cloud (Section 3.2).

    Checks: vertices present, finite coordinates, faces present, face indices in range, positive
    total surface area (relative to the bounding box, so that a collapsed mesh is caught too).
    """
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    faces = np.asarray(mesh.faces)
    _check_coordinates(vertices, source, "vertices")
    if len(faces) == 0:
        raise BadInputError(source, "mesh has no faces")
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise BadInputError(
            source,
            f"face indices out of range: [{int(faces.min())}, {int(faces.max())}] "
            f"for {len(vertices)} vertices",
        )
    area = mesh.area()
    diagonal = float(np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0)))
    if not np.isfinite(area) or area <= 1e-12 * diagonal**2:
        raise BadInputError(source, "zero total surface area (all faces degenerate)")


#: Points within this fraction of the cloud's extent from one line count as collinear (the
#: same tolerance as the dihedral's collinearity test in :mod:`cloudsig.features.distributions`).
_COLLINEAR_TOLERANCE = 1e-10


def _collinear(points: NDArray[np.float64], chunk: int = 1 << 20) -> bool:
    """True if every point lies on the line through ``points[0]`` and the point farthest from it.

    Chunked, so a multi-million-point cloud needs no full-size temporary arrays.
    """
    a = points[0]
    far, far_d2 = a, 0.0
    for start in range(0, len(points), chunk):
        r = points[start : start + chunk] - a
        d2 = np.einsum("ij,ij->i", r, r)
        i = int(np.argmax(d2))
        if d2[i] > far_d2:
            far, far_d2 = points[start + i], float(d2[i])
    length = float(np.sqrt(far_d2))
    if length == 0.0:
        return True
    u = (far - a) / length
    limit = (_COLLINEAR_TOLERANCE * length) ** 2
    for start in range(0, len(points), chunk):
        r = points[start : start + chunk] - a
        perp = r - np.outer(r @ u, u)
        if np.einsum("ij,ij->i", perp, perp).max() > limit:
            return False
    return True


def validate_points(points: NDArray[np.floating], source: str) -> None:
    """Raise :class:`BadInputError` if ``points`` is not a usable cloud.

    Checks: shape (n, 3), not empty, finite coordinates, at least 4 distinct points (the fewest
    that span a volume; the V1/V2 descriptors of Chapter 4 need tetrahedra), not all on one
    line (the torsion descriptors T1/T2 of 4.3.5 are undefined for every tuple of a collinear
    cloud). Coplanar clouds are valid: their volumes are all zero, a defined result.
    """
    pts = np.asarray(points, dtype=np.float64)
    _check_coordinates(pts, source, "points")
    if not has_distinct_points(pts, 4):
        raise BadInputError(source, "fewer than 4 distinct points")
    if _collinear(pts):
        raise BadInputError(source, "all points are collinear (torsion descriptors T1, T2 undefined)")

"""Turning meshes into point clouds, and clouds into clouds of a fixed size (Sections 3.2 and 3.5).

Section 3.2: meshes from non-laser scanners and from 3D modelling packages are converted into
point clouds ("information removal, simplification"); Section 3.5 keeps "only 3D point
coordinates". The dissertation does not say how the surface is sampled; we offer an
area-weighted uniform sampler and a blue-noise (Poisson-disk-like) sampler, both seeded by an
explicit :class:`numpy.random.Generator` and fully vectorized. scipy is imported lazily.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError

__all__ = ["SAMPLING_METHODS", "resample_points", "sample_surface"]

SAMPLING_METHODS = ("uniform", "poisson")

#: Candidates drawn per output point by the "poisson" method before elimination.
POISSON_OVERSAMPLING = 5
#: Exponent of Yuksel's (2015) weight function (his recommended alpha = 8).
_ALPHA = 8.0


def _uniform(mesh: Mesh, n_points: int, rng: np.random.Generator) -> NDArray[np.float64]:
    """Area-weighted face choice + uniform barycentric coordinates (the square-root trick)."""
    areas = mesh.triangle_areas()
    total = float(areas.sum())
    if not np.isfinite(total) or total <= 0.0:
        raise BadInputError("mesh", "cannot sample a surface of zero area")
    cdf = np.cumsum(areas)
    # Inverse-CDF face choice: exact area weighting without rng.choice's normalization check.
    face = np.minimum(
        np.searchsorted(cdf, rng.random(n_points) * cdf[-1], side="right"), len(areas) - 1
    )
    r1, r2 = rng.random((2, n_points))
    s = np.sqrt(r1)
    a, b, c = (mesh.vertices[mesh.faces[face, k]] for k in range(3))
    return (1.0 - s)[:, None] * a + (s * (1.0 - r2))[:, None] * b + (s * r2)[:, None] * c


def _eliminate(
    candidates: NDArray[np.float64], n_points: int, area: float, rng: np.random.Generator
) -> NDArray[np.float64]:
    """Weighted sample elimination (Yuksel 2015) down to ``n_points``, in parallel rounds.

    Each candidate's weight is ``sum_j (1 - d_ij / 2r)^8`` over neighbours within ``2r``, with
    ``r = sqrt(A / (2 sqrt(3) N))`` the radius of a hexagonal packing of ``N`` disks on area ``A``.
    Yuksel removes the heaviest sample one at a time; to stay vectorized we remove, per round,
    every alive sample that is heavier than all its alive neighbours (an independent set, so the
    removals do not interact), then recompute weights; the last round removes only the heaviest
    of those. Ties are broken by a random priority drawn from ``rng``, so the result is fixed by it.
    """
    from scipy.spatial import cKDTree

    n = len(candidates)
    radius2 = 2.0 * np.sqrt(area / (2.0 * np.sqrt(3.0) * n_points))
    pairs = cKDTree(candidates).query_pairs(radius2, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    w = (1.0 - np.linalg.norm(candidates[i] - candidates[j], axis=1) / radius2) ** _ALPHA
    # Symmetric edge list (both directions).
    src = np.concatenate([i, j])
    dst = np.concatenate([j, i])
    ew = np.concatenate([w, w])
    tiebreak = rng.random(n) * 1e-12
    alive = np.ones(n, dtype=bool)
    excess = n - n_points
    while excess > 0:
        keep = alive[src] & alive[dst]
        src, dst, ew = src[keep], dst[keep], ew[keep]
        weight = np.bincount(src, weights=ew, minlength=n) + tiebreak
        weight[~alive] = -np.inf
        neighbour_max = np.full(n, -np.inf)
        np.maximum.at(neighbour_max, src, weight[dst])
        candidates_mask = alive & (weight > neighbour_max)
        chosen = np.flatnonzero(candidates_mask)
        if chosen.size > excess:
            chosen = chosen[np.argsort(-weight[chosen], kind="stable")[:excess]]
        alive[chosen] = False
        excess -= chosen.size
    return candidates[alive]


def sample_surface(
    mesh: Mesh, n_points: int, rng: np.random.Generator, method: str = "uniform"
) -> NDArray[np.float64]:
    """Sample ``n_points`` points on the surface of ``mesh`` (metres, (n, 3) float64).

    Implements the mesh-to-cloud conversion of Section 3.2. ``"uniform"``: each point falls on a
    face chosen with probability proportional to its area, at uniform barycentric coordinates
    (``u = 1 - sqrt(r1)``, ``v = sqrt(r1)(1 - r2)``, ``w = sqrt(r1) r2``), i.e. uniform density on
    the surface. ``"poisson"``: blue-noise samples (no two points much closer than the mean
    spacing, like Poisson-disk sampling): ``POISSON_OVERSAMPLING * n_points`` uniform candidates
    thinned by weighted sample elimination (Yuksel 2015). Both are determined by ``rng``.
    """
    if method not in SAMPLING_METHODS:
        raise ValueError(
            f"unknown sampling method {method!r}; allowed: {', '.join(SAMPLING_METHODS)}"
        )
    if n_points < 0:
        raise ValueError("n_points must be non-negative")
    if len(mesh.faces) == 0:
        raise BadInputError("mesh", "cannot sample a mesh with no faces")
    if n_points == 0:
        return np.zeros((0, 3))
    if method == "uniform":
        return _uniform(mesh, n_points, rng)
    candidates = _uniform(mesh, POISSON_OVERSAMPLING * n_points, rng)
    return _eliminate(candidates, n_points, mesh.area(), rng)


def resample_points(
    points: NDArray[np.floating], n_points: int | None, rng: np.random.Generator
) -> NDArray[np.float64]:
    """Bring a cloud to exactly ``n_points`` points (or leave it as is when ``n_points`` is None).

    More points than wanted: a uniform random subset without replacement (original order kept).
    Fewer: every point is kept and the shortfall is filled by points drawn with replacement, i.e.
    some points are duplicated; no new positions are invented (a cloud carries no surface to
    interpolate on). The result is determined by ``rng``.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    if n_points is None or n_points == len(pts):
        return pts.copy()
    if n_points < 0:
        raise ValueError("n_points must be non-negative")
    if len(pts) == 0:
        raise BadInputError("points", "cannot resample an empty cloud")
    if n_points < len(pts):
        return pts[np.sort(rng.choice(len(pts), size=n_points, replace=False))]
    extra = rng.integers(0, len(pts), size=n_points - len(pts))
    return np.concatenate([pts, pts[extra]])

"""Triangle-mesh building blocks for the procedural default dataset (dissertation Section 3.5).

The dissertation collects 300 objects of 50 classes from CAD models and scans (Section 3.5,
Table 3.1). We cannot redistribute those models, so :mod:`cloudsig.data.generator` assembles every
object from the primitives of this module: boxes, frusta, spheres, tori, surfaces of revolution,
extruded outlines and tubes swept along polylines. Every builder returns a
:class:`cloudsig.data.mesh.Mesh` in metres whose faces are oriented outwards (counter-clockwise seen
from outside), so closed parts enclose a positive signed volume. Index arrays are built with
vectorized numpy; the only Python loops run over a polygon's ears (ear clipping) or, for a
non-planar tube, over the polyline's points (parallel transport), both a few dozen at most.

Conventions: the revolution axis and the "up" axis is ``z``. Revolved parts start at the lowest
profile point; ``cylinder``/``frustum`` span ``z`` in ``[0, height]``; ``box``, ``sphere``,
``capsule`` and ``torus`` are centred on the origin unless a centre is given.

The extruded outlines (:func:`extrude`, :func:`triangulate_polygon`, :func:`rounded_rectangle`,
:func:`ellipse_outline`) live in :mod:`cloudsig.data.outlines`; this module re-exports them.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cloudsig.data.mesh import Mesh
from cloudsig.data.outlines import (
    _EPS,
    ellipse_outline,
    extrude,
    rounded_rectangle,
    triangulate_polygon,
)
from cloudsig.rotations import axis_angle_matrix as rotation_matrix
from cloudsig.rotations import quaternion_matrix

__all__ = [
    "box",
    "boxes",
    "capsule",
    "cone",
    "cylinder",
    "cylinder_between",
    "ellipse_outline",
    "ellipsoid",
    "extrude",
    "frustum",
    "icosphere",
    "random_rotation",
    "revolve",
    "rotation_from_z",
    "rotation_matrix",
    "rounded_rectangle",
    "signed_volume",
    "sphere",
    "superellipsoid",
    "torus",
    "triangulate_polygon",
    "tube",
]


# --------------------------------------------------------------------------------------------
# Rotations
# --------------------------------------------------------------------------------------------
def rotation_from_z(direction: ArrayLike) -> NDArray[np.float64]:
    """Proper rotation that maps the ``+z`` axis onto the unit vector of ``direction``."""
    d = np.asarray(direction, dtype=np.float64)
    d = d / np.linalg.norm(d)
    z = np.array([0.0, 0.0, 1.0])
    axis = np.cross(z, d)
    s = np.linalg.norm(axis)
    if s < 1e-9:
        return np.eye(3) if d[2] > 0 else np.diag([1.0, -1.0, -1.0])
    return rotation_matrix(axis, float(np.arctan2(s, d @ z)))


def random_rotation(rng: np.random.Generator) -> NDArray[np.float64]:
    """A rotation drawn uniformly from SO(3) (Haar measure).

    A normalized 4-D standard Gaussian vector is a uniform unit quaternion, and the map from
    unit quaternions to rotations preserves the uniform measure (Shoemake 1992). The
    dissertation's objects appear "with different orientations" (Section 3.5).
    """
    q = rng.standard_normal(4)
    w, x, y, z = q / np.linalg.norm(q)  # drawn scalar first, so a seed keeps its rotation
    return quaternion_matrix((x, y, z, w), normalized=True)


def signed_volume(mesh: Mesh) -> float:
    """Enclosed volume (m^3) by the divergence theorem; positive for outward-oriented faces."""
    a, b, c = (mesh.vertices[mesh.faces[:, k]] for k in range(3))
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


# --------------------------------------------------------------------------------------------
# Boxes
# --------------------------------------------------------------------------------------------
_BOX_CORNERS = np.array(
    [[x, y, z] for z in (-0.5, 0.5) for y in (-0.5, 0.5) for x in (-0.5, 0.5)], dtype=np.float64
)
# Outward-oriented triangles of the unit cube whose corners are ordered as above.
_BOX_FACES = np.array(
    [
        [0, 2, 1], [1, 2, 3],  # z = -0.5
        [4, 5, 6], [5, 7, 6],  # z = +0.5
        [0, 1, 4], [1, 5, 4],  # y = -0.5
        [2, 6, 3], [3, 6, 7],  # y = +0.5
        [0, 4, 2], [2, 4, 6],  # x = -0.5
        [1, 3, 5], [3, 7, 5],  # x = +0.5
    ],
    dtype=np.int64,
)  # fmt: skip


def boxes(centers: ArrayLike, sizes: ArrayLike) -> Mesh:
    """Many axis-aligned boxes in one mesh: ``centers`` (n, 3), ``sizes`` (n, 3) or (3,)."""
    c = np.atleast_2d(np.asarray(centers, dtype=np.float64))
    s = np.broadcast_to(np.asarray(sizes, dtype=np.float64), c.shape)
    verts = c[:, None, :] + s[:, None, :] * _BOX_CORNERS[None, :, :]
    faces = _BOX_FACES[None, :, :] + 8 * np.arange(len(c))[:, None, None]
    return Mesh(verts.reshape(-1, 3), faces.reshape(-1, 3))


def box(size: ArrayLike, center: ArrayLike = (0.0, 0.0, 0.0)) -> Mesh:
    """Axis-aligned box with edge lengths ``size`` (sx, sy, sz) centred at ``center``."""
    return boxes(np.asarray(center, dtype=np.float64)[None, :], size)


# --------------------------------------------------------------------------------------------
# Surfaces of revolution and their special cases
# --------------------------------------------------------------------------------------------
def _compact(vertices: NDArray[np.float64], faces: NDArray[np.int64]) -> Mesh:
    """Drop faces with a repeated index and the vertices no face uses, then re-index."""
    keep = (
        (faces[:, 0] != faces[:, 1]) & (faces[:, 1] != faces[:, 2]) & (faces[:, 0] != faces[:, 2])
    )
    faces = faces[keep]
    used, inverse = np.unique(faces.ravel(), return_inverse=True)
    return Mesh(vertices[used], inverse.reshape(-1, 3))


def _ring_faces(n_rings: int, segments: int, closed_rings: bool = False) -> NDArray[np.int64]:
    """Two triangles per quad between consecutive rings of ``segments`` vertices each.

    Vertex ``(i, j)`` has index ``i * segments + j``; the angle ``j`` wraps around. With
    ``closed_rings`` the last ring is joined back to the first (a torus-like sweep).
    """
    i = np.arange(n_rings if closed_rings else n_rings - 1)
    j = np.arange(segments)
    ii, jj = np.meshgrid(i, j, indexing="ij")
    i1 = (ii + 1) % n_rings
    j1 = (jj + 1) % segments
    a = ii * segments + jj
    b = ii * segments + j1
    c = i1 * segments + j1
    d = i1 * segments + jj
    return np.concatenate([np.stack([a, b, c], -1), np.stack([a, c, d], -1)], axis=-1).reshape(
        -1, 3
    )


def revolve(
    profile: ArrayLike,
    segments: int = 32,
    cap_start: bool = True,
    cap_end: bool = True,
) -> Mesh:
    """Surface of revolution of a 2-D profile ``(r, z)`` (k, 2) about the ``z`` axis.

    Walk the profile with the solid on the left (e.g. from the bottom centre outwards, up the
    side, back to the top centre) for outward faces. Profile points with ``r == 0`` become a
    single pole vertex. If an end of the profile lies off the axis, ``cap_start`` / ``cap_end``
    close it with a flat disc.
    """
    p = np.asarray(profile, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 2 or len(p) < 2:
        raise ValueError("profile must be (k, 2) with k >= 2")
    r = np.maximum(p[:, 0], 0.0)
    z = p[:, 1]
    k = len(p)
    theta = 2.0 * np.pi * np.arange(segments) / segments
    verts = np.stack(
        [
            (r[:, None] * np.cos(theta)[None, :]),
            (r[:, None] * np.sin(theta)[None, :]),
            np.broadcast_to(z[:, None], (k, segments)),
        ],
        axis=-1,
    ).reshape(-1, 3)
    faces = _ring_faces(k, segments)
    # Weld each on-axis ring into its first vertex (pole).
    remap = np.arange(k * segments).reshape(k, segments)
    pole = r <= 1e-12
    remap[pole] = remap[pole, :1]
    faces = remap.ravel()[faces]
    extra_v: list[NDArray[np.float64]] = []
    extra_f: list[NDArray[np.int64]] = []
    n = len(verts)
    j = np.arange(segments)
    j1 = (j + 1) % segments
    if cap_start and not pole[0]:
        extra_v.append(np.array([[0.0, 0.0, z[0]]]))
        extra_f.append(np.stack([np.full(segments, n), j1, j], -1))
        n += 1
    if cap_end and not pole[-1]:
        base = (k - 1) * segments
        extra_v.append(np.array([[0.0, 0.0, z[-1]]]))
        extra_f.append(np.stack([np.full(segments, n), base + j, base + j1], -1))
    if extra_v:
        verts = np.concatenate([verts, *extra_v])
        faces = np.concatenate([faces, *extra_f])
    return _compact(verts, faces)


def frustum(
    r_bottom: float, r_top: float, height: float, segments: int = 32, capped: bool = True
) -> Mesh:
    """Truncated cone about ``z`` from radius ``r_bottom`` at ``z=0`` to ``r_top`` at ``height``."""
    profile = [[r_bottom, 0.0], [r_top, height]]
    if capped:
        profile = [[0.0, 0.0], *profile, [0.0, height]]
    return revolve(profile, segments, cap_start=False, cap_end=False)


def cylinder(radius: float, height: float, segments: int = 32, capped: bool = True) -> Mesh:
    """Circular cylinder about ``z`` spanning ``z`` in ``[0, height]``."""
    return frustum(radius, radius, height, segments, capped)


def cone(radius: float, height: float, segments: int = 32, capped: bool = True) -> Mesh:
    """Cone about ``z`` with base radius ``radius`` at ``z=0`` and apex at ``z=height``."""
    return frustum(radius, 0.0, height, segments, capped)


def cylinder_between(
    p0: ArrayLike,
    p1: ArrayLike,
    radius: float,
    segments: int = 16,
    r1: float | None = None,
    capped: bool = True,
) -> Mesh:
    """Cylinder (or frustum if ``r1`` is given) whose axis runs from point ``p0`` to ``p1``."""
    a = np.asarray(p0, dtype=np.float64)
    d = np.asarray(p1, dtype=np.float64) - a
    length = float(np.linalg.norm(d))
    if length < _EPS:
        raise ValueError("cylinder_between needs two distinct points")
    part = frustum(radius, radius if r1 is None else r1, length, segments, capped)
    return part.transformed(rotation_from_z(d), a)


def sphere(
    radius: float, segments: int = 24, rings: int = 12, center: ArrayLike = (0.0, 0.0, 0.0)
) -> Mesh:
    """UV sphere of ``radius`` with ``rings`` latitude bands, centred at ``center``."""
    phi = np.linspace(-np.pi / 2, np.pi / 2, rings + 1)
    profile = np.stack([radius * np.cos(phi), radius * np.sin(phi)], -1)
    profile[[0, -1], 0] = 0.0
    return revolve(profile, segments).transformed(translation=np.asarray(center, dtype=float))


def ellipsoid(
    radii: ArrayLike, segments: int = 24, rings: int = 12, center: ArrayLike = (0.0, 0.0, 0.0)
) -> Mesh:
    """Axis-aligned ellipsoid with semi-axes ``radii`` (a, b, c), centred at ``center``."""
    unit = sphere(1.0, segments, rings)
    return Mesh(
        unit.vertices * np.asarray(radii, dtype=float) + np.asarray(center, float), unit.faces
    )


def superellipsoid(
    radii: ArrayLike, exponent: float = 0.5, segments: int = 32, rings: int = 16
) -> Mesh:
    """Rounded box: a unit sphere with each coordinate mapped to ``sign(x)|x|^exponent``.

    ``exponent`` 1 gives an ellipsoid, smaller values flatter faces and sharper edges (a soap
    bar, a cushion).
    """
    unit = sphere(1.0, segments, rings)
    v = np.sign(unit.vertices) * np.abs(unit.vertices) ** exponent
    return Mesh(v * np.asarray(radii, dtype=float), unit.faces)


def capsule(radius: float, length: float, segments: int = 24, rings: int = 6) -> Mesh:
    """Cylinder of ``length`` with hemispherical ends about ``z``, centred on the origin."""
    phi = np.linspace(-np.pi / 2, 0.0, rings + 1)
    lower = np.stack([radius * np.cos(phi), radius * np.sin(phi) - length / 2], -1)
    upper = np.stack([radius * np.cos(-phi[::-1]), -radius * np.sin(phi[::-1]) + length / 2], -1)
    profile = np.concatenate([lower, upper])
    profile[[0, -1], 0] = 0.0
    return revolve(profile, segments)


def icosphere(subdivisions: int = 2, radius: float = 1.0) -> Mesh:
    """Geodesic sphere: an icosahedron whose triangles are split in four ``subdivisions`` times.

    Edge midpoints are shared through ``np.unique`` on sorted edge pairs (vectorized).
    """
    t = (1.0 + 5.0**0.5) / 2.0
    v = np.array(
        [
            [-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0],
            [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
            [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1],
        ],
        dtype=np.float64,
    )  # fmt: skip
    f = np.array(
        [
            [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
            [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
            [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
            [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
        ],
        dtype=np.int64,
    )  # fmt: skip
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    for _ in range(subdivisions):
        edges = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
        edges.sort(axis=1)
        uniq, inv = np.unique(edges, axis=0, return_inverse=True)
        mid = v[uniq[:, 0]] + v[uniq[:, 1]]
        mid /= np.linalg.norm(mid, axis=1, keepdims=True)
        m = inv.reshape(3, -1) + len(v)  # midpoint of edges 01, 12, 20 for every face
        a, b, c = f[:, 0], f[:, 1], f[:, 2]
        f = np.concatenate(
            [
                np.stack([a, m[0], m[2]], -1),
                np.stack([b, m[1], m[0]], -1),
                np.stack([c, m[2], m[1]], -1),
                np.stack([m[0], m[1], m[2]], -1),
            ]
        )
        v = np.concatenate([v, mid])
    return Mesh(v * radius, f)


# --------------------------------------------------------------------------------------------
# Tubes swept along polylines (tori, handles, wires)
# --------------------------------------------------------------------------------------------
def _tube_frames(
    path: NDArray[np.float64], closed: bool
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Unit tangents, normals and binormals (k, 3) along a polyline.

    For a planar (or straight) path the binormal is the plane normal (the direction of least
    variance, from an SVD), which never twists. A non-planar path falls back to parallel
    transport of the first normal (a loop over the path's points).
    """
    if closed:
        tang = np.roll(path, -1, axis=0) - np.roll(path, 1, axis=0)
    else:
        tang = np.gradient(path, axis=0)
    tang /= np.maximum(np.linalg.norm(tang, axis=1, keepdims=True), _EPS)
    _, _, vt = np.linalg.svd(path - path.mean(axis=0), full_matrices=True)
    plane_normal = vt[-1]
    binorm = plane_normal[None, :] - (tang @ plane_normal)[:, None] * tang
    lengths = np.linalg.norm(binorm, axis=1)
    if lengths.min() > 0.2:
        binorm /= lengths[:, None]
    else:  # non-planar: parallel transport (rotation-minimizing frames)
        binorm = np.empty_like(tang)
        b = np.cross(tang[0], [1.0, 0.0, 0.0] if abs(tang[0, 0]) < 0.9 else [0.0, 1.0, 0.0])
        b /= np.linalg.norm(b)
        for i in range(len(tang)):
            b = b - (b @ tang[i]) * tang[i]
            b /= np.linalg.norm(b)
            binorm[i] = b
    normal = np.cross(binorm, tang)
    return tang, normal, binorm


def tube(
    path: ArrayLike,
    radius: float | ArrayLike,
    segments: int = 12,
    closed: bool = False,
    capped: bool = True,
) -> Mesh:
    """Tube of circular cross-section (``radius`` scalar or per point) swept along ``path`` (k, 3).

    ``closed`` joins the end to the start (a ring, a torus); an open tube gets flat end caps
    when ``capped``. Used for wires (paper clip), handles and bent rods.
    """
    p = np.asarray(path, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2:
        raise ValueError("tube path must be (k, 3) with k >= 2")
    k = len(p)
    rad = np.broadcast_to(np.asarray(radius, dtype=np.float64), (k,))
    _, normal, binorm = _tube_frames(p, closed)
    phi = 2.0 * np.pi * np.arange(segments) / segments
    # Ring vertex = p + r (cos(phi) N + sin(phi) B) turns so that the quads from _ring_faces
    # face outwards.
    offs = (
        np.cos(phi)[None, :, None] * normal[:, None, :]
        + np.sin(phi)[None, :, None] * binorm[:, None, :]
    )
    verts = (p[:, None, :] + rad[:, None, None] * offs).reshape(-1, 3)
    faces = _ring_faces(k, segments, closed_rings=closed)
    if capped and not closed:
        j = np.arange(segments)
        j1 = (j + 1) % segments
        n = len(verts)
        last = (k - 1) * segments
        verts = np.concatenate([verts, p[:1], p[-1:]])
        faces = np.concatenate(
            [faces, np.stack([np.full(segments, n), j1, j], -1),
             np.stack([np.full(segments, n + 1), last + j, last + j1], -1)]
        )  # fmt: skip
    return Mesh(verts, faces)


def torus(
    major: float,
    minor: float,
    seg_major: int = 32,
    seg_minor: int = 12,
    arc: float = 2.0 * np.pi,
    start: float = 0.0,
) -> Mesh:
    """Torus in the ``xy`` plane centred on the origin; a partial ``arc`` (radians) is capped.

    A partial arc starting at angle ``start`` makes handles (cups, mugs) and hoops.
    """
    full = arc >= 2.0 * np.pi - 1e-9
    n = seg_major if full else max(int(np.ceil(seg_major * arc / (2 * np.pi))), 2) + 1
    t = start + (np.arange(n) * arc / seg_major if full else np.linspace(0.0, arc, n))
    path = np.stack([major * np.cos(t), major * np.sin(t), np.zeros(n)], -1)
    return tube(path, minor, seg_minor, closed=full, capped=not full)

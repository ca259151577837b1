"""Extruded outlines for the procedural default dataset (dissertation Section 3.5).

Part of the mesh building blocks of :mod:`cloudsig.data.primitives` (which re-exports these):
ear-clipping triangulation of simple polygons, prisms of outlines (:func:`extrude`) and the
outlines themselves (rounded rectangles, ellipses). Meshes are in metres with outward faces.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cloudsig.data.mesh import Mesh

__all__ = ["ellipse_outline", "extrude", "rounded_rectangle", "triangulate_polygon"]

_EPS = 1e-12


# --------------------------------------------------------------------------------------------
# Extruded outlines
# --------------------------------------------------------------------------------------------
def _cross2(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def triangulate_polygon(outline: ArrayLike) -> NDArray[np.int64]:
    """Ear-clipping triangulation (n-2, 3) of a simple counter-clockwise polygon (n, 2).

    Each pass tests all remaining vertices as ears at once (vectorized point-in-triangle test)
    and clips the best-shaped ear; the loop runs over the polygon's n-2 ears only.
    """
    poly = np.asarray(outline, dtype=np.float64)
    idx = np.arange(len(poly))
    tris: list[tuple[int, int, int]] = []
    while len(idx) > 3:
        pts = poly[idx]
        prev, nxt = np.roll(pts, 1, axis=0), np.roll(pts, -1, axis=0)
        turn = _cross2(pts - prev, nxt - pts)
        # point-in-triangle (prev, cur, next) for every candidate ear against every vertex
        q = pts[None, :, :]
        d1 = _cross2(pts[:, None] - prev[:, None], q - prev[:, None])
        d2 = _cross2(nxt[:, None] - pts[:, None], q - pts[:, None])
        d3 = _cross2(prev[:, None] - nxt[:, None], q - nxt[:, None])
        tol = -1e-12 * float(np.abs(pts).max()) ** 2
        inside = (d1 >= tol) & (d2 >= tol) & (d3 >= tol)  # boundary counts as inside
        m = len(idx)
        own = np.arange(m)
        for shift in (-1, 0, 1):  # a candidate's own three corners do not block it
            inside[own, (own + shift) % m] = False
        ear = (turn > 1e-15) & ~inside.any(axis=1)
        if not ear.any():  # degenerate / collinear remainder: clip the least reflex vertex
            ear = turn >= turn.max()
        e1 = np.linalg.norm(pts - prev, axis=1)
        e2 = np.linalg.norm(nxt - pts, axis=1)
        quality = np.where(ear, turn / np.maximum(e1 * e2, _EPS), -np.inf)
        i = int(np.argmax(quality))
        tris.append((int(idx[(i - 1) % m]), int(idx[i]), int(idx[(i + 1) % m])))
        idx = np.delete(idx, i)
    tris.append((int(idx[0]), int(idx[1]), int(idx[2])))
    return np.asarray(tris, dtype=np.int64)


def extrude(
    outline: ArrayLike,
    z0: float | ArrayLike = 0.0,
    z1: float | ArrayLike = 1.0,
    convex: bool = False,
) -> Mesh:
    """Prism of a simple polygon ``outline`` (n, 2) in ``xy`` from height ``z0`` to ``z1``.

    ``z0``/``z1`` may be per outline vertex (n,), which gives wedges and lofted uppers (a wedge
    shoe's sole). Caps are fan-triangulated if ``convex`` else ear-clipped. The outline may be
    given in either orientation.
    """
    poly = np.asarray(outline, dtype=np.float64)
    n = len(poly)
    if n < 3:
        raise ValueError("outline needs at least 3 points")
    if _cross2(poly, np.roll(poly, -1, axis=0)).sum() < 0:
        poly = poly[::-1]
        z0 = np.asarray(z0)[::-1] if np.ndim(z0) else z0
        z1 = np.asarray(z1)[::-1] if np.ndim(z1) else z1
    zb = np.broadcast_to(np.asarray(z0, dtype=np.float64), (n,))
    zt = np.broadcast_to(np.asarray(z1, dtype=np.float64), (n,))
    verts = np.concatenate([np.column_stack([poly, zb]), np.column_stack([poly, zt])])
    i = np.arange(n)
    i1 = (i + 1) % n
    sides = np.concatenate([np.stack([i, i1, n + i1], -1), np.stack([i, n + i1, n + i], -1)])
    if convex:
        cap = np.stack([np.zeros(n - 2, np.int64), np.arange(1, n - 1), np.arange(2, n)], -1)
    else:
        cap = triangulate_polygon(poly)
    faces = np.concatenate([sides, cap + n, cap[:, ::-1]])
    return Mesh(verts, faces)


def rounded_rectangle(
    width: float, height: float, radius: float, corner_segments: int = 6
) -> NDArray[np.float64]:
    """Counter-clockwise outline (n, 2) of a ``width`` x ``height`` rectangle with round corners."""
    r = min(radius, 0.5 * min(width, height) * 0.999)
    cx = np.array([1, -1, -1, 1]) * (width / 2 - r)
    cy = np.array([1, 1, -1, -1]) * (height / 2 - r)
    t = (
        np.linspace(0.0, np.pi / 2, corner_segments + 1)[None, :]
        + (np.pi / 2) * np.arange(4)[:, None]
    )
    pts = np.stack([cx[:, None] + r * np.cos(t), cy[:, None] + r * np.sin(t)], -1)
    return pts.reshape(-1, 2)


def ellipse_outline(a: float, b: float, n: int = 32) -> NDArray[np.float64]:
    """Counter-clockwise outline (n, 2) of an ellipse with semi-axes ``a`` (x) and ``b`` (y)."""
    t = 2.0 * np.pi * np.arange(n) / n
    return np.stack([a * np.cos(t), b * np.sin(t)], -1)

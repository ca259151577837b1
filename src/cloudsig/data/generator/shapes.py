"""Small helpers shared by the class builders: uniform draws (:func:`_u`, :func:`_ri`), rigid
moves and scaling of a part (:func:`_t`, :func:`_rot`, :func:`_scale`, :func:`_along_x`),
extrusion of an outline drawn in the ``xz`` plane, circular arcs, densified (r, z) profiles for
revolved parts, and a vehicle wheel (tyre + hub cap)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cloudsig.data import primitives as P
from cloudsig.data.mesh import Mesh


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _ri(rng: np.random.Generator, lo: int, hi: int) -> int:
    """Integer uniform in [lo, hi] inclusive."""
    return int(rng.integers(lo, hi + 1))


def _t(m: Mesh, x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Mesh:
    return m.transformed(translation=np.array([x, y, z]))


def _rot(
    m: Mesh,
    axis: tuple[float, float, float],
    angle: float,
    about: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> Mesh:
    """Rotate ``m`` by ``angle`` about ``axis`` through point ``about``."""
    c = np.asarray(about, dtype=float)
    r = P.rotation_matrix(axis, angle)
    return m.transformed(r, c - r @ c)


def _scale(m: Mesh, sx: float, sy: float, sz: float) -> Mesh:
    return m.transformed(scale=np.array([sx, sy, sz]))


_RX90 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def _extrude_xz(
    outline_xz: NDArray[np.float64], y0: float, y1: float, convex: bool = False
) -> Mesh:
    """Extrude an outline drawn in the ``xz`` plane along ``y`` from ``y0`` to ``y1``."""
    m = P.extrude(outline_xz, -y1, -y0, convex=convex)  # (u, v, t) -> (u, -t, v)
    return m.transformed(_RX90)


def _along_x(m: Mesh) -> Mesh:
    """Turn a part built along ``+z`` so that it runs along ``+x``."""
    return m.transformed(P.rotation_from_z((1.0, 0.0, 0.0)))


def _arc_points(
    center: tuple[float, float, float],
    radius: float,
    a0: float,
    a1: float,
    n: int,
    plane: str = "xy",
) -> NDArray[np.float64]:
    """Points of a circular arc from angle ``a0`` to ``a1`` in the given coordinate plane."""
    t = np.linspace(a0, a1, n)
    c = np.asarray(center, dtype=float)
    u, v = radius * np.cos(t), radius * np.sin(t)
    zero = np.zeros(n)
    if plane == "xy":
        pts = np.stack([u, v, zero], -1)
    elif plane == "xz":
        pts = np.stack([u, zero, v], -1)
    else:
        pts = np.stack([zero, u, v], -1)
    return pts + c


def _smooth_profile(knots_r, knots_z, n: int = 24) -> NDArray[np.float64]:
    """Densify an (r, z) profile by piecewise-linear interpolation along its arc length."""
    pts = np.stack([np.asarray(knots_r, float), np.asarray(knots_z, float)], -1)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    t = np.unique(np.concatenate([np.linspace(0.0, s[-1], n), s]))
    return np.stack([np.interp(t, s, pts[:, 0]), np.interp(t, s, pts[:, 1])], -1)


def _wheel(x: float, y: float, radius: float, width: float, outward: float) -> list[Mesh]:
    """Tyre (cylinder along y) plus hub cap on its outer side (``outward`` = +-1)."""
    tyre = P.cylinder_between((x, y - width / 2, radius), (x, y + width / 2, radius), radius, 24)
    hub_y = y + outward * width / 2
    hub = P.cylinder_between(
        (x, hub_y - outward * 0.01, radius), (x, hub_y + outward * 0.012, radius), 0.55 * radius, 16
    )
    return [tyre, hub]

"""Single classes of small household objects (Table 3.1): wine glass, book, cellphone, soccer
ball, ring, fruit case, cello and soap, each built by its own function from primitives."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cloudsig.data import primitives as P
from cloudsig.data.generator.shapes import _extrude_xz, _ri, _rot, _scale, _smooth_profile, _t, _u
from cloudsig.data.mesh import Mesh


def _wine_glass(rng: np.random.Generator) -> list[Mesh]:
    """Revolved open bowl + stem (with optional knop) + foot disc."""
    foot_r = _u(rng, 0.03, 0.045)
    stem_h = _u(rng, 0.05, 0.11)
    stem_r = _u(rng, 0.003, 0.0055)
    bowl_h = _u(rng, 0.07, 0.12)
    bowl_r = _u(rng, 0.03, 0.05)
    rim_r = bowl_r * _u(rng, 0.65, 1.0)
    foot = _smooth_profile(
        [0.0, foot_r, foot_r, stem_r * 2, 0.0], [0.0, 0.0, 0.003, 0.008, 0.008], 12
    )
    stem = np.array([[0.0, 0.007], [stem_r, 0.007], [stem_r, stem_h], [0.0, stem_h]])
    zb = np.linspace(0.0, 1.0, 14)

    def r_bowl(z: NDArray) -> NDArray:  # rounded bottom, widest around 40 %, tapering to rim
        s = np.clip(z / bowl_h, 0.0, 1.0)
        return np.maximum(
            stem_r,
            bowl_r * np.sin(np.pi * np.minimum(s / 0.8, 1.0) * 0.5) ** 0.6
            - (bowl_r - rim_r) * np.clip((s - 0.4) / 0.6, 0, 1) ** 2,
        )

    outer = np.stack([r_bowl(zb * bowl_h), zb * bowl_h], -1)
    inner = np.stack([r_bowl(zb[::-1] * bowl_h) - 0.0015, zb[::-1] * bowl_h], -1)[:-1]
    inner = inner[inner[:, 1] > 0.006]
    bowl = np.concatenate([[[0.0, 0.0]], outer[1:], inner, [[0.0, 0.006]]])
    parts = [P.revolve(foot, 36), P.revolve(stem, 16), _t(P.revolve(bowl, 36), z=stem_h)]
    if rng.random() < 0.5:
        parts.append(P.sphere(stem_r * 2.0, 12, 6, (0.0, 0.0, stem_h * _u(rng, 0.3, 0.7))))
    return parts


def _book(rng: np.random.Generator) -> list[Mesh]:
    """Two cover boards + page block + rounded spine (cover sometimes slightly open)."""
    Hh, Ww, T = _u(rng, 0.15, 0.30), _u(rng, 0.10, 0.21), _u(rng, 0.008, 0.06)
    tc = _u(rng, 0.0015, 0.004)
    over = _u(rng, 0.002, 0.005)
    pages = P.box((Ww - over, Hh - 2 * over, T - 2 * tc), ((Ww - over) / 2 + 0.001, 0.0, T / 2))
    bottom = P.box((Ww, Hh, tc), (Ww / 2, 0.0, tc / 2))
    top = P.box((Ww, Hh, tc), (Ww / 2, 0.0, T - tc / 2))
    if rng.random() < 0.3:
        top = _rot(top, (0, 1, 0), -np.radians(_u(rng, 2, 12)), (0.0, 0.0, T))
    spine = P.cylinder_between((0.0, -Hh / 2, T / 2), (0.0, Hh / 2, T / 2), T / 2, 16)
    spine = _scale(_t(spine, z=-T / 2), _u(rng, 0.15, 0.4), 1.0, 1.0)
    return [bottom, top, pages, _t(spine, z=T / 2)]


def _cellphone(rng: np.random.Generator) -> list[Mesh]:
    """Rounded slab + screen inset + camera bump with lenses + side buttons."""
    Hh, Ww, T = _u(rng, 0.12, 0.165), _u(rng, 0.058, 0.078), _u(rng, 0.007, 0.011)
    rc = _u(rng, 0.004, 0.012)
    body = P.extrude(P.rounded_rectangle(Ww, Hh, rc, 6), 0.0, T, convex=True)
    border = _u(rng, 0.002, 0.005)
    screen = P.extrude(
        P.rounded_rectangle(Ww - 2 * border, Hh - 2 * border, max(rc - border, 0.001), 6),
        T - 0.0002,
        T + 0.0004,
        convex=True,
    )
    bw = _u(rng, 0.012, 0.035)
    bump = P.extrude(
        P.rounded_rectangle(bw, bw * _u(rng, 0.8, 1.6), 0.004, 4), -0.0015, 0.0, convex=True
    )
    bx, by = -Ww / 2 + border + bw / 2 + 0.004, Hh / 2 - border - bw * 0.8 - 0.004
    parts = [body, screen, _t(bump, bx, by)]
    n_lens = _ri(rng, 1, 3)
    for k in range(n_lens):
        lens = _t(
            P.cylinder(min(0.004, bw / 4), 0.0008, 16),
            bx,
            by + (k - (n_lens - 1) / 2) * bw / 3.2,
            -0.0023,
        )
        parts.append(lens)
    for k in range(_ri(rng, 1, 3)):
        parts.append(P.box((0.0012, 0.012, 0.002), (Ww / 2 + 0.0004, Hh * 0.25 - k * 0.016, T / 2)))
    return parts


def _soccer_ball(rng: np.random.Generator) -> list[Mesh]:
    """Truncated-icosahedron panels: a geodesic sphere split into 12 + 20 inflated panels.

    Panel centres are the icosahedron's 12 vertices (pentagons) and 20 face centres
    (hexagons); each triangle goes to its nearest centre, and the vertices sink at the seams.
    """
    R = _u(rng, 0.105, 0.115)
    seam = _u(rng, 0.01, 0.03)
    width = _u(rng, 0.02, 0.05)
    ico0 = P.icosphere(0)
    pent = ico0.vertices
    hexa = ico0.vertices[ico0.faces].mean(axis=1)
    hexa /= np.linalg.norm(hexa, axis=1, keepdims=True)
    centers = np.concatenate([pent, hexa])
    sph = P.icosphere(4)
    v = sph.vertices
    dots = v @ centers.T
    top2 = np.sort(dots, axis=1)[:, -2:]
    gapv = top2[:, 1] - top2[:, 0]
    radius = R * (1.0 - seam * np.exp(-gapv / width))
    v = v * radius[:, None]
    owner = np.argmax(sph.vertices[sph.faces].mean(axis=1) @ centers.T, axis=1)
    spin = P.random_rotation(rng)
    parts = []
    for k in range(len(centers)):
        f = sph.faces[owner == k]
        used, inv = np.unique(f.ravel(), return_inverse=True)
        parts.append(Mesh(v[used] @ spin.T, inv.reshape(-1, 3)))
    return parts


def _ring(rng: np.random.Generator) -> list[Mesh]:
    """Finger ring: band (torus of elliptic section) + setting with a gem, or a signet plate."""
    r_in = _u(rng, 0.0075, 0.011)
    band_t = _u(rng, 0.0008, 0.0016)
    band_w = _u(rng, 0.002, 0.007)
    band = P.torus(r_in + band_t, band_t, 48, 10)
    band = _scale(band, 1.0, 1.0, band_w / (2 * band_t))
    band = _rot(band, (1, 0, 0), np.pi / 2)  # finger axis along y
    top = r_in + 2 * band_t
    parts = [band]
    if rng.random() < 0.7:
        g = _u(rng, 0.002, 0.004)
        gem = P.revolve([[0.0, -g], [g, 0.0], [g * 0.6, g * 0.6], [0.0, g * 0.6]], 8)
        parts.append(_t(gem, z=top + g * 0.9))
        for k in range(4):
            a = np.pi / 4 + np.pi / 2 * k
            p0 = np.array([0.0, 0.0, top - 0.0003])
            p1 = np.array([g * np.cos(a), g * np.sin(a), top + g * 1.1])
            parts.append(P.cylinder_between(p0, p1, 0.00035, 6))
    else:
        plate = P.extrude(
            P.ellipse_outline(_u(rng, 0.004, 0.007), _u(rng, 0.003, 0.006), 24),
            top - 0.0005,
            top + _u(rng, 0.001, 0.002),
            convex=True,
        )
        parts.append(plate)
    return parts


def _fruit_case(rng: np.random.Generator) -> list[Mesh]:
    """Slatted crate: 4 corner posts + side/end slats with gaps + bottom slats (all boxes)."""
    L, W, H = _u(rng, 0.38, 0.6), _u(rng, 0.28, 0.42), _u(rng, 0.14, 0.32)
    post, t = _u(rng, 0.02, 0.04), _u(rng, 0.006, 0.012)
    n_side = _ri(rng, 2, 4)
    sh = H / n_side * _u(rng, 0.5, 0.8)
    zs = (np.arange(n_side) + 0.5) * H / n_side
    corners = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1]]) * [L / 2 - post / 2, W / 2 - post / 2]
    posts = P.boxes(np.column_stack([corners, np.full(4, H / 2)]), (post, post, H))
    c_side = np.concatenate(
        [
            np.stack([np.zeros(n_side), np.full(n_side, s * (W / 2 - t / 2)), zs], -1)
            for s in (-1, 1)
        ]
    )
    c_end = np.concatenate(
        [
            np.stack([np.full(n_side, s * (L / 2 - t / 2)), np.zeros(n_side), zs], -1)
            for s in (-1, 1)
        ]
    )
    n_b = _ri(rng, 3, 6)
    bw = W / n_b * 0.7
    c_bot = np.stack(
        [np.zeros(n_b), (np.arange(n_b) + 0.5) * W / n_b - W / 2, np.full(n_b, t / 2)], -1
    )
    return [
        posts,
        P.boxes(c_side, (L, t, sh)),
        P.boxes(c_end, (t, W, sh)),
        P.boxes(c_bot, (L, bw, t)),
    ]


def _cello(rng: np.random.Generator) -> list[Mesh]:
    """Waisted body (extruded outline), neck, fingerboard, pegbox, scroll, endpin, bridge."""
    Lb = _u(rng, 0.70, 0.78)
    lower, upper = _u(rng, 0.20, 0.23), _u(rng, 0.16, 0.19)
    waist = _u(rng, 0.11, 0.135)
    depth = _u(rng, 0.10, 0.13)
    s = np.linspace(0.0, 1.0, 34)
    knots = [0.0, 0.08, 0.27, 0.45, 0.53, 0.62, 0.8, 0.93, 1.0]
    vals = [
        0.5 * lower,
        0.9 * lower,
        lower,
        0.8 * lower,
        waist,
        0.8 * upper,
        upper,
        0.8 * upper,
        0.4 * upper,
    ]
    half = np.interp(s, knots, vals) * np.sqrt(np.clip(1 - (2 * s - 1) ** 10, 0, 1))
    z = s * Lb
    right = np.stack([half, z], -1)[1:-1]
    left = np.stack([-half, z], -1)[::-1][1:-1]
    outline = np.concatenate([[[0.0, 0.0]], right, [[0.0, Lb]], left])
    end = _u(rng, 0.15, 0.4)
    parts = [_t(_extrude_xz(outline, -depth / 2, depth / 2), z=end)]
    top = end + Lb
    neck_l = _u(rng, 0.26, 0.32)
    parts.append(P.box((0.035, 0.04, neck_l), (0.0, depth / 2 - 0.01, top + neck_l / 2)))
    fb = P.box((0.06, 0.012, neck_l + 0.3), (0.0, depth / 2 + 0.016, top + neck_l / 2 - 0.15))
    parts.append(fb)
    parts.append(
        P.box((0.035, 0.05, 0.17), (0.0, depth / 2 - 0.01, top + neck_l + 0.085))
    )  # pegbox
    scroll = _rot(P.torus(0.028, 0.011, 20, 8), (0, 1, 0), np.pi / 2)
    parts.append(_t(scroll, 0.0, depth / 2 - 0.01, top + neck_l + 0.19))
    for k in range(4):
        zk = top + neck_l + 0.03 + k * 0.035
        parts.append(
            P.cylinder_between(
                (-0.045, depth / 2 - 0.01, zk), (0.045, depth / 2 - 0.01, zk), 0.005, 8
            )
        )
    parts.append(P.cylinder_between((0, 0, 0), (0, 0, end + 0.01), 0.005, 8))  # endpin
    parts.append(P.box((0.09, 0.006, 0.09), (0.0, depth / 2 + 0.003, end + Lb * 0.38)))  # bridge
    tail = np.array([[-0.03, 0.0], [0.03, 0.0], [0.02, 0.22], [-0.02, 0.22]])
    parts.append(_t(_extrude_xz(tail, depth / 2, depth / 2 + 0.01, convex=True), z=end + 0.05))
    return parts


def _soap(rng: np.random.Generator) -> list[Mesh]:
    """Rounded soap bar (superellipsoid) + embossed oval on the top face."""
    a, b, c = _u(rng, 0.035, 0.05), _u(rng, 0.022, 0.034), _u(rng, 0.01, 0.018)
    e = _u(rng, 0.25, 0.5)
    bar = P.superellipsoid((a, b, c), e, 32, 16)
    emboss = P.superellipsoid((a * 0.6, b * 0.55, 0.002), 0.6, 24, 8)
    return [bar, _t(emboss, z=c * 0.98)]

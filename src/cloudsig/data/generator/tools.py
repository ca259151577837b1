"""Single classes of hand-held tools and stationery (Table 3.1): paper clip, ruler, pencil,
knife, gun, broom and brush, each built by its own function from primitives."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cloudsig.data import primitives as P
from cloudsig.data.generator.shapes import (
    _along_x,
    _arc_points,
    _extrude_xz,
    _ri,
    _rot,
    _scale,
    _t,
    _u,
)
from cloudsig.data.mesh import Mesh


def _clip(rng: np.random.Generator) -> list[Mesh]:
    """Gem paper clip: one wire bent into three U-turns, built as outer and inner tubes."""
    L, w = _u(rng, 0.028, 0.05), _u(rng, 0.007, 0.011)
    wire = _u(rng, 0.00035, 0.0006)
    R1 = w / 2
    R2 = R1 * _u(rng, 0.75, 0.85)
    R3 = R2 * _u(rng, 0.6, 0.75)
    x_r = L / 2 - R1
    x_l = -L / 2 + R2
    x_s = -L / 2 + R2 + _u(rng, 0.0, 0.3) * L
    y3 = R1 - 2 * R2
    x_r3 = x_r - _u(rng, 0.12, 0.25) * L
    x_end = x_l + _u(rng, 0.25, 0.4) * L
    n = 18
    outer = np.concatenate([
        np.linspace([x_s, -R1], [x_r, -R1], 6),
        _arc_points((x_r, 0.0, 0.0), R1, -np.pi / 2, np.pi / 2, n)[:, :2],
        np.linspace([x_r, R1], [x_l, R1], 8),
    ])  # fmt: skip
    inner = np.concatenate([
        _arc_points((x_l, R1 - R2, 0.0), R2, np.pi / 2, 3 * np.pi / 2, n)[:, :2],
        np.linspace([x_l, y3], [x_r3, y3], 8),
        _arc_points((x_r3, y3 + R3, 0.0), R3, -np.pi / 2, np.pi / 2, n)[:, :2],
        np.linspace([x_r3, y3 + 2 * R3], [x_end, y3 + 2 * R3], 6),
    ])  # fmt: skip

    def dedupe(p: NDArray) -> NDArray:
        keep = np.concatenate([[True], np.linalg.norm(np.diff(p, axis=0), axis=1) > 1e-9])
        return np.column_stack([p[keep], np.zeros(keep.sum())])

    return [P.tube(dedupe(outer), wire, 8), P.tube(dedupe(inner), wire, 8)]


def _ruler(rng: np.random.Generator) -> list[Mesh]:
    """Flat strip + raised tick marks (every 5 mm, long ones every cm)."""
    L = float(rng.choice([0.15, 0.2, 0.3, 0.5])) * _u(rng, 1.0, 1.06)
    W, T = _u(rng, 0.022, 0.045), _u(rng, 0.0012, 0.004)
    parts = [P.box((L, W, T), (0.0, 0.0, T / 2))]
    step = 0.005
    xs = np.arange(-L / 2 + 0.006, L / 2 - 0.005, step)
    longs = np.round((xs - xs[0]) / step) % 2 == 0
    lengths = np.where(longs, W * 0.35, W * 0.2)
    c = np.stack([xs, W / 2 - lengths / 2, np.full(len(xs), T + 0.0001)], -1)
    s = np.stack([np.full(len(xs), 0.0005), lengths, np.full(len(xs), 0.0002)], -1)
    parts.append(P.boxes(c, s))
    if rng.random() < 0.5:
        parts.append(P.box((L * 0.97, 0.002, 0.0004), (0.0, -W / 2 + 0.004, T + 0.0002)))
    return parts


def _pencil(rng: np.random.Generator) -> list[Mesh]:
    """Hexagonal body + sharpened wood cone + graphite tip (+ ferrule and eraser)."""
    L, r = _u(rng, 0.09, 0.19), _u(rng, 0.0033, 0.0045)
    cone_l = _u(rng, 0.012, 0.025)
    body = P.cylinder(r, L, 6)
    wood = _t(P.frustum(r * 0.95, r * 0.35, cone_l * 0.8, 12), z=L)
    lead = _t(P.cone(r * 0.35, cone_l * 0.2, 8), z=L + cone_l * 0.8)
    parts = [body, wood, lead]
    if rng.random() < 0.6:
        fl = _u(rng, 0.008, 0.013)
        parts.append(_t(P.cylinder(r * 1.05, fl, 16), z=-fl))
        parts.append(_t(P.cylinder(r * 0.95, _u(rng, 0.004, 0.009), 16), z=-fl - 0.006))
    return parts


def _knife(rng: np.random.Generator) -> list[Mesh]:
    """Extruded blade outline (curved edge, pointed tip) + handle scales + bolster + rivets."""
    Lb, hb = _u(rng, 0.09, 0.22), _u(rng, 0.018, 0.05)
    tb = _u(rng, 0.0015, 0.003)
    Lh = _u(rng, 0.09, 0.13)
    hh, th = _u(rng, 0.016, 0.026), _u(rng, 0.011, 0.018)
    curve = _u(rng, 0.3, 0.6)
    tip_y = hb * _u(rng, 0.4, 0.9)
    s = np.linspace(0.0, 1.0, 16)
    edge_y = np.where(s < 1 - curve, 0.0, tip_y * ((s - (1 - curve)) / curve) ** 2)
    edge = np.stack([s * Lb, edge_y], -1)
    spine_end = Lb * _u(rng, 0.7, 0.9)
    t = np.linspace(0.0, 1.0, 6)[1:-1]
    drop = np.stack([spine_end + (Lb - spine_end) * t, hb - (hb - tip_y) * t**1.5], -1)
    outline = np.concatenate([edge, drop, [[spine_end, hb], [0.0, hb]]])
    blade = P.extrude(outline, -tb / 2, tb / 2)
    handle = P.superellipsoid((Lh / 2, hh / 2, th / 2), 0.35, 24, 12)
    handle = _t(handle, -Lh / 2 - 0.008, hb - hh / 2 - 0.002, 0.0)
    bolster = P.box((0.012, hh * 1.15, th * 0.9), (-0.004, hb - hh / 2 - 0.002, 0.0))
    parts = [blade, handle, bolster]
    for x in np.linspace(-Lh * 0.8, -Lh * 0.25, _ri(rng, 2, 3)):
        parts.append(
            _t(P.cylinder(0.0025, th * 1.04, 10), x - 0.008, hb - hh / 2 - 0.002, -th * 0.52)
        )
    return parts


def _gun(rng: np.random.Generator) -> list[Mesh]:
    """Pistol (slide, frame, barrel, tilted grip, trigger guard, trigger, sights) or revolver."""
    revolver = rng.random() < 0.3
    grip_l, grip_d = _u(rng, 0.085, 0.12), _u(rng, 0.04, 0.056)
    grip_w = _u(rng, 0.025, 0.034)
    rake = np.radians(_u(rng, 12.0, 24.0))
    parts: list[Mesh] = []
    if revolver:
        bl = _u(rng, 0.06, 0.16)
        br = _u(rng, 0.006, 0.009)
        cyl_r, cyl_l = _u(rng, 0.016, 0.021), _u(rng, 0.035, 0.045)
        frame_l = cyl_l + 0.04
        zc = 0.0
        parts.append(
            _along_x(P.cylinder(br, bl, 16)).transformed(
                translation=np.array([cyl_l / 2 + 0.005, 0, zc + 0.006])
            )
        )
        drum = _along_x(P.cylinder(cyl_r, cyl_l, 6 if rng.random() < 0.3 else 24))
        parts.append(_t(drum, -cyl_l / 2, 0.0, zc - 0.004))
        parts.append(P.box((frame_l, grip_w * 0.8, 0.03), (-0.005, 0.0, zc + 0.002)))
        x_g = -frame_l / 2 - 0.005
        top_z = zc - 0.01
    else:
        sl, sh = _u(rng, 0.15, 0.21), _u(rng, 0.026, 0.036)
        sw = _u(rng, 0.022, 0.03)
        parts.append(P.box((sl, sw, sh), (0.0, 0.0, 0.0)))
        parts.append(P.box((sl * 0.8, sw * 0.95, 0.02), (0.0, 0.0, -sh / 2 - 0.01)))
        parts.append(
            _t(
                _along_x(P.cylinder(_u(rng, 0.0045, 0.0065), 0.012, 16)),
                sl / 2 - 0.004,
                0,
                sh * 0.15,
            )
        )
        parts.append(P.box((0.004, 0.004, 0.005), (sl / 2 - 0.01, 0.0, sh / 2 + 0.0025)))
        parts.append(P.box((0.006, 0.012, 0.005), (-sl / 2 + 0.008, 0.0, sh / 2 + 0.0025)))
        x_g = -sl / 2 + grip_d * 0.55
        top_z = -sh / 2 - 0.015
    grip_outline = np.array([[0.0, 0.0], [grip_d, 0.0], [grip_d, -grip_l], [0.0, -grip_l]])
    grip_outline[:, 0] -= grip_d / 2
    shear = np.array([[1.0, np.tan(rake)], [0.0, 1.0]])
    grip_outline = grip_outline @ shear.T
    grip = _extrude_xz(grip_outline, -grip_w / 2, grip_w / 2, convex=True)
    parts.append(_t(grip, x_g, 0.0, top_z + 0.005))
    gr = _u(rng, 0.013, 0.02)
    x_t = x_g + grip_d / 2 + gr + 0.002
    guard = _rot(P.torus(gr, 0.0025, 24, 6, arc=np.pi, start=np.pi), (1, 0, 0), np.pi / 2)
    parts.append(_t(guard, x_t, 0.0, top_z + 0.002))
    trig = P.tube(
        _arc_points((x_t + 0.004, 0.0, top_z), 0.01, np.pi, 1.35 * np.pi, 8, "xz"), 0.002, 6
    )
    parts.append(trig)
    if revolver:
        parts.append(P.box((0.012, 0.008, 0.012), (x_g - 0.004, 0.0, top_z + 0.02)))  # hammer
    return parts


def _broom(rng: np.random.Generator) -> list[Mesh]:
    """Long handle + head + bristles: upright fan broom or push broom with a block head."""
    hl, hr = _u(rng, 1.0, 1.45), _u(rng, 0.01, 0.015)
    parts: list[Mesh] = []
    if rng.random() < 0.35:  # push broom: handle angled into a long block head
        bl, bd, bh = _u(rng, 0.3, 0.6), _u(rng, 0.05, 0.08), _u(rng, 0.03, 0.05)
        bris = _u(rng, 0.05, 0.1)
        parts.append(P.box((bd, bl, bh), (0.0, 0.0, bris + bh / 2)))
        parts.append(P.box((bd * 0.9, bl * 0.98, bris), (0.0, 0.0, bris / 2)))
        ang = np.radians(_u(rng, 35, 55))
        top = np.array([-hl * np.cos(ang), 0.0, bris + bh + hl * np.sin(ang)])
        parts.append(P.cylinder_between((0, 0, bris + bh), top, hr, 12))
    else:
        tw, bw, bh = _u(rng, 0.12, 0.2), _u(rng, 0.22, 0.34), _u(rng, 0.15, 0.28)
        bt = _u(rng, 0.02, 0.045)
        fan = np.array([[-bw / 2, 0.0], [bw / 2, 0.0], [tw / 2, bh], [-tw / 2, bh]])
        parts.append(_extrude_xz(fan, -bt / 2, bt / 2, convex=True))
        parts.append(P.box((tw * 1.05, bt * 1.4, 0.04), (0.0, 0.0, bh + 0.02)))
        parts.append(_t(P.cylinder(hr, hl, 12), z=bh + 0.04))
        parts.append(_t(P.frustum(hr * 1.8, hr * 1.1, 0.05, 12), z=bh + 0.04))
    return parts


def _brush(rng: np.random.Generator) -> list[Mesh]:
    """Paint brush: turned handle + flattened ferrule + tapered bristle block."""
    hl, hr = _u(rng, 0.12, 0.22), _u(rng, 0.005, 0.009)
    fw = _u(rng, 0.02, 0.07)
    flat = _u(rng, 0.25, 0.45)
    fl = _u(rng, 0.02, 0.035)
    bl = _u(rng, 0.035, 0.07)
    z = np.linspace(0.0, hl, 14)
    s = z / hl
    rz = hr * (0.7 + 0.6 * np.sin(np.pi * s * 0.8) ** 0.5)
    handle = np.concatenate([[[0.0, -0.002]], np.stack([rz, z], -1), [[0.0, hl]]])
    parts = [P.revolve(handle, 20)]
    ferrule = _scale(P.cylinder(1.0, fl, 24), fw / 2, fw / 2 * flat, 1.0)
    parts.append(_t(ferrule, z=-fl + 0.004))
    tip = np.array([[-fw / 2, 0.0], [fw / 2, 0.0], [fw / 2 * 0.8, -bl], [-fw / 2 * 0.8, -bl]])
    bristles = _extrude_xz(tip, -fw / 2 * flat * 0.9, fw / 2 * flat * 0.9, convex=True)
    parts.append(_t(bristles, z=-fl + 0.004))
    if rng.random() < 0.5:
        parts.append(_t(P.torus(hr * 0.6, 0.0012, 16, 6), z=hl - 0.01))  # hanging hole ring
    return parts

"""Single classes of furniture and fittings (Table 3.1): circle table, table, ladder and door
handle, each built by its own function from primitives."""

from __future__ import annotations

import numpy as np

from cloudsig.data import primitives as P
from cloudsig.data.generator.shapes import _ri, _t, _u
from cloudsig.data.mesh import Mesh


def _circle_table(rng: np.random.Generator) -> list[Mesh]:
    """Round top + pedestal column and foot, or three/four splayed legs with a ring."""
    R, H, t = _u(rng, 0.3, 0.62), _u(rng, 0.68, 0.78), _u(rng, 0.02, 0.045)
    parts = [_t(P.cylinder(R, t, 48), z=H - t)]
    if rng.random() < 0.5:
        cr = _u(rng, 0.03, 0.07)
        z = np.linspace(0.03, H - t, 10)
        col = np.concatenate(
            [[[0.0, 0.03]], np.stack([cr * (1 + 0.3 * np.sin(z * 9)), z], -1), [[0.0, H - t]]]
        )
        parts.append(P.revolve(col, 24))
        parts.append(P.cylinder(R * _u(rng, 0.4, 0.6), 0.03, 36))
    else:
        n = _ri(rng, 3, 4)
        lr = _u(rng, 0.015, 0.03)
        a0 = rng.uniform(0, np.pi)
        for k in range(n):
            a = a0 + 2 * np.pi * k / n
            top = np.array([R * 0.6 * np.cos(a), R * 0.6 * np.sin(a), H - t])
            foot = np.array([R * 0.85 * np.cos(a), R * 0.85 * np.sin(a), 0.0])
            parts.append(P.cylinder_between(foot, top, lr, 12, r1=lr * 1.2))
        parts.append(_t(P.torus(R * 0.7, 0.008, 36, 6), z=H * 0.35))
    return parts


def _table(rng: np.random.Generator) -> list[Mesh]:
    """Rectangular top + four legs + aprons (+ stretchers)."""
    L, W, H = _u(rng, 0.9, 2.0), _u(rng, 0.6, 1.0), _u(rng, 0.7, 0.78)
    t = _u(rng, 0.025, 0.05)
    lw = _u(rng, 0.04, 0.08)
    parts = [P.box((L, W, t), (0.0, 0.0, H - t / 2))]
    ins = _u(rng, 0.02, 0.08)
    xs = np.array([1, 1, -1, -1]) * (L / 2 - ins - lw / 2)
    ys = np.array([1, -1, 1, -1]) * (W / 2 - ins - lw / 2)
    if rng.random() < 0.5:
        parts.append(P.boxes(np.stack([xs, ys, np.full(4, (H - t) / 2)], -1), (lw, lw, H - t)))
    else:
        for x, y in zip(xs, ys):
            parts.append(P.cylinder_between((x, y, 0.0), (x, y, H - t), lw * 0.35, 12, r1=lw / 2))
    if rng.random() < 0.7:
        ah = _u(rng, 0.06, 0.12)
        z = H - t - ah / 2
        parts.append(P.box((L - 2 * ins - lw, 0.02, ah), (0, W / 2 - ins - lw / 2, z)))
        parts.append(P.box((L - 2 * ins - lw, 0.02, ah), (0, -W / 2 + ins + lw / 2, z)))
        parts.append(P.box((0.02, W - 2 * ins - lw, ah), (L / 2 - ins - lw / 2, 0, z)))
        parts.append(P.box((0.02, W - 2 * ins - lw, ah), (-L / 2 + ins + lw / 2, 0, z)))
    if rng.random() < 0.3:  # H-stretcher: two side rails joined by a cross rail
        zs = H * _u(rng, 0.12, 0.25)
        x_leg, y_leg = L / 2 - ins - lw / 2, W / 2 - ins - lw / 2
        for sy in (-1, 1):
            parts.append(P.box((2 * x_leg, 0.03, 0.03), (0.0, sy * y_leg, zs)))
        parts.append(P.box((0.03, 2 * y_leg, 0.03), (0.0, 0.0, zs)))
    return parts


def _ladder(rng: np.random.Generator) -> list[Mesh]:
    """Two (slightly splayed) rails + rungs; or an A-frame step ladder with flat steps."""
    H = _u(rng, 1.4, 3.2)
    wt, wb = _u(rng, 0.3, 0.42), _u(rng, 0.42, 0.55)
    rail = (_u(rng, 0.05, 0.08), _u(rng, 0.02, 0.03))
    pitch = _u(rng, 0.25, 0.32)
    step = rng.random() < 0.35
    parts: list[Mesh] = []
    lean = np.radians(_u(rng, 10, 16)) if step else 0.0
    n = int(H / pitch)
    zs = pitch * (np.arange(n) + 0.6)
    zs = zs[zs < H - 0.1]
    for s in (-1, 1):
        p0 = np.array([0.0, s * wb / 2, 0.0])
        p1 = np.array([-H * np.tan(lean), s * wt / 2, H])
        m = P.box(
            (rail[0], rail[1], np.linalg.norm(p1 - p0)), (0.0, 0.0, np.linalg.norm(p1 - p0) / 2)
        )
        parts.append(m.transformed(P.rotation_from_z(p1 - p0), p0))
    for z in zs:
        half = (wb + (wt - wb) * z / H) / 2
        x = -z * np.tan(lean)
        if step:
            parts.append(P.box((0.12, 2 * half, 0.025), (x - 0.03, 0.0, z)))
        else:
            parts.append(P.cylinder_between((x, -half, z), (x, half, z), _u(rng, 0.014, 0.02), 12))
    if step:  # rear frame
        for s in (-1, 1):
            p0 = np.array([-2 * H * np.tan(lean), s * wb / 2, 0.0])
            p1 = np.array([-H * np.tan(lean) - 0.03, s * wt / 2, H])
            parts.append(P.cylinder_between(p0, p1, 0.015, 8))
        parts.append(P.box((0.25, wt + 0.05, 0.04), (-H * np.tan(lean) - 0.08, 0.0, H + 0.02)))
    return parts


def _door_handle(rng: np.random.Generator) -> list[Mesh]:
    """Rose or backplate on the door (xz plane) + neck along y + lever (or knob)."""
    parts: list[Mesh] = []
    neck_l, neck_r = _u(rng, 0.035, 0.065), _u(rng, 0.007, 0.011)
    plate = rng.random() < 0.4
    if plate:
        ph = _u(rng, 0.14, 0.24)
        parts.append(P.box((_u(rng, 0.035, 0.05), 0.006, ph), (0.0, 0.003, -ph * 0.25)))
        parts.append(
            P.cylinder_between((0, 0.0, -ph * 0.5), (0, 0.007, -ph * 0.5), 0.006, 12)
        )  # keyhole boss
    else:
        rr = _u(rng, 0.022, 0.032)
        parts.append(P.cylinder_between((0, 0, 0), (0, _u(rng, 0.006, 0.012), 0), rr, 24))
    parts.append(P.cylinder_between((0, 0, 0), (0, neck_l, 0), neck_r, 16))
    if rng.random() < 0.2:  # knob
        parts.append(P.ellipsoid((0.028, 0.02, 0.028), 20, 10, (0.0, neck_l + 0.012, 0.0)))
    else:
        lever_l = _u(rng, 0.09, 0.15)
        bend = _u(rng, 0.0, 0.02)
        s = np.linspace(0.0, 1.0, 14)
        path = np.stack([s * lever_l, neck_l - neck_r * 0.5 + bend * s**2, -0.01 * s**2], -1)
        rad = neck_r * (1.0 - 0.25 * s)
        parts.append(P.tube(path, rad, 12))
    return parts

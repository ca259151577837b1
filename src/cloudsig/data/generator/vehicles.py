"""Family of confusable classes: vehicles (car, sport car, truck, mixer truck; Table 3.1). Cars
and sport cars share :func:`_car` with overlapping ranges in :data:`_CAR_RANGES`; trucks and
mixer trucks share :func:`_truck` (a cab from :func:`_cab` plus a cargo box, a pickup bed or a
mixer drum)."""

from __future__ import annotations

import numpy as np

from cloudsig.data import primitives as P
from cloudsig.data.generator.shapes import _extrude_xz, _smooth_profile, _u, _wheel
from cloudsig.data.mesh import Mesh

_CAR_RANGES = {
    "car": {
        "L": (3.6, 5.0),
        "W": (1.62, 1.90),
        "clear": (0.12, 0.20),
        "body": (0.55, 0.78),
        "cabin": (0.40, 0.62),
        "wheel": (0.28, 0.36),
        "hood": (0.20, 0.33),
        "trunk": (0.12, 0.26),
        "nose": (0.05, 0.25),
    },
    "sport_car": {
        "L": (4.0, 4.9),
        "W": (1.78, 2.02),
        "clear": (0.08, 0.14),
        "body": (0.42, 0.60),
        "cabin": (0.30, 0.45),
        "wheel": (0.30, 0.37),
        "hood": (0.30, 0.44),
        "trunk": (0.10, 0.20),
        "nose": (0.20, 0.45),
    },
}


def _car(rng: np.random.Generator, kind: str) -> list[Mesh]:
    """Body (extruded side profile) + greenhouse + 4 wheels + lights/mirrors (+ spoiler)."""
    r = {k: _u(rng, *v) for k, v in _CAR_RANGES[kind].items()}
    L, W, c, hb, hc, rw = r["L"], r["W"], r["clear"], r["body"], r["cabin"], r["wheel"]
    z0, z1 = c, c + hb
    nose, tail = r["nose"] * hb, _u(rng, 0.05, 0.25) * hb
    x_ws = L / 2 - r["hood"] * L
    x_rb = -L / 2 + r["trunk"] * L
    if rng.random() < 0.25 and kind == "car":  # hatchback / estate: cabin to the rear
        x_rb = -L / 2 + 0.04 * L
    body = np.array([
        [-L / 2, z0 + 0.25 * hb], [-L / 2 + 0.05 * L, z0], [L / 2 - 0.07 * L, z0],
        [L / 2, z0 + 0.3 * hb], [L / 2 - 0.015 * L, z1 - nose], [x_ws, z1],
        [x_rb, z1], [-L / 2 + 0.01 * L, z1 - tail],
    ])  # fmt: skip
    run = x_ws - x_rb
    ws = _u(rng, 0.18, 0.34) * run
    rr = _u(rng, 0.10, 0.30) * run
    cabin = np.array([[x_rb, z1], [x_ws, z1], [x_ws - ws, z1 + hc], [x_rb + rr, z1 + hc]])
    gw = W * _u(rng, 0.78, 0.9)
    parts = [_extrude_xz(body, -W / 2, W / 2), _extrude_xz(cabin, -gw / 2, gw / 2, convex=True)]
    tw = _u(rng, 0.18, 0.28)
    overhang_f, overhang_r = _u(rng, 0.14, 0.22) * L, _u(rng, 0.14, 0.24) * L
    for x in (L / 2 - overhang_f, -L / 2 + overhang_r):
        for s in (-1, 1):
            parts += _wheel(x, s * (W / 2 - tw / 2 + 0.02), rw, tw, s)
    for s in (-1, 1):
        parts.append(P.box((0.04, 0.25, 0.08), (L / 2 - 0.005, s * W * 0.32, z0 + 0.6 * hb)))
        parts.append(P.box((0.06, 0.12, 0.08), (x_ws - 0.05, s * (gw / 2 + 0.06), z1 + 0.08)))
    if kind == "sport_car" and rng.random() < 0.65:
        h = _u(rng, 0.08, 0.2)
        parts.append(P.box((0.25, W * 0.85, 0.02), (-L / 2 + 0.15, 0.0, z1 - tail + h)))
        for s in (-1, 1):
            parts.append(P.box((0.04, 0.03, h), (-L / 2 + 0.15, s * W * 0.3, z1 - tail + h / 2)))
    return parts


def _cab(rng: np.random.Generator, x_front: float, W: float, z0: float) -> tuple[list[Mesh], float]:
    """Truck cab (extruded profile with sloped windshield); returns parts and the cab's rear x."""
    Lc = _u(rng, 1.5, 2.3)
    Hc = _u(rng, 1.6, 2.4)
    slope = _u(rng, 0.05, 0.25) * Lc
    hood = _u(rng, 0.0, 0.35) * Lc  # 0: flat-nosed cab-over, > 0: a bonnet
    xr = x_front - Lc
    prof = np.array([
        [xr, z0], [x_front, z0], [x_front, z0 + 0.45 * Hc],
        [x_front - hood, z0 + 0.5 * Hc], [x_front - hood - slope, z0 + Hc], [xr, z0 + Hc],
    ])  # fmt: skip
    parts = [_extrude_xz(prof, -W / 2, W / 2)]
    parts.append(P.box((0.15, W * 1.02, 0.3), (x_front, 0.0, z0 + 0.12)))  # bumper
    for s in (-1, 1):
        parts.append(
            P.box((0.08, 0.2, 0.35), (x_front - hood - slope, s * (W / 2 + 0.1), z0 + 0.7 * Hc))
        )
    return parts, xr


def _truck(rng: np.random.Generator, mixer: bool) -> list[Mesh]:
    """Chassis + cab + cargo box (or pickup bed) or tilted revolved drum + 2-4 axles of wheels."""
    L = _u(rng, 6.5, 10.0) if mixer else _u(rng, 4.6, 8.5)
    W = _u(rng, 2.2, 2.5) if mixer else _u(rng, 1.8, 2.5)
    rw = _u(rng, 0.42, 0.55) if mixer else _u(rng, 0.35, 0.53)
    c = rw * _u(rng, 0.9, 1.2)
    ch = _u(rng, 0.2, 0.35)
    parts = [P.box((L * 0.97, W * 0.7, ch), (0.0, 0.0, c + ch / 2))]
    cab_parts, xr = _cab(rng, L / 2, W, c)
    parts += cab_parts
    bed_top = c + ch
    gap = _u(rng, 0.05, 0.3)
    bed_len = xr - gap + L / 2
    bed_cx = -L / 2 + bed_len / 2
    if mixer:
        Ld = bed_len * _u(rng, 0.8, 0.95)
        Rm = _u(rng, 0.85, 1.2)
        tilt = np.radians(_u(rng, 10.0, 20.0))
        prof = _smooth_profile(
            [0.0, 0.55 * Rm, Rm, Rm * _u(rng, 0.85, 1.0), Rm * _u(rng, 0.3, 0.45), 0.0],
            [0.0, 0.0, Ld * _u(rng, 0.3, 0.45), Ld * 0.6, Ld, Ld],
            30,
        )
        drum = P.revolve(prof, 32)
        direction = np.array([-np.cos(tilt), 0.0, np.sin(tilt)])
        start = np.array([xr - gap, 0.0, bed_top + 0.9 * Rm])
        parts.append(drum.transformed(P.rotation_from_z(direction), start))
        end = start + Ld * direction
        parts.append(
            P.box((0.2, 0.3, end[2] - bed_top), (end[0] + 0.2, 0.0, (end[2] + bed_top) / 2))
        )
        parts.append(P.box((0.25, 0.5, 0.9 * Rm), (xr - gap - 0.15, 0.0, bed_top + 0.45 * Rm)))
        chute = P.cylinder_between(end + [0.1, 0, -0.3], end + [-1.0, 0.0, -0.8], 0.18, 12)
        parts.append(chute)
        parts.append(
            P.cylinder_between(
                (xr - 0.2, -W / 2 + 0.3, bed_top + 0.1),
                (xr - 0.2, -W / 2 + 0.3, bed_top + 1.0),
                0.3,
                16,
            )
        )
    elif rng.random() < 0.35:  # pickup-like open bed
        wall = _u(rng, 0.4, 0.7)
        t = 0.05
        z = bed_top + wall / 2
        parts += [
            P.box((bed_len, W, t), (bed_cx, 0.0, bed_top + t / 2)),
            P.box((bed_len, t, wall), (bed_cx, W / 2 - t / 2, z)),
            P.box((bed_len, t, wall), (bed_cx, -W / 2 + t / 2, z)),
            P.box((t, W, wall), (-L / 2 + t / 2, 0.0, z)),
            P.box((t, W, wall), (xr - gap - t / 2, 0.0, z)),
        ]
    else:
        Hb = _u(rng, 1.4, 2.8)
        Wb = W * _u(rng, 1.0, 1.05)
        parts.append(P.box((bed_len, Wb, Hb), (bed_cx, 0.0, bed_top + Hb / 2)))
    tw = _u(rng, 0.25, 0.4)
    n_rear = 2 if (mixer or L > 7.0) else 1
    axles = [L / 2 - _u(rng, 0.5, 0.8)]
    x_rear = -L / 2 + _u(rng, 0.9, 1.5)
    axles += [x_rear + k * (2 * rw + 0.15) for k in range(n_rear)]
    if mixer and rng.random() < 0.5:
        axles.append(L / 2 - _u(rng, 0.5, 0.8) - 2 * rw - 0.2)
    for x in axles:
        for s in (-1, 1):
            parts += _wheel(x, s * (W / 2 - tw / 2), rw, tw, s)
    parts.append(
        P.cylinder_between(
            (xr - 0.6, W / 2 - 0.25, c + 0.05), (xr - 1.3, W / 2 - 0.25, c + 0.05), 0.25, 16
        )
    )
    return parts

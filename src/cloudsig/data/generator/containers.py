"""Family of confusable classes: revolved containers (barrel, beverage can, garbage can, glass
bottle, oil tank, plastic bottle, spray can, wine container; Table 3.1). One builder,
:func:`_container`, revolves a profile, most of them from :func:`_bottle_profile`."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cloudsig.data import primitives as P
from cloudsig.data.generator.shapes import _along_x, _ri, _rot, _smooth_profile, _t, _u
from cloudsig.data.mesh import Mesh


def _bottle_profile(
    R: float,
    Hb: float,
    hs: float,
    neck_r: float,
    neck_h: float,
    bulge: float = 0.0,
    base_round: float = 0.1,
    lip: float = 0.0,
    lip_h: float = 0.0,
) -> NDArray[np.float64]:
    """Closed (r, z) profile: rounded base, (bulging) body, cosine shoulder, neck and lip."""
    br = base_round * R
    a = np.linspace(-np.pi / 2, 0.0, 5)
    base = np.stack([R - br + br * np.cos(a), br + br * np.sin(a)], -1)
    z = np.linspace(br, Hb, 10)
    body = np.stack([R * (1 + bulge * np.sin(np.pi * (z - br) / (Hb - br))), z], -1)
    t = np.linspace(0.0, 1.0, 9)[1:]
    shoulder = np.stack([neck_r + (R - neck_r) * (np.cos(np.pi * t) + 1) / 2, Hb + hs * t], -1)
    z_n = Hb + hs + neck_h
    neck = [[neck_r, z_n]]
    top = (
        [[neck_r + lip, z_n], [neck_r + lip, z_n + lip_h], [0.0, z_n + lip_h]]
        if lip_h > 0
        else [[0.0, z_n]]
    )
    return np.concatenate([[[0.0, 0.0]], base, body[1:], shoulder, neck, top])


def _container(rng: np.random.Generator, kind: str) -> list[Mesh]:
    """Revolved body plus the class's fittings (caps, rims, hoops, lids, saddles, handles)."""
    parts: list[Mesh] = []
    seg = 36
    if kind == "glass_bottle":
        R, Hb = _u(rng, 0.027, 0.045), _u(rng, 0.11, 0.20)
        hs, nr, nh = _u(rng, 0.025, 0.07), _u(rng, 0.009, 0.015), _u(rng, 0.04, 0.09)
        prof = _bottle_profile(R, Hb, hs, nr, nh, 0.0, 0.12, 0.002, 0.008)
        parts.append(P.revolve(prof, seg))
        z_n = Hb + hs + nh
        parts.append(_t(P.torus(nr + 0.001, 0.0025, 24, 8), z=z_n - 0.006))
        if rng.random() < 0.5:
            parts.append(_t(P.cylinder(nr + 0.0035, 0.015, 24), z=z_n - 0.004))
        else:  # label band
            parts.append(_t(P.cylinder(R * 1.01, Hb * 0.4, seg, capped=False), z=Hb * 0.3))
    elif kind == "plastic_bottle":
        R, Hb = _u(rng, 0.027, 0.045), _u(rng, 0.12, 0.21)
        hs, nr, nh = _u(rng, 0.02, 0.055), _u(rng, 0.011, 0.015), _u(rng, 0.01, 0.025)
        prof = _bottle_profile(R, Hb, hs, nr, nh, _u(rng, -0.06, 0.03), 0.15)
        parts.append(P.revolve(prof, seg))
        for z in np.linspace(0.25, 0.8, _ri(rng, 2, 4)) * Hb:
            parts.append(_t(P.torus(R * 0.99, 0.0025, seg, 6), z=z))
        z_n = Hb + hs + nh
        parts.append(_t(P.torus(nr + 0.002, 0.0015, 24, 6), z=z_n - 0.008))
        parts.append(_t(P.cylinder(nr + 0.003, _u(rng, 0.012, 0.022), 20), z=z_n - 0.005))
    elif kind == "wine_container":  # demijohn / wine jug
        R, Hb = _u(rng, 0.10, 0.20), _u(rng, 0.16, 0.34)
        hs, nr, nh = _u(rng, 0.06, 0.15), _u(rng, 0.02, 0.035), _u(rng, 0.04, 0.10)
        prof = _bottle_profile(R, Hb, hs, nr, nh, _u(rng, 0.08, 0.2), 0.25, 0.004, 0.01)
        parts.append(P.revolve(prof, seg))
        z_n = Hb + hs + nh
        parts.append(_t(P.cylinder(nr * 0.85, 0.03, 16), z=z_n))  # stopper
        n_h = _ri(rng, 1, 2)
        for k in range(n_h):
            zs = Hb + hs * 0.4
            rs = nr + (R - nr) * (np.cos(np.pi * 0.4) + 1) / 2
            th = np.linspace(0.0, np.pi, 20)
            x = nr + (rs - nr) * (1 - np.cos(th)) / 2 + 0.025 * np.sin(th)
            z = z_n - 0.02 + (zs - z_n + 0.02) * (1 - np.cos(th)) / 2 + 0.03 * np.sin(th)
            path = np.stack([x, np.zeros_like(x), z], -1)
            parts.append(_rot(P.tube(path, 0.007, 10), (0, 0, 1), np.pi * k))
    elif kind == "spray_can":
        R, Hb = _u(rng, 0.024, 0.035), _u(rng, 0.12, 0.20)
        hs, nr = _u(rng, 0.008, 0.02), _u(rng, 0.012, 0.016)
        prof = _bottle_profile(R, Hb, hs, nr, 0.006, 0.0, 0.08, 0.002, 0.004)
        parts.append(P.revolve(prof, seg))
        z_n = Hb + hs + 0.01
        if rng.random() < 0.5:
            parts.append(_t(P.cylinder(R * 0.98, _u(rng, 0.03, 0.05), seg), z=Hb - 0.005))
        else:
            parts.append(_t(P.cylinder(0.01, 0.012, 16), z=z_n))
            parts.append(P.box((0.012, 0.005, 0.005), (0.008, 0.0, z_n + 0.008)))
        parts.append(_t(P.torus(R * 0.98, 0.0015, seg, 6), z=Hb - 0.002))
    elif kind == "beverage_can":
        R, Hb = _u(rng, 0.026, 0.034), _u(rng, 0.085, 0.15)
        hs = _u(rng, 0.006, 0.014)
        nr = R * _u(rng, 0.82, 0.9)
        prof = _bottle_profile(R, Hb, hs, nr, 0.002, 0.0, _u(rng, 0.15, 0.3))
        parts.append(P.revolve(prof, seg))
        z_t = Hb + hs + 0.002
        parts.append(_t(P.torus(nr, 0.0015, seg, 6), z=z_t))
        tab = P.extrude(P.rounded_rectangle(0.02, 0.012, 0.005, 4), 0.0, 0.001, convex=True)
        parts.append(_t(tab, nr * 0.25, 0.0, z_t + 0.0005))
    elif kind == "barrel":
        R, Hb = _u(rng, 0.24, 0.33), _u(rng, 0.78, 1.0)
        bulge = _u(rng, 0.06, 0.15)
        z = np.linspace(0.0, Hb, 16)
        rz = R * (1 + bulge * np.sin(np.pi * z / Hb))
        prof = np.concatenate([[[0.0, 0.0]], np.stack([rz, z], -1), [[0.0, Hb]]])
        parts.append(P.revolve(prof, 40))
        n_hoops = _ri(rng, 2, 4)
        for zf in np.concatenate(
            [np.linspace(0.06, 0.3, n_hoops // 2 + 1), np.linspace(0.7, 0.94, n_hoops // 2 + 1)]
        ):
            zz = zf * Hb
            parts.append(_t(P.torus(R * (1 + bulge * np.sin(np.pi * zf)), 0.008, 40, 6), z=zz))
        parts.append(_t(P.cylinder(0.03, 0.015, 16), R * 0.5, 0.0, Hb))
    elif kind == "oil_tank":  # horizontal tank with domed ends on saddles
        R, Lt = _u(rng, 0.40, 0.90), _u(rng, 1.4, 3.8)
        d = R * _u(rng, 0.15, 0.5)
        a = np.linspace(-np.pi / 2, 0.0, 7)
        lower = np.stack([R * np.cos(a), d + d * np.sin(a)], -1)
        upper = np.stack([R * np.cos(a[::-1]), Lt - d - d * np.sin(a[::-1])], -1)
        lower[0, 0] = upper[-1, 0] = 0.0
        tank = _along_x(P.revolve(np.concatenate([lower, upper]), 40))
        hz = _u(rng, 0.15, 0.5)
        parts.append(_t(tank, -Lt / 2, 0.0, hz + R))
        for x in (-Lt * 0.3, Lt * 0.3):
            parts.append(P.box((0.15, R * 1.5, hz + R * 0.5), (x, 0.0, (hz + R * 0.5) / 2)))
        parts.append(_t(P.cylinder(0.05, 0.25, 16), -Lt * 0.25, 0.0, hz + 1.9 * R))
        parts.append(_t(P.cylinder(_u(rng, 0.15, 0.25), 0.08, 24), Lt * 0.1, 0.0, hz + 1.95 * R))
    elif kind == "garbage_can":
        Rt, H = _u(rng, 0.18, 0.30), _u(rng, 0.50, 0.90)
        Rb = Rt * _u(rng, 0.78, 0.95)
        z = np.linspace(0.0, H, 8)
        prof = np.concatenate([[[0.0, 0.0]], np.stack([Rb + (Rt - Rb) * z / H, z], -1), [[0.0, H]]])
        parts.append(P.revolve(prof, 40))
        for zf in np.linspace(0.2, 0.8, _ri(rng, 1, 3)):
            parts.append(_t(P.torus((Rb + (Rt - Rb) * zf) * 1.005, 0.006, 40, 6), z=zf * H))
        dome = _u(rng, 0.02, 0.12)
        lid = _smooth_profile(
            [0.0, Rt + 0.015, Rt + 0.015, Rt * 0.7, 0.0],
            [H - 0.03, H - 0.03, H + 0.01, H + 0.01 + dome * 0.8, H + 0.01 + dome],
            14,
        )
        parts.append(P.revolve(lid, 40))
        knob = P.torus(0.05, 0.01, 20, 6, arc=np.pi)
        parts.append(_t(_rot(knob, (1, 0, 0), np.pi / 2), 0.0, 0.0, H + 0.01 + dome))
        for k in (0, 1):
            h = _t(
                _rot(P.torus(0.05, 0.008, 20, 6, arc=np.pi), (1, 0, 0), np.pi / 2), 0.0, 0.0, 0.0
            )
            h = _t(_rot(h, (0, 0, 1), np.pi / 2), Rt * 0.98, 0.0, H * 0.8)
            parts.append(_rot(h, (0, 0, 1), np.pi * k))
    else:  # pragma: no cover - guarded by the registry
        raise ValueError(kind)
    return parts

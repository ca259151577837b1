"""Single classes of lights and lamps (Table 3.1): candle holder, chandelier, ceiling fan (with
its optional light kit), light bulb and traffic light, each built by its own function from
primitives."""

from __future__ import annotations

import numpy as np

from cloudsig.data import primitives as P
from cloudsig.data.generator.shapes import _ri, _rot, _smooth_profile, _t, _u
from cloudsig.data.mesh import Mesh


def _candle_holder(rng: np.random.Generator) -> list[Mesh]:
    """Revolved base + turned stem + drip cup + candle (one, or three on arms)."""
    base_r, H = _u(rng, 0.04, 0.08), _u(rng, 0.08, 0.25)
    sr = _u(rng, 0.007, 0.015)
    base = _smooth_profile(
        [0.0, base_r, base_r * 0.9, sr * 1.5, 0.0], [0.0, 0.0, 0.012, 0.02, 0.02], 12
    )
    z = np.linspace(0.02, H, 12)
    knop = 1 + 0.8 * np.exp(-(((z - H * 0.5) / (0.08 * H)) ** 2))
    stem = np.concatenate([[[0.0, 0.02]], np.stack([sr * knop, z], -1), [[0.0, H]]])
    parts = [P.revolve(base, 36), P.revolve(stem, 20)]
    cup_r = _u(rng, 0.018, 0.03)
    cand_r = _u(rng, 0.008, 0.013)
    cand_h = _u(rng, 0.05, 0.2)

    def cup_and_candle(x: float, y: float, zc: float) -> list[Mesh]:
        cup = _smooth_profile(
            [0.0, cup_r, cup_r, cup_r * 0.6, 0.0], [0.0, 0.004, 0.014, 0.01, 0.01], 10
        )
        out = [
            _t(P.revolve(cup, 24), x, y, zc),
            _t(P.cylinder(cand_r, cand_h, 16), x, y, zc + 0.01),
        ]
        out.append(_t(P.cylinder(0.0008, 0.01, 6), x, y, zc + 0.01 + cand_h))
        return out

    parts += cup_and_candle(0.0, 0.0, H)
    if rng.random() < 0.35:  # candelabra: two or four side arms
        n = 2 if rng.random() < 0.6 else 4
        span = _u(rng, 0.07, 0.13)
        for k in range(n):
            a = np.pi * 2 * k / n
            th = np.linspace(0.0, np.pi / 2, 12)
            x = span * (1 - np.cos(th))
            zz = H * 0.55 + span * 0.6 * np.sin(th) - 0.02
            path = np.stack([x, np.zeros_like(x), zz], -1)
            parts.append(_rot(P.tube(path, sr * 0.6, 8), (0, 0, 1), a))
            parts += cup_and_candle(span * np.cos(a), span * np.sin(a), zz[-1])
    return parts


def _chandelier(rng: np.random.Generator) -> list[Mesh]:
    """Ceiling cap + chain + central stem + bowl + a ring of S-curved arms with candles."""
    n_arms = _ri(rng, 5, 9)
    span = _u(rng, 0.22, 0.45)
    stem_h = _u(rng, 0.3, 0.6)
    drop = _u(rng, 0.1, 0.5)
    z_top = stem_h + drop
    parts: list[Mesh] = [_t(P.frustum(0.06, 0.04, 0.04, 24), z=z_top)]  # canopy
    for k in range(int(np.ceil(drop / 0.025))):  # chain from the canopy down to the stem
        link = P.torus(0.015, 0.003, 12, 6)
        link = _rot(link, (1, 0, 0), np.pi / 2) if k % 2 == 0 else _rot(link, (0, 1, 0), np.pi / 2)
        parts.append(_t(link, z=z_top - 0.025 * (k + 0.5)))
    z = np.linspace(0.0, stem_h, 16)
    sr = 0.015 * (1 + 1.2 * np.exp(-(((z - 0.3 * stem_h) / 0.05) ** 2)))
    stem = np.concatenate([[[0.0, 0.0]], np.stack([sr, z], -1), [[0.0, stem_h]]])
    parts.append(P.revolve(stem, 20))
    bowl_r = _u(rng, 0.06, 0.12)
    bowl = _smooth_profile(
        [0.0, bowl_r * 0.3, bowl_r, bowl_r * 0.3, 0.0], [-0.05, -0.05, 0.0, 0.03, 0.03], 14
    )
    z_arm = stem_h * _u(rng, 0.15, 0.35)
    parts.append(_t(P.revolve(bowl, 32), z=z_arm))
    th = np.linspace(0.0, np.pi, 20)
    rise = _u(rng, 0.05, 0.15)
    x = span * (1 - np.cos(th)) / 2
    zz = z_arm - rise * np.sin(th) + rise * 0.8 * (1 - np.cos(th)) / 2
    path = np.stack([x, np.zeros_like(x), zz], -1)
    arm = P.tube(path, 0.006, 8)
    cand_h = _u(rng, 0.05, 0.12)
    cup = _smooth_profile([0.0, 0.03, 0.03, 0.02, 0.0], [0.0, 0.004, 0.012, 0.01, 0.01], 8)
    flame = rng.random() < 0.6
    for k in range(n_arms):
        a = 2 * np.pi * k / n_arms
        parts.append(_rot(arm, (0, 0, 1), a))
        tip = np.array([span * np.cos(a), span * np.sin(a), zz[-1]])
        parts.append(_t(P.revolve(cup, 16), *tip))
        parts.append(_t(P.cylinder(0.01, cand_h, 12), *(tip + [0, 0, 0.01])))
        if flame:
            parts.append(P.ellipsoid((0.006, 0.006, 0.015), 8, 6, tip + [0, 0, 0.025 + cand_h]))
    return parts


def _ceiling_fan(rng: np.random.Generator) -> list[Mesh]:
    """Canopy + downrod + revolved motor housing + 3-5 pitched blades on irons (+ light kit)."""
    rod = _u(rng, 0.08, 0.45)
    mr, mh = _u(rng, 0.08, 0.12), _u(rng, 0.07, 0.14)
    n = _ri(rng, 3, 5)
    bl, bw = _u(rng, 0.38, 0.65), _u(rng, 0.1, 0.16)
    pitch = np.radians(_u(rng, 8.0, 16.0))
    motor = _smooth_profile(
        [0.0, mr * 0.6, mr, mr, mr * 0.5, 0.0], [0.0, 0.0, mh * 0.3, mh * 0.7, mh, mh], 14
    )
    parts = [
        P.revolve(motor, 36),
        _t(P.cylinder(0.012, rod, 12), z=mh),
        _t(P.frustum(0.04, 0.07, 0.06, 24), z=mh + rod),
    ]
    z_b = mh * 0.35
    a0 = rng.uniform(0, 2 * np.pi)
    for k in range(n):
        a = a0 + 2 * np.pi * k / n
        blade = P.extrude(P.rounded_rectangle(bl, bw, bw * 0.45, 4), -0.004, 0.004, convex=True)
        blade = _rot(blade, (1, 0, 0), pitch)
        blade = _t(blade, mr + 0.06 + bl / 2, 0.0, z_b - 0.02)
        iron = P.box((0.12, 0.03, 0.01), (mr + 0.02, 0.0, z_b - 0.01))
        parts += [_rot(blade, (0, 0, 1), a), _rot(iron, (0, 0, 1), a)]
    if rng.random() < 0.5:
        lr = mr * _u(rng, 0.6, 1.0)
        bowl = _smooth_profile([0.0, lr, lr * 0.9, 0.0], [-0.08, -0.02, 0.0, 0.0], 12)
        parts.append(P.revolve(bowl, 32))
    return parts


def _light_bulb(rng: np.random.Generator) -> list[Mesh]:
    """Revolved glass (globe + neck) + threaded screw base + insulator + contact tip."""
    Rg = _u(rng, 0.025, 0.04)
    br = _u(rng, 0.012, 0.014)
    bh = _u(rng, 0.018, 0.026)
    neck = _u(rng, 0.015, 0.035)
    pitch = _u(rng, 0.0032, 0.0045)
    zc = bh + neck + Rg * 0.8
    a = np.linspace(-np.pi / 2 + 0.6, np.pi / 2, 14)
    globe = np.stack([Rg * np.cos(a), zc + Rg * np.sin(a)], -1)
    globe[-1, 0] = 0.0
    glass = np.concatenate([[[0.0, bh], [br * 0.95, bh], [br * 1.05, bh + neck * 0.4]], globe])
    z = np.linspace(0.006, bh, 40)
    thread = np.stack([br + 0.0007 * np.sin(2 * np.pi * z / pitch), z], -1)
    base = np.concatenate([[[0.0, 0.006]], thread, [[0.0, bh]]])
    parts = [P.revolve(glass, 32), P.revolve(base, 24), P.frustum(br * 0.5, br * 0.9, 0.006, 16)]
    parts.append(_t(P.sphere(0.003, 8, 4), z=0.0008))
    return parts


def _traffic_light(rng: np.random.Generator) -> list[Mesh]:
    """Pole with base + housing with 3 lamp discs, visors and backplate (or on a mast arm)."""
    H, pr = _u(rng, 2.4, 4.0), _u(rng, 0.05, 0.09)
    hw, hd, hh = _u(rng, 0.24, 0.34), _u(rng, 0.2, 0.3), _u(rng, 0.75, 0.95)
    lr = min(hw, hh / 3) * _u(rng, 0.32, 0.42)
    parts = [P.cylinder(pr, H, 20), P.frustum(pr * 2.5, pr * 1.2, 0.15, 20)]
    arm = rng.random() < 0.3
    if arm:
        reach = _u(rng, 0.8, 2.0)
        parts.append(P.cylinder_between((0, 0, H - 0.1), (reach, 0, H - 0.1), pr * 0.7, 12))
        cx, cz = reach, H - 0.15 - hh / 2
    else:
        cx, cz = 0.0, H + hh / 2
    housing = [P.box((hd, hw, hh), (cx, 0.0, cz))]
    if rng.random() < 0.5:
        housing.append(P.box((0.02, hw * 1.6, hh * 1.1), (cx - hd / 2 - 0.01, 0.0, cz)))
    for k in (-1, 0, 1):
        z = cz + k * hh / 3
        housing.append(P.cylinder_between((cx + hd / 2, 0, z), (cx + hd / 2 + 0.012, 0, z), lr, 20))
        housing.append(
            P.box((lr * 1.5, lr * 2.3, 0.008), (cx + hd / 2 + lr * 0.75, 0, z + lr * 1.05))
        )
    return parts + housing

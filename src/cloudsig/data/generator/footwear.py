"""Family of confusable classes: footwear (shoe, boot, slipper, wedge shoe; Table 3.1). One
builder, :func:`_footwear`, extrudes a sole outline from :func:`_foot_outline` and adds the
upper; each kind's uniform ranges in :data:`_FOOT` overlap with the others'."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from cloudsig.data import primitives as P
from cloudsig.data.generator.shapes import _ri, _rot, _scale, _t, _u
from cloudsig.data.mesh import Mesh


def _foot_outline(
    L: float, wb: float, wh: float, arch: float, n: int = 22
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Foot-shaped outline (heel at -x, toe at +x) and each point's position s in [0, 1]."""
    u = np.linspace(0.0, 1.0, n)
    s = (1.0 - np.cos(np.pi * u)) / 2.0
    knots = [0.0, 0.12, 0.35, 0.55, 0.72, 0.88, 1.0]
    vals = [wh, wh, 0.88 * wh + 0.12 * wb, wb, wb, 0.82 * wb, 0.55 * wb]
    half = np.interp(s, knots, vals) / 2 * np.sqrt(np.clip(1.0 - (2 * s - 1) ** 8, 0.0, 1.0))
    inner = half * (1.0 - arch * np.exp(-(((s - 0.42) / 0.13) ** 2)))
    x = -L / 2 + s * L
    # heel point, outer side heel -> toe (without the ends), toe point, inner side toe -> heel
    outer = np.stack([x, half], -1)[1:-1]
    inner_pts = np.stack([x, -inner], -1)[::-1][1:-1]
    pts = np.concatenate([[[x[0], 0.0]], outer, [[x[-1], 0.0]], inner_pts])
    ss = np.concatenate([[0.0], s[1:-1], [1.0], s[::-1][1:-1]])
    return pts, ss


_FOOT: dict[str, dict[str, tuple[float, float]]] = {
    "shoe": {
        "L": (0.24, 0.32),
        "wb": (0.085, 0.11),
        "sole": (0.012, 0.025),
        "heel": (0.01, 0.03),
        "collar": (0.06, 0.10),
        "instep": (0.07, 0.10),
        "toe": (0.03, 0.05),
    },
    "boot": {
        "L": (0.25, 0.33),
        "wb": (0.09, 0.115),
        "sole": (0.015, 0.03),
        "heel": (0.015, 0.045),
        "collar": (0.08, 0.11),
        "instep": (0.08, 0.11),
        "toe": (0.035, 0.055),
    },
    "slipper": {
        "L": (0.23, 0.31),
        "wb": (0.085, 0.115),
        "sole": (0.01, 0.025),
        "heel": (0.0, 0.012),
        "collar": (0.02, 0.04),
        "instep": (0.05, 0.08),
        "toe": (0.03, 0.05),
    },
    "wedge_shoe": {
        "L": (0.22, 0.28),
        "wb": (0.075, 0.095),
        "sole": (0.01, 0.02),
        "heel": (0.04, 0.10),
        "collar": (0.04, 0.07),
        "instep": (0.03, 0.06),
        "toe": (0.025, 0.04),
    },
}


def _footwear(rng: np.random.Generator, kind: str) -> list[Mesh]:
    """Sole (extruded foot outline, wedge-shaped or with a heel block) + lofted upper + extras."""
    r = {k: _u(rng, *v) for k, v in _FOOT[kind].items()}
    L, wb, t = r["L"], r["wb"], r["sole"]
    wh = wb * _u(rng, 0.62, 0.78)
    arch = _u(rng, 0.1, 0.3)
    pts, s = _foot_outline(L, wb, wh, arch)
    spring = _u(rng, 0.0, 0.015)
    lift = spring * np.clip((s - 0.8) / 0.2, 0.0, 1.0) ** 2
    parts: list[Mesh] = []
    if kind == "wedge_shoe":
        wedge = np.clip((0.75 - s) / 0.6, 0.0, 1.0)
        bottom = lift
        top = lift + t + r["heel"] * wedge
        parts.append(P.extrude(pts, bottom, top))
    else:
        heel = r["heel"]
        raise_ = heel * (1.0 - np.clip((s - 0.22) / 0.28, 0.0, 1.0))
        bottom = lift + raise_
        top = bottom + t
        parts.append(P.extrude(pts, bottom, top))
        if heel > 0.004:
            hmask = s <= 0.24
            parts.append(P.extrude(pts[hmask] * [1.0, 0.95], 0.0, heel + 0.002))
    knots = [0.0, 0.2, 0.45, 0.7, 0.9, 1.0]
    vals = [
        r["collar"],
        r["collar"] * 0.95,
        r["instep"],
        r["instep"] * 0.75,
        r["toe"],
        r["toe"] * 0.5,
    ]
    height = np.interp(s, knots, vals)
    inset = pts * [0.97, 0.92]
    if kind == "slipper":
        s_open = _u(rng, 0.3, 0.5)
        mask = s >= s_open
        if rng.random() < 0.5:  # closed-back slipper with a low back
            height = np.where(s < s_open, r["collar"], height)
            mask = np.ones_like(mask)
        parts.append(P.extrude(inset[mask], top[mask] - 0.002, top[mask] + height[mask]))
    else:
        parts.append(P.extrude(inset, top - 0.002, top + height))
    if kind == "boot":
        shaft_h = _u(rng, 0.10, 0.35)
        a = L * _u(rng, 0.16, 0.22)
        b = wh * _u(rng, 0.42, 0.52)
        x_c = -L / 2 + a * 1.05
        z_base = float(np.interp(0.15, s[: len(s) // 2], top[: len(s) // 2])) + r["collar"] * 0.5
        shaft = P.extrude(
            P.ellipse_outline(a, b, 24), 0.0, shaft_h + r["collar"] * 0.5, convex=True
        )
        lean = np.radians(_u(rng, 0.0, 12.0))
        parts.append(_rot(_t(shaft, x_c, 0.0, z_base), (0, 1, 0), lean, (x_c, 0.0, z_base)))
    half_s, half_top = s[: len(s) // 2 + 1], (top + height)[: len(s) // 2 + 1]  # heel -> toe
    if kind == "shoe":  # tongue sloping down towards the toe, laces across the instep
        x_t = -L / 2 + 0.55 * L
        z_t = float(np.interp(0.55, half_s, half_top)) + 0.004
        tongue = P.box((0.09, 0.05, 0.006), (x_t, 0.0, z_t))
        slope = np.radians(_u(rng, 10, 25))
        parts.append(_rot(tongue, (0, 1, 0), slope, (x_t, 0.0, z_t)))
        for k in range(_ri(rng, 3, 6)):
            xk = x_t + 0.035 - k * 0.012
            zk = z_t + 0.004 - (xk - x_t) * np.tan(slope)
            parts.append(P.cylinder_between((xk, -0.025, zk), (xk, 0.025, zk), 0.002, 6))
    if kind == "wedge_shoe" and rng.random() < 0.6:  # ankle strap
        z_s = float(np.interp(0.1, half_s, half_top)) - 0.01
        strap = P.torus(wh * 0.55, 0.004, 24, 6)
        parts.append(_t(_scale(strap, 1.2, 1.0, 1.0), -L / 2 + wh * 0.6, 0.0, z_s))
    return parts

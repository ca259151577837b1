"""Family of confusable classes: vessels with handles (coffee cup, mug, sugar bowl; Table 3.1).
One builder, :func:`_handled_vessel`, revolves an open vessel (:func:`_open_vessel`) and adds
handles (:func:`_handle`), with overlapping uniform ranges per kind in :data:`_VESSEL`."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from cloudsig.data import primitives as P
from cloudsig.data.generator.shapes import _rot, _smooth_profile, _t, _u
from cloudsig.data.mesh import Mesh

_VESSEL = {
    "coffee_cup": {
        "H": (0.05, 0.09),
        "r_top": (0.034, 0.05),
        "taper": (0.6, 0.85),
        "bulge": (0.0, 0.006),
        "reach": (0.014, 0.026),
        "wire": (0.003, 0.005),
    },
    "mug": {
        "H": (0.075, 0.12),
        "r_top": (0.036, 0.05),
        "taper": (0.85, 1.0),
        "bulge": (-0.002, 0.004),
        "reach": (0.018, 0.035),
        "wire": (0.005, 0.008),
    },
    "sugar_bowl": {
        "H": (0.055, 0.10),
        "r_top": (0.038, 0.058),
        "taper": (0.6, 0.9),
        "bulge": (0.006, 0.02),
        "reach": (0.012, 0.025),
        "wire": (0.003, 0.006),
    },
}


def _open_vessel(
    r_of_z: Callable[[NDArray], NDArray], H: float, wall: float, floor: float, n: int = 16
) -> NDArray[np.float64]:
    """(r, z) profile of a thick-walled open vessel whose outer radius is ``r_of_z``."""
    z = np.linspace(0.0, H, n)
    ro = r_of_z(z)
    zi = np.linspace(H, floor, n)
    ri = r_of_z(zi) - wall
    outer = np.stack([ro, z], -1)
    inner = np.stack([ri, zi], -1)
    return np.concatenate([[[0.0, 0.0]], outer, inner, [[0.0, floor]]])


def _handle(
    r_of_z: Callable[[NDArray], NDArray],
    z_lo: float,
    z_hi: float,
    reach: float,
    wire: float,
    angle: float = 0.0,
) -> Mesh:
    """C-shaped handle tube in the xz plane, attached to the wall between ``z_lo`` and ``z_hi``."""
    th = np.linspace(-np.pi / 2, np.pi / 2, 24)
    zc, hh = (z_lo + z_hi) / 2, (z_hi - z_lo) / 2
    z = zc + hh * np.sin(th)
    x = r_of_z(z) - wire + reach * np.cos(th) ** 0.7
    path = np.stack([x, np.zeros_like(x), z], -1)
    return _rot(P.tube(path, wire, 10), (0, 0, 1), angle)


def _handled_vessel(rng: np.random.Generator, kind: str) -> list[Mesh]:
    """Revolved open body + handle(s) + saucer (cup) or lid with knob (sugar bowl)."""
    r = {k: _u(rng, *v) for k, v in _VESSEL[kind].items()}
    H, rt, rb, bulge = r["H"], r["r_top"], r["r_top"] * r["taper"], r["bulge"]
    wall = _u(rng, 0.003, 0.006)

    def radius(z: NDArray) -> NDArray:
        return rb + (rt - rb) * (z / H) + bulge * np.sin(np.pi * z / H)

    z_off = 0.0
    parts: list[Mesh] = []
    if kind == "coffee_cup" and rng.random() < 0.6:  # saucer
        rs = rt * _u(rng, 1.5, 2.0)
        saucer = _smooth_profile(
            [0.0, rs * 0.45, rs, rs, rs * 0.5, 0.0], [0.0, 0.0, 0.014, 0.018, 0.006, 0.006], 14
        )
        parts.append(P.revolve(saucer, 40))
        z_off = 0.006
    body = P.revolve(_open_vessel(radius, H, wall, 0.006), 36)
    parts.append(_t(body, z=z_off))
    n_handles = 1
    if kind == "sugar_bowl":
        n_handles = 2 if rng.random() < 0.75 else 0
        lid_h = _u(rng, 0.012, 0.03)
        lid = _smooth_profile(
            [0.0, rt + 0.003, rt + 0.003, rt * 0.6, 0.0],
            [H, H, H + 0.004, H + lid_h, H + lid_h],
            14,
        )
        parts.append(P.revolve(lid, 36))
        parts.append(P.sphere(_u(rng, 0.006, 0.012), 12, 6, (0.0, 0.0, H + lid_h + 0.006)))
    lo, hi = H * _u(rng, 0.15, 0.35), H * _u(rng, 0.7, 0.88)
    for k in range(n_handles):
        parts.append(_t(_handle(radius, lo, hi, r["reach"], r["wire"], np.pi * k), z=z_off))
    if n_handles == 0:  # lug handles
        for k in (0, 1):
            lug = P.torus(0.01, 0.003, 16, 6, arc=np.pi)
            lug = _t(_rot(lug, (1, 0, 0), np.pi / 2), radius(np.array([0.7 * H]))[0], 0.0, 0.7 * H)
            parts.append(_rot(lug, (0, 0, 1), np.pi * k))
    return parts

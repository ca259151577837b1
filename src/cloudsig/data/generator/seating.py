"""Family of confusable classes: seating (chair, armchair, office chair, sofa, lounge, ottoman,
bench; Table 3.1). One builder, :func:`_seating`, draws each kind's shape from uniform ranges in
:data:`_SEATING` (metres, degrees) that overlap between kinds on purpose."""

from __future__ import annotations

import numpy as np

from cloudsig.data import primitives as P
from cloudsig.data.generator.shapes import _ri, _rot, _t, _u
from cloudsig.data.mesh import Mesh

# Uniform ranges (metres, degrees) per kind; they overlap between kinds on purpose.
_SEATING: dict[str, dict[str, tuple[float, float]]] = {
    "chair": {
        "width": (0.40, 0.55),
        "depth": (0.40, 0.55),
        "seat_h": (0.42, 0.50),
        "cushion": (0.02, 0.07),
        "back_h": (0.35, 0.55),
        "tilt": (0, 15),
        "back_t": (0.02, 0.06),
        "leg_w": (0.025, 0.05),
        "arm_h": (0.18, 0.25),
        "arm_w": (0.04, 0.06),
    },
    "armchair": {
        "width": (0.60, 0.95),
        "depth": (0.62, 0.90),
        "seat_h": (0.38, 0.48),
        "cushion": (0.08, 0.20),
        "back_h": (0.30, 0.55),
        "tilt": (5, 20),
        "back_t": (0.10, 0.22),
        "leg_w": (0.03, 0.06),
        "arm_h": (0.15, 0.30),
        "arm_w": (0.08, 0.20),
    },
    "office_chair": {
        "width": (0.45, 0.56),
        "depth": (0.43, 0.52),
        "seat_h": (0.42, 0.55),
        "cushion": (0.05, 0.10),
        "back_h": (0.38, 0.65),
        "tilt": (5, 20),
        "back_t": (0.03, 0.08),
        "leg_w": (0.025, 0.04),
        "arm_h": (0.18, 0.26),
        "arm_w": (0.05, 0.08),
    },
    "sofa": {
        "width": (1.40, 2.40),
        "depth": (0.75, 1.00),
        "seat_h": (0.38, 0.48),
        "cushion": (0.10, 0.20),
        "back_h": (0.30, 0.55),
        "tilt": (5, 20),
        "back_t": (0.12, 0.25),
        "leg_w": (0.03, 0.06),
        "arm_h": (0.12, 0.30),
        "arm_w": (0.10, 0.25),
    },
    "lounge": {
        "width": (0.55, 0.85),
        "depth": (1.45, 2.00),
        "seat_h": (0.30, 0.45),
        "cushion": (0.05, 0.15),
        "back_h": (0.45, 0.80),
        "tilt": (28, 55),
        "back_t": (0.05, 0.15),
        "leg_w": (0.03, 0.05),
        "arm_h": (0.12, 0.25),
        "arm_w": (0.06, 0.15),
    },
    "ottoman": {
        "width": (0.40, 0.95),
        "depth": (0.40, 0.80),
        "seat_h": (0.33, 0.48),
        "cushion": (0.10, 0.25),
        "back_h": (0.0, 0.0),
        "tilt": (0, 0),
        "back_t": (0.0, 0.0),
        "leg_w": (0.03, 0.06),
        "arm_h": (0.0, 0.0),
        "arm_w": (0.0, 0.0),
    },
    "bench": {
        "width": (0.90, 1.80),
        "depth": (0.30, 0.50),
        "seat_h": (0.40, 0.48),
        "cushion": (0.03, 0.08),
        "back_h": (0.30, 0.45),
        "tilt": (5, 20),
        "back_t": (0.03, 0.05),
        "leg_w": (0.04, 0.07),
        "arm_h": (0.15, 0.25),
        "arm_w": (0.04, 0.07),
    },
}


def _seating(rng: np.random.Generator, kind: str) -> list[Mesh]:
    """Seat + back + arms + legs/plinth/star base; x is depth (front +x), y width, z up."""
    r = {k: _u(rng, *v) for k, v in _SEATING[kind].items()}
    W, D, seat_h, cush = r["width"], r["depth"], r["seat_h"], r["cushion"]
    back_h, tilt, back_t, leg_w = r["back_h"], np.radians(r["tilt"]), r["back_t"], r["leg_w"]
    upholstered = kind in ("armchair", "sofa", "lounge", "ottoman")
    arms = {
        "chair": rng.random() < 0.2,
        "armchair": True,
        "office_chair": rng.random() < 0.75,
        "sofa": rng.random() < 0.9,
        "lounge": rng.random() < 0.4,
        "ottoman": False,
        "bench": rng.random() < 0.35,
    }[kind]
    has_back = kind != "ottoman" and not (kind == "bench" and rng.random() < 0.5)
    base = {
        "chair": "legs",
        "armchair": "legs" if rng.random() < 0.6 else "plinth",
        "office_chair": "star",
        "sofa": "legs" if rng.random() < 0.8 else "plinth",
        "lounge": "legs",
        "ottoman": "legs" if rng.random() < 0.5 else "plinth",
        "bench": "slab" if rng.random() < 0.5 else "legs",
    }[kind]
    parts: list[Mesh] = []
    seat_bottom = seat_h - cush
    frame_h = min(_u(rng, 0.08, 0.18), seat_bottom - 0.04) if upholstered else 0.0
    frame_bottom = seat_bottom - frame_h  # upholstered: the box under the cushion
    x_back = -D / 2 + (back_t if (upholstered and has_back) else 0.0)
    seat_d = D / 2 - x_back
    seat_cx = (D / 2 + x_back) / 2
    # --- seat ----------------------------------------------------------------------------
    round_top = kind == "ottoman" and rng.random() < 0.35
    if round_top:
        parts.append(_t(P.cylinder(W / 2, cush, 40), z=seat_bottom))
        parts.append(_t(P.cylinder(W / 2 * 0.97, frame_h, 40), z=frame_bottom))
    else:
        n_cush = _ri(rng, 2, 3) if kind == "sofa" else 1
        if kind == "bench" and rng.random() < 0.5:  # slatted bench seat
            n = _ri(rng, 3, 5)
            gap = 0.01
            sw = (seat_d - gap * (n - 1)) / n
            cx = x_back + sw / 2 + np.arange(n) * (sw + gap)
            c = np.stack([cx, np.zeros(n), np.full(n, seat_h - cush / 2)], -1)
            parts.append(P.boxes(c, (sw, W, cush)))
        else:
            cw = W / n_cush
            for i in range(n_cush):
                cy = -W / 2 + cw * (i + 0.5)
                if upholstered:
                    m = P.superellipsoid((seat_d / 2, cw / 2 * 0.98, cush / 2), 0.25, 24, 12)
                    parts.append(_t(m, seat_cx, cy, seat_h - cush / 2))
                else:
                    parts.append(P.box((seat_d, cw, cush), (seat_cx, cy, seat_h - cush / 2)))
        if upholstered:
            parts.append(P.box((D, W, frame_h), (0.0, 0.0, frame_bottom + frame_h / 2)))
        if kind == "ottoman":  # tufting buttons
            nb = _ri(rng, 2, 4)
            bx, by = np.meshgrid(np.linspace(-D / 3, D / 3, nb), np.linspace(-W / 3, W / 3, nb))
            for x, y in zip(bx.ravel(), by.ravel()):
                parts.append(P.sphere(0.012, 8, 4, (x, y, seat_h)))
    # --- support -------------------------------------------------------------------------
    leg_top = frame_bottom
    if base == "legs":
        inset = leg_w
        xs = np.array([1, 1, -1, -1]) * (D / 2 - inset)
        ys = np.array([1, -1, 1, -1]) * (W / 2 - inset)
        if round_top:
            a = np.pi / 4 + np.pi / 2 * np.arange(4)
            xs, ys = 0.75 * W / 2 * np.cos(a), 0.75 * W / 2 * np.sin(a)
        if rng.random() < 0.5:
            taper = _u(rng, 0.9, 1.3)
            for x, y in zip(xs, ys):
                parts.append(
                    P.cylinder_between(
                        (x, y, 0.0), (x, y, leg_top), leg_w / 2, 12, r1=leg_w / 2 * taper
                    )
                )
        else:
            c = np.stack([xs, ys, np.full(4, leg_top / 2)], -1)
            parts.append(P.boxes(c, (leg_w, leg_w, leg_top)))
        if kind in ("chair", "bench") and rng.random() < 0.5:  # stretchers
            zs = leg_top * _u(rng, 0.2, 0.4)
            for sy in (-1, 1):
                c = (0.0, sy * (W / 2 - inset), zs)
                parts.append(P.box((D - 2 * inset, leg_w * 0.6, leg_w * 0.6), c))
    elif base == "plinth":
        if round_top:
            parts.append(P.cylinder(W / 2 * 0.9, leg_top, 40))
        else:
            parts.append(P.box((D * 0.94, W * 0.94, leg_top), (0.0, 0.0, leg_top / 2)))
    elif base == "slab":
        for sy in (-1, 1):
            y = sy * (W / 2 - _u(rng, 0.05, 0.15))
            parts.append(P.box((seat_d * 0.9, leg_w, seat_bottom), (seat_cx, y, seat_bottom / 2)))
        parts.append(P.box((leg_w, W * 0.7, leg_w), (seat_cx, 0.0, seat_bottom * 0.3)))
    else:  # office star base: gas column, five spokes, casters
        caster_r = _u(rng, 0.022, 0.035)
        hub_z = 2 * caster_r + 0.03
        spoke = _u(rng, 0.26, 0.34)
        col_r = _u(rng, 0.022, 0.035)
        parts.append(
            P.cylinder_between((0, 0, hub_z - 0.02), (0, 0, seat_bottom - 0.04), col_r, 16)
        )
        parts.append(P.cylinder_between((0, 0, hub_z - 0.03), (0, 0, hub_z + 0.03), 0.05, 16))
        parts.append(P.box((0.22, 0.18, 0.04), (0.0, 0.0, seat_bottom - 0.02)))
        a0 = rng.uniform(0, 2 * np.pi)
        for k in range(5):
            a = a0 + 2 * np.pi * k / 5
            end = np.array([spoke * np.cos(a), spoke * np.sin(a), 2 * caster_r + 0.005])
            parts.append(P.cylinder_between((0, 0, hub_z), end, 0.018, 8))
            parts.append(P.sphere(caster_r, 12, 6, end - [0, 0, caster_r]))
    # --- back (tilted backwards about its lower rear edge) --------------------------------
    if has_back and back_h > 0:

        def lean(m: Mesh, z_pivot: float) -> Mesh:
            return _rot(m, (0, 1, 0), -tilt, (-D / 2, 0.0, z_pivot))

        bx = -D / 2 + back_t / 2
        if kind == "office_chair":
            gap = _u(rng, 0.04, 0.12)
            bw = W * _u(rng, 0.85, 1.0)
            back = P.superellipsoid((back_t / 2, bw / 2, back_h / 2), 0.35, 24, 12)
            back = _t(back, bx, 0.0, seat_h + gap + back_h / 2)
            post = P.box((0.025, 0.06, gap + 0.15), (-D / 2 + 0.0125, 0.0, seat_h + gap / 2 - 0.02))
            parts += [lean(back, seat_h), lean(post, seat_h)]
        elif upholstered:
            z0 = frame_bottom
            height = seat_h + back_h - z0
            back = P.superellipsoid((back_t / 2, W / 2, height / 2), 0.2, 24, 12)
            parts.append(lean(_t(back, bx, 0.0, z0 + height / 2), z0))
        else:
            if rng.random() < 0.4:  # slatted back with a top rail
                n = _ri(rng, 3, 6)
                ys = np.linspace(-W / 2 + 0.03, W / 2 - 0.03, n)
                c = np.stack([np.full(n, bx), ys, np.full(n, seat_h + back_h / 2)], -1)
                parts.append(lean(P.boxes(c, (back_t, min(0.04, W / (2 * n)), back_h)), seat_h))
                rail = P.box((back_t, W, 0.06), (bx, 0.0, seat_h + back_h - 0.03))
                parts.append(lean(rail, seat_h))
            else:
                panel = P.box((back_t, W, back_h * 0.7), (bx, 0.0, seat_h + back_h * 0.65))
                parts.append(lean(panel, seat_h))
            for sy in (-1, 1):  # rear posts carry the back
                post = P.box(
                    (back_t, leg_w, back_h), (bx, sy * (W / 2 - leg_w / 2), seat_h + back_h / 2)
                )
                parts.append(lean(post, seat_h))
    # --- arms ----------------------------------------------------------------------------
    if arms:
        arm_h, arm_w = r["arm_h"], r["arm_w"]
        if upholstered:
            z0, top = (frame_bottom if base == "legs" else 0.0), seat_h + arm_h
            sides = (-1, 1) if kind != "lounge" else (int(rng.choice([-1, 1])),)
            for sy in sides:
                arm = P.superellipsoid((D / 2, arm_w / 2, (top - z0) / 2), 0.2, 24, 12)
                parts.append(_t(arm, 0.0, sy * (W / 2 + arm_w / 2), (top + z0) / 2))
        else:
            for sy in (-1, 1):
                y = sy * (W / 2 - arm_w / 2)
                parts.append(P.box((D * 0.6, arm_w, 0.025), (0.0, y, seat_h + arm_h)))
                parts.append(P.box((0.03, 0.03, arm_h), (D * 0.1, y, seat_h + arm_h / 2)))
    return parts

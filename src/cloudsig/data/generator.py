"""Procedural default dataset: the dissertation's 50 classes with Table 3.1's counts (Section 3.5).

The dissertation's dataset is 300 objects of 50 classes, "with different orientations,
translations and scales", scaled to real-world size in metres, from paper clips to trucks
(Section 3.5, Table 3.1). Those models are not public, so this module builds a stand-in: every
class is a parametric *assembly* of primitives (:mod:`cloudsig.data.primitives`) whose shape
parameters are drawn from uniform ranges, in real-world metres, then randomly rotated
(uniform on SO(3)), translated and isotropically jittered by up to +-15 %.

To keep the recognition task honest, confusable classes come from one shared generator family
with overlapping parameter ranges (vehicles; seating; footwear; vessels with handles; revolved
containers), so a classifier cannot separate them perfectly.

Everything is a pure function of ``(class_name, seed)``; seeds derive from the global seed and
the object id with BLAKE2b (stable across Python processes, unlike ``hash()``).
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from cloudsig.data import primitives as P
from cloudsig.data.mesh import Mesh

__all__ = [
    "CLASS_COUNTS",
    "SIZE_JITTER",
    "ObjectSpec",
    "dataset_plan",
    "generate_canonical",
    "generate_object",
    "generate_parts",
    "object_seed",
]

#: Table 3.1: object classes (snake_case, in the table's order) and their number of instances.
CLASS_COUNTS: dict[str, int] = {
    "armchair": 4,
    "barrel": 4,
    "bench": 4,
    "beverage_can": 8,
    "book": 8,
    "boot": 4,
    "broom": 4,
    "brush": 4,
    "candle_holder": 12,
    "car": 24,
    "ceiling_fan": 4,
    "cello": 4,
    "cellphone": 16,
    "chair": 8,
    "chandelier": 4,
    "circle_table": 4,
    "coffee_cup": 4,
    "clip": 4,
    "door_handle": 4,
    "fruit_case": 4,
    "garbage_can": 4,
    "glass_bottle": 4,
    "gun": 16,
    "knife": 12,
    "ladder": 4,
    "light_bulb": 4,
    "lounge": 4,
    "mixer_truck": 4,
    "mug": 4,
    "office_chair": 4,
    "oil_tank": 4,
    "ottoman": 8,
    "pencil": 4,
    "plastic_bottle": 4,
    "ring": 4,
    "ruler": 4,
    "shoe": 4,
    "slipper": 4,
    "soap": 4,
    "soccer_ball": 8,
    "sofa": 4,
    "sport_car": 4,
    "spray_can": 8,
    "sugar_bowl": 4,
    "table": 4,
    "traffic_light": 4,
    "truck": 4,
    "wedge_shoe": 4,
    "wine_container": 4,
    "wine_glass": 20,
}

#: Isotropic size jitter per instance: scale factor drawn uniformly from [1 - j, 1 + j].
SIZE_JITTER = 0.15
#: Translation of an instance: uniform per axis in +- this many bounding-box diagonals.
TRANSLATION_SIZES = 2.0


# ============================================================================================
# Dataset plan and seeds
# ============================================================================================
@dataclass(frozen=True)
class ObjectSpec:
    """One object of the dataset plan: id (``wine_glass_003``), class, 1-based instance, seed,
    and ``source`` (``"cad"`` or ``"scan"``; Section 3.2's model and scanner resources)."""

    object_id: str
    class_name: str
    instance: int
    seed: int
    source: str


def object_seed(global_seed: int, object_id: str) -> int:
    """Stable 63-bit seed of one object: BLAKE2b of ``f"{global_seed}:{object_id}"``."""
    digest = hashlib.blake2b(f"{global_seed}:{object_id}".encode(), digest_size=8).digest()
    return int.from_bytes(digest, "little") >> 1


def _check_class(class_name: str) -> None:
    if class_name not in CLASS_COUNTS:
        raise ValueError(f"unknown class {class_name!r}; valid classes: {', '.join(CLASS_COUNTS)}")


def dataset_plan(
    global_seed: int,
    scan_fraction: float,
    classes: list[str] | None = None,
    instances_per_class: int | None = None,
) -> list[ObjectSpec]:
    """The objects to generate, in Table 3.1 order (Section 3.5).

    ``classes`` restricts the plan (None: all 50); ``instances_per_class`` caps each class's
    count (small test configurations). ``round(scan_fraction * n)`` objects get
    ``source="scan"``: those with the smallest seeded uniform key, a deterministic choice.
    """
    if not 0.0 <= scan_fraction <= 1.0:
        raise ValueError(f"scan_fraction must be in [0, 1], got {scan_fraction}")
    if instances_per_class is not None and instances_per_class < 1:
        raise ValueError(f"instances_per_class must be >= 1, got {instances_per_class}")
    wanted = list(CLASS_COUNTS) if classes is None else list(classes)
    for name in wanted:
        _check_class(name)
    chosen = [c for c in CLASS_COUNTS if c in set(wanted)]
    ids: list[tuple[str, str, int]] = []
    for name in chosen:
        count = CLASS_COUNTS[name]
        if instances_per_class is not None:
            count = min(count, instances_per_class)
        ids.extend((f"{name}_{i:03d}", name, i) for i in range(1, count + 1))
    keys = np.array(
        [
            np.random.default_rng(object_seed(global_seed, f"{oid}#source")).random()
            for oid, _, _ in ids
        ]
    )
    n_scan = round(scan_fraction * len(ids))
    scan = np.zeros(len(ids), dtype=bool)
    scan[np.argsort(keys, kind="stable")[:n_scan]] = True
    return [
        ObjectSpec(oid, name, inst, object_seed(global_seed, oid), "scan" if s else "cad")
        for (oid, name, inst), s in zip(ids, scan)
    ]


# ============================================================================================
# Small helpers
# ============================================================================================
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


# ============================================================================================
# Family: seating (chair, armchair, office chair, sofa, lounge, ottoman, bench)
# ============================================================================================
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


# ============================================================================================
# Family: vehicles (car, sport car, truck, mixer truck)
# ============================================================================================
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


# ============================================================================================
# Family: footwear (shoe, boot, slipper, wedge shoe)
# ============================================================================================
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


# ============================================================================================
# Family: vessels with handles (coffee cup, mug, sugar bowl)
# ============================================================================================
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


# ============================================================================================
# Family: revolved containers
# ============================================================================================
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


# ============================================================================================
# Individual classes
# ============================================================================================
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


def _soap(rng: np.random.Generator) -> list[Mesh]:
    """Rounded soap bar (superellipsoid) + embossed oval on the top face."""
    a, b, c = _u(rng, 0.035, 0.05), _u(rng, 0.022, 0.034), _u(rng, 0.01, 0.018)
    e = _u(rng, 0.25, 0.5)
    bar = P.superellipsoid((a, b, c), e, 32, 16)
    emboss = P.superellipsoid((a * 0.6, b * 0.55, 0.002), 0.6, 24, 8)
    return [bar, _t(emboss, z=c * 0.98)]


# ============================================================================================
# Registry and public generators
# ============================================================================================
_BUILDERS: dict[str, Callable[[np.random.Generator], list[Mesh]]] = {
    "armchair": lambda g: _seating(g, "armchair"),
    "barrel": lambda g: _container(g, "barrel"),
    "bench": lambda g: _seating(g, "bench"),
    "beverage_can": lambda g: _container(g, "beverage_can"),
    "book": _book,
    "boot": lambda g: _footwear(g, "boot"),
    "broom": _broom,
    "brush": _brush,
    "candle_holder": _candle_holder,
    "car": lambda g: _car(g, "car"),
    "ceiling_fan": _ceiling_fan,
    "cello": _cello,
    "cellphone": _cellphone,
    "chair": lambda g: _seating(g, "chair"),
    "chandelier": _chandelier,
    "circle_table": _circle_table,
    "coffee_cup": lambda g: _handled_vessel(g, "coffee_cup"),
    "clip": _clip,
    "door_handle": _door_handle,
    "fruit_case": _fruit_case,
    "garbage_can": lambda g: _container(g, "garbage_can"),
    "glass_bottle": lambda g: _container(g, "glass_bottle"),
    "gun": _gun,
    "knife": _knife,
    "ladder": _ladder,
    "light_bulb": _light_bulb,
    "lounge": lambda g: _seating(g, "lounge"),
    "mixer_truck": lambda g: _truck(g, mixer=True),
    "mug": lambda g: _handled_vessel(g, "mug"),
    "office_chair": lambda g: _seating(g, "office_chair"),
    "oil_tank": lambda g: _container(g, "oil_tank"),
    "ottoman": lambda g: _seating(g, "ottoman"),
    "pencil": _pencil,
    "plastic_bottle": lambda g: _container(g, "plastic_bottle"),
    "ring": _ring,
    "ruler": _ruler,
    "shoe": lambda g: _footwear(g, "shoe"),
    "slipper": lambda g: _footwear(g, "slipper"),
    "soap": _soap,
    "soccer_ball": _soccer_ball,
    "sofa": lambda g: _seating(g, "sofa"),
    "sport_car": lambda g: _car(g, "sport_car"),
    "spray_can": lambda g: _container(g, "spray_can"),
    "sugar_bowl": lambda g: _handled_vessel(g, "sugar_bowl"),
    "table": _table,
    "traffic_light": _traffic_light,
    "truck": lambda g: _truck(g, mixer=False),
    "wedge_shoe": lambda g: _footwear(g, "wedge_shoe"),
    "wine_container": lambda g: _container(g, "wine_container"),
    "wine_glass": _wine_glass,
}
assert list(_BUILDERS) == list(CLASS_COUNTS)


def generate_parts(class_name: str, rng: np.random.Generator) -> list[Mesh]:
    """The parts of one upright, unjittered instance of ``class_name`` (metres, z up)."""
    _check_class(class_name)
    return _BUILDERS[class_name](rng)


def _centered(mesh: Mesh) -> Mesh:
    lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    return _t(mesh, *(-(lo + hi) / 2))


def generate_canonical(class_name: str, rng: np.random.Generator) -> Mesh:
    """One upright instance (z up), its bounding box centred on the origin, without jitter."""
    return _centered(Mesh.merge(*generate_parts(class_name, rng)))


def generate_object(class_name: str, seed: int) -> Mesh:
    """One dataset object: a pure function of ``(class_name, seed)`` (Section 3.5).

    Draws the class's shape parameters, then an isotropic size jitter in
    ``[1 - SIZE_JITTER, 1 + SIZE_JITTER]``, a rotation uniform on SO(3), and a translation of up
    to ``TRANSLATION_SIZES`` bounding-box diagonals per axis, all from ``default_rng(seed)``.
    """
    rng = np.random.default_rng(seed)
    mesh = generate_canonical(class_name, rng)
    scale = 1.0 + SIZE_JITTER * (2.0 * rng.random() - 1.0)
    rotation = P.random_rotation(rng)
    diag = float(np.linalg.norm(mesh.vertices.max(axis=0) - mesh.vertices.min(axis=0)))
    translation = rng.uniform(-1.0, 1.0, 3) * TRANSLATION_SIZES * diag * scale
    return mesh.transformed(rotation, translation, scale)

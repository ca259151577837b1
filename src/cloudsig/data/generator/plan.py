"""The dataset plan of Table 3.1 (Section 3.5): the 50 classes and their instance counts
(:data:`CLASS_COUNTS`), the per-instance size jitter and translation range, the
:class:`ObjectSpec` of one object, its BLAKE2b seed (:func:`object_seed`) and
:func:`dataset_plan`, which lists the objects in Table 3.1 order and picks the scanned ones."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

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

"""The registry of the 50 class builders (:data:`_BUILDERS`, in Table 3.1 order) and the public
generators: :func:`generate_parts` (the parts of one upright instance),
:func:`generate_canonical` (merged and centred) and :func:`generate_object` (one dataset object
with size jitter, a random rotation and a translation; Section 3.5)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from cloudsig.data import primitives as P
from cloudsig.data.generator.containers import _container
from cloudsig.data.generator.footwear import _footwear
from cloudsig.data.generator.furniture import _circle_table, _door_handle, _ladder, _table
from cloudsig.data.generator.household import (
    _book,
    _cello,
    _cellphone,
    _fruit_case,
    _ring,
    _soap,
    _soccer_ball,
    _wine_glass,
)
from cloudsig.data.generator.lighting import (
    _candle_holder,
    _ceiling_fan,
    _chandelier,
    _light_bulb,
    _traffic_light,
)
from cloudsig.data.generator.plan import CLASS_COUNTS, SIZE_JITTER, TRANSLATION_SIZES, _check_class
from cloudsig.data.generator.seating import _seating
from cloudsig.data.generator.shapes import _t
from cloudsig.data.generator.tools import _broom, _brush, _clip, _gun, _knife, _pencil, _ruler
from cloudsig.data.generator.vehicles import _car, _truck
from cloudsig.data.generator.vessels import _handled_vessel
from cloudsig.data.mesh import Mesh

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

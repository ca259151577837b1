"""Procedural default dataset: the dissertation's 50 classes with Table 3.1's counts (Section 3.5).

The dissertation's dataset is 300 objects of 50 classes, "with different orientations,
translations and scales", scaled to real-world size in metres, from paper clips to trucks
(Section 3.5, Table 3.1). Those models are not public, so this package builds a stand-in: every
class is a parametric *assembly* of primitives (:mod:`cloudsig.data.primitives`) whose shape
parameters are drawn from uniform ranges, in real-world metres, then randomly rotated
(uniform on SO(3)), translated and isotropically jittered by up to +-15 %.

To keep the recognition task honest, confusable classes come from one shared generator family
with overlapping parameter ranges (vehicles; seating; footwear; vessels with handles; revolved
containers), so a classifier cannot separate them perfectly.

Everything is a pure function of ``(class_name, seed)``; seeds derive from the global seed and
the object id with BLAKE2b (stable across Python processes, unlike ``hash()``).

Modules: :mod:`.plan` (Table 3.1's counts, seeds, the dataset plan), :mod:`.shapes` (small
helpers shared by the builders), one module per family (:mod:`.seating`, :mod:`.vehicles`,
:mod:`.footwear`, :mod:`.vessels`, :mod:`.containers`) and per group of single classes
(:mod:`.furniture`, :mod:`.lighting`, :mod:`.tools`, :mod:`.household`), and :mod:`.builders`
(the class registry and the public generators re-exported here).
"""

from __future__ import annotations

from cloudsig.data.generator.builders import generate_canonical, generate_object, generate_parts
from cloudsig.data.generator.plan import (
    CLASS_COUNTS,
    SIZE_JITTER,
    ObjectSpec,
    dataset_plan,
    object_seed,
)
from cloudsig.data.generator.plan import TRANSLATION_SIZES as TRANSLATION_SIZES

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

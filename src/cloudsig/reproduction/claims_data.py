"""Claim rules of Chapters 3 and 4: the dataset (Section 3.5, Table 3.1), the example objects'
bounding boxes and size classes (Section 4.3.2, Table 4.1) and the feature vectors' layout."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from cloudsig.catalog.figures import VECTOR_SHORT

from .claims import Outcome, _both_vectors, _exact, _tail, rule
from .evidence import CONTRADICTED, HOLDS, INCONCLUSIVE, VerdictSettings
from .inputs import FP, GSP, RunResults


# Chapter 3 --------------------------------------------------------------
@rule("dataset.n_objects")
def _n_objects(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _exact(len(r.manifest), claim["value"])


@rule("dataset.n_classes")
def _n_classes(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _exact(int(r.manifest["class"].nunique()), claim["value"])


@rule("dataset.largest_class")
def _largest(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    counts = r.manifest["class"].value_counts()
    top = sorted(counts[counts == counts.max()].index)
    verdict = HOLDS if top == [claim["value"]] else (INCONCLUSIVE if claim["value"] in top else CONTRADICTED)
    return Outcome(f"{', '.join(top)} ({int(counts.max())})", verdict,
                   "the class with the most instances (inconclusive: tied)", basis="exact")


# Chapter 4 --------------------------------------------------------------
@rule(*[f"bbox.{c}" for c in ("boot", "chair", "clip", "glass_bottle", "truck")])
def _bbox(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    f = r.example(_tail(claim)[0])
    mine = sorted(float(v) for v in f["bounding_box_mm"])
    theirs = sorted(float(v) for v in claim["value"])
    close = all(abs(a - b) <= 0.25 * b for a, b in zip(mine, theirs))
    ratio = math.prod(mine) / max(math.prod(theirs), 1e-12)
    verdict = HOLDS if close else (INCONCLUSIVE if 0.5 <= ratio <= 2.0 else CONTRADICTED)
    text = " × ".join(f"{v:.1f}" for v in f["bounding_box_mm"]) + " mm"
    return Outcome(text, verdict, ("holds: sorted sides each within 25 %; inconclusive: box volume within a "
                                   f"factor 2 (volume ×{ratio:.2g}; axes differ: objects are randomly rotated)"))


@rule(*[f"size_class.{c}" for c in ("clip", "glass_bottle", "boot", "chair", "truck")])
def _size(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    f = r.example(_tail(claim)[0])
    got = str(f["size_class"])
    return Outcome(f"{got} ({float(f['bbox_volume_cm3']):,.0f} cm³)", HOLDS if got == claim["value"] else CONTRADICTED,
                   "same size class", basis="exact")


def _descriptor_counts(columns: Sequence[str]) -> dict[str, int]:
    from cloudsig.learning.analyses.impact import attribute_descriptor

    counts: dict[str, int] = {}
    for c in columns:
        d = attribute_descriptor(c)
        if d not in ("size_class", "symmetry", "poly"):
            counts[d] = counts.get(d, 0) + 1
    return counts


@rule(f"vector.length.{FP}", f"vector.length.{GSP}")
def _length(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _exact(len(r.attribute_columns(_tail(claim)[0])), claim["value"])


@rule(f"vector.per_descriptor.{FP}", f"vector.per_descriptor.{GSP}")
def _per_descriptor(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    counts = _descriptor_counts(r.attribute_columns(_tail(claim)[0]))
    values = sorted(set(counts.values()))
    if len(values) != 1:
        return Outcome(", ".join(f"{k}: {v}" for k, v in counts.items()), CONTRADICTED,
                       "same count for all ten descriptors", basis="exact")
    ok = values[0] == claim["value"] and len(counts) == 10
    return Outcome(f"{values[0]} × {len(counts)}", HOLDS if ok else CONTRADICTED,
                   "equal, for each of the ten descriptors", basis="exact")


def _per_vector_exact(claim: Mapping[str, Any], values: Mapping[str, Any]) -> Outcome:
    text = ", ".join(f"{VECTOR_SHORT.get(v, v)}: {x}" for v, x in values.items())
    return Outcome(text, HOLDS if all(x == claim["value"] for x in values.values()) else CONTRADICTED,
                   "equal in every vector", basis="exact")


@rule("vector.poly")
def _poly(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _per_vector_exact(claim, _both_vectors(
        r, lambda v: sum(1 for c in r.attribute_columns(v) if c.startswith("poly."))))


@rule("vector.nominal")
def _nominal(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    def nominal(v: str) -> int:
        import pyarrow as pa
        import pyarrow.parquet as pq

        schema = pq.read_schema(r._vector_path(v, "matrix"))
        return sum(1 for f in schema if f.name in r.attribute_columns(v)
                   and not (pa.types.is_floating(f.type) or pa.types.is_integer(f.type)))

    return _per_vector_exact(claim, _both_vectors(r, nominal))

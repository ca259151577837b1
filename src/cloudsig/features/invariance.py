"""Measured invariance of every feature group to rotation, translation and uniform scale.

The dissertation claims the features are scale-, rotation- and translation-invariant "with a
similar analogy" (5.2.2). Here the claim is measured: each sampled object's cloud is
transformed, its points shuffled (a scanner does not return points in the same order, and an
unchanged order would hide sampling noise), and its features recomputed. The change of each
feature group is compared with the change a pure shuffle causes (the sampling-noise floor).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.primitives import random_rotation
from cloudsig.features.geometry import SIZE_CLASSES

TRANSFORMS = ("shuffle", "translation", "scaling", "rotation")


def pick_objects(objects: Sequence[tuple[str, str]], n_objects: int, seed: int) -> list[str]:
    """Pick ``n_objects`` object ids spread over classes (one per class first), deterministically."""
    rng = np.random.default_rng([int(seed), 3000])
    by_class: dict[str, list[str]] = {}
    for object_id, class_name in sorted(objects):
        by_class.setdefault(class_name, []).append(object_id)
    classes = sorted(by_class)
    order = [classes[i] for i in rng.permutation(len(classes))]
    picked: list[str] = []
    depth = 0
    while len(picked) < min(n_objects, len(objects)):
        for class_name in order:
            members = by_class[class_name]
            if depth < len(members) and len(picked) < n_objects:
                picked.append(members[depth])
        depth += 1
    return sorted(picked)


def transform_cloud(points: NDArray[np.float64], transform: str, rng: np.random.Generator) -> NDArray[np.float64]:
    """Apply one named transform (after shuffling the point order)."""
    shuffled = points[rng.permutation(len(points))]
    size = float(np.ptp(points, axis=0).max())
    if transform == "shuffle":
        return shuffled
    if transform == "translation":
        return shuffled + rng.uniform(-10, 10, size=3) * size
    if transform == "scaling":
        return shuffled * float(np.exp(rng.uniform(np.log(0.1), np.log(10.0))))
    if transform == "rotation":
        centre = points.mean(axis=0)
        return (shuffled - centre) @ random_rotation(rng).T + centre
    raise ValueError(f"unknown transform {transform!r}; choose one of {TRANSFORMS}")


def feature_groups(document: Mapping[str, Any]) -> dict[str, NDArray[np.float64]]:
    """Flatten a feature document into the groups the report compares."""
    descriptors = document["descriptors"]
    groups: dict[str, NDArray[np.float64]] = {
        "bounding_box": np.asarray(document["bounding_box_mm"], dtype=float),
        "size_class": np.array([float(SIZE_CLASSES.index(document["size_class"]))]),
        "symmetry": np.array([float(document["symmetry"])]),
        "poly_surface": _coefficients(document["poly_surface"]),
    }
    for name, entry in descriptors.items():
        groups[f"{name}.histogram"] = np.asarray(entry["histogram"]["probabilities"], dtype=float)
        for model, fit in entry["fits"].items():
            groups[f"{name}.{model}"] = _coefficients(fit)
    return groups


def _coefficients(fit: Mapping[str, Any]) -> NDArray[np.float64]:
    return np.array([np.nan if c is None else float(c) for c in fit["coefficients"]])


def relative_change(reference: NDArray[np.float64], other: NDArray[np.float64], histogram: bool) -> float:
    """Total-variation distance for histograms; ``|a - b| / max(|a|, tiny)`` otherwise."""
    if histogram:
        return float(0.5 * np.abs(reference - other).sum())
    scale = max(float(np.linalg.norm(reference)), 1e-12)
    return float(np.linalg.norm(reference - other) / scale)


def invariance_rows(
    object_id: str,
    points: NDArray[np.float64],
    params: Mapping[str, Any],
    object_seed: int,
    n_trials: int,
    seed: int,
    align: str,
    reference_features: Mapping[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """Rows ``(object, align, transform, trial, group, change)`` for one object.

    ``reference_features``, if given, are the object's features of the untransformed cloud with
    these parameters and this ``align`` (the workflow's per-object feature document, when the
    configured alignment is ``align``): the reference is then not computed a second time.
    """
    from cloudsig.features.extraction import extract_features

    run_params = {**params, "normalization": {**params["normalization"], "align": align}}
    if reference_features is None:
        reference_features = extract_features(points, run_params, object_seed)
    reference = feature_groups(reference_features)
    rng = np.random.default_rng([int(seed), 4000, int(object_seed) % (2**32)])
    rows = []
    for trial in range(n_trials):
        for transform in TRANSFORMS:
            moved = transform_cloud(points, transform, rng)
            groups = feature_groups(extract_features(moved, run_params, object_seed))
            for group, values in groups.items():
                rows.append(
                    {
                        "object_id": object_id,
                        "align": align,
                        "transform": transform,
                        "trial": trial,
                        "group": group,
                        "change": relative_change(reference[group], values, group.endswith(".histogram")),
                    }
                )
    return rows


def summarize(rows: Sequence[Mapping[str, Any]]) -> "pd.DataFrame":  # noqa: F821
    """Median and maximum change per (align, group, transform), with the shuffle noise floor."""
    import pandas as pd

    frame = pd.DataFrame(list(rows))
    stats = frame.groupby(["align", "group", "transform"])["change"].agg(["median", "max"]).reset_index()
    wide = stats.pivot_table(index=["align", "group"], columns="transform", values=["median", "max"])
    wide.columns = [f"{transform}_{stat}" for stat, transform in wide.columns]
    wide = wide.reset_index()
    for transform in TRANSFORMS[1:]:
        floor = wide["shuffle_max"].clip(lower=1e-9)
        wide[f"{transform}_within_noise"] = wide[f"{transform}_median"] <= 2.0 * floor + 1e-9
    return wide

"""The population and the bins, measured: one fixed model's accuracy against both.

The dissertation fixes the shape distributions' population at 50 % of the points (4.3.5) and
does not give the number of bins. The ablation re-computes every object's ten distributions and
their curve fits with another population (``sampling_rate`` tuples per point) and bin count,
keeps the features that do not depend on them (bounding box, size class, symmetry, Poly(5,5)),
builds both feature vectors and evaluates one fixed model on each: with the run's
cross-validation, and on a dataset with a train/test split by cross-validation on the training
objects only (the test split is never used to choose a setting).
"""

from __future__ import annotations

import copy
import time
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray


def setting_name(sampling_rate: float, bins: int) -> str:
    """The file-name form of one setting: ``rate0.5_bins64``."""
    return f"rate{float(sampling_rate):g}_bins{int(bins)}"


def parse_setting(name: str) -> tuple[float, int]:
    """Inverse of :func:`setting_name`."""
    rate, bins = name.split("_")
    if not (rate.startswith("rate") and bins.startswith("bins")):
        raise ValueError(f"not an ablation setting name: {name!r} (expected rate<r>_bins<b>)")
    return float(rate[4:]), int(bins[4:])


def settings(sampling_rates: Iterable[float], bins: Iterable[int]) -> list[str]:
    """Every (population, bins) combination, as setting names."""
    return [setting_name(rate, b) for rate in sampling_rates for b in bins]


def cap_per_class(documents: Sequence[Mapping[str, Any]], cap: int | None) -> list[Mapping[str, Any]]:
    """The first ``cap`` objects (by id) of each class and split; all of them if ``cap`` is None.

    A large dataset's ablation can run on a deterministic, class-balanced subset: the nine
    settings each re-fit every distribution of every object.
    """
    ordered = sorted(documents, key=lambda d: str(d["object_id"]))
    if cap is None:
        return ordered
    kept: list[Mapping[str, Any]] = []
    counts: dict[tuple[str, str], int] = {}
    for document in ordered:
        key = (str(document["label"]), str(document.get("split", "all")))
        if counts.get(key, 0) < int(cap):
            counts[key] = counts.get(key, 0) + 1
            kept.append(document)
    return kept


def training_documents(
    documents: Sequence[Mapping[str, Any]], evaluation: Mapping[str, Any]
) -> tuple[list[Mapping[str, Any]], dict[str, Any]]:
    """The objects and the evaluation an ablation may choose settings on: a dataset with a
    train/test split gives its training objects, cross-validated with the run's folds, so that
    no setting is ever chosen on the test split; any other dataset all objects, as configured."""
    train = [d for d in documents if d.get("split") == "train"]
    if not train:
        return list(documents), dict(evaluation)
    return train, {**dict(evaluation), "protocol": "cv"}


def with_setting(params: Mapping[str, Any], sampling_rate: float, bins: int) -> dict[str, Any]:
    """Feature parameters with every descriptor's ``sampling_rate`` and ``bins`` replaced."""
    changed = copy.deepcopy(dict(params))
    for descriptor in changed["descriptors"]:
        changed["descriptors"][descriptor] = {"sampling_rate": float(sampling_rate), "bins": int(bins)}
    return changed


def recompute_distributions(
    document: Mapping[str, Any], points: NDArray[np.float64], params: Mapping[str, Any], object_seed: int
) -> tuple[dict[str, Any], float]:
    """A copy of an object's feature document whose descriptors are re-computed with
    ``params``; returns it with the seconds the re-computation took.

    The normalization is the feature stage's own, and the object's seed is the one its features
    were made with, so a setting equal to the run's reproduces its descriptors exactly.
    """
    from cloudsig.features.distributions import DESCRIPTORS
    from cloudsig.features.extraction import compute_descriptor, fit_style
    from cloudsig.features.geometry import normalize

    start = time.perf_counter()
    norm = params["normalization"]
    normalized = normalize(points, cube_side=float(norm["cube_side"]), align=str(norm["align"]))
    features = dict(document["features"])
    features["descriptors"] = {
        descriptor: compute_descriptor(
            normalized, descriptor, params["descriptors"][descriptor], int(params["fits"]["order"]),
            float(norm["cube_side"]), object_seed, style=fit_style(params),
        )
        for descriptor in DESCRIPTORS
    }
    return {**document, "features": features}, time.perf_counter() - start


def evaluate_vectors(
    documents: Sequence[Mapping[str, Any]],
    vectors: Sequence[str],
    model: str,
    hyperparameters: Mapping[str, Any],
    evaluation: Mapping[str, Any],
    seed: int,
) -> list[dict[str, Any]]:
    """Accuracy, weighted ROC area and objects used of ``model`` on each vector's matrix, with
    the run's evaluation section (protocol, folds) and seed.

    An object with a failed fit is left out of that vector (and counted).
    """
    from cloudsig.features.matrices import build_matrix
    from cloudsig.learning.evaluation import run_model
    from cloudsig.learning.study import evaluation_settings

    rows = []
    for vector in vectors:
        frame, excluded = build_matrix(documents, vector, on_bad_object="skip")
        metrics, _ = run_model(frame, model, hyperparameters, evaluation_settings(evaluation, seed))
        rows.append(
            {
                "vector": vector,
                "model": model,
                "accuracy": float(metrics["accuracy"]),
                "weighted_roc_area": float(metrics["weighted_roc_auc"]),
                "n_objects": len(frame),
                "n_excluded": len(excluded),
            }
        )
    return rows


def ablation_markdown(frame: pd.DataFrame) -> str:  # noqa: F821
    """The ablation as Markdown: accuracy per (population, bins) and vector, with the cost."""
    from cloudsig.figures.tables import to_markdown

    columns = ["sampling_rate", "bins", "vector", "model", "accuracy", "weighted_roc_area",
               "n_objects", "n_excluded", "feature_seconds_per_object", "load_average"]
    shown = frame[columns].copy()
    shown["accuracy"] = shown["accuracy"].round(3)
    shown["weighted_roc_area"] = shown["weighted_roc_area"].round(3)
    shown["feature_seconds_per_object"] = shown["feature_seconds_per_object"].round(3)
    shown["load_average"] = shown["load_average"].round(2)
    note = ("sampling_rate: tuples per point (0.5 = the dissertation's 50 %). "
            "feature_seconds_per_object: the ten distributions and their curve fits of one object, "
            "one core, measured at the load average shown (the 1-minute load when the job ended).")
    return to_markdown(shown, title="Population x bins ablation", note=note)

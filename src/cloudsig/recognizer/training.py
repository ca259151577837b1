"""The recognizer beyond the text: a vector and a model chosen for the user's own data.

:func:`train_recognizer` takes the run's feature documents and the ``recognizer`` section of the
configuration. It builds every candidate vector's matrix on the same objects, keeps the
*training rows* (the ``train`` split of a dataset that has one, else every object), chooses a
candidate on them by successive halving and the one-standard-error rule, estimates what that
choice achieves by nested cross-validation (:mod:`cloudsig.learning.model_selection.selection`), fits the chosen
candidate on every training row and saves it with its model card. Test rows are touched once,
after every choice, to report the chosen model's accuracy and mean per-class accuracy.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "DEFAULT_CONFIDENCE",
    "candidate_vectors",
    "candidates_of",
    "population_settings",
    "save_recognizer",
    "recognizer_from_matrices",
    "recognizer_matrices",
    "holdout_report",
    "confidence_on_test_rows",
    "train_recognizer",
    "training_mask",
]


def candidate_vectors(settings: Mapping[str, Any], run_setting: str | None = None) -> list[str]:
    """The candidate vectors of the ``recognizer`` section: its ``vectors``, then each of them
    with its shape distributions at every setting of ``populations`` (the ablation's settings as
    candidates; :func:`cloudsig.catalog.descriptors.at_setting`). A setting equal to the run's
    own (``run_setting``) and a vector that does not depend on the distributions add nothing."""
    from cloudsig.catalog.descriptors import at_setting, setting_name

    vectors = list(settings["vectors"])
    for population in settings.get("populations") or []:
        setting = setting_name(population["sampling_rate"], population["bins"])
        if setting == run_setting:
            continue
        for vector in settings["vectors"]:
            qualified = at_setting(vector, setting)
            if qualified is not None and qualified not in vectors:
                vectors.append(qualified)
    return vectors


def population_settings(settings: Mapping[str, Any], run_setting: str | None = None) -> list[str]:
    """The population settings the candidate vectors read (:func:`candidate_vectors`), each
    once: the descriptors the workflow re-computes for the recognizer."""
    from cloudsig.catalog.descriptors import vector_settings

    return list(dict.fromkeys(s for v in candidate_vectors(settings, run_setting) for s in vector_settings(v)))


def candidates_of(settings: Mapping[str, Any], rows_per_class: float = math.inf) -> tuple[list[Any], list[str]]:
    """The catalog of the ``recognizer`` section for training data of ``rows_per_class`` objects
    a class on average: every vector with every model whose ``min_rows_per_class`` it reaches,
    vectors in the outer order (``<model name>@<vector>``); and the models left out, with why.

    ``settings["vectors"]`` are taken as they are (:func:`candidate_vectors` expands the
    population settings). A model's ``min_rows_per_class`` scales the catalog with the data: gradient boosting, for
    example, over-fits a few objects a class and fits a tree per class and round, so on the
    embedded data (6 a class) it is slow and weak (docs/benchmarks.md).
    """
    from cloudsig.learning.model_selection.selection import Candidate

    eligible = {name: spec for name, spec in settings["models"].items()
                if rows_per_class >= float(spec.get("min_rows_per_class", 0))}
    left_out = [f"{name}: needs {spec['min_rows_per_class']} training objects a class, the data have "
                f"{rows_per_class:.1f}" for name, spec in settings["models"].items() if name not in eligible]
    candidates = [Candidate(f"{name}@{vector}", vector, str(spec["model"]), dict(spec.get("hyperparameters") or {}))
                  for vector in settings["vectors"] for name, spec in eligible.items()]
    return candidates, left_out


def recognizer_matrices(documents: Sequence[Mapping[str, Any]], vectors: Sequence[str],
                        on_bad_object: str = "fail") -> tuple[Any, dict[str, Any], list[str], list[tuple[str, str]]]:
    """Every candidate vector's encoded matrix on the same objects.

    Returns the identification frame (``object_id``, ``label``, ``split``) of the objects every
    vector could be built for, each vector's float matrix in that row order, each vector's
    attribute columns and the objects left out (with ``on_bad_object="skip"``) with the reason.
    """
    from cloudsig.features.matrices import ID_COLUMNS, build_matrix
    from cloudsig.learning.columns import attribute_columns, encode_features

    frames, excluded = {}, {}
    for vector in vectors:
        frame, failed = build_matrix(documents, vector, on_bad_object)
        frames[vector] = frame.set_index("object_id", drop=False)
        excluded.update(dict(failed))
    common = [o for o in frames[vectors[0]].index if all(o in frames[v].index for v in vectors)]
    ids = frames[vectors[0]].loc[common, list(ID_COLUMNS)].reset_index(drop=True)
    matrices, columns = {}, {}
    for vector in vectors:
        frame = frames[vector].loc[common]
        columns[vector] = attribute_columns(frame)
        matrices[vector] = encode_features(frame, columns[vector])
    return ids, matrices, columns, sorted(excluded.items())


def training_mask(splits: Sequence[str]) -> np.ndarray:
    """The rows every choice is made on: the ``train`` split where the dataset has a ``test``
    split, else every row (a dataset without a split is cross-validated as a whole)."""
    split = np.asarray(list(splits)).astype(str)
    return split == "train" if np.any(split == "test") else np.ones(len(split), dtype=bool)


def holdout_report(truth: Sequence[Any], predicted: Sequence[Any], classes: Sequence[str]) -> dict[str, Any]:
    """Accuracy on the test rows with its binomial standard error and 95 % interval, the mean
    per-class accuracy (the mean of each class's recall, the field's "average class accuracy")
    and each class's accuracy."""
    from scipy import stats

    t, p = np.asarray(truth).astype(str), np.asarray(predicted).astype(str)
    accuracy = float(np.mean(t == p))
    se = float(np.sqrt(accuracy * (1.0 - accuracy) / len(t)))
    z = float(stats.norm.ppf(0.975))
    per_class = {str(c): float(np.mean(p[t == c] == c)) for c in classes if np.any(t == c)}
    return {"n_test_objects": int(len(t)), "correct": int(np.sum(t == p)), "accuracy": accuracy,
            "accuracy_se": se, "accuracy_ci_low": max(0.0, accuracy - z * se),
            "accuracy_ci_high": min(1.0, accuracy + z * se),
            "mean_per_class_accuracy": float(np.mean(list(per_class.values()))),
            "per_class_accuracy": per_class}


def _selection_settings(settings: Mapping[str, Any], n_rows: int, n_classes: int) -> dict[str, Any]:
    """The halving settings and folds for ``n_rows`` training rows (:func:`fold_count`)."""
    from cloudsig.learning.model_selection.selection import fold_count

    folds = settings["folds"]
    halving = settings["halving"]
    return {"folds": fold_count(n_rows, folds["small"], folds["large"], folds["large_from_rows"]),
            "factor": int(halving["factor"]), "finalists": int(halving["finalists"]),
            "min_rows": int(halving["min_rows_per_class"]) * n_classes,
            "min_members": None if halving.get("min_members") is None else int(halving["min_members"]),
            "warm_start": bool(halving.get("warm_start", True)), "vote": bool(settings.get("soft_vote", True))}


def train_recognizer(
    documents: Sequence[Mapping[str, Any]],
    settings: Mapping[str, Any],
    hyperparameters: Mapping[str, Any],
    seed: int,
    jobs: int = 1,
    on_bad_object: str = "fail",
    run_setting: str | None = None,
) -> tuple[Any, dict[str, Any], dict[str, Any]]:
    """Choose, estimate and fit the recognizer (module docstring).

    ``run_setting`` is the population setting of the documents' own descriptors
    (:func:`cloudsig.features.populations.uniform_setting`; by default that of the first
    document's ``parameters``); a vector at another setting reads the descriptors each document
    holds at it (:func:`cloudsig.features.populations.with_population`).

    Returns the fitted estimator, its metadata for the model file (vector, model, columns,
    classes, hyperparameters, seed and the ``recognizer`` evidence of the card) and the full
    selection report (every round, the finalists, the nested estimate, the test report).
    """
    from cloudsig.features.populations import uniform_setting

    if run_setting is None and documents and "parameters" in documents[0]:
        run_setting = uniform_setting(documents[0]["parameters"])
    _check_populations(documents, population_settings(settings, run_setting))
    settings = {**settings, "vectors": candidate_vectors(settings, run_setting)}
    ids, matrices, columns, excluded = recognizer_matrices(documents, list(settings["vectors"]), on_bad_object)
    estimator, metadata, report = recognizer_from_matrices(ids, matrices, columns, settings, hyperparameters,
                                                           seed, jobs)
    report["excluded"] = excluded
    return estimator, metadata, report


def _check_populations(documents: Sequence[Mapping[str, Any]], needed: Sequence[str]) -> None:
    """Raise a :class:`~cloudsig.errors.CloudsigError` naming the population settings the
    candidates read that some document lacks."""
    from cloudsig.errors import CloudsigError
    from cloudsig.features.populations import POPULATIONS_KEY

    lacking = [s for s in needed if any(s not in (d["features"].get(POPULATIONS_KEY) or {}) for d in documents)]
    if lacking:
        raise CloudsigError(f"recognizer: the candidate vectors read the descriptors at {', '.join(lacking)}, "
                            "which the feature documents lack (the workflow's recognizer_population rule "
                            "computes them; cloudsig.features.populations.with_population attaches them)")


def recognizer_from_matrices(
    ids: Any, matrices: Mapping[str, Any], columns: Mapping[str, Sequence[str]], settings: Mapping[str, Any],
    hyperparameters: Mapping[str, Any], seed: int, jobs: int = 1,
) -> tuple[Any, dict[str, Any], dict[str, Any]]:
    """:func:`train_recognizer` from the candidate vectors' matrices (:func:`recognizer_matrices`):
    ``ids`` has each row's ``label`` and ``split``. Every choice reads the training rows only
    (:func:`training_mask`); the test rows are predicted once, by the final model."""
    from cloudsig.learning.model_selection.selection import fold_count, nested_estimate, select
    from cloudsig.recognizer.confidence import STORED_KEYS

    labels = ids["label"].to_numpy().astype(str)
    train = training_mask(ids["split"])
    rows = np.flatnonzero(train)
    n_classes = len(np.unique(labels[rows]))
    candidates, left_out = candidates_of(settings, len(rows) / n_classes)
    if not candidates:
        from cloudsig.errors import CloudsigError

        raise CloudsigError("recognizer: no candidate model for data this small: " + "; ".join(left_out))
    options = _selection_settings(settings, len(rows), n_classes)
    start = time.perf_counter()
    chosen = select(matrices, labels, candidates, rows=rows, seed=seed, hyperparameters=hyperparameters,
                    jobs=jobs, **options)
    selection_seconds = time.perf_counter() - start
    folds = settings["folds"]
    outer = fold_count(len(rows), folds["outer_small"], folds["outer_large"], folds["large_from_rows"])
    start = time.perf_counter()
    train_matrices = {v: m[rows] for v, m in matrices.items()}
    estimate = nested_estimate(train_matrices, labels[rows], candidates, outer_folds=outer, seed=seed,
                               jobs=jobs, hyperparameters=hyperparameters, **options)
    nested_seconds = time.perf_counter() - start
    start = time.perf_counter()
    by_name = {c.name: c for c in candidates}
    final = _final_estimator(chosen, by_name, matrices, columns, hyperparameters, seed, n_classes)
    X = final.matrix
    estimator = final.estimator.fit(X[rows], labels[rows])
    fit_seconds = time.perf_counter() - start
    start = time.perf_counter()
    if not np.array_equal(chosen.rows, rows):
        raise AssertionError("the last round's out-of-fold rows are the training rows")
    confidence = _confidence(chosen.out_of_fold[chosen.chosen], labels[rows], seed, settings, chosen.folds)
    confidence_seconds = time.perf_counter() - start
    report: dict[str, Any] = {
        "selection": chosen.to_dict(), "nested_cv": estimate, "settings": options,
        "recognizer_settings": dict(settings), "hyperparameters": dict(hyperparameters),
        "n_training_objects": int(len(rows)), "n_classes": n_classes, "models_left_out": left_out,
        "training_labels": labels[rows].tolist(),
        "seconds": {"selection": selection_seconds, "nested_cv": nested_seconds, "final_fit": fit_seconds,
                    "confidence": confidence_seconds},
        "confidence": confidence,
    }
    test_rows = np.flatnonzero(~train)
    if len(test_rows):
        report["test"] = holdout_report(labels[test_rows], estimator.predict(X[test_rows]), sorted(set(labels)))
        report["test"]["confidence"] = confidence_on_test_rows(
            estimator.predict_proba(X[test_rows]), labels[test_rows], estimator.classes_, confidence,
            int(_confidence_settings(settings)["bins"]))
    finalist = {f["candidate"]: f for f in chosen.finalists}
    metadata = {
        "vector": final.vector, "model": final.model, "columns": final.columns,
        "classes": [str(c) for c in estimator.classes_], "hyperparameters": final.hyperparameters, "seed": int(seed),
        **({"soft_vote": final.vote} if final.vote else {}),
        "n_training_objects": int(len(rows)),
        "confidence": {key: confidence[key] for key in (*STORED_KEYS, "reject")},
        "recognizer": {
            "chosen": chosen.chosen, "runner_up": chosen.runner_up,
            "chosen_cv": _score(finalist[chosen.chosen], chosen.folds),
            "runner_up_cv": _score(finalist[chosen.runner_up], chosen.folds) if chosen.runner_up else None,
            "nested_cv": {k: estimate[k] for k in ("accuracy", "accuracy_se", "accuracy_ci_low",
                                                  "accuracy_ci_high", "se_method")},
            "candidates": [c.name for c in candidates],
            "rule": "one standard error: the fewest trees, then the fewest attributes, within one "
                    "standard error of the best finalist",
        },
    }
    return estimator, metadata, report


#: The ``recognizer.confidence`` settings a configuration without them gets.
DEFAULT_CONFIDENCE = {"folds": 5, "keep_correct": 0.95, "bins": 10, "reject": True}


def _confidence_settings(settings: Mapping[str, Any]) -> dict[str, Any]:
    return {**DEFAULT_CONFIDENCE, **dict(settings.get("confidence") or {})}


def _confidence(proba: Any, y: Any, seed: int, settings: Mapping[str, Any], folds: int) -> dict[str, Any]:
    """The chosen model's calibration and "unknown" threshold, from its out-of-fold
    probabilities of the training rows in the choice's last round (:mod:`cloudsig.recognizer.confidence`;
    columns: the sorted training classes)."""
    from cloudsig.recognizer.confidence import confidence_report

    options = _confidence_settings(settings)
    classes = [str(c) for c in np.unique(np.asarray(y).astype(str))]
    report = confidence_report(proba, y, classes, float(options["keep_correct"]), int(options["folds"]), seed,
                               int(options["bins"]),
                               source=f"out-of-fold probabilities of the training rows (the choice's {folds}-fold CV)")
    return {**report, "reject": bool(options["reject"])}


@dataclass
class FinalEstimator:
    """The chosen candidate, unfitted, with the matrix it reads: one model on its vector, or the
    finalists' soft vote on the joined vector of its members (``vote``: members, temperatures)."""

    estimator: Any
    matrix: Any
    vector: str
    columns: list[str]
    model: str
    hyperparameters: dict[str, Any]
    vote: dict[str, Any] | None = None


def joined_columns(vectors: Sequence[str], columns: Mapping[str, Sequence[str]]) -> list[str]:
    """The attribute columns of the vectors joined (:func:`~cloudsig.learning.model_selection.selection.vote_vector`):
    each vector's columns in order, each name once (the order of
    :func:`cloudsig.features.matrices.vector_attributes` for the joined name)."""
    return list(dict.fromkeys(name for vector in vectors for name in columns[vector]))


def _final_estimator(chosen: Any, by_name: Mapping[str, Any], matrices: Mapping[str, Any],
                     columns: Mapping[str, Sequence[str]], hyperparameters: Mapping[str, Any], seed: int,
                     n_classes: int) -> FinalEstimator:
    """The estimator to fit on every training row for ``chosen`` (a :class:`Selection`)."""
    from cloudsig.learning.estimators.soft_vote import SoftVote
    from cloudsig.learning.model_selection.selection import VOTE_MODEL
    from cloudsig.learning.models import build_model

    vote = chosen.vote
    if vote is None or chosen.chosen != vote["candidate"]:
        winner = by_name[chosen.chosen]
        merged = {**hyperparameters, **winner.hyperparameters}
        X = matrices[winner.vector]
        return FinalEstimator(build_model(winner.model, merged, X.shape[1], n_classes, seed), X, winner.vector,
                              list(columns[winner.vector]), winner.model, merged)
    members = [by_name[name] for name in vote["members"]]
    names = joined_columns([m.vector for m in members], columns)
    position = {name: i for i, name in enumerate(names)}
    X = np.empty((len(next(iter(matrices.values()))), len(names)))
    member_columns = []
    for member in members:
        indices = [position[name] for name in columns[member.vector]]
        X[:, indices] = matrices[member.vector]
        member_columns.append(indices)
    estimators = [build_model(m.model, {**hyperparameters, **m.hyperparameters}, len(cols), n_classes, seed)
                  for m, cols in zip(members, member_columns, strict=True)]
    merged = {m.name: {**hyperparameters, **m.hyperparameters} for m in members}
    return FinalEstimator(SoftVote(estimators, member_columns, list(vote["temperatures"])), X, vote["vector"],
                          names, VOTE_MODEL, merged,
                          {"members": list(vote["members"]), "temperatures": list(vote["temperatures"])})


def confidence_on_test_rows(proba: Any, truth: Any, classes: Sequence[Any], confidence: Mapping[str, Any],
                            bins: int) -> dict[str, Any]:
    """The calibration and the threshold of ``confidence`` (fitted on training rows) applied to
    test rows (:func:`cloudsig.recognizer.confidence.assess_confidence`)."""
    from cloudsig.recognizer.confidence import Calibration, assess_confidence, class_indices

    return assess_confidence(proba, class_indices(truth, classes), Calibration.from_dict(confidence["calibration"]),
                             float(confidence["threshold"]), bins)


def _score(finalist: Mapping[str, Any], folds: int) -> dict[str, Any]:
    return {"accuracy": finalist["accuracy"], "accuracy_se": finalist["accuracy_se"], "folds": int(folds)}


def save_recognizer(
    estimator: Any, metadata: Mapping[str, Any], report: Mapping[str, Any], pipeline: Mapping[str, Any],
    dataset: Mapping[str, Any], config_digest: str, model_path: str, report_path: str,
) -> None:
    """Save the recognizer with everything ``cloudsig predict`` needs (its ``pipeline``) and its
    model card's facts, and its evidence as JSON with the code version that made it."""
    import json

    from cloudsig.atomic import atomic_write_text
    from cloudsig.recognizer.card import class_counts, training_facts
    from cloudsig.recognizer.persistence import save_model
    from cloudsig.provenance import code_version

    nested = report["nested_cv"]
    outer = nested["outer_folds"]
    full = {
        **metadata,
        "pipeline": dict(pipeline),
        "code": code_version(),
        "class_counts": class_counts(report["training_labels"]),
        "selection": {
            **{k: nested[k] for k in ("accuracy", "accuracy_se", "accuracy_ci_low", "accuracy_ci_high")},
            "accuracy_se_method": nested["se_method"],
            "protocol": "nested_cv",
            "protocol_text": (f"nested cross-validation on the {report['n_training_objects']} training objects: "
                              f"{outer} outer folds, each choosing by {report['settings']['folds']}-fold CV"),
        },
        **training_facts(dataset, config_digest),
    }
    save_model(model_path, estimator, full)
    evidence = {key: value for key, value in report.items() if key != "training_labels"}
    evidence.update({"chosen": metadata["recognizer"], "code": full["code"], "pipeline": dict(pipeline)})
    atomic_write_text(report_path, json.dumps(evidence, indent=2, sort_keys=True, default=float) + "\n")

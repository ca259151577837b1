"""The best model of each feature vector, trained on every object and saved with its card.

The learning stage picks each vector's best model by its CV accuracy (Section 5.2,
:func:`cloudsig.learning.study.write_best_models`); this module retrains it on all objects and
writes the model file that ``cloudsig predict`` applies (:mod:`cloudsig.recognizer.predict`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from cloudsig.learning.study import best_model_of, fit_on_all_objects, read_matrix
from cloudsig.provenance import code_version

__all__ = ["train_final_model"]


def train_final_model(
    matrix_path: str | Path,
    best_path: str | Path,
    vector: str,
    hyperparameters: Mapping[str, Any],
    seed: int,
    pipeline: Mapping[str, Any],
    output_path: str | Path,
    card: Mapping[str, Any] | None = None,
    predictions_paths: Sequence[str | Path] = (),
    confidence_settings: Mapping[str, Any] | None = None,
) -> None:
    """Retrain the vector's best model on all objects and save it with everything predict needs
    and the facts of its model card (:mod:`cloudsig.recognizer.card`).

    ``card`` holds the configuration's ``evaluation`` and ``dataset`` sections and its digest
    (``config_digest``); without it the file carries no card facts. With the runs' predictions
    files (``predictions_paths``, one of them the best model's), the model is also calibrated
    and given its "unknown" threshold (:mod:`cloudsig.recognizer.confidence`, settings
    ``confidence_settings``, the ``recognizer.confidence`` section) from those out-of-fold
    predictions of the cross-validation that chose it.
    """
    from cloudsig.recognizer.card import card_metadata
    from cloudsig.recognizer.persistence import save_model

    frame = read_matrix(matrix_path)
    best = best_model_of(best_path, vector)
    model_name = best["model"]
    estimator, columns = fit_on_all_objects(frame, model_name, hyperparameters, seed)
    metadata = {
        "vector": vector,
        "model": model_name,
        "columns": list(columns),
        "classes": [str(c) for c in estimator.classes_],
        "pipeline": dict(pipeline),
        "hyperparameters": dict(hyperparameters),
        "seed": int(seed),
        "n_training_objects": len(frame),
        "code": code_version(),
    }
    if card is not None:
        metadata.update(card_metadata(frame["label"], best, card["evaluation"], card["dataset"],
                                      card["config_digest"]))
    chosen = [p for p in predictions_paths if Path(p).stem == model_name]
    if chosen:
        confidence = cross_validated_confidence(chosen[0], frame["object_id"], confidence_settings or {}, seed)
        if confidence:
            metadata["confidence"] = confidence
    save_model(output_path, estimator, metadata)


def cross_validated_confidence(predictions_path: str | Path, object_ids: Any, settings: Mapping[str, Any],
                               seed: int) -> dict[str, Any]:
    """The calibration and "unknown" threshold of a study run from its predictions file: the
    out-of-fold class probabilities of every object of ``object_ids`` (the first repeat of a
    cv run). A file that does not predict every object (a hold-out run's holds its test split,
    which must not tune the model) gives no calibration: empty."""
    import pandas as pd

    from cloudsig.recognizer.confidence import STORED_KEYS, confidence_report
    from cloudsig.recognizer.training import DEFAULT_CONFIDENCE

    options = {**DEFAULT_CONFIDENCE, **dict(settings)}
    frame = pd.read_parquet(predictions_path)
    frame = frame[frame["repeat"] == frame["repeat"].min()]
    if sorted(frame["object_id"].astype(str)) != sorted(pd.Series(object_ids).astype(str)):
        return {}
    columns = [c for c in frame.columns if c.startswith("proba.")]
    classes = [c.split(".", 1)[1] for c in columns]
    report = confidence_report(frame[columns].to_numpy(), frame["true"].astype(str).to_numpy(), classes,
                               float(options["keep_correct"]), int(options["folds"]), seed, int(options["bins"]),
                               source="the out-of-fold predictions of the cross-validation that chose the model")
    return {**{k: report[k] for k in STORED_KEYS}, "reject": bool(options["reject"])}

"""The best model of each feature vector, trained on every object and saved with its card.

The learning stage picks each vector's best model by its CV accuracy (Section 5.2,
:func:`cloudsig.learning.study.write_best_models`); this module retrains it on all objects and
writes the model file that ``cloudsig predict`` applies (:mod:`cloudsig.recognizer.predict`).
"""

from __future__ import annotations

from collections.abc import Mapping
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
) -> None:
    """Retrain the vector's best model on all objects and save it with everything predict needs
    and the facts of its model card (:mod:`cloudsig.recognizer.card`).

    ``card`` holds the configuration's ``evaluation`` and ``dataset`` sections and its digest
    (``config_digest``); without it the file carries no card facts.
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
    save_model(output_path, estimator, metadata)

"""The model card of a saved recognizer: what it knows, what it was trained on, how well it did.

``final_model`` stores the card's facts in the model file's metadata (:func:`card_metadata`);
``cloudsig info MODEL`` reads them without loading the estimator (:func:`model_card`) and
prints them (:func:`format_card`) or writes them as JSON.
"""

from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import Any

NOT_STORED = "not stored (the model file predates model cards)"


def card_metadata(
    labels: Any,
    best: Mapping[str, Any],
    evaluation: Mapping[str, Any],
    dataset: Mapping[str, Any],
    config_digest: str,
) -> dict[str, Any]:
    """The card's facts that the estimator itself does not hold, for the model's metadata.

    ``labels`` are the training objects' classes, ``best`` the vector's entry of
    ``best_models.json`` (the accuracy and weighted ROC area of the run that chose the model),
    ``evaluation`` and ``dataset`` the configuration's sections.
    """
    import pandas as pd

    counts = pd.Series(list(labels)).value_counts().sort_index()
    protocol = str(evaluation.get("protocol", "cv"))
    if protocol == "cv":
        cv = evaluation.get("cv", {})
        protocol_text = f"{int(cv.get('folds', 10))}-fold cross-validation, {int(cv.get('repeats', 1))} repeat(s)"
    else:
        protocol_text = "holdout: trained on the train split, tested on the test split"
    return {
        "class_counts": {str(k): int(v) for k, v in counts.items()},
        "selection": {
            "accuracy": float(best["accuracy"]),
            "weighted_roc_auc": float(best["weighted_roc_auc"]),
            "protocol": protocol,
            "protocol_text": protocol_text,
        },
        "dataset": {key: dataset.get(key) for key in ("kind", "root", "units", "classes", "max_per_class")},
        "config_digest": str(config_digest),
        "trained_at": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }


def model_card(metadata: Mapping[str, Any]) -> dict[str, Any]:
    """The card of a model file's metadata, with :data:`NOT_STORED` for what an older file lacks."""
    from cloudsig.catalog.models import MODELS, hyperparameter_sections

    model = str(metadata["model"])
    sections = hyperparameter_sections([model]) if model in MODELS else ()
    hyper = metadata.get("hyperparameters", {})
    counts = metadata.get("class_counts") or {c: None for c in metadata.get("classes", [])}
    return {
        "model": model,
        "model_label": MODELS[model].label if model in MODELS else model,
        "hyperparameters": {s: hyper[s] for s in sections if s in hyper},
        "vector": metadata["vector"],
        "n_attributes": len(metadata["columns"]),
        "classes": counts,
        "n_training_objects": metadata.get("n_training_objects"),
        "selection": metadata.get("selection", NOT_STORED),
        "dataset": metadata.get("dataset", NOT_STORED),
        "config_digest": metadata.get("config_digest", NOT_STORED),
        "code": metadata.get("code", {}),
        "trained_at": metadata.get("trained_at", NOT_STORED),
        "seed": metadata.get("seed"),
    }


def format_card(card: Mapping[str, Any], path: str = "") -> str:
    """The card as aligned text lines for a terminal."""
    selection = card["selection"]
    if isinstance(selection, Mapping):
        score = (f"accuracy {selection['accuracy']:.4f}, weighted ROC area {selection['weighted_roc_auc']:.4f} "
                 f"({selection['protocol_text']}; the run that chose this model)")
    else:
        score = str(selection)
    dataset = card["dataset"]
    if isinstance(dataset, Mapping):
        where = dataset.get("root") or "the embedded procedural dataset"
        dataset_text = f"{dataset.get('kind')}: {where} (units {dataset.get('units')})"
    else:
        dataset_text = str(dataset)
    hyper = "; ".join(f"{s}: " + ", ".join(f"{k}={v}" for k, v in values.items())
                      for s, values in card["hyperparameters"].items()) or "none"
    code = card["code"]
    classes = card["classes"]
    class_text = ", ".join(name if n is None else f"{name} ({n})" for name, n in classes.items())
    rows = [
        ("model", f"{card['model']} ({card['model_label']})"),
        ("hyperparameters", hyper),
        ("feature vector", f"{card['vector']} ({card['n_attributes']} attributes)"),
        ("score", score),
        ("trained on", f"{card['n_training_objects']} objects of {len(classes)} classes"),
        ("dataset", dataset_text),
        ("code", f"cloudsig {code.get('cloudsig', '?')}, git {code.get('git') or 'unknown'}"),
        ("config digest", str(card["config_digest"])),
        ("trained", str(card["trained_at"])),
        ("classes", class_text),
    ]
    width = max(len(name) for name, _ in rows)
    head = [f"cloudsig model card: {path}"] if path else []
    return "\n".join(head + [f"  {name:<{width}}  {value}" for name, value in rows])

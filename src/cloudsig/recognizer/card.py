"""The model card of a saved recognizer: what it knows, what it was trained on, how well it did
and how sure that score is (the accuracy's standard error and 95 % interval over the folds).

``final_model`` stores the card's facts in the model file's metadata (:func:`card_metadata`);
``cloudsig info MODEL`` reads them without loading the estimator (:func:`model_card`) and
prints them (:func:`format_card`) or writes them as JSON.
"""

from __future__ import annotations

import datetime
import math
from collections.abc import Mapping
from typing import Any

NOT_STORED = "not stored (the model file predates model cards)"


#: The coverage of the card's accuracy interval (the runs' ``accuracy_ci_*`` are 95 % intervals).
INTERVAL_LEVEL = 0.95
#: Its ``alpha`` (``1 - alpha`` coverage), as the runs' intervals take it.
INTERVAL_ALPHA = 0.05


def accuracy_uncertainty(best: Mapping[str, Any], protocol: str) -> dict[str, Any]:
    """The standard error, 95 % interval and method of the chosen run's accuracy, from its entry
    of ``best_models.json``; empty for an entry that predates them (no ``accuracy_se``).

    The entry's own ``accuracy_ci_low`` / ``accuracy_ci_high`` / ``accuracy_se_method`` where it
    carries them (the run's metrics wrote them); else they are rebuilt from ``accuracy_se`` as the
    run made them (:func:`cloudsig.learning.metrics.uncertainty.clipped_interval`):
    cross-validation, the t interval with ``k r - 1`` degrees of freedom over the
    ``fold_accuracies`` (Nadeau-Bengio corrected); hold-out, the normal interval of the binomial
    error over the test objects (``fold_sizes``); both centred on the accuracy, clipped to [0, 1].
    """
    se = best.get("accuracy_se")
    if se is None or not math.isfinite(float(se)):
        return {}
    from cloudsig.learning.metrics.uncertainty import clipped_interval

    accuracy, se = float(best["accuracy"]), float(se)
    out: dict[str, Any] = {"accuracy_se": se}
    folds = [a for rep in best.get("fold_accuracies") or [] for a in rep]
    if protocol == "cv":
        rebuilt = clipped_interval(accuracy, se, len(folds), INTERVAL_ALPHA)
        method = f"corrected resampled (Nadeau-Bengio) over {len(folds) or 'the'} folds"
    else:
        rebuilt = clipped_interval(accuracy, se, None, INTERVAL_ALPHA)
        n_test = sum(int(n) for rep in best.get("fold_sizes") or [] for n in rep)
        method = f"binomial over the {n_test} test objects" if n_test else "binomial over the test objects"
    low, high = best.get("accuracy_ci_low"), best.get("accuracy_ci_high")
    out["accuracy_ci_low"] = float(low) if low is not None else rebuilt[0]
    out["accuracy_ci_high"] = float(high) if high is not None else rebuilt[1]
    out["accuracy_se_method"] = str(best.get("accuracy_se_method") or method)
    return out


def class_counts(labels: Any) -> dict[str, int]:
    """Training objects per class, classes in name order."""
    import pandas as pd

    counts = pd.Series(list(labels)).value_counts().sort_index()
    return {str(k): int(v) for k, v in counts.items()}


def card_metadata(
    labels: Any,
    best: Mapping[str, Any],
    evaluation: Mapping[str, Any],
    dataset: Mapping[str, Any],
    config_digest: str,
) -> dict[str, Any]:
    """The card's facts that the estimator itself does not hold, for the model's metadata.

    ``labels`` are the training objects' classes, ``best`` the vector's entry of
    ``best_models.json`` (the accuracy and weighted ROC area of the run that chose the model,
    and where it has them the accuracy's standard error and folds: see
    :func:`accuracy_uncertainty`), ``evaluation`` and ``dataset`` the configuration's sections.
    """
    protocol = str(evaluation.get("protocol", "cv"))
    if protocol == "cv":
        cv = evaluation.get("cv", {})
        protocol_text = f"{int(cv.get('folds', 10))}-fold cross-validation, {int(cv.get('repeats', 1))} repeat(s)"
    else:
        protocol_text = "holdout: trained on the train split, tested on the test split"
    return {
        "class_counts": class_counts(labels),
        "selection": {
            "accuracy": float(best["accuracy"]),
            **accuracy_uncertainty(best, protocol),
            "weighted_roc_auc": float(best["weighted_roc_auc"]),
            "protocol": protocol,
            "protocol_text": protocol_text,
        },
        **training_facts(dataset, config_digest),
    }


def training_facts(dataset: Mapping[str, Any], config_digest: str) -> dict[str, Any]:
    """The card's facts about where and when a model was trained: the dataset's identifying
    settings, the configuration digest and the time (UTC)."""
    return {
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
        **({"recognizer": metadata["recognizer"]} if "recognizer" in metadata else {}),
        **({"confidence": metadata["confidence"]} if "confidence" in metadata else {}),
        **({"soft_vote": metadata["soft_vote"]} if "soft_vote" in metadata else {}),
    }


def format_card(card: Mapping[str, Any], path: str = "") -> str:
    """The card as aligned text lines for a terminal."""
    selection = card["selection"]
    uncertainty = None
    if isinstance(selection, Mapping):
        se = selection.get("accuracy_se")
        plus = f" ± {se:.4f} (standard error)" if se is not None else ""
        roc = selection.get("weighted_roc_auc")
        roc_text = f", weighted ROC area {roc:.4f}" if roc is not None else ""
        whose = ("the estimate of the whole choice, never seen by it" if selection.get("protocol") == "nested_cv"
                 else "the run that chose this model")
        score = f"accuracy {selection['accuracy']:.4f}{plus}{roc_text} ({selection['protocol_text']}; {whose})"
        if se is not None:
            uncertainty = (f"95 % interval {selection['accuracy_ci_low']:.4f} to {selection['accuracy_ci_high']:.4f}; "
                           f"standard error {selection['accuracy_se_method']}")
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
        *_recognizer_rows(card.get("recognizer")),
        *_vote_rows(card.get("soft_vote")),
        ("hyperparameters", hyper),
        ("feature vector", f"{card['vector']} ({card['n_attributes']} attributes)"),
        ("score", score),
        *([("accuracy interval", uncertainty)] if uncertainty else []),
        *_confidence_rows(card.get("confidence")),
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


def _vote_rows(vote: Mapping[str, Any] | None) -> list[tuple[str, str]]:
    """The card line of a soft vote: its members, each with its temperature."""
    if not vote:
        return []
    members = ", ".join(f"{name} (T = {t:.3f})" for name, t in zip(vote["members"], vote["temperatures"], strict=True))
    return [("soft vote of", f"{members}; their temperature-scaled probabilities averaged")]


def _confidence_rows(confidence: Mapping[str, Any] | None) -> list[tuple[str, str]]:
    """The card lines of a model's calibration and "unknown" answer
    (:mod:`cloudsig.recognizer.confidence`)."""
    if not confidence:
        return [("confidence", "raw probabilities: not calibrated, never 'unknown'")]
    calibration = confidence["calibration"]
    how = calibration["method"] + (f" (T = {calibration['temperature']:.3f})" if "temperature" in calibration else "")
    answer = "on" if confidence.get("reject", True) else "off (cloudsig predict --threshold turns it on)"
    return [("calibration", f"{how}; expected calibration error {confidence['ece_raw']:.3f} -> "
                            f"{confidence['ece']:.3f} ({confidence['method_text']})"),
            ("unknown answer", f"{answer}: below a calibrated top probability of {confidence['threshold']:.3f} "
                               f"({100 * confidence['unknown_share']:.1f} % of the out-of-fold answers; "
                               "cloudsig predict --no-reject or --threshold P)")]


def _recognizer_rows(recognizer: Mapping[str, Any] | None) -> list[tuple[str, str]]:
    """The card lines of a recognizer chosen by nested cross-validation: its choice and the
    runner-up, each with its cross-validated accuracy on the training rows."""
    if not recognizer:
        return []

    def scored(name: str | None, cv: Mapping[str, Any] | None) -> str:
        if name is None or cv is None:
            return "none (a single finalist)"
        return f"{name}: {cv['folds']}-fold CV {cv['accuracy']:.4f} ± {cv['accuracy_se']:.4f}"

    return [("chosen", scored(recognizer["chosen"], recognizer["chosen_cv"]) + f" ({recognizer['rule']})"),
            ("runner-up", scored(recognizer.get("runner_up"), recognizer.get("runner_up_cv")))]

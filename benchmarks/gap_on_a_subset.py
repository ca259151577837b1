"""The twelve study models on a small, class-balanced subset of a dataset's feature documents:
a stand-in for a small real dataset (a few dozen objects a class) when none is at hand.

The first ``--per-class`` training objects of each class (by object id; all objects where the
dataset has no split), chosen as the ablation chooses its objects (``training_documents``,
``cap_per_class``), are taken from a run's ``results/features/``; both feature vectors are
built as the workflow builds them, and each of the twelve models of Section 5.2 is evaluated
with the configuration's hyperparameters and seed by 10-fold cross-validation. It prints one
JSON line per run, with the machine's load, and each vector's best model by the workflow's
rule (``select_best``).

    .venv/bin/python benchmarks/gap_on_a_subset.py RUN/results/features --per-class 38
    .venv/bin/python benchmarks/gap_on_a_subset.py RUN/results/features --per-class 20 \\
        --vectors gaussian_sinusoid_polynomial
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path
from typing import Any

import yaml

VECTORS = ("fourier_polynomial", "gaussian_sinusoid_polynomial")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("features", type=Path, help="a run's results/features folder")
    parser.add_argument("--per-class", type=int, required=True)
    parser.add_argument("--config", type=Path, default=Path("config.yaml"),
                        help="hyperparameters and seed (default: config.yaml)")
    parser.add_argument("--vectors", nargs="+", default=list(VECTORS), choices=VECTORS)
    parser.add_argument("--folds", type=int, default=10)
    args = parser.parse_args()

    import pandas as pd

    from cloudsig.catalog.models import STUDY_MODEL_NAMES
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.features.matrices import build_matrix
    from cloudsig.learning.analyses.ablation import cap_per_class, training_documents
    from cloudsig.learning.model_selection.evaluation import run_model
    from cloudsig.learning.analyses.impact import select_best
    from cloudsig.learning.model_selection.settings import evaluation_settings

    config = yaml.safe_load(args.config.read_text(encoding="utf-8"))
    documents = [read_feature_document(p) for p in sorted(args.features.glob("*.json"))]
    documents, _ = training_documents([d for d in documents if "excluded" not in d], {})
    documents = cap_per_class(documents, args.per_class)
    evaluation = evaluation_settings({"protocol": "cv", "cv": {"folds": args.folds, "repeats": 1}},
                                     int(config["seed"]))
    rows: list[dict[str, Any]] = []
    for vector in args.vectors:
        frame, excluded = build_matrix(documents, vector, on_bad_object="skip")
        for model in STUDY_MODEL_NAMES:
            start = time.perf_counter()
            metrics, _ = run_model(frame, model, config["learning"]["hyperparameters"], evaluation)
            rows.append({"vector": vector, "model": model, "accuracy": float(metrics["accuracy"]),
                         "weighted_roc_auc": float(metrics["weighted_roc_auc"]), "n_objects": len(frame),
                         "n_excluded": len(excluded), "seconds": round(time.perf_counter() - start, 2),
                         "load_average": os.getloadavg()[0]})
            print(json.dumps(rows[-1]), flush=True)
    summary = pd.DataFrame(rows)
    for vector, model in select_best(summary).items():
        row = summary[(summary["vector"] == vector) & (summary["model"] == model)].iloc[0]
        print(f"best on {vector} (the workflow's rule): {model} {row['accuracy']:.3f} ({row['n_objects']} objects)")


if __name__ == "__main__":
    main()

"""Calibration and the "unknown" answer on classes held out of training.

Trains one model on a feature matrix without some classes, calibrates it and sets its
"unknown" threshold on out-of-fold predictions of its training rows
(:mod:`cloudsig.recognizer.confidence`), and tests it on objects it never saw: the test rows of
the known classes (expected calibration error, accuracy with and without the "unknown" answer)
and every object of the held-out classes (the share answered "unknown").

A matrix with a train/test split (ModelNet10) uses it; one without (the embedded data) is split
in two, stratified by class, with ``--seed``.

    python benchmarks/bench_confidence.py results/matrices/fourier_polynomial.parquet \\
        --hold-out bathtub night_stand --model boosting_tree --members 100 --json out.json
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np


def split_rows(frame, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """The matrix's own train/test rows, or a stratified half-and-half split of every class."""
    if "split" in frame and (frame["split"] == "test").any():
        split = frame["split"].astype(str).to_numpy()
        return np.flatnonzero(split == "train"), np.flatnonzero(split == "test")
    rng = np.random.default_rng(seed)
    train = []
    for label in sorted(frame["label"].unique()):
        rows = rng.permutation(np.flatnonzero(frame["label"].to_numpy() == label))
        train.extend(rows[: (len(rows) + 1) // 2])
    train = np.sort(np.asarray(train))
    return train, np.setdiff1d(np.arange(len(frame)), train)


def held_out_benchmark(frame, held_out, model: str, hyperparameters, keep_correct: float, seed: int,
                       folds: int = 5) -> dict:
    from cloudsig.learning.columns import attribute_columns, encode_features
    from cloudsig.learning.models import build_model
    from cloudsig.recognizer.confidence import (
        Calibration,
        assess_confidence,
        class_indices,
        confidence_report,
        out_of_fold_probabilities,
    )

    columns = attribute_columns(frame)
    X = encode_features(frame, columns)
    labels = frame["label"].astype(str).to_numpy()
    train, test = split_rows(frame, seed)
    unseen = np.isin(labels, list(held_out))
    fit_rows = train[~unseen[train]]
    known_test = test[~unseen[test]]
    unseen_rows = np.flatnonzero(unseen)
    start = time.perf_counter()
    proba, classes = out_of_fold_probabilities(X[fit_rows], labels[fit_rows], model, hyperparameters, seed, folds)
    report = confidence_report(proba, labels[fit_rows], list(classes), keep_correct, folds, seed)
    fitted = build_model(model, hyperparameters, X.shape[1], len(classes), seed).fit(X[fit_rows], labels[fit_rows])
    seconds = time.perf_counter() - start
    calibration = Calibration.from_dict(report["calibration"])
    threshold = report["threshold"]
    raw_known = fitted.predict_proba(X[known_test])
    known = assess_confidence(raw_known, class_indices(labels[known_test], fitted.classes_), calibration, threshold)
    unseen_conf = calibration.apply(fitted.predict_proba(X[unseen_rows])).max(axis=1)
    plain, with_unknown = known["accuracy"], known["accuracy_with_unknown"]
    return {
        "model": model, "hyperparameters": hyperparameters, "held_out": sorted(held_out),
        "n_train": int(len(fit_rows)), "n_known_test": int(len(known_test)), "n_unseen": int(len(unseen_rows)),
        "calibration": report["calibration"], "threshold": threshold, "keep_correct": keep_correct,
        "oof_ece_raw": report["ece_raw"], "oof_ece": report["ece"],
        "test_ece_raw": known["ece_raw"], "test_ece": known["ece"],
        "known_accuracy": plain, "known_accuracy_with_unknown": with_unknown,
        "known_accuracy_kept": with_unknown / plain if plain else float("nan"),
        "known_answered_unknown": known["unknown_share"],
        "unseen_answered_unknown": float((unseen_conf < threshold).mean()),
        "seconds": seconds,
    }


def main(argv=None) -> int:
    import pandas as pd

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("matrix", help="a feature matrix (results/matrices/<vector>.parquet)")
    parser.add_argument("--hold-out", nargs="+", required=True, help="classes left out of training")
    parser.add_argument("--model", default="boosting_tree")
    parser.add_argument("--members", type=int, default=100, help="ensemble members (forest, bagging, boosting)")
    parser.add_argument("--keep-correct", type=float, default=0.95)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--json", default=None, help="also write the result here")
    args = parser.parse_args(argv)
    frame = pd.read_parquet(args.matrix)
    missing = sorted(set(args.hold_out) - set(frame["label"].astype(str)))
    if missing:
        print(f"bench_confidence: {args.matrix} has no class {missing}", file=sys.stderr)
        return 2
    members = {"forest": {"n_estimators": args.members}, "bagging": {"n_estimators": args.members},
               "boosting": {"n_estimators": args.members}}
    result = held_out_benchmark(frame, args.hold_out, args.model, members, args.keep_correct, args.seed)
    result["matrix"] = str(args.matrix)
    text = json.dumps(result, indent=1, default=float)
    print(text)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as out:
            out.write(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

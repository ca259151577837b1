"""What each candidate vector contributes: one model cross-validated on the training rows with
every vector on the same folds, each vector against a baseline by the paired corrected resampled
t-test, and, where the dataset has a test split, each vector's test accuracy against the
baseline's by McNemar's exact test (for the record: no choice reads it).

    .venv/bin/python benchmarks/vector_contribution.py RUN/results --config configs/best.yaml \\
        --model gradient_boosting_300 --vectors fourier_polynomial ensemble_polynomial \\
        fourier_polynomial+ensemble_polynomial --folds 5 -o table.md
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np


def main() -> None:
    from joblib import Parallel, delayed
    from recognizer_bench import documents, merged_config

    from cloudsig.catalog.descriptors import vector_label
    from cloudsig.learning.model_selection.folds import make_folds
    from cloudsig.learning.models import build_model
    from cloudsig.recognizer.training import recognizer_matrices, training_mask
    from cloudsig.learning.metrics.paired_tests import corrected_resampled_ttest, holdout_paired_test
    from cloudsig.learning.metrics.uncertainty import mean_estimate, test_train_ratio

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path)
    parser.add_argument("--config", action="append", default=[])
    parser.add_argument("--model", required=True, help="a name of recognizer.models")
    parser.add_argument("--vectors", nargs="+", required=True, help="the first is the baseline")
    parser.add_argument("--folds", type=int, default=5)
    parser.add_argument("--per-class", type=int, default=None)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("-o", "--output", type=Path, default=None)
    args = parser.parse_args()
    config = merged_config(args.config)
    spec = config["recognizer"]["models"][args.model]
    hp = {**config["learning"]["hyperparameters"], **(spec.get("hyperparameters") or {})}
    seed = int(config["seed"])
    load = os.getloadavg()[0]
    start = time.perf_counter()
    ids, matrices, _, _ = recognizer_matrices(documents(args.results, args.per_class), args.vectors)
    labels = ids["label"].to_numpy().astype(str)
    train = np.flatnonzero(training_mask(ids["split"]))
    test = np.flatnonzero(~training_mask(ids["split"]))
    folds = make_folds(labels[train], n_folds=args.folds, seed=seed)[0]

    def fold_accuracy(vector: str, tr: np.ndarray, te: np.ndarray) -> float:
        X = matrices[vector]
        model = build_model(spec["model"], hp, X.shape[1], len(np.unique(labels[tr])), seed).fit(X[tr], labels[tr])
        return float(np.mean(model.predict(X[te]) == labels[te]))

    def test_correct(vector: str) -> np.ndarray:
        X = matrices[vector]
        model = build_model(spec["model"], hp, X.shape[1], len(np.unique(labels[train])), seed).fit(X[train], labels[train])
        return model.predict(X[test]) == labels[test]

    tasks = [(v, train[tr], train[te]) for v in args.vectors for tr, te in folds]
    scores = Parallel(n_jobs=args.jobs)(delayed(fold_accuracy)(*t) for t in tasks)
    per_vector = {v: scores[i * len(folds):(i + 1) * len(folds)] for i, v in enumerate(args.vectors)}
    correct = dict(zip(args.vectors, Parallel(n_jobs=args.jobs)(delayed(test_correct)(v) for v in args.vectors),
                       strict=True)) if len(test) else {}
    ratio = test_train_ratio(args.folds)
    base = args.vectors[0]
    lines = [f"| vector | attributes | {args.folds}-fold CV, training rows (95 % interval) | vs {vector_label(base)} (p) |"
             + (" test | vs " + vector_label(base) + " on test (McNemar p) |" if len(test) else ""),
             "|---|---|---|---|" + ("---|---|" if len(test) else "")]
    for v in args.vectors:
        e = mean_estimate(per_vector[v], ratio)
        paired = "—" if v == base else (lambda t: f"{100 * t.mean_difference:+.1f} pp (p = {t.p_value:.3f})")(
            corrected_resampled_ttest(per_vector[v], per_vector[base], ratio))
        row = f"| {vector_label(v)} | {matrices[v].shape[1]} | {e.mean:.3f} ({e.ci_low:.3f}–{e.ci_high:.3f}) | {paired} |"
        if len(test):
            h = "—" if v == base else (lambda t: f"{100 * t.mean_difference:+.1f} pp (p = {t.p_value:.3f})")(
                holdout_paired_test(correct[v], correct[base]))
            row += f" {np.mean(correct[v]):.3f} ({int(np.sum(correct[v]))}/{len(test)}) | {h} |"
        lines.append(row)
    lines.append(f"\n{args.model}; {len(train)} training rows; {time.perf_counter() - start:.0f} s, "
                 f"load {load:.1f} -> {os.getloadavg()[0]:.1f}")
    text = "\n".join(lines)
    print(text)
    if args.output:
        args.output.write_text(text + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()

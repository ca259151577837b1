"""Does a view-based descriptor carry what the shape distributions lack? A paired test.

Computes the occupancy and depth images along the principal axes
(:func:`cloudsig.features.views.view_images`) from a finished run's clouds
(``results/clouds/<object>.ply``) as the feature stage would store them, then cross-validates
on the training rows (every model on the same folds) ``--models`` on Fourier–Polynomial (FP),
on View–Polynomial (VP: size class, symmetry, the images, Poly(5,5)) and on the two joined,
each against FP by the corrected resampled t-test; with a test split, each is also fitted on
the training rows and tested once on the test rows, against FP by McNemar's exact test.

    .venv/bin/python benchmarks/bench_view_descriptor.py RUN/results --per-class 38 -o views.json
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

MODELS = {"forest_500": ("forest", {"forest": {"n_estimators": 500}}),
          "boosting_tree_100": ("boosting_tree", {"boosting": {"n_estimators": 100}}),
          "gradient_boosting_300": ("gradient_boosting", {"gradient_boosting": {"max_iter": 300}})}


def main() -> None:
    from recognizer_bench import documents, merged_config

    from cloudsig.learning.metrics.paired_tests import corrected_resampled_ttest, mcnemar_test
    from cloudsig.learning.metrics.uncertainty import test_train_ratio
    from cloudsig.learning.model_selection.selection import Candidate, _cross_validate, corrected_standard_error
    from cloudsig.learning.models import build_model
    from cloudsig.recognizer.training import recognizer_matrices, training_mask

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="a finished run's results/ folder (features/ and clouds/)")
    parser.add_argument("--per-class", type=int, default=None, help="training objects kept a class")
    parser.add_argument("--grid", type=int, default=8)
    parser.add_argument("--models", nargs="+", default=["forest_500", "boosting_tree_100"], choices=list(MODELS))
    parser.add_argument("--folds", type=int, default=5)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("-o", "--output", type=Path, default=None)
    args = parser.parse_args()
    config = merged_config([])
    start = time.perf_counter()
    vectors = {"FP": "fourier_polynomial", "VP": "view_polynomial", "FP+VP": "fourier_polynomial+view_polynomial"}
    ids, built, _, _ = recognizer_matrices(documents(args.results, args.per_class, args.grid), list(vectors.values()),
                                           "skip")
    view_seconds = time.perf_counter() - start
    matrices = {short: built[name] for short, name in vectors.items()}
    labels = ids["label"].to_numpy().astype(str)
    train = training_mask(ids["split"])
    rows, test = np.flatnonzero(train), np.flatnonzero(~train)
    candidates = [Candidate(f"{m}@{v}", v, *MODELS[m]) for m in args.models for v in matrices]
    load, start = os.getloadavg()[0], time.perf_counter()
    result = _cross_validate(matrices, labels, rows, candidates, args.folds, int(config["seed"]),
                             config["learning"]["hyperparameters"], args.jobs, "views")
    report = {"rows": int(len(rows)), "test_rows": int(len(test)), "grid": args.grid, "view_seconds": view_seconds,
              "cv_seconds": time.perf_counter() - start, "load_before": load, "results": []}
    scores = {c.name: s for c, s in zip(candidates, result.accuracies, strict=True)}
    print(f"{len(rows)} training rows, {len(test)} test rows; {len(ids)} documents with their views in {view_seconds:.0f} s; "
          f"{args.folds}-fold CV (load {load:.1f})")
    print("| model | vector | CV accuracy ± SE | vs FP (95 % interval), p | test | vs FP on test (McNemar p) |")
    print("|---|---|---|---|---|---|")
    for model in args.models:
        base = scores[f"{model}@FP"]
        correct = {}
        for vector in matrices:
            folds = scores[f"{model}@{vector}"]
            row = {"model": model, "vector": vector, "accuracy": float(np.mean(folds)),
                   "accuracy_se": corrected_standard_error(folds, args.folds), "fold_accuracies": folds}
            if vector != "FP":
                paired = corrected_resampled_ttest(folds, base, test_train_ratio(args.folds))
                row.update(difference=paired.mean_difference, ci=[paired.ci_low, paired.ci_high], p=paired.p_value)
            if len(test):
                X = matrices[vector]
                name, hp = MODELS[model]
                fitted = build_model(name, {**config["learning"]["hyperparameters"], **hp}, X.shape[1],
                                     len(set(labels[rows])), int(config["seed"])).fit(X[rows], labels[rows])
                correct[vector] = fitted.predict(X[test]) == labels[test]
                row["test_accuracy"] = float(correct[vector].mean())
                if vector != "FP":
                    row["mcnemar_p"] = mcnemar_test(correct[vector], correct["FP"]).p_value
            report["results"].append(row)
            versus = (f"{100 * row['difference']:+.1f} pp [{100 * row['ci'][0]:+.1f}, {100 * row['ci'][1]:+.1f}], "
                      f"p {row['p']:.3f}" if "p" in row else "—")
            tested = f"{row['test_accuracy']:.3f}" if "test_accuracy" in row else "—"
            mcnemar = f"{row['mcnemar_p']:.3f}" if "mcnemar_p" in row else "—"
            print(f"| {model} | {vector} | {row['accuracy']:.3f} ± {row['accuracy_se']:.3f} | {versus} | {tested} | "
                  f"{mcnemar} |", flush=True)
    if args.output:
        args.output.write_text(json.dumps(report, indent=1, default=float) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()

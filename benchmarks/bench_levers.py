"""The recognizer's accuracy levers, each by a paired test on the same folds of the training rows.

Cross-validates, on one set of stratified folds of a finished run's training rows, the
recognizer catalog's tree candidates on ``--vectors`` and the learners that are not trees (the
network and the linear model) on the same vectors, then the soft vote of the best three tree
candidates and of the best three of all, each scored from out-of-fold probabilities as the
choice scores it (:func:`cloudsig.learning.estimators.soft_vote.cross_fitted_vote`). Every
candidate is tested against the best tree candidate at the run's own population setting by the
corrected resampled t-test (``--populations`` adds every vector at other settings, the ablation's
settings as candidates, re-computed from the run's clouds); the
table gives each mean with its corrected standard error, the difference with its 95 % interval
and p, and the time, with the machine's load.

    .venv/bin/python benchmarks/bench_levers.py RUN/results --vectors fourier_polynomial histogram_polynomial
    .venv/bin/python benchmarks/bench_levers.py RUN/results --per-class 38 -o levers.json
    .venv/bin/python benchmarks/bench_levers.py RUN/results --trees-only --populations rate2_bins32 rate10_bins32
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

#: The learners beyond the catalog's trees, each on every vector.
OTHER_LEARNERS = {"network": ("mlp", {}), "linear": ("linear", {})}


def main() -> None:
    from recognizer_bench import documents, merged_config

    from cloudsig.learning.estimators.soft_vote import cross_fitted_vote
    from cloudsig.learning.metrics.paired_tests import corrected_resampled_ttest
    from cloudsig.learning.metrics.uncertainty import test_train_ratio
    from cloudsig.learning.model_selection.selection import Candidate, _cross_validate, corrected_standard_error
    from cloudsig.recognizer.training import candidates_of, recognizer_matrices, training_mask

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="a finished run's results/ folder (its features/)")
    parser.add_argument("--config", action="append", default=[], help="an overlay, e.g. configs/best.yaml")
    parser.add_argument("--vectors", nargs="+", default=["fourier_polynomial", "histogram_polynomial"])
    parser.add_argument("--per-class", type=int, default=None, help="training objects kept a class")
    parser.add_argument("--views", type=int, default=None, help="add the views (this grid) from the run's clouds")
    parser.add_argument("--populations", nargs="*", default=[],
                        help="population settings (rate2_bins32 ...): every vector at each, too, from the run's clouds")
    parser.add_argument("--trees-only", action="store_true", help="leave out the network and the linear model")
    parser.add_argument("--folds", type=int, default=5)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("-o", "--output", type=Path, default=None)
    args = parser.parse_args()
    config = merged_config(args.config)
    from cloudsig.catalog.descriptors import parse_setting
    from cloudsig.recognizer.training import candidate_vectors

    populations = [dict(zip(("sampling_rate", "bins"), parse_setting(name), strict=True)) for name in args.populations]
    vectors = candidate_vectors({"vectors": args.vectors, "populations": populations})
    settings = {**config["recognizer"], "vectors": vectors}
    hyperparameters = config["learning"]["hyperparameters"]
    start = time.perf_counter()
    docs = documents(args.results, args.per_class, args.views, tuple(args.populations))
    feature_seconds = time.perf_counter() - start
    ids, matrices, _, _ = recognizer_matrices(docs, vectors, "skip")
    labels = ids["label"].to_numpy().astype(str)
    rows = np.flatnonzero(training_mask(ids["split"]))
    n_classes = len(set(labels[rows]))
    trees, _ = candidates_of(settings, len(rows) / n_classes)
    others = [] if args.trees_only else [Candidate(f"{name}@{v}", v, model, hp) for v in args.vectors
                                          for name, (model, hp) in OTHER_LEARNERS.items()]
    seed = int(config["seed"])
    load, start = os.getloadavg()[0], time.perf_counter()
    result = _cross_validate(matrices, labels, rows, [*trees, *others], args.folds, seed, hyperparameters, args.jobs,
                             "levers", probabilities=True)
    seconds = time.perf_counter() - start
    names = [c.name for c in [*trees, *others]]
    scores = dict(zip(names, result.accuracies, strict=True))
    out_of_fold = dict(zip(names, result.out_of_fold, strict=True))
    truth = np.searchsorted(np.unique(labels[rows]), labels[rows])
    by_mean = sorted(names, key=lambda n: -np.mean(scores[n]))
    tree_names = [c.name for c in trees]
    for label, pool in (("soft vote of the best three trees", [n for n in by_mean if n in tree_names][:3]),
                        ("soft vote of the best three", by_mean[:3])):
        accuracies, _, _ = cross_fitted_vote([out_of_fold[n] for n in pool], truth, result.folds)
        name = f"{label} ({', '.join(pool)})"
        scores[name] = accuracies
    own_setting = [n for n in tree_names if ":" not in n]  # a population setting marks its vector's parts
    best_tree = max(own_setting, key=lambda n: np.mean(scores[n]))
    ratio = test_train_ratio(args.folds)
    table = []
    for name, folds in scores.items():
        test = corrected_resampled_ttest(folds, scores[best_tree], ratio) if name != best_tree else None
        table.append({"candidate": name, "accuracy": float(np.mean(folds)),
                      "accuracy_se": corrected_standard_error(folds, args.folds), "fold_accuracies": folds,
                      **({"difference": test.mean_difference, "ci": [test.ci_low, test.ci_high], "p": test.p_value}
                         if test else {})})
    print(f"{len(rows)} training rows, {n_classes} classes, {args.folds}-fold CV; {seconds:.0f} s "
          f"(load {load:.1f} -> {os.getloadavg()[0]:.1f}), the documents {feature_seconds:.0f} s; "
          f"against the best tree candidate at the run's own setting {best_tree}")
    print("| candidate | accuracy ± corrected SE | vs best tree (95 % interval) | p |\n|---|---|---|---|")
    for row in sorted(table, key=lambda r: -r["accuracy"]):
        versus = (f"{100 * row['difference']:+.1f} pp [{100 * row['ci'][0]:+.1f}, {100 * row['ci'][1]:+.1f}]"
                  if "difference" in row else "—")
        p = f"{row['p']:.3f}" if "p" in row else "—"
        print(f"| {row['candidate']} | {row['accuracy']:.3f} ± {row['accuracy_se']:.3f} | {versus} | {p} |")
    if args.output:
        args.output.write_text(json.dumps({"rows": int(len(rows)), "classes": n_classes, "folds": args.folds,
                                           "seconds": seconds, "document_seconds": feature_seconds, "load_before": load,
                                           "best_tree": best_tree, "populations": args.populations,
                                           "table": table}, indent=1, default=float) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()

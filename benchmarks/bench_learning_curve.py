"""How accuracy grows with data: the recognizer beside the study's best run and a raw-histogram
forest, on N training objects a class, always scored on the whole test split.

For each ``--sizes`` value N (0: every training object) the first N training objects of each
class by id are kept (:func:`recognizer_bench.documents`). The recognizer is chosen on them
alone exactly as the workflow chooses it (successive halving, the soft vote, the
one-standard-error rule; no nested estimate, since every score here is on the test split) and
fitted on them; the study's best run (``--study-model`` on ``--study-vector`` with
``config.yaml``'s hyperparameters, the dissertation's sizes) and the forest on the raw histograms
(``--forest`` on ``histogram_polynomial``) are fitted on the same rows. Each is tested once on
every test object: accuracy with its 95 % interval, the mean per-class accuracy, and McNemar's
exact test of the recognizer against each on the same objects; the recognizer's calibration
(fitted on the choice's out-of-fold probabilities) gives its expected calibration error there.

    .venv/bin/python benchmarks/bench_learning_curve.py RUN/results --sizes 5 10 20 60 0 -o curve.json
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


def main() -> None:
    from recognizer_bench import documents, merged_config

    from cloudsig.learning.metrics.paired_tests import mcnemar_test
    from cloudsig.learning.model_selection.selection import select
    from cloudsig.learning.models import build_model
    from cloudsig.recognizer.training import (
        _confidence,
        _confidence_settings,
        _final_estimator,
        _selection_settings,
        candidates_of,
        confidence_on_test_rows,
        holdout_report,
        recognizer_matrices,
        training_mask,
    )

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path, help="a finished run's results/ folder (its features/), with a test split")
    parser.add_argument("--config", action="append", default=[], help="an overlay, e.g. configs/best.yaml")
    parser.add_argument("--sizes", type=int, nargs="+", default=[5, 10, 20, 60, 0])
    parser.add_argument("--views", type=int, default=None, help="add the views (this grid) from the run's clouds")
    parser.add_argument("--study-model", default="bagging_tree")
    parser.add_argument("--study-vector", default="fourier_polynomial")
    parser.add_argument("--forest", type=int, default=500, help="trees of the raw-histogram forest")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("-o", "--output", type=Path, default=None)
    args = parser.parse_args()
    config = merged_config(args.config)
    settings = config["recognizer"]
    hyperparameters = config["learning"]["hyperparameters"]
    seed = int(config["seed"])
    vectors = list(dict.fromkeys([*settings["vectors"], args.study_vector, "histogram_polynomial"]))
    points = []
    for size in args.sizes:
        ids, matrices, columns, _ = recognizer_matrices(documents(args.results, size or None, args.views), vectors, "skip")
        labels = ids["label"].to_numpy().astype(str)
        train = training_mask(ids["split"])
        rows, test = np.flatnonzero(train), np.flatnonzero(~train)
        n_classes = len(np.unique(labels[rows]))
        load, start = os.getloadavg()[0], time.perf_counter()
        candidates, _ = candidates_of(settings, len(rows) / n_classes)
        options = _selection_settings(settings, len(rows), n_classes)
        chosen = select(matrices, labels, candidates, rows=rows, seed=seed, hyperparameters=hyperparameters,
                        jobs=args.jobs, label=f"curve {size or 'all'}", **options)
        final = _final_estimator(chosen, {c.name: c for c in candidates}, matrices, columns, hyperparameters, seed,
                                 n_classes)
        fitted = final.estimator.fit(final.matrix[rows], labels[rows])
        recognizer = fitted.predict(final.matrix[test])
        seconds = time.perf_counter() - start
        confidence = _confidence(chosen.out_of_fold[chosen.chosen], labels[rows], seed, settings, chosen.folds)
        on_test = confidence_on_test_rows(fitted.predict_proba(final.matrix[test]), labels[test], fitted.classes_,
                                          confidence, int(_confidence_settings(settings)["bins"]))
        others = {}
        for name, model, vector, hp in (
                (f"study: {args.study_model} on {args.study_vector}", args.study_model, args.study_vector, hyperparameters),
                (f"forest ({args.forest} trees) on the raw histograms", "forest", "histogram_polynomial",
                 {**hyperparameters, "forest": {**hyperparameters["forest"], "n_estimators": args.forest}})):
            X = matrices[vector]
            others[name] = build_model(model, hp, X.shape[1], n_classes, seed).fit(X[rows], labels[rows]).predict(X[test])
        truth = labels[test]
        entry = {"per_class": size or "all", "training_rows": int(len(rows)), "test_rows": int(len(test)),
                 "chosen": chosen.chosen, "selection_seconds": seconds, "load_before": load,
                 "load_after": os.getloadavg()[0],
                 "recognizer": holdout_report(truth, recognizer, sorted(set(labels))), "others": {},
                 "confidence_test": {k: on_test[k] for k in ("ece_raw", "ece", "unknown_share", "accuracy_with_unknown")}}
        for name, predicted in others.items():
            versus = mcnemar_test(recognizer == truth, predicted == truth)
            entry["others"][name] = {**holdout_report(truth, predicted, sorted(set(labels))),
                                     "mcnemar_p_recognizer_vs": versus.p_value}
        points.append(entry)
        line = ", ".join(f"{n} {o['accuracy']:.3f} (p {o['mcnemar_p_recognizer_vs']:.3f})"
                         for n, o in entry["others"].items())
        print(f"{size or 'all'} a class ({len(rows)} rows): recognizer {chosen.chosen} "
              f"{entry['recognizer']['accuracy']:.3f} / per class {entry['recognizer']['mean_per_class_accuracy']:.3f} "
              f"in {seconds:.0f} s (load {load:.1f}), test ECE {on_test['ece_raw']:.3f} -> {on_test['ece']:.3f}; {line}",
              flush=True)
    if args.output:
        args.output.write_text(json.dumps({"points": points}, indent=1, default=float) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main()

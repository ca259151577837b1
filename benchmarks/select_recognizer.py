"""Choose the accuracy recognizer (``configs/best.yaml``) by cross-validation on the training
split only: never on the test split.

Each candidate (a model and its hyperparameters) is cross-validated with
:func:`cloudsig.learning.evaluation.run_model` on the ``split == "train"`` rows of a feature
matrix; the table gives the mean accuracy, its standard deviation over the folds' repeats, and
the time, with the machine's load. With ``--test-once`` each candidate is also fitted on the
training rows and tested once on the ``split == "test"`` rows, for the record: the choice is
the cross-validation column, and the test columns only say how a candidate fares on data that
no choice has seen.

    .venv/bin/python benchmarks/select_recognizer.py results/matrices/fourier_polynomial.parquet
    .venv/bin/python benchmarks/select_recognizer.py M.parquet --folds 5 --candidates forest_100 forest_500
    .venv/bin/python benchmarks/select_recognizer.py M.parquet --all-rows   # a dataset without a split
    .venv/bin/python benchmarks/select_recognizer.py M.parquet --candidates gradient_boosting_300 --test-once
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Any

import pandas as pd

#: Candidates: name -> (model, hyperparameter sections). Tree ensembles only: on 4 000 objects
#: one fit of 100 boosted J48 trees takes about 4 minutes on one core, and networks far longer.
#: The gradient-boosted trees (beyond the dissertation) take scikit-learn's defaults but the rounds.
CANDIDATES: dict[str, tuple[str, dict[str, Any]]] = {
    **{f"bagging_tree_{n}": ("bagging_tree", {"bagging": {"n_estimators": n, "max_samples": 1.0}}) for n in (10, 100)},
    **{f"boosting_tree_{n}": ("boosting_tree", {"boosting": {"n_estimators": n}}) for n in (10, 100)},
    "forest_10": ("forest", {"forest": {"n_estimators": 10, "max_features": "log2+1"}}),
    "forest_100": ("forest", {"forest": {"n_estimators": 100, "max_features": "log2+1"}}),
    "forest_500": ("forest", {"forest": {"n_estimators": 500, "max_features": "log2+1"}}),
    "forest_500_sqrt": ("forest", {"forest": {"n_estimators": 500, "max_features": "sqrt"}}),
    **{f"gradient_boosting_{rounds}": ("gradient_boosting", {"gradient_boosting": {"max_iter": rounds}})
       for rounds in (100, 300, 600)},
    **{f"gradient_boosting_300_leaf{leaf}": ("gradient_boosting",
                                              {"gradient_boosting": {"max_iter": 300, "min_samples_leaf": leaf}})
       for leaf in (2, 5)},
}


def cross_validate(frame: pd.DataFrame, name: str, folds: int, seed: int) -> dict[str, Any]:
    """One candidate's CV accuracy and weighted ROC area on the training rows."""
    from cloudsig.learning.evaluation import run_model

    model, sections = CANDIDATES[name]  # merged key by key over the defaults by run_model
    start = time.perf_counter()
    metrics, _ = run_model(frame, model, sections, {"protocol": "cv", "folds": folds, "repeats": 1, "seed": seed})
    return {"candidate": name, "model": model, "accuracy": metrics["accuracy"],
            "weighted_roc_area": metrics["weighted_roc_auc"], "seconds": time.perf_counter() - start,
            "load_average": os.getloadavg()[0]}


def score_on_test_split(frame: pd.DataFrame, name: str, seed: int) -> dict[str, Any]:
    """One candidate fitted on the training rows and tested once on the test rows (the record)."""
    from cloudsig.learning.evaluation import run_model

    model, sections = CANDIDATES[name]
    metrics, _ = run_model(frame, model, sections, {"protocol": "holdout", "seed": seed})
    return {"test_accuracy": metrics["accuracy"], "test_weighted_roc_area": metrics["weighted_roc_auc"],
            "n_test": int((frame["split"] == "test").sum())}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("matrices", nargs="+", help="feature-matrix Parquet files (with a split column)")
    parser.add_argument("--candidates", nargs="+", default=list(CANDIDATES), choices=list(CANDIDATES))
    parser.add_argument("--folds", type=int, default=10)
    parser.add_argument("--all-rows", action="store_true",
                        help="cross-validate every row of a matrix that has no training split (a CV dataset)")
    parser.add_argument("--test-once", action="store_true",
                        help="also fit on the training rows and test once on the test rows (for the record)")
    parser.add_argument("--seed", type=int, default=20161212)
    args = parser.parse_args()
    rows = []
    for path in args.matrices:
        frame = pd.read_parquet(path)
        train = frame[frame["split"] == "train"].reset_index(drop=True)
        if train.empty:
            if args.all_rows:
                train = frame
            else:
                raise SystemExit(f"{path}: no training rows (split == 'train'); pass --all-rows for a dataset without a split")
        if args.test_once and not (frame["split"] == "test").any():
            raise SystemExit(f"{path}: no test rows (split == 'test'): --test-once needs a train/test split")
        for name in args.candidates:
            row = {"matrix": os.path.basename(path), "n_train": len(train),
                   **cross_validate(train, name, args.folds, args.seed)}
            if args.test_once:
                row.update(score_on_test_split(frame, name, args.seed))
            rows.append(row)
            print(row, flush=True)
    print(pd.DataFrame(rows).to_markdown(index=False, floatfmt=".3f") if _has_tabulate() else pd.DataFrame(rows))


def _has_tabulate() -> bool:
    try:
        import tabulate  # noqa: F401
    except ImportError:
        return False
    return True


if __name__ == "__main__":
    main()

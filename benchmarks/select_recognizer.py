"""Choose the accuracy recognizer (``configs/best.yaml``) by cross-validation on the training
split only: never on the test split.

Each candidate (a model and its hyperparameters) is cross-validated with
:func:`cloudsig.learning.model_selection.evaluation.run_model` on the ``split == "train"`` rows of a feature
matrix, every candidate on the same folds. The table gives each candidate's mean accuracy with
its corrected (Nadeau-Bengio) standard error and 95 % interval, the paired corrected resampled
t-test against the dissertation's faithful setting (the best-scoring of the candidates with the
text's sizes, :data:`FAITHFUL`, unless ``--faithful`` names one), and the time, with the
machine's load. The choice is not the larger number: it is the one-standard-error rule, the
simplest candidate (fewest members, :func:`members`) whose accuracy is within one SE of the best
candidate's; and the script says so when no candidate beats the faithful setting at α = 0.05.
With ``--test-once`` each candidate is also fitted on the training rows and tested once on the
``split == "test"`` rows, for the record: the choice is the cross-validation column, and the test
columns only say how a candidate fares on data that no choice has seen.

    .venv/bin/python benchmarks/select_recognizer.py results/matrices/fourier_polynomial.parquet
    .venv/bin/python benchmarks/select_recognizer.py M.parquet --folds 5 --candidates forest_100 forest_500
    .venv/bin/python benchmarks/select_recognizer.py M.parquet --all-rows   # a dataset without a split
    .venv/bin/python benchmarks/select_recognizer.py M.parquet --candidates gradient_boosting_300 --test-once
    .venv/bin/python benchmarks/select_recognizer.py M.parquet --repeats 10   # 10 x 10-fold, all folds paired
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


#: The candidates with the dissertation's own sizes: Weka's -I 10 members for bagging and
#: boosting, the text's 10 trees for the forest (5.2.1). The faithful setting a pick must beat.
FAITHFUL = ("bagging_tree_10", "boosting_tree_10", "forest_10")

#: The level of the paired tests and intervals (Weka Experimenter's default).
ALPHA = 0.05


def members(name: str) -> int:
    """A candidate's size, the one-SE rule's measure of simplicity: its trees or boosting rounds."""
    section = next(iter(CANDIDATES[name][1].values()))
    return int(section.get("n_estimators", section.get("max_iter", 1)))


def simplicity_order(names: list[str]) -> list[int]:
    """Indices of ``names``, simplest first: fewest members, then the order of :data:`CANDIDATES`."""
    rank = {name: k for k, name in enumerate(CANDIDATES)}
    return sorted(range(len(names)), key=lambda i: (members(names[i]), rank[names[i]]))


def cross_validate(frame: pd.DataFrame, name: str, folds: int, seed: int, repeats: int = 1) -> dict[str, Any]:
    """One candidate's CV accuracy (with its corrected SE, interval and per-fold accuracies) and
    weighted ROC area on the training rows; every candidate gets the same folds."""
    from cloudsig.learning.model_selection.evaluation import run_model

    model, sections = CANDIDATES[name]  # merged key by key over the defaults by run_model
    start = time.perf_counter()
    metrics, _ = run_model(frame, model, sections,
                           {"protocol": "cv", "folds": folds, "repeats": repeats, "seed": seed})
    return {"candidate": name, "model": model, "members": members(name), "accuracy": metrics["accuracy"],
            "accuracy_se": metrics["accuracy_se"], "accuracy_ci_low": metrics["accuracy_ci_low"],
            "accuracy_ci_high": metrics["accuracy_ci_high"],
            "fold_accuracies": [a for rep in metrics["fold_accuracies"] for a in rep],
            "test_train_ratio": metrics["test_train_ratio"],
            "weighted_roc_area": metrics["weighted_roc_auc"], "seconds": time.perf_counter() - start,
            "load_average": os.getloadavg()[0]}


def choose(rows: list[dict[str, Any]], faithful: str | None = None, alpha: float = ALPHA) -> dict[str, Any]:
    """The one-SE pick among one matrix's cross-validated candidates, and the evidence.

    ``rows`` are :func:`cross_validate`'s (same folds). Each row gains ``vs_faithful`` (the
    paired corrected resampled t-test against the faithful setting: ``faithful``, else the
    best-scoring :data:`FAITHFUL` candidate among ``rows``, else none) and ``chosen``. Returns
    the pick, the best mean, the faithful candidate, the candidates significantly better than
    it, and a plain verdict.
    """
    from cloudsig.learning.metrics.paired_tests import corrected_resampled_ttest
    from cloudsig.learning.metrics.uncertainty import one_standard_error_choice

    names = [row["candidate"] for row in rows]
    means = [float(row["accuracy"]) for row in rows]
    chosen = names[one_standard_error_choice(means, [float(row["accuracy_se"]) for row in rows],
                                             simplicity_order(names))]
    best = names[max(range(len(rows)), key=lambda i: (means[i], -i))]
    if faithful is None:
        present = [i for i, name in enumerate(names) if name in FAITHFUL]
        faithful = names[max(present, key=lambda i: (means[i], -i))] if present else None
    elif faithful not in names:
        raise ValueError(f"the faithful candidate {faithful!r} was not cross-validated")
    better = []
    for row in rows:
        row["chosen"] = row["candidate"] == chosen
        row["vs_faithful"] = None
        if faithful is not None and row["candidate"] != faithful:
            base = rows[names.index(faithful)]
            test = corrected_resampled_ttest(row["fold_accuracies"], base["fold_accuracies"],
                                             float(row["test_train_ratio"]), alpha)
            row["vs_faithful"] = test.to_dict()
            if test.significant and test.mean_difference > 0:
                better.append(row["candidate"])
    pick = rows[names.index(chosen)]
    verdict = (f"one-SE pick: {chosen} ({pick['accuracy']:.3f} ± {pick['accuracy_se']:.3f}; best mean "
               f"{best}, {max(means):.3f}); ")
    if faithful is None:
        verdict += "no faithful candidate was run, so no test against the dissertation's setting."
    elif not better:
        verdict += (f"no candidate beats the dissertation's faithful setting ({faithful}, "
                    f"{means[names.index(faithful)]:.3f}) at α = {alpha:g}.")
    else:
        verdict += (f"better than the faithful {faithful} at α = {alpha:g}: " + ", ".join(better) + "."
                    + ("" if chosen in better or chosen == faithful else
                       f" The pick itself is not significantly better than {faithful}."))
    return {"chosen": chosen, "best": best, "faithful": faithful, "better_than_faithful": better,
            "verdict": verdict}


def table(rows: list[dict[str, Any]]) -> pd.DataFrame:
    """The printed table: accuracy ± SE and interval, Δ and p against the faithful setting."""
    shown = []
    for row in rows:
        test = row.get("vs_faithful")
        shown.append({
            **{key: row[key] for key in ("matrix", "n_train", "candidate", "members") if key in row},
            "accuracy": row["accuracy"], "se": row["accuracy_se"],
            "ci_95": f"[{row['accuracy_ci_low']:.3f}, {row['accuracy_ci_high']:.3f}]",
            "delta_vs_faithful": test["mean_difference"] if test else None,
            "p_vs_faithful": test["p_value"] if test else None,
            "chosen": "yes" if row.get("chosen") else "",
            **{key: row[key] for key in ("weighted_roc_area", "test_accuracy", "test_weighted_roc_area",
                                         "n_test", "seconds", "load_average") if key in row},
        })
    return pd.DataFrame(shown)


def score_on_test_split(frame: pd.DataFrame, name: str, seed: int) -> dict[str, Any]:
    """One candidate fitted on the training rows and tested once on the test rows (the record)."""
    from cloudsig.learning.model_selection.evaluation import run_model

    model, sections = CANDIDATES[name]
    metrics, _ = run_model(frame, model, sections, {"protocol": "holdout", "seed": seed})
    return {"test_accuracy": metrics["accuracy"], "test_weighted_roc_area": metrics["weighted_roc_auc"],
            "n_test": int((frame["split"] == "test").sum())}


def main(argv: list[str] | None = None) -> list[dict[str, Any]]:
    """Cross-validate the candidates on each matrix, print the table and each matrix's choice."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("matrices", nargs="+", help="feature-matrix Parquet files (with a split column)")
    parser.add_argument("--candidates", nargs="+", default=list(CANDIDATES), choices=list(CANDIDATES))
    parser.add_argument("--folds", type=int, default=10)
    parser.add_argument("--repeats", type=int, default=1,
                        help="repeats of the k-fold CV (each with its own fold seed); the tests pair all of them")
    parser.add_argument("--faithful", choices=list(CANDIDATES), default=None,
                        help="the dissertation's setting the pick is tested against "
                             "(default: the best-scoring of " + ", ".join(FAITHFUL) + " among the candidates)")
    parser.add_argument("--all-rows", action="store_true",
                        help="cross-validate every row of a matrix that has no training split (a CV dataset)")
    parser.add_argument("--test-once", action="store_true",
                        help="also fit on the training rows and test once on the test rows (for the record)")
    parser.add_argument("--seed", type=int, default=20161212)
    args = parser.parse_args(argv)
    rows, verdicts = [], []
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
        matrix_rows = []
        for name in args.candidates:
            row = {"matrix": os.path.basename(path), "n_train": len(train),
                   **cross_validate(train, name, args.folds, args.seed, args.repeats)}
            if args.test_once:
                row.update(score_on_test_split(frame, name, args.seed))
            matrix_rows.append(row)
            print({k: v for k, v in row.items() if k != "fold_accuracies"}, flush=True)
        verdicts.append(f"{os.path.basename(path)}: " + choose(matrix_rows, args.faithful)["verdict"])
        rows += matrix_rows
    shown = table(rows)
    print(shown.to_markdown(index=False, floatfmt=".3f") if _has_tabulate() else shown)
    print(f"\naccuracy ± se: the mean over the {args.folds} x {args.repeats} folds with the corrected "
          "resampled (Nadeau-Bengio) SE; p_vs_faithful: the paired corrected resampled t-test on the same "
          "folds; chosen: the one-SE rule (the fewest members within one SE of the best mean).")
    print("\n".join(verdicts))
    return rows


def _has_tabulate() -> bool:
    try:
        import tabulate  # noqa: F401
    except ImportError:
        return False
    return True


if __name__ == "__main__":
    main()

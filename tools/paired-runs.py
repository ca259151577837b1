#!/usr/bin/env python3
"""Two finished runs of the study, model by model, with paired tests on the same folds.

For every ``results/learning/runs/<vector>/<model>.json`` present in both results folders:
each run's accuracy with its standard error, the difference (second minus first), and the
paired test: the corrected resampled t-test on the per-fold accuracies when both runs were
cross-validated on the same folds, McNemar's exact test on the same test objects for a
hold-out split (``cloudsig.learning.metrics.paired_tests``). A Markdown table goes to stdout.

    .venv/bin/python tools/paired-runs.py BEFORE/results AFTER/results [--vectors gaussian_sinusoid_polynomial]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from cloudsig.learning.metrics.paired_tests import corrected_resampled_ttest, holdout_paired_test  # noqa: E402


def _correct(path: Path) -> pd.Series:
    frame = pd.read_parquet(path)
    return (frame["true"] == frame["predicted"]).groupby([frame["object_id"], frame["repeat"]]).all()


def compare(before: Path, after: Path, vector: str, model: str) -> dict:
    """One row: both accuracies, the difference and its paired test."""
    a = json.loads((before / f"{vector}/{model}.json").read_text())
    b = json.loads((after / f"{vector}/{model}.json").read_text())
    row = {"vector": vector, "model": model, "before": a["accuracy"], "before_se": a["accuracy_se"],
           "after": b["accuracy"], "after_se": b["accuracy_se"]}
    if a.get("protocol") == "holdout":
        ca, cb = _correct(before / f"{vector}/{model}.parquet"), _correct(after / f"{vector}/{model}.parquet")
        ca, cb = ca.align(cb, join="inner")
        test = holdout_paired_test(cb.to_numpy(), ca.to_numpy())
        row["test"] = "McNemar (exact)"
    else:
        if a.get("folds") != b.get("folds") or a["n_objects"] != b["n_objects"]:
            raise SystemExit(f"{vector}/{model}: the two runs were not cross-validated on the same folds")
        fa = np.concatenate([np.asarray(r, dtype=float) for r in a["fold_accuracies"]])
        fb = np.concatenate([np.asarray(r, dtype=float) for r in b["fold_accuracies"]])
        test = corrected_resampled_ttest(fb, fa, float(a["test_train_ratio"]))
        row["test"] = "corrected t"
    row.update(difference=test.mean_difference, ci_low=test.ci_low, ci_high=test.ci_high, p=test.p_value)
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path, help="the first run's results folder")
    parser.add_argument("after", type=Path, help="the second run's results folder")
    parser.add_argument("--vectors", nargs="+", default=None, help="only these vectors")
    args = parser.parse_args()
    runs_a, runs_b = args.before / "learning" / "runs", args.after / "learning" / "runs"
    rows = []
    for path in sorted(runs_a.glob("*/*.json")):
        vector, model = path.parent.name, path.stem
        if (args.vectors is None or vector in args.vectors) and (runs_b / vector / f"{model}.json").exists():
            rows.append(compare(runs_a, runs_b, vector, model))
    print("| vector | model | before | after | Δ (points) | 95 % interval | p | test |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['vector']} | {r['model']} | {100 * r['before']:.1f} ± {100 * r['before_se']:.1f} | "
              f"{100 * r['after']:.1f} ± {100 * r['after_se']:.1f} | {100 * r['difference']:+.1f} | "
              f"[{100 * r['ci_low']:+.1f}, {100 * r['ci_high']:+.1f}] | {r['p']:.3f} | {r['test']} |")
    worse = [r for r in rows if r["p"] < 0.05 and r["difference"] < 0]
    better = [r for r in rows if r["p"] < 0.05 and r["difference"] > 0]
    print(f"\n{len(rows)} runs; significantly worse at 0.05: {len(worse)}; significantly better: {len(better)}")


if __name__ == "__main__":
    main()

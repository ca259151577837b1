#!/usr/bin/env python3
"""Are two runs' study results the same, apart from timings and provenance?

    tools/compare-results.py BEFORE_RESULTS AFTER_RESULTS

Compares the files a change meant to leave numbers alone must not move: both matrices (the
Parquet frames value for value, the ARFF files after their provenance line), every model run
(metrics JSON and predictions), the stacking base layers, the impact analyses, the best models,
the learning summary, the ablation's, stability's and invariance's rows, and the reproduction
summary (every claim's value, verdict, p-value and interval). Keys and columns that hold timings (``*_s``,
``*_seconds``, ``fit_time_s``, ``load_average``) or provenance (``provenance``, ``code``) are
left out; a column only one side has is named and not compared. Prints one line per differing file and a count; exits 1 if any differ.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pandas as pd

PROVENANCE_KEYS = {"provenance", "code", "timings", "load_average"}


def is_timing(name: str) -> bool:
    return name in PROVENANCE_KEYS or name.endswith(("_s", "_seconds")) or "seconds" in name


def without_timings(value):
    if isinstance(value, dict):
        return {k: without_timings(v) for k, v in value.items() if not is_timing(k)}
    if isinstance(value, list):
        return [without_timings(v) for v in value]
    return value


def frames_equal(a: pd.DataFrame, b: pd.DataFrame) -> bool:
    """Equal on the columns both have (not timings); a column only one side has is printed."""
    for column in sorted(set(a.columns) ^ set(b.columns)):
        print(f"  column only in {'before' if column in a.columns else 'after'}: {column}")
    keep = [c for c in a.columns if c in b.columns and not is_timing(str(c))]
    return without_timing_rows(a)[keep].reset_index(drop=True).equals(without_timing_rows(b)[keep].reset_index(drop=True))


def without_timing_rows(frame: pd.DataFrame) -> pd.DataFrame:
    """The rows that are not a timing: the summary's claim ids name a timing by a part such as
    ``tree.build_time_s.fourier_polynomial`` (shown beside the text's, never judged)."""
    if "id" not in frame.columns:
        return frame
    return frame[[not any(is_timing(part) for part in str(i).split(".")) for i in frame["id"]]]


def same(before: Path, after: Path) -> bool:
    if before.suffix == ".json":
        return without_timings(json.loads(before.read_text())) == without_timings(json.loads(after.read_text()))
    if before.suffix == ".parquet":
        return frames_equal(pd.read_parquet(before), pd.read_parquet(after))
    if before.suffix == ".csv":
        return frames_equal(pd.read_csv(before), pd.read_csv(after))
    if before.suffix == ".arff":
        return before.read_text().splitlines()[1:] == after.read_text().splitlines()[1:]
    return before.read_bytes() == after.read_bytes()


def study_files(results: Path) -> list[Path]:
    patterns = ["matrices/*.parquet", "matrices/*.arff", "matrices/*.excluded.tsv", "learning/runs/*/*",
                "learning/stacking_base/*", "learning/summary.csv", "impact/best_models.json", "impact/*/*",
                "reports/ablation_population_bins.csv", "reports/stability.csv", "reports/invariance.csv",
                "report/summary.csv"]
    return sorted(p.relative_to(results) for pattern in patterns for p in results.glob(pattern))


def main(before_root: str, after_root: str) -> int:
    before, after = Path(before_root), Path(after_root)
    names = study_files(before)
    differing = [name for name in names if not (after / name).exists() or not same(before / name, after / name)]
    for name in differing:
        print(f"differs: {name}")
    print(f"{len(names) - len(differing)} of {len(names)} files the same apart from timings and provenance")
    return 1 if differing else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2]))

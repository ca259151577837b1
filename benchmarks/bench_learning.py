"""Benchmark: 10-fold CV of each of the twelve Chapter 5 models on a dissertation-sized matrix.

A synthetic matrix of 300 objects (50 classes x 6, like the dissertation's data set) with the
Fourier-Polynomial layout (203 attributes) or the Gaussian-Sinusoid-Polynomial one (263) and a
class-dependent signal. Each model is run with :func:`cloudsig.learning.model_selection.evaluation.run_model`
(one thread, as the workflow runs it) and its fit-on-all-data time, CV time and wall time are
printed; the projection at the end estimates the learning stage (24 runs + the 2 x 16 impact
runs of the best models) on ``--cores`` cores.

    .venv/bin/python benchmarks/bench_learning.py                 # both vectors, all models
    .venv/bin/python benchmarks/bench_learning.py --vector fourier --models tree mlp
    .venv/bin/python benchmarks/bench_learning.py --epochs 200    # cheaper MLP setting
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np
import pandas as pd

DESCRIPTORS = ("D1", "D2", "A1", "A2", "T1", "T2", "Ar1", "Ar2", "V1", "V2")
POLY = (
    "p00 p10 p01 p20 p11 p02 p30 p21 p12 p03 p40 p31 p22 p13 p04 p50 p41 p32 p23 p14 p05".split()
)
SIZES = ("very_small", "small", "medium", "large", "very_large")


def vector_columns(vector: str) -> list[str]:
    """Attribute columns of a feature vector (Section 4.4)."""
    cols = ["size_class", "symmetry"]
    if vector == "fourier":
        coefs = ["a0"] + [f"{ab}{i}" for i in range(1, 9) for ab in "ab"] + ["w"]
        cols += [f"{d}.fourier.{c}" for d in DESCRIPTORS for c in coefs]
    else:
        for d in DESCRIPTORS:
            model = "sin" if d in ("A1", "A2", "T1", "T2") else "gauss"
            cols += [f"{d}.{model}.{x}{i}" for i in range(1, 9) for x in "abc"]
    return cols + [f"poly.{p}" for p in POLY]


def synthetic_matrix(vector: str, n_classes: int = 50, per_class: int = 6, seed: int = 0,
                     signal: float = 0.6) -> pd.DataFrame:
    """Matrix with class centres N(0, signal^2) plus unit noise; size class from the class."""
    rng = np.random.default_rng(seed)
    columns = vector_columns(vector)
    numeric = [c for c in columns if c != "size_class"]
    y = np.repeat(np.arange(n_classes), per_class)
    centres = rng.normal(scale=signal, size=(n_classes, len(numeric)))
    df = pd.DataFrame(centres[y] + rng.normal(size=(len(y), len(numeric))), columns=numeric)
    df["size_class"] = [SIZES[c % len(SIZES)] for c in y]
    df = df[columns]
    df.insert(0, "split", "all")
    df.insert(0, "label", [f"class_{c:02d}" for c in y])
    df.insert(0, "object_id", [f"class_{c:02d}_{i:03d}" for i, c in enumerate(y)])
    return df


def one_run(args: tuple[str, str, dict, int, int]) -> dict[str, Any]:
    """Run one (vector, model) and return its timings."""
    from cloudsig.learning.model_selection.evaluation import run_model

    vector, model, hyper, folds, threads = args
    df = synthetic_matrix(vector)
    t0 = time.perf_counter()
    metrics, _ = run_model(
        df, model, hyper, {"protocol": "cv", "folds": folds, "repeats": 1, "seed": 1},
        n_threads=threads,
    )
    return {
        "vector": vector,
        "model": model,
        "accuracy": round(metrics["accuracy"], 4),
        "weighted_roc_auc": round(metrics["weighted_roc_auc"], 4),
        "build_time_s": round(metrics["build_time_s"], 2),
        "cv_time_s": round(metrics["cv_time_s"], 2),
        "wall_s": round(time.perf_counter() - t0, 2),
        "n_models": metrics.get("n_models"),
        "n_leaves": metrics.get("n_leaves"),
    }


def main() -> None:
    """Parse arguments, run the benchmark, print a table and a projection."""
    from cloudsig.learning.models import MODEL_NAMES

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vector", choices=["fourier", "gsp", "both"], default="both")
    parser.add_argument("--models", nargs="*", default=MODEL_NAMES)
    parser.add_argument("--folds", type=int, default=10)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=1, help="runs in parallel (processes)")
    parser.add_argument("--epochs", type=int, default=None, help="override MLP epochs")
    parser.add_argument("--batch-size", type=int, default=None, help="override MLP batch size")
    parser.add_argument("--cores", type=int, default=2, help="cores assumed by the projection")
    parser.add_argument("--json", default=None, help="write the rows to this JSON file")
    args = parser.parse_args()

    hyper: dict[str, dict[str, Any]] = {}
    if args.epochs is not None:
        hyper.setdefault("mlp", {})["epochs"] = args.epochs
    if args.batch_size is not None:
        hyper.setdefault("mlp", {})["batch_size"] = args.batch_size
    vectors = ["fourier", "gsp"] if args.vector == "both" else [args.vector]
    tasks = [(v, m, hyper, args.folds, args.threads) for v in vectors for m in args.models]
    t0 = time.perf_counter()
    if args.jobs > 1:
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            rows = list(pool.map(one_run, tasks))
    else:
        rows = []
        for task in tasks:
            rows.append(one_run(task))
            print(json.dumps(rows[-1]), flush=True)
    total = time.perf_counter() - t0
    frame = pd.DataFrame(rows)
    machine = platform.processor() or platform.machine()
    print(f"\nmachine: {machine}, python {platform.python_version()}")
    print(f"overrides: {hyper or 'none'}; folds {args.folds}; threads {args.threads}")
    print(frame.to_string(index=False))
    print(f"\nwall time of this benchmark: {total:.1f} s with {args.jobs} job(s)")
    serial = float(frame["wall_s"].sum())
    per_vector_impact = 0.0
    for v in vectors:
        sub = frame[frame["vector"] == v].sort_values("accuracy", ascending=False)
        if len(sub):
            # 8 subtraction + 8 singleton runs of the best model, on fewer columns (<= full cost)
            per_vector_impact += 16 * float(sub.iloc[0]["wall_s"])
    print(
        f"serial sum of runs: {serial:.1f} s; + impact (16 runs of each best model, upper "
        f"bound): {per_vector_impact:.1f} s; projected on {args.cores} cores: "
        f"{(serial + per_vector_impact) / args.cores:.1f} s (perfect packing; the longest run "
        f"{frame['wall_s'].max():.1f} s bounds it from below)"
    )
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump({"rows": rows, "overrides": hyper, "total_s": total}, handle, indent=1)


if __name__ == "__main__":
    main()

"""Benchmark: what repeated cross-validation (``configs/rigorous.yaml``, 10 x 10-fold) costs per
model family, on a run's own feature matrices.

Each model (one of each family: ``tree``, ``mlp``, ``forest``, ``bagging_tree``,
``boosting_tree``, and ``stacking_tree`` with its base layer computed by
:func:`cloudsig.learning.model_selection.evaluation.compute_base_layers`, as rule ``stacking_base_layer`` does)
is run with :func:`cloudsig.learning.model_selection.evaluation.run_model` at each ``--repeats`` value, with the
hyperparameters of ``--config`` (one thread, as the workflow runs it). A run fits once on all
objects and then ``k x r`` times, once per fold, so its cost is ``a + b r``: the table gives the
wall and CPU seconds measured, and for ``r = 10`` either the measured time or the line through
the two smallest repeats measured, ``t(1) + 9 (t(2) - t(1))``, marked ``extrapolated``. CPU
seconds are this process's own (``time.process_time``): on a shared machine they move much
less with the load than the wall time, which is printed with the load average before and after
each run.

    .venv/bin/python benchmarks/bench_repeats.py results/matrices/fourier_polynomial.parquet
    .venv/bin/python benchmarks/bench_repeats.py M.parquet --models tree forest --repeats 1 2 10
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

#: One model of each family of Chapter 5 (the study's 12 models are these bases and ensembles).
MODELS = ("tree", "mlp", "forest", "bagging_tree", "boosting_tree", "stacking_tree")


def _timed(function: Any, *args: Any, **kwargs: Any) -> tuple[Any, float, float]:
    """``function(*args, **kwargs)`` with the wall and CPU seconds it took."""
    wall, cpu = time.perf_counter(), time.process_time()
    result = function(*args, **kwargs)
    return result, time.perf_counter() - wall, time.process_time() - cpu


def measure(frame: pd.DataFrame, model: str, hyperparameters: dict[str, Any], folds: int, repeats: int,
            seed: int) -> dict[str, Any]:
    """One model's run at ``repeats`` x ``folds``-fold CV: seconds (stacking: its base layer
    and its meta classifier apart), the accuracy with its SE, and the load around it."""
    from cloudsig.learning.model_selection.evaluation import compute_base_layers, run_model

    evaluation = {"protocol": "cv", "folds": folds, "repeats": repeats, "seed": seed}
    load_before = os.getloadavg()[0]
    layer_wall = layer_cpu = 0.0
    layers = None
    if model.startswith("stacking_"):
        layers, layer_wall, layer_cpu = _timed(compute_base_layers, frame, hyperparameters, evaluation)
    (metrics, _), wall, cpu = _timed(run_model, frame, model, hyperparameters, evaluation, base_layers=layers)
    return {"model": model, "repeats": repeats, "fits": 1 + folds * repeats,
            "wall_s": layer_wall + wall, "cpu_s": layer_cpu + cpu, "base_layer_wall_s": layer_wall or None,
            "accuracy": metrics["accuracy"], "accuracy_se": metrics["accuracy_se"],
            "load_before": load_before, "load_after": os.getloadavg()[0]}


def at_ten(rows: list[dict[str, Any]], column: str) -> tuple[float, str]:
    """A model's seconds at 10 repeats: measured, or the line through its two smallest repeats."""
    by_repeats = {row["repeats"]: row[column] for row in rows}
    if 10 in by_repeats:
        return by_repeats[10], "measured"
    r1, r2 = sorted(by_repeats)[:2]
    slope = (by_repeats[r2] - by_repeats[r1]) / (r2 - r1)
    return by_repeats[r1] + (10 - r1) * slope, f"extrapolated from r = {r1}, {r2}"


def main(argv: list[str] | None = None) -> pd.DataFrame:
    """Measure every model at every repeats value on every matrix and print the table."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("matrices", nargs="+", help="feature-matrix Parquet files (a run's results/matrices/)")
    parser.add_argument("--models", nargs="+", default=list(MODELS))
    parser.add_argument("--repeats", nargs="+", type=int, default=[1, 2],
                        help="repeats measured (at least two values unless 10 is one of them)")
    parser.add_argument("--folds", type=int, default=10)
    parser.add_argument("--config", default="config.yaml", help="the configuration whose hyperparameters are used")
    parser.add_argument("--seed", type=int, default=None, help="fold seed (default: the configuration's seed)")
    args = parser.parse_args(argv)
    config = yaml.safe_load(Path(args.config).read_text(encoding="utf-8"))
    hyperparameters = config["learning"]["hyperparameters"]
    seed = int(config["seed"] if args.seed is None else args.seed)
    repeats = sorted(set(args.repeats))
    if len(repeats) < 2 and 10 not in repeats:
        parser.error("give two repeats values (the line through them reaches r = 10) or include 10")
    print(f"load average at the start: {' '.join(f'{v:.2f}' for v in os.getloadavg())} "
          f"({os.cpu_count()} CPUs)", flush=True)
    rows = []
    for path in args.matrices:
        frame = pd.read_parquet(path)
        for model in args.models:
            measured = []
            for r in repeats:
                row = {"matrix": Path(path).stem, "n_objects": len(frame),
                       **measure(frame, model, hyperparameters, args.folds, r, seed)}
                measured.append(row)
                print({k: round(v, 3) if isinstance(v, float) else v for k, v in row.items()}, flush=True)
            wall10, how = at_ten(measured, "wall_s")
            cpu10, _ = at_ten(measured, "cpu_s")
            for row in measured:
                row.update({"wall_s_at_10": wall10, "cpu_s_at_10": cpu10, "at_10": how,
                            "cpu_ratio_10_to_1": cpu10 / measured[0]["cpu_s"] if repeats[0] == 1 else None})
            rows += measured
    table = pd.DataFrame(rows)
    print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    print(f"load average at the end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    return table


if __name__ == "__main__":
    main()

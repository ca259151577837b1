"""The driver of ``cloudsig bench features|all``: runs the benchmarks, prints and saves the tables.
The caller (the CLI) passes the feature parameters, the output folder and the results folder."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from cloudsig.bench.common import (
    POPULATION_POINTS,
    TARGET_PEAK_MB_1M,
    TARGET_SECONDS_1M,
    loglog_slope,
    machine,
)
from cloudsig.bench.features import bench_objects, bench_population, bench_scaling
from cloudsig.bench.plots import plot_objects, plot_scaling
from cloudsig.bench.workflow import latest_snakemake_log, null_job_seconds, workflow_summary
from cloudsig.bench.writers import _save, write_workflow_summary


def run_benchmarks(what: str, output: str | Path, *, feature_params: Mapping[str, Any],
                   results: str | Path | None = None) -> int:
    """Run ``features`` (per object) or ``all`` (plus scaling, population and — when
    ``results`` is given and ``<results>/benchmarks/rules`` exists — the workflow summary of the
    run whose working directory holds ``results``); print and save the tables in ``output``.
    ``feature_params``: :func:`cloudsig.features.extraction.feature_params` of a configuration."""
    import pandas as pd

    out = Path(output)
    out.mkdir(parents=True, exist_ok=True)
    summary: dict[str, Any] = {"machine": machine()}
    objects = pd.DataFrame(bench_objects(feature_params=feature_params))
    _save(objects, out / "features_per_object.csv")
    plot_objects(objects, out / "features_per_object.png")
    step_columns = [c for c in objects.columns if c not in ("object", "n_points", "total_s")]
    per_step = objects[step_columns].mean().sort_values(ascending=False)
    print(f"feature extraction, {int(objects['n_points'].iloc[0])} points per object")
    print(f"  mean {objects['total_s'].mean():.3f} s per object, max {objects['total_s'].max():.3f} s")
    print("  slowest steps (mean s):")
    for step, seconds in per_step.head(12).items():
        print(f"    {step:24s} {seconds:.4f}")
    summary.update(mean_s_per_object=float(objects["total_s"].mean()),
                   max_s_per_object=float(objects["total_s"].max()))
    if what == "all":
        print("against the number of points (fresh process per size):")
        rows, steps = bench_scaling(feature_params=feature_params)
        scaling = pd.DataFrame(rows)
        _save(scaling, out / "features_scaling.csv")
        _save(pd.DataFrame(steps), out / "features_scaling_steps.csv")
        plot_scaling(rows, steps, "n_points", out / "features_scaling.png",
                     "features of one object vs. number of points", targets=True)
        big = scaling.sort_values("n_points").iloc[-1]
        top = scaling[scaling["n_points"] >= scaling["n_points"].max() / 10]
        summary["scaling"] = scaling[["n_points", "total_s", "total_cpu_s", "peak_rss_mb"]].to_dict(orient="records")
        summary["scaling_largest"] = {
            "n_points": int(big["n_points"]), "total_s": float(big["total_s"]),
            "peak_rss_mb": float(big["peak_rss_mb"]),
            "meets_time_target": bool(big["total_s"] <= TARGET_SECONDS_1M),
            "meets_memory_target": bool(big["peak_rss_mb"] <= TARGET_PEAK_MB_1M),
            "slope_top_decade": loglog_slope(top["n_points"], top["total_s"]),
        }
        print(scaling[["n_points", "total_s", "total_cpu_s", "peak_rss_mb", "extra_mb"]].to_string(index=False))

        print(f"against the sampling population ({POPULATION_POINTS} points, fresh process each):")
        rows, steps = bench_population(feature_params=feature_params)
        population = pd.DataFrame(rows)
        _save(population, out / "features_population.csv")
        _save(pd.DataFrame(steps), out / "features_population_steps.csv")
        plot_scaling(rows, steps, "population", out / "features_population.png",
                     f"features of one object vs. sampling population ({POPULATION_POINTS} points)",
                     targets=False)
        top = population[population["population"] >= population["population"].max() / 100]
        summary["population"] = population[["population", "total_s", "distributions_s", "peak_rss_mb"]].to_dict(
            orient="records")
        summary["population_slope_distributions"] = loglog_slope(top["population"], top["distributions_s"])
        summary["population_slope_total"] = loglog_slope(top["population"], top["total_s"])
        print(population[["population", "total_s", "distributions_s", "fits_s", "peak_rss_mb"]].to_string(index=False))

        results = Path(results) if results is not None else None
        if results is not None and (results / "benchmarks" / "rules").is_dir():
            log = latest_snakemake_log(results.parent)
            null_job = null_job_seconds()
            result = workflow_summary(results, log=log, cores=2, null_job=null_job)
            print(f"the workflow ({results / 'benchmarks' / 'rules'}):")
            print(write_workflow_summary(result, out))
            summary["workflow"] = result["summary"]
    summary["load_average_end"] = machine()["load_average"]
    (out / "features_summary.json").write_text(json.dumps(summary, indent=1, default=float), encoding="utf-8")
    return 0

"""Benchmarks of the feature stage (``cloudsig bench features``): time per object and step.

Measured in a fresh process on generated objects at the default settings, and — for the
scaling study — against the number of points. Results go to ``results/benchmarks/`` as CSV
and a figure; nothing here is a test.
"""

from __future__ import annotations

import json
import resource
import time
from pathlib import Path
from typing import Any

import numpy as np

DEFAULT_CLASSES = ("boot", "chair", "clip", "glass_bottle", "truck", "wine_glass", "car", "mug")


def default_feature_params() -> dict[str, Any]:
    """The feature parameters of the repository's ``config.yaml``."""
    import yaml

    config_path = Path(__file__).resolve().parents[2] / "config.yaml"
    config = yaml.safe_load(config_path.read_text(encoding="utf-8"))
    return {k: config[k] for k in ("normalization", "size_classes", "descriptors", "fits", "symmetry")}


def _steps(features: dict[str, Any]) -> dict[str, float]:
    steps = dict(features["timings_s"])
    for name, entry in features["descriptors"].items():
        for step, seconds in entry["timings_s"].items():
            steps[f"{name}.{step}"] = seconds
    return steps


def bench_objects(n_points: int = 10_000, classes: tuple[str, ...] = DEFAULT_CLASSES) -> list[dict[str, Any]]:
    """Per-object, per-step timings of :func:`cloudsig.features.extract_features`."""
    from cloudsig.features import extract_features
    from cloudsig.generator import generate_object, object_seed
    from cloudsig.sampling import sample_surface

    params = default_feature_params()
    rows = []
    for class_name in classes:
        seed = object_seed(0, f"{class_name}_bench")
        points = sample_surface(generate_object(class_name, seed), n_points, np.random.default_rng(seed))
        start = time.perf_counter()
        features = extract_features(points, params, seed)
        total = time.perf_counter() - start
        rows.append({"object": class_name, "n_points": n_points, "total_s": total, **_steps(features)})
    return rows


def bench_scaling(sizes: tuple[int, ...] = (1_000, 3_000, 10_000, 30_000, 100_000, 300_000, 1_000_000)) -> list[dict[str, Any]]:
    """Time and peak memory of one object's features against the number of points."""
    from cloudsig.features import extract_features
    from cloudsig.generator import generate_object
    from cloudsig.sampling import sample_surface

    params = default_feature_params()
    mesh = generate_object("chair", 1)
    rows = []
    for n in sizes:
        points = sample_surface(mesh, n, np.random.default_rng(n))
        start = time.perf_counter()
        features = extract_features(points, params, 1)
        total = time.perf_counter() - start
        peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        rows.append({"n_points": n, "total_s": total, "peak_rss_mb": peak_mb, **_steps(features)})
    return rows


def run_benchmarks(what: str, output: str | Path) -> int:
    """Run ``features`` (per object) or ``all`` (plus scaling); print and save the tables."""
    import pandas as pd

    out = Path(output)
    out.mkdir(parents=True, exist_ok=True)
    objects = pd.DataFrame(bench_objects())
    objects.to_csv(out / "features_per_object.csv", index=False, float_format="%.5f")
    step_columns = [c for c in objects.columns if c not in ("object", "n_points", "total_s")]
    per_step = objects[step_columns].mean().sort_values(ascending=False)
    print(f"feature extraction, {int(objects['n_points'].iloc[0])} points per object")
    print(f"  mean {objects['total_s'].mean():.3f} s per object, max {objects['total_s'].max():.3f} s")
    print("  slowest steps (mean s):")
    for step, seconds in per_step.head(12).items():
        print(f"    {step:24s} {seconds:.4f}")
    summary = {"mean_s_per_object": float(objects["total_s"].mean()), "max_s_per_object": float(objects["total_s"].max())}
    if what == "all":
        scaling = pd.DataFrame(bench_scaling())
        scaling.to_csv(out / "features_scaling.csv", index=False, float_format="%.5f")
        print(scaling[["n_points", "total_s", "peak_rss_mb"]].to_string(index=False))
        summary["scaling"] = scaling[["n_points", "total_s", "peak_rss_mb"]].to_dict(orient="records")
    (out / "features_summary.json").write_text(json.dumps(summary, indent=1), encoding="utf-8")
    return 0

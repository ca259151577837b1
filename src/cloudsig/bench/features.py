"""Feature-extraction benchmarks: per object, and one object against the number of points and
against the sampling population, each size measured in a fresh process (:func:`measure_in_subprocess`,
the child is ``python -m cloudsig.bench measure``).

Every function takes the feature parameters (``feature_params`` / ``params``:
:func:`cloudsig.features.extraction.feature_params` of a configuration); nothing here reads a
configuration file.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from cloudsig.bench.common import (
    DEFAULT_CLASSES,
    POPULATION_POINTS,
    POPULATIONS,
    SCALING_SIZES,
    _Peak,
    _status_mb,
    _steps,
    step_groups,
)

# ----------------------------------------------------------------------------- per object


def bench_objects(n_points: int = 10_000, classes: tuple[str, ...] = DEFAULT_CLASSES, *,
                  feature_params: Mapping[str, Any]) -> list[dict[str, Any]]:
    """Per-object, per-step timings of :func:`cloudsig.features.extraction.extract_features`
    at ``feature_params`` (:func:`cloudsig.features.extraction.feature_params` of a configuration)."""
    from threadpoolctl import threadpool_limits

    from cloudsig.data.generator import generate_object, object_seed
    from cloudsig.data.sampling import sample_surface
    from cloudsig.features.extraction import extract_features

    params = feature_params
    rows = []
    for class_name in classes:
        seed = object_seed(0, f"{class_name}_bench")
        points = sample_surface(generate_object(class_name, seed), n_points, np.random.default_rng(seed))
        with threadpool_limits(1):  # one BLAS thread, as in a per-object job (threads: 1)
            start = time.perf_counter()
            features = extract_features(points, params, seed)
            total = time.perf_counter() - start
        rows.append({"object": class_name, "n_points": n_points, "total_s": total, **_steps(features)})
    return rows


# ----------------------------------------------------------------------------- one measurement, in a child


def measure_features(
    points: np.ndarray,
    params: Mapping[str, Any],
    seed: int = 1,
    total: bool = True,
    steps: bool = True,
) -> dict[str, Any]:
    """Time and peak memory of one object's features: the whole extraction and every step.

    ``total`` runs :func:`cloudsig.features.extraction.extract_features` once (time, CPU time, peak RSS);
    ``steps`` then runs its steps one by one (normalization, each descriptor's distribution and
    fits, the Poly(5,5) surface, the symmetry), each with its own peak. Meant to run in a fresh
    process (:func:`measure_in_subprocess`) so peaks of different sizes do not mix.
    """
    from cloudsig.features.extraction import CURVE_MODELS, compute_descriptor, extract_features, fit_style, stored_digits
    from cloudsig.features.fitting import fit_poly_surface
    from cloudsig.features.geometry import bbox_volume_cm3, bounding_box, normalize, size_class
    from cloudsig.features.symmetry import degree_of_symmetry

    out: dict[str, Any] = {"n_points": int(len(points)), "baseline_rss_mb": _status_mb("VmRSS")}
    rates = {d: float(p["sampling_rate"]) for d, p in params["descriptors"].items()}
    out["population"] = int(max(1, round(next(iter(rates.values())) * len(points))))
    if total:
        with _Peak() as peak:
            features = extract_features(points, params, seed)
        out.update(total_s=peak.wall_s, total_cpu_s=peak.cpu_s, peak_rss_mb=peak.peak_mb, extra_mb=peak.extra_mb)
        out.update({f"{k}_s": v for k, v in step_groups(_steps(features)).items()})
    if steps:
        norm = params["normalization"]
        rows: list[dict[str, Any]] = []
        with _Peak() as peak:
            bbox = bounding_box(points)
            size_class(bbox_volume_cm3(bbox), tuple(params["size_classes"]["thresholds_cm3"]))
            normalized = normalize(points, cube_side=float(norm["cube_side"]), align=str(norm["align"]))
        rows.append({"step": "normalization", "wall_s": peak.wall_s, "cpu_s": peak.cpu_s,
                     "peak_rss_mb": peak.peak_mb, "extra_mb": peak.extra_mb})
        for name, dparams in params["descriptors"].items():
            with _Peak() as peak:
                entry = compute_descriptor(normalized, name, dparams, int(params["fits"]["order"]),
                                           float(norm["cube_side"]), seed, style=fit_style(params),
                                           digits=stored_digits(params))
            timings = entry["timings_s"]
            rows.append({"step": f"{name}.distribution", "wall_s": timings["distribution"],
                         "population": entry["population"], "peak_rss_mb": peak.peak_mb,
                         "extra_mb": peak.extra_mb})
            for model in CURVE_MODELS[name]:
                rows.append({"step": f"{name}.fit_{model}", "wall_s": timings[f"fit_{model}"]})
        with _Peak() as peak:
            fit_poly_surface(normalized, degree=int(params["fits"]["poly_degree"]))
        rows.append({"step": "poly_surface", "wall_s": peak.wall_s, "cpu_s": peak.cpu_s,
                     "peak_rss_mb": peak.peak_mb, "extra_mb": peak.extra_mb})
        sym = params["symmetry"]
        with _Peak() as peak:
            degree_of_symmetry(normalized, sphere_fraction=float(sym["sphere_fraction"]),
                               rotation_deg=float(sym["rotation_deg"]), n_rotations=int(sym["n_rotations"]))
        rows.append({"step": "symmetry", "wall_s": peak.wall_s, "cpu_s": peak.cpu_s,
                     "peak_rss_mb": peak.peak_mb, "extra_mb": peak.extra_mb})
        out["steps"] = rows
        if not total:
            groups = step_groups({r["step"]: r["wall_s"] for r in rows})
            out.update({f"{k}_s": v for k, v in groups.items()})
            out["total_s"] = sum(groups.values())
            out["peak_rss_mb"] = max(r.get("peak_rss_mb", 0.0) for r in rows)
    out["process_peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return out


def _child(argv: Sequence[str]) -> int:
    """``python -m cloudsig.bench measure CLOUD.npy RATE MODE PARAMS.json``: one measurement,
    JSON on stdout (feature parameters from PARAMS.json)."""
    started = time.perf_counter()
    cloud, rate, mode = argv[0], float(argv[1]), argv[2]
    points = np.load(cloud)
    params = json.loads(Path(argv[3]).read_text(encoding="utf-8"))
    for entry in params["descriptors"].values():
        entry["sampling_rate"] = rate
    import cloudsig.features.extraction  # noqa: F401  (import cost counted in start-up, not in the steps)

    startup = time.perf_counter() - started
    result = measure_features(points, params, total=mode in ("total", "both"), steps=mode in ("steps", "both"))
    result["startup_s"] = startup
    result["sampling_rate"] = rate
    print(json.dumps(result))
    return 0


def measure_in_subprocess(points: np.ndarray, sampling_rate: float = 0.5, mode: str = "both",
                          timeout: float = 1800.0, extra_env: Mapping[str, str] | None = None, *,
                          params: Mapping[str, Any]) -> dict[str, Any]:
    """:func:`measure_features` in a fresh Python process (its own peak memory), at the feature
    parameters ``params`` (the child's descriptors get ``sampling_rate``).

    ``extra_env`` is added to the child's environment (e.g. ``PYTHONPATH`` of another copy of
    the package, for before/after comparisons: ``benchmarks/bench_features_ab.py``).
    """
    with tempfile.TemporaryDirectory(prefix="cloudsig-bench-") as tmp:
        path = Path(tmp) / "cloud.npy"
        np.save(path, np.ascontiguousarray(points, dtype=np.float64))
        params_path = Path(tmp) / "params.json"
        params_path.write_text(json.dumps(dict(params)), encoding="utf-8")
        # one thread, as a per-object job (`threads: 1`: Snakemake sets these for the job)
        blas = {k: "1" for k in ("OMP_NUM_THREADS", "GOTO_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                                 "MKL_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")}
        env = {**os.environ, **blas, "PYTHONHASHSEED": "0", **(extra_env or {})}
        started = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-m", "cloudsig.bench", "measure", str(path), repr(float(sampling_rate)), mode,
             str(params_path)],
            capture_output=True, text=True, timeout=timeout, env=env, check=False,
        )
        elapsed = time.perf_counter() - started
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise RuntimeError(f"benchmark child failed ({proc.returncode}):\n{proc.stderr[-3000:]}")
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    result["process_wall_s"] = elapsed
    result["children_maxrss_mb"] = usage.ru_maxrss / 1024.0
    return result


def _bench_cloud(n_points: int, class_name: str = "chair", instance: int = 1) -> np.ndarray:
    from cloudsig.data.generator import generate_object
    from cloudsig.data.sampling import sample_surface

    return sample_surface(generate_object(class_name, instance), n_points, np.random.default_rng(n_points))


def bench_scaling(sizes: Iterable[int] = SCALING_SIZES, mode: str = "both",
                  verbose: bool = True, *,
                  feature_params: Mapping[str, Any]) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Time and peak memory of one object's features (at ``feature_params``) against the number of points.

    Returns ``(rows, step_rows)``: one row per size (total, step groups, peaks) and one per
    (size, step). Each size runs in a fresh subprocess.
    """
    rows, step_rows = [], []
    for n in sizes:
        result = measure_in_subprocess(_bench_cloud(int(n)), 0.5, mode, params=feature_params)
        for step in result.pop("steps", []):
            step_rows.append({"n_points": int(n), **step})
        rows.append(result)
        if verbose:
            print(f"  {int(n):>9d} points: {result['total_s']:7.3f} s, peak {result['peak_rss_mb']:7.1f} MB",
                  flush=True)
    return rows, step_rows


def bench_population(populations: Iterable[int] = POPULATIONS, n_points: int = POPULATION_POINTS,
                     verbose: bool = True, *,
                     feature_params: Mapping[str, Any]) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Time and peak memory of one object's features (at ``feature_params``) against the sampling population.

    The cloud is fixed (``n_points``); every descriptor's sampling rate is set to
    ``population / n_points``. Steps only (the whole extraction is their sum).
    """
    points = _bench_cloud(int(n_points))
    rows, step_rows = [], []
    for population in populations:
        result = measure_in_subprocess(points, population / n_points, "steps", params=feature_params)
        for step in result.pop("steps", []):
            step_rows.append({"population": int(population), **step})
        result["population"] = int(population)
        rows.append(result)
        if verbose:
            print(f"  population {int(population):>9d}: {result['total_s']:7.3f} s "
                  f"(distributions {result['distributions_s']:.3f} s), peak {result['peak_rss_mb']:7.1f} MB",
                  flush=True)
    return rows, step_rows

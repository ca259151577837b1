"""Benchmarks (``cloudsig bench features|all``, ``make bench``): what the study costs and how it scales.

* **per object** — feature extraction of generated objects at the default settings, per step;
* **against the number of points** — one object at 1 000 → 1 000 000 points (log-spaced), each
  size in a fresh subprocess so its peak memory (``VmHWM`` / ``ru_maxrss``) is that size's own;
  time and peak memory of the whole extraction and of every step;
* **against the sampling population** — the same at a fixed cloud, the population (sampling
  rate x points) from 1 000 to 3 000 000;
* **the workflow** — wall time, CPU time and peak memory per stage of a finished
  ``snakemake`` run (``results/benchmarks/rules/**.tsv``) and the share of the run's core time
  that is computing rather than job start-up and scheduling (:func:`workflow_summary`,
  also ``tools/bench-workflow.py``).

Results go to ``results/benchmarks/`` as CSV/JSON and one figure per benchmark; nothing here is a
test. Timings on a shared machine are only as good as its load: every table records the load
average next to the numbers.
"""

from __future__ import annotations

import json
import math
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable, Mapping, Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

import numpy as np

DEFAULT_CLASSES = ("boot", "chair", "clip", "glass_bottle", "truck", "wine_glass", "car", "mug")

#: Cloud sizes of the scaling benchmark: 1 000 → 1 000 000 points, log-spaced.
SCALING_SIZES: tuple[int, ...] = (1_000, 3_000, 10_000, 30_000, 100_000, 300_000, 1_000_000)
#: Sampling populations of the population benchmark (at :data:`POPULATION_POINTS` points).
POPULATIONS: tuple[int, ...] = (1_000, 3_000, 10_000, 30_000, 100_000, 300_000, 1_000_000, 3_000_000)
POPULATION_POINTS = 100_000

#: Targets of issue 6 (docs/performance.md).
TARGET_SECONDS_1M = 10.0
TARGET_PEAK_MB_1M = 2048.0
TARGET_COMPUTE_SHARE = 0.80

#: Step groups of the per-step tables and figures.
STEP_GROUPS = ("normalization", "distributions", "fits", "poly_surface", "symmetry")


# ----------------------------------------------------------------------------- helpers


def default_feature_params() -> dict[str, Any]:
    """The feature parameters of the repository's ``config.yaml``."""
    import yaml

    config_path = Path(__file__).resolve().parents[3] / "config.yaml"
    config = yaml.safe_load(config_path.read_text(encoding="utf-8"))
    from cloudsig.features.extraction import feature_params

    return feature_params(config)


def machine() -> dict[str, Any]:
    """Where a benchmark ran: host, CPU model, cores, memory, load average, date."""
    cpu = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem_mb = None
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                mem_mb = int(line.split()[1]) // 1024
    except OSError:
        pass
    return {
        "host": os.uname().nodename,
        "cpu": cpu,
        "cores": os.cpu_count(),
        "memory_mb": mem_mb,
        "load_average": [round(x, 2) for x in os.getloadavg()],
        "date": datetime.now().astimezone().isoformat(timespec="seconds"),
        "python": sys.version.split()[0],
        "numpy": np.__version__,
    }


def _steps(features: Mapping[str, Any]) -> dict[str, float]:
    steps = dict(features["timings_s"])
    for name, entry in features["descriptors"].items():
        for step, seconds in entry["timings_s"].items():
            steps[f"{name}.{step}"] = seconds
    return steps


def step_groups(steps: Mapping[str, float]) -> dict[str, float]:
    """Sum per-step timings into :data:`STEP_GROUPS` (all distributions, all curve fits, ...)."""
    out = dict.fromkeys(STEP_GROUPS, 0.0)
    for name, seconds in steps.items():
        if name.endswith(".distribution"):
            out["distributions"] += seconds
        elif ".fit_" in name:
            out["fits"] += seconds
        elif name in out:
            out[name] += seconds
    return out


def _status_mb(field: str) -> float | None:
    """A ``/proc/self/status`` memory field (VmRSS, VmHWM) in MB."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return None


class _Peak:
    """Peak resident memory of a code block: resets the kernel's high-water mark first.

    Linux: ``echo 5 > /proc/self/clear_refs`` resets ``VmHWM``, so the peak is that block's own.
    Elsewhere it falls back to ``ru_maxrss`` (the process peak so far).
    """

    def __enter__(self) -> "_Peak":
        try:
            Path("/proc/self/clear_refs").write_text("5")
            self.resettable = True
        except OSError:
            self.resettable = False
        self.start_rss_mb = _status_mb("VmRSS") or 0.0
        self.t0 = time.perf_counter()
        self.c0 = time.process_time()
        return self

    def __exit__(self, *exc: object) -> None:
        self.wall_s = time.perf_counter() - self.t0
        self.cpu_s = time.process_time() - self.c0
        hwm = _status_mb("VmHWM") if self.resettable else None
        self.peak_mb = hwm if hwm is not None else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        self.extra_mb = max(0.0, self.peak_mb - self.start_rss_mb)


def loglog_slope(x: Sequence[float], y: Sequence[float]) -> float:
    """Least-squares slope of log(y) on log(x) (1 = linear growth)."""
    lx, ly = np.log(np.asarray(x, float)), np.log(np.maximum(np.asarray(y, float), 1e-12))
    return float(np.polyfit(lx, ly, 1)[0])


# ----------------------------------------------------------------------------- per object


def bench_objects(n_points: int = 10_000, classes: tuple[str, ...] = DEFAULT_CLASSES) -> list[dict[str, Any]]:
    """Per-object, per-step timings of :func:`cloudsig.features.extraction.extract_features`."""
    from cloudsig.features.extraction import extract_features
    from cloudsig.data.generator import generate_object, object_seed
    from cloudsig.data.sampling import sample_surface

    from threadpoolctl import threadpool_limits

    params = default_feature_params()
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
    from cloudsig.features.extraction import CURVE_MODELS, compute_descriptor, extract_features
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
                                           float(norm["cube_side"]), seed)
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
    """``python -m cloudsig.bench measure CLOUD.npy RATE MODE [PARAMS.json]``: one measurement,
    JSON on stdout (feature parameters from PARAMS.json, default: config.yaml's)."""
    started = time.perf_counter()
    cloud, rate, mode = argv[0], float(argv[1]), argv[2]
    points = np.load(cloud)
    params = json.loads(Path(argv[3]).read_text(encoding="utf-8")) if len(argv) > 3 else default_feature_params()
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
                          timeout: float = 1800.0, extra_env: Mapping[str, str] | None = None,
                          params: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """:func:`measure_features` in a fresh Python process (its own peak memory).

    ``extra_env`` is added to the child's environment (e.g. ``PYTHONPATH`` of another copy of
    the package, for before/after comparisons: ``benchmarks/bench_features_ab.py``).
    """
    with tempfile.TemporaryDirectory(prefix="cloudsig-bench-") as tmp:
        path = Path(tmp) / "cloud.npy"
        np.save(path, np.ascontiguousarray(points, dtype=np.float64))
        params_path = Path(tmp) / "params.json"
        params_path.write_text(json.dumps(dict(params) if params is not None else default_feature_params()),
                               encoding="utf-8")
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
                  verbose: bool = True) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Time and peak memory of one object's features against the number of points.

    Returns ``(rows, step_rows)``: one row per size (total, step groups, peaks) and one per
    (size, step). Each size runs in a fresh subprocess.
    """
    rows, step_rows = [], []
    for n in sizes:
        result = measure_in_subprocess(_bench_cloud(int(n)), 0.5, mode)
        for step in result.pop("steps", []):
            step_rows.append({"n_points": int(n), **step})
        rows.append(result)
        if verbose:
            print(f"  {int(n):>9d} points: {result['total_s']:7.3f} s, peak {result['peak_rss_mb']:7.1f} MB",
                  flush=True)
    return rows, step_rows


def bench_population(populations: Iterable[int] = POPULATIONS, n_points: int = POPULATION_POINTS,
                     verbose: bool = True) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Time and peak memory of one object's features against the sampling population.

    The cloud is fixed (``n_points``); every descriptor's sampling rate is set to
    ``population / n_points``. Steps only (the whole extraction is their sum).
    """
    points = _bench_cloud(int(n_points))
    rows, step_rows = [], []
    for population in populations:
        result = measure_in_subprocess(points, population / n_points, "steps")
        for step in result.pop("steps", []):
            step_rows.append({"population": int(population), **step})
        result["population"] = int(population)
        rows.append(result)
        if verbose:
            print(f"  population {int(population):>9d}: {result['total_s']:7.3f} s "
                  f"(distributions {result['distributions_s']:.3f} s), peak {result['peak_rss_mb']:7.1f} MB",
                  flush=True)
    return rows, step_rows


# ----------------------------------------------------------------------------- the workflow

_STAMP = re.compile(r"^\[(\w{3} \w{3} +\d+ \d\d:\d\d:\d\d \d{4})\]$")
_RULE = re.compile(r"^(?:local)?(?:rule|checkpoint) (\w+):$")
_JOBID = re.compile(r"^\s+jobid: (\d+)$")
_FINISHED = re.compile(r"^Finished jobid: (\d+) \(Rule: (\w+)\)")
_FINISHED_OLD = re.compile(r"^Finished job (\d+)\.$")


def parse_snakemake_log(path: str | Path) -> dict[str, Any]:
    """Job start/finish times (1 s resolution) from a Snakemake log (``.snakemake/log/*.log``)."""
    stamp: datetime | None = None
    first: datetime | None = None
    last: datetime | None = None
    pending_rule: str | None = None
    jobs: dict[int, dict[str, Any]] = {}
    for line in Path(path).read_text(encoding="utf-8", errors="replace").splitlines():
        m = _STAMP.match(line)
        if m:
            stamp = datetime.strptime(m.group(1), "%a %b %d %H:%M:%S %Y")
            first = first or stamp
            last = stamp
            continue
        m = _RULE.match(line)
        if m:
            pending_rule = m.group(1)
            continue
        m = _JOBID.match(line)
        if m and pending_rule is not None and stamp is not None:
            jobs.setdefault(int(m.group(1)), {"rule": pending_rule, "start": stamp})
            pending_rule = None
            continue
        m = _FINISHED.match(line) or _FINISHED_OLD.match(line)
        if m and stamp is not None:
            job = jobs.setdefault(int(m.group(1)), {"rule": m.groupdict().get("rule") or "?", "start": stamp})
            job["end"] = stamp
    done = {k: v for k, v in jobs.items() if "end" in v}
    elapsed = (last - first).total_seconds() if first and last else None
    return {
        "elapsed_s": elapsed,
        "jobs": done,
        "job_seconds": sum((v["end"] - v["start"]).total_seconds() for v in done.values()),
    }


def _rule_of(tsv: Path, root: Path) -> str:
    rel = tsv.relative_to(root)
    return rel.parts[0] if len(rel.parts) > 1 else rel.stem


def read_rule_benchmarks(results: str | Path) -> list[dict[str, Any]]:
    """One row per benchmark file under ``results/benchmarks/rules``: rule, job, s, cpu_time, max_rss."""
    import pandas as pd

    root = Path(results) / "benchmarks" / "rules"
    rows = []
    for tsv in sorted(root.rglob("*.tsv")):
        try:
            frame = pd.read_csv(tsv, sep="\t", na_values=["NA", "-"])
        except (OSError, ValueError):
            continue
        if frame.empty:
            continue
        row = frame.mean(numeric_only=True)
        rows.append({
            "rule": _rule_of(tsv, root),
            "job": str(tsv.relative_to(root).with_suffix("")),
            "wall_s": float(row.get("s", np.nan)),
            "cpu_s": float(row.get("cpu_time", np.nan)),
            "max_rss_mb": float(row.get("max_rss", np.nan)),
            "mean_load": float(row.get("mean_load", np.nan)),
            "mtime": tsv.stat().st_mtime,
        })
    return rows


def recorded_compute(results: str | Path) -> dict[str, dict[str, float]]:
    """Computing time the jobs recorded themselves, per rule and job.

    ``features``: the timings in each feature JSON (only descriptors computed, not cache hits);
    ``model_run``: build + cross-validation time in each metrics JSON.
    """
    results = Path(results)
    out: dict[str, dict[str, float]] = {"features": {}, "model_run": {}}
    for path in sorted((results / "features").glob("*.json")):
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        features = doc.get("features")
        if not features:
            continue
        seconds = sum(features.get("timings_s", {}).values())
        for entry in features.get("descriptors", {}).values():
            if entry.get("computed", True):
                seconds += sum(entry.get("timings_s", {}).values())
        out["features"][f"features/{path.stem}"] = seconds
    for path in sorted((results / "learning" / "runs").glob("*/*.json")):
        try:
            doc = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        seconds = float(doc.get("build_time_s", 0.0)) + float(doc.get("cv_time_s", 0.0))
        out["model_run"][f"model_run/{path.parent.name}.{path.stem}"] = seconds
    return out


def per_batch(per_object: Mapping[str, float], batch_jobs: Sequence[str]) -> dict[str, float]:
    """Per-object computing (``features/<object>``) summed into the batch jobs that computed it
    (``features/b_<first object>``, :mod:`cloudsig.batches`): a batch holds the sorted objects
    from its first object up to the next batch's first."""
    from cloudsig.batches import batch_name

    folder = "features/"
    starts = {str(job)[len(folder):]: str(job) for job in batch_jobs}
    totals: dict[str, float] = {}
    current = None
    for key in sorted(per_object):
        object_id = key[len(folder):]
        current = starts.get(batch_name(object_id), current)
        if current is not None:
            totals[current] = totals.get(current, 0.0) + per_object[key]
    return totals


def null_job_seconds(n_jobs: int = 12, python: str | None = None) -> dict[str, float]:
    """Start-up cost of one ``script:`` job that does nothing but import what a per-object job imports.

    Runs a throw-away Snakemake workflow of ``n_jobs`` such jobs with ``-j1`` in a temp folder.
    Returns the median benchmark wall time of a job (``job_s``: Python start, Snakemake's script
    preamble, the imports) and the workflow elapsed time per job (``scheduled_s``: plus
    Snakemake's own bookkeeping between jobs).
    """
    import pandas as pd

    python = python or sys.executable
    with tempfile.TemporaryDirectory(prefix="cloudsig-nulljob-") as tmp:
        root = Path(tmp)
        (root / "Snakefile").write_text(
            f'rule all:\n    input: expand("out/{{i}}.txt", i=range({int(n_jobs)}))\n\n'
            'rule null:\n    output: "out/{i}.txt"\n    benchmark: "bench/{i}.tsv"\n'
            '    script: "null.py"\n',
            encoding="utf-8",
        )
        (root / "null.py").write_text(
            "import cloudsig.features.extraction, cloudsig.data.io, cloudsig.features.fitting  # what a per-object job imports\n"
            "open(snakemake.output[0], 'w').write('ok\\n')\n",
            encoding="utf-8",
        )
        started = time.perf_counter()
        proc = subprocess.run([python, "-m", "snakemake", "-j1", "-q"], cwd=root, capture_output=True,
                              text=True, timeout=600, check=False)
        elapsed = time.perf_counter() - started
        if proc.returncode != 0:
            raise RuntimeError(f"null-job workflow failed:\n{proc.stderr[-3000:]}")
        walls = [float(pd.read_csv(f, sep="\t")["s"].iloc[0]) for f in sorted((root / "bench").glob("*.tsv"))]
    return {"job_s": float(np.median(walls)), "scheduled_s": elapsed / n_jobs, "n_jobs": int(n_jobs)}


def workflow_summary(
    results: str | Path = "results",
    log: str | Path | None = None,
    cores: int = 2,
    elapsed_s: float | None = None,
    null_job: Mapping[str, float] | None = None,
) -> dict[str, Any]:
    """Per-stage wall/CPU/memory of a finished run and where its core time went.

    Shares of the run's core time (``cores`` x elapsed): **computing** (what the jobs recorded
    themselves — feature and model timings — and, for rules that record nothing, their benchmark
    wall time less the start-up of one job: the median of wall minus recorded computing over
    this run's feature jobs, else the null job's), **job start-up** (the rest of the jobs' benchmark
    wall time: Python, Snakemake's script preamble, imports, reading and writing files) and
    **scheduling / idle** (core time in no job's benchmark: Snakemake's bookkeeping between
    jobs, waiting for dependencies, a core left idle). ``elapsed_s`` defaults to the log's first
    and last time stamps.
    """
    import pandas as pd

    jobs = pd.DataFrame(read_rule_benchmarks(results))
    if jobs.empty:
        raise FileNotFoundError(f"no benchmark files under {Path(results) / 'benchmarks' / 'rules'}")
    recorded = recorded_compute(results)
    recorded["features"] = per_batch(recorded["features"], jobs.loc[jobs["rule"] == "features", "job"])
    # Start-up of one job under this run's own conditions (load, file system): the median of
    # benchmark wall minus recorded computing over the per-object feature jobs (the shortest
    # jobs that record their computing); without those, the null job's.
    overhead = [row["wall_s"] - recorded["features"][row["job"]] for _, row in jobs.iterrows()
                if row["rule"] == "features" and row["job"] in recorded["features"]]
    if overhead:
        startup, startup_source = max(0.0, float(np.median(overhead))), "features jobs of this run"
    elif null_job:
        startup, startup_source = float(null_job["job_s"]), "null job"
    else:
        startup, startup_source = 0.0, "none"

    def compute_of(row: pd.Series) -> tuple[float, str]:
        table = recorded.get(row["rule"], {})
        if row["job"] in table:
            return min(table[row["job"]], row["wall_s"]), "recorded"
        return max(0.0, row["wall_s"] - startup), "estimated"

    computed = jobs.apply(compute_of, axis=1, result_type="expand")
    jobs["compute_s"], jobs["compute_source"] = computed[0], computed[1]
    stages = (
        jobs.groupby("rule", sort=False)
        .agg(jobs=("job", "size"), wall_s=("wall_s", "sum"), wall_mean_s=("wall_s", "mean"),
             wall_max_s=("wall_s", "max"), cpu_s=("cpu_s", "sum"), compute_s=("compute_s", "sum"),
             max_rss_mb=("max_rss_mb", "max"), mean_rss_mb=("max_rss_mb", "mean"),
             mean_load=("mean_load", "mean"),
             compute_source=("compute_source", lambda s: "/".join(sorted(set(s)))))
        .reset_index()
    )
    order = ["manifest", "contact_sheet", "cloud", "features", "matrix", "invariance_object", "invariance",
             "stacking_base_layer", "model_run",
             "learning_summary", "best_models", "attribute_selection", "impact_analysis", "final_model"]
    stages["_order"] = [order.index(r) if r in order else len(order) for r in stages["rule"]]
    stages = stages.sort_values(["_order", "rule"]).drop(columns="_order").reset_index(drop=True)

    parsed = parse_snakemake_log(log) if log else None
    if elapsed_s is None and parsed is not None:
        elapsed_s = parsed["elapsed_s"]
    job_wall = float(jobs["wall_s"].sum())
    compute = float(jobs["compute_s"].sum())
    summary: dict[str, Any] = {
        "results": str(results),
        "log": str(log) if log else None,
        "cores": int(cores),
        "n_jobs": int(len(jobs)),
        "job_wall_s": job_wall,
        "compute_s": compute,
        "compute_recorded_s": float(jobs.loc[jobs["compute_source"] == "recorded", "compute_s"].sum()),
        "cpu_s_sampled": float(jobs["cpu_s"].sum(skipna=True)),
        "null_job": dict(null_job) if null_job else None,
        "startup_per_job_s": startup,
        "startup_source": startup_source,
        "compute_share_of_job_wall": compute / job_wall if job_wall else None,
    }
    if parsed is not None:
        summary["log_job_s"] = parsed["job_seconds"]
        summary["log_jobs"] = len(parsed["jobs"])
    if elapsed_s:
        slots = cores * float(elapsed_s)
        summary.update({
            "elapsed_s": float(elapsed_s),
            "core_s": slots,
            "share_computing": compute / slots,
            "share_startup": (job_wall - compute) / slots,
            "share_scheduling_idle": max(0.0, slots - job_wall) / slots,
            "parallel_efficiency": job_wall / slots,
        })
    return {"stages": stages, "jobs": jobs, "summary": summary}


# ----------------------------------------------------------------------------- figures


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_objects(frame, path: Path) -> None:
    plt = _pyplot()
    groups = frame.apply(lambda r: step_groups(r.to_dict()), axis=1, result_type="expand")
    fig, ax = plt.subplots(figsize=(6.5, 3.2))
    bottom = np.zeros(len(frame))
    for name in STEP_GROUPS:
        ax.bar(frame["object"], groups[name], bottom=bottom, label=name)
        bottom += groups[name].to_numpy()
    ax.set_ylabel("seconds per object")
    ax.set_title(f"Feature extraction per object ({int(frame['n_points'].iloc[0])} points)")
    ax.tick_params(axis="x", rotation=30)
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def plot_scaling(rows, step_rows, x: str, path: Path, title: str, targets: bool) -> None:
    import pandas as pd

    plt = _pyplot()
    frame = pd.DataFrame(rows).sort_values(x)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.5, 3.6))
    a1.loglog(frame[x], frame["total_s"], "k-o", label="total")
    for name in STEP_GROUPS:
        col = frame[f"{name}_s"].clip(lower=1e-5)
        a1.loglog(frame[x], col, "-", marker=".", label=name)
    xs = frame[x].to_numpy(float)
    ref = frame["total_s"].iloc[-1] * xs / xs[-1]
    a1.loglog(xs, ref, ":", color="grey", label="linear")
    if targets:
        a1.axhline(TARGET_SECONDS_1M, color="r", lw=0.8, ls="--", label="target at 1e6")
    a1.set_xlabel(x.replace("_", " "))
    a1.set_ylabel("seconds")
    a1.legend(fontsize=7)
    a1.set_title(title, fontsize=9)
    a2.semilogx(frame[x], frame["peak_rss_mb"], "k-o", label="peak RSS (whole)")
    if step_rows:
        steps = pd.DataFrame(step_rows)
        steps = steps[steps["peak_rss_mb"].notna()] if "peak_rss_mb" in steps else steps
        kinds = steps["step"].where(~steps["step"].str.endswith(".distribution"), "distributions (max)")
        peaks = steps.assign(kind=kinds).groupby([x, "kind"])["peak_rss_mb"].max().unstack()
        for name in peaks.columns:
            a2.semilogx(peaks.index, peaks[name], "-", marker=".", label=name)
    if targets:
        a2.axhline(TARGET_PEAK_MB_1M, color="r", lw=0.8, ls="--", label="target at 1e6")
    a2.set_xlabel(x.replace("_", " "))
    a2.set_ylabel("peak resident memory (MB)")
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=150)
    plt.close(fig)


def plot_workflow(result: Mapping[str, Any], path: Path) -> None:
    plt = _pyplot()
    stages, summary = result["stages"], result["summary"]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), gridspec_kw={"width_ratios": [3, 3, 1.4]})
    y = np.arange(len(stages))
    axes[0].barh(y - 0.2, stages["wall_s"], 0.4, label="job wall (sum)")
    axes[0].barh(y + 0.2, stages["compute_s"], 0.4, label="computing (sum)")
    axes[0].set_yticks(y, [f"{r} ({n})" for r, n in zip(stages["rule"], stages["jobs"])], fontsize=7)
    axes[0].invert_yaxis()
    axes[0].set_xlabel("seconds")
    axes[0].legend(fontsize=7)
    axes[0].set_title("time per stage", fontsize=9)
    axes[1].barh(y, stages["max_rss_mb"], 0.6, color="tab:purple")
    axes[1].set_yticks(y, stages["rule"], fontsize=7)
    axes[1].invert_yaxis()
    axes[1].set_xlabel("peak RSS of a job (MB, sampled)")
    axes[1].set_title("memory per stage", fontsize=9)
    if summary.get("core_s"):
        shares = [summary["share_computing"], summary["share_startup"], summary["share_scheduling_idle"]]
        bottom = 0.0
        for share, label, color in zip(shares, ("computing", "job start-up", "scheduling / idle"),
                                        ("tab:green", "tab:orange", "tab:grey")):
            axes[2].bar([0], [share], bottom=bottom, color=color, label=f"{label} {share:.0%}")
            bottom += share
        axes[2].axhline(TARGET_COMPUTE_SHARE, color="r", ls="--", lw=0.8)
        axes[2].set_xticks([])
        axes[2].set_ylim(0, 1)
        axes[2].set_title(f"{summary['cores']} cores x {summary['elapsed_s']:.0f} s", fontsize=9)
        axes[2].legend(fontsize=6, loc="lower center", bbox_to_anchor=(0.5, -0.45))
    else:
        axes[2].axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)


def write_workflow_summary(result: Mapping[str, Any], out: Path) -> str:
    """Write ``workflow_stages.csv``, ``workflow_jobs.csv``, ``workflow_summary.json`` and the
    figure; return the stage table as Markdown."""
    out.mkdir(parents=True, exist_ok=True)
    stages, summary = result["stages"], result["summary"]
    stages.to_csv(out / "workflow_stages.csv", index=False, float_format="%.3f")
    result["jobs"].to_csv(out / "workflow_jobs.csv", index=False, float_format="%.3f")
    (out / "workflow_summary.json").write_text(json.dumps({**summary, "machine": machine()}, indent=1),
                                               encoding="utf-8")
    plot_workflow(result, out / "workflow_stages.png")
    return stage_table_markdown(result)


def stage_table_markdown(result: Mapping[str, Any]) -> str:
    stages, s = result["stages"], result["summary"]
    lines = ["| stage | jobs | wall s (sum) | wall s (mean / max) | CPU s (sum, sampled) | computing s | peak RSS MB |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for _, r in stages.iterrows():
        lines.append(f"| {r['rule']} | {r['jobs']} | {r['wall_s']:.1f} | {r['wall_mean_s']:.2f} / {r['wall_max_s']:.2f} "
                     f"| {r['cpu_s']:.1f} | {r['compute_s']:.1f} ({r['compute_source']}) | {r['max_rss_mb']:.0f} |")
    lines.append(f"| **all** | {s['n_jobs']} | {s['job_wall_s']:.1f} | | {s['cpu_s_sampled']:.1f} | {s['compute_s']:.1f} | |")
    if s.get("core_s"):
        lines.append("")
        lines.append(f"Start-up per job: {s['startup_per_job_s']:.2f} s ({s['startup_source']}"
                     + (f"; null job {s['null_job']['job_s']:.2f} s" if s.get("null_job") else "") + ").")
        lines.append(f"Elapsed {s['elapsed_s']:.0f} s on {s['cores']} cores = {s['core_s']:.0f} core-s: "
                     f"computing {s['share_computing']:.0%}, job start-up {s['share_startup']:.0%}, "
                     f"scheduling / idle {s['share_scheduling_idle']:.0%} "
                     f"(target: computing >= {TARGET_COMPUTE_SHARE:.0%}).")
    return "\n".join(lines)


# ----------------------------------------------------------------------------- entry points


def _save(frame, path: Path) -> None:
    frame.to_csv(path, index=False, float_format="%.5f")


def run_benchmarks(what: str, output: str | Path) -> int:
    """Run ``features`` (per object) or ``all`` (plus scaling, population and — when
    ``results/benchmarks/rules`` exists — the workflow summary); print and save the tables."""
    import pandas as pd

    out = Path(output)
    out.mkdir(parents=True, exist_ok=True)
    summary: dict[str, Any] = {"machine": machine()}
    objects = pd.DataFrame(bench_objects())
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
        rows, steps = bench_scaling()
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
        rows, steps = bench_population()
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

        results = out.parent
        if (results / "benchmarks" / "rules").is_dir():
            log = latest_snakemake_log(results.parent)
            null_job = null_job_seconds()
            result = workflow_summary(results, log=log, cores=2, null_job=null_job)
            print("the workflow (results/benchmarks/rules):")
            print(write_workflow_summary(result, out))
            summary["workflow"] = result["summary"]
    summary["load_average_end"] = machine()["load_average"]
    (out / "features_summary.json").write_text(json.dumps(summary, indent=1, default=float), encoding="utf-8")
    return 0


def latest_snakemake_log(workdir: str | Path) -> Path | None:
    """The newest ``.snakemake/log/*.snakemake.log`` of a working directory (None if none)."""
    logs = sorted(Path(workdir, ".snakemake", "log").glob("*.snakemake.log"), key=lambda p: p.stat().st_mtime)
    return logs[-1] if logs else None


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "measure":
        sys.exit(_child(sys.argv[2:]))
    sys.exit(run_benchmarks(sys.argv[1] if len(sys.argv) > 1 else "features", "results/benchmarks"))

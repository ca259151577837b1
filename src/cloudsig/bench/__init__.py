"""Benchmarks (``cloudsig bench features|all``, ``make bench``): what the study costs and how it scales.

* **per object** — feature extraction of generated objects at the given settings, per step;
* **against the number of points** — one object at 1 000 → 1 000 000 points (log-spaced), each
  size in a fresh subprocess so its peak memory (``VmHWM`` / ``ru_maxrss``) is that size's own;
  time and peak memory of the whole extraction and of every step;
* **against the sampling population** — the same at a fixed cloud, the population (sampling
  rate x points) from 1 000 to 3 000 000;
* **the workflow** — wall time, CPU time and peak memory per stage of a finished
  ``snakemake`` run (``<results>/benchmarks/rules/**.tsv``) and the share of the run's core time
  that is computing rather than job start-up and scheduling (:func:`workflow_summary`,
  also ``tools/bench-workflow.py``).

Modules: :mod:`~cloudsig.bench.common` (sizes, targets, step groups, peaks),
:mod:`~cloudsig.bench.features` (the feature benchmarks), :mod:`~cloudsig.bench.workflow`
(the workflow analysis), :mod:`~cloudsig.bench.plots`, :mod:`~cloudsig.bench.writers` and
:mod:`~cloudsig.bench.run` (the driver). The library reads no configuration and knows no
repository: the caller passes the feature parameters and the folders (the CLI defaults are
``--config config.yaml``, ``--output results/benchmarks``, ``--results results``). Timings on a
shared machine are only as good as its load: every table records the load average next to the
numbers; nothing here is a test.
"""

from __future__ import annotations

from cloudsig.bench.common import (
    DEFAULT_CLASSES,
    POPULATION_POINTS,
    POPULATIONS,
    SCALING_SIZES,
    STEP_GROUPS,
    TARGET_COMPUTE_SHARE,
    TARGET_PEAK_MB_1M,
    TARGET_SECONDS_1M,
    loglog_slope,
    machine,
    step_groups,
)
from cloudsig.bench.features import _bench_cloud as _bench_cloud  # benchmarks/bench_features_ab.py
from cloudsig.bench.features import (
    bench_objects,
    bench_population,
    bench_scaling,
    measure_features,
    measure_in_subprocess,
)
from cloudsig.bench.plots import plot_objects, plot_scaling, plot_workflow
from cloudsig.bench.run import run_benchmarks
from cloudsig.bench.workflow import (
    latest_snakemake_log,
    null_job_seconds,
    parse_snakemake_log,
    per_batch,
    read_rule_benchmarks,
    recorded_compute,
    workflow_summary,
)
from cloudsig.bench.writers import stage_table_markdown, write_workflow_summary

__all__ = [
    "DEFAULT_CLASSES",
    "POPULATIONS",
    "POPULATION_POINTS",
    "SCALING_SIZES",
    "STEP_GROUPS",
    "TARGET_COMPUTE_SHARE",
    "TARGET_PEAK_MB_1M",
    "TARGET_SECONDS_1M",
    "bench_objects",
    "bench_population",
    "bench_scaling",
    "latest_snakemake_log",
    "loglog_slope",
    "machine",
    "measure_features",
    "measure_in_subprocess",
    "null_job_seconds",
    "parse_snakemake_log",
    "per_batch",
    "plot_objects",
    "plot_scaling",
    "plot_workflow",
    "read_rule_benchmarks",
    "recorded_compute",
    "run_benchmarks",
    "stage_table_markdown",
    "step_groups",
    "workflow_summary",
    "write_workflow_summary",
]

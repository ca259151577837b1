"""What every benchmark shares: the sizes, targets and step groups, where a benchmark ran
(:func:`machine`), per-step timings summed into groups, peak memory of a code block
(:class:`_Peak`) and the log-log slope of a scaling curve."""

from __future__ import annotations

import os
import resource
import sys
import time
from collections.abc import Mapping, Sequence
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

#: The benchmarks' targets (docs/performance.md, "Targets of the feature and workflow benchmarks").
TARGET_SECONDS_1M = 10.0
TARGET_PEAK_MB_1M = 2048.0
TARGET_COMPUTE_SHARE = 0.80

#: Step groups of the per-step tables and figures.
STEP_GROUPS = ("normalization", "distributions", "fits", "poly_surface", "symmetry")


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

"""Fitting throughput on a finished run's own histograms: the engine against another checkout.

Not a test. Reads every histogram of the feature documents of a run (``results/features`` by
default), fits each with the curve models its descriptor takes (gauss8 or sin8, and fourier8;
Appendix A), and prints fits a second per model on one core (process time, one BLAS thread):
first one histogram per call (as the feature stage calls it, an object at a time), then, where
the code has the batched engine, every object's histogram of one descriptor in one call.

``--compare SRC`` runs the same measurement in a second process on another checkout's
``src/`` (for example a clone of the commit before the engine) and prints both, so before
and after come from one invocation under one load::

    .venv/bin/python benchmarks/bench_fitting_engine.py --compare ../cloudsig-before/src
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import subprocess
import sys
import time
from collections import defaultdict

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402


def load_histograms(folder: str, limit: int | None) -> dict[str, list[tuple[np.ndarray, np.ndarray]]]:
    """Per descriptor, the (bin centres, probabilities) of every object's stored histogram."""
    out: dict[str, list] = defaultdict(list)
    for path in sorted(glob.glob(os.path.join(folder, "*.json")))[:limit]:
        with open(path, encoding="utf-8") as handle:
            document = json.load(handle)
        for name, entry in document.get("features", {}).get("descriptors", {}).items():
            edges = np.asarray(entry["histogram"]["edges"])
            out[name].append((0.5 * (edges[:-1] + edges[1:]), np.asarray(entry["histogram"]["probabilities"])))
    return dict(out)


def measure(folder: str, limit: int | None) -> dict[str, dict[str, float]]:
    """Fits a second per model, one histogram per call and (engine only) one call per descriptor."""
    from cloudsig.features import fitting
    from cloudsig.features.extraction import CURVE_MODELS

    histograms = load_histograms(folder, limit)
    single = {"gauss": fitting.fit_gauss, "sin": fitting.fit_sin, "fourier": fitting.fit_fourier}
    batched = getattr(fitting, "fit_curve_batch", None)
    fitting.fit_fourier(np.linspace(0.0, 1.0, 8), np.ones(8))  # pay scipy's import here
    result: dict[str, dict[str, float]] = {}
    for model in ("gauss", "sin", "fourier"):
        work = [(name, x, y) for name, rows in histograms.items() if model in CURVE_MODELS[name] for x, y in rows]
        start = time.process_time()
        for _, x, y in work:
            single[model](x, y)
        seconds = time.process_time() - start
        row = {"fits": len(work), "per_call_fits_per_s": len(work) / seconds}
        if batched is not None:
            start = time.process_time()
            for name, rows in histograms.items():
                if model in CURVE_MODELS[name]:
                    batched(model, rows[0][0], np.stack([y for _, y in rows]))
            row["batched_fits_per_s"] = len(work) / (time.process_time() - start)
        result[model] = row
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--features", default="results/features", help="a run's feature documents")
    parser.add_argument("--limit", type=int, default=None, help="the first N documents only")
    parser.add_argument("--compare", default=None, metavar="SRC", help="another checkout's src/ to measure too")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    mine = measure(args.features, args.limit)
    if args.json:
        print(json.dumps(mine))
        return
    rows = {"this checkout": mine}
    if args.compare:
        command = [sys.executable, __file__, "--json", "--features", args.features]
        if args.limit:
            command += ["--limit", str(args.limit)]
        env = {**os.environ, "PYTHONPATH": args.compare}
        rows[f"--compare {args.compare}"] = json.loads(subprocess.run(command, env=env, capture_output=True, text=True, check=True).stdout)
    print(f"{'code':<40} {'model':<8} {'fits':>6} {'fits/s, one a call':>19} {'fits/s, batched':>16}")
    for label, result in rows.items():
        for model, row in result.items():
            batched = f"{row['batched_fits_per_s']:.0f}" if "batched_fits_per_s" in row else "-"
            print(f"{label:<40} {model:<8} {row['fits']:>6} {row['per_call_fits_per_s']:>19.0f} {batched:>16}")
        total = sum(r["fits"] for r in result.values())
        seconds = sum(r["fits"] / r["per_call_fits_per_s"] for r in result.values())
        best = sum(r["fits"] / r.get("batched_fits_per_s", r["per_call_fits_per_s"]) for r in result.values())
        print(f"{label:<40} {'all':<8} {total:>6} {total / seconds:>19.0f} {total / best:>16.0f}")


if __name__ == "__main__":
    main()

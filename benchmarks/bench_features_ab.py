#!/usr/bin/env python3
"""Before/after timing of one object's features: this checkout against another copy of the package.

    git worktree add /tmp/before <commit>        # or copy src/ and replace the changed modules
    .venv/bin/python benchmarks/bench_features_ab.py --before /tmp/before/src --points 1000000 --repeats 3

Both sides run at the feature parameters of --config (default: config.yaml in the current folder).

Runs the two versions alternately, each in a fresh process (cloudsig.bench.measure_in_subprocess),
on the same cloud, and prints wall time, CPU time and peak memory of the whole extraction and of
each step group. Alternating keeps a shared machine's load from favouring one side.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--before", required=True, help="the src/ folder of the other version (holds cloudsig/)")
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", default=None, help="write all measurements here")
    parser.add_argument("--config", default="config.yaml", help="configuration of the feature parameters")
    args = parser.parse_args(argv)

    from cloudsig.bench import STEP_GROUPS, _bench_cloud, machine, measure_in_subprocess
    from cloudsig.cli import bench_feature_params
    from cloudsig.errors import CloudsigError

    try:
        params = bench_feature_params(args.config)
    except CloudsigError as error:
        print(f"bench_features_ab: {error}", file=sys.stderr)
        return 2
    points = _bench_cloud(args.points)
    runs: dict[str, list[dict]] = {"before": [], "after": []}
    for _ in range(args.repeats):
        runs["before"].append(measure_in_subprocess(points, 0.5, "total", params=params,
                                                    extra_env={"PYTHONPATH": str(Path(args.before).resolve())}))
        runs["after"].append(measure_in_subprocess(points, 0.5, "total", params=params))
    keys = ["total_s", "total_cpu_s", "peak_rss_mb", *(f"{g}_s" for g in STEP_GROUPS)]
    print(f"{args.points} points, {args.repeats} alternating runs each (median), load {machine()['load_average']}")
    print(f"{'':16s}{'before':>10s}{'after':>10s}")
    for key in keys:
        b = statistics.median(r[key] for r in runs["before"])
        a = statistics.median(r[key] for r in runs["after"])
        print(f"{key:16s}{b:10.3f}{a:10.3f}")
    if args.json:
        Path(args.json).write_text(json.dumps({"machine": machine(), **runs}, indent=1), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())

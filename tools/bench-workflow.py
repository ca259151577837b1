#!/usr/bin/env python3
"""Summarize a finished `snakemake` run: wall time, CPU time and peak memory per stage, and the
share of the run's core time that is computing rather than job start-up and scheduling.

    tools/bench-workflow.py                          # this checkout's results/ and newest log
    tools/bench-workflow.py --workdir /tmp/full --log /tmp/full.log --cores 2
    tools/bench-workflow.py --elapsed 1234 --no-null-job

Reads <workdir>/results/benchmarks/rules/**.tsv (one per job, Snakemake's `benchmark:`), the
timings the jobs record themselves (feature JSONs, model-run metrics) and the Snakemake log (job
start/finish stamps, elapsed time). A throw-away workflow of "null" script jobs measures what
one job costs before it computes anything. Writes workflow_stages.{csv,png},
workflow_jobs.csv and workflow_summary.json to --output (default <workdir>/results/benchmarks).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--workdir", default=".", help="the run's working directory (holds results/)")
    parser.add_argument("--results", default=None, help="results folder (default: <workdir>/results)")
    parser.add_argument("--log", default=None, help="Snakemake log (default: newest <workdir>/.snakemake/log/*)")
    parser.add_argument("--cores", type=int, default=2, help="cores the run had (-j)")
    parser.add_argument("--elapsed", type=float, default=None,
                        help="elapsed seconds of the run (default: from the log's time stamps)")
    parser.add_argument("--time-file", default=None,
                        help="a GNU time output file ('... elapsed' or '%%e') to take the elapsed time from")
    parser.add_argument("--no-null-job", action="store_true", help="skip the null-job start-up probe")
    parser.add_argument("--null-jobs", type=int, default=12, help="jobs in the null-job probe")
    parser.add_argument("--output", default=None, help="where to write (default: <results>/benchmarks)")
    args = parser.parse_args(argv)

    from cloudsig.bench import latest_snakemake_log, null_job_seconds, workflow_summary, write_workflow_summary

    workdir = Path(args.workdir)
    results = Path(args.results) if args.results else workdir / "results"
    log = Path(args.log) if args.log else latest_snakemake_log(workdir)
    elapsed = args.elapsed
    if elapsed is None and args.time_file:
        elapsed = _elapsed_from_time_file(Path(args.time_file))
    null_job = None if args.no_null_job else null_job_seconds(args.null_jobs)
    result = workflow_summary(results, log=log, cores=args.cores, elapsed_s=elapsed, null_job=null_job)
    out = Path(args.output) if args.output else results / "benchmarks"
    print(write_workflow_summary(result, out))
    print(json.dumps(result["summary"], indent=1, default=float))
    print(f"written to {out}/workflow_stages.csv, workflow_stages.png, workflow_summary.json")
    return 0


def _elapsed_from_time_file(path: Path) -> float | None:
    """Seconds from `time` output: '0:12:34elapsed' / '1:02.5elapsed' (GNU default),
    '754.2 elapsed' (-f "%e elapsed"), 'real 12m34.5s' (bash), or a bare number (-f %e)."""
    import re

    text = path.read_text(encoding="utf-8", errors="replace")
    m = re.search(r"(?:(\d+):)?(\d+):(\d+(?:\.\d+)?)\s*elapsed", text)
    if m:
        return int(m.group(1) or 0) * 3600 + int(m.group(2)) * 60 + float(m.group(3))
    m = re.search(r"(\d+(?:\.\d+)?)\s*elapsed", text)
    if m:
        return float(m.group(1))
    m = re.search(r"real\s+(\d+)m(\d+(?:\.\d+)?)s", text)
    if m:
        return int(m.group(1)) * 60 + float(m.group(2))
    m = re.search(r"(?m)^\s*(\d+(?:\.\d+)?)\s*$", text)
    return float(m.group(1)) if m else None


if __name__ == "__main__":
    sys.exit(main())

# Local profile (the default for this repository): `snakemake --profile profiles/local`.
# Two cores, as on the reference machine; every rule's threads / mem_mb / runtime come from the
# benchmarks (docs/performance.md). Override any key on the command line, e.g. `--cores 8`.
cores: 2
printshellcmds: true
rerun-incomplete: true
latency-wait: 5
show-failed-logs: true
# The greedy job selector: Snakemake's default ILP selector re-solves over every ready job, which
# with thousands of per-object jobs (ModelNet10: 9 800) costs more than the jobs (performance.md).
scheduler: greedy

# Local profile (the default for this repository): `snakemake --profile profiles/local`.
# Two cores, as on the reference machine; every rule's threads / mem_mb / runtime come from the
# benchmarks (docs/performance.md). Override any key on the command line, e.g. `--cores 8`.
cores: 2
printshellcmds: true
rerun-incomplete: true
latency-wait: 5
show-failed-logs: true

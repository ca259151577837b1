# Workflow profile, loaded by Snakemake on every run of this workflow (`profiles/default` next to
# the Snakefile is picked up automatically; `snakemake --workflow-profile none` skips it).
# Two cores, as on the reference machine; every rule's threads / mem_mb / runtime come from the
# benchmarks (docs/performance.md). Command-line options win, e.g. `snakemake --cores 8`.
cores: 2
printshellcmds: true
rerun-incomplete: true
latency-wait: 5
show-failed-logs: true
# The greedy job selector: the ILP selector re-solves over every ready job at each selection.
scheduler: greedy
# Snakemake's job-rate limiter (default 100/1s) re-arms a 1-second timer at every scheduler pass,
# and each finished job adds one more: after a few hundred jobs the Snakemake process ran
# hundreds of passes a second (33 % of a core on ModelNet10; upstream: snakemake PR #3744).
# The same rate over 10 minutes keeps the limit out of the way and the timers rare.
max-jobs-per-timespan: "60000/10m"

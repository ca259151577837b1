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

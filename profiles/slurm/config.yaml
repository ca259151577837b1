# SLURM profile: `snakemake --workflow-profile profiles/slurm` (snakemake-executor-plugin-slurm 2.8).
# docs/cluster.md explains every key. Run Snakemake itself on the login node; it submits one
# SLURM job per rule job, except the per-object jobs (group "per_object": cloud + features of
# one object), which go 50 objects to a job.
executor: slurm
jobs: 100                        # SLURM jobs queued or running at once
cores: 2                         # the most CPUs one SLURM job asks for (a group of two batches
                                 # runs both at once); rules ask for their own `threads`
latency-wait: 60                 # shared file systems can be slow to show a job's outputs
max-status-checks-per-second: 1
local-cores: 1                   # the checkpoint / localrules that run on the login node
rerun-incomplete: true
printshellcmds: true
show-failed-logs: true
retries: 1                       # one retry (a node failure, a pre-empted job)

# Per-object jobs: two batches (4 jobs: 2 x cloud + features, ~50 objects) to one SLURM job, the
# two batches at once (`cores: 2`); 300 objects in 12 batches -> 6 SLURM jobs.
group-components:
  per_object: 2

# Cluster-wide defaults. '' = the cluster's default partition / your default account; set
# yours here or on the command line (--default-resources slurm_partition=... slurm_account=...
# replaces this whole block, keep mem_mb and runtime in it).
default-resources:
  slurm_partition: "''"
  slurm_account: "''"
  mem_mb: 1000
  runtime: 30

# Per rule, what differs on a cluster from the rule's own resources (workflow/rules/*.smk,
# set from the benchmarks on the 2-core reference machine, docs/performance.md): twice the time
# limit for the long single jobs, since cluster nodes are often slower or shared and a job
# killed at its limit has to start over. A batch job asks for 5 minutes plus 2 s an object (at the
# default 10 000 points; cloudsig.plan.objects.batch_runtime), so a group of two batches of 25 run at
# once asks for about 2 x (5 + 1) minutes.
set-resources:
  invariance_object:
    runtime: 60
  model_run:
    runtime: 120
  impact_analysis:
    runtime: 240
  final_model:
    runtime: 60

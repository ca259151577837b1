# The run's hooks: when it starts, drop Snakemake's default job-rate limiter and record the
# per-object batches for the jobs' progress lines; when it succeeds, print one summary line.
# No rules here; the batches come from common.smk (cloudsig.plan).


def release_default_job_rate_limit(workflow):
    """Drop Snakemake's default job-rate limiter (100 jobs a second) before scheduling starts.

    Snakemake 9.27 re-arms a 1-second timer at every scheduler pass while a limiter exists,
    and every finished job adds one more timer: after a few hundred jobs its process ran hundreds
    of passes a second (33 % of a core on ModelNet10; upstream: snakemake PR #3744), and raising
    the window instead keeps the process alive until its last timer fires. Without a limiter
    the scheduler passes when a job finishes. A limit the user sets
    (``--max-jobs-per-timespan``) is kept; so is everything on Snakemake versions without these
    attributes.
    """
    scheduler = getattr(workflow, "scheduler", None)
    limit = getattr(getattr(workflow, "scheduling_settings", None), "max_jobs_per_timespan", None)
    if getattr(scheduler, "job_rate_limiter", None) is None or limit is None:
        return
    if (getattr(limit, "max_jobs", None), getattr(limit, "timespan", None)) == (100, 1):
        scheduler.job_rate_limiter = None


def record_progress_plan():
    """The per-object stages' batch indexes and sizes, for the progress lines of their jobs."""
    from cloudsig.batches import write_progress_plan

    stages = {stage: {batch_index(stage, b): len(b.objects) for b in BATCHES} for stage in ("clouds", "features")}
    write_progress_plan(PROGRESS_PLAN, stages)


def run_summary_line():
    """One line at the end of a run: the objects, how many were excluded and why to look where."""
    excluded = 0
    if Path(LAYOUT.excluded).exists():
        with open(LAYOUT.excluded, encoding="utf-8") as handle:
            excluded = max(sum(1 for _ in handle) - 1, 0)
    done = sum(len(b.objects) for b in BATCHES if Path(batch_index("features", b)).exists())
    text = f"cloudsig: {done}/{len(OBJECTS)} objects have features"
    if excluded:
        text += f"; {excluded} excluded ({LAYOUT.excluded})"
    return text


onstart:
    release_default_job_rate_limit(workflow)
    record_progress_plan()


onsuccess:
    print(run_summary_line())

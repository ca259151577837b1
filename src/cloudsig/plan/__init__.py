"""The plan of a workflow run: what the validated configuration and the object table ask for.

The Snakefile parses on every run, so the decisions it takes there (which objects, in which
batches, at which cost and priority, towards which targets) live here as plain functions,
testable without Snakemake; the rule files only wire them to rules. Four modules, by role:

- :mod:`cloudsig.plan.objects`: the object table, its stable batches and their cost model, the
  sampled objects of the invariance and stability reports, and the digests that track a folder
  dataset's files;
- :mod:`cloudsig.plan.priorities`: the scheduling priorities of the jobs;
- :mod:`cloudsig.plan.targets`: the targets of ``rule all`` and its stage targets;
- :mod:`cloudsig.plan.figures`: the figures and tables of a run, their example objects and the
  report entries of their files.

Importing the package is light (no numpy, scipy or scikit-learn): what needs them is imported
by the function that does.
"""

from cloudsig.plan.objects import (
    batch_runtime,
    config_digest,
    files_digest,
    has_holdout,
    listed_objects,
    listing_digest,
    object_batches,
    read_manifest,
    sample_objects,
    stability_parts,
    synthetic_objects,
)
from cloudsig.plan.priorities import (
    LONG_JOB_SHARE,
    STUDY_PRIORITY,
    ablation_priority,
    impact_priority,
    model_run_priority,
)
from cloudsig.plan.targets import rule_targets

__all__ = [
    "LONG_JOB_SHARE",
    "STUDY_PRIORITY",
    "ablation_priority",
    "batch_runtime",
    "config_digest",
    "files_digest",
    "has_holdout",
    "impact_priority",
    "listed_objects",
    "listing_digest",
    "model_run_priority",
    "object_batches",
    "read_manifest",
    "rule_targets",
    "sample_objects",
    "stability_parts",
    "synthetic_objects",
]

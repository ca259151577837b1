# Configuration validation and the input functions every stage shares: thin Snakemake wrappers
# (checkpoints, expand, report) of the plan of cloudsig.plan (objects, batches, priorities, targets).
import functools
from pathlib import Path

from snakemake.utils import validate

from cloudsig import plan
from cloudsig.catalog.descriptors import GROUP_NAMES
from cloudsig.catalog.layout import RESULTS as LAYOUT
from cloudsig.catalog.models import MODEL_FAMILIES, hyperparameter_sections
from cloudsig.config import check_config, validate_schema
from cloudsig.data.dataset import max_file_bytes
from cloudsig.features.extraction import feature_params as features_of_config
from cloudsig.features.populations import uniform_setting
from cloudsig.learning.model_selection.settings import learning_seed
from cloudsig.plan import LONG_JOB_SHARE, STUDY_PRIORITY, figures as figplan, targets as plan_targets
from cloudsig.provenance import code_digest

validate_schema(config, workflow.source_path("../schemas/config.schema.yaml"))
if config["dataset"].get("root") and not Path(config["dataset"]["root"]).is_absolute():
    # A relative dataset root is relative to the repository (the Snakefile's folder), so a run
    # with --directory elsewhere still finds it.
    config["dataset"]["root"] = str((Path(workflow.basedir) / config["dataset"]["root"]).resolve())
validate(config, schema="../schemas/config.schema.yaml")
check_config(config)

VECTORS = config["learning"]["vectors"]
#: The seed of the CV folds and the learners (Weka's -s): evaluation.seed, else the global seed.
LEARNING_SEED = learning_seed(config["evaluation"], config["seed"])
MODELS = config["learning"]["models"]
GROUPS = list(GROUP_NAMES)
SYNTHETIC = config["dataset"]["kind"] == "synthetic"
#: object id -> its row (class, split, seed, path), for every object the per-object jobs plan.
OBJECTS = plan.listed_objects(config, LAYOUT)
CONFIG_DIGEST = plan.config_digest(config)
#: The per-object jobs' batches: stable under adding or removing an object (cloudsig.batches).
OBJECTS_PER_JOB, BATCHES = plan.object_batches(OBJECTS, config["execution"])
#: Where a run records its per-object batches when it starts (cloudsig.batches.progress_line).
PROGRESS_PLAN = ".snakemake/cloudsig/progress.json"
#: Whether the dataset comes with a train/test split (a folder dataset's train/ and test/ folders).
HOLDOUT = plan.has_holdout(OBJECTS)
#: The style of every figure and the Chapter 4 examples' (position, class), known at parse time.
FIG_STYLE = figplan.figure_style(config)
FIG_SLOTS = figplan.example_slots(figplan.example_classes(config), OBJECTS, SYNTHETIC)
#: The targets of rule all, by group (cloudsig.plan.targets.GROUPS).
TARGETS = plan.rule_targets(config, HOLDOUT, FIG_SLOTS, LAYOUT)


wildcard_constraints:
    object=r"[A-Za-z0-9_\-]+",
    vector="|".join(VECTORS),
    model="|".join(MODELS),
    group="|".join(GROUPS),


def log_path(stage, name):
    return LAYOUT.log(stage, name)


def manifest():
    """The object table: the generator's plan, or (folder datasets) the validated manifest,
    which waits for the manifest checkpoint."""
    if SYNTHETIC:
        return OBJECTS
    return plan.read_manifest(checkpoints.manifest.get().output.manifest)


def mesh_outputs():
    return [row["path"] for row in OBJECTS.values()] if SYNTHETIC else []


def cloud_batch_inputs(batch):
    """A cloud batch's inputs: the manifest (``ancient``: it orders the jobs after validation,
    but its rewrite when one object is added does not re-run every batch) and, for the
    embedded dataset, the meshes the manifest job writes. A folder dataset's files are tracked
    by :func:`raw_files_digest` instead (cloudsig.plan.objects.files_digest)."""
    inputs = {"manifest": ancient(LAYOUT.manifest), "excluded": ancient(LAYOUT.excluded)}
    if SYNTHETIC:
        inputs["raw"] = [OBJECTS[o]["path"] for o in batch.objects]
    return inputs


@functools.cache
def raw_files_digest(batch):
    """The digest of a folder dataset batch's files (a param); None for the embedded dataset."""
    return None if SYNTHETIC else plan.files_digest(OBJECTS[o]["path"] for o in batch.objects)


def listing_digest():
    return plan.listing_digest(BATCHES, raw_files_digest)


def batch_rows(batch):
    """The parse-time rows of a batch's objects: the features jobs take label, split and seed
    from them, and the params re-run trigger sees a changed row."""
    return [dict(OBJECTS[o]) for o in batch.objects]


def batch_runtime(batch):
    return plan.batch_runtime(len(batch.objects), config["cloud"]["n_points"])


def batch_index(folder, batch):
    """The index file of a batch's cloud or features job (named by its membership)."""
    return LAYOUT.batch_index(folder, batch.name, batch.membership)


def feature_batch_indexes():
    """The index of every feature batch: rules that read every object's JSON take these, one
    file a batch (a DAG of one input per object costs Snakemake seconds per thousand objects)."""
    return [batch_index("features", batch) for batch in BATCHES]


def sampled_objects(n_objects):
    return plan.sample_objects(manifest(), n_objects, config["seed"])


def invariance_rows(wildcards):
    return expand(LAYOUT.invariance_object, object=sampled_objects(config["invariance"]["n_objects"]))


def invariance_object_seed(wildcards):
    """The object's seed, as its features were computed with (the shared reference)."""
    return OBJECTS[wildcards.object]["seed"]


def stability_parts():
    stability = config["stability"]
    return plan.stability_parts(sampled_objects(stability["n_objects"]), OBJECTS_PER_JOB, stability["n_repeats"])


def stability_part_files(wildcards):
    return expand(LAYOUT.stability_part, part=range(len(stability_parts())))


def stability_part_objects(wildcards):
    """``(object_id, class, seed)`` of one part's objects."""
    rows = manifest()
    return [(o, rows[o]["class"], int(OBJECTS[o]["seed"])) for o in stability_parts()[int(wildcards.part)]]


def stability_part_clouds(wildcards):
    return [LAYOUT.cloud.format(object=o) for o, _, _ in stability_part_objects(wildcards)]


def model_run_priority(wildcards):
    return plan.model_run_priority(wildcards.model)


def impact_priority(wildcards):
    return plan.impact_priority(wildcards.analysis)


def ablation_priority(wildcards):
    return plan.ablation_priority(wildcards.population, config["ablation"]["sampling_rates"])


def ablation_population_names():
    return plan_targets.ablation_populations(config["ablation"]["sampling_rates"])


def recognizer_population_files():
    """The descriptors at each population setting the recognizer's candidates read, a file a batch."""
    return expand(LAYOUT.recognizer_population, setting=plan_targets.recognizer_populations(config),
                  batch=[batch.name for batch in BATCHES])


def run_setting():
    """The population setting of the run's own descriptors (None when they differ)."""
    return uniform_setting(features_of_config(config))


def feature_params():
    """Everything a feature JSON depends on besides the cloud (the params re-run trigger)."""
    return features_of_config(config)


def matrix_outputs():
    return plan_targets.matrix_outputs(HOLDOUT, LAYOUT)


def model_run_inputs(wildcards):
    return plan_targets.model_run_inputs(wildcards.vector, wildcards.model, LAYOUT)


def hyperparameters_of(models):
    """The ``learning.hyperparameters`` sections that building any of ``models`` reads: a job's
    hyperparameter param, so that a change to one section re-runs only the jobs that read it."""
    configured = config["learning"]["hyperparameters"]
    return {s: configured[s] for s in hyperparameter_sections(models) if s in configured}


def model_hyperparameters(wildcards):
    return hyperparameters_of([wildcards.model])


def reported(files):
    """Snakemake's ``report()`` flag on the files cloudsig.plan.figures marks for the report."""
    if isinstance(files, dict):
        return {key: reported(value) for key, value in files.items()}
    if isinstance(files, list):
        return [reported(value) for value in files]
    if isinstance(files, figplan.Reported):
        return report(files.path, caption=f"../report/{files.caption}.rst", category=files.category,
                      subcategory=files.subcategory, labels=files.labels)
    return files


def summary_inputs(wildcards):
    return figplan.summary_inputs(VECTORS, MODELS, manifest(), LAYOUT)

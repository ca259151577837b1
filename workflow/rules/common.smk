# Configuration validation and the input functions every stage shares.
import csv
import functools
from pathlib import Path

from snakemake.utils import validate

from cloudsig.batches import batch_objects, scaled_objects_per_job
from cloudsig.catalog import figures as figcat
from cloudsig.catalog.descriptors import DESCRIPTOR_NAMES, GROUP_NAMES, VECTOR_NAMES
from cloudsig.catalog.layout import RESULTS as LAYOUT
from cloudsig.catalog.models import MODEL_FAMILIES, MODELS as MODEL_CATALOG, hyperparameter_sections
from cloudsig.config import check_config, validate_schema
from cloudsig.data.dataset import max_file_bytes
from cloudsig.features.extraction import cache_key, feature_params as features_of_config
from cloudsig.learning.model_selection.settings import learning_seed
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


def _synthetic_plan():
    """The embedded dataset's objects, known when the Snakefile is parsed (no checkpoint)."""
    from cloudsig.data.generator import dataset_plan

    dataset = config["dataset"]
    plan = dataset_plan(
        config["seed"],
        scan_fraction=dataset["scan_fraction"],
        classes=dataset["classes"],
        instances_per_class=dataset["max_per_class"],
    )
    return {
        spec.object_id: {
            "object_id": spec.object_id,
            "class": spec.class_name,
            "source": spec.source,
            "seed": spec.seed,
            "split": "all",
            "path": LAYOUT.mesh.format(object=spec.object_id),
        }
        for spec in plan
    }


def _listed_objects():
    """Every object of the dataset, known when the Snakefile is parsed: the generator's plan,
    or a folder dataset's directory listing (no file is read: the manifest validates them)."""
    if SYNTHETIC:
        return PLAN
    from cloudsig.data.dataset import folder_objects

    return {row["object_id"]: row for row in folder_objects(config["dataset"], config["seed"])}


PLAN = _synthetic_plan() if SYNTHETIC else None
#: object id -> its row (class, split, seed, path), for every object the per-object jobs plan.
OBJECTS = _listed_objects()
#: A short hash of the configuration sections that decide a trained model (all but the
#: figures, the execution and the reports): the model card names it.
CONFIG_DIGEST = cache_key(
    {k: v for k, v in config.items() if k not in ("figures", "execution", "invariance", "stability", "ablation")}
)

#: The per-object jobs' batches: stable under adding or removing an object (cloudsig.batches).
OBJECTS_PER_JOB = scaled_objects_per_job(len(OBJECTS), config["execution"]["objects_per_job"],
                                         config["execution"].get("max_batches", 500))
BATCHES = batch_objects(OBJECTS, OBJECTS_PER_JOB)
#: Where a run records its per-object batches when it starts (cloudsig.batches.progress_line).
PROGRESS_PLAN = ".snakemake/cloudsig/progress.json"

#: Whether the dataset comes with a train/test split (a folder dataset's train/ and test/ folders).
HOLDOUT = any(row["split"] in ("train", "test") for row in OBJECTS.values())


wildcard_constraints:
    object=r"[A-Za-z0-9_\-]+",
    vector="|".join(VECTORS),
    model="|".join(MODELS),
    group="|".join(GROUPS),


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


def log_path(stage, name):
    return LAYOUT.log(stage, name)


@functools.lru_cache(maxsize=4)
def _read_manifest(path, mtime):
    with open(path, newline="", encoding="utf-8") as handle:
        return {row["object_id"]: row for row in csv.DictReader(handle, delimiter="\t")}


def manifest():
    """The object table: the generator's plan, or (folder datasets) the validated manifest,
    which waits for the manifest checkpoint."""
    if SYNTHETIC:
        return PLAN
    path = checkpoints.manifest.get().output.manifest
    return _read_manifest(path, Path(path).stat().st_mtime_ns)


def object_ids():
    return sorted(manifest())


def mesh_outputs():
    return [row["path"] for row in PLAN.values()] if SYNTHETIC else []


def cloud_batch_inputs(batch):
    """A cloud batch's inputs: the manifest (``ancient``: it orders the jobs after validation,
    but its rewrite when one object is added does not re-run every batch) and, for the
    embedded dataset, the meshes the manifest job writes. A folder dataset's files are not
    inputs: with tens of thousands of them, Snakemake would stat every one on every job
    selection. They are tracked by :func:`raw_files_digest` instead."""
    inputs = {
        "manifest": ancient(LAYOUT.manifest),
        "excluded": ancient(LAYOUT.excluded),
    }
    if SYNTHETIC:
        inputs["raw"] = [OBJECTS[o]["path"] for o in batch.objects]
    return inputs


@functools.cache
def raw_files_digest(batch):
    """A hash of the path, size and modification time of a folder dataset batch's files (the
    params re-run trigger then re-runs the batch when one of its files changes, as an input's
    mtime would); None for the embedded dataset, whose meshes are inputs."""
    if SYNTHETIC:
        return None
    import hashlib
    import os

    hasher = hashlib.blake2b(digest_size=10)
    for object_id in batch.objects:
        path = OBJECTS[object_id]["path"]
        status = os.stat(path)
        hasher.update(f"{path}\0{status.st_size}\0{status.st_mtime_ns}\n".encode("utf-8", "surrogateescape"))
    return hasher.hexdigest()


def batch_rows(batch):
    """The parse-time rows of a batch's objects (class, split, seed, path): the features jobs
    take label, split and seed from them, and the params re-run trigger sees a changed row.
    The cloud jobs read the validated rows from the manifest."""
    return [dict(OBJECTS[o]) for o in batch.objects]


def batch_runtime(batch):
    """A batch's time limit in minutes: 2 s an object per 10 000 points (about three times the
    measured cost), plus 5 minutes for the process start and the cluster's latencies."""
    per_object_s = 2.0 * max(1.0, config["cloud"]["n_points"] / 10_000)
    return 5 + int(len(batch.objects) * per_object_s // 60)


def listing_digest():
    """A hash of the folder listing (ids, paths, sizes, mtimes): the manifest re-validates when
    a file comes, goes or changes."""
    import hashlib

    text = "\n".join(f"{batch.objects}\t{raw_files_digest(batch)}" for batch in BATCHES)
    return hashlib.blake2b(text.encode("utf-8", "surrogateescape"), digest_size=10).hexdigest()


def batch_index(folder, batch):
    """The index file of a batch's cloud or features job (named by its membership)."""
    return LAYOUT.batch_index(folder, batch.name, batch.membership)


def feature_batch_indexes():
    """The index of every feature batch (each lists its objects' JSONs; an excluded object's
    says why it was excluded). Rules that read every object's JSON take these, one file a
    batch: a DAG of one input per object costs Snakemake seconds per thousand objects."""
    return [batch_index("features", batch) for batch in BATCHES]


def invariance_rows(wildcards):
    """The rows of a deterministic sample of objects (spread over classes), one file each."""
    from cloudsig.features.invariance import pick_objects

    rows = manifest()
    picked = pick_objects(
        [(oid, rows[oid]["class"]) for oid in sorted(rows)],
        config["invariance"]["n_objects"],
        config["seed"],
    )
    return expand(LAYOUT.invariance_object, object=picked)


def _sampled_objects(n_objects):
    """A deterministic sample of ``n_objects`` object ids spread over classes."""
    from cloudsig.features.invariance import pick_objects

    rows = manifest()
    return pick_objects([(oid, rows[oid]["class"]) for oid in sorted(rows)], n_objects, config["seed"])


def stability_parts():
    """The stability report's sampled objects cut into jobs of about objects_per_job
    re-computations each: a list of object-id lists."""
    picked = _sampled_objects(config["stability"]["n_objects"])
    per_part = max(1, OBJECTS_PER_JOB // config["stability"]["n_repeats"])
    return [picked[i : i + per_part] for i in range(0, len(picked), per_part)]


def stability_part_files(wildcards):
    return expand(LAYOUT.stability_part, part=range(len(stability_parts())))


def stability_part_objects(wildcards):
    """``(object_id, class, seed)`` of one part's objects."""
    rows = manifest()
    return [(o, rows[o]["class"], int(OBJECTS[o]["seed"])) for o in stability_parts()[int(wildcards.part)]]


def stability_part_clouds(wildcards):
    return [LAYOUT.cloud.format(object=o) for o, _, _ in stability_part_objects(wildcards)]


#: Job priorities. The study's own chain (dataset, clouds, features, matrices, models, impact
#: analyses, figures) goes first, so its results come early, and the reports on the method
#: (stability, invariance, ablation) fill the cores it leaves idle. Snakemake prefers the
#: higher priority among ready jobs; none is negative, which its ILP scheduler would leave idle.
STUDY_PRIORITY = 10

#: Within the study, the learning stage's long jobs start first, so that the stage does not end
#: on one of them with a core idle: a share of 1 by their cost in a default run
#: (docs/performance.md: the stacking base layers ~110 s, the networks' bagging and boosting
#: 75-110 s, the subtraction analyses ~80 s, the other runs 3-27 s).
#: The matrices come before all of them: each gates half of the stage.
LONG_JOB_SHARE = {"matrix": 0.95, "stacking_base_layer": 0.9, "network_ensemble": 0.8, "subtraction": 0.8,
                  "mlp": 0.5, "tree_or_forest_ensemble": 0.4}


def model_run_priority(wildcards):
    """The study's priority, raised for the runs that take longest (:data:`LONG_JOB_SHARE`)."""
    entry = MODEL_CATALOG[wildcards.model]
    if entry.base == "mlp" and entry.family in ("bagging", "boosting"):
        return STUDY_PRIORITY + LONG_JOB_SHARE["network_ensemble"]
    if entry.family in ("bagging", "boosting"):
        return STUDY_PRIORITY + LONG_JOB_SHARE["tree_or_forest_ensemble"]
    if wildcards.model == "mlp":
        return STUDY_PRIORITY + LONG_JOB_SHARE["mlp"]
    return STUDY_PRIORITY


def impact_priority(wildcards):
    return STUDY_PRIORITY + (LONG_JOB_SHARE["subtraction"] if wildcards.analysis == "subtraction" else 0.0)


def ablation_priority(wildcards):
    """Between 1 and 2, the costliest population (most tuples) highest: the longest report jobs
    start first, so the run does not end on one long job."""
    from cloudsig.learning.analyses.ablation import parse_population

    ordered = sorted(float(rate) for rate in config["ablation"]["sampling_rates"])
    return 1 + ordered.index(parse_population(wildcards.population)) / len(ordered)


def ablation_population_names():
    """One ablation job per population: its tuples serve every bin count of the grid."""
    from cloudsig.learning.analyses.ablation import population_name

    return [population_name(rate) for rate in config["ablation"]["sampling_rates"]]


def ablation_targets():
    return [LAYOUT.ablation(ext) for ext in ("csv", "md", "png")]


def stability_targets():
    return [LAYOUT.stability(kind) for kind in ("attributes", "groups", "table", "figure")]


def invariance_object_seed(wildcards):
    """The object's seed, as its features were computed with (the shared reference)."""
    return OBJECTS[wildcards.object]["seed"]


def feature_params():
    """Everything a feature JSON depends on besides the cloud (the params re-run trigger)."""
    return features_of_config(config)


def dataset_targets():
    return [LAYOUT.manifest, LAYOUT.excluded, LAYOUT.contact_sheet("png")]


def matrix_outputs():
    """A vector's matrix as Parquet and ARFF, its excluded objects, and for a dataset with a
    train/test split the two ARFF halves (what a Weka user trains and tests on)."""
    outputs = {"parquet": LAYOUT.matrix("parquet"), "arff": LAYOUT.matrix("arff"), "excluded": LAYOUT.matrix_excluded}
    if HOLDOUT:
        outputs |= {"train_arff": LAYOUT.matrix("train.arff"), "test_arff": LAYOUT.matrix("test.arff")}
    return outputs


def feature_targets():
    """Both matrices of Table 4.3 (whatever learning.vectors says) and the invariance report."""
    exts = ["parquet", "arff"] + (["train.arff", "test.arff"] if HOLDOUT else [])
    return [*(LAYOUT.matrix(ext).format(vector=v) for v in VECTOR_NAMES for ext in exts), LAYOUT.invariance]


def model_run_inputs(wildcards):
    """The vector's matrix; for a stacking model also the vector's shared base layer (5.2.2)."""
    inputs = {"matrix": LAYOUT.matrix().format(vector=wildcards.vector)}
    if MODEL_CATALOG[wildcards.model].family == "stacking":
        inputs["base_layers"] = LAYOUT.stacking_base.format(vector=wildcards.vector)
    return inputs


def hyperparameters_of(models):
    """The ``learning.hyperparameters`` sections that building any of ``models`` reads: a job's
    hyperparameter param, so that a change to one section re-runs only the jobs that read it."""
    configured = config["learning"]["hyperparameters"]
    return {s: configured[s] for s in hyperparameter_sections(models) if s in configured}


def model_hyperparameters(wildcards):
    """The hyperparameter sections of one model run's model (cloudsig.catalog.models)."""
    return hyperparameters_of([wildcards.model])


def recognizer_targets():
    """The recognizer's model and evidence, when ``recognizer.choice`` is ``auto``."""
    if config["recognizer"]["choice"] != "auto":
        return []
    return [LAYOUT.recognizer_model, LAYOUT.recognizer_report]


def learning_targets():
    return [
        LAYOUT.learning_summary,
        LAYOUT.best_models,
        *expand(LAYOUT.impact_table, vector=VECTORS, analysis=["subtraction", "singleton"]),
        *expand(LAYOUT.attribute_selection, vector=VECTORS),
        *expand(LAYOUT.final_model, vector=VECTORS),
    ]


# ---------------------------------------------------------------- Figures and tables (figures.smk)
# Numbers, file stems, report categories and labels come from the figure catalogue
# (cloudsig.catalog.figures); the rules' outputs and figure_targets() are built from the same
# functions, so renumbering a figure is one edit there.

FIG_CONFIG = config.get("figures", {}) or {}
FIG_STYLE = dict(FIG_CONFIG.get("style", {}) or {})
FIG_EXAMPLE_CLASSES = list(dict.fromkeys(FIG_CONFIG.get("example_objects") or figcat.DISSERTATION_EXAMPLES))
FIG_MODEL_SPECS = figcat.model_figures(MODELS)
FIG_IMPACT_SPECS = figcat.impact_figures(VECTORS)
FIG_DESCRIPTORS = DESCRIPTOR_NAMES


def fig_example_slots():
    """``[(position, class)]`` of the Chapter 4 examples, known when the Snakefile is parsed.

    Synthetic data: the configured classes present in the plan (or, when none is, the first
    classes present). Folder data: every configured class; one absent from the manifest gets a
    placeholder figure that says so.
    """
    if SYNTHETIC:
        rows = [(oid, row["class"]) for oid, row in PLAN.items()]
        return [(p, c) for p, c, _ in figcat.example_objects(rows, FIG_EXAMPLE_CLASSES)]
    return list(enumerate(FIG_EXAMPLE_CLASSES))


FIG_SLOTS = fig_example_slots()


def _first_object_of(classes):
    """Class -> its first object in the manifest, for the classes present."""
    first = {}
    for oid, row in sorted(manifest().items()):
        first.setdefault(row["class"], oid)
    return {c: first[c] for c in classes if c in first}


def fig_example_objects():
    """Example class -> its first object in the manifest (classes present only)."""
    return _first_object_of([c for _, c in FIG_SLOTS])


def fig_example_inputs(kind):
    """Input function: the clouds or feature documents of the present examples, named
    ``cloud.<class>`` / ``features.<class>``."""

    def inputs(wildcards):
        pattern = LAYOUT.cloud if kind == "cloud" else LAYOUT.features
        return {f"{kind}.{c}": pattern.format(object=oid) for c, oid in fig_example_objects().items()}

    return inputs


def fig_example_params(wildcards):
    """``[{position, class, object_id (None if absent), title}]`` in slot order."""
    objects = fig_example_objects()
    return [
        {"position": p, "class": c, "object_id": objects.get(c),
         "title": f"{c.replace('_', ' ')} ({objects[c]})" if c in objects else c.replace("_", " ")}
        for p, c in FIG_SLOTS
    ]


def fig_symmetry_object():
    """The object whose cloud illustrates Figures 4.65 / 4.66: the first example present."""
    objects = fig_example_objects()
    for _, c in FIG_SLOTS:
        if c in objects:
            return objects[c]
    return object_ids()[0]


def summary_inputs(wildcards):
    """The result files the summary reads (models and vectors of this configuration only)."""
    paths = LAYOUT.summary_inputs(VECTORS, _first_object_of(figcat.DISSERTATION_EXAMPLES))
    inputs = {key: paths[key] for key in ("manifest", "summary", "best_models", "invariance")}
    for vector, files in paths["vectors"].items():
        for what, path in files.items():
            model = what.split(".")[0]
            if model not in MODEL_CATALOG or model in MODELS:
                inputs[f"{vector}.{what}"] = path
    for class_name, path in paths["examples"].items():
        inputs[f"example.{class_name}"] = path
    return inputs


def _stem_files(stem, exts=("png", "pdf")):
    return [f"{stem}.{ext}" for ext in exts]


def example_figure_stems(family, descriptors=(None,)):
    return [figcat.example_stem(family, p, c, d) for p, c in FIG_SLOTS for d in descriptors]


def table_names():
    """The tables this configuration can fill (Table 5.1 needs the decision tree)."""
    return [key for key in figcat.TABLES if key != "decision_trees" or "tree" in MODELS]


def figure_targets():
    """Every figure (PNG + PDF) and table (CSV, Markdown, HTML) of this run, and the summary."""
    stems = [figure.stem() for figure in figcat.FIGURES.values()]
    stems += example_figure_stems("views") + example_figure_stems("distribution", FIG_DESCRIPTORS)
    stems += example_figure_stems("poly")
    stems += [figcat.figure_stem(s["number"], s["name"]) for s in FIG_MODEL_SPECS + FIG_IMPACT_SPECS]
    stems += [figcat.confusion_stem(v) for v in VECTORS]
    out = [f for stem in stems for f in _stem_files(stem)]
    out += [f"{figcat.TABLES[t].stem()}.{ext}" for t in table_names() for ext in figcat.TABLE_EXTS]
    out += [LAYOUT.summary(ext) for ext in ("md", "csv", "html")]
    out += [LAYOUT.config_used]
    return out


def _caption(key):
    """A report caption, named by the figure's or table's stable key."""
    return f"../report/{key}.rst"


def figure_files(key, **labels):
    """``{"png": report(...), "pdf": ...}`` of one catalogue figure (cloudsig.catalog.figures.FIGURES)."""
    figure = figcat.FIGURES[key]
    png = report(f"{figure.stem()}.png", caption=_caption(key), category=figure.category,
                 subcategory=figure.subcategory, labels={"figure": figure.number, **labels})
    return {"png": png, "pdf": f"{figure.stem()}.pdf"}


def _example_outputs(family, caption, subcategory, descriptors=(None,)):
    png, pdf = [], []
    for p, c in FIG_SLOTS:
        for d in descriptors:
            stem = figcat.example_stem(family, p, c, d)
            labels = {"figure": figcat.example_number(family, p, d), "object": c}
            if d is not None:
                labels["descriptor"] = d
            png.append(report(f"{stem}.png", caption=_caption(caption), category="Chapter 4: features",
                              subcategory=subcategory, labels=labels))
            pdf.append(f"{stem}.pdf")
    return {"png": png, "pdf": pdf}


def _poly_inputs(wildcards):
    return {**fig_example_inputs("cloud")(wildcards), **fig_example_inputs("features")(wildcards)}


def _table(key):
    table = figcat.TABLES[key]
    stem = table.stem()
    return {
        ext: (report(f"{stem}.html", caption=_caption(f"table_{key}"), category="Tables",
                     subcategory=f"Table {table.number}", labels={"table": table.number, "format": "html"})
              if ext == "html" else f"{stem}.{ext}")
        for ext in figcat.TABLE_EXTS
    }

# Configuration validation and the input functions every stage shares.
import csv
import functools
from pathlib import Path

from snakemake.utils import validate

from cloudsig.config import check_config, validate_schema
from cloudsig.features import feature_params as features_of_config

validate_schema(config, workflow.source_path("../schemas/config.schema.yaml"))
if config["dataset"].get("root") and not Path(config["dataset"]["root"]).is_absolute():
    # A relative dataset root is relative to the repository (the Snakefile's folder), so a run
    # with --directory elsewhere still finds it.
    config["dataset"]["root"] = str((Path(workflow.basedir) / config["dataset"]["root"]).resolve())
validate(config, schema="../schemas/config.schema.yaml")
check_config(config)

VECTORS = config["learning"]["vectors"]
MODELS = config["learning"]["models"]
GROUPS = [
    "size_class",
    "symmetry",
    "distance",
    "angle",
    "torsion",
    "area",
    "volume",
    "polynomial",
]
SYNTHETIC = config["dataset"]["kind"] == "synthetic"


def _synthetic_plan():
    """The embedded dataset's objects, known when the Snakefile is parsed (no checkpoint)."""
    from cloudsig.generator import dataset_plan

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
            "path": f"results/dataset/meshes/{spec.object_id}.ply",
        }
        for spec in plan
    }


PLAN = _synthetic_plan() if SYNTHETIC else None


wildcard_constraints:
    object=r"[A-Za-z0-9_\-]+",
    vector="|".join(VECTORS),
    model="|".join(MODELS),
    group="|".join(GROUPS),


def log_path(stage, name):
    return f"results/logs/{stage}/{name}.log"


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


def manifest_row(wildcards):
    return manifest()[wildcards.object]


def mesh_outputs():
    return [row["path"] for row in PLAN.values()] if SYNTHETIC else []


def cloud_inputs(wildcards):
    """The object's raw mesh or cloud (and, for folder datasets, the validated manifest)."""
    if SYNTHETIC:
        return {"raw": manifest_row(wildcards)["path"]}
    return {"manifest": checkpoints.manifest.get().output.manifest, "raw": manifest_row(wildcards)["path"]}


def feature_inputs(wildcards):
    """The object's cloud (and, for folder datasets, the manifest its row is read from)."""
    inputs = {"cloud": f"results/clouds/{wildcards.object}.ply"}
    if not SYNTHETIC:
        inputs["manifest"] = checkpoints.manifest.get().output.manifest
    return inputs


def feature_jsons(wildcards):
    return expand("results/features/{object}.json", object=object_ids())


def invariance_clouds(wildcards):
    """A deterministic sample of objects (spread over classes) for the invariance report."""
    from cloudsig.invariance import pick_objects

    rows = manifest()
    picked = pick_objects(
        [(oid, rows[oid]["class"]) for oid in sorted(rows)],
        config["invariance"]["n_objects"],
        config["seed"],
    )
    return expand("results/clouds/{object}.ply", object=picked)


def feature_params():
    """Everything a feature JSON depends on besides the cloud (the params re-run trigger)."""
    return features_of_config(config)


def dataset_targets():
    return [
        "results/dataset/manifest.tsv",
        "results/dataset/excluded.tsv",
        "results/dataset/contact_sheet.png",
    ]


def feature_targets():
    return expand(
        "results/matrices/{vector}.{ext}",
        vector=["fourier_polynomial", "gaussian_sinusoid_polynomial"],
        ext=["parquet", "arff"],
    ) + ["results/reports/invariance.csv"]


def model_run_inputs(wildcards):
    """The vector's matrix; for a stacking model also the vector's shared base layer (5.2.2)."""
    inputs = {"matrix": f"results/matrices/{wildcards.vector}.parquet"}
    if wildcards.model.startswith("stacking_"):
        inputs["base_layers"] = f"results/learning/stacking_base/{wildcards.vector}.parquet"
    return inputs


def learning_targets():
    return [
        "results/learning/summary.csv",
        "results/impact/best_models.json",
        *expand("results/impact/{vector}/subtraction.csv", vector=VECTORS),
        *expand("results/impact/{vector}/singleton.csv", vector=VECTORS),
        *expand("results/impact/{vector}/attribute_selection.json", vector=VECTORS),
        *expand("results/models/{vector}.skops", vector=VECTORS),
    ]

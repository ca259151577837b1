"""The objects of a run, their batches and the cost model of the batch jobs.

The per-object jobs are planned when the Snakefile is parsed, before any file of the dataset is
read: from the generator's plan (the embedded dataset) or from a folder dataset's directory
listing. Rules that must wait for the validated object table (the manifest checkpoint) read it
through :func:`read_manifest`. Everything here is a plain function of the configuration and the
object rows, so the plan can be tested without Snakemake.
"""

from __future__ import annotations

import functools
import hashlib
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from cloudsig.batches import ObjectBatch, batch_objects, scaled_objects_per_job
from cloudsig.catalog.layout import RESULTS, Layout

#: object id -> its row: ``object_id``, ``class``, ``split``, ``seed``, ``path``.
ObjectRows = dict[str, dict[str, Any]]

#: The configuration sections that do not decide a trained model (figures, execution and the
#: reports on the method): :func:`config_digest` leaves them out.
NOT_IN_CONFIG_DIGEST = ("figures", "execution", "invariance", "stability", "ablation")

#: The default of ``execution.max_batches`` when a configuration has none.
DEFAULT_MAX_BATCHES = 500


def synthetic_objects(config: Mapping[str, Any], layout: Layout = RESULTS) -> ObjectRows:
    """The embedded dataset's objects, from the generator's plan (no file is written or read).

    Every row is in split ``all`` and its ``path`` is the mesh the manifest job writes, so the
    cloud jobs can take the meshes as inputs and the DAG is known at parse time (no checkpoint).
    """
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
            "path": layout.mesh.format(object=spec.object_id),
        }
        for spec in plan
    }


def listed_objects(config: Mapping[str, Any], layout: Layout = RESULTS) -> ObjectRows:
    """Every object the per-object jobs plan: the generator's plan, or a folder dataset's
    directory listing (a scan, no file is loaded: the manifest job validates the files)."""
    if config["dataset"]["kind"] == "synthetic":
        return synthetic_objects(config, layout)
    from cloudsig.data.dataset import folder_objects

    return {row["object_id"]: row for row in folder_objects(config["dataset"], config["seed"])}


def read_manifest(path: str | Path) -> dict[str, dict[str, str]]:
    """The validated object table (object id -> row), read once per version of the file.

    Input functions ask for it once per job; the cache is keyed by the file's modification time,
    so a rewritten manifest is read again. The rows are shared: do not change them.
    """
    return _read_manifest(str(path), os.stat(path).st_mtime_ns)


@functools.lru_cache(maxsize=4)
def _read_manifest(path: str, mtime_ns: int) -> dict[str, dict[str, str]]:
    from cloudsig.data.dataset import read_table

    return {row["object_id"]: row for row in read_table(path)}


def object_batches(objects: Iterable[str], execution: Mapping[str, Any]) -> tuple[int, list[ObjectBatch]]:
    """``(objects_per_job, batches)`` of the per-object jobs (:mod:`cloudsig.batches`).

    ``execution.objects_per_job`` is doubled until the objects make at most
    ``execution.max_batches`` batches (Snakemake's planning costs milliseconds a rule); the
    batches are content-defined, so adding or removing an object changes its own batch and
    rarely a neighbour, never every later batch.
    """
    ids = sorted(set(objects))
    per_job = scaled_objects_per_job(
        len(ids), execution["objects_per_job"], execution.get("max_batches", DEFAULT_MAX_BATCHES)
    )
    return per_job, batch_objects(ids, per_job)


def has_holdout(objects: Mapping[str, Mapping[str, Any]]) -> bool:
    """Whether the dataset comes with a train/test split (a folder dataset's ``train/`` and
    ``test/`` folders): the matrices then also have one ARFF file per half."""
    return any(row["split"] in ("train", "test") for row in objects.values())


def batch_runtime(n_objects: int, n_points: int) -> int:
    """A batch job's time limit in minutes (its ``runtime`` resource on a cluster).

    2 s an object per 10 000 points (no less than 2 s: about three times the measured cost),
    plus 5 minutes for the process start and the cluster's latencies.
    """
    per_object_s = 2.0 * max(1.0, n_points / 10_000)
    return 5 + int(n_objects * per_object_s // 60)


def config_digest(config: Mapping[str, Any]) -> str:
    """A short hash of the configuration sections that decide a trained model (all but
    :data:`NOT_IN_CONFIG_DIGEST`): the model card names it."""
    from cloudsig.features.extraction import cache_key

    return cache_key({k: v for k, v in config.items() if k not in NOT_IN_CONFIG_DIGEST})


def sample_objects(rows: Mapping[str, Mapping[str, Any]], n_objects: int, seed: int) -> list[str]:
    """A deterministic sample of ``n_objects`` object ids spread over classes, sorted.

    The one sampling of the reports on the method (invariance, stability): the same seed and
    object table give the same sample (:func:`cloudsig.features.invariance.pick_objects`).
    """
    from cloudsig.features.invariance import pick_objects

    return pick_objects([(oid, rows[oid]["class"]) for oid in sorted(rows)], n_objects, seed)


def stability_parts(picked: Sequence[str], objects_per_job: int, n_repeats: int) -> list[list[str]]:
    """The stability report's sampled objects cut into jobs of about ``objects_per_job``
    feature computations each: ``n_repeats`` re-samplings an object, so
    ``objects_per_job // n_repeats`` objects a part (at least one)."""
    per_part = max(1, objects_per_job // n_repeats)
    return [list(picked[i : i + per_part]) for i in range(0, len(picked), per_part)]


def files_digest(paths: Iterable[str]) -> str:
    """A hash of the path, size and modification time of each file: a batch job's param, so
    that Snakemake's params trigger re-runs the batch when one of its files changes (as an
    input's modification time would) without the files being inputs (Snakemake would stat
    tens of thousands of them on every job selection)."""
    hasher = hashlib.blake2b(digest_size=10)
    for path in paths:
        status = os.stat(path)
        hasher.update(f"{path}\0{status.st_size}\0{status.st_mtime_ns}\n".encode("utf-8", "surrogateescape"))
    return hasher.hexdigest()


def listing_digest(batches: Iterable[ObjectBatch], batch_digest: Callable[[ObjectBatch], str | None]) -> str:
    """A hash of a folder listing (every batch's ids and its :func:`files_digest`): the manifest
    checkpoint's param, so it re-validates when a file comes, goes or changes."""
    text = "\n".join(f"{batch.objects}\t{batch_digest(batch)}" for batch in batches)
    return hashlib.blake2b(text.encode("utf-8", "surrogateescape"), digest_size=10).hexdigest()

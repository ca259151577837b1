"""The validated object table (manifest) the per-object DAG is built from (Chapter 3).

Two sources: the embedded generator of Table 3.1's 50 classes (meshes written as PLY), or a
user folder laid out as ``<root>/<class>/[train|test/]<name>.<ext>``. Every object is loaded and
validated here once, so a bad file is reported (or, with ``on_bad_object: skip``, excluded and
listed) before any per-object job starts.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.atomic import atomic_write_text
from cloudsig.errors import BadInputError

MANIFEST_COLUMNS = ("object_id", "class", "source", "seed", "n_vertices", "n_faces", "split", "path")
EXCLUDED_COLUMNS = ("object_id", "path", "reason")


def max_file_bytes(dataset: Mapping[str, Any]) -> int:
    """The input-size limit of a dataset section (``max_file_mb``; the reader's default if unset)."""
    from cloudsig.data.io.load import DEFAULT_MAX_FILE_BYTES

    limit = dataset.get("max_file_mb")
    return DEFAULT_MAX_FILE_BYTES if limit is None else int(float(limit) * 2**20)


def synthetic_manifest(
    dataset: Mapping[str, Any], global_seed: int, mesh_dir: str | Path
) -> list[dict[str, Any]]:
    """Generate the embedded dataset's meshes into ``mesh_dir`` and return the manifest rows."""
    from cloudsig.data.generator import dataset_plan, generate_object
    from cloudsig.data.io import validate_mesh, write_ply_mesh

    plan = dataset_plan(
        global_seed,
        scan_fraction=float(dataset.get("scan_fraction", 0.3)),
        classes=dataset.get("classes"),
        instances_per_class=dataset.get("max_per_class"),
    )
    rows = []
    for spec in plan:
        mesh = generate_object(spec.class_name, spec.seed)
        path = Path(mesh_dir) / f"{spec.object_id}.ply"
        validate_mesh(mesh, str(path))
        write_ply_mesh(path, mesh)
        rows.append(
            {
                "object_id": spec.object_id,
                "class": spec.class_name,
                "source": spec.source,
                "seed": spec.seed,
                "n_vertices": len(mesh.vertices),
                "n_faces": len(mesh.faces),
                "split": "all",
                "path": str(path),
            }
        )
    return rows


def synthetic_object_cloud(
    object_id: str, dataset: Mapping[str, Any], global_seed: int, cloud: Mapping[str, Any], mesh_dir: str | Path
) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """One object of the embedded dataset made as the workflow makes it: its mesh generated
    into ``mesh_dir`` (PLY, as :func:`synthetic_manifest` writes it) and its point cloud
    (:func:`cloudsig.data.clouds.make_cloud`); returns the cloud and the object's plan entry
    (``object_id``, ``class``, ``source``, ``seed``). Raises ``KeyError`` for an unknown id."""
    from cloudsig.data.clouds import make_cloud
    from cloudsig.data.generator import dataset_plan, generate_object
    from cloudsig.data.io import write_ply_mesh

    plan = dataset_plan(global_seed, scan_fraction=float(dataset.get("scan_fraction", 0.3)),
                        classes=dataset.get("classes"), instances_per_class=dataset.get("max_per_class"))
    spec = next((s for s in plan if s.object_id == object_id), None)
    if spec is None:
        raise KeyError(f"{object_id}: not an object of the embedded dataset")
    path = Path(mesh_dir) / f"{object_id}.ply"
    write_ply_mesh(path, generate_object(spec.class_name, spec.seed))
    row = {"object_id": object_id, "class": spec.class_name, "source": spec.source, "seed": spec.seed}
    return make_cloud({**row, "path": str(path)}, cloud), row


def folder_manifest(
    dataset: Mapping[str, Any], global_seed: int
) -> tuple[list[dict[str, Any]], list[dict[str, str]]]:
    """Scan and validate a user folder; returns (manifest rows, excluded rows).

    With ``on_bad_object: fail`` the first bad file raises :class:`BadInputError` naming it.
    """
    from cloudsig.data.generator import object_seed
    from cloudsig.data.io import PointCloud, load_geometry, validate_mesh, validate_points

    entries = _chosen_entries(dataset)
    rows: list[dict[str, Any]] = []
    excluded: list[dict[str, str]] = []
    for entry in entries:
        try:
            _check_utf8_name(entry.path)
            geometry = load_geometry(entry.path, dataset["units"], max_bytes=max_file_bytes(dataset))
            if isinstance(geometry, PointCloud):
                validate_points(geometry.points, str(entry.path))
                n_vertices, n_faces, source = len(geometry.points), 0, "cloud"
            else:
                validate_mesh(geometry, str(entry.path))
                n_vertices, n_faces, source = len(geometry.vertices), len(geometry.faces), "mesh"
        except BadInputError as error:
            if dataset["on_bad_object"] == "fail":
                raise
            excluded.append(
                {"object_id": entry.object_id, "path": printable_path(entry.path), "reason": error.reason}
            )
            continue
        rows.append(
            {
                "object_id": entry.object_id,
                "class": entry.class_name,
                "source": source,
                "seed": object_seed(global_seed, entry.object_id),
                "n_vertices": n_vertices,
                "n_faces": n_faces,
                "split": entry.split,
                "path": str(entry.path),
            }
        )
    if not rows:
        raise BadInputError(str(dataset["root"]), "no usable object found")
    return rows, excluded


def _chosen_entries(dataset: Mapping[str, Any]) -> list[Any]:
    """The files of a folder dataset that its configuration selects, in the scan's order."""
    from cloudsig.data.io import DEFAULT_EXTENSIONS, scan_dataset

    entries = scan_dataset(dataset["root"], tuple(dataset.get("extensions") or DEFAULT_EXTENSIONS))
    return _filter_entries(entries, dataset.get("classes"), dataset.get("max_per_class"))


def folder_objects(dataset: Mapping[str, Any], global_seed: int) -> list[dict[str, Any]]:
    """The objects of a folder dataset as listed, without loading a file (cheap: a directory
    scan), so the per-object jobs can be planned before the manifest validates the files.

    Rows hold ``object_id``, ``class``, ``split``, ``seed`` and ``path``, equal to the
    manifest's for every object the manifest keeps. A file whose name is not valid UTF-8, and a
    name that is not a regular file (a FIFO, socket or device), are left out here; the manifest
    lists them as excluded (or, in ``fail`` mode, stops on them).
    """
    from cloudsig.data.generator import object_seed

    rows = []
    for entry in _chosen_entries(dataset):
        if not entry.regular:
            continue
        try:
            _check_utf8_name(entry.path)
        except BadInputError:
            continue
        rows.append(
            {
                "object_id": entry.object_id,
                "class": entry.class_name,
                "split": entry.split,
                "seed": object_seed(global_seed, entry.object_id),
                "path": str(entry.path),
            }
        )
    return rows


def printable_path(path: str | Path) -> str:
    """``path`` as UTF-8-safe text: undecodable bytes of a file name appear as ``\\xNN``."""
    return os.fsencode(path).decode("utf-8", errors="backslashreplace")


def _check_utf8_name(path: Path) -> None:
    """Refuse a path that is not valid UTF-8: the manifest, the job parameters and Snakemake's
    own records are UTF-8 text, so such a file cannot be tracked (rename it)."""
    try:
        str(path).encode("utf-8")
    except UnicodeEncodeError:
        raise BadInputError(printable_path(path), "file name is not valid UTF-8; rename the file") from None


def _filter_entries(entries: Sequence[Any], classes: Iterable[str] | None, max_per_class: int | None) -> list[Any]:
    """Keep the listed classes and at most ``max_per_class`` objects per (class, split), in the
    scan's sorted order, so a held-out split keeps its share when a dataset is capped."""
    keep = set(classes) if classes else None
    counts: dict[tuple[str, str], int] = {}
    chosen = []
    for entry in entries:
        if keep is not None and entry.class_name not in keep:
            continue
        group = (entry.class_name, entry.split)
        counts[group] = counts.get(group, 0) + 1
        if max_per_class is None or counts[group] <= max_per_class:
            chosen.append(entry)
    return chosen


def write_table(rows: Sequence[Mapping[str, Any]], columns: Sequence[str], path: str | Path) -> None:
    """Write rows as a tab-separated table with a header, atomically."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(columns), delimiter="\t", lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    atomic_write_text(path, buffer.getvalue())


def read_table(path: str | Path) -> list[dict[str, str]]:
    """Read a table written by :func:`write_table`."""
    with open(path, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle, delimiter="\t"))

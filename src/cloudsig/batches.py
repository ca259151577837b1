"""Stable batches of objects: the unit of one per-object workflow job.

A process start costs more than a few objects' features, so the per-object stages compute
objects in batches, one process per batch, each object still getting its own output files.
Batches must be *stable*: adding or removing one object must change the batch it falls in (and
rarely a neighbour or two), never shift the membership of every later batch the way fixed-size
chunks of a sorted list would.

The partition is content-defined, as in content-defined chunking of files (rsync, Borg): the
objects are sorted, and a batch ends after an object whose id hashes to a boundary. Whether an
id is a boundary depends only on the id itself, so an insertion or a deletion moves no boundary
except, through the size limits, those of the next few batches (measured on 4 800 ids at
``n = 25``: one changed batch in 85 % of edits, at most four). A batch holds at least
``m = ceil(n / 2)`` objects (unless the list ends) and at most ``2 n``; from the ``m``-th on,
each object ends its batch with probability ``1 / (n - m + 1)``, so batches average about ``n``
objects.
"""

from __future__ import annotations

import hashlib
import re
import time
from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TextIO

from cloudsig.progress import Progress, duration


@dataclass(frozen=True)
class ObjectBatch:
    """One batch: its name (a valid rule-name suffix, stable while its first object stays) and
    its object ids, sorted."""

    name: str
    objects: tuple[str, ...]

    @property
    def membership(self) -> str:
        """A short hash of the batch's object ids: the batch's index files carry it in their
        name, so a batch that gains or loses an object has a new index that someone asks for
        (Snakemake does not re-run a job for a new output that no rule requests)."""
        return hashlib.blake2b("\n".join(self.objects).encode("utf-8"), digest_size=4).hexdigest()


def _boundary_draw(object_id: str) -> int:
    """A uniform 64-bit integer fixed by the id alone (not by Python's salted ``hash``)."""
    return int.from_bytes(hashlib.blake2b(object_id.encode("utf-8"), digest_size=8).digest(), "big")


def _ends_batch(object_id: str, size: int, objects_per_job: int) -> bool:
    minimum = -(-objects_per_job // 2)
    if size >= 2 * objects_per_job:
        return True
    if size < minimum:
        return False
    chance = 1.0 / (objects_per_job - minimum + 1)
    return _boundary_draw(object_id) < chance * 2**64


def batch_name(first_object: str) -> str:
    """``b_<first object>``, with characters other than letters, digits and ``_`` replaced."""
    return "b_" + re.sub(r"[^A-Za-z0-9_]", "_", first_object)


def scaled_objects_per_job(n_objects: int, objects_per_job: int, max_batches: int | None) -> int:
    """``objects_per_job`` doubled until ``n_objects`` make at most ``max_batches`` batches.

    Snakemake plans one rule per batch and stage, and planning costs it milliseconds a rule, so
    a 50 000-object dataset at 25 objects a job (4 000 rules) takes half a minute to plan.
    Doubling (not ``n / max_batches``) keeps the batches of a growing dataset stable until its
    size doubles past the limit. ``max_batches`` None: no limit.
    """
    size = int(objects_per_job)
    if max_batches is None:
        return size
    while n_objects > size * int(max_batches):
        size *= 2
    return size


def batch_objects(object_ids: Iterable[str], objects_per_job: int) -> list[ObjectBatch]:
    """Partition ``object_ids`` into stable batches of about ``objects_per_job`` objects.

    ``objects_per_job = 1`` gives one batch per object. Names are unique: a name that two
    batches would share (ids that differ only in replaced characters) gets its batch's position.
    """
    if objects_per_job < 1:
        raise ValueError(f"objects_per_job must be at least 1, got {objects_per_job}")
    groups: list[list[str]] = []
    current: list[str] = []
    for object_id in sorted(set(object_ids)):
        current.append(object_id)
        if objects_per_job == 1 or _ends_batch(object_id, len(current), objects_per_job):
            groups.append(current)
            current = []
    if current:
        groups.append(current)
    names = [batch_name(group[0]) for group in groups]
    clashes = {name for name, count in Counter(names).items() if count > 1}
    return [
        ObjectBatch(f"{name}_{position}" if name in clashes else name, tuple(group))
        for position, (name, group) in enumerate(zip(names, groups))
    ]


def run_batch(
    object_ids: Sequence[str],
    compute: Callable[[str], None],
    exclude: Callable[[str, str], None],
    on_bad_object: str,
    log: TextIO | None = None,
) -> list[str]:
    """Compute every object of a batch in this process, each on its own.

    ``compute(object_id)`` writes the object's outputs; a :class:`BadInputError` it raises
    concerns that object only. With ``on_bad_object="skip"`` the object is handed to
    ``exclude(object_id, reason)`` (which writes its excluded record) and the batch goes on. With
    ``"fail"`` the batch still computes its other objects (their cached work survives the failed
    job), then raises :class:`BadObjectsError` naming every bad object. Each object's line in
    ``log`` says its place, its time and the estimated time left. Returns the excluded ids.
    """
    from cloudsig.errors import BadInputError, BadObjectsError

    failures: list[tuple[str, str]] = []
    progress = Progress("batch", len(object_ids), "object")
    for object_id in object_ids:
        began = time.perf_counter()
        status = "done"
        try:
            compute(object_id)
        except BadInputError as error:
            failures.append((object_id, str(error)))
            status = "bad"
            if on_bad_object == "skip":
                exclude(object_id, error.reason)
                status = f"excluded ({error.reason})"
        seconds = time.perf_counter() - began
        tick = progress.tick()
        if log is not None:
            print(f"[{tick.done}/{tick.total}] {object_id}: {status} in {seconds:.2f} s; "
                  f"about {duration(tick.left_s)} left", file=log, flush=True)
    if failures and on_bad_object == "fail":
        raise BadObjectsError(failures)
    return [object_id for object_id, _ in failures]


def write_batch_index(path: str, batch: str, outputs: Mapping[str, str]) -> None:
    """Write a batch's index: its name and, per object in order, the file it wrote.

    Rules that read every object's file of a large dataset take the indexes as input (one file a
    batch, not one an object), which keeps Snakemake's DAG small: tens of thousands of objects
    plan in seconds.
    """
    import json

    from cloudsig.atomic import atomic_write_text

    atomic_write_text(path, json.dumps({"batch": batch, "objects": dict(outputs)}, indent=1))


def indexed_files(index_paths: Iterable[str]) -> list[str]:
    """The per-object files the batch indexes list, in the indexes' order (objects sorted)."""
    import json

    files: list[str] = []
    for path in index_paths:
        with open(path, encoding="utf-8") as handle:
            files += list(json.load(handle)["objects"].values())
    return files


def write_progress_plan(path: str, stages: Mapping[str, Mapping[str, int]]) -> None:
    """Record, when a run starts, each per-object stage's batch index files and their object
    counts, with the start time: what :func:`progress_line` reads to say how far the stage is."""
    import json

    from cloudsig.atomic import atomic_write_text

    atomic_write_text(path, json.dumps({"started": time.time(), "stages": {s: dict(b) for s, b in stages.items()}}))


def progress_line(plan_path: str, stage: str) -> str | None:
    """``"<stage>: 125/300 objects (42 %), about 1 min 40 s left"`` from the run's progress
    plan and the batch indexes written so far; None when there is no plan (a job run outside a
    workflow that recorded one). The time left extrapolates the objects this run has done."""
    import json
    import os

    try:
        with open(plan_path, encoding="utf-8") as handle:
            plan = json.load(handle)
        batches = plan["stages"][stage]
    except (OSError, ValueError, KeyError):
        return None
    started = float(plan["started"])
    total = sum(batches.values())
    done = done_now = 0
    for index, count in batches.items():
        try:
            modified = os.stat(index).st_mtime
        except OSError:
            continue
        done += count
        done_now += count if modified >= started else 0
    elapsed = time.time() - started
    line = f"{stage}: {done}/{total} objects ({100 * done / max(total, 1):.0f} %)"
    if done_now and done < total:
        line += f", about {duration((total - done) * elapsed / done_now)} left"
    return line

"""Batches of the per-object jobs: a partition, of the promised sizes, stable under one added or
removed object; a batch's bad object in skip and fail mode."""

from __future__ import annotations

import io
import math

import numpy as np
import pytest

from cloudsig.batches import batch_objects, run_batch
from cloudsig.errors import BadInputError, BadObjectsError

IDS = [f"class_{c:02d}_{i:04d}" for c in range(40) for i in range(120)]  # 4 800 ids


def memberships(batches):
    return {batch.objects for batch in batches}


@pytest.mark.parametrize("per_job", [1, 2, 7, 25, 50])
def test_batches_partition_the_sorted_ids(per_job):
    batches = batch_objects(reversed(IDS), per_job)
    flat = [object_id for batch in batches for object_id in batch.objects]
    assert flat == sorted(IDS)
    sizes = [len(batch.objects) for batch in batches]
    assert max(sizes) <= 2 * per_job
    assert min(sizes[:-1]) >= math.ceil(per_job / 2)
    assert len({batch.name for batch in batches}) == len(batches)
    assert all(batch.name.isidentifier() for batch in batches)


@pytest.mark.parametrize("per_job", [10, 25, 50])
def test_batches_average_the_requested_size(per_job):
    mean = len(IDS) / len(batch_objects(IDS, per_job))
    assert 0.8 * per_job <= mean <= 1.2 * per_job


def test_one_object_per_job_gives_singletons():
    assert [b.objects for b in batch_objects(["b", "a", "c"], 1)] == [("a",), ("b",), ("c",)]


def test_an_added_or_removed_object_changes_only_batches_next_to_it():
    """Fixed-size chunks of the sorted list would change every batch after the edit; here the
    changed batches lie within a few batches of the edit, and are one batch in most edits."""
    per_job = 25
    rng = np.random.default_rng(0)
    before = memberships(batch_objects(IDS, per_job))
    changed_counts = []
    for position in rng.choice(len(IDS), size=60, replace=False):
        added = IDS[:position] + [IDS[position] + "_new"] + IDS[position:]
        removed = IDS[:position] + IDS[position + 1 :]
        for changed in (added, removed):
            lost = before - memberships(batch_objects(changed, per_job))
            changed_counts.append(len(lost))
            near = set(IDS[max(0, position - 6 * per_job) : position + 6 * per_job])
            assert all(set(batch) <= near for batch in lost), position
    assert max(changed_counts) <= 5
    assert np.mean(changed_counts) <= 1.5


def test_names_that_clash_after_sanitizing_stay_unique():
    batches = batch_objects(["a-b", "a_b"], 1)
    assert len({b.name for b in batches}) == 2


def test_objects_per_job_below_one_is_refused():
    with pytest.raises(ValueError, match="objects_per_job"):
        batch_objects(IDS, 0)


def _computer(bad: set[str], done: list[str]):
    def compute(object_id: str) -> None:
        if object_id in bad:
            raise BadInputError(f"{object_id}.ply", "degenerate cloud")
        done.append(object_id)

    return compute


def test_skip_mode_excludes_the_bad_object_and_keeps_the_others():
    done, excluded, log = [], [], io.StringIO()
    result = run_batch(["a", "b", "c"], _computer({"b"}, done), lambda o, r: excluded.append((o, r)), "skip", log)
    assert result == ["b"] and done == ["a", "c"] and excluded == [("b", "degenerate cloud")]
    lines = log.getvalue().splitlines()
    assert lines[0].startswith("[1/3] a: done") and "excluded (degenerate cloud)" in lines[1]
    assert lines[2].startswith("[3/3] c: done") and lines[2].endswith("about 0 s left")


def test_fail_mode_finishes_the_batch_then_names_every_bad_object():
    done, excluded = [], []
    with pytest.raises(BadObjectsError) as caught:
        run_batch(["a", "b", "c", "d"], _computer({"b", "d"}, done), lambda o, r: excluded.append(o), "fail")
    assert done == ["a", "c"] and excluded == []
    message = str(caught.value)
    assert message == "2 bad object(s): b: b.ply: degenerate cloud; d: d.ply: degenerate cloud"
    assert "\n" not in message


def test_other_errors_are_not_taken_for_bad_objects():
    def compute(object_id: str) -> None:
        raise RuntimeError("a bug")

    with pytest.raises(RuntimeError, match="a bug"):
        run_batch(["a"], compute, lambda o, r: None, "skip")


def test_the_parse_time_listing_agrees_with_the_manifest(tmp_path):
    """Batches are planned from a directory listing (no file read); its rows must be the
    manifest's for every object the manifest keeps, and a bad file is still listed."""
    from cloudsig.data.dataset import folder_manifest, folder_objects
    from cloudsig.data.generator import generate_object
    from cloudsig.data.io import write_ply_mesh

    for class_name, split in (("chair", "train"), ("chair", "test"), ("mug", "train")):
        (tmp_path / class_name / split).mkdir(parents=True, exist_ok=True)
        write_ply_mesh(tmp_path / class_name / split / f"{class_name}_{split}.ply", generate_object(class_name, 3))
    (tmp_path / "mug" / "train" / "broken.ply").write_bytes(b"not a ply")
    dataset = {"root": str(tmp_path), "units": "m", "on_bad_object": "skip"}
    listed = {row["object_id"]: row for row in folder_objects(dataset, 5)}
    rows, excluded = folder_manifest(dataset, 5)
    assert [e["object_id"] for e in excluded] == ["mug__broken"] and "mug__broken" in listed
    assert len(listed) == len(rows) + 1
    for row in rows:
        assert {key: row[key] for key in listed[row["object_id"]]} == listed[row["object_id"]]


def test_a_large_dataset_doubles_the_batch_size_until_it_fits_the_batch_limit():
    from cloudsig.batches import scaled_objects_per_job

    assert scaled_objects_per_job(300, 25, 500) == 25
    assert scaled_objects_per_job(12_500, 25, 500) == 25  # exactly 500 batches of 25
    assert scaled_objects_per_job(12_501, 25, 500) == 50
    assert scaled_objects_per_job(50_000, 25, 500) == 100
    assert scaled_objects_per_job(50_000, 25, None) == 25
    # stable while the dataset grows: the same size from 25 001 to 50 000 objects
    assert {scaled_objects_per_job(n, 25, 500) for n in range(25_001, 50_001, 997)} == {100}

"""The plan of a run (cloudsig.plan): objects, batches, cost model, priorities and targets,
checked without Snakemake on the default configuration (conftest's ``default_config``), the
small one and a folder dataset with a train/test split."""

from __future__ import annotations

import copy
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from cloudsig import plan
from cloudsig.catalog.descriptors import VECTOR_NAMES
from cloudsig.catalog.layout import RESULTS
from cloudsig.plan import figures as figplan
from cloudsig.plan import priorities, targets

ROOT = Path(__file__).resolve().parents[1]


def _merged(base: dict, overlay: dict) -> dict:
    """``overlay`` over ``base``, section by section (as Snakemake merges --configfile)."""
    out = copy.deepcopy(base)
    for key, value in overlay.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merged(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


@pytest.fixture(scope="module")
def small_config(default_config) -> dict:
    return _merged(default_config, yaml.safe_load((ROOT / "tests/configs/small.yaml").read_text(encoding="utf-8")))


@pytest.fixture()
def folder_config(default_config, tmp_path) -> dict:
    """A folder dataset of 3 classes with train/ and test/ folders (files are listed, not read)."""
    for class_name in ("chair", "desk", "sofa"):
        for split, count in (("train", 3), ("test", 2)):
            folder = tmp_path / class_name / split
            folder.mkdir(parents=True)
            for i in range(count):
                (folder / f"{class_name}_{split}_{i}.xyz").write_text("0 0 0\n1 0 0\n0 1 0\n")
    dataset = {"kind": "folder", "root": str(tmp_path), "extensions": [".xyz"], "on_bad_object": "skip"}
    return _merged(default_config, {"dataset": dataset, "evaluation": {"protocol": "holdout"}})


# ------------------------------------------------------------------ objects and batches


def test_the_default_plan_has_the_300_generated_objects_on_their_meshes(default_config):
    objects = plan.listed_objects(default_config)
    assert len(objects) == 300
    row = objects["chair_001"]
    assert row["class"] == "chair" and row["split"] == "all"
    assert row["path"] == RESULTS.mesh.format(object="chair_001")
    assert not plan.has_holdout(objects)


def test_a_folder_dataset_is_listed_with_its_split(folder_config):
    objects = plan.listed_objects(folder_config)
    assert len(objects) == 15
    assert {row["split"] for row in objects.values()} == {"train", "test"}
    assert all(Path(row["path"]).is_file() for row in objects.values())
    assert plan.has_holdout(objects)


def _changed_batches(before, after) -> set:
    return {b.objects for b in before} ^ {b.objects for b in after}


@pytest.mark.parametrize("edit", ["add", "remove"])
def test_batches_stay_stable_when_one_object_comes_or_goes(default_config, edit):
    ids = sorted(plan.listed_objects(default_config))
    per_job, batches = plan.object_batches(ids, default_config["execution"])
    assert per_job == 25 and sorted(o for b in batches for o in b.objects) == ids
    changed = []
    for k in range(0, len(ids), 7):
        edited = ids + [ids[k] + "_extra"] if edit == "add" else ids[:k] + ids[k + 1:]
        _, after = plan.object_batches(edited, default_config["execution"])
        changed.append(len({b for b in _changed_batches(batches, after) if b in {x.objects for x in batches}}))
    # the edited object's batch changes; its neighbours rarely (never every later batch)
    assert min(changed) >= 1 and max(changed) <= 4
    assert sum(c == 1 for c in changed) >= len(changed) // 2


def test_objects_per_job_doubles_until_the_batches_fit_the_limit():
    ids = [f"obj_{i:04d}" for i in range(300)]
    per_job, batches = plan.object_batches(ids, {"objects_per_job": 1, "max_batches": 100})
    assert per_job == 4  # 1 -> 2 -> 4: 300 objects fit 100 batches of 4, not of 2
    assert all(len(b.objects) <= 2 * per_job for b in batches)
    per_job, batches = plan.object_batches(ids, {"objects_per_job": 1})  # default limit: 500
    assert per_job == 1 and len(batches) == 300


def test_the_batch_runtime_grows_with_objects_and_points():
    assert plan.batch_runtime(0, 10_000) == 5  # the process start and latencies
    assert plan.batch_runtime(25, 10_000) == 5 + 50 // 60
    assert plan.batch_runtime(100, 10_000) == 5 + 200 // 60
    assert plan.batch_runtime(30, 50_000) == 5 + 300 // 60  # 10 s an object at 50 000 points
    assert plan.batch_runtime(100, 1_500) == plan.batch_runtime(100, 10_000)  # 2 s an object at least
    assert plan.batch_runtime(50, 20_000) > plan.batch_runtime(50, 10_000)


def test_the_sample_is_spread_over_classes_and_deterministic(small_config):
    rows = plan.listed_objects(small_config)
    picked = plan.sample_objects(rows, 6, small_config["seed"])
    assert picked == sorted(picked) and len(picked) == 6
    assert {rows[o]["class"] for o in picked} == set(small_config["dataset"]["classes"])  # one a class first
    assert plan.sample_objects(dict(reversed(list(rows.items()))), 6, small_config["seed"]) == picked
    assert plan.sample_objects(rows, 100, 0) == sorted(rows)  # more than there are: all of them


def test_stability_parts_hold_about_one_batch_of_recomputations():
    picked = [f"o{i:03d}" for i in range(100)]
    parts = plan.stability_parts(picked, objects_per_job=25, n_repeats=3)
    assert [len(p) for p in parts] == [8] * 12 + [4]  # 25 // 3 objects a part
    assert [o for p in parts for o in p] == picked
    assert [len(p) for p in plan.stability_parts(picked[:3], 2, 5)] == [1, 1, 1]  # at least one
    assert plan.stability_parts([], 25, 3) == []


def test_the_files_digest_follows_a_files_size_and_time(tmp_path):
    a, b = tmp_path / "a.xyz", tmp_path / "b.xyz"
    a.write_text("0 0 0\n")
    b.write_text("1 1 1\n")
    first = plan.files_digest([str(a), str(b)])
    assert plan.files_digest([str(a), str(b)]) == first
    os.utime(b, ns=(b.stat().st_atime_ns, b.stat().st_mtime_ns + 10**9))
    assert plan.files_digest([str(a), str(b)]) != first
    _, batches = plan.object_batches(["a", "b", "c"], {"objects_per_job": 1})
    listing = plan.listing_digest(batches, lambda batch: "x")
    assert plan.listing_digest(batches, lambda batch: "x") == listing
    assert plan.listing_digest(batches, lambda batch: "y" if batch.objects == ("b",) else "x") != listing


def test_the_manifest_is_read_again_once_rewritten(tmp_path):
    from cloudsig.data.dataset import write_table

    path = tmp_path / "manifest.tsv"
    write_table([{"object_id": "a", "class": "chair"}], ["object_id", "class"], path)
    assert plan.read_manifest(path) == {"a": {"object_id": "a", "class": "chair"}}
    write_table([{"object_id": "b", "class": "desk"}], ["object_id", "class"], path)
    os.utime(path, ns=(path.stat().st_atime_ns, path.stat().st_mtime_ns + 10**9))
    assert list(plan.read_manifest(path)) == ["b"]


def test_the_config_digest_ignores_the_sections_that_decide_no_model(default_config):
    digest = plan.config_digest(default_config)
    assert plan.config_digest(_merged(default_config, {"figures": {"style": {"dpi": 300}}})) == digest
    assert plan.config_digest(_merged(default_config, {"stability": {"n_repeats": 9}})) == digest
    assert plan.config_digest(_merged(default_config, {"seed": default_config["seed"] + 1})) != digest


# ------------------------------------------------------------------ priorities


def test_the_long_jobs_go_first_and_the_reports_last(default_config):
    study = priorities.STUDY_PRIORITY
    matrix = study + priorities.LONG_JOB_SHARE["matrix"]
    stacking_base = study + priorities.LONG_JOB_SHARE["stacking_base_layer"]
    run = priorities.model_run_priority
    rates = default_config["ablation"]["sampling_rates"]
    ablation = [priorities.ablation_priority(f"rate{r:g}", rates) for r in sorted(rates)]
    assert matrix > stacking_base > run("bagging_mlp") == run("boosting_mlp") == priorities.impact_priority("subtraction")
    assert run("boosting_mlp") > run("mlp") > run("bagging_tree") == run("boosting_forest") > study
    assert run("tree") == run("forest") == run("stacking_mlp") == priorities.impact_priority("singleton") == study
    assert study > ablation[-1] > ablation[0] >= 1 > 0  # the costliest population first, reports after the study
    assert ablation == sorted(ablation) and max(ablation) < 2


def test_every_model_of_the_catalogue_has_a_priority_of_the_study():
    from cloudsig.catalog.models import MODELS

    for model in MODELS:
        assert priorities.STUDY_PRIORITY <= priorities.model_run_priority(model) < priorities.STUDY_PRIORITY + 1


# ------------------------------------------------------------------ targets


def _slots(config):
    objects = plan.listed_objects(config)
    return figplan.example_slots(figplan.example_classes(config), objects, config["dataset"]["kind"] == "synthetic")


def test_the_targets_of_a_synthetic_run(default_config):
    groups = plan.rule_targets(default_config, False, _slots(default_config))
    assert tuple(groups) == targets.GROUPS
    assert groups["dataset"] == [RESULTS.manifest, RESULTS.excluded, RESULTS.contact_sheet("png")]
    assert groups["features"] == [
        *(RESULTS.matrix(ext).format(vector=v) for v in VECTOR_NAMES for ext in ("parquet", "arff")),
        RESULTS.invariance,
    ]
    vectors = default_config["learning"]["vectors"]
    assert len(groups["learning"]) == 2 + 4 * len(vectors)
    assert RESULTS.impact_table.format(vector=vectors[0], analysis="singleton") in groups["learning"]
    assert groups["recognizer"] == []  # recognizer.choice none
    assert RESULTS.stability("figure") in groups["stability"] and RESULTS.ablation("png") in groups["ablation"]
    figures = groups["figures"]
    assert len(figures) == len(set(figures))
    assert RESULTS.config_used in figures and RESULTS.summary("html") in figures
    assert any("decision_trees" in f for f in figures)  # the tree is among the models


def test_the_targets_of_a_folder_dataset_with_a_split(folder_config, small_config):
    objects = plan.listed_objects(folder_config)
    holdout = plan.has_holdout(objects)
    groups = plan.rule_targets(folder_config, holdout, _slots(folder_config))
    for v in VECTOR_NAMES:
        assert RESULTS.matrix("train.arff").format(vector=v) in groups["features"]
        assert RESULTS.matrix("test.arff").format(vector=v) in groups["features"]
    assert set(targets.matrix_outputs(True)) == {"parquet", "arff", "excluded", "train_arff", "test_arff"}
    assert set(targets.matrix_outputs(False)) == {"parquet", "arff", "excluded"}
    # a folder dataset gets every configured example (absent ones get placeholders) ...
    assert [c for _, c in _slots(folder_config)] == figplan.example_classes(folder_config)
    # ... the embedded one only the classes present (small: chair, clip, glass_bottle)
    assert [c for _, c in _slots(small_config)] == ["chair", "clip", "glass_bottle"]
    synthetic = plan.rule_targets(small_config, False, _slots(small_config))
    assert len(synthetic["figures"]) < len(groups["figures"])
    assert synthetic["recognizer"] == [RESULTS.recognizer_model, RESULTS.recognizer_report,
                                       RESULTS.recognizer_reliability]  # choice: auto


def test_a_run_without_the_tree_has_no_decision_tree_table(default_config):
    config = _merged(default_config, {"learning": {"models": ["forest", "mlp"]}})
    figures = plan.rule_targets(config, False, _slots(config))["figures"]
    assert not any("decision_trees" in f for f in figures)
    assert figplan.table_names(["forest"]) == [t for t in figplan.table_names(["tree"]) if t != "decision_trees"]


def test_model_run_inputs_add_the_shared_base_layer_for_stacking():
    assert set(targets.model_run_inputs("fourier_polynomial", "tree")) == {"matrix"}
    inputs = targets.model_run_inputs("fourier_polynomial", "stacking_mlp")
    assert inputs["base_layers"] == RESULTS.stacking_base.format(vector="fourier_polynomial")
    assert targets.ablation_populations([0.5, 2.0]) == ["rate0.5", "rate2"]


# ------------------------------------------------------------------ figures


def test_the_example_inputs_follow_the_manifest():
    rows = {"chair_002": {"class": "chair"}, "chair_001": {"class": "chair"}, "mug_001": {"class": "mug"}}
    examples = figplan.ExampleInputs(lambda: rows, [(0, "boot"), (1, "chair")])
    assert examples.objects() == {"chair": "chair_001"}
    assert examples.clouds(None) == {"cloud.chair": RESULTS.cloud.format(object="chair_001")}
    assert [p["object_id"] for p in examples.params(None)] == [None, "chair_001"]
    assert examples.symmetry_title(None) == "chair (chair_001)"
    assert figplan.ExampleInputs(lambda: rows, [(0, "boot")]).symmetry_object() == "chair_001"  # first object


def test_the_report_entries_of_figures_and_tables():
    files = figplan.table_files("classes")
    assert isinstance(files["html"], figplan.Reported) and files["html"].caption == "table_classes"
    assert all(isinstance(files[ext], str) for ext in files if ext != "html")
    confusion = figplan.confusion_files(["fourier_polynomial"])
    assert confusion["png"][0].labels == {"figure": "X.1", "vector": "fourier_polynomial"}
    assert confusion["pdf"][0].endswith(".pdf")


def test_importing_the_plan_loads_no_heavy_library():
    code = ("import sys, cloudsig.plan, cloudsig.plan.figures; "
            "print(sorted(m for m in ('numpy', 'scipy', 'sklearn', 'pandas', 'snakemake') if m in sys.modules))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "[]"

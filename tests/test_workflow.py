"""The workflow end to end on the small configuration, in a temporary copy of the repository.

One run (6 classes x 4 objects, 1 500 points; a copy of the session's ``small_workflow_run``)
feeds the checks: the DAG, every stage's outputs, "nothing to be done" on a second run, and a
partial re-run after one descriptor's parameters change.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml
from workflow_copy import clone_run, copy_workflow

pytestmark = pytest.mark.slow

SMALL = "tests/configs/small.yaml"


def snakemake(workdir: Path, *args: str, timeout: int = 600) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "snakemake", "-j2", *args, "--configfile", SMALL]
    result = subprocess.run(command, cwd=workdir, capture_output=True, text=True, timeout=timeout)
    if result.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(args)} failed:\n{result.stdout[-4000:]}\n{result.stderr[-4000:]}")
    return result


@pytest.fixture(scope="module")
def workdir(tmp_path_factory, small_workflow_run) -> Path:
    """This module's own copy of the session's small run (its tests change files and re-run)."""
    return clone_run(small_workflow_run, tmp_path_factory.mktemp("workflow") / "run")


def job_counts(stdout: str) -> dict[str, int]:
    """``rule -> jobs`` from ``snakemake -n --quiet rules``."""
    return {line.split()[0]: int(line.split()[1]) for line in stdout.splitlines()
            if len(line.split()) == 2 and line.split()[1].isdigit()}


def test_default_dry_run_plans_300_objects_in_batches(repo_root, tmp_path):
    from cloudsig.batches import batch_objects
    from cloudsig.data.generator import dataset_plan

    copy_workflow(tmp_path, with_tests=False)
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "-j2", "--quiet", "rules"],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
    )
    assert result.returncode == 0, result.stderr
    counts = job_counts(result.stdout)
    config = yaml.safe_load((repo_root / "config.yaml").read_text())
    plan = dataset_plan(config["seed"], scan_fraction=config["dataset"]["scan_fraction"])
    batches = batch_objects([spec.object_id for spec in plan], config["execution"]["objects_per_job"])
    assert len(plan) == 300 and 6 <= len(batches) <= 24
    for stage in ("cloud", "features"):
        assert {rule: n for rule, n in counts.items() if rule.startswith(f"{stage}_b_")} == {
            f"{stage}_{batch.name}": 1 for batch in batches
        }
    assert counts["model_run"] == 24
    assert counts["stacking_base_layer"] == 2  # one per vector, shared by its 3 stacking runs


def test_snakemake_lint_is_clean(repo_root, tmp_path):
    """Every rule has its conda environment, log and so on; no rule module holds functions."""
    copy_workflow(tmp_path, with_tests=False)
    result = subprocess.run([sys.executable, "-m", "snakemake", "--lint"], cwd=tmp_path,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0 and "Lints for" not in result.stdout + result.stderr, result.stdout[-3000:]


def test_stages_produce_their_outputs(workdir):
    results = workdir / "results"
    manifest = pd.read_csv(results / "dataset/manifest.tsv", sep="\t")
    assert len(manifest) == 24 and set(manifest["source"]) <= {"cad", "scan"}
    assert (manifest["source"] == "scan").sum() == 6
    assert (results / "dataset/contact_sheet.png").stat().st_size > 10_000
    assert len(list((results / "clouds").glob("*.ply"))) == 24
    from cloudsig.data.io import read_ply_comments

    (provenance,) = [c for c in read_ply_comments(results / "clouds/chair_001.ply") if c.startswith("cloudsig ")]
    provenance = json.loads(provenance[len("cloudsig "):])
    assert provenance["stage"] == "cloud" and provenance["cloud"]["n_points"] == 1500
    assert provenance["code"]["git"]
    document = json.loads((results / "features/chair_001.json").read_text())
    assert document["label"] == "chair" and document["code"]["cloudsig"]
    assert document["parameters"]["descriptors"]["A2"]["bins"] == 32
    for vector, n_attributes in (("fourier_polynomial", 203), ("gaussian_sinusoid_polynomial", 263)):
        frame = pd.read_parquet(results / f"matrices/{vector}.parquet")
        assert frame.shape == (24, 3 + n_attributes)
        assert (results / f"matrices/{vector}.arff").read_text().count("@ATTRIBUTE") == n_attributes + 1
    invariance = pd.read_csv(results / "reports/invariance.csv")
    assert {"none", "pca"} == set(invariance["align"])
    summary = pd.read_csv(results / "learning/summary.csv")
    assert len(summary) == 2 * 6 and summary["accuracy"].between(0, 1).all()
    for vector in ("fourier_polynomial", "gaussian_sinusoid_polynomial"):
        layers = pd.read_parquet(results / f"learning/stacking_base/{vector}.parquet")
        assert set(layers["fold"]) == {-1, 0, 1, 2, 3}  # the full fit and the 4 CV folds
        for model in ("stacking_tree", "stacking_mlp"):
            run = json.loads((results / f"learning/runs/{vector}/{model}.json").read_text())
            assert run["shared_base_layer"] and run["n_objects"] == 24
    best = json.loads((results / "impact/best_models.json").read_text())["best"]
    for vector in ("fourier_polynomial", "gaussian_sinusoid_polynomial"):
        rows = summary[summary["vector"] == vector]
        assert best[vector]["accuracy"] == pytest.approx(rows["accuracy"].max())
        for analysis in ("subtraction", "singleton"):
            table = pd.read_csv(results / f"impact/{vector}/{analysis}.csv")
            assert len(table) == 8
        assert (results / f"models/{vector}.skops").stat().st_size > 0


def test_the_run_shows_the_per_object_progress_and_ends_with_a_summary_line(workdir):
    log = (workdir / "first_run.log").read_text(encoding="utf-8")
    progress = re.findall(r"^features: (\d+)/24 objects \((\d+) %\)", log, flags=re.MULTILINE)
    assert progress and progress[-1] == ("24", "100")
    counts = [int(done) for done, _ in progress]
    assert counts == sorted(counts) and len(set(counts)) == len(counts)  # one line per batch, growing
    assert re.search(r"^clouds: 24/24 objects", log, flags=re.MULTILINE)
    assert re.search(r"^features: \d+/24 objects \(\d+ %\), about \d+", log, flags=re.MULTILINE)
    assert "cloudsig: 24/24 objects have features" in log


#: The rules of the reports on the method (workflow/rules/reports.smk and the invariance report).
REPORT_RULES = {"stability_part", "stability", "fig_stability", "invariance_object", "invariance",
                "ablation_population", "ablation", "fig_ablation"}


def job_priorities(log: str) -> list[tuple[str, str, float]]:
    """``(rule, wildcards, priority)`` of every job in a Snakemake log (0 where none is printed)."""
    jobs = []
    for block in re.split(r"^(?=(?:local)?rule \w+:$)", log, flags=re.MULTILINE):
        header = re.match(r"(?:local)?rule (\w+):$", block, flags=re.MULTILINE)
        if header is None:
            continue
        body = block.split("\n\n")[0]
        wildcards = re.search(r"^\s+wildcards: (.*)$", body, flags=re.MULTILINE)
        priority = re.search(r"^\s+priority: (\S+)$", body, flags=re.MULTILINE)
        jobs.append((header.group(1), wildcards.group(1) if wildcards else "",
                     float(priority.group(1)) if priority else 0.0))
    return jobs


def test_the_study_goes_before_the_reports_and_the_costliest_ablation_population_first(workdir):
    jobs = job_priorities((workdir / "first_run.log").read_text(encoding="utf-8"))
    study = {rule: p for rule, _, p in jobs if rule not in REPORT_RULES | {"all"}}
    assert {"features_b_car_001", "matrix", "model_run", "impact_analysis", "fig_models"} <= set(study)
    assert all(10 <= p < 11 for p in study.values())
    # within the study the long learning jobs first: the base layers, the network, the ensembles
    runs = {w.split("model=")[-1] if "model=" in w else "base layer": p
            for rule, w, p in jobs if rule in ("model_run", "stacking_base_layer")}
    assert runs["base layer"] > runs["mlp"] > runs["boosting_tree"] > runs["tree"] == 10
    assert {p for rule, _, p in jobs if rule == "matrix"} == {max(study.values())}  # each gates half the stage
    assert {p for rule, _, p in jobs if rule in REPORT_RULES - {"ablation_population"}} == {0.0}
    ablation = [(w, p) for rule, w, p in jobs if rule == "ablation_population"]
    assert len(ablation) == 2 and all(1 <= p < 2 for _, p in ablation)
    by_cost = sorted(ablation, key=lambda job: float(re.search(r"rate([0-9.]+)", job[0]).group(1)))
    assert [p for _, p in by_cost] == sorted(p for _, p in ablation)


@pytest.mark.parametrize("vector", ["fourier_polynomial", "gaussian_sinusoid_polynomial"])
def test_the_model_card_shows_the_summary_row_of_the_model_that_was_chosen(workdir, vector):
    model = workdir / f"results/models/{vector}.skops"
    result = subprocess.run([sys.executable, "-m", "cloudsig.cli", "info", str(model), "--json"],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    card = json.loads(result.stdout)
    summary = pd.read_csv(workdir / "results/learning/summary.csv")
    row = summary[(summary["vector"] == vector) & (summary["model"] == card["model"])].iloc[0]
    assert card["selection"]["accuracy"] == pytest.approx(row["accuracy"], abs=1e-6)
    assert card["selection"]["weighted_roc_auc"] == pytest.approx(row["weighted_roc_auc"], abs=1e-6)
    assert card["selection"]["protocol"] == "cv" and sum(card["classes"].values()) == card["n_training_objects"] == 24
    assert card["n_attributes"] == (203 if vector == "fourier_polynomial" else 263)
    text = subprocess.run([sys.executable, "-m", "cloudsig.cli", "info", str(model)],
                          capture_output=True, text=True, timeout=300).stdout
    assert f"accuracy {row['accuracy']:.4f}" in text


def test_stability_report_and_ablation(workdir):
    """Both signature reports are made; the ablation's own setting re-computes the run's
    descriptors exactly, so its tree scores what the run's tree scored."""
    reports = workdir / "results/reports"
    small = yaml.safe_load((workdir / SMALL).read_text())
    stability = pd.read_csv(reports / "stability.csv")
    assert {"gauss", "sin", "fourier", "poly"} <= set(stability["family"])
    shares = stability[["noise_share", "class_share"]]
    # NaN only for an attribute constant over every row: the gauss centres (fixed on the slice
    # grid) and any component switched off everywhere
    assert shares.notna().all(axis=1).mean() > 0.5
    assert shares.dropna().apply(lambda column: column.between(0, 1)).all(axis=None)
    groups = pd.read_csv(reports / "stability_groups.csv")
    assert len(groups[groups["descriptor"] == "D1"]) == 2  # gauss and fourier
    assert "Coefficient stability" in (reports / "stability.md").read_text()
    assert (reports / "stability.png").stat().st_size > 10_000
    ablation = pd.read_csv(reports / "ablation_population_bins.csv")
    grid = {(r, b) for r in small["ablation"]["sampling_rates"] for b in small["ablation"]["bins"]}
    assert set(zip(ablation["sampling_rate"], ablation["bins"])) == grid
    assert len(ablation) == 2 * len(grid) and (ablation["n_objects"] == 24).all()
    assert (ablation["feature_seconds_per_object"] > 0).all()
    population = json.loads((reports / "ablation/rate0.5.json").read_text())  # exact, unlike the CSV
    (own,) = [entry for entry in population["settings"] if entry["setting"] == population["run_setting"]]
    assert own["features_reused"] and len(own["rows"]) == 2
    for row in own["rows"]:
        run = json.loads((workdir / f"results/learning/runs/{row['vector']}/tree.json").read_text())
        assert row["accuracy"] == run["accuracy"]
    assert (reports / "ablation_population_bins.png").stat().st_size > 10_000


def test_figures_tables_summary_and_report(workdir):
    from cloudsig.reproduction import load_dissertation_numbers

    results = workdir / "results"
    assert (results / "figures/fig_5_8_all_accuracy.png").stat().st_size > 10_000
    assert (results / "figures/fig_3_1_instances_per_class.pdf").stat().st_size > 0
    summary = pd.read_csv(results / "report/summary.csv")
    assert len(summary) == len(load_dissertation_numbers())
    assert len(list((results / "tables").glob("table_*.md"))) >= 5
    subprocess.run(
        [sys.executable, "-m", "snakemake", "--report", "results/report.html", "--configfile", SMALL],
        cwd=workdir, check=True, capture_output=True, timeout=300,
    )
    assert (results / "report.html").stat().st_size > 100_000


def test_style_change_redraws_only_figures(workdir):
    overlay = workdir / "tests/configs/style.yaml"
    overlay.write_text("figures:\n  style: {dpi: 90, font_size: 9, cmap: viridis}\n")
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "-j2", "--quiet", "rules", "--configfile", SMALL, str(overlay)],
        cwd=workdir, capture_output=True, text=True, timeout=300,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    planned = {line.split()[0] for line in result.stdout.splitlines()
               if len(line.split()) == 2 and line.split()[1].isdigit()}
    planned -= {"all", "total", "figures"}
    assert planned and all(rule.startswith(("fig_", "table_", "config_used", "reproduction")) for rule in planned), planned


def planned_jobs(workdir: Path, *overlays: Path) -> list[tuple[str, str]]:
    """``(rule, wildcards)`` of every job a dry run with the overlays would run."""
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "-j2", "--configfile", SMALL, *map(str, overlays)],
        cwd=workdir, capture_output=True, text=True, timeout=300,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    jobs, rule = [], None
    for line in result.stdout.splitlines():
        words = line.split()
        if len(words) == 2 and words[0] in ("rule", "localrule", "checkpoint") and words[1].endswith(":"):
            rule = words[1][:-1]
            jobs.append((rule, ""))
        elif rule and line.strip().startswith("wildcards:"):
            jobs[-1] = (rule, line.split(":", 1)[1].strip())
    return jobs


def test_a_hyperparameter_change_reruns_only_the_models_that_read_it(workdir):
    """Each model run's params hold only its model's sections (cloudsig.catalog.models): the
    network's epochs re-run the network-based runs and the stacking base layer, and no tree,
    forest or attribute-selection job."""
    from cloudsig.catalog.models import MODELS

    config = yaml.safe_load((workdir / SMALL).read_text())
    mlp = dict(config["learning"]["hyperparameters"]["mlp"], epochs=config["learning"]["hyperparameters"]["mlp"]["epochs"] + 1)
    overlay = workdir / "tests/configs/epochs.yaml"
    overlay.write_text(yaml.safe_dump({"learning": {"hyperparameters": {"mlp": mlp}}}))
    jobs = planned_jobs(workdir, overlay)
    runs = {w for rule, w in jobs if rule == "model_run"}
    expected = {f"vector={v}, model={m}" for v in config["learning"].get("vectors", ["fourier_polynomial",
                "gaussian_sinusoid_polynomial"]) for m in config["learning"]["models"] if "mlp" in MODELS[m].sections}
    assert runs == expected, runs
    assert {rule for rule, _ in jobs} & {"attribute_selection", "matrix"} == set()
    assert not any(rule.startswith(("cloud_", "features_")) for rule, _ in jobs)
    assert sum(rule == "stacking_base_layer" for rule, _ in jobs) == 2
    tree_only = {f"vector={v}, model=tree" for v in ("fourier_polynomial", "gaussian_sinusoid_polynomial")}
    assert not runs & tree_only


def dry_run_rules(workdir: Path, env: dict) -> set[str]:
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "-j2", "--quiet", "rules", "--configfile", SMALL],
        cwd=workdir, capture_output=True, text=True, timeout=300, env=env,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    return set(job_counts(result.stdout)) - {"total", "all"}


def test_an_edit_reruns_only_what_it_decides(workdir):
    """Snakemake sees the code: each rule carries the digest of the modules it runs
    (cloudsig.provenance.code_digest). A fitting edit re-runs the features and what follows; a
    figure edit re-draws figures only; a claim-rule edit re-runs the summary only. Checked with a
    copy of the package on PYTHONPATH."""
    import os
    import shutil

    source = Path(__file__).resolve().parents[1] / "src"
    package = workdir / "src"
    shutil.copytree(source, package, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    env = {**os.environ, "PYTHONPATH": str(package)}
    try:
        assert dry_run_rules(workdir, env) == set()  # the same code, byte for byte
        fitting = package / "cloudsig/features/fitting/solver.py"
        original = fitting.read_text()
        fitting.write_text(original.replace("INNER_RCOND: float | None = 1e-6", "INNER_RCOND: float | None = 1e-2"))
        planned = dry_run_rules(workdir, env)
        assert {r for r in planned if r.startswith("features_b_")} and not {r for r in planned if r.startswith("cloud_")}
        assert "matrix" in planned and "model_run" in planned
        fitting.write_text(original)
        style = (package / "cloudsig/figures/style.py").read_text()
        with (package / "cloudsig/figures/style.py").open("a") as handle:
            handle.write("\nEXTRA_MARGIN = 0.1\n")
        planned = dry_run_rules(workdir, env)
        assert planned and all(r.startswith(("fig_", "table_", "contact_sheet", "config_used"))
                               for r in planned), planned  # the summary's verdicts are not re-judged
        (package / "cloudsig/figures/style.py").write_text(style)
        claims = package / "cloudsig/reproduction/claims_learning.py"
        claims.write_text(claims.read_text() + "\nEXTRA_NOTE = 'edited claim rule'\n")
        assert dry_run_rules(workdir, env) == {"reproduction_summary"}  # no figure is re-drawn
    finally:
        shutil.rmtree(package)


def test_second_run_has_nothing_to_do(workdir):
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "-j2", "--configfile", SMALL],
        cwd=workdir, capture_output=True, text=True, timeout=300,
    )
    assert "Nothing to be done" in result.stdout + result.stderr


def test_partial_rerun_after_one_descriptor_change(workdir):
    overlay = workdir / "tests/configs/a2_bins.yaml"
    overlay.write_text("descriptors:\n  A2: {sampling_rate: 0.5, bins: 40}\n")
    cache = workdir / "results/cache/descriptors/chair_001"
    before = {p.name: p.stat().st_mtime_ns for p in cache.iterdir()}
    matrix = workdir / "results/matrices/fourier_polynomial.parquet"
    old_matrix = pd.read_parquet(matrix)
    command = [sys.executable, "-m", "snakemake", "-j2", "results/matrices/fourier_polynomial.parquet",
               "--configfile", SMALL, str(overlay)]
    result = subprocess.run(command, cwd=workdir, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr[-3000:]
    document = json.loads((workdir / "results/features/chair_001.json").read_text())
    assert {d for d, e in document["features"]["descriptors"].items() if e["computed"]} == {"A2"}
    assert all((cache / name).stat().st_mtime_ns == mtime for name, mtime in before.items())
    new_matrix = pd.read_parquet(matrix)
    a2 = [c for c in new_matrix.columns if c.startswith("A2.")]
    others = [c for c in new_matrix.columns if c.startswith(("D1.", "T1.", "V2.", "poly."))]
    pd.testing.assert_frame_equal(new_matrix[others], old_matrix[others])
    assert not new_matrix[a2].equals(old_matrix[a2])


def test_one_objects_json_is_a_target_and_runs_only_its_batch(workdir):
    from cloudsig.batches import batch_objects

    ids = pd.read_csv(workdir / "results/dataset/manifest.tsv", sep="\t")["object_id"]
    (batch,) = [b for b in batch_objects(ids, 25) if "chair_001" in b.objects]
    target = workdir / "results/features/chair_001.json"
    target.unlink()
    planned = job_counts(snakemake(workdir, "-n", "results/features/chair_001.json", "--quiet", "rules").stdout)
    assert planned == {f"features_{batch.name}": 1, "total": 1}
    snakemake(workdir, "results/features/chair_001.json")
    document = json.loads(target.read_text())
    assert document["object_id"] == "chair_001"
    assert not any(entry["computed"] for entry in document["features"]["descriptors"].values())


WEKA_JAR = Path("/usr/share/java/weka.jar")


@pytest.mark.skipif(not WEKA_JAR.is_file(), reason="Weka is not installed (apt-get install default-jre-headless weka)")
@pytest.mark.parametrize("classifier", [["weka.classifiers.trees.J48", "-U"], ["weka.classifiers.trees.RandomForest", "-I", "10"]])
def test_real_weka_trains_on_the_exported_arff(workdir, classifier):
    """The matrices open in Weka's classifiers as they are (no STRING attribute), and Weka's
    3-fold cross-validation of J48 and RandomForest on them runs to its accuracy."""
    for vector in ("fourier_polynomial", "gaussian_sinusoid_polynomial"):
        arff = workdir / f"results/matrices/{vector}.arff"
        result = subprocess.run(["java", "-Xmx1g", "-cp", str(WEKA_JAR), *classifier, "-t", str(arff), "-x", "3",
                                 "-s", "1", "-v", "-o"], capture_output=True, text=True, timeout=300, check=False)
        assert result.returncode == 0 and "Exception" not in result.stdout + result.stderr, result.stdout[-2000:]
        assert "Correctly Classified Instances" in result.stdout

"""The Weka parity harness (cloudsig.bench.weka): Weka's command line of each model, and, where
Debian's Weka is installed, Weka's own folds against cloudsig's Weka-faithful assignment."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from cloudsig.bench.weka import _evaluation, weka_classifier, weka_folds
from cloudsig.learning.estimators.weka_folds import weka_cv_fold_ids

WEKA_JAR = Path("/usr/share/java/weka.jar")


def test_weka_command_lines_follow_the_dissertations_settings():
    assert weka_classifier("tree") == ["weka.classifiers.trees.J48", "-U", "-M", "2"]
    assert weka_classifier("forest", seed=3) == ["weka.classifiers.trees.RandomForest", "-I", "10", "-K", "0", "-S", "3"]
    mlp = weka_classifier("mlp")
    assert mlp[0] == "weka.classifiers.functions.MultilayerPerceptron"
    assert mlp[1:] == ["-L", "0.3", "-M", "0.2", "-N", "500", "-V", "0", "-S", "1", "-E", "20", "-H", "a"]
    assert weka_classifier("bagging_forest")[:9] == ["weka.classifiers.meta.Bagging", "-P", "100", "-S", "1", "-I", "10",
                                                    "-W", "weka.classifiers.trees.RandomForest"]
    assert weka_classifier("boosting_tree", {"boosting": {"n_estimators": 7}})[:6] == [
        "weka.classifiers.meta.AdaBoostM1", "-S", "1", "-I", "7", "-W"]
    stacking = weka_classifier("stacking_mlp", {"mlp": {"epochs": 50}})
    assert stacking[:3] == ["weka.classifiers.meta.Stacking", "-X", "10"] and stacking.count("-B") == 3
    assert stacking[stacking.index("-M") + 1].startswith("weka.classifiers.functions.MultilayerPerceptron")
    assert "-N 50" in stacking[stacking.index("-M") + 1]


def test_reading_wekas_evaluation():
    text = """=== Stratified cross-validation ===
Correctly Classified Instances         155               51.6667 %
=== Detailed Accuracy By Class ===
Weighted Avg.    0.517     0.012      0.514     0.517     0.505      0.767
"""
    assert _evaluation(text) == {"accuracy": 51.6667, "weighted_roc_auc": 0.767}
    with pytest.raises(RuntimeError, match="cannot read Weka's evaluation"):
        _evaluation("weka.core.UnsupportedAttributeTypeException: Cannot handle string attributes!")


@pytest.mark.skipif(not WEKA_JAR.is_file(), reason="Weka is not installed (apt-get install default-jre-headless weka)")
@pytest.mark.parametrize("seed", [1, 4])
def test_cloudsigs_folds_are_wekas_folds(seed):
    """The claim of the Weka-faithful splitter, checked against Weka itself: every row lands in
    the test fold Weka's ``-x 10 -s seed`` gives it."""
    rng = np.random.default_rng(seed)
    labels = np.repeat([f"c{i}" for i in range(7)], [13, 9, 30, 4, 11, 20, 6])
    frame = pd.DataFrame({"object_id": [f"o{i}" for i in range(len(labels))], "label": labels, "split": "all",
                          "size_class": rng.choice(["small", "medium"], len(labels)), "symmetry": rng.random(len(labels))})
    assert np.array_equal(weka_folds(WEKA_JAR, frame, 10, seed), weka_cv_fold_ids(labels, 10, seed))


@pytest.mark.skipif(not WEKA_JAR.is_file(), reason="Weka is not installed (apt-get install default-jre-headless weka)")
def test_the_fold_by_fold_comparison_trains_both_sides_on_the_same_folds():
    from cloudsig.bench.weka import per_fold

    rng = np.random.default_rng(2)
    labels = np.repeat(["a", "b", "c"], 12)
    signal = {"a": 0.0, "b": 1.0, "c": 2.0}
    frame = pd.DataFrame({"object_id": [f"o{i}" for i in range(len(labels))], "label": labels, "split": "all",
                          "size_class": rng.choice(["small", "medium", "large"], len(labels)),
                          "symmetry": [signal[c] + rng.normal(0, 0.2) for c in labels]})
    rows = per_fold(WEKA_JAR, frame, "forest", folds=3, seed=1)
    assert [r["fold"] for r in rows] == [1, 2, 3] and sum(r["n_test"] for r in rows) == len(frame)
    assert all(0.0 <= r["weka_accuracy"] <= 100.0 and 0.0 <= r["cloudsig_accuracy"] <= 100.0 for r in rows)
    assert np.mean([r["cloudsig_accuracy"] for r in rows]) > 80.0  # symmetry separates the classes


@pytest.mark.slow
def test_a_holdout_dataset_gets_train_and_test_arffs_weka_can_use(tmp_path):
    """A folder dataset with train/ and test/ folders: the matrix rule also writes the two ARFF
    halves, which declare the same classes, so Weka trains on one and tests on the other."""
    import subprocess
    import sys

    from workflow_copy import copy_workflow

    from cloudsig.features.matrices import read_arff_ids

    rng = np.random.default_rng(0)
    root = tmp_path / "dataset"
    for class_name, scale in (("ball", 1.0), ("plate", 0.2)):
        for split in ("train", "test"):
            folder = root / class_name / split
            folder.mkdir(parents=True)
            for i in range(3):
                points = rng.normal(size=(300, 3)) * (1.0, 1.0, scale)
                np.savetxt(folder / f"{class_name}_{split}_{i}.xyz", points)
    workdir = copy_workflow(tmp_path / "run")
    overlay = workdir / "holdout.yaml"
    overlay.write_text(f"dataset: {{kind: folder, root: {root}, extensions: ['.xyz']}}\nevaluation: {{protocol: holdout}}\n")
    targets = [f"results/matrices/fourier_polynomial.{part}.arff" for part in ("train", "test")]
    result = subprocess.run([sys.executable, "-m", "snakemake", *targets, "-j2", "--configfile", str(overlay)],
                            cwd=workdir, capture_output=True, text=True, timeout=600, check=False)
    assert result.returncode == 0, result.stderr[-3000:]
    train, test = (workdir / t for t in targets)
    assert {s for _, s in read_arff_ids(train)} == {"train"} and {s for _, s in read_arff_ids(test)} == {"test"}
    declared = [line for line in train.read_text().splitlines() if line.startswith("@ATTRIBUTE class")]
    assert declared == [line for line in test.read_text().splitlines() if line.startswith("@ATTRIBUTE class")]
    if WEKA_JAR.is_file():
        weka = subprocess.run(["java", "-cp", str(WEKA_JAR), "weka.classifiers.trees.J48", "-U", "-t", str(train),
                               "-T", str(test), "-v", "-o"], capture_output=True, text=True, timeout=300, check=False)
        assert "Correctly Classified Instances" in weka.stdout, weka.stdout[-2000:] + weka.stderr[-2000:]


@pytest.mark.skipif(not WEKA_JAR.is_file(), reason="Weka is not installed (apt-get install default-jre-headless weka)")
def test_holdout_parity_trains_both_sides_on_the_train_rows_and_tests_on_the_test_rows(tmp_path):
    """Three overlapping classes along one attribute: Weka's J48 and cloudsig's tree, each
    trained on the train rows, agree with each other and are well above chance on the test rows;
    cloudsig's figure is the one of a plain fit on the train rows (not a cross-validation)."""
    from cloudsig.bench.weka import holdout_parity_report
    from cloudsig.features.matrices import write_arff
    from cloudsig.learning.models import attribute_columns, build_model, encode_features

    rng = np.random.default_rng(3)
    labels = np.repeat(["a", "b", "c"], 40)
    frame = pd.DataFrame({"object_id": [f"o{i}" for i in range(len(labels))], "label": labels,
                          "split": np.tile(np.repeat(["train", "test"], [30, 10]), 3),
                          "size_class": "medium",
                          "symmetry": np.repeat([0.0, 1.0, 2.0], 40) + rng.normal(0, 0.3, len(labels))})
    frame.to_parquet(tmp_path / "v.parquet", index=False)
    for part in ("train", "test"):
        write_arff(frame[frame["split"] == part], tmp_path / f"v.{part}.arff", "v", labels=["a", "b", "c"])
    matrices = {"v": (tmp_path / "v.parquet", tmp_path / "v.train.arff", tmp_path / "v.test.arff")}

    report = holdout_parity_report(WEKA_JAR, matrices, ["tree"], [1], tmp_path / "parity")

    (row,) = pd.read_csv(tmp_path / "parity.runs.csv").to_dict("records")
    assert row["weka_accuracy"] >= 80 and row["cloudsig_accuracy"] >= 80
    assert abs(row["weka_accuracy"] - row["cloudsig_accuracy"]) <= 10
    train, test = frame[frame["split"] == "train"], frame[frame["split"] == "test"]
    columns = attribute_columns(frame)
    tree = build_model("tree", None, len(columns), 3, 1).fit(encode_features(train, columns), train["label"])
    direct = 100 * np.mean(tree.predict(encode_features(test, columns)) == test["label"].to_numpy())
    assert row["cloudsig_accuracy"] == pytest.approx(direct)
    assert "(v: 30)" in report.read_text()
    assert "bagging 10 and boosting 10 members" in report.read_text()


def test_weka_parity_ensemble_size_reaches_both_sides_bagging_and_boosting(tmp_path, monkeypatch):
    """``cloudsig weka-parity --ensemble-size N`` runs the bagging and boosting models of both
    sides with N members: it hands the report N for both families, over the other defaults."""
    from cloudsig.bench import weka
    from cloudsig.cli import main

    for name in ("v.parquet", "v.train.arff", "v.test.arff", "weka.jar"):
        (tmp_path / name).write_text("")
    received = {}

    def fake_report(jar, matrices, models, seeds, output, hyperparameters=None):
        received.update(models=models, hyperparameters=hyperparameters)
        return output.with_suffix(".md")

    monkeypatch.setattr(weka, "holdout_parity_report", fake_report)
    assert main(["weka-parity", "--holdout", "--jar", str(tmp_path / "weka.jar"), "--matrices", str(tmp_path),
                 "--vectors", "v", "--models", "boosting_tree", "--ensemble-size", "100"]) == 0
    assert received["hyperparameters"] == {"bagging": {"n_estimators": 100}, "boosting": {"n_estimators": 100}}
    assert weka_classifier("bagging_tree", received["hyperparameters"])[:7] == [
        "weka.classifiers.meta.Bagging", "-P", "100", "-S", "1", "-I", "100"]
    assert weka._ensemble_sizes(received["hyperparameters"]) == "bagging 100 and boosting 100 members"

"""Tests of the command line's user paths: version, help, model cards, the errors a user's
mistake gives (one line, never a traceback), the packaged defaults and folder input."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from cloudsig import __version__
from cloudsig.cli import main
from cloudsig.config import packaged_defaults

DATA = Path(__file__).parent / "data"
CUBE = DATA / "modelnet_quirk_cube.off"


def run_cli(*args: str, cwd: Path | None = None, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cloudsig.cli", *args], capture_output=True, text=True, check=False,
                          cwd=cwd, timeout=timeout)


def assert_one_line_error(result: subprocess.CompletedProcess, *fragments: str) -> None:
    assert result.returncode != 0
    assert "Traceback" not in result.stderr, result.stderr
    for fragment in fragments:
        assert fragment in result.stderr, result.stderr


def test_version_and_help_with_examples(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--version"])
    assert exit_info.value.code == 0 and capsys.readouterr().out.strip() == f"cloudsig {__version__}"
    with pytest.raises(SystemExit):
        main(["--help"])
    text = capsys.readouterr().out
    assert "examples:" in text and "cloudsig info" in text and "``" not in text


@pytest.mark.parametrize("command", ["predict", "features", "bench", "info", "plot-distributions", "fuzz",
                                     "weka-parity"])
def test_every_argument_has_help(command):
    from cloudsig.cli import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices[command]
    for action in sub._actions:
        if action.dest != "help":
            assert action.help, f"{command}: argument {action.dest} has no help text"


@pytest.mark.parametrize("args, fragment", [
    (["--top", "0"], "--top: must be at least 1, got 0"),
    (["--top", "x"], "--top: not an integer"),
    (["-j", "0"], "--jobs: must be at least 1"),
])
def test_predict_rejects_bad_numbers_before_reading_anything(tmp_path, args, fragment):
    result = run_cli("predict", str(tmp_path / "model.skops"), str(CUBE), *args)
    assert result.returncode == 2
    assert_one_line_error(result, fragment)


def test_predict_with_a_missing_model_or_an_empty_folder_says_so(tmp_path):
    assert_one_line_error(run_cli("predict", str(tmp_path / "none.skops"), str(CUBE)), "cloudsig predict:",
                          "none.skops")
    (tmp_path / "empty").mkdir()
    assert_one_line_error(run_cli("predict", str(tmp_path / "none.skops"), str(tmp_path / "empty")),
                          "no mesh or cloud file")


def test_expand_inputs_takes_folders_in_name_order_and_recursively(tmp_path):
    from cloudsig.errors import CloudsigError
    from cloudsig.recognizer.predict import expand_inputs

    (tmp_path / "b.off").write_text("x")
    (tmp_path / "a.PLY").write_text("x")
    (tmp_path / "notes.txt").write_text("x")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "c.obj").write_text("x")
    top = expand_inputs([str(tmp_path)])
    assert [Path(p).name for p in top] == ["a.PLY", "b.off"]
    deep = expand_inputs([str(tmp_path), "missing.ply"], recursive=True)
    assert [Path(p).name for p in deep] == ["a.PLY", "b.off", "c.obj", "missing.ply"]
    (tmp_path / "nothing").mkdir()
    with pytest.raises(CloudsigError, match="no mesh or cloud file"):
        expand_inputs([str(tmp_path / "nothing")])


def test_features_works_from_any_directory_with_the_packaged_defaults(tmp_path):
    out = tmp_path / "cube.json"
    result = run_cli("features", str(CUBE), "-o", str(out), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    features = json.loads(out.read_text())["features"]
    assert features["n_points"] == packaged_defaults()["cloud"]["n_points"]
    assert features["descriptors"]["D2"]["params"]["bins"] == packaged_defaults()["descriptors"]["D2"]["bins"]


def test_packaged_defaults_are_the_workflow_defaults(repo_root):
    config = yaml.safe_load((repo_root / "config.yaml").read_text())
    defaults = packaged_defaults()
    for section in ("seed", "normalization", "size_classes", "descriptors", "fits", "symmetry", "cloud"):
        assert defaults[section] == config[section], section
    assert defaults["dataset"] == {"units": config["dataset"]["units"], "max_file_mb": config["dataset"]["max_file_mb"]}


@pytest.mark.parametrize("content, fragment", [
    (None, "config file not found"),
    ("seed: [unclosed", "is not valid YAML"),
    ("- a list", "does not hold a mapping"),
])
def test_features_with_a_bad_config_gives_one_line(tmp_path, content, fragment):
    config = tmp_path / "config.yaml"
    if content is not None:
        config.write_text(content)
    assert_one_line_error(run_cli("features", str(CUBE), "--config", str(config)), "cloudsig features:", fragment)


@pytest.mark.parametrize("kind", ["fifo", "symlink to /dev/zero"])
def test_features_on_a_fifo_or_a_device_returns_at_once_with_the_reason(tmp_path, kind):
    """A named pipe would make the reader wait for a writer forever, /dev/zero never ends: both
    are refused before a byte is read (the run's timeout would otherwise end it)."""
    path = tmp_path / ("pipe.off" if kind == "fifo" else "zero.ply")
    if kind == "fifo":
        os.mkfifo(path)
    else:
        os.symlink("/dev/zero", path)
    reason = "a named pipe (FIFO)" if kind == "fifo" else "a character device"
    assert_one_line_error(run_cli("features", str(path), timeout=60), "cloudsig features:",
                          f"{path}: not a regular file: {reason}")


def test_a_folder_given_to_predict_lists_a_fifo_so_that_it_is_refused_by_name(tmp_path):
    from cloudsig.recognizer.predict import expand_inputs

    os.mkfifo(tmp_path / "pipe.ply")
    assert [Path(p).name for p in expand_inputs([str(tmp_path)])] == ["pipe.ply"]


def test_features_refuses_both_config_and_model(tmp_path):
    assert_one_line_error(run_cli("features", str(CUBE), "--config", "a.yaml", "--model", "b.skops"),
                          "give --config or --model, not both")


@pytest.mark.parametrize("content, fragment", [
    (None, "file not found"),
    ("{not json", "not a JSON file"),
    ('{"object_id": "x"}', "not a feature document"),
    ('{"features": {"descriptors": {"D1": {}}}}', "incomplete feature document"),
])
def test_plot_distributions_errors_name_the_file(tmp_path, content, fragment):
    path = tmp_path / "features.json"
    if content is not None:
        path.write_text(content)
    result = run_cli("plot-distributions", str(path), "-o", str(tmp_path / "out.png"))
    assert_one_line_error(result, "cloudsig plot-distributions:", fragment)
    assert not (tmp_path / "out.png").exists()


def test_plot_distributions_refuses_an_unknown_image_type(tmp_path):
    assert_one_line_error(run_cli("plot-distributions", "f.json", "-o", str(tmp_path / "out.gif")),
                          "must end in .png, .pdf or .svg")


# ---------------------------------------------------------------------------- model card
def _saved_model(path: Path, with_card: bool = True, best: dict | None = None) -> dict:
    from sklearn.tree import DecisionTreeClassifier

    from cloudsig.recognizer.card import card_metadata
    from cloudsig.recognizer.persistence import save_model

    rng = np.random.default_rng(0)
    labels = np.array(["cup"] * 3 + ["mug"] * 5)
    estimator = DecisionTreeClassifier(random_state=0).fit(rng.normal(size=(8, 2)), labels)
    metadata = {
        "vector": "fourier_polynomial", "model": "tree", "columns": ["symmetry", "poly.p00"],
        "classes": ["cup", "mug"], "pipeline": {"cloud": {}, "features": {}, "units": "m"},
        "hyperparameters": {"tree": {"criterion": "entropy", "min_samples_leaf": 2, "collapse": True},
                            "mlp": {"epochs": 5}},
        "seed": 1, "n_training_objects": 8, "code": {"cloudsig": __version__, "git": "abc123"},
    }
    if with_card:
        metadata.update(card_metadata(pd.Series(labels), best or {"accuracy": 0.625, "weighted_roc_auc": 0.75},
                                      {"protocol": "cv", "cv": {"folds": 10, "repeats": 1}},
                                      {"kind": "synthetic", "root": None, "units": "m"}, "d1g35t"))
    save_model(path, estimator, metadata)
    return metadata


def test_info_prints_the_model_card(tmp_path):
    model = tmp_path / "model.skops"
    _saved_model(model)
    result = run_cli("info", str(model))
    assert result.returncode == 0, result.stderr
    text = result.stdout
    assert text.splitlines()[1].split()[:2] == ["model", "tree"]
    assert "fourier_polynomial (2 attributes)" in text
    assert "accuracy 0.6250, weighted ROC area 0.7500 (10-fold cross-validation" in text
    assert "cup (3), mug (5)" in text and "d1g35t" in text and "git abc123" in text
    assert "mlp" not in text.split("hyperparameters")[1].splitlines()[0]  # only the sections the tree reads
    card = json.loads(run_cli("info", str(model), "--json").stdout)
    assert card["selection"]["accuracy"] == 0.625 and card["classes"] == {"cup": 3, "mug": 5}
    assert card["trained_at"].endswith("+00:00")


def test_info_shows_the_accuracy_s_standard_error_and_interval(tmp_path):
    model = tmp_path / "model.skops"
    # 10 folds: 0.625 -/+ t_{0.975, 9} 0.04 = 0.5345 to 0.7155
    _saved_model(model, best={"accuracy": 0.625, "weighted_roc_auc": 0.75, "accuracy_se": 0.04,
                              "fold_accuracies": [[0.5, 0.75] * 5], "fold_sizes": [[1] * 10]})
    text = run_cli("info", str(model)).stdout
    assert "accuracy 0.6250 ± 0.0400 (standard error), weighted ROC area 0.7500" in text
    assert "95 % interval 0.5345 to 0.7155; standard error corrected resampled (Nadeau-Bengio) over 10 folds" in text
    card = json.loads(run_cli("info", str(model), "--json").stdout)
    assert card["selection"]["accuracy_se"] == 0.04
    assert card["selection"]["accuracy_ci_low"] == pytest.approx(0.625 - 2.2621571628 * 0.04)


def test_info_on_a_model_without_card_facts_and_on_a_bad_file(tmp_path):
    model = tmp_path / "old.skops"
    _saved_model(model, with_card=False)
    result = run_cli("info", str(model))
    assert result.returncode == 0 and "not stored" in result.stdout
    bad = tmp_path / "bad.skops"
    bad.write_bytes(b"not a model")
    assert_one_line_error(run_cli("info", str(bad)), "cloudsig info:")

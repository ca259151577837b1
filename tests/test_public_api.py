"""The public API (``from cloudsig import Recognizer, extract_features, model_card``): the
README's example, run as written, on the small workflow run's recognizer."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"

#: A closed box mesh in OBJ: the README's "mug.obj".
BOX_OBJ = "\n".join(
    [f"v {x} {y} {z}" for x in (0, 0.08) for y in (0, 0.08) for z in (0, 0.1)]
    + ["f 1 2 4 3", "f 5 7 8 6", "f 1 5 6 2", "f 3 4 8 7", "f 1 3 7 5", "f 2 6 8 4"]
) + "\n"


def readme_api_example() -> str:
    """The Python block that follows "From Python" in the README."""
    text = README.read_text(encoding="utf-8")
    section = text[text.index("From Python"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_import_cloudsig_stays_light():
    code = "import sys, cloudsig; print(sorted(m for m in ('numpy', 'scipy', 'sklearn', 'pandas') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_public_names_and_nothing_else():
    import cloudsig

    assert sorted(cloudsig.__all__) == ["Recognizer", "extract_features", "model_card"]
    with pytest.raises(AttributeError, match="no attribute 'predict'"):
        cloudsig.predict  # noqa: B018


@pytest.mark.slow
def test_the_readme_example_runs_as_written(small_workflow_run, tmp_path):
    model = tmp_path / "results" / "recognizer" / "recognizer.skops"
    model.parent.mkdir(parents=True)
    shutil.copy(small_workflow_run / "results" / "recognizer" / "recognizer.skops", model)
    (tmp_path / "mug.obj").write_text(BOX_OBJ, encoding="utf-8")
    run = subprocess.run([sys.executable, "-c", readme_api_example()], cwd=tmp_path, capture_output=True,
                         text=True, timeout=300, check=False)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert len(lines) == 3
    vector, model_name, accuracy = lines[0].split()
    candidates = ("fourier_polynomial", "ensemble_polynomial", "view_polynomial")
    assert set(vector.split("+")) <= set(candidates) and model_name in ("forest", "tree", "soft_vote")
    assert 0.0 <= float(accuracy) <= 1.0
    assert "'ok': True" in lines[1] and "'predicted':" in lines[1]


@pytest.mark.slow
def test_the_recognizer_stage_records_its_choice_and_estimate(small_workflow_run):
    import json

    from cloudsig import model_card
    from cloudsig.recognizer.card import format_card

    report = json.loads((small_workflow_run / "results/recognizer/selection.json").read_text(encoding="utf-8"))
    card = model_card(str(small_workflow_run / "results/recognizer/recognizer.skops"))
    chosen = card["recognizer"]
    assert chosen["chosen"] == report["selection"]["chosen"]
    assert chosen["runner_up"] == report["selection"]["runner_up"] != chosen["chosen"]
    assert card["selection"]["protocol"] == "nested_cv"
    assert card["selection"]["accuracy"] == pytest.approx(report["nested_cv"]["accuracy"])
    assert len(report["nested_cv"]["folds"]) == 2  # the small configuration's outer folds
    assert report["code"]["git"] is not None and report["pipeline"]["features"]["shape_functions"]["enabled"]
    text = format_card(card)
    assert f"chosen           {chosen['chosen']}" in text or f"chosen  " in text
    assert "runner-up" in text and "never seen by it" in text


@pytest.mark.slow
def test_a_recognizer_on_a_vector_beyond_the_text_predicts_new_files(small_workflow_run, tmp_path):
    import yaml

    from cloudsig import Recognizer, model_card
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.recognizer.card import format_card
    from cloudsig.recognizer.training import save_recognizer, train_recognizer

    run = small_workflow_run / "results"
    documents = [read_feature_document(p) for p in sorted((run / "features").glob("*.json"))]
    config = yaml.safe_load((run / "report" / "config_used.yaml").read_text(encoding="utf-8"))
    settings = {**config["recognizer"], "vectors": ["fourier_polynomial+ensemble_polynomial"], "populations": [],
                "models": {"forest_20": config["recognizer"]["models"]["forest_20"]}}
    estimator, metadata, report = train_recognizer(documents, settings, config["learning"]["hyperparameters"], 7)
    assert report["selection"]["runner_up"] is None  # one candidate: no runner-up
    pipeline = json_safe_pipeline(small_workflow_run)
    model, evidence = tmp_path / "joined.skops", tmp_path / "joined.json"
    save_recognizer(estimator, metadata, report, pipeline, config["dataset"], "digest", str(model), str(evidence))
    assert model_card(str(model))["n_attributes"] == len(metadata["columns"]) > 203
    (tmp_path / "box.obj").write_text(BOX_OBJ, encoding="utf-8")
    result = Recognizer(str(model)).predict(str(tmp_path / "box.obj"))
    assert result["ok"], result
    assert result["calibrated"] and result["threshold"] == metadata["confidence"]["threshold"]
    best = result["top"][0]
    assert result["predicted"] == (best["class"] if best["probability"] >= result["threshold"] else "unknown")
    assert Recognizer(str(model), reject=False).predict(str(tmp_path / "box.obj"))["predicted"] == best["class"]
    if best["probability"] < 1.0:
        assert Recognizer(str(model), threshold=1.0).predict(str(tmp_path / "box.obj"))["predicted"] == "unknown"
    assert "unknown answer" in format_card(model_card(str(model)))


def json_safe_pipeline(run_folder: Path) -> dict:
    """The small run's recognizer pipeline (what ``cloudsig predict`` rebuilds features from)."""
    from cloudsig.recognizer.persistence import read_metadata

    return read_metadata(str(run_folder / "results/recognizer/recognizer.skops"))["pipeline"]

"""A model file written before the package was laid out by role still loads and predicts the same.

``tests/data/models_before_relayout`` holds two files saved by the layout in which the learners
lived in ``cloudsig.learning.{j48,boosting,mlp,random_tree,folds}``, with the predictions that
code made on ``X_test.npy``. Between them they name every cloudsig class a model file can hold.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np
import pytest

from cloudsig.recognizer.persistence import ALLOWED_TYPES, MOVED_TYPES, load_model

OLD = Path(__file__).parent / "data" / "models_before_relayout"


@pytest.mark.parametrize("name", ["stacking_mlp", "boosting_tree"])
def test_an_old_model_file_loads_and_predicts_the_same(name):
    schema = zipfile.ZipFile(OLD / f"{name}.skops").read("schema.json").decode()
    assert '"cloudsig.learning.j48"' in schema  # the file really names the old paths
    estimator, metadata = load_model(OLD / f"{name}.skops")
    expected = json.loads((OLD / "predictions.json").read_text())[name]
    X = np.load(OLD / "X_test.npy")
    assert estimator.predict(X).tolist() == expected["predict"]
    assert estimator.predict_proba(X).tolist() == expected["predict_proba"]  # bit for bit
    assert metadata["model"] == name


def test_the_old_files_cover_every_moved_class():
    named = set()
    for path in OLD.glob("*.skops"):
        schema = json.loads(zipfile.ZipFile(path).read("schema.json"))
        stack = [schema]
        while stack:
            node = stack.pop()
            if isinstance(node, dict):
                named.add(f"{node.get('__module__')}.{node.get('__class__')}")
                stack.extend(node.values())
            elif isinstance(node, list):
                stack.extend(node)
    moved_here = {old for old in MOVED_TYPES if old in named}
    assert {MOVED_TYPES[old] for old in moved_here} >= {t for t in ALLOWED_TYPES if t.startswith("cloudsig.")} - {
        "cloudsig.learning.models.QuietMLPClassifier",  # the scikit-learn network, not in a default model
        "cloudsig.learning.estimators.soft_vote.SoftVote"}  # new since the move: no file of the old layout holds it


def test_every_moved_class_is_importable_at_its_new_path():
    from importlib import import_module

    for new in set(MOVED_TYPES.values()) | {t for t in ALLOWED_TYPES if t.startswith("cloudsig.")}:
        module, _, cls = new.rpartition(".")
        assert isinstance(getattr(import_module(module), cls), type), new
        assert new in ALLOWED_TYPES


def test_only_the_listed_classes_are_renamed():
    """An old path is never allowed itself, and a class not in the table keeps its path (and so
    stays outside the allow-list)."""
    from cloudsig.recognizer import persistence

    assert not set(MOVED_TYPES) & ALLOWED_TYPES
    node = {"__class__": "Evil", "__module__": "cloudsig.learning.random_tree", "content": {}}
    assert persistence._moved(node) == node

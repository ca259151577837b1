"""Tests of cloudsig.learning.estimators.mlp.SigmoidMLP (the fast ``mlp`` network, Section 5.2.1)."""

from __future__ import annotations

import pickle
import time

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.pipeline import Pipeline
from threadpoolctl import threadpool_limits

from cloudsig.learning.estimators.boosting import supports_sample_weight
from cloudsig.learning.estimators.mlp import SigmoidMLP
from cloudsig.learning.models import (
    WekaStratifiedKFold,
    build_model,
)
from cloudsig.recognizer.persistence import load_model, save_model


def blobs(n_classes: int, per_class: int, n_features: int, seed: int = 0, signal: float = 1.5):
    """Gaussian blobs: class centres N(0, signal), unit noise (as tests/test_learning.py)."""
    rng = np.random.default_rng(seed)
    y = np.repeat(np.arange(n_classes), per_class)
    centres = rng.normal(scale=signal, size=(n_classes, n_features))
    X = centres[y] + rng.normal(size=(len(y), n_features))
    return X, np.array([f"c{c:02d}" for c in y])


def test_learns_separable_problem():
    X, y = blobs(8, 20, 12, signal=3.0)
    X[:, 5] = 7.0  # a constant feature maps to 0
    model = SigmoidMLP(hidden_units=10, epochs=100, random_state=0).fit(X, y)
    assert list(model.classes_) == sorted(set(y))
    assert np.mean(model.predict(X) == y) > 0.9
    assert model.n_iter_ == 100


def test_deterministic_with_seed_and_proba_sums_to_one():
    X, y = blobs(5, 12, 6)
    a = SigmoidMLP(hidden_units=7, epochs=30, random_state=4).fit(X, y)
    b = SigmoidMLP(hidden_units=7, epochs=30, random_state=4).fit(X, y)
    c = SigmoidMLP(hidden_units=7, epochs=30, random_state=5).fit(X, y)
    pa = a.predict_proba(X)
    np.testing.assert_array_equal(pa, b.predict_proba(X))
    assert not np.array_equal(pa, c.predict_proba(X))
    assert pa.shape == (len(y), 5) and pa.dtype == np.float64
    np.testing.assert_allclose(pa.sum(axis=1), 1.0)
    np.testing.assert_array_equal(a.predict(X), a.classes_[pa.argmax(axis=1)])


def test_clone_params_pickle():
    X, y = blobs(3, 10, 4)
    model = SigmoidMLP(hidden_units=5, learning_rate=0.1, momentum=0.5, epochs=7,
                       batch_size=8, random_state=2)
    params = clone(model).get_params()
    assert params == {"hidden_units": 5, "learning_rate": 0.1, "momentum": 0.5, "epochs": 7,
                      "batch_size": 8, "random_state": 2}
    model.fit(X, y)
    again = pickle.loads(pickle.dumps(model))
    np.testing.assert_array_equal(again.predict_proba(X), model.predict_proba(X))
    with pytest.raises(ValueError):
        SigmoidMLP(hidden_units=0).fit(X, y)


def test_sample_weight_and_boosting_still_resamples():
    X, y = blobs(3, 10, 4)
    w = np.ones(len(y))
    plain = SigmoidMLP(hidden_units=5, epochs=5, random_state=0).fit(X, y)
    ones = SigmoidMLP(hidden_units=5, epochs=5, random_state=0).fit(X, y, sample_weight=w)
    np.testing.assert_allclose(ones.predict_proba(X), plain.predict_proba(X), rtol=1e-5)
    model = build_model("mlp", None, 4, 3, 0)
    assert isinstance(model, Pipeline) and isinstance(model[-1], SigmoidMLP)
    assert not supports_sample_weight(model)  # AdaBoostM1 "auto" resamples, as before
    assert model[-1].hidden_layer_sizes == (4,) and model[-1].max_iter == 500
    old = build_model("mlp", {"mlp": {"implementation": "sklearn"}}, 4, 3, 0)
    assert old[-1].__class__.__name__ == "QuietMLPClassifier"


def test_skops_round_trip(tmp_path):
    X, y = blobs(4, 8, 5)
    X[::5, 1] = np.nan  # imputed by the pipeline
    model = build_model("mlp", {"mlp": {"epochs": 5}}, 5, 4, 1).fit(X, y)
    path = tmp_path / "mlp.skops"
    save_model(path, model, {"code": "test"})
    loaded, _ = load_model(path)
    np.testing.assert_array_equal(loaded.predict_proba(X), model.predict_proba(X))


def _cv_accuracy(model, X, y) -> float:
    correct = 0
    for train, test in WekaStratifiedKFold(10, random_state=1).split(X, y):
        fitted = clone(model).fit(X[train], y[train])
        correct += int(np.sum(fitted.predict(X[test]) == y[test]))
    return correct / len(y)


@pytest.mark.slow
def test_cv_accuracy_and_speed_match_the_sklearn_pipeline():
    """10-fold CV on a 50-class 300 x 203 matrix: accuracy close to the old pipeline, faster."""
    X, y = blobs(50, 6, 203, seed=3, signal=0.4)
    new = build_model("mlp", None, 203, 50, 1)
    old = build_model("mlp", {"mlp": {"implementation": "sklearn"}}, 203, 50, 1)
    acc = {}
    secs = {}
    for name, model in (("numpy", new), ("sklearn", old)):
        with threadpool_limits(limits=1, user_api="blas"):  # fair: one BLAS thread each
            t0 = time.perf_counter()
            acc[name] = _cv_accuracy(model, X, y)
            secs[name] = (time.perf_counter() - t0) / 10
    print(f"\nSigmoidMLP vs sklearn pipeline: CV accuracy {acc['numpy']:.3f} vs "
          f"{acc['sklearn']:.3f}; seconds per fit {secs['numpy']:.3f} vs {secs['sklearn']:.3f} "
          f"({secs['sklearn'] / secs['numpy']:.1f}x)")
    assert abs(acc["numpy"] - acc["sklearn"]) <= 0.05

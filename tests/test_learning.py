"""Tests of cloudsig.learning: models, AdaBoostM1, folds, Weka metrics, run_model, persistence."""

from __future__ import annotations

import io
import pickle
import warnings
import zipfile

import numpy as np
import pandas as pd
import pytest
from sklearn.base import BaseEstimator, ClassifierMixin, clone
from sklearn.datasets import load_iris
from sklearn.dummy import DummyClassifier
from sklearn.metrics import roc_auc_score
from sklearn.neighbors import KNeighborsClassifier
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import MinMaxScaler
from sklearn.tree import DecisionTreeClassifier

from cloudsig.caveats import CloudsigWarning
from cloudsig.errors import CloudsigError, ConfigError
from cloudsig.learning.estimators.boosting import AdaBoostM1
from cloudsig.learning.model_selection.evaluation import (
    j48_tree_size,
    make_folds,
    per_class_roc_auc,
    run_model,
    weighted_roc_auc,
)
from cloudsig.learning.models import (
    DEFAULT_HYPERPARAMETERS,
    MODEL_NAMES,
    J48Tree,
    attribute_columns,
    build_model,
    encode_features,
    mlp_hidden_units,
)
from cloudsig.learning.estimators.weka_folds import WekaStratifiedKFold, java_random_ints, weka_cv_fold_ids
from cloudsig.recognizer.persistence import (
    ALLOWED_TYPES,
    METADATA_ENTRY,
    load_model,
    read_metadata,
    save_model,
)

SIZES = ("very_small", "small", "medium", "large", "very_large")
DESC = ("D1", "D2", "A1", "A2", "T1", "T2", "Ar1", "Ar2", "V1", "V2")

# cheap hyperparameters for smoke tests (the model structure is the real one)
FAST = {"mlp": {"epochs": 15}, "stacking": {"cv_folds": 3}}


def synthetic_matrix(n_classes: int = 8, per_class: int = 10, n_desc_cols: int = 2,
                     seed: int = 0, signal: float = 1.5) -> pd.DataFrame:
    """Small matrix in the Fourier-Polynomial layout with a class-dependent signal."""
    rng = np.random.default_rng(seed)
    cols = ["symmetry"] + [f"{d}.fourier.a{i}" for d in DESC for i in range(n_desc_cols)]
    cols += ["poly.p00", "poly.p10"]
    y = np.repeat(np.arange(n_classes), per_class)
    centres = rng.normal(scale=signal, size=(n_classes, len(cols)))
    df = pd.DataFrame(centres[y] + rng.normal(size=(len(y), len(cols))), columns=cols)
    df.insert(0, "size_class", [SIZES[c % 5] for c in y])
    df.insert(0, "split", np.where(np.arange(len(y)) % per_class < (2 * per_class) // 3,
                                   "train", "test"))
    df.insert(0, "label", [f"c{c:02d}" for c in y])
    df.insert(0, "object_id", [f"c{c:02d}_{i:03d}" for i, c in enumerate(y)])
    return df


@pytest.fixture(scope="module")
def small() -> pd.DataFrame:
    return synthetic_matrix()


# ------------------------------------------------------------------------------ models
def test_model_names_and_defaults():
    assert len(MODEL_NAMES) == 14 and len(set(MODEL_NAMES)) == 14  # the twelve, then gradient_boosting, linear
    assert DEFAULT_HYPERPARAMETERS["linear"] == {"C": 1.0, "max_iter": 2000}
    assert DEFAULT_HYPERPARAMETERS["tree"] == {
        "criterion": "entropy", "min_samples_leaf": 2, "collapse": True
    }
    assert DEFAULT_HYPERPARAMETERS["mlp"]["epochs"] == 500
    assert DEFAULT_HYPERPARAMETERS["forest"]["n_estimators"] == 10


def test_attribute_columns_and_encoding(small):
    cols = attribute_columns(small)
    assert cols[0] == "size_class" and "label" not in cols and "object_id" not in cols
    X = encode_features(small, cols)
    assert X.shape == (len(small), len(cols)) and X.dtype == np.float64
    codes = X[:, 0]
    expected = [SIZES.index(s) for s in small["size_class"]]
    assert codes.tolist() == expected
    bad = small.copy()
    bad.loc[0, "size_class"] = "huge"
    with pytest.raises(CloudsigError, match="huge"):
        encode_features(bad, cols)


def test_mlp_hidden_units_match_dissertation():
    # Section 5.2.1: 127 hidden units for Fourier-Polynomial, 157 for Gaussian-Sinusoid-Polynomial
    assert mlp_hidden_units("a", 203, 50) == 127
    assert mlp_hidden_units("a", 263, 50) == 157
    assert mlp_hidden_units(12, 203, 50) == 12
    with pytest.raises(ConfigError):
        mlp_hidden_units("x", 3, 3)


def test_build_model_parameters():
    tree = build_model("tree", None, 203, 50, 3)
    assert isinstance(tree, J48Tree) and tree.min_samples_leaf == 2 and tree.criterion == "entropy"
    forest = build_model("forest", None, 203, 50, 3)
    assert forest.max_features == 8 and forest.n_estimators == 10  # int(log2 203) + 1
    assert build_model("forest", None, 263, 50, 3).max_features == 9
    mlp = build_model("mlp", None, 203, 50, 3)[-1]
    assert mlp.hidden_layer_sizes == (127,) and mlp.activation == "logistic"
    assert (mlp.learning_rate_init, mlp.momentum, mlp.max_iter) == (0.3, 0.2, 500)
    assert mlp.nesterovs_momentum is False and mlp.alpha == 0.0
    stack = build_model("stacking_mlp", None, 203, 50, 3)
    assert [n for n, _ in stack.estimators] == ["tree", "forest", "mlp"]
    assert stack.final_estimator[-1].hidden_layer_sizes == (100,)  # (150 + 50) / 2
    assert isinstance(stack.cv, WekaStratifiedKFold) and stack.cv.n_splits == 10
    with pytest.raises(ConfigError):
        build_model("svm", None, 3, 2, 0)
    with pytest.raises(ConfigError):
        build_model("tree", {"tree": {"depth": 3}}, 3, 2, 0)


def test_gradient_boosting_takes_its_section_and_trains_every_round(small):
    model = build_model("gradient_boosting", {"gradient_boosting": {"max_iter": 7, "learning_rate": 0.2}}, 5, 8, 4)
    assert (model.max_iter, model.learning_rate, model.early_stopping, model.random_state) == (7, 0.2, False, 4)
    defaults = build_model("gradient_boosting", None, 5, 8, 4)
    assert (defaults.max_iter, defaults.max_leaf_nodes, defaults.min_samples_leaf) == (100, 31, 20)
    X = encode_features(small, attribute_columns(small))
    y = small["label"].to_numpy()
    assert model.fit(X, y).n_iter_ == 7  # no early stop: every run trains max_iter rounds


def test_gradient_boosting_is_deterministic_and_learns(small):
    metrics_a, pred_a = run_model(small, "gradient_boosting", None, {"folds": 5, "seed": 3})
    metrics_b, pred_b = run_model(small, "gradient_boosting", None, {"folds": 5, "seed": 3})
    pd.testing.assert_frame_equal(pred_a, pred_b)
    assert metrics_a["accuracy"] == metrics_b["accuracy"]
    assert metrics_a["accuracy"] > 3 / small["label"].nunique()  # well above chance on a learnable signal


def test_gradient_boosting_warns_when_its_training_rows_cannot_fill_two_leaves():
    """24 rows under 4-fold CV train on 18, fewer than two leaves of 20: no tree can split, the
    model predicts the class prior (the first of three equal classes), and the run says so."""
    tiny = synthetic_matrix(n_classes=3, per_class=8)
    with pytest.warns(CloudsigWarning, match=r"18 training rows and min_samples_leaf 20 \(a split needs 40\)"):
        metrics, _ = run_model(tiny, "gradient_boosting", None, {"folds": 4, "seed": 1})
    assert metrics["accuracy"] == pytest.approx(1 / 3)
    with warnings.catch_warnings():
        warnings.simplefilter("error", CloudsigWarning)
        smaller_leaves, _ = run_model(tiny, "gradient_boosting", {"gradient_boosting": {"min_samples_leaf": 3}},
                                      {"folds": 4, "seed": 1})
        run_model(tiny, "tree", None, {"folds": 4, "seed": 1})
    assert smaller_leaves["accuracy"] > 0.5


def test_the_rule_glue_prints_a_cloudsig_warning_to_the_log_and_the_terminal(repo_root, monkeypatch):
    monkeypatch.syspath_prepend(str(repo_root / "workflow/scripts"))
    import _glue

    monkeypatch.setattr(warnings, "showwarning", warnings.showwarning)
    log, terminal = io.StringIO(), io.StringIO()
    _glue.echo_cloudsig_warnings("model_run", log, terminal)
    with warnings.catch_warnings():
        warnings.simplefilter("always")
        for _ in range(3):  # an impact analysis fits the same model many times
            warnings.warn("it predicts the class prior", CloudsigWarning, stacklevel=1)
    assert log.getvalue() == terminal.getvalue() == "cloudsig warning in rule model_run: it predicts the class prior\n"


# ------------------------------------------------------------------------------ J48
def test_j48_collapse_iris_matches_weka_counts():
    X, y = load_iris(return_X_y=True)
    plain = DecisionTreeClassifier(criterion="entropy", min_samples_leaf=2, random_state=0)
    plain.fit(X, y)
    assert (plain.get_n_leaves(), plain.tree_.node_count) == (7, 13)
    # J48 -U on iris: 5 leaves, 9 nodes (REFERENCE-NOTES, Weka (Chapter 5))
    assert j48_tree_size(plain) == (5, 9)
    j48 = J48Tree(random_state=0).fit(X, y)
    assert (j48.get_n_leaves(), j48.tree_.node_count) == (5, 9)
    assert j48_tree_size(j48) == (5, 9)  # idempotent
    # the collapsed subtrees did not classify any training object better
    assert (j48.predict(X) == y).sum() == (plain.predict(X) == y).sum()


def test_useless_split_collapses_to_a_leaf():
    X = np.arange(9, dtype=float).reshape(-1, 1)
    y = np.array(list("aabaabaab"))  # every admissible split keeps 'a' the majority
    plain = DecisionTreeClassifier(criterion="entropy", min_samples_leaf=3).fit(X, y)
    assert plain.get_n_leaves() > 1
    assert j48_tree_size(plain) == (1, 1)
    j48 = J48Tree(min_samples_leaf=3).fit(X, y)
    assert j48.tree_.node_count == 1 and set(j48.predict(X)) == {"a"}
    np.testing.assert_allclose(j48.predict_proba(X)[0], [6 / 9, 3 / 9])


def test_collapse_never_grows_the_tree(small):
    X = encode_features(small, attribute_columns(small))
    y = small["label"].to_numpy()
    for seed in range(3):
        plain = DecisionTreeClassifier(criterion="entropy", min_samples_leaf=2,
                                       random_state=seed).fit(X, y)
        leaves, nodes = j48_tree_size(plain)
        assert leaves <= plain.get_n_leaves() and nodes == 2 * leaves - 1
        j48 = J48Tree(random_state=seed).fit(X, y)
        assert (j48.get_n_leaves(), j48.tree_.node_count) == (leaves, nodes)


# ------------------------------------------------------------------------------ boosting
def test_boosting_perfect_tree_stops_after_one_model():
    X, y = load_iris(return_X_y=True)
    base = J48Tree(min_samples_leaf=1, collapse=False)
    boost = AdaBoostM1(base, n_estimators=10, random_state=0).fit(X, y)
    assert boost.n_models_ == 1 and boost.resampling_ is False
    single = clone(base).set_params(random_state=boost.estimators_[0].random_state).fit(X, y)
    np.testing.assert_allclose(boost.predict_proba(X), single.predict_proba(X))


def test_boosting_reweights_like_weka():
    X, y = load_iris(return_X_y=True)
    stump = DecisionTreeClassifier(max_depth=1)
    boost = AdaBoostM1(stump, n_estimators=3, random_state=0).fit(X, y)
    assert boost.n_models_ == 3
    # first round by hand: a stump separates one class; error = 50 / 150 = 1/3
    first = clone(stump).fit(X, y)
    eps = np.mean(first.predict(X) != y)
    np.testing.assert_allclose(boost.estimator_errors_[0], eps)
    np.testing.assert_allclose(boost.estimator_weights_[0], np.log((1 - eps) / eps))
    w = np.ones(len(y))
    wrong = first.predict(X) != y
    w[wrong] *= (1 - eps) / eps
    w *= len(y) / w.sum()
    second = clone(stump).fit(X, y, sample_weight=w)
    np.testing.assert_allclose(boost.estimator_errors_[1],
                               w[second.predict(X) != y].sum() / w.sum())
    # prediction: Weka's logs2probs (softmax) of the summed vote weights
    votes = np.zeros((len(y), 3))
    for est, beta in zip(boost.estimators_, boost.estimator_weights_):
        votes[np.arange(len(y)), est.predict(X)] += beta
    expected = np.exp(votes - votes.max(1, keepdims=True))
    expected /= expected.sum(1, keepdims=True)
    np.testing.assert_allclose(boost.predict_proba(X), expected)
    assert boost.score(X, y) > first.score(X, y)


def test_boosting_stops_when_error_reaches_half():
    X, y = load_iris(return_X_y=True)
    boost = AdaBoostM1(DummyClassifier(strategy="most_frequent"), random_state=0).fit(X, y)
    assert boost.n_models_ == 1  # error 2/3 >= 0.5: the first model is kept alone


def test_boosting_mlp_pipeline_resamples(small):
    X = encode_features(small, attribute_columns(small))
    y = small["label"].to_numpy()
    model = build_model("boosting_mlp", {"mlp": {"epochs": 10}}, X.shape[1], 8, 0)
    model.fit(X, y)
    assert model.resampling_ is True and 1 <= model.n_models_ <= 10
    proba = model.predict_proba(X)
    np.testing.assert_allclose(proba.sum(axis=1), 1.0)
    params = model.get_params()
    assert params["n_estimators"] == 10
    assert clone(model).get_params()["use_resampling"] == "auto"
    # Weka's reweighting is available too: the weights go to the Pipeline's MLP step
    hyper = {"mlp": {"epochs": 10}, "boosting": {"use_resampling": False, "n_estimators": 3}}
    weighted = build_model("boosting_mlp", hyper, X.shape[1], 8, 0).fit(X, y)
    assert weighted.resampling_ is False and 1 <= weighted.n_models_ <= 3
    knn = Pipeline([("scale", MinMaxScaler()), ("knn", KNeighborsClassifier())])
    with pytest.raises(ValueError, match="cannot take sample weights"):
        AdaBoostM1(knn, use_resampling=False).fit(X, y)


def test_boosting_is_deterministic(small):
    X = encode_features(small, attribute_columns(small))
    y = small["label"].to_numpy()
    a = build_model("boosting_tree", None, X.shape[1], 8, 5).fit(X, y).predict_proba(X)
    b = build_model("boosting_tree", None, X.shape[1], 8, 5).fit(X, y).predict_proba(X)
    np.testing.assert_array_equal(a, b)


# ------------------------------------------------------------------------------ folds
def test_java_random_matches_java():
    # java.util.Random(0).nextInt() == -1155484576, Random(42).nextInt() == -1170105035;
    # nextInt(2**30) takes the top 30 bits of the same draw.
    for seed, first_int in ((0, -1155484576), (42, -1170105035)):
        unsigned = first_int & 0xFFFFFFFF
        assert java_random_ints(seed, [2**30]) == [unsigned >> 2]
        assert java_random_ints(seed, [1000]) == [(unsigned >> 1) % 1000]


def test_weka_folds_partition_and_stratify():
    y = np.repeat([f"c{i}" for i in range(50)], 6)  # the dissertation's shape: 6 per class
    fold = weka_cv_fold_ids(y.tolist(), 10, 1)
    assert sorted(np.bincount(fold).tolist()) == [30] * 10
    for c in np.unique(y):
        assert np.bincount(fold[y == c], minlength=10).max() == 1  # spread over 6 folds
    assert np.array_equal(fold, weka_cv_fold_ids(y.tolist(), 10, 1))
    assert not np.array_equal(fold, weka_cv_fold_ids(y.tolist(), 10, 2))


def test_make_folds_is_a_function_of_y_and_seed():
    y = np.repeat(["a", "b", "c"], [7, 12, 5])
    folds = make_folds(y, n_folds=5, repeats=2, seed=3)
    assert len(folds) == 2 and all(len(rep) == 5 for rep in folds)
    for rep in folds:
        tests = np.concatenate([te for _, te in rep])
        assert sorted(tests.tolist()) == list(range(len(y)))
        for tr, te in rep:
            assert not set(tr) & set(te)
    assert not all(np.array_equal(a[1], b[1]) for a, b in zip(folds[0], folds[1]))
    again = make_folds(y, n_folds=5, repeats=2, seed=3)
    assert all(np.array_equal(a[1], b[1]) for r0, r1 in zip(folds, again)
               for a, b in zip(r0, r1))


def test_make_folds_sklearn_policy():
    y = np.repeat(["a", "b", "tiny"], [10, 10, 4])
    with pytest.raises(ValueError, match="'tiny' has only 4"):
        make_folds(y, 10, stratification="sklearn")
    reduced = make_folds(y, 10, stratification="sklearn", min_class_policy="reduce")
    assert len(reduced[0]) == 4
    ok = make_folds(np.repeat(["a", "b"], 10), 5, stratification="sklearn", seed=0)
    assert len(ok[0]) == 5


# ------------------------------------------------------------------------------ ROC
def test_weighted_roc_auc_hand_case():
    y = ["a", "a", "b", "b", "c"]
    proba = np.array([
        [0.6, 0.3, 0.1],
        [0.4, 0.4, 0.2],
        [0.4, 0.5, 0.1],
        [0.2, 0.2, 0.6],
        [0.1, 0.2, 0.7],
    ])
    # a: positives 0.6, 0.4 vs negatives 0.4, 0.2, 0.1 -> (3 + 0.5 + 1 + 1) / 6 = 11/12
    # b: positives 0.5, 0.2 vs negatives 0.3, 0.4, 0.2 -> (3 + 0.5) / 6 = 7/12
    # c: 0.7 above all four negatives -> 1
    per = per_class_roc_auc(y, proba, ["a", "b", "c"])
    assert per == pytest.approx({"a": 11 / 12, "b": 7 / 12, "c": 1.0})
    assert weighted_roc_auc(y, proba, ["a", "b", "c"]) == pytest.approx(0.8)
    assert weighted_roc_auc(y, proba, ["a", "b", "c"]) == pytest.approx(
        roc_auc_score(y, proba, multi_class="ovr", average="weighted"))


def test_weighted_roc_auc_matches_sklearn_and_skips_absent_classes():
    rng = np.random.default_rng(0)
    y = rng.choice(["a", "b", "c", "d"], size=60)
    proba = rng.dirichlet(np.ones(4), size=60).round(1)  # rounding makes ties
    proba /= proba.sum(1, keepdims=True)
    ours = weighted_roc_auc(y, proba, ["a", "b", "c", "d"])
    assert ours == pytest.approx(roc_auc_score(y, proba, multi_class="ovr",
                                               average="weighted", labels=["a", "b", "c", "d"]))
    # a class never true is skipped (no ROC area), the rest are weighted by their counts
    y2 = np.where(y == "d", "a", y)
    per = per_class_roc_auc(y2, proba, ["a", "b", "c", "d"])
    assert set(per) == {"a", "b", "c"}


# ------------------------------------------------------------------------------ run_model
def test_every_model_runs_and_is_loadable(small, tmp_path):
    import skops.io as sio

    cols = attribute_columns(small)
    X = encode_features(small, cols)
    y = small["label"].to_numpy()
    for name in MODEL_NAMES:
        metrics, pred = run_model(small, name, FAST, {"folds": 3, "seed": 2})
        assert 0.0 <= metrics["accuracy"] <= 1.0, name
        assert metrics["n_correct"] + metrics["n_incorrect"] == len(small)
        assert len(pred) == len(small)
        proba = pred[[c for c in pred.columns if c.startswith("proba.")]].to_numpy()
        np.testing.assert_allclose(proba.sum(axis=1), 1.0, atol=1e-6)
        model = build_model(name, FAST, len(cols), 8, 0).fit(X, y)
        untrusted = set(sio.get_untrusted_types(data=sio.dumps(model)))
        assert untrusted <= ALLOWED_TYPES, (name, untrusted - ALLOWED_TYPES)


def test_run_model_metrics_for_the_tree(small):
    metrics, pred = run_model(small, "tree", None, {"folds": 10, "seed": 1})
    n = len(small)
    assert metrics["folds_used"] == 10 and metrics["n_objects"] == n
    assert metrics["accuracy"] == pytest.approx(np.mean(pred["true"] == pred["predicted"]))
    assert metrics["n_correct"] == int((pred["true"] == pred["predicted"]).sum())
    cm = np.array(metrics["confusion_matrix"]["matrix"])
    assert cm.sum() == n and np.trace(cm) == metrics["n_correct"]
    assert metrics["n_nodes"] == 2 * metrics["n_leaves"] - 1
    assert metrics["build_time_s"] > 0 and metrics["cv_time_s"] > 0
    classes = metrics["confusion_matrix"]["labels"]
    proba = pred[[f"proba.{c}" for c in classes]].to_numpy()
    assert metrics["weighted_roc_auc"] == pytest.approx(
        weighted_roc_auc(pred["true"], proba, classes))
    assert set(metrics["per_class"]) == set(classes)
    assert list(pred.columns[:5]) == ["object_id", "repeat", "fold", "true", "predicted"]


def test_same_folds_for_every_model(small):
    _, a = run_model(small, "tree", None, {"folds": 5, "seed": 4})
    _, b = run_model(small, "forest", None, {"folds": 5, "seed": 4})
    fa = a.set_index("object_id")["fold"].sort_index()
    fb = b.set_index("object_id")["fold"].sort_index()
    assert fa.equals(fb)
    expected = make_folds(small["label"], 5, 1, 4)[0]
    for f, (_, te) in enumerate(expected):
        assert set(small["object_id"].iloc[te]) == set(fa[fa == f].index)


def test_run_model_repeats_holdout_and_columns(small):
    metrics, pred = run_model(small, "forest", None, {"folds": 3, "repeats": 2, "seed": 0})
    assert len(pred) == 2 * len(small) and len(metrics["accuracy_per_repeat"]) == 2
    assert metrics["accuracy"] == pytest.approx(np.mean(metrics["accuracy_per_repeat"]))
    hold, hp = run_model(small, "tree", None, {"protocol": "holdout"})
    assert hold["n_objects"] == int((small["split"] == "test").sum()) == len(hp)
    assert set(hp["object_id"]) == set(small.loc[small["split"] == "test", "object_id"])
    few, _ = run_model(small, "tree", None, {"folds": 3}, columns=["size_class", "symmetry"])
    assert few["n_attributes"] == 2
    boost, _ = run_model(small, "boosting_tree", None, {"folds": 3})
    assert 1 <= boost["n_models"] <= 10 and len(boost["n_models_per_fold"]) == 3
    with pytest.raises(ConfigError):
        run_model(small, "tree", None, {"protocol": "bootstrap"})


def test_training_split_cv_is_the_cv_of_the_training_rows_alone(small):
    """Under holdout, ``train_cv`` cross-validates the train split as a ``cv`` run on those
    rows alone would, and leaves the test split's numbers as they were."""
    holdout = {"protocol": "holdout", "folds": 3, "seed": 2}
    plain, plain_pred = run_model(small, "tree", None, holdout)
    both, both_pred = run_model(small, "tree", None, {**holdout, "train_cv": True})
    assert "train_cv" not in plain
    pd.testing.assert_frame_equal(both_pred, plain_pred)
    assert both["accuracy"] == plain["accuracy"] and both["accuracy_se"] == plain["accuracy_se"]
    train = small[small["split"] == "train"].reset_index(drop=True)
    alone, _ = run_model(train.drop(columns="split"), "tree", None, {"folds": 3, "seed": 2})
    cv = both["train_cv"]
    assert cv["n_objects"] == len(train) == sum(cv["fold_sizes"][0])
    for key in ("accuracy", "accuracy_se", "fold_accuracies", "fold_sizes", "test_train_ratio",
                "weighted_roc_auc", "fold_weighted_roc_auc"):
        assert cv[key] == alone[key], key


def test_training_split_cv_never_reads_a_test_row(small):
    shifted = small.copy()
    test = shifted["split"] == "test"
    columns = list(shifted.select_dtypes("number").columns)
    shifted.loc[test, columns] = shifted.loc[test, columns].to_numpy()[::-1] * 3.0 + 1.0
    evaluation = {"protocol": "holdout", "folds": 3, "seed": 2, "train_cv": True}
    original, _ = run_model(small, "forest", None, evaluation)
    changed, _ = run_model(shifted, "forest", None, evaluation)
    assert changed["train_cv"] == {**original["train_cv"], "cv_time_s": changed["train_cv"]["cv_time_s"]}
    assert changed["accuracy"] != original["accuracy"] or changed["weighted_roc_auc"] != original["weighted_roc_auc"]


def test_stacking_handles_classes_smaller_than_its_folds(small):
    # 10 internal folds with ~6-7 objects per class in each training set (Weka's -X 10)
    model = build_model("stacking_forest", {"mlp": {"epochs": 5}}, 5, 8, 0)
    sub = small.iloc[::1]
    X = encode_features(sub, ["size_class", "symmetry", "D1.fourier.a0", "D2.fourier.a0",
                              "poly.p00"])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no sklearn warning about too-small classes
        model.fit(X[::2], sub["label"].to_numpy()[::2])
    assert model.predict_proba(X).shape == (len(sub), 8)


def test_missing_values_are_tolerated(small):
    df = small.copy()
    df.loc[df.index[::7], "D1.fourier.a0"] = np.nan
    for name in ("tree", "mlp", "boosting_tree"):
        metrics, _ = run_model(df, name, FAST, {"folds": 3})
        assert 0 <= metrics["accuracy"] <= 1


# ------------------------------------------------------------------------------ persistence
class _Foreign(ClassifierMixin, BaseEstimator):
    """An estimator type outside the allow-list."""

    def fit(self, X, y):
        self.classes_ = np.unique(y)
        return self


def test_save_load_round_trip(small, tmp_path):
    cols = attribute_columns(small)
    X = encode_features(small, cols)
    y = small["label"].to_numpy()
    meta = {"vector": "fourier_polynomial", "columns": cols, "classes": sorted(set(y)),
            "pipeline": {"bins": 64}, "code": {"version": "test"}}
    for name in ("tree", "boosting_tree", "stacking_mlp"):
        model = build_model(name, FAST, len(cols), 8, 1).fit(X, y)
        path = tmp_path / f"{name}.skops"
        save_model(path, model, meta)
        loaded, meta2 = load_model(path)
        assert meta2 == meta and read_metadata(path) == meta
        np.testing.assert_array_equal(loaded.predict_proba(X), model.predict_proba(X))
        np.testing.assert_array_equal(loaded.predict(X), model.predict(X))


def test_load_refuses_pickles_tampering_and_foreign_types(small, tmp_path):
    cols = attribute_columns(small)
    X = encode_features(small, cols)
    y = small["label"].to_numpy()
    model = build_model("tree", None, len(cols), 8, 1).fit(X, y)
    pkl = tmp_path / "model.pkl"
    pkl.write_bytes(pickle.dumps(model))
    with pytest.raises(CloudsigError, match="not a cloudsig model file"):
        load_model(pkl)

    good = tmp_path / "good.skops"
    save_model(good, model, {"columns": cols})
    # tamper with the metadata entry: rewrite the zip with edited columns
    tampered = tmp_path / "tampered.skops"
    with zipfile.ZipFile(good) as src, zipfile.ZipFile(tampered, "w") as dst:
        for info in src.infolist():
            data = src.read(info.filename)
            if info.filename == METADATA_ENTRY:
                data = data.replace(b'"size_class"', b'"size_klass"')
            dst.writestr(info, data)
    with pytest.raises(CloudsigError, match="checksum mismatch"):
        load_model(tampered)

    foreign = tmp_path / "foreign.skops"
    save_model(foreign, _Foreign().fit(X, y), {})
    with pytest.raises(CloudsigError, match="allow-list"):
        load_model(foreign)


def test_values_beyond_float32_are_clipped_with_a_warning_instead_of_becoming_infinite():
    """The text's free gauss8 fits can give amplitudes of 1e42: the encoding clips them to
    float32's largest value (the trees split in float32) and says so, rather than turn them
    into inf; a matrix within range is encoded as it is."""
    import warnings

    import pandas as pd

    from cloudsig.learning.columns import encode_features

    frame = pd.DataFrame({"object_id": ["a", "b"], "label": ["x", "y"], "size_class": ["small", "large"],
                          "D1.gauss.a1": [1.9e42, -2.0], "symmetry": [0.5, np.nan]})
    columns = ["size_class", "D1.gauss.a1", "symmetry"]
    with pytest.warns(UserWarning, match=r"1 value\(s\) beyond the range of float32 .*D1\.gauss\.a1"):
        clipped = encode_features(frame, columns, dtype=np.float32)
    assert clipped.dtype == np.float32 and clipped[0, 1] == np.finfo(np.float32).max
    assert not np.isinf(clipped).any() and np.isnan(clipped[1, 2])
    with pytest.warns(UserWarning, match="beyond the range of float32"):
        wide = encode_features(frame, columns, dtype=np.float64)
    assert wide.dtype == np.float64 and wide[0, 1] == np.finfo(np.float32).max
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        narrow = encode_features(frame.assign(**{"D1.gauss.a1": [3.0, -2.0]}), columns, dtype=np.float32)
    assert narrow.dtype == np.float32 and narrow[0, 1] == 3.0


def test_the_forest_splits_size_class_one_branch_per_value_as_weka_reads_it(small):
    """Column types reach the model builder: Weka's forest takes ``size_class`` as the nominal
    attribute of the ARFF header (five values), in every model that contains a forest."""
    from cloudsig.learning.columns import nominal_attributes
    from cloudsig.learning.estimators.random_forest import WekaRandomForest

    columns = attribute_columns(small)
    where = columns.index("size_class")
    assert nominal_attributes(columns) == {where: 5}
    assert nominal_attributes(["symmetry", "poly.p00"]) == {}
    _, _, forest = run_model(small, "forest", None, {"folds": 3}, return_model=True)
    assert forest.nominal_features == [where] and forest.nominal_values == [5]
    assert all(tree.nominal_features == [where] for tree in forest.estimators_)
    _, _, bagged = run_model(small, "bagging_forest", FAST, {"folds": 3}, return_model=True)
    assert all(member.nominal_features == [where] for member in bagged.estimators_)
    _, _, stacked = run_model(small, "stacking_tree", FAST, {"folds": 3}, return_model=True)
    stacked_forest = dict(stacked.named_estimators_)["forest"]
    assert isinstance(stacked_forest, WekaRandomForest) and stacked_forest.nominal_features == [where]
    _, _, numeric = run_model(small, "forest", None, {"folds": 3}, columns=["symmetry", "D1.fourier.a0"],
                              return_model=True)
    assert numeric.nominal_features is None


def test_the_linear_model_standardizes_so_an_attributes_unit_does_not_matter():
    rng = np.random.default_rng(4)
    X = rng.normal(size=(90, 3))
    y = np.where(X[:, 0] + X[:, 1] > 0, "a", "b")
    fitted = build_model("linear", {}, 3, 2, seed=1).fit(X, y)
    rescaled = build_model("linear", {}, 3, 2, seed=1).fit(X * [1000.0, 0.001, 1.0], y)
    assert np.mean(fitted.predict(X) == y) > 0.95
    assert np.allclose(fitted.predict_proba(X), rescaled.predict_proba(X * [1000.0, 0.001, 1.0]))
    from cloudsig.learning.model_selection.selection import Candidate, candidate_size

    assert candidate_size(Candidate("linear@v", "v", "linear"), 3) == 1  # the simplest candidate there is

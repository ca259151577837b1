"""The shared stacking base layer (cloudsig.learning.estimators.stacking) gives the one-model results."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from test_learning import FAST, synthetic_matrix

from cloudsig.errors import CloudsigError
from cloudsig.learning.model_selection.evaluation import compute_base_layers, run_model
from cloudsig.learning.estimators.stacking import FULL_FIT, layers_from_frame, layers_to_frame

METAS = ("stacking_tree", "stacking_mlp", "stacking_forest")


@pytest.fixture(scope="module")
def small() -> pd.DataFrame:
    return synthetic_matrix(n_classes=5, per_class=8)


@pytest.mark.parametrize("evaluation", [{"folds": 4, "seed": 3}, {"protocol": "holdout"},
                                        {"protocol": "holdout", "folds": 3, "train_cv": True},
                                        {"folds": 3, "repeats": 2, "seed": 0}])
def test_shared_base_layer_gives_the_stacking_classifiers_predictions(small, evaluation):
    layers = compute_base_layers(small, FAST, evaluation)
    for model in METAS:
        metrics, expected = run_model(small, model, FAST, evaluation)
        shared_metrics, shared = run_model(small, model, FAST, evaluation, base_layers=layers)
        pd.testing.assert_frame_equal(shared, expected)
        assert shared_metrics["accuracy"] == metrics["accuracy"]
        assert shared_metrics["weighted_roc_auc"] == metrics["weighted_roc_auc"]
        if "train_cv" in metrics:
            assert shared_metrics["train_cv"]["fold_accuracies"] == metrics["train_cv"]["fold_accuracies"]
        assert shared_metrics["stacking_cv_folds"] == metrics["stacking_cv_folds"] == 3


def test_base_layer_round_trips_through_its_table(small, tmp_path):
    evaluation = {"folds": 4, "seed": 3}
    layers = compute_base_layers(small, FAST, evaluation)
    n_splits = 1 + 4  # the full fit and four folds
    assert set(layers) == {FULL_FIT} | {(0, f) for f in range(4)} and len(layers) == n_splits
    # 3 base models x 5 class probabilities; the full fit has no test rows under cv
    assert layers[FULL_FIT].meta_train.shape == (len(small), 15)
    assert layers[FULL_FIT].meta_test.shape == (0, 15)
    path = tmp_path / "layer.parquet"
    layers_to_frame(layers, small["object_id"].to_numpy()).to_parquet(path)
    back = layers_from_frame(pd.read_parquet(path), small["object_id"].to_numpy(), str(path))
    _, expected = run_model(small, "stacking_mlp", FAST, evaluation, base_layers=layers)
    _, again = run_model(small, "stacking_mlp", FAST, evaluation, base_layers=back)
    pd.testing.assert_frame_equal(again, expected)


def test_base_layer_of_another_matrix_or_other_folds_is_refused(small, tmp_path):
    layers = compute_base_layers(small, FAST, {"folds": 4, "seed": 3})
    frame = layers_to_frame(layers, small["object_id"].to_numpy())
    shuffled = small["object_id"].to_numpy()[::-1]
    with pytest.raises(CloudsigError, match="another feature matrix"):
        layers_from_frame(frame, shuffled, "layer.parquet")
    with pytest.raises(CloudsigError, match="another evaluation protocol"):
        run_model(small, "stacking_tree", FAST, {"folds": 4, "seed": 9}, base_layers=layers)
    with pytest.raises(ValueError, match="does not stack"):
        run_model(small, "tree", FAST, {"folds": 4, "seed": 3}, base_layers=layers)


def test_binary_base_layer_drops_the_first_probability_column():
    two = synthetic_matrix(n_classes=2, per_class=12)
    layers = compute_base_layers(two, FAST, {"folds": 3})
    assert layers[FULL_FIT].meta_train.shape == (len(two), 3)  # one column per base model
    _, expected = run_model(two, "stacking_forest", FAST, {"folds": 3})
    _, shared = run_model(two, "stacking_forest", FAST, {"folds": 3}, base_layers=layers)
    np.testing.assert_array_equal(shared.filter(like="proba.").to_numpy(),
                                  expected.filter(like="proba.").to_numpy())

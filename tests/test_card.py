"""The model card's score: the chosen run's accuracy with its standard error, 95 % interval and
the method behind them, rebuilt from the best model's entry where the entry lacks them, and the
bare score of an entry (or model file) that predates them."""

from __future__ import annotations

import pytest

from cloudsig.recognizer.card import accuracy_uncertainty, card_metadata, format_card, model_card

CV = {"protocol": "cv", "cv": {"folds": 10, "repeats": 1}}
DATASET = {"kind": "synthetic", "root": None, "units": "m"}
# t_{0.975, 9} = 2.262157 (10 folds), z_{0.975} = 1.959964
T9, Z = 2.2621571628, 1.9599639845


def _best(**extra) -> dict:
    return {"model": "tree", "accuracy": 0.75, "weighted_roc_auc": 0.9, **extra}


def _card(best: dict, evaluation: dict = CV) -> dict:
    metadata = {"vector": "fourier_polynomial", "model": "tree", "columns": ["symmetry"], "classes": ["cup", "mug"],
                "hyperparameters": {}, "n_training_objects": 8, "code": {"cloudsig": "x", "git": "abc"}, "seed": 1}
    metadata.update(card_metadata(["cup"] * 3 + ["mug"] * 5, best, evaluation, DATASET, "d1g35t"))
    return model_card(metadata)


def test_the_cv_interval_is_rebuilt_from_the_folds_of_the_best_entry():
    best = _best(accuracy_se=0.03, fold_accuracies=[[0.7, 0.8] * 5], fold_sizes=[[30] * 10], test_train_ratio=1 / 9)
    got = accuracy_uncertainty(best, "cv")
    assert got["accuracy_se"] == 0.03
    assert got["accuracy_ci_low"] == pytest.approx(0.75 - T9 * 0.03)  # 0.682135
    assert got["accuracy_ci_high"] == pytest.approx(0.75 + T9 * 0.03)  # 0.817865
    assert got["accuracy_se_method"] == "corrected resampled (Nadeau-Bengio) over 10 folds"


def test_the_holdout_interval_is_binomial_and_clipped_at_one():
    best = _best(accuracy=0.98, accuracy_se=0.02, fold_accuracies=[[0.98]], fold_sizes=[[100]])
    got = accuracy_uncertainty(best, "holdout")
    assert got["accuracy_ci_low"] == pytest.approx(0.98 - Z * 0.02)  # 0.940801
    assert got["accuracy_ci_high"] == 1.0  # 0.98 + 0.0392 clipped
    assert got["accuracy_se_method"] == "binomial over the 100 test objects"


def test_an_entry_s_own_interval_and_method_win():
    best = _best(accuracy_se=0.03, accuracy_ci_low=0.69, accuracy_ci_high=0.81, accuracy_se_method="given",
                 fold_accuracies=[[0.75] * 10])
    assert accuracy_uncertainty(best, "cv") == {"accuracy_se": 0.03, "accuracy_ci_low": 0.69,
                                                "accuracy_ci_high": 0.81, "accuracy_se_method": "given"}


def test_the_card_shows_the_standard_error_interval_and_method():
    card = _card(_best(accuracy_se=0.03, fold_accuracies=[[0.7, 0.8] * 5], fold_sizes=[[30] * 10]))
    assert card["selection"]["accuracy_se"] == 0.03
    text = format_card(card)
    score = next(line for line in text.splitlines() if line.strip().startswith("score"))
    assert "accuracy 0.7500 ± 0.0300 (standard error), weighted ROC area 0.9000 (10-fold cross-validation" in score
    interval = next(line for line in text.splitlines() if line.strip().startswith("accuracy interval"))
    assert interval.split("accuracy interval", 1)[1].strip() == (
        "95 % interval 0.6821 to 0.8179; standard error corrected resampled (Nadeau-Bengio) over 10 folds")


def test_a_card_without_the_standard_error_shows_the_bare_score():
    card = _card(_best())
    assert "accuracy_se" not in card["selection"]
    text = format_card(card)
    assert "accuracy 0.7500, weighted ROC area 0.9000 (10-fold cross-validation" in text
    assert "±" not in text and "accuracy interval" not in text

"""Calibrated confidence and the "unknown" answer (cloudsig.recognizer.confidence): a known
miscalibration undone, the expected calibration error by hand, the threshold's operating point,
and a class left out of training answered "unknown"."""

import numpy as np
import pandas as pd
import pytest

from cloudsig.recognizer.confidence import (
    Calibration,
    expected_calibration_error,
    fit_calibration,
    out_of_fold_probabilities,
    rejection_threshold,
    reliability_bins,
)


def _overconfident(n: int = 3000, k: int = 5, power: float = 3.0, seed: int = 0):
    """Labels drawn from softmax(z) and a model that reports softmax(power z): too sure of itself,
    by a temperature of exactly ``power``."""
    rng = np.random.default_rng(seed)
    z = rng.normal(0.0, 1.2, (n, k))
    true = np.exp(z) / np.exp(z).sum(axis=1, keepdims=True)
    y = np.array([rng.choice(k, p=p) for p in true])
    reported = np.exp(power * z) / np.exp(power * z).sum(axis=1, keepdims=True)
    return reported, true, y


def test_temperature_scaling_recovers_a_known_temperature_and_removes_the_miscalibration():
    reported, true, y = _overconfident()
    calibration, losses = fit_calibration(reported, y)
    assert calibration.method == "temperature"
    assert calibration.temperature == pytest.approx(3.0, rel=0.1)
    assert losses["temperature"] < losses["none"]
    before = expected_calibration_error(reported.max(axis=1), reported.argmax(axis=1) == y)
    calibrated = calibration.apply(reported)
    after = expected_calibration_error(calibrated.max(axis=1), calibrated.argmax(axis=1) == y)
    ideal = expected_calibration_error(true.max(axis=1), true.argmax(axis=1) == y)
    assert before > 0.2 and after < 0.03 and after < ideal + 0.01
    np.testing.assert_allclose(calibrated.sum(axis=1), 1.0)
    # temperature scaling never changes the answer, only how sure it is
    assert (calibrated.argmax(axis=1) == reported.argmax(axis=1)).all()


def test_a_calibrated_model_keeps_no_calibration():
    _, true, y = _overconfident()
    calibration, losses = fit_calibration(true, y)
    assert calibration.method in ("none", "temperature")
    assert calibration.method == "none" or calibration.temperature == pytest.approx(1.0, abs=0.1)


def test_a_calibration_round_trips_through_plain_numbers():
    reported, _, y = _overconfident(n=600)
    for method in ("none", "temperature", "isotonic"):
        calibration, _ = fit_calibration(reported, y, methods=(method,))
        back = Calibration.from_dict(calibration.to_dict())
        np.testing.assert_array_equal(back.apply(reported[:50]), calibration.apply(reported[:50]))
    with pytest.raises(ValueError, match="unknown calibration"):
        Calibration.from_dict({"method": "platt"})


def test_expected_calibration_error_by_hand():
    # bin [0.5, 0.6): 0.55 twice, one right -> |0.5 - 0.55| ; bin [0.9, 1.0]: 0.95 twice, both right -> 0.05
    conf = [0.55, 0.55, 0.95, 0.95]
    hit = [True, False, True, True]
    bins = reliability_bins(conf, hit, bins=10)
    assert [(b["low"], b["n"], b["accuracy"]) for b in bins] == [(0.5, 2, 0.5), (pytest.approx(0.9), 2, 1.0)]
    assert expected_calibration_error(conf, hit, bins=10) == pytest.approx(0.5 * 0.05 + 0.5 * 0.05)


def test_the_threshold_keeps_the_stated_share_of_the_correct_answers():
    conf = np.array([0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99, 0.1, 0.35])
    hit = np.array([True] * 10 + [False, False])
    assert rejection_threshold(conf, hit, 1.0) == 0.2  # keep every correct answer
    threshold = rejection_threshold(conf, hit, 0.8)  # may lose 2 of the 10 correct ones
    assert threshold == 0.4 and (conf[hit] >= threshold).mean() == 0.8
    assert rejection_threshold(conf, np.zeros(12, dtype=bool), 0.9) == 0.0
    with pytest.raises(ValueError):
        rejection_threshold(conf, hit, 0.0)


def _three_known_and_one_between(seed: int = 0, n: int = 40):
    """Classes a, b, c around 0, 4 and 8 on one axis (noise on a second); class "new" at 2 and 6,
    where no training class lives: between a and b, and between b and c."""
    rng = np.random.default_rng(seed)
    centres = {"a": 0.0, "b": 4.0, "c": 8.0}
    X = np.vstack([np.column_stack([rng.normal(c, 0.7, n), rng.normal(0, 1, n)]) for c in centres.values()])
    y = np.repeat(list(centres), n)
    new = np.column_stack([rng.choice([2.0, 6.0], n) + rng.normal(0, 0.15, n), rng.normal(0, 1, n)])
    return X, y, new


def test_a_class_left_out_of_training_is_mostly_answered_unknown():
    from cloudsig.learning.models import build_model
    from cloudsig.recognizer.confidence import confidence_report

    X, y, new = _three_known_and_one_between()
    hp = {"forest": {"n_estimators": 100}}
    proba, classes = out_of_fold_probabilities(X, y, "forest", hp, seed=3, folds=5)
    report = confidence_report(proba, y, list(classes), keep_correct=0.95, folds=5, seed=3)
    assert report["unknown_share"] < 0.1  # the known classes are mostly answered
    model = build_model("forest", hp, 2, 3, 3).fit(X, y)
    calibration = Calibration.from_dict(report["calibration"])
    unseen = calibration.apply(model.predict_proba(new)).max(axis=1)
    assert (unseen < report["threshold"]).mean() >= 0.7
    Xk, yk, _ = _three_known_and_one_between(seed=1)
    known = calibration.apply(model.predict_proba(Xk))
    kept = (known.max(axis=1) >= report["threshold"]) & (classes[known.argmax(axis=1)] == yk)
    plain = classes[known.argmax(axis=1)] == yk
    assert kept.mean() >= 0.9 * plain.mean()


def test_out_of_fold_probabilities_never_see_their_own_row():
    # a 1-nearest-neighbour-like forest would give every row its own label in-sample; out of
    # fold, a row whose label is flipped is predicted as its neighbours' class
    X, y, _ = _three_known_and_one_between(n=30)
    y = y.copy()
    y[0] = "c"  # an "a" point labelled c
    proba, classes = out_of_fold_probabilities(X, y, "forest", {"forest": {"n_estimators": 50}}, seed=1)
    assert classes[proba[0].argmax()] == "a"
    assert pd.Series(classes[proba.argmax(axis=1)] == y).mean() > 0.9


def test_a_study_model_is_calibrated_only_from_out_of_fold_predictions_of_every_object(tmp_path):
    from cloudsig.recognizer.final_model import cross_validated_confidence

    reported, _, y = _overconfident(n=400, k=3)
    ids = [f"o{i}" for i in range(len(y))]
    frame = pd.DataFrame({"object_id": ids, "repeat": 0, "fold": np.arange(len(y)) % 10,
                          "true": [f"c{t}" for t in y], "predicted": [f"c{t}" for t in reported.argmax(axis=1)],
                          **{f"proba.c{j}": reported[:, j] for j in range(3)}})
    path = tmp_path / "model.parquet"
    frame.to_parquet(path)
    confidence = cross_validated_confidence(path, ids, {"keep_correct": 0.9}, seed=1)
    assert confidence["calibration"]["method"] == "temperature" and confidence["keep_correct"] == 0.9
    assert confidence["ece"] < confidence["ece_raw"] and confidence["reject"] is True
    frame.iloc[: len(y) // 2].to_parquet(path)  # a hold-out run's file: only some objects
    assert cross_validated_confidence(path, ids, {}, seed=1) == {}

"""The finalists' soft vote: scored from out-of-fold probabilities without a row's label
calibrating its own prediction, chosen only when it beats its members, fitted and saved as one
model on the joined vector (cloudsig.learning.estimators.soft_vote, .model_selection.selection)."""

import numpy as np
import pandas as pd
import pytest

from cloudsig.learning.estimators.soft_vote import SoftVote, cross_fitted_vote
from cloudsig.learning.estimators.temperature import temperature_scaled as scaled
from cloudsig.learning.model_selection.selection import Candidate, select, vote_vector


def halves(n_per_class: int = 30, seed: int = 0) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Three classes whose information is split between two vectors: ``first`` tells ``a``
    from the rest only, ``second`` tells ``b`` from ``c`` only (an ``a`` looks like either);
    each alone is right about two thirds of the time, their soft vote nearly always."""
    rng = np.random.default_rng(seed)
    labels = np.repeat(["a", "b", "c"], n_per_class)
    first = np.where(labels == "a", 2.0, 0.0)[:, None] + rng.normal(scale=0.3, size=(len(labels), 1))
    side = np.where(labels == "b", 2.0, np.where(labels == "c", -2.0, rng.choice([-2.0, 2.0], size=len(labels))))
    second = side[:, None]
    second = second + rng.normal(scale=0.3, size=(len(labels), 1))
    return labels, {"first": np.hstack([first, rng.normal(size=(len(labels), 1))]),
                    "second": np.hstack([second, rng.normal(size=(len(labels), 1))])}


FOREST = {"forest": {"n_estimators": 30}}


def test_no_rows_label_calibrates_its_own_prediction():
    rng = np.random.default_rng(1)
    truth = rng.integers(0, 3, size=40)
    members = [rng.dirichlet(np.ones(3), size=40) for _ in range(2)]
    folds = [(np.arange(20, 40), np.arange(20)), (np.arange(20), np.arange(20, 40))]
    _, vote, _ = cross_fitted_vote(members, truth, folds)
    flipped = truth.copy()
    flipped[:20] = (flipped[:20] + 1) % 3  # the first fold's labels: only its own predictions may not move
    _, vote_flipped, _ = cross_fitted_vote(members, flipped, folds)
    assert np.array_equal(vote[:20], vote_flipped[:20])
    assert not np.array_equal(vote[20:], vote_flipped[20:])


def test_a_vote_of_one_model_twice_is_that_model_scaled():
    rng = np.random.default_rng(2)
    truth = rng.integers(0, 3, size=30)
    member = rng.dirichlet(np.ones(3) * 0.5, size=30)
    folds = [(np.arange(15, 30), np.arange(15)), (np.arange(15), np.arange(15, 30))]
    accuracies, vote, temperatures = cross_fitted_vote([member, member], truth, folds)
    assert temperatures[0] == temperatures[1]
    _, alone, _ = cross_fitted_vote([member], truth, folds)
    assert np.allclose(vote, alone)
    assert accuracies == [float(np.mean(member[t].argmax(1) == truth[t])) for _, t in folds]  # scaling keeps the argmax


def test_the_fitted_vote_averages_its_members_scaled_probabilities_on_their_own_columns():
    from cloudsig.learning.models import build_model

    labels, matrices = halves()
    X = np.hstack([matrices["first"], matrices["second"]])
    members = [build_model("forest", FOREST, 2, 3, 1), build_model("forest", FOREST, 2, 3, 2)]
    vote = SoftVote(members, [[0, 1], [2, 3]], [1.5, 0.7]).fit(X, labels)
    alone = [build_model("forest", FOREST, 2, 3, s).fit(X[:, c], labels) for s, c in ((1, [0, 1]), (2, [2, 3]))]
    expected = (scaled(alone[0].predict_proba(X[:, [0, 1]]), 1.5) + scaled(alone[1].predict_proba(X[:, [2, 3]]), 0.7)) / 2
    assert np.allclose(vote.predict_proba(X), expected)
    assert np.array_equal(vote.predict(X), vote.classes_[expected.argmax(axis=1)])
    with pytest.raises(ValueError, match="one column list and one temperature per member"):
        SoftVote(members, [[0, 1]], [1.0, 1.0]).fit(X, labels)


def test_the_vote_is_chosen_when_it_beats_its_members_and_not_otherwise():
    labels, matrices = halves()
    candidates = [Candidate(f"forest@{v}", v, "forest", FOREST) for v in ("first", "second")]
    options = dict(folds=3, min_rows=1000, finalists=2, factor=2, seed=3)
    voted = select(matrices, labels, candidates, vote=True, **options)
    assert voted.chosen == "soft_vote@first+second" == voted.vote["candidate"]
    assert voted.vote["members"] == ["forest@first", "forest@second"]
    assert voted.vote["difference_vs_best_member"] > 0.2 and voted.vote["p_vs_best_member"] < 0.05
    assert voted.finalists[-1]["trees"] == 60  # the vote fits both members' trees
    plain = select(matrices, labels, candidates, vote=False, **options)
    assert plain.vote is None and plain.chosen in {c.name for c in candidates}
    # with the information in one vector, a member within one SE is simpler than the vote
    both = {"first": np.hstack([matrices["first"], matrices["second"]]), "second": matrices["second"]}
    alone = select(both, labels, candidates, vote=True, **options)
    assert alone.chosen == "forest@first"


def test_a_vote_recognizer_is_one_model_on_the_joined_vector_and_survives_its_file(tmp_path):
    from cloudsig.recognizer.persistence import load_model, save_model
    from cloudsig.recognizer.training import recognizer_from_matrices

    labels, matrices = halves(n_per_class=40)
    shared = np.random.default_rng(9).normal(size=len(labels))  # a column both vectors hold, as the polynomial
    matrices = {v: np.column_stack([shared, m[:, 0]]) for v, m in matrices.items()}
    split = np.tile(np.where(np.arange(40) % 2 == 0, "train", "test"), 3)
    ids = pd.DataFrame({"object_id": [f"o{i}" for i in range(len(labels))], "label": labels, "split": split})
    settings = {"vectors": ["first", "second"], "models": {"forest": {"model": "forest", "hyperparameters": FOREST}},
                "folds": {"small": 3, "large": 3, "large_from_rows": 10_000, "outer_small": 3, "outer_large": 3},
                "halving": {"factor": 2, "finalists": 2, "min_rows_per_class": 100}, "soft_vote": True}
    columns = {"first": ["shared", "f"], "second": ["shared", "s"]}
    estimator, metadata, report = recognizer_from_matrices(ids, matrices, columns, settings, {}, seed=4)
    assert metadata["model"] == "soft_vote" and metadata["vector"] == "first+second"
    assert metadata["columns"] == ["shared", "f", "s"]  # joined: each name once, in order
    assert metadata["soft_vote"]["members"] == ["forest@first", "forest@second"]
    assert report["test"]["accuracy"] > 0.9
    assert report["nested_cv"]["accuracy"] > 0.9
    assert all(f["chosen"].startswith("soft_vote@") for f in report["nested_cv"]["folds"])
    path = tmp_path / "vote.skops"
    save_model(path, estimator, {"columns": metadata["columns"]})
    loaded, _ = load_model(path)
    assert isinstance(loaded, SoftVote)
    X = np.column_stack([matrices["first"], matrices["second"][:, 1]])
    assert np.array_equal(loaded.predict_proba(X), estimator.predict_proba(X))
    from cloudsig.recognizer.card import format_card, model_card

    text = format_card(model_card({**metadata, "model": "soft_vote"}))
    line = next(line for line in text.splitlines() if line.strip().startswith("soft vote of"))
    assert "forest@first (T = " in line and "forest@second (T = " in line


def test_the_joined_columns_are_the_joined_vectors_attributes(chair_points, feature_params, default_config):
    from cloudsig.features.extraction import extract_features
    from cloudsig.features.matrices import vector_attributes
    from cloudsig.recognizer.training import joined_columns

    params = {**feature_params, "shape_functions": {**default_config["shape_functions"], "enabled": True}}
    features = extract_features(chair_points, params, object_seed=5)
    members = ["fourier_polynomial+ensemble_polynomial", "gaussian_sinusoid_polynomial"]
    columns = {v: vector_attributes(features, v)[0] for v in members}
    assert joined_columns(members, columns) == vector_attributes(features, vote_vector(members))[0]
    assert vote_vector(members) == "fourier_polynomial+ensemble_polynomial+gaussian_sinusoid_polynomial"

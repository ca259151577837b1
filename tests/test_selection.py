"""The recognizer's choice: successive halving, the one-standard-error rule and nested
cross-validation on the training rows only (cloudsig.learning.model_selection.selection, .recognizer)."""

import numpy as np
import pandas as pd
import pytest

from cloudsig.recognizer.training import recognizer_from_matrices, holdout_report, training_mask
from cloudsig.learning.model_selection.selection import (
    Candidate,
    candidate_size,
    choose_among_finalists,
    corrected_standard_error,
    fold_count,
    halving_schedule,
    nested_estimate,
    select,
    stratified_order,
)

FOREST_10 = {"model": "forest", "hyperparameters": {"forest": {"n_estimators": 10}}}
FOREST_40 = {"model": "forest", "hyperparameters": {"forest": {"n_estimators": 40}}}
SETTINGS = {
    "vectors": ["signal", "noise"],
    "models": {"forest_10": FOREST_10, "forest_40": FOREST_40},
    "folds": {"small": 3, "large": 3, "large_from_rows": 10_000, "outer_small": 3, "outer_large": 3},
    "halving": {"factor": 2, "finalists": 2, "min_rows_per_class": 10},
}


def blobs(n_per_class: int = 40, seed: int = 0) -> tuple[pd.DataFrame, dict[str, np.ndarray]]:
    """Three classes; the ``signal`` vector separates them, ``noise`` does not. Half of each
    class is the test split."""
    rng = np.random.default_rng(seed)
    labels = np.repeat(["a", "b", "c"], n_per_class)
    centres = {"a": [0.0, 0.0], "b": [3.0, 0.0], "c": [0.0, 3.0]}
    signal = np.array([centres[c] for c in labels]) + rng.normal(scale=0.8, size=(len(labels), 2))
    noise = rng.normal(size=(len(labels), 4))
    split = np.tile(np.where(np.arange(n_per_class) % 2 == 0, "train", "test"), 3)
    ids = pd.DataFrame({"object_id": [f"o{i}" for i in range(len(labels))], "label": labels, "split": split})
    return ids, {"signal": signal, "noise": noise}


def test_the_one_standard_error_rule_takes_the_simplest_finalist_within_one_se_of_the_best():
    # best: the 500-tree forest at 0.90 with fold accuracies 0.86 / 0.90 / 0.94 (corrected SE
    # sqrt((1/3 + 1/2) * 0.0016) = 0.0365); the 100-tree forest at 0.88 is within it, the
    # 10-tree one at 0.80 is not, so the rule takes the 100-tree forest
    names, sizes = [f"forest_{n}@v" for n in (500, 100, 10)], [500, 100, 10]
    scores = [[0.86, 0.90, 0.94], [0.87, 0.88, 0.89], [0.79, 0.80, 0.81]]
    assert corrected_standard_error(scores[0], 3) == pytest.approx(np.sqrt((1 / 3 + 1 / 2) * 0.0016))
    chosen = choose_among_finalists(names, scores, [200, 200, 200], sizes)
    assert chosen.chosen == "forest_100@v"
    assert chosen.runner_up == "forest_500@v"  # the best-scoring other finalist
    # with a tighter best (no spread) only the best itself is within one SE
    tight = choose_among_finalists(names, [[0.9, 0.9, 0.9], *scores[1:]], [200] * 3, sizes)
    assert tight.chosen == "forest_500@v"


def test_equal_trees_go_to_the_vector_with_fewer_attributes():
    chosen = choose_among_finalists(["forest@big", "forest@small"], [[0.8, 0.8], [0.79, 0.81]], [400, 100], [10, 10])
    assert chosen.chosen == "forest@small"


def test_candidate_size_counts_the_trees_each_candidate_fits():
    gb = Candidate("gb", "v", "gradient_boosting", {"gradient_boosting": {"max_iter": 300}})
    assert candidate_size(gb, n_classes=10) == 3000
    assert candidate_size(gb, n_classes=2) == 300
    assert candidate_size(Candidate("b", "v", "bagging_tree", {"bagging": {"n_estimators": 100}}), 10) == 100
    assert candidate_size(Candidate("t", "v", "tree"), 10) == 1


def test_the_halving_schedule_grows_to_every_row_and_stops_at_the_finalists():
    assert halving_schedule(3991, 20, factor=3, min_rows=100, finalists=3) == [443, 1330, 3991]
    assert halving_schedule(300, 20, factor=3, min_rows=500, finalists=3) == [300]  # too few rows: one round
    assert halving_schedule(100_000, 4, factor=3, min_rows=100, finalists=3) == [33333, 100000]


def test_folds_scale_with_the_rows():
    assert fold_count(300, 5, 3, 1500) == 5
    assert fold_count(3991, 5, 3, 1500) == 3


def test_every_prefix_of_the_stratified_order_keeps_the_class_shares():
    labels = np.repeat(["a", "b"], [30, 90])
    order = stratified_order(labels, seed=4)
    assert sorted(order.tolist()) == list(range(120))
    for n in (8, 20, 60):
        assert np.mean(labels[order[:n]] == "a") == pytest.approx(0.25, abs=1.5 / n)


def test_the_choice_finds_the_informative_vector():
    ids, matrices = blobs()
    candidates = [Candidate("forest_10@noise", "noise", "forest", FOREST_10["hyperparameters"]),
                  Candidate("forest_10@signal", "signal", "forest", FOREST_10["hyperparameters"])]
    chosen = select(matrices, ids["label"], candidates, folds=3, min_rows=30, finalists=1, factor=2, seed=3)
    assert chosen.chosen == "forest_10@signal"
    assert chosen.rounds[-1]["rows"] == len(ids)
    both = select(matrices, ids["label"], [*candidates, Candidate("forest_40@noise", "noise", "forest",
                                                                  FOREST_40["hyperparameters"])],
                  folds=3, min_rows=30, finalists=1, factor=2, seed=3, min_members=2)
    assert [(r["rows"], r.get("size_divisor")) for r in both.rounds] == [(30, 4), (60, 2), (120, None)]
    assert both.chosen == "forest_10@signal"


def test_nothing_outside_the_training_rows_changes_the_choice_or_its_estimate():
    ids, matrices = blobs()
    train = training_mask(ids["split"])
    poisoned = {name: m.copy() for name, m in matrices.items()}
    rng = np.random.default_rng(99)
    for name in poisoned:  # the test rows: other features, all of one class
        poisoned[name][~train] = rng.normal(scale=50.0, size=poisoned[name][~train].shape)
    poisoned_ids = ids.copy()
    poisoned_ids.loc[~train, "label"] = "a"
    columns = {"signal": ["x", "y"], "noise": ["n1", "n2", "n3", "n4"]}
    _, clean_meta, clean = recognizer_from_matrices(ids, matrices, columns, SETTINGS, {}, seed=5)
    _, poisoned_meta, dirty = recognizer_from_matrices(poisoned_ids, poisoned, columns, SETTINGS, {}, seed=5)
    assert clean["selection"] == dirty["selection"]
    assert clean["nested_cv"] == dirty["nested_cv"]
    assert clean_meta["recognizer"] == poisoned_meta["recognizer"]
    assert clean_meta["confidence"] == poisoned_meta["confidence"]  # calibration and threshold
    assert clean["confidence"] == dirty["confidence"]
    assert clean["n_training_objects"] == int(train.sum()) == 60
    # the test rows are read once, by the final model: the poisoned ones are mostly misread
    assert clean["test"]["accuracy"] > 0.8
    assert dirty["test"]["accuracy"] < clean["test"]["accuracy"]


def test_the_nested_estimate_tests_each_outer_fold_on_rows_its_choice_never_saw():
    ids, matrices = blobs(n_per_class=30)
    candidates = [Candidate("forest_10@signal", "signal", "forest", FOREST_10["hyperparameters"]),
                  Candidate("forest_10@noise", "noise", "forest", FOREST_10["hyperparameters"])]
    estimate = nested_estimate(matrices, ids["label"], candidates, outer_folds=3, seed=2, folds=3,
                               min_rows=30, finalists=1, factor=2)
    assert [f["test_rows"] for f in estimate["folds"]] == [30, 30, 30]
    assert all(f["chosen"] == "forest_10@signal" for f in estimate["folds"])
    assert estimate["accuracy_ci_low"] <= estimate["accuracy"] <= estimate["accuracy_ci_high"]
    assert estimate["accuracy"] == pytest.approx(np.mean([f["accuracy"] for f in estimate["folds"]]))


def test_a_dataset_without_a_test_split_is_chosen_on_every_row():
    assert training_mask(["all", "all"]).tolist() == [True, True]
    assert training_mask(["train", "test", "train"]).tolist() == [True, False, True]


def test_the_test_report_gives_overall_and_mean_per_class_accuracy():
    # class a: 3 of 4 right, class b: 1 of 1 right: overall 4/5, mean per class (0.75 + 1) / 2
    report = holdout_report(["a", "a", "a", "a", "b"], ["a", "a", "a", "b", "b"], ["a", "b"])
    assert report["accuracy"] == pytest.approx(0.8)
    assert report["mean_per_class_accuracy"] == pytest.approx(0.875)
    assert report["accuracy_se"] == pytest.approx(np.sqrt(0.8 * 0.2 / 5))


def test_the_member_schedule_by_hand():
    from cloudsig.learning.model_selection.selection import combined_schedule, member_schedule

    # 16 candidates, factor 3, 3 finalists: 16 -> 6 -> 3, so a ninth, a third, then the own size
    assert member_schedule(16, 3, 3) == [9, 3, 1]
    assert member_schedule(3, 3, 3) == [1]  # nothing to cut
    assert member_schedule(20, 2, 2) == [16, 8, 4, 2, 1]  # 20 -> 10 -> 5 -> 3 -> 2
    with pytest.raises(ValueError):
        member_schedule(16, 1, 3)
    # the rows grow first, the size last; few rows: the size alone; no size halving: the rows alone
    assert combined_schedule([127, 380], [9, 3, 1]) == [(127, 9), (380, 3), (380, 1)]
    assert combined_schedule([300], [9, 3, 1]) == [(300, 9), (300, 3), (300, 1)]
    assert combined_schedule([443, 1330, 3991, 9000], [3, 1]) == [(443, 3), (1330, 3), (3991, 3), (9000, 1)]
    assert combined_schedule([443, 1330], None) == [(443, 1), (1330, 1)]


def test_a_share_of_the_size_is_the_same_share_for_every_candidate():
    from cloudsig.learning.model_selection.selection import with_share

    forest = Candidate("f", "v", "forest", {"forest": {"n_estimators": 500}})
    boosting = Candidate("g", "v", "gradient_boosting", {"gradient_boosting": {"max_iter": 300}})
    assert with_share(forest, 9, 10).hyperparameters["forest"]["n_estimators"] == 56
    assert with_share(boosting, 9, 10).hyperparameters["gradient_boosting"]["max_iter"] == 34
    assert with_share(Candidate("b", "v", "bagging_tree", {"bagging": {"n_estimators": 30}}), 9, 10) \
        .hyperparameters["bagging"]["n_estimators"] == 10  # never below min_members
    assert with_share(forest, 1, 10) == forest and with_share(Candidate("t", "v", "tree"), 9, 10).model == "tree"


def test_with_members_shrinks_only_the_ensembles_size():
    from cloudsig.learning.model_selection.selection import with_members

    forest = Candidate("forest_40@v", "v", "forest", FOREST_40["hyperparameters"])
    assert with_members(forest, 10).hyperparameters == {"forest": {"n_estimators": 10}}
    assert with_members(forest, 100).hyperparameters == {"forest": {"n_estimators": 40}}  # never grown
    boosted = Candidate("b@v", "v", "boosting_tree", {"boosting": {"n_estimators": 100, "use_resampling": False}})
    assert with_members(boosted, 10).hyperparameters["boosting"] == {"n_estimators": 10, "use_resampling": False}
    assert candidate_size(with_members(boosted, 10), 3) == 10
    tree = Candidate("tree@v", "v", "tree")
    assert with_members(tree, 10) == tree


def test_few_rows_are_halved_on_the_ensembles_size_and_keep_the_known_order():
    """Six candidates on 60 rows (too few to halve the rows): the signal's forests are best and
    the noise's worst whatever their size, so the first round at half their size must keep the
    signal's three and the one-SE rule must take its smallest forest."""
    ids, matrices = blobs(n_per_class=20)
    candidates = [Candidate(f"forest_{n}@{v}", v, "forest", {"forest": {"n_estimators": n}})
                  for v in ("noise", "signal") for n in (12, 24, 36)]
    chosen = select(matrices, ids["label"], candidates, folds=3, min_rows=1000, finalists=3, factor=2, seed=4,
                    min_members=4)
    assert [r.get("size_divisor") for r in chosen.rounds] == [2, None]
    assert all(r["rows"] == 60 for r in chosen.rounds)
    assert len(chosen.rounds[0]["scores"]) == 6
    assert sorted(chosen.rounds[1]["scores"]) == ["forest_12@signal", "forest_24@signal", "forest_36@signal"]
    assert chosen.chosen == "forest_12@signal"
    plain = select(matrices, ids["label"], candidates, folds=3, min_rows=1000, finalists=3, factor=2, seed=4)
    assert len(plain.rounds) == 1 and plain.chosen == "forest_12@signal"


def overlapping_blobs() -> tuple[np.ndarray, np.ndarray]:
    """Classes a tree cannot fit without error, so that boosting runs every round."""
    ids, matrices = blobs(n_per_class=30, seed=2)
    overlapping = matrices["signal"] + np.random.default_rng(5).normal(scale=1.5, size=matrices["signal"].shape)
    return np.hstack([overlapping, matrices["noise"]]), ids["label"].to_numpy()


@pytest.mark.parametrize("model, section, size", [
    ("forest", "forest", "n_estimators"),
    ("boosting_tree", "boosting", "n_estimators"),
    ("bagging_tree", "bagging", "n_estimators"),
    ("gradient_boosting", "gradient_boosting", "max_iter"),
])
def test_a_warm_started_ensemble_grown_in_steps_is_the_fresh_fit_of_its_size(model, section, size):
    from cloudsig.learning.models import build_model

    X, y = overlapping_blobs()
    fresh = build_model(model, {section: {size: 12}}, X.shape[1], 3, 7).fit(X, y)
    grown = build_model(model, {section: {size: 3}}, X.shape[1], 3, 7).set_params(warm_start=True).fit(X, y)
    for step in (7, 12):
        grown.set_params(**{size: step}).fit(X, y)
    assert np.array_equal(grown.predict_proba(X), fresh.predict_proba(X))
    cold_small = build_model(model, {section: {size: 3}}, X.shape[1], 3, 7).fit(X, y)
    assert not np.array_equal(cold_small.predict_proba(X), fresh.predict_proba(X))  # the check can fail


def test_a_warm_start_cannot_shrink_an_ensemble():
    from cloudsig.learning.models import build_model

    X, y = overlapping_blobs()
    for model in ("forest", "boosting_tree"):
        section = "forest" if model == "forest" else "boosting"
        grown = build_model(model, {section: {"n_estimators": 6}}, X.shape[1], 3, 1).set_params(warm_start=True).fit(X, y)
        with pytest.raises(ValueError, match="warm_start"):
            grown.set_params(n_estimators=3).fit(X, y)


def test_growing_the_survivors_gives_the_rounds_and_choice_of_refitting_them():
    X, y = overlapping_blobs()
    ids, matrices = pd.DataFrame({"label": y}), {"signal": X[:, :2], "noise": X[:, 2:]}
    candidates = [Candidate(f"{m}_{n}@{v}", v, m, {section: {"n_estimators": n}})
                  for v in ("noise", "signal") for m, section in (("forest", "forest"), ("boosting_tree", "boosting"))
                  for n in (9, 27)]
    options = dict(folds=3, min_rows=1000, finalists=2, factor=2, seed=4, min_members=3)
    grown = select(matrices, ids["label"], candidates, warm_start=True, **options)
    refitted = select(matrices, ids["label"], candidates, warm_start=False, **options)
    assert [r.get("size_divisor") for r in grown.rounds] == [4, 2, None]
    assert grown.to_dict() == refitted.to_dict()

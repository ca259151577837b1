"""The population x bins ablation decides by evidence: every setting's accuracy carries its SE,
interval and per-fold accuracies; each setting is tested against the dissertation's on the same
folds; the recommendation follows the one-standard-error rule; the table and the figure say so."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from cloudsig.learning.analyses.ablation import (
    FAITHFUL_SETTING,
    ablation_markdown,
    compare_settings,
    evaluate_vectors,
    objects_digest,
    reference_setting,
    uniform_setting,
)
from cloudsig.learning.metrics.paired_tests import corrected_resampled_ttest
from cloudsig.learning.metrics.uncertainty import one_standard_error_choice

RATIO = 1 / 9


def _row(rate: float, bins: int, folds: list[float], vector: str = "fourier_polynomial",
         digest: str = "same") -> dict:
    """One ablation row as rule ablation gathers it (one repeat of len(folds) folds)."""
    mean = float(np.mean(folds))
    se = float(np.sqrt((1 / len(folds) + RATIO) * np.var(folds, ddof=1)))
    return {"setting": f"rate{rate:g}_bins{bins}", "sampling_rate": rate, "bins": bins, "vector": vector,
            "model": "bagging_tree", "accuracy": mean, "accuracy_se": se,
            "accuracy_ci_low": mean - 2.26 * se, "accuracy_ci_high": mean + 2.26 * se,
            "fold_accuracies": [folds], "test_train_ratio": RATIO, "weighted_roc_area": 0.9,
            "n_objects": 300, "n_excluded": 0, "objects_digest": digest,
            "feature_seconds_per_object": 0.2, "wall_seconds": 60.0, "load_average": 2.0}


def _grid(shift: dict[tuple[float, int], float], noise: float = 0.03, seed: int = 0,
          vector: str = "fourier_polynomial") -> list[dict]:
    """Nine settings whose fold accuracies are the reference's plus a shift and a little noise."""
    rng = np.random.default_rng(seed)
    base = 0.58 + rng.normal(scale=0.06, size=10)
    rows = []
    for rate in (0.5, 2.0, 10.0):
        for bins in (32, 64, 128):
            delta = shift.get((rate, bins), 0.0)
            folds = base if (rate, bins) == (0.5, 64) else base + delta + rng.normal(scale=noise, size=10)
            rows.append(_row(rate, bins, [float(v) for v in folds], vector))
    return rows


def test_the_reference_is_the_dissertations_setting_else_the_runs_own():
    assert FAITHFUL_SETTING == "rate0.5_bins64"
    assert reference_setting(["rate0.5_bins32", "rate0.5_bins64"], "rate0.5_bins32") == "rate0.5_bins64"
    assert reference_setting(["rate0.5_bins32", "rate2_bins32"], "rate0.5_bins32") == "rate0.5_bins32"
    assert reference_setting(["rate2_bins32"], "rate0.5_bins32") is None
    params = {"descriptors": {"D1": {"sampling_rate": 0.5, "bins": 64}, "A1": {"sampling_rate": 0.5, "bins": 64}}}
    assert uniform_setting(params) == "rate0.5_bins64"
    params["descriptors"]["A1"]["bins"] = 32
    assert uniform_setting(params) is None
    assert objects_digest(["a", "b"]) == objects_digest(["a", "b"]) != objects_digest(["b", "a"])


def test_every_setting_is_tested_against_the_reference_on_the_same_folds():
    frame = pd.DataFrame(_grid({(10.0, 32): 0.10}))
    compared = compare_settings(frame, FAITHFUL_SETTING)
    reference = compared[compared["setting"] == FAITHFUL_SETTING].iloc[0]
    assert reference["delta"] == 0.0 and np.isnan(reference["p_value"]) and reference["paired"]
    base = reference["fold_accuracies"][0]
    for _, row in compared[compared["setting"] != FAITHFUL_SETTING].iterrows():
        expected = corrected_resampled_ttest(row["fold_accuracies"][0], base, RATIO)
        assert row["delta"] == pytest.approx(expected.mean_difference)
        assert row["p_value"] == pytest.approx(expected.p_value)
        assert (row["delta_ci_low"], row["delta_ci_high"]) == pytest.approx((expected.ci_low, expected.ci_high))
        assert row["significant"] == expected.significant and row["n_folds"] == 10
    big = compared[compared["setting"] == "rate10_bins32"].iloc[0]
    assert big["significant"] and big["delta"] > 0.05


def test_settings_on_other_objects_are_not_paired():
    rows = _grid({})
    rows[0]["objects_digest"] = "other"  # 0.5 N, 32 bins lost an object: other folds
    compared = compare_settings(pd.DataFrame(rows), FAITHFUL_SETTING)
    lost = compared[compared["setting"] == "rate0.5_bins32"].iloc[0]
    assert not lost["paired"] and np.isnan(lost["p_value"])
    assert "Not tested" in ablation_markdown(compared) and "0.5 N, 32 bins" in ablation_markdown(compared)


def test_the_recommendation_is_the_simplest_setting_within_one_se_of_the_best():
    rows = _grid({(10.0, 128): 0.08, (2.0, 64): 0.07, (10.0, 32): 0.02})
    compared = compare_settings(pd.DataFrame(rows), FAITHFUL_SETTING)
    order = sorted(range(len(compared)), key=lambda i: (compared.at[i, "sampling_rate"], compared.at[i, "bins"]))
    expected = one_standard_error_choice(compared["accuracy"].to_numpy(),
                                         compared["accuracy_se"].to_numpy(), order)
    assert compared["recommended"].sum() == 1 and compared.loc[expected, "recommended"]
    best = compared["accuracy"].idxmax()
    chosen = compared[compared["recommended"]].iloc[0]
    assert chosen["accuracy"] >= compared.at[best, "accuracy"] - compared.at[best, "accuracy_se"] - 1e-12
    rate, bins = compared["sampling_rate"], compared["bins"]
    simpler = compared[(rate < chosen["sampling_rate"])
                       | ((rate == chosen["sampling_rate"]) & (bins < chosen["bins"]))]
    assert (simpler["accuracy"] < compared.at[best, "accuracy"] - compared.at[best, "accuracy_se"]).all()


def test_the_markdown_gives_se_the_paired_test_and_says_when_nothing_beats_the_dissertation():
    flat = pd.DataFrame(_grid({}, noise=0.03)
                        + _grid({(10.0, 32): 0.12}, noise=0.01, vector="gaussian_sinusoid_polynomial"))
    compared = compare_settings(flat, FAITHFUL_SETTING)
    text = ablation_markdown(compared)
    for column in ("accuracy ± SE", "95 % CI", "Δ vs reference", "Δ 95 % CI", "| p |", "1-SE choice"):
        assert column in text
    assert "reference" in text and " ± " in text
    fp, gsp = (line for line in text.splitlines() if line.startswith("**fourier") or line.startswith("**gaussian"))
    assert "No setting beats the dissertation's setting (0.5 N, 64 bins) at α = 0.05" in fp
    assert "Better than the dissertation's setting (0.5 N, 64 bins) at α = 0.05: 10 N, 32 bins" in gsp
    assert "recommends" in fp and "recommends" in gsp


def test_evaluate_vectors_carries_the_folds_of_every_repeat(monkeypatch):
    """Each row: SE, interval and the per-fold accuracies of all repeats x folds, whose mean is the
    accuracy (equal folds); both vectors on the same objects share the digest, so they pair."""
    import cloudsig.features.matrices as matrices

    rng = np.random.default_rng(3)
    y = np.repeat(np.arange(4), 10)
    centres = rng.normal(scale=1.5, size=(4, 5))
    frame = pd.DataFrame(centres[y] + rng.normal(size=(40, 5)), columns=[f"D1.fourier.a{i}" for i in range(5)])
    frame.insert(0, "split", "all")
    frame.insert(0, "label", [f"c{c}" for c in y])
    frame.insert(0, "object_id", [f"o{i:02d}" for i in range(40)])
    monkeypatch.setattr(matrices, "build_matrix", lambda documents, vector, on_bad_object: (frame, []))
    rows = evaluate_vectors([], ["fourier_polynomial", "gaussian_sinusoid_polynomial"], "tree", {},
                            {"protocol": "cv", "cv": {"folds": 5, "repeats": 2}}, seed=7)
    for row in rows:
        assert len(row["fold_accuracies"]) == 2 and all(len(rep) == 5 for rep in row["fold_accuracies"])
        assert np.mean(row["fold_accuracies"]) == pytest.approx(row["accuracy"])
        assert row["accuracy_se"] > 0 and row["accuracy_ci_low"] < row["accuracy"] < row["accuracy_ci_high"]
        assert row["test_train_ratio"] == pytest.approx(1 / 4)
        json.dumps(row)  # the setting's JSON holds it
    assert rows[0]["objects_digest"] == rows[1]["objects_digest"]


def test_the_figure_draws_intervals_and_reads_an_older_table(tmp_path):
    from cloudsig.figures.reports import plot_ablation

    compared = compare_settings(pd.DataFrame(_grid({(10.0, 32): 0.1})), FAITHFUL_SETTING)
    compared["fold_accuracies"] = [json.dumps(f) for f in compared["fold_accuracies"]]
    csv = tmp_path / "ablation.csv"
    compared.to_csv(csv, index=False)
    plot_ablation(pd.read_csv(csv), str(tmp_path / "with.png"))
    older = pd.read_csv(csv).drop(columns=["accuracy_se", "accuracy_ci_low", "accuracy_ci_high",
                                           "reference", "recommended"])
    plot_ablation(older, str(tmp_path / "without.png"))
    assert (tmp_path / "with.png").stat().st_size > 10_000 and (tmp_path / "without.png").stat().st_size > 10_000

"""Tests of cloudsig.features.stability (the coefficient-stability statistic) and of the
ablation helpers in cloudsig.learning.analyses.ablation."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from cloudsig.features.stability import (
    attribute_group,
    coefficient_values,
    family_summary,
    group_summary,
    stability_table,
    variance_shares,
)
from cloudsig.learning.analyses.ablation import (
    cap_per_class,
    parse_setting,
    setting_name,
    settings,
    with_setting,
)


def _design(class_effects, object_effects, noise):
    """Rows of a two-level design: value = class effect + object effect + repeat noise."""
    values, objects, classes = [], [], []
    for c, class_effect in enumerate(class_effects):
        for o, object_effect in enumerate(object_effects[c]):
            for n in noise[c][o]:
                values.append(class_effect + object_effect + n)
                objects.append(f"c{c}o{o}")
                classes.append(f"c{c}")
    return np.array(values), objects, classes


def test_variance_shares_of_a_hand_computed_design():
    # two classes at -1 and +1, two objects each with object effects +-0.5, repeats +-0.1:
    # SS_noise = 8 * 0.01 = 0.08, SS_class = 8 * 1 = 8, SS_object-within-class = 8 * 0.25 = 2
    values, objects, classes = _design(
        [-1.0, 1.0], [[-0.5, 0.5], [-0.5, 0.5]], [[[-0.1, 0.1]] * 2, [[-0.1, 0.1]] * 2]
    )
    shares = variance_shares(values, objects, classes, ranks=False)
    total = 0.08 + 8.0 + 2.0
    assert shares["noise_share"] == pytest.approx(0.08 / total)
    assert shares["class_share"] == pytest.approx(8.0 / total)
    # F = [SS_class / (C - 1)] / [SS_noise / (N - O)] = (8 / 1) / (0.08 / 4)
    assert shares["fisher_ratio"] == pytest.approx(400.0)


def test_pure_noise_has_no_class_share_and_exact_repeats_no_noise():
    rng = np.random.default_rng(0)
    objects = [f"o{i // 50}" for i in range(2000)]
    classes = [f"c{i // 200}" for i in range(2000)]
    noise = variance_shares(rng.normal(size=2000), objects, classes, ranks=False)
    assert noise["noise_share"] > 0.9 and noise["class_share"] < 0.02 and noise["fisher_ratio"] < 3
    exact = variance_shares(np.repeat(np.arange(40.0), 50), objects, classes, ranks=False)
    assert exact["noise_share"] == 0.0 and exact["fisher_ratio"] == np.inf


def test_ranks_make_the_statistic_immune_to_one_huge_value():
    values, objects, classes = _design(
        [0.0, 1.0, 2.0, 3.0, 4.0], [[0.0, 0.1, 0.2]] * 5, [[[0.0, 0.01, 0.02, 0.03]] * 3] * 5
    )
    assert variance_shares(values, objects, classes, ranks=True)["class_share"] > 0.9
    spiked = values.copy()
    spiked[0] = 1e6  # a cancelling amplitude in one repeat
    on_ranks = variance_shares(spiked, objects, classes, ranks=True)
    assert on_ranks["class_share"] > 0.6
    assert variance_shares(spiked, objects, classes, ranks=False)["noise_share"] > 0.5  # raw: the spike rules


def test_constant_or_nan_attributes_have_nan_shares_and_bad_designs_are_refused():
    objects, classes = ["a", "a", "b", "b"], ["x", "x", "y", "y"]
    assert np.isnan(variance_shares([1.0, 1.0, 1.0, 1.0], objects, classes)["noise_share"])
    assert np.isnan(variance_shares([1.0, np.nan, 2.0, 3.0], objects, classes)["class_share"])
    with pytest.raises(ValueError, match="two classes"):
        variance_shares([1.0, 2.0], ["a", "b"], ["x", "y"])
    with pytest.raises(ValueError, match="differ in length"):
        variance_shares([1.0, 2.0, 3.0], objects, classes)


def _document(shift: float) -> dict:
    fit = {"coefficient_names": ["a1", "b1"], "coefficients": [1.0 + shift, None]}
    return {
        "symmetry": 0.5 + shift,
        "descriptors": {"D1": {"fits": {"gauss": fit}}},
        "poly_surface": {"coefficient_names": ["p00"], "coefficients": [shift]},
    }


def test_coefficient_values_name_attributes_as_the_matrices_do():
    values = coefficient_values(_document(0.25))
    assert values["D1.gauss.a1"] == 1.25 and np.isnan(values["D1.gauss.b1"])
    assert values["poly.p00"] == 0.25 and values["symmetry"] == 0.75
    assert attribute_group("D1.gauss.a1") == ("D1", "gauss")
    assert attribute_group("poly.p00") == ("poly", "poly")
    assert attribute_group("symmetry") == ("symmetry", "symmetry")


def test_tables_group_by_descriptor_and_family():
    rows = pd.DataFrame(
        [{"object_id": f"o{o}", "class": f"c{o % 2}", "repeat": r, **coefficient_values(_document(o + 0.01 * r))}
         for o in range(4) for r in range(2)]
    )
    table = stability_table(rows)
    assert set(table["family"]) == {"gauss", "poly", "symmetry"}
    groups = group_summary(table)
    gauss = groups[groups["family"] == "gauss"].iloc[0]
    assert gauss["attributes"] == 2  # a1 (varies) and b1 (NaN)
    assert gauss["no_shares"] == 1  # b1, which the medians skip
    assert gauss["noise_share"] < 0.1
    families = family_summary(table).set_index("family")
    assert set(families.index) == {"gauss", "poly", "symmetry"}
    assert families.loc["gauss", "no_shares"] == 1 and families.loc["poly", "no_shares"] == 0


# ---------------------------------------------------------------------------- ablation helpers
def test_setting_names_round_trip_and_cover_the_grid():
    assert setting_name(0.5, 64) == "rate0.5_bins64"
    assert parse_setting("rate10_bins128") == (10.0, 128)
    assert settings([0.5, 2.0], [32, 64]) == ["rate0.5_bins32", "rate0.5_bins64", "rate2_bins32", "rate2_bins64"]
    with pytest.raises(ValueError, match="not a population setting"):
        parse_setting("bins64_rate0.5")


def test_with_setting_changes_every_descriptor_and_nothing_else():
    params = {"descriptors": {"D1": {"sampling_rate": 0.5, "bins": 64}, "A1": {"sampling_rate": 0.5, "bins": 64}},
              "fits": {"order": 8}}
    changed = with_setting(params, 2.0, 128)
    assert changed["descriptors"] == {"D1": {"sampling_rate": 2.0, "bins": 128}, "A1": {"sampling_rate": 2.0, "bins": 128}}
    assert changed["fits"] == {"order": 8} and params["descriptors"]["D1"]["bins"] == 64


def test_cap_per_class_keeps_the_first_objects_of_each_class_and_split():
    documents = [{"object_id": f"{c}_{i}", "label": c, "split": s}
                 for c in ("b", "a") for s in ("train", "test") for i in range(3)]
    kept = cap_per_class(documents, 2)
    assert len(kept) == 8
    assert [d["object_id"] for d in kept if d["label"] == "a" and d["split"] == "test"] == ["a_0", "a_1"]
    assert len(cap_per_class(documents, None)) == 12


def test_a_split_dataset_chooses_settings_by_cross_validation_on_its_training_objects():
    from cloudsig.learning.analyses.ablation import training_documents

    documents = [{"object_id": f"o{i}", "split": "train" if i % 3 else "test"} for i in range(9)]
    chosen, evaluation = training_documents(documents, {"protocol": "holdout", "cv": {"folds": 10}})
    assert [d["object_id"] for d in chosen] == ["o1", "o2", "o4", "o5", "o7", "o8"]
    assert evaluation == {"protocol": "cv", "cv": {"folds": 10}}
    unsplit = [{"object_id": "a", "split": "all"}]
    assert training_documents(unsplit, {"protocol": "cv"}) == (unsplit, {"protocol": "cv"})

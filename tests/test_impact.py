"""Tests of the Section 5.3 tools: attribute groups, best-model rule, tree top, info gain."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from cloudsig.errors import CloudsigError
from cloudsig.learning.analyses.impact import (
    GROUP_ORDER,
    attribute_descriptor,
    descriptor_groups,
    select_best,
    singleton_sets,
    subtraction_sets,
    tree_top_attributes,
)
from cloudsig.learning.analyses.infogain import (
    entropy_bits,
    group_info_gain,
    info_gain,
    info_gain_ranking,
    mdl_cut_points,
)
from cloudsig.learning.models import build_model, encode_features

DESC = ("D1", "D2", "A1", "A2", "T1", "T2", "Ar1", "Ar2", "V1", "V2")
POLY = "p00 p10 p01 p20 p11 p02 p30 p21 p12 p03 p40 p31 p22 p13 p04 p50 p41 p32 p23 p14 p05"


def fourier_polynomial_columns() -> list[str]:
    coefs = ["a0"] + [f"{ab}{i}" for i in range(1, 9) for ab in "ab"] + ["w"]
    cols = ["size_class", "symmetry"] + [f"{d}.fourier.{c}" for d in DESC for c in coefs]
    return cols + [f"poly.{p}" for p in POLY.split()]


def gaussian_sinusoid_polynomial_columns() -> list[str]:
    cols = ["size_class", "symmetry"]
    for d in DESC:
        model = "sin" if d in ("A1", "A2", "T1", "T2") else "gauss"
        cols += [f"{d}.{model}.{x}{i}" for i in range(1, 9) for x in "abc"]
    return cols + [f"poly.{p}" for p in POLY.split()]


# ------------------------------------------------------------------------------ groups
@pytest.mark.parametrize(
    "columns, n, per_descriptor_group",
    [(fourier_polynomial_columns(), 203, 36), (gaussian_sinusoid_polynomial_columns(), 263, 48)],
)
def test_groups_cover_every_attribute_once(columns, n, per_descriptor_group):
    assert len(columns) == n
    groups = descriptor_groups(columns)
    assert tuple(groups) == GROUP_ORDER
    flat = [c for members in groups.values() for c in members]
    assert sorted(flat) == sorted(columns) and len(flat) == len(set(flat))
    assert groups["size_class"] == ["size_class"] and groups["symmetry"] == ["symmetry"]
    assert len(groups["polynomial"]) == 21
    for g in ("distance", "angle", "torsion", "area", "volume"):
        assert len(groups[g]) == per_descriptor_group
    assert all(c.startswith(("A1.", "A2.")) for c in groups["angle"])
    assert all(c.startswith(("Ar1.", "Ar2.")) for c in groups["area"])
    sub = subtraction_sets(columns)
    single = singleton_sets(columns)
    assert set(sub) == set(single) == set(GROUP_ORDER)
    for g in GROUP_ORDER:
        assert sorted(sub[g] + single[g]) == sorted(columns)
        assert not set(sub[g]) & set(single[g])


def test_unknown_or_repeated_column_is_rejected():
    with pytest.raises(CloudsigError, match="no attribute group"):
        descriptor_groups(["size_class", "colour"])
    with pytest.raises(CloudsigError, match="repeated"):
        descriptor_groups(["symmetry", "symmetry"])
    assert attribute_descriptor("Ar2.gauss.c8") == "Ar2"
    assert attribute_descriptor("A2.sin.b1") == "A2"


# ------------------------------------------------------------------------------ select_best
def test_select_best_rule_with_ties():
    summary = pd.DataFrame(
        [
            ("fp", "tree", 0.75, 0.886),
            ("fp", "bagging_forest", 0.85, 0.980),
            ("fp", "boosting_tree", 0.85, 0.988),  # same accuracy, higher ROC area: wins
            ("gsp", "stacking_mlp", 0.85, 0.950),
            ("gsp", "boosting_tree", 0.85, 0.950),  # full tie: earlier in MODEL_NAMES wins
            ("gsp", "mlp", 0.70, 0.990),
        ],
        columns=["vector", "model", "accuracy", "weighted_roc_auc"],
    )
    assert select_best(summary) == {"fp": "boosting_tree", "gsp": "boosting_tree"}
    # accuracies that are the same fraction compare equal despite float noise
    noisy = pd.DataFrame(
        [("v", "forest", 255 / 300, 0.9), ("v", "tree", 0.85 + 1e-15, 0.9)],
        columns=["vector", "model", "accuracy", "weighted_roc_auc"],
    )
    assert select_best(noisy) == {"v": "tree"}
    with pytest.raises(CloudsigError):
        select_best(summary.drop(columns="weighted_roc_auc"))


# ------------------------------------------------------------------------------ tree top
def test_tree_top_attributes_reads_a_nominal_root_as_one_split():
    rng = np.random.default_rng(0)
    sizes = ["very_small", "small", "medium", "large"]
    rows = []
    for s_i, size in enumerate(sizes):
        for k in range(24):
            sym = rng.uniform()
            d2 = rng.uniform()
            # within a size class the label depends on symmetry (small sizes) or D2 (large)
            inner = (sym > 0.5) if s_i < 2 else (d2 > 0.5)
            rows.append({"size_class": size, "symmetry": sym, "D2.fourier.a0": d2,
                         "poly.p00": rng.uniform(), "label": f"{size}_{int(inner)}"})
    df = pd.DataFrame(rows)
    cols = ["size_class", "symmetry", "D2.fourier.a0", "poly.p00"]
    X = encode_features(df, cols)
    tree = build_model("tree", None, len(cols), df["label"].nunique(), 0).fit(X, df["label"])
    top = tree_top_attributes(tree, cols)
    assert top["root"] == {"attribute": "size_class", "descriptor": "size_class",
                           "group": "size_class"}
    first = [e["attribute"] for e in top["first_level"]]
    assert first == ["symmetry", "symmetry", "D2.fourier.a0", "D2.fourier.a0"]
    binary = tree_top_attributes(tree, cols, merge_nominal_root=False)
    assert all(e["attribute"] == "size_class" for e in binary["first_level"])
    boosted = build_model("boosting_tree", None, len(cols), 8, 0).fit(X, df["label"])
    assert tree_top_attributes(boosted, cols)["root"]["attribute"] == "size_class"


# ------------------------------------------------------------------------------ info gain
def test_entropy_bits():
    assert entropy_bits(np.array([1, 1])) == pytest.approx(1.0)
    assert entropy_bits(np.array([4, 0])) == 0.0
    assert entropy_bits(np.array([3, 1])) == pytest.approx(-0.75 * math.log2(0.75)
                                                           - 0.25 * math.log2(0.25))


def test_perfectly_separating_attribute_gets_the_class_entropy():
    y = np.repeat(["a", "b", "c", "d"], [5, 5, 5, 5])
    x = np.concatenate([np.linspace(0, 1, 5) + 10 * i for i in range(4)])
    cuts = mdl_cut_points(x, y)
    assert len(cuts) == 3
    assert info_gain(x, y) == pytest.approx(2.0)  # H(class) for 4 equal classes


def test_mdl_hand_cases():
    # a a a a | b b b b: gain 1 bit > (log2 7 + log2 7 - 2) / 8 = 0.452 -> cut at 4.5
    x = np.arange(1.0, 9.0)
    y = ["a"] * 4 + ["b"] * 4
    np.testing.assert_allclose(mdl_cut_points(x, y), [4.5])
    assert info_gain(x, y) == pytest.approx(1.0)
    # a b a b: best cut after the first value, gain 0.311 < (log2 3 + 2.643) / 4 -> rejected
    assert mdl_cut_points([1.0, 2.0, 3.0, 4.0], ["a", "b", "a", "b"]).size == 0
    assert info_gain([1.0, 2.0, 3.0, 4.0], ["a", "b", "a", "b"]) == 0.0
    # equal values are never separated
    assert mdl_cut_points([1.0, 1.0, 1.0, 1.0], ["a", "a", "b", "b"]).size == 0


def test_noise_attribute_gets_zero_gain():
    rng = np.random.default_rng(1)
    y = np.repeat([f"c{i}" for i in range(10)], 30)
    assert info_gain(rng.normal(size=300), y) == 0.0


def test_nominal_gain_and_missing_merge():
    h = -0.75 * math.log2(0.75) - 0.25 * math.log2(0.25)
    # x x y y vs a a a b: H(class) = H(3/4, 1/4), H(class | attr) = 0.5 * 0 + 0.5 * 1
    assert info_gain(["x", "x", "y", "y"], ["a", "a", "a", "b"]) == pytest.approx(h - 0.5)
    # the missing value's count (class b) is spread over x (2/3) and y (1/3)
    # table: x = (a 2, b 2/3), y = (a 0, b 4/3); H(class) = 1
    cond = (8 / 3) / 4 * h
    assert info_gain(["x", "x", "y", None], ["a", "a", "b", "b"]) == pytest.approx(1 - cond)


def test_ranking_and_group_summary():
    rng = np.random.default_rng(2)
    y = np.repeat(["a", "b", "c"], 20)
    X = pd.DataFrame(
        {
            "size_class": np.repeat(["small", "medium", "large"], 20),
            "symmetry": rng.normal(size=60),
            "D1.fourier.a0": np.repeat([0.0, 1.0, 2.0], 20) + rng.normal(scale=0.05, size=60),
            "D2.fourier.a0": rng.normal(size=60),
            "poly.p00": rng.normal(size=60),
        }
    )
    ranking = info_gain_ranking(X, y)
    assert list(ranking.columns) == ["attribute", "info_gain", "descriptor", "group", "rank"]
    assert set(ranking["attribute"].iloc[:2]) == {"size_class", "D1.fourier.a0"}
    assert ranking["info_gain"].iloc[0] == pytest.approx(math.log2(3))
    assert ranking["rank"].tolist() == list(range(1, 6))
    groups = group_info_gain(ranking)
    assert list(groups.columns) == ["group", "max", "mean", "sum", "n_attributes", "best_rank"]
    assert groups.set_index("group").loc["distance", "n_attributes"] == 2
    by_desc = group_info_gain(ranking, by="descriptor")
    assert set(by_desc["descriptor"]) == {"size_class", "symmetry", "D1", "D2", "poly"}


@pytest.mark.parametrize("model", ["tree", "mlp"])
def test_groups_side_by_side_give_the_tables_of_groups_one_by_one(tmp_path, model):
    import json

    from cloudsig.learning.study import impact_analysis

    rng = np.random.default_rng(4)
    columns = ["symmetry", "D1.fourier.a0", "D2.fourier.a0", "A1.fourier.a0", "T1.fourier.a0", "poly.p00"]
    y = np.repeat(["a", "b", "c"], 10)
    frame = pd.DataFrame(rng.normal(size=(30, len(columns))) + (y == "a")[:, None], columns=columns)
    frame.insert(0, "split", "train")
    frame.insert(0, "label", y)
    frame.insert(0, "object_id", [f"o{i:02d}" for i in range(30)])
    frame.to_parquet(tmp_path / "matrix.parquet", index=False)
    (tmp_path / "best.json").write_text(json.dumps({"best": {"v": {"model": model, "accuracy": 0.5,
                                                                    "weighted_roc_auc": 0.5}}}))
    outputs = {}
    for threads in (1, 2):
        table, details = tmp_path / f"table{threads}.csv", tmp_path / f"details{threads}.json"
        impact_analysis(tmp_path / "matrix.parquet", tmp_path / "best.json", "v", "subtraction",
                        ["symmetry", "distance", "angle", "torsion", "polynomial"], {"mlp": {"epochs": 20}},
                        {"cv": {"folds": 3}}, 1, threads, table, details)
        runs = json.loads(details.read_text())["groups"]
        for metrics in runs.values():
            for timing in ("build_time_s", "cv_time_s", "n_threads"):
                metrics.pop(timing)
        outputs[threads] = (table.read_text(), runs)
    assert outputs[1] == outputs[2]
    table = pd.read_csv(tmp_path / "table2.csv")
    assert list(table["group"]) == ["symmetry", "distance", "angle", "torsion", "polynomial"]

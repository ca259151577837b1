"""Figures, tables and the reproduction summary.

Fast tests draw every library figure on tiny synthetic inputs and build the summary from a
crafted results folder; the slow test checks, with a dry run in a temporary copy of the
repository, that every figure and table of the dissertation is a target of ``snakemake figures``.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from crafted_results import write_shape_matrix
from workflow_copy import copy_workflow

from cloudsig.catalog import figures as catalog
from cloudsig.features.distributions import DESCRIPTORS
from cloudsig.learning.models import MODEL_NAMES

FP, GSP = "fourier_polynomial", "gaussian_sinusoid_polynomial"
VECTORS = (FP, GSP)
GROUPS = ("size_class", "symmetry", "distance", "angle", "torsion", "area", "volume", "polynomial")
EXAMPLES = ("boot", "chair", "clip", "glass_bottle", "truck")
STYLE = {"dpi": 40, "font_size": 7, "cmap": "viridis"}


# ----------------------------------------------------------------------------- numbering
def test_distribution_numbers_follow_the_dissertation():
    assert catalog.distribution_number("D1", 0) == 8
    assert catalog.distribution_number("A2", 4) == 27
    assert catalog.distribution_number("T1", 0) == 29  # 4.28 is the torsion sketch
    assert catalog.distribution_number("V2", 4) == 58
    numbers = {catalog.distribution_number(d, p) for d in DESCRIPTORS for p in range(5)}
    assert numbers == set(range(8, 59)) - {28}
    assert catalog.example_number("views", 0) == "4.2" and catalog.example_number("poly", 4) == "4.63"


def test_example_objects_keep_positions_and_fall_back():
    rows = [("chair_002", "chair"), ("chair_001", "chair"), ("clip_001", "clip"), ("mug_001", "mug")]
    assert catalog.example_objects(rows, EXAMPLES) == [(1, "chair", "chair_001"), (2, "clip", "clip_001")]
    assert catalog.example_objects([("mug_001", "mug"), ("car_003", "car")], EXAMPLES) == [
        (0, "car", "car_003"), (1, "mug", "mug_001")]


def test_class_order_groups_families():
    order = catalog.class_order(["wine_glass", "truck", "mug", "car", "boot", "zebra", "chair", "barrel"])
    assert order == ["car", "truck", "chair", "boot", "mug", "barrel", "wine_glass", "zebra"]
    assert catalog.class_order(["b", "a"], synthetic=False) == ["a", "b"]
    assert [f for f, _, _ in catalog.family_boundaries(order)] == ["vehicles", "seating", "footwear", "vessels", "containers"]


def test_model_figures_depend_on_configured_models():
    full = catalog.model_figures(MODEL_NAMES)
    assert [s["number"] for s in full] == [f"5.{i}" for i in range(1, 10)]
    few = catalog.model_figures(["tree", "boosting_tree"])
    assert [s["number"] for s in few] == ["5.1", "5.2", "5.4", "5.6", "5.7", "5.8", "5.9"]
    assert [s["number"] for s in catalog.impact_figures(VECTORS)] == [f"5.{i}" for i in range(10, 18)]
    assert [s["number"] for s in catalog.impact_figures([GSP])] == ["5.12", "5.13", "5.16", "5.17"]


# ----------------------------------------------------------------------------- library figures
def _written(paths):
    for path in paths:
        assert Path(path).stat().st_size > 1000, path


def _outs(tmp_path, name):
    return [tmp_path / f"{name}.png", tmp_path / f"{name}.pdf"]


@pytest.fixture(scope="module")
def tiny_features(chair_points):
    from cloudsig.features.extraction import extract_features

    params = {
        "normalization": {"cube_side": 1.0, "align": "none"},
        "size_classes": {"thresholds_cm3": [200, 1000, 100000, 10000000]},
        "descriptors": {d: {"sampling_rate": 0.2, "bins": 16} for d in DESCRIPTORS},
        "fits": {"order": 3, "poly_degree": 5},
        "symmetry": {"sphere_fraction": 0.05, "rotation_deg": 15.0, "n_rotations": 2},
    }
    return extract_features(chair_points[:600], params, object_seed=3)


def test_dataset_figures(tmp_path):
    from cloudsig.figures.dataset import (
        plot_class_counts,
        plot_size_classes,
        plot_symmetry_histogram,
    )

    counts = {f"class_{i:02d}_long_name": 4 + i % 5 for i in range(50)}
    plot_class_counts(counts, _outs(tmp_path, "c"), STYLE)
    plot_size_classes(["small", "medium", "medium", "very_large"], _outs(tmp_path, "s"), [200, 1000, 1e5, 1e7], STYLE)
    plot_symmetry_histogram([0.5, 3.0, 3.25, 13.0], _outs(tmp_path, "y"), STYLE)
    _written(_outs(tmp_path, "c") + _outs(tmp_path, "s") + _outs(tmp_path, "y"))


def test_object_figures(tmp_path, chair_points, tiny_features):
    from cloudsig.features.geometry import normalize
    from cloudsig.figures.objects import plot_distribution, plot_poly_surface, plot_views

    plot_views(chair_points, "chair", _outs(tmp_path, "v"), STYLE)
    plot_distribution("A1", tiny_features["descriptors"]["A1"], "chair", _outs(tmp_path, "d"), STYLE)
    poly = tiny_features["poly_surface"]
    plot_poly_surface(normalize(chair_points[:600]), poly["coefficients"], poly["r2"], "chair", _outs(tmp_path, "p"), STYLE)
    _written(_outs(tmp_path, "v") + _outs(tmp_path, "d") + _outs(tmp_path, "p"))


def test_symmetry_figures(tmp_path, chair_points):
    from cloudsig.features.geometry import normalize
    from cloudsig.features.symmetry import symmetry_details
    from cloudsig.figures.symmetry import choose_directions, plot_direction, plot_directions

    plot_directions(_outs(tmp_path, "dirs"), STYLE)
    points = normalize(chair_points)
    details = symmetry_details(points, 0.05, 15.0, 2)
    symmetric, asymmetric = choose_directions(details)
    assert symmetric is not None and asymmetric is not None
    assert details.symmetric[symmetric] and not details.symmetric[asymmetric]
    plot_direction(points, details, *symmetric, "chair", _outs(tmp_path, "sym"), STYLE)
    plot_direction(points, details, *asymmetric, "chair", _outs(tmp_path, "asym"), STYLE)
    _written(_outs(tmp_path, "dirs") + _outs(tmp_path, "sym") + _outs(tmp_path, "asym"))


def _summary_frame(repeats: int = 1) -> pd.DataFrame:
    rng = np.random.default_rng(0)
    rows = []
    for v in VECTORS:
        for m in MODEL_NAMES:
            rows.append({"vector": v, "model": m, "accuracy": rng.uniform(0.3, 0.9),
                         "accuracy_std": rng.uniform(0, 0.05) if repeats > 1 else 0.0,
                         "weighted_roc_auc": rng.uniform(0.7, 1.0),
                         "weighted_roc_auc_std": rng.uniform(0, 0.02) if repeats > 1 else 0.0})
    return pd.DataFrame(rows)


def _impact_frame(vector: str, analysis: str, values: dict[str, float] | None = None) -> pd.DataFrame:
    values = values or {g: 0.3 + 0.05 * i for i, g in enumerate(GROUPS)}
    return pd.DataFrame([
        {"vector": vector, "model": "bagging_forest", "analysis": analysis, "group": g, "n_attributes": 3,
         "accuracy": values[g], "accuracy_std": 0.0, "weighted_roc_auc": 0.5 + values[g] / 2,
         "weighted_roc_auc_std": 0.0, "accuracy_change": values[g] - 0.8, "roc_change": 0.0,
         "full_accuracy": 0.8, "full_weighted_roc_auc": 0.9}
        for g in GROUPS
    ])


def test_learning_figures(tmp_path):
    from cloudsig.figures.learning import (
        plot_confusion,
        plot_impact,
        plot_invariance,
        plot_model_bars,
    )

    for repeats in (1, 3):
        plot_model_bars(_summary_frame(repeats), MODEL_NAMES, "accuracy", "all", _outs(tmp_path, f"m{repeats}"), STYLE)
    plot_model_bars(_summary_frame(), ["tree", "mlp"], "weighted_roc_auc", "roc", _outs(tmp_path, "r"), STYLE)
    plot_impact(_impact_frame(FP, "singleton"), "weighted_roc_auc", "impact", _outs(tmp_path, "i"), STYLE)
    labels = ["mug", "car", "truck", "chair"]
    plot_confusion(labels, np.eye(4, dtype=int) * 3 + 1, catalog.class_order(labels), "cm", _outs(tmp_path, "cm"), STYLE)
    report = pd.DataFrame([{"align": a, "group": g, **{f"{t}_median": 1e-3 * (i + 1) for t in ("translation", "scaling", "rotation", "shuffle")},
                            **{f"{t}_max": 2e-3 for t in ("translation", "scaling", "rotation", "shuffle")},
                            **{f"{t}_within_noise": i % 2 == 0 for t in ("translation", "scaling", "rotation")}}
                           for a in ("none", "pca") for i, g in enumerate(["size_class", "D1.histogram", "poly_surface"])])
    plot_invariance(report, _outs(tmp_path, "inv"), STYLE)
    for name in ("m1", "m3", "r", "i", "cm", "inv"):
        _written(_outs(tmp_path, name))


@pytest.fixture()
def drawn(monkeypatch):
    """The figures the learning module draws, kept open instead of saved."""
    from cloudsig.figures import learning

    figures = []
    monkeypatch.setattr(learning, "save_figure", lambda fig, outputs, style=None: figures.append(fig))
    yield figures
    import matplotlib.pyplot as plt

    for fig in figures:
        plt.close(fig)


def _error_segments(bars) -> list[tuple[float, float]]:
    """(bottom, top) of each error bar of a bar container, None-free; [] without error bars."""
    if bars.errorbar is None:
        return []
    (segments,) = bars.errorbar.lines[2]
    return [(float(seg[0][1]), float(seg[1][1])) for seg in segments.get_segments()]


def _bars(ax) -> list:
    from matplotlib.container import BarContainer

    return [c for c in ax.containers if isinstance(c, BarContainer)]


def _supxlabel(fig) -> str:
    return fig._supxlabel.get_text() if fig._supxlabel is not None else ""


def test_interval_note_names_the_protocol():
    from cloudsig.figures.learning import interval_note

    assert interval_note({"protocol": "cv", "cv": {"folds": 10, "repeats": 1}}, "accuracy") == \
        "error bars: 95 % interval, corrected resampled t over 10 folds"
    assert interval_note({"protocol": "cv", "cv": {"folds": 5, "repeats": 3}}, "weighted_roc_auc") == \
        "error bars: 95 % interval, corrected resampled t over 5 folds × 3 repeats"
    assert interval_note({"protocol": "holdout"}, "accuracy") == "error bars: 95 % interval, binomial over the test objects"
    assert interval_note({"protocol": "holdout"}, "weighted_roc_auc") == ""


def test_model_bars_draw_each_accuracy_s_interval_clipped_at_100(tmp_path, drawn):
    from cloudsig.figures.learning import plot_model_bars

    summary = pd.DataFrame([
        {"vector": FP, "model": "tree", "accuracy": 0.75, "accuracy_ci_low": 0.70, "accuracy_ci_high": 0.82,
         "weighted_roc_auc": 0.9},
        {"vector": FP, "model": "mlp", "accuracy": 0.98, "accuracy_ci_low": 0.95, "accuracy_ci_high": 1.03,
         "weighted_roc_auc": 0.95},
        {"vector": GSP, "model": "tree", "accuracy": 0.60, "accuracy_ci_low": -0.01, "accuracy_ci_high": 0.66,
         "weighted_roc_auc": 0.8},
        {"vector": GSP, "model": "mlp", "accuracy": 0.50, "accuracy_ci_low": float("nan"),
         "accuracy_ci_high": float("nan"), "weighted_roc_auc": 0.7},
    ])
    note = "error bars: 95 % interval, corrected resampled t over 10 folds"
    plot_model_bars(summary, ["tree", "mlp"], "accuracy", "acc", _outs(tmp_path, "a"), STYLE, vectors=VECTORS,
                    note=note)
    (fig,) = drawn
    fp_bars, gsp_bars = _bars(fig.axes[0])
    assert _error_segments(fp_bars) == [pytest.approx((70.0, 82.0)), pytest.approx((95.0, 100.0))]
    # clipped at 0; a model without an interval gets a zero-length bar
    assert _error_segments(gsp_bars) == [pytest.approx((0.0, 66.0)), pytest.approx((50.0, 50.0))]
    assert _supxlabel(fig) == note


def test_model_bars_on_an_old_summary_have_no_bars_and_no_note(tmp_path, drawn):
    from cloudsig.figures.learning import plot_model_bars

    plot_model_bars(_summary_frame(repeats=3), ["tree", "mlp"], "accuracy", "old", _outs(tmp_path, "o"), STYLE)
    plot_model_bars(_summary_frame(), ["tree", "mlp"], "weighted_roc_auc", "old", _outs(tmp_path, "r"), STYLE)
    for fig in drawn:
        assert all(_error_segments(bars) == [] for bars in _bars(fig.axes[0]))
        assert _supxlabel(fig) == ""


def test_roc_bars_are_the_corrected_interval_of_the_fold_values(tmp_path, drawn):
    from scipy import stats

    from cloudsig.figures.learning import metric_intervals, plot_model_bars

    folds = [[0.80, 0.90, 0.85, 0.95]]
    # by hand: mean 0.875, s^2 = 0.0125 / 3, corrected SE sqrt((1/4 + 1/9) s^2), t with 3 df
    se = np.sqrt((1 / 4 + 1 / 9) * 0.0125 / 3)
    half = stats.t.ppf(0.975, 3) * se
    frame = pd.DataFrame([
        {"vector": FP, "model": "tree", "accuracy": 0.7, "weighted_roc_auc": 0.86,
         "fold_weighted_roc_auc": json.dumps(folds), "test_train_ratio": 1 / 9},
        {"vector": FP, "model": "mlp", "accuracy": 0.7, "weighted_roc_auc": 0.9,
         "fold_weighted_roc_auc": "[[0.9]]", "test_train_ratio": 1 / 9},  # one fold: no spread
    ])
    low, high = metric_intervals(frame, "weighted_roc_auc")
    assert low[0] == pytest.approx(0.86 - half) and high[0] == pytest.approx(0.86 + half)
    assert np.isnan(low[1]) and np.isnan(high[1])
    assert metric_intervals(frame.drop(columns="test_train_ratio"), "weighted_roc_auc") is None
    plot_model_bars(frame, ["tree", "mlp"], "weighted_roc_auc", "roc", _outs(tmp_path, "r"), STYLE, vectors=[FP])
    (fig,) = drawn
    bottom, top = _error_segments(_bars(fig.axes[0])[0])[0]
    assert bottom == pytest.approx(0.86 - half) and top == pytest.approx(min(1.0, 0.86 + half))
    assert _supxlabel(fig) == "error bars: 95 % interval of each value"


def _impact_with_tests(analysis: str = "subtraction") -> pd.DataFrame:
    table = _impact_frame(FP, analysis)
    table["accuracy_se"] = 0.02
    table["accuracy_ci_low"] = table["accuracy"] - 0.05
    table["accuracy_ci_high"] = table["accuracy"] + 0.04
    table["change_se"] = 0.03
    table["change_ci_low"] = table["accuracy_change"] - 0.07
    table["change_ci_high"] = table["accuracy_change"] + 0.07
    table["change_p_value"] = [0.001, 0.2, 0.049, 0.05, float("nan"), 0.5, 0.01, 0.9]
    return table


def test_impact_bars_and_stars_mark_the_significant_changes(tmp_path, drawn):
    from cloudsig.figures.learning import plot_impact, significant_changes

    table = _impact_with_tests()
    assert significant_changes(table, "accuracy").tolist() == [True, False, True, False, False, False, True, False]
    assert not significant_changes(table, "weighted_roc_auc").any()  # the ROC change is not tested
    plot_impact(table, "accuracy", "sub", _outs(tmp_path, "s"), STYLE, note="error bars: 95 % interval, x")
    (fig,) = drawn
    ax = fig.axes[0]
    segments = _error_segments(_bars(ax)[0])
    expected = [(100 * (v - 0.05), 100 * (v + 0.04)) for v in table["accuracy"]]
    assert segments == [pytest.approx(e) for e in expected]
    labels = [t.get_text() for t in ax.get_xticklabels()]
    starred = [label.endswith(" *") for label in labels]
    assert starred == [True, False, True, False, False, False, True, False]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "change vs. full vector significant (p < 0.05, corrected resampled t-test)" in legend
    assert _supxlabel(fig) == "error bars: 95 % interval, x"


def test_impact_figures_of_old_tables_and_of_the_roc_area_have_no_bars_or_stars(tmp_path, drawn):
    from cloudsig.figures.learning import plot_impact

    plot_impact(_impact_frame(FP, "singleton"), "accuracy", "old", _outs(tmp_path, "o"), STYLE)
    plot_impact(_impact_with_tests("singleton"), "weighted_roc_auc", "roc", _outs(tmp_path, "r"), STYLE)
    for fig in drawn:
        ax = fig.axes[0]
        assert _error_segments(_bars(ax)[0]) == []
        assert not any(t.get_text().endswith("*") for t in ax.get_xticklabels())
        assert not any("significant" in t.get_text() for t in ax.get_legend().get_texts())
        assert _supxlabel(fig) == ""


def test_style_reaches_the_png(tmp_path):
    from PIL import Image

    from cloudsig.figures.dataset import plot_symmetry_histogram

    sizes = []
    for dpi in (40, 80):
        path = tmp_path / f"h{dpi}.png"
        plot_symmetry_histogram([1.0, 2.0], [path], {**STYLE, "dpi": dpi})
        sizes.append(Image.open(path).size[0])
    assert sizes[1] > 1.8 * sizes[0]


def test_tables(tmp_path, tiny_features):
    from cloudsig.figures.tables import (
        bounding_box_table,
        class_table,
        decision_tree_table,
        feature_vector_table,
        size_class_table,
    )
    from cloudsig.tabular import write_table

    classes = class_table(["b", "a", "a"], order=["a", "b"])
    assert classes["instances"].tolist() == [2, 1]
    boxes = bounding_box_table([{"class": "chair", "object_id": "chair_001", "features": tiny_features}])
    assert boxes.loc[0, "length_mm"] == pytest.approx(tiny_features["bounding_box_mm"][0], abs=0.05)
    objects = [{"object_id": f"o{i}", "class": "c", "size_class": s, "volume_cm3": v}
               for i, (s, v) in enumerate([("small", 500.0), ("very_large", 2e7), ("small", 300.0)])]
    sizes = size_class_table(objects, [200, 1000, 1e5, 1e7], preferred=["o2"])
    assert sizes["n_objects"].tolist() == [0, 2, 0, 0, 1]
    assert sizes.loc[1, "example_object_id"] == "o2" and sizes.loc[4, "example_object_id"] == "o1"
    columns = ["size_class", "symmetry"] + [f"{d}.fourier.a{k}" for d in DESCRIPTORS for k in range(18)] + \
        [f"poly.p{i}" for i in range(21)]
    spec = feature_vector_table({FP: columns}, {FP: ["size_class"]})
    assert spec.iloc[0].to_dict() == {
        "feature_vector": "Fourier–Polynomial", "nominal_size_class": 1, "numerical_symmetry": 1,
        "numerical_descriptors": "18 × 10", "numerical_descriptor_total": 180, "numerical_poly_surface": 21,
        "length": 203}
    tree = decision_tree_table({FP: {"accuracy": 0.75, "build_time_s": 0.34, "n_leaves": 54, "n_nodes": 104,
                                     "weighted_roc_auc": 0.886, "n_correct": 225, "n_incorrect": 75}})
    assert tree["Fourier–Polynomial"].tolist() == ["75.00%", "0.34", "54", "104", "0.886", "225", "75"]
    write_table(tree, tmp_path / "t.csv", tmp_path / "t.md", "Table 5.1", html_path=tmp_path / "t.html")
    assert pd.read_csv(tmp_path / "t.csv").shape == (7, 2)
    assert "| Accuracy | 75.00% |" in (tmp_path / "t.md").read_text()
    assert "<table>" in (tmp_path / "t.html").read_text()


def test_decision_tree_table_shows_the_uncertainty_of_each_cell():
    from cloudsig.figures.tables import TREE_ROWS, decision_tree_note, decision_tree_table

    cv = {"accuracy": 0.7533, "accuracy_se": 0.029, "accuracy_ci_low": 0.6877, "accuracy_ci_high": 0.8189,
          "accuracy_se_method": "corrected resampled (Nadeau-Bengio) over 4 folds",
          "build_time_s": 0.34, "n_leaves": 54, "n_nodes": 107, "weighted_roc_auc": 0.886,
          "fold_weighted_roc_auc": [[0.80, 0.90, 0.85, 0.95]], "test_train_ratio": 1 / 9,
          "n_leaves_per_fold": [50, 54, 58, 54], "n_nodes_per_fold": [99, 107, 115, 107],
          "n_correct": 226, "n_incorrect": 74}
    holdout = {"accuracy": 0.9, "accuracy_se": 0.03, "accuracy_ci_low": 0.8412, "accuracy_ci_high": 0.9588,
               "accuracy_se_method": "binomial over the 100 test objects", "build_time_s": 0.1, "n_leaves": 9,
               "n_nodes": 17, "weighted_roc_auc": 0.95, "fold_weighted_roc_auc": [[0.95]], "test_train_ratio": 0.25,
               "n_leaves_per_fold": [9], "n_nodes_per_fold": [17], "n_correct": 90, "n_incorrect": 10}
    tree = decision_tree_table({FP: cv, GSP: holdout})
    assert tree["Descriptor"].tolist() == [label for label, _, _ in TREE_ROWS]  # the dissertation's rows
    # by hand: SE 2.9 points; ROC SE sqrt((1/4 + 1/9) * 0.0125 / 3) = 0.0388; leaves' sd sqrt(32 / 3) = 3.27,
    # nodes' sd sqrt(128 / 3) = 6.53
    assert tree["Fourier–Polynomial"].tolist() == ["75.33% ± 2.9", "0.34", "54 (sd 3.3)", "107 (sd 6.5)",
                                                   "0.886 ± 0.039", "226", "74"]
    # hold-out: the binomial SE; one split gives no fold spread of the ROC area or the tree
    assert tree["Gaussian–Sinusoid–Polynomial"].tolist() == ["90.00% ± 3.0", "0.10", "9", "17", "0.950", "90", "10"]
    note = decision_tree_note({FP: cv, GSP: holdout})
    assert ("Accuracy ± its standard error in percentage points (corrected resampled (Nadeau-Bengio) over 4 folds; "
            "binomial over the 100 test objects).") in note
    assert "Fourier–Polynomial 68.77–81.89 %; Gaussian–Sinusoid–Polynomial 84.12–95.88 %" in note
    assert "ROC Area ± its corrected resampled standard error" in note
    assert "over the 4 cross-validation folds' trees" in note
    old = decision_tree_note({FP: {"accuracy": 0.75, "n_leaves": 54}})
    assert "±" not in old and "sd" not in old and old.startswith("From results/learning/runs/")


# ----------------------------------------------------------------------------- the summary
def _write_json(path: Path, payload) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(payload))
    return path


@pytest.fixture()
def crafted_results(tmp_path):
    """A results folder in the workflow's layout, with values chosen so claims resolve known ways."""
    r = tmp_path / "results"
    ids = [(f"{c}_{i:03d}", c) for c in ("car", "boot", "chair", "clip", "glass_bottle", "truck", "mug")
           for i in range(1, 5 if c != "car" else 9)]
    (r / "dataset").mkdir(parents=True)
    pd.DataFrame({"object_id": [o for o, _ in ids], "class": [c for _, c in ids]}).to_csv(
        r / "dataset/manifest.tsv", sep="\t", index=False)
    summary = _summary_frame()
    summary["accuracy"] = summary["accuracy"].clip(upper=0.8)
    summary["weighted_roc_auc"] = summary["weighted_roc_auc"].clip(upper=0.99)
    summary.loc[(summary.vector == FP) & (summary.model == "bagging_forest"), "accuracy"] = 0.85
    summary.loc[(summary.vector == FP) & (summary.model == "tree"), "accuracy"] = 0.50
    summary.loc[(summary.vector == FP) & (summary.model == "boosting_tree"), "weighted_roc_auc"] = 0.999
    (r / "learning").mkdir()
    summary.to_csv(r / "learning/summary.csv", index=False)
    best = {v: summary[summary.vector == v].sort_values("accuracy").iloc[-1] for v in VECTORS}
    _write_json(r / "impact/best_models.json", {"best": {v: {"model": b["model"], "accuracy": b["accuracy"],
                                                            "weighted_roc_auc": b["weighted_roc_auc"]}
                                                        for v, b in best.items()}})
    for v in VECTORS:
        rows = summary[(summary.vector == v) & (summary.model == "tree")].iloc[0]
        _write_json(r / f"learning/runs/{v}/tree.json", {"accuracy": rows["accuracy"], "build_time_s": 0.3,
                                                        "n_leaves": 54, "n_nodes": 104, "weighted_roc_auc": rows["weighted_roc_auc"],
                                                        "n_correct": 150, "n_incorrect": 150})
        _write_json(r / f"learning/runs/{v}/mlp.json", {"mlp_hidden_units": 127 if v == FP else 150})
        _write_json(r / f"impact/{v}/attribute_selection.json", {
            "root": {"attribute": "size_class", "descriptor": "size_class", "group": "size_class"},
            "first_level": [{"attribute": "symmetry", "descriptor": "symmetry", "group": "symmetry"},
                            {"attribute": "A2.fourier.a1", "descriptor": "A2", "group": "angle"}]})
        pd.DataFrame([{"attribute": a, "info_gain": g, "descriptor": a.split(".")[0], "group": "x", "rank": k + 1}
                      for k, (a, g) in enumerate([("size_class", 2.0), ("D1.fourier.a0", 1.0), ("A2.fourier.a0", 0.1),
                                                  ("poly.p00", 0.05)])]).to_csv(r / f"impact/{v}/info_gain.csv", index=False)
        drops = {g: 0.7 for g in GROUPS} | {"distance": 0.5}
        _impact_frame(v, "subtraction", drops).to_csv(r / f"impact/{v}/subtraction.csv", index=False)
        alone = {g: 0.3 for g in GROUPS} | {"distance": 0.7567, "symmetry": 0.1133}
        _impact_frame(v, "singleton", alone).to_csv(r / f"impact/{v}/singleton.csv", index=False)
        write_shape_matrix(r, v)
    (r / "reports").mkdir()
    pd.DataFrame([{"align": "none", "group": "D1.histogram", "translation_within_noise": True,
                   "scaling_within_noise": True, "rotation_within_noise": False}]).to_csv(r / "reports/invariance.csv", index=False)
    for c in EXAMPLES:
        box = {"boot": [300.6, 142.5, 337.1]}.get(c, [10.0, 10.0, 10.0])
        _write_json(r / f"features/{c}_001.json", {"features": {"bounding_box_mm": box, "bbox_volume_cm3": 1e4,
                                                               "size_class": "medium"}})
    return r


def test_dissertation_numbers_and_rules_match():
    from cloudsig.reproduction import RULES, load_dissertation_numbers

    claims = load_dissertation_numbers()
    ids = {c["id"] for c in claims}
    assert ids == set(RULES), (ids ^ set(RULES))
    assert all(c["section"] and c["claim"] and "value" in c for c in claims)


def test_summary_from_crafted_results(crafted_results, tmp_path):
    """Crafted results without per-fold values: the exact and descriptive claims are judged, the
    comparative ones are not tested (tests/test_summary_evidence.py covers those)."""
    from cloudsig.reproduction import (
        VERDICTS,
        build_summary,
        default_paths,
        load_dissertation_numbers,
        write_summary,
    )

    paths = default_paths(crafted_results, VECTORS, {c: f"{c}_001" for c in EXAMPLES})
    frame = build_summary(paths)
    claims = load_dissertation_numbers()
    assert list(frame["id"]) == [c["id"] for c in claims]  # one row per claim, in order
    assert set(frame["verdict"]) <= set(VERDICTS)
    row = frame.set_index("id")
    assert row.at["dataset.n_objects", "this_run"] == "32" and row.at["dataset.n_objects", "verdict"] == "contradicted"
    assert row.at["dataset.largest_class", "verdict"] == "holds"
    assert row.at[f"bagging_forest.accuracy.{FP}", "this_run"] == "85.00 %"
    assert row.at[f"bagging_forest.accuracy.{FP}", "verdict"] == "inconclusive"  # no standard error in the summary
    assert row.at[f"best.{FP}", "verdict"] == "not tested" and "missing" in row.at[f"best.{FP}", "rule"]
    assert row.at[f"vector.length.{FP}", "this_run"] == "203" and row.at[f"vector.length.{GSP}", "this_run"] == "263"
    assert row.at["vector.nominal", "verdict"] == "holds"
    assert row.at[f"mlp.hidden.{FP}", "verdict"] == "holds" and row.at[f"mlp.hidden.{GSP}", "verdict"] == "contradicted"
    assert row.at["tree.root", "verdict"] == "holds" and row.at["tree.first_level_symmetry", "verdict"] == "holds"
    assert row.at[f"tree.first_level.{FP}", "verdict"] == "inconclusive"  # some descriptors shared
    assert row.at["infogain.size_class_first", "verdict"] == "holds" and row.at["infogain.lowest", "verdict"] == "holds"
    assert row.at["invariance", "verdict"] == "inconclusive"
    assert row.at["bbox.boot", "verdict"] == "holds" and row.at["bbox.truck", "verdict"] == "contradicted"
    assert row.at["size_class.boot", "verdict"] == "holds" and row.at["size_class.clip", "verdict"] == "contradicted"
    write_summary(frame, tmp_path / "s.md", tmp_path / "s.csv", tmp_path / "s.html", synthetic=True)
    assert "synthetic stand-in" in (tmp_path / "s.md").read_text()
    assert len(pd.read_csv(tmp_path / "s.csv")) == len(claims)


def test_summary_values_come_from_the_results(crafted_results):
    from cloudsig.reproduction import build_summary, default_paths

    summary = pd.read_csv(crafted_results / "learning/summary.csv")
    summary.loc[(summary.vector == FP) & (summary.model == "bagging_forest"), "accuracy"] = 0.6
    summary["accuracy_se"] = 0.03
    summary.to_csv(crafted_results / "learning/summary.csv", index=False)
    (crafted_results / f"learning/runs/{GSP}/mlp.json").unlink()
    frame = build_summary(default_paths(crafted_results, VECTORS, {})).set_index("id")
    assert frame.at[f"bagging_forest.accuracy.{FP}", "this_run"] == "60.00 % ± 3.0"
    assert frame.at[f"bagging_forest.accuracy.{FP}", "verdict"] == "contradicted"  # 25 points below, p < 0.001
    assert frame.at[f"mlp.hidden.{GSP}", "verdict"] == "not tested"
    assert frame.at["bbox.boot", "verdict"] == "not tested"


# ----------------------------------------------------------------------------- the workflow targets
def _expected_targets(classes_present, models, vectors):
    stems = ["fig_3_1_instances_per_class", "fig_3_2_instances_per_size_class", "fig_3_3_instances_per_symmetry",
             "fig_4_64_symmetry_directions", "fig_4_65_symmetric_direction", "fig_4_66_nonsymmetric_direction",
             "fig_X_2_invariance"]
    for position, name in enumerate(EXAMPLES):
        if name not in classes_present:
            continue
        stems += [f"fig_4_{2 + position}_views_{name}", f"fig_4_{59 + position}_poly_{name}"]
        stems += [f"fig_4_{catalog.distribution_number(d, position)}_{d}_{name}" for d in DESCRIPTORS]
    stems += [catalog.figure_stem(s["number"], s["name"]).split("/")[-1] for s in catalog.model_figures(models)]
    stems += [catalog.figure_stem(s["number"], s["name"]).split("/")[-1] for s in catalog.impact_figures(vectors)]
    stems += [f"fig_X_1_confusion_{v}" for v in vectors]
    files = [f"results/figures/{s}.{e}" for s in stems for e in ("png", "pdf")]
    tables = ["table_3_1_classes", "table_4_1_bounding_boxes", "table_4_2_size_classes", "table_4_3_feature_vectors"]
    tables += ["table_5_1_decision_trees"] if "tree" in models else []
    files += [f"results/tables/{t}.{e}" for t in tables for e in ("csv", "md", "html")]
    files += [f"results/report/summary.{e}" for e in ("md", "csv", "html")] + ["results/report/config_used.yaml"]
    return files


def _planned_files(workdir: Path, *config: str) -> set[str]:
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "figures", "-n", "--summary", *config],
        cwd=workdir, capture_output=True, text=True, timeout=600,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    lines = [line.split("\t") for line in result.stdout.splitlines() if "\t" in line]
    return {fields[0] for fields in lines[1:]}


@pytest.fixture(scope="module")
def repo_copy(tmp_path_factory, repo_root) -> Path:
    target = tmp_path_factory.mktemp("figures_workflow")
    copy_workflow(target)
    return target


@pytest.mark.slow
def test_every_figure_and_table_is_a_workflow_target(repo_copy):
    planned = _planned_files(repo_copy)
    expected = _expected_targets(set(EXAMPLES), MODEL_NAMES, VECTORS)
    assert len(expected) == 2 * (3 + 5 * 12 + 3 + 9 + 8 + 2 + 1) + 5 * 3 + 4
    missing = sorted(set(expected) - planned)
    assert not missing, missing


@pytest.mark.slow
def test_small_config_targets_skip_absent_examples(repo_copy):
    import yaml

    small = yaml.safe_load((repo_copy / "tests/configs/small.yaml").read_text())
    planned = _planned_files(repo_copy, "--configfile", "tests/configs/small.yaml")
    expected = _expected_targets(set(small["dataset"]["classes"]), small["learning"]["models"], VECTORS)
    assert not sorted(set(expected) - planned)
    figures = {f for f in planned if f.startswith("results/figures/")}
    assert figures == {f for f in expected if f.startswith("results/figures/")}  # nothing for boot or bagging

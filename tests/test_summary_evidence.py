"""The reproduction summary's verdicts by evidence: the decision rules against hand-computed
cases, and the whole summary on a crafted results folder whose per-fold values are chosen so
that each claim resolves a known way (a clean case that holds, a noisy one that cannot tell)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from crafted_results import write_shape_matrix
from scipy import stats

from cloudsig.catalog.models import MODEL_FAMILIES
from cloudsig.reproduction.evidence import (
    CONTRADICTED,
    HOLDS,
    INCONCLUSIVE,
    VerdictSettings,
    against_published,
    combine,
    equivalence,
    holm,
    paired_equivalence,
    rank_verdict,
    superiority,
)
from cloudsig.catalog.models import STUDY_MODEL_NAMES

#: The runs of the crafted results: the twelve and gradient boosting, in this order (their random
#: draws fix every number the tests below expect; a model added to the catalog does not change them).
CRAFTED_MODELS = (*STUDY_MODEL_NAMES, "gradient_boosting")
from cloudsig.learning.metrics.paired_tests import corrected_resampled_ttest

FP, GSP = "fourier_polynomial", "gaussian_sinusoid_polynomial"
VECTORS = (FP, GSP)
GROUPS = ("size_class", "symmetry", "distance", "angle", "torsion", "area", "volume", "polynomial")
EXAMPLES = ("boot", "chair", "clip", "glass_bottle", "truck")
K = 10
RATIO = 1 / 9


# ----------------------------------------------------------------------------- decision rules
def test_superiority_by_hand():
    a = np.array([0.80, 0.70, 0.90, 0.75, 0.85, 0.80, 0.70, 0.90, 0.75, 0.85])
    b = a - np.array([0.10, 0.05, 0.10, 0.05, 0.08, 0.10, 0.05, 0.10, 0.05, 0.08])
    d = a - b
    t = d.mean() / math.sqrt((1 / 10 + RATIO) * d.var(ddof=1))
    p = 2 * stats.t.sf(abs(t), 9)
    c = superiority(corrected_resampled_ttest(a, b, RATIO))
    assert c.p_value == pytest.approx(p) and p < 0.05
    assert c.verdict == HOLDS
    assert superiority(corrected_resampled_ttest(b, a, RATIO)).verdict == CONTRADICTED


def test_superiority_within_noise_is_inconclusive():
    rng = np.random.default_rng(3)
    a = 0.7 + rng.normal(0, 0.08, K)
    b = a - 0.01 + rng.normal(0, 0.08, K)
    assert superiority(corrected_resampled_ttest(a, b, RATIO)).verdict == INCONCLUSIVE


def test_equivalence_by_two_one_sided_tests_by_hand():
    # difference 0.01, se 0.02, margin 0.05, alpha 0.05, normal: z = 1.644854
    c = equivalence(0.01, 0.02, 0.05, 0.05)
    assert (c.ci_low, c.ci_high) == pytest.approx((0.01 - 1.644854 * 0.02, 0.01 + 1.644854 * 0.02), rel=1e-6)
    # the two one-sided p: P(Z > (0.01 + 0.05) / 0.02) and P(Z > (0.05 - 0.01) / 0.02); TOST p is the larger
    p_tost = max(stats.norm.sf(3.0), stats.norm.sf(2.0))
    assert c.p_value == pytest.approx(p_tost) and c.verdict == HOLDS  # [-0.0229, 0.0429] inside +-0.05
    # beyond the margin: 0.12 +- 1.645 * 0.02 = [0.087, 0.153] lies above +0.05
    far = equivalence(0.12, 0.02, 0.05, 0.05)
    assert far.verdict == CONTRADICTED and far.p_value == pytest.approx(stats.norm.sf((0.12 - 0.05) / 0.02))
    # with t: 9 degrees of freedom, t = 1.833113
    t = equivalence(-0.02, 0.01, 0.05, 0.05, degrees_of_freedom=9)
    assert t.ci_low == pytest.approx(-0.02 - 1.833113 * 0.01, rel=1e-6)
    assert t.p_value == pytest.approx(max(stats.t.sf(3.0, 9), stats.t.sf(7.0, 9)))
    assert t.verdict == HOLDS
    assert equivalence(0.0, math.nan, 0.05, 0.05).verdict == INCONCLUSIVE


def test_the_same_point_estimate_holds_with_a_tight_interval_and_not_with_a_wide_one():
    # the old rule ("not significant and within the margin") called both of these "the same"
    assert equivalence(0.02, 0.01, 0.05, 0.05).verdict == HOLDS  # 90 %: [0.0036, 0.0364]
    wide = equivalence(0.02, 0.05, 0.05, 0.05)  # 90 %: [-0.062, 0.102], not significant either
    assert wide.verdict == INCONCLUSIVE and not wide.decidable  # 2 x 1.645 x 0.05 > 2 x 0.05
    assert equivalence(0.02, 0.02, 0.05, 0.05).decidable  # 1.645 x 0.02 < 0.05
    # a significant but small difference is the same within the margin
    assert equivalence(0.03, 0.005, 0.05, 0.05).verdict == HOLDS  # [0.0218, 0.0382]


def test_equivalence_of_a_paired_test_uses_its_corrected_se_and_degrees_of_freedom():
    a = np.array([0.70, 0.72, 0.69, 0.71, 0.70, 0.73, 0.68, 0.71, 0.70, 0.72])
    b = a - np.array([0.01, 0.00, 0.02, 0.01, 0.00, 0.01, 0.02, 0.01, 0.00, 0.01])
    test = corrected_resampled_ttest(a, b, RATIO)
    c = paired_equivalence(test, 0.05)
    half = stats.t.ppf(0.95, 9) * test.standard_error
    assert (c.ci_low, c.ci_high) == pytest.approx((test.mean_difference - half, test.mean_difference + half))
    assert c.verdict == HOLDS


def test_holm_by_hand():
    # m = 4: sorted 0.01, 0.02, 0.03, 0.5 -> 4 x 0.01, max(0.04, 3 x 0.02), max(0.06, 2 x 0.03), max(0.06, 0.5)
    assert holm([0.03, 0.01, 0.5, 0.02]) == pytest.approx([0.06, 0.04, 0.5, 0.06])
    assert holm([0.3, 0.4]) == pytest.approx([0.6, 0.6])  # kept monotone: max(2 x 0.3, 1 x 0.4)
    adjusted = holm([0.001, math.nan, 0.9])
    assert adjusted[0] == pytest.approx(0.002) and math.isnan(adjusted[1]) and adjusted[2] == pytest.approx(0.9)
    assert holm([0.6, 0.7]) == pytest.approx([1.0, 1.0])


def test_what_a_test_can_detect_by_hand():
    # superiority, t with 9 df: (t_0.975 + t_0.80) x se
    a = np.array([0.80, 0.70, 0.90, 0.75, 0.85, 0.80, 0.70, 0.90, 0.75, 0.85])
    test = corrected_resampled_ttest(a, a - 0.02 + np.tile([0.01, -0.01], 5), RATIO)
    expected = (stats.t.ppf(0.975, 9) + stats.t.ppf(0.80, 9)) * test.standard_error
    assert superiority(test).detectable == pytest.approx(expected)
    # equivalence, normal: (z_0.95 + z_0.90) x se, the smallest margin shown with 80 % power at 0
    assert equivalence(0.0, 0.02, 0.05, 0.05).detectable == pytest.approx((1.644854 + 1.281552) * 0.02, rel=1e-6)


def test_against_published_combines_both_uncertainties():
    # ours 0.715 +- 0.005, published 0.72 at n = 300: se = sqrt(0.72 * 0.28 / 300) = 0.02592
    pub_se = math.sqrt(0.72 * 0.28 / 300)
    combined = math.hypot(0.005, pub_se)  # 0.02640
    c = against_published(0.715, 0.005, 0.72, pub_se, 0.05, 0.05)
    assert c.ci_low == pytest.approx(-0.005 - 1.644854 * combined, rel=1e-5)
    assert c.p_value == pytest.approx(max(stats.norm.sf(0.045 / combined), stats.norm.sf(0.055 / combined)))
    assert c.verdict == HOLDS  # 90 %: [-0.0484, +0.0384], inside +-5 pp
    # the dissertation's own SE alone (2.6 pp) leaves a 4-point difference undecided
    assert against_published(0.68, 0.005, 0.72, pub_se, 0.05, 0.05).verdict == INCONCLUSIVE
    assert against_published(0.55, 0.03, 0.75, pub_se, 0.05, 0.05).verdict == CONTRADICTED


def test_rank_verdict_tests_the_claim_against_the_extreme_or_the_runner_up():
    base = np.linspace(0.6, 0.8, K)
    clean = {"tree": base + 0.10, "mlp": base + np.tile([0.0, 0.01], 5), "forest": base - 0.05}
    extreme, other, c = rank_verdict(clean, "tree", RATIO, 0.05, best=True)
    assert (extreme, other, c.verdict) == ("tree", "mlp", HOLDS)
    extreme, other, c = rank_verdict(clean, "mlp", RATIO, 0.05, best=True)
    assert (extreme, other, c.verdict) == ("tree", "tree", CONTRADICTED)
    extreme, other, c = rank_verdict(clean, "forest", RATIO, 0.05, best=False)
    assert (extreme, c.verdict) == ("forest", HOLDS)
    extreme, _, c = rank_verdict(clean, "tree", RATIO, 0.05, best=False)
    assert extreme == "forest" and c.verdict == CONTRADICTED


def test_combine():
    assert combine([HOLDS, HOLDS]) == HOLDS
    assert combine([HOLDS, INCONCLUSIVE]) == INCONCLUSIVE
    assert combine([HOLDS, CONTRADICTED, INCONCLUSIVE]) == CONTRADICTED


def test_verdict_settings_refuse_unknown_keys():
    assert VerdictSettings.from_mapping({"alpha": 0.01}).alpha == 0.01
    with pytest.raises(ValueError, match="margin"):
        VerdictSettings.from_mapping({"margins": 1})


# ----------------------------------------------------------------------------- a crafted run
def _write_json(path: Path, payload) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(payload))


def _run(vector: str, model: str, folds: np.ndarray, rocs: np.ndarray, **extra) -> dict:
    acc = float(np.mean(folds))
    se = math.sqrt((1 / K + RATIO) * float(np.var(folds, ddof=1)))
    return {"model": model, "provenance": {"vector": vector}, "accuracy": acc, "accuracy_se": se,
            "accuracy_ci_low": acc - 2.26 * se, "accuracy_ci_high": acc + 2.26 * se,
            "weighted_roc_auc": float(np.mean(rocs)), "fold_accuracies": [list(map(float, folds))],
            "fold_weighted_roc_auc": [list(map(float, rocs))], "fold_sizes": [[30] * K],
            "test_train_ratio": RATIO, **extra}


def _crafted(root: Path, noise: float) -> Path:
    """Every model's folds: a shared per-fold difficulty plus a model effect plus ``noise``.

    FP's forest leads GSP's forest by 8 points; the tree is the best primitive model on GSP,
    the forest the worst; bagged forests are FP's best model; singleton distance is FP's strongest."""
    rng = np.random.default_rng(7)
    difficulty = rng.normal(0, 0.04, K)
    effect = {m: 0.55 + 0.01 * i for i, m in enumerate(CRAFTED_MODELS)}
    effect |= {"tree": 0.76, "mlp": 0.66, "forest": 0.58, "bagging_forest": 0.85, "boosting_tree": 0.83}
    r = root / "results"
    ids = [(f"{c}_{i:03d}", c) for c in ("car", "boot", "chair", "clip", "glass_bottle", "truck") for i in range(5)]
    (r / "dataset").mkdir(parents=True)
    pd.DataFrame({"object_id": [o for o, _ in ids], "class": [c for _, c in ids]}).to_csv(
        r / "dataset/manifest.tsv", sep="\t", index=False)
    rows = []
    for v in VECTORS:
        shift = 0.08 if v == FP else 0.0
        for m in CRAFTED_MODELS:
            folds = np.clip(effect[m] + (shift if m == "forest" else 0.0) + difficulty + rng.normal(0, noise, K), 0, 1)
            rocs = np.clip(0.85 + 0.1 * (folds - 0.6) + rng.normal(0, noise / 4, K), 0, 1)
            extra = {"n_leaves": 50, "n_nodes": 99, "n_leaves_per_fold": [48, 52] * 5,
                     "n_nodes_per_fold": [95, 103] * 5, "n_correct": 228, "n_incorrect": 72,
                     "build_time_s": 0.3} if m == "tree" else {}
            if m == "mlp":
                extra = {"mlp_hidden_units": 127 if v == FP else 157}
            run = _run(v, m, folds, rocs, **extra)
            _write_json(r / f"learning/runs/{v}/{m}.json", run)
            rows.append({"vector": v, "model": m, "accuracy": run["accuracy"],
                         "weighted_roc_auc": run["weighted_roc_auc"]})
    summary = pd.DataFrame(rows)
    summary.to_csv(r / "learning/summary.csv", index=False)
    best = {v: summary[summary.vector == v].sort_values("accuracy").iloc[-1] for v in VECTORS}
    _write_json(r / "impact/best_models.json", {"best": {v: {"model": b["model"], "accuracy": b["accuracy"],
                                                              "weighted_roc_auc": b["weighted_roc_auc"]}
                                                          for v, b in best.items()}})
    for v in VECTORS:
        _write_json(r / f"impact/{v}/attribute_selection.json", {
            "root": {"group": "size_class"}, "first_level": [{"descriptor": "symmetry"}, {"descriptor": "A2"}]})
        pd.DataFrame([{"attribute": a, "info_gain": g, "descriptor": a.split(".")[0], "group": "x", "rank": k + 1}
                      for k, (a, g) in enumerate([("size_class", 2.0), ("D1.f.a0", 1.0), ("A2.f.a0", 0.1),
                                                  ("poly.p00", 0.05)])]).to_csv(r / f"impact/{v}/info_gain.csv",
                                                                                  index=False)
        for analysis, level in (("subtraction", {"distance": 0.60, "torsion": 0.74}), ("singleton",
                                                                                       {"distance": 0.75, "symmetry": 0.12})):
            table, details = [], {}
            for g in GROUPS:
                value = level.get(g, 0.80 if analysis == "subtraction" else 0.40)
                folds = np.clip(value + difficulty + rng.normal(0, noise, K), 0, 1)
                run = _run(v, "bagging_forest", folds, np.clip(0.5 + folds / 2, 0, 1))
                details[g] = run
                table.append({"group": g, "accuracy": run["accuracy"], "accuracy_se": run["accuracy_se"],
                              "weighted_roc_auc": run["weighted_roc_auc"], "full_accuracy": 0.85,
                              "full_weighted_roc_auc": 0.95, "change_se": run["accuracy_se"],
                              "change_p_value": 0.01})
            pd.DataFrame(table).to_csv(r / f"impact/{v}/{analysis}.csv", index=False)
            _write_json(r / f"impact/{v}/{analysis}.json", {"groups": details})
        write_shape_matrix(r, v)
    (r / "reports").mkdir()
    pd.DataFrame([{"align": "none", "group": "D1", "translation_within_noise": True,
                   "scaling_within_noise": True, "rotation_within_noise": True}]).to_csv(r / "reports/invariance.csv",
                                                                                         index=False)
    for c in EXAMPLES:
        _write_json(r / f"features/{c}_000.json", {"features": {"bounding_box_mm": [10.0, 10.0, 10.0],
                                                                "bbox_volume_cm3": 1e4, "size_class": "medium"}})
    return r


def _summary(root: Path, noise: float):
    from cloudsig.reproduction import build_summary, default_paths

    results = _crafted(root, noise)
    return build_summary(default_paths(results, VECTORS, {c: f"{c}_000" for c in EXAMPLES})).set_index("id")


def test_every_claim_gets_a_verdict_with_its_test(tmp_path):
    from cloudsig.reproduction import VERDICTS, load_dissertation_numbers

    frame = _summary(tmp_path, noise=0.005)
    assert list(frame.index) == [c["id"] for c in load_dissertation_numbers()]
    assert set(frame["verdict"]) <= set(VERDICTS)
    paired = frame[frame["basis"].str.startswith("corrected")]
    assert len(paired) >= 20 and (paired["p_value"] != "").all()
    assert frame.at[f"tree.build_time_s.{FP}", "verdict"] == "not tested"


def test_a_clean_difference_holds_and_a_noisy_one_is_inconclusive(tmp_path):
    clean = _summary(tmp_path / "clean", noise=0.005)
    noisy = _summary(tmp_path / "noisy", noise=0.15)
    claim = "primitive.forest_fp_beats_gsp"  # FP's forest leads GSP's by 8 points in both
    assert clean.at[claim, "verdict"] == HOLDS
    assert noisy.at[claim, "verdict"] == INCONCLUSIVE
    assert float(clean.at[claim, "p_value"].replace("< ", "")) < 0.05
    assert clean.at["primitive.best_gsp", "verdict"] == HOLDS  # the tree leads the network by 10 points
    assert clean.at["primitive.forest_lowest_gsp", "verdict"] == HOLDS
    assert clean.at[f"best.{FP}", "verdict"] == HOLDS  # bagged forests 0.85 against boosted trees 0.83 + noise
    assert clean.at[f"singleton.strongest.{FP}", "verdict"] == HOLDS
    assert clean.at["singleton.weakest", "verdict"] == HOLDS
    assert clean.at[f"subtraction.accuracy.{FP}", "verdict"] == HOLDS
    assert clean.at[f"subtraction.accuracy.{GSP}", "verdict"] == CONTRADICTED  # distance, not torsion, hurts most


def test_numeric_claims_use_both_uncertainties(tmp_path):
    frame = _summary(tmp_path, noise=0.005)
    # the GSP tree: 75.2 % +- 1.0 against the published 76 % +- 2.5 (binomial at n = 300): the 90 %
    # interval of the 0.8-point difference, [-5.2, +3.6], reaches past -5 pp: not shown to be the same
    gsp_tree = frame.loc[f"tree.accuracy.{GSP}"]
    assert gsp_tree["verdict"] == INCONCLUSIVE and gsp_tree["interval"] == "Δ = -0.8 [-5.2, +3.6] pp"
    assert gsp_tree["decidable"] == "yes"  # half-width 4.4 pp < 5 pp: a closer value could hold
    # singleton symmetry on FP: 11.42 % against 11.33 %, the 90 % interval [-3.7, +3.9] inside +-5 pp
    assert frame.at[f"singleton.symmetry.{FP}", "verdict"] == HOLDS
    # the tree's size: 50 leaves (fold trees 50 +- 2.1) against 54: [-7.5, -0.5] crosses -5.4 (10 %)
    assert frame.at[f"tree.n_leaves.{FP}", "verdict"] == INCONCLUSIVE
    assert frame.at["vector.nominal", "verdict"] == HOLDS
    assert frame.at[f"mlp.hidden.{GSP}", "verdict"] == HOLDS


def test_summary_markdown_counts_the_verdicts(tmp_path):
    from cloudsig.reproduction import summary_markdown

    frame = _summary(tmp_path, noise=0.005).reset_index()
    text = summary_markdown(frame)
    counts = frame["verdict"].value_counts()
    assert (f"{len(frame)} claims, per claim at α = 0.05: {counts.get(HOLDS, 0)} holds, "
            f"{counts.get(CONTRADICTED, 0)} contradicted") in text
    holm_counts = frame["verdict_holm"].value_counts()
    tested = int((frame["p_holm"] != "").sum())
    assert (f"Family-wise (Holm over the {tested} claims with a test): {holm_counts.get(HOLDS, 0)} holds, "
            f"{holm_counts.get(CONTRADICTED, 0)} contradicted") in text
    undecidable = int((frame["decidable"] == "no").sum())
    assert f"{undecidable} of the {tested} tested claims cannot hold at this run's size" in text
    method = frame[frame["scope"] == "method"]
    objects = frame[frame["scope"] == "objects"]
    assert len(method) + len(objects) == len(frame) and len(method) > 20 and len(objects) > 20
    assert f"which any dataset can test, {len(method)}: {int((method['verdict'] == HOLDS).sum())} holds" in text
    assert set(objects["id"]) >= {"bbox.boot", "size_class.clip", "tree.accuracy.fourier_polynomial"}
    assert "vectors_similar" in set(method["id"])


def test_runs_without_folds_are_not_tested(tmp_path):
    from cloudsig.reproduction import build_summary, default_paths

    results = _crafted(tmp_path, noise=0.005)
    path = results / f"learning/runs/{GSP}/forest.json"
    run = json.loads(path.read_text())
    del run["fold_accuracies"]
    path.write_text(json.dumps(run))
    frame = build_summary(default_paths(results, VECTORS, {})).set_index("id")
    assert frame.at["primitive.forest_fp_beats_gsp", "verdict"] == "not tested"
    assert "per-fold" in frame.at["primitive.forest_fp_beats_gsp", "rule"]
    assert MODEL_FAMILIES["primitive"]  # the catalog the crafted run follows


def test_a_family_difference_prints_one_sign_and_its_interval_in_order(tmp_path):
    import re

    frame = _summary(tmp_path, noise=0.005)
    text = frame.at["stacking_worst_family", "this_run"]
    parts = text.split("; ")
    assert parts and "−+" not in text and "−-" not in text
    for part in parts:
        found = re.fullmatch(r"(FP|GSP) stacking − (bagging|boosting): ([+-]\d+\.\d) \[([+-]\d+\.\d), ([+-]\d+\.\d)\] pp",
                             part)
        assert found, part
        difference, low, high = map(float, found.groups()[2:])
        assert low <= difference <= high and difference < 0  # stacking below: "stacking minus other" < 0


def test_a_verdict_holm_changes_is_marked_and_counted():
    from cloudsig.reproduction import summary_markdown
    from cloudsig.reproduction.report import COLUMNS, family_wise_verdict

    assert family_wise_verdict(HOLDS, 0.04, 0.05) == HOLDS
    assert family_wise_verdict(CONTRADICTED, 0.2, 0.05) == INCONCLUSIVE
    assert family_wise_verdict(INCONCLUSIVE, 0.9, 0.05) == INCONCLUSIVE
    rows = []
    for i, (verdict, p) in enumerate([(HOLDS, 0.01), (HOLDS, 0.03), (CONTRADICTED, 0.001)]):
        rows.append({c: "" for c in COLUMNS} | {"id": f"c{i}", "claim": f"claim {i}", "verdict": verdict,
                                                 "p_value": f"{p:.3f}", "decidable": "yes"})
    adjusted = holm([0.01, 0.03, 0.001])  # 0.02, 0.03, 0.003
    for row, p in zip(rows, adjusted):
        row["p_holm"] = f"{p:.3f}"
        row["verdict_holm"] = family_wise_verdict(row["verdict"], p, 0.05)
    text = summary_markdown(pd.DataFrame(rows, columns=list(COLUMNS)))
    assert "3 holds" not in text and "2 holds, 1 contradicted" in text
    assert "0 verdicts change under Holm" in text and "(*changed*)" not in text
    rows[1]["p_value"], rows[1]["p_holm"] = "0.040", "0.080"
    rows[1]["verdict_holm"] = family_wise_verdict(HOLDS, 0.08, 0.05)
    text = summary_markdown(pd.DataFrame(rows, columns=list(COLUMNS)))
    assert "1 verdict change under Holm" in text
    assert "| holds | 0.040 | 0.080 | inconclusive (*changed*) |" in text


def test_claims_across_datasets_join_the_method_claims_of_two_runs(tmp_path):
    from cloudsig.cli import main
    from cloudsig.reproduction.across import claims_across, read_summary

    paths = {}
    for name, noise in (("clean", 0.005), ("noisy", 0.15)):
        frame = _summary(tmp_path / name, noise=noise).reset_index()
        paths[name] = tmp_path / f"{name}.csv"
        frame.to_csv(paths[name], index=False)
    summaries = {name: read_summary(path) for name, path in paths.items()}
    table = claims_across(summaries).set_index("id")
    clean = summaries["clean"].set_index("id")
    method = clean.index[clean["scope"] == "method"]
    assert list(table.index) == list(method) and not any(i.startswith(("bbox.", "size_class.")) for i in table.index)
    # FP's forest leads GSP's by 8 points: holds on the clean run, inconclusive in the noise
    row = table.loc["primitive.forest_fp_beats_gsp"]
    assert (row["clean verdict"], row["noisy verdict"], row["agreement"]) == (HOLDS, INCONCLUSIVE, "differs")
    assert table.at["vector.nominal", "agreement"] == "all holds"
    everything = claims_across(summaries, scope=None)
    assert len(everything) == len(clean)
    # the command: a Markdown table, or a clear error naming the file or the argument
    out = tmp_path / "across.md"
    assert main(["claims-across", f"clean={paths['clean']}", f"noisy={paths['noisy']}", "-o", str(out)]) == 0
    text = out.read_text()
    assert text.startswith("# The dissertation's claims across datasets") and "| differs |" in text
    old = tmp_path / "old.csv"
    summaries["clean"].drop(columns=["scope"]).to_csv(old, index=False)
    assert main(["claims-across", f"a={old}", f"b={paths['noisy']}"]) == 1
    assert main(["claims-across", f"a={paths['clean']}", f"a={paths['noisy']}"]) == 1
    assert main(["claims-across", str(paths["clean"]), f"b={paths['noisy']}"]) == 1


def test_claims_across_reports_a_bad_summary_by_name(tmp_path, capsys):
    from cloudsig.cli import main

    bad = tmp_path / "summary.csv"
    bad.write_text("id,verdict\nx,holds\n")
    assert main(["claims-across", f"a={bad}", f"b={tmp_path / 'missing.csv'}"]) == 1
    assert f"{bad}: lacks the columns" in capsys.readouterr().err
    assert main(["claims-across", f"a={tmp_path / 'missing.csv'}", f"b={bad}"]) == 1
    assert "missing.csv: no such summary" in capsys.readouterr().err


# ----------------------------------------------------------------------------- a dataset with its own split
_CV_KEYS = ("accuracy", "accuracy_se", "accuracy_ci_low", "accuracy_ci_high", "weighted_roc_auc",
            "fold_accuracies", "fold_weighted_roc_auc", "fold_sizes", "test_train_ratio")


def _held_out(metrics: dict, test_accuracy: float) -> dict:
    """A crafted run's CV moved into ``train_cv`` under a one-split hold-out run of another accuracy."""
    return {**metrics, "protocol": "holdout", "train_cv": {k: metrics[k] for k in _CV_KEYS if k in metrics},
            "accuracy": test_accuracy, "accuracy_se": 0.02, "weighted_roc_auc": 0.5,
            "fold_accuracies": [[test_accuracy]], "fold_weighted_roc_auc": [[0.5]], "fold_sizes": [[100]],
            "test_train_ratio": 0.25, "n_attributes": metrics.get("n_attributes", 12)}


def _as_holdout(results: Path) -> None:
    """Turn a crafted CV run into a hold-out run whose CV of the training split is the crafted CV,
    and whose test-split numbers are all the same (so that nothing can be read from them)."""
    for path in (results / "learning/runs").glob("*/*.json"):
        path.write_text(json.dumps(_held_out(json.loads(path.read_text()), 0.5)))
    summary = pd.read_csv(results / "learning/summary.csv")
    summary["accuracy"], summary["weighted_roc_auc"] = 0.5, 0.5
    summary.to_csv(results / "learning/summary.csv", index=False)
    for path in (results / "impact").glob("*/s*ton.json"):
        details = json.loads(path.read_text())
        details["groups"] = {g: _held_out(m, 0.5) for g, m in details["groups"].items()}
        path.write_text(json.dumps(details))
    for path in (results / "impact").glob("*/subtraction.json"):
        details = json.loads(path.read_text())
        details["groups"] = {g: _held_out(m, 0.5) for g, m in details["groups"].items()}
        path.write_text(json.dumps(details))
    for path in (results / "impact").glob("*/s*.csv"):
        table = pd.read_csv(path)
        table["accuracy"] = table["weighted_roc_auc"] = 0.5
        table.to_csv(path, index=False)


def test_a_held_out_dataset_judges_its_claims_on_the_cv_of_its_training_split(tmp_path):
    from cloudsig.reproduction import build_summary, default_paths, summary_markdown

    cv = _summary(tmp_path / "cv", noise=0.005)
    results = _crafted(tmp_path / "holdout", noise=0.005)
    _as_holdout(results)
    paths = default_paths(results, VECTORS, {c: f"{c}_000" for c in EXAMPLES})
    held = build_summary(paths).set_index("id")
    method = [i for i in cv.index if cv.at[i, "scope"] == "method"]
    fold_based = [i for i in method if cv.at[i, "basis"].startswith("corrected")]
    assert len(fold_based) >= 15
    for claim in fold_based:
        assert held.at[claim, "verdict"] == cv.at[claim, "verdict"], claim
        assert held.at[claim, "interval"] == cv.at[claim, "interval"], claim
        assert "training split" in held.at[claim, "basis"], claim
    assert "cross-validation of the training split" in summary_markdown(held.reset_index())


def test_a_held_out_dataset_without_its_training_cv_cannot_pair_folds(tmp_path):
    from cloudsig.reproduction import build_summary, default_paths

    results = _crafted(tmp_path, noise=0.005)
    _as_holdout(results)
    for path in (results / "learning/runs").glob("*/*.json"):
        run = json.loads(path.read_text())
        del run["train_cv"]
        path.write_text(json.dumps(run))
    frame = build_summary(default_paths(results, VECTORS, {})).set_index("id")
    assert frame.at["fp_more_consistent", "verdict"] == "not tested"  # a spread of folds needs folds


def test_another_dataset_shows_the_claims_about_the_texts_objects_without_judging_them(tmp_path):
    from cloudsig.reproduction import build_summary, default_paths, summary_markdown
    from cloudsig.reproduction.report import NOT_THE_TEXTS_OBJECTS

    results = _crafted(tmp_path, noise=0.005)
    paths = default_paths(results, VECTORS, {c: f"{c}_000" for c in EXAMPLES})
    stand_in = build_summary(paths).set_index("id")
    other = build_summary(paths, stand_in=False).set_index("id")
    objects = stand_in.index[stand_in["scope"] == "objects"]
    assert (stand_in.loc[objects, "verdict"] != "not tested").sum() > 10
    assert (other.loc[objects, "verdict"] == "not tested").all()
    assert (other.loc[objects, "rule"] == NOT_THE_TEXTS_OBJECTS).all()
    assert (other.loc[objects, "this_run"] == stand_in.loc[objects, "this_run"]).all()  # shown, not judged
    method = stand_in.index[stand_in["scope"] == "method"]
    assert (other.loc[method, "verdict"] == stand_in.loc[method, "verdict"]).all()
    assert "shown, not judged" in summary_markdown(other.reset_index())

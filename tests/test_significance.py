"""cloudsig.learning.metrics.uncertainty and .paired_tests: corrected CV uncertainty, paired tests and the one-SE rule,
checked by hand-computed cases, against scipy, and against Weka's own corrected tester."""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from cloudsig.learning.metrics import paired_tests, uncertainty
from cloudsig.learning.metrics.paired_tests import (
    McNemarTest,
    PairedTest,
    corrected_resampled_ttest,
    mcnemar_test,
)
from cloudsig.learning.metrics.uncertainty import (
    Estimate,
    binomial_standard_error,
    corrected_variance_factor,
    fold_values,
    mean_estimate,
    one_standard_error_choice,
)

WEKA_JAR = Path("/usr/share/java/weka.jar")

A = [0.8, 0.7, 0.9, 0.75, 0.85]
B = [0.7, 0.7, 0.8, 0.7, 0.8]
T_975_DF4 = 2.7764451051977987  # Student's t table, 0.975 quantile, 4 degrees of freedom


def _two_sided_p_df4(t: float) -> float:
    """The two-sided p-value of Student's t with 4 degrees of freedom in closed form:
    F(t) = 1/2 + (3/8) x (1 - x^2/12) with x = t / sqrt(1 + t^2/4)."""
    x = abs(t) / math.sqrt(1 + t * t / 4)
    return 1 - 0.75 * x * (1 - x * x / 12)


# --------------------------------------------------------------------------------------
# The correction
# --------------------------------------------------------------------------------------
def test_ratio_and_variance_factor():
    assert uncertainty.test_train_ratio(10) == pytest.approx(1 / 9)
    assert uncertainty.test_train_ratio(2) == 1.0
    assert corrected_variance_factor(100, 1 / 9) == pytest.approx(0.01 + 1 / 9)
    assert corrected_variance_factor(5, 0.0) == pytest.approx(0.2)
    for bad in (1, 0, 2.5, True):
        with pytest.raises(ValueError, match="n_folds"):
            uncertainty.test_train_ratio(bad)
    with pytest.raises(ValueError, match="ratio"):
        corrected_variance_factor(5, -0.1)
    with pytest.raises(ValueError, match="n must be"):
        corrected_variance_factor(0, 0.1)


# --------------------------------------------------------------------------------------
# Estimates
# --------------------------------------------------------------------------------------
def test_mean_estimate_by_hand():
    # mean 4.0/5 = 0.8; deviations 0, -.1, .1, -.05, .05; squares sum to .025; s^2 = .025/4
    s2 = (0.0 + 0.01 + 0.01 + 0.0025 + 0.0025) / 4
    se = math.sqrt((1 / 5 + 0.25) * s2)
    estimate = mean_estimate(A, 0.25)
    assert isinstance(estimate, Estimate)
    assert estimate.mean == pytest.approx(0.8)
    assert estimate.standard_error == pytest.approx(se)
    assert estimate.ci_low == pytest.approx(0.8 - T_975_DF4 * se)
    assert estimate.ci_high == pytest.approx(0.8 + T_975_DF4 * se)
    assert (estimate.n, estimate.alpha) == (5, 0.05)
    assert estimate.to_dict() == {"mean": estimate.mean, "standard_error": estimate.standard_error,
                                  "ci_low": estimate.ci_low, "ci_high": estimate.ci_high, "n": 5, "alpha": 0.05}
    # ratio 0 is the naive standard error of the mean
    assert mean_estimate(A, 0.0).standard_error == pytest.approx(stats.sem(A))
    # a wider interval at a smaller alpha
    assert mean_estimate(A, 0.25, alpha=0.01).ci_low < estimate.ci_low


def test_mean_estimate_of_one_value_has_no_uncertainty_to_report():
    estimate = mean_estimate([0.7], 0.1)
    assert estimate.mean == 0.7 and estimate.n == 1
    assert math.isnan(estimate.standard_error) and math.isnan(estimate.ci_low) and math.isnan(estimate.ci_high)
    constant = mean_estimate([0.5, 0.5, 0.5], 0.1)
    assert constant.standard_error == 0.0 and constant.ci_low == constant.ci_high == 0.5


def test_binomial_standard_error():
    assert binomial_standard_error(0.8, 100) == pytest.approx(0.04)
    assert binomial_standard_error(0.0, 10) == 0.0
    with pytest.raises(ValueError, match="proportion"):
        binomial_standard_error(1.2, 10)
    with pytest.raises(ValueError, match="n must be"):
        binomial_standard_error(0.5, 0)


# --------------------------------------------------------------------------------------
# The corrected resampled t-test
# --------------------------------------------------------------------------------------
def test_corrected_ttest_by_hand():
    # d = .1, 0, .1, .05, .05; mean .3/5 = .06; deviations .04, -.06, .04, -.01, -.01
    d_mean = 0.3 / 5
    s2 = (0.0016 + 0.0036 + 0.0016 + 0.0001 + 0.0001) / 4  # 0.00175
    se = math.sqrt((1 / 5 + 0.25) * s2)  # sqrt(0.45 * 0.00175) = sqrt(0.0007875)
    t = d_mean / se  # 2.1381
    result = corrected_resampled_ttest(A, B, 0.25)
    assert isinstance(result, PairedTest)
    assert result.mean_difference == pytest.approx(d_mean)
    assert result.standard_error == pytest.approx(se)
    assert result.t_statistic == pytest.approx(t)
    assert result.t_statistic == pytest.approx(2.13809, abs=1e-5)
    assert result.degrees_of_freedom == 4 and result.n == 5
    assert result.p_value == pytest.approx(_two_sided_p_df4(t), rel=1e-9)
    assert 0.05 < result.p_value < 0.2 and not result.significant
    assert result.ci_low == pytest.approx(d_mean - T_975_DF4 * se)
    assert result.ci_high == pytest.approx(d_mean + T_975_DF4 * se)
    assert result.method == "corrected resampled t-test"
    report = result.to_dict()
    assert report["significant"] is False and report["p_value"] == result.p_value and report["degrees_of_freedom"] == 4
    # swapping the models flips the sign, not the verdict
    swapped = corrected_resampled_ttest(B, A, 0.25)
    assert swapped.t_statistic == pytest.approx(-t) and swapped.p_value == pytest.approx(result.p_value)
    assert swapped.ci_low == pytest.approx(-result.ci_high)


def test_uncorrected_case_is_scipys_paired_ttest():
    naive = corrected_resampled_ttest(A, B, 0.0)
    reference = stats.ttest_rel(A, B)
    assert naive.t_statistic == pytest.approx(reference.statistic)
    assert naive.p_value == pytest.approx(reference.pvalue)
    # by hand too: the naive SE is sqrt(s^2/5)
    assert naive.t_statistic == pytest.approx(0.06 / math.sqrt(0.00175 / 5))
    assert naive.p_value == pytest.approx(_two_sided_p_df4(0.06 / math.sqrt(0.00175 / 5)), rel=1e-9)
    # the correction only ever makes a test more cautious
    assert corrected_resampled_ttest(A, B, 0.25).p_value > naive.p_value
    rng = np.random.default_rng(7)
    a, b = rng.normal(0.8, 0.03, 30), rng.normal(0.78, 0.03, 30)
    ci = stats.ttest_rel(a, b).confidence_interval(0.95)
    ours = corrected_resampled_ttest(a, b, 0.0)
    assert (ours.ci_low, ours.ci_high) == pytest.approx((ci.low, ci.high))


def test_identical_differences_follow_wekas_pairedstats():
    same = corrected_resampled_ttest(A, A, 1 / 9)
    assert same.standard_error == 0.0 and same.p_value == 1.0 and not same.significant
    assert same.mean_difference == 0.0 and same.ci_low == same.ci_high == 0.0 and same.t_statistic == 0.0
    # 0.8 - 0.7 and 0.9 - 0.8 differ in the last bits: still "all the same difference"
    shifted = corrected_resampled_ttest([0.8, 0.9, 0.85], [0.7, 0.8, 0.75], 1 / 9)
    assert shifted.standard_error == 0.0 and shifted.p_value == 0.0 and shifted.significant
    assert shifted.t_statistic == math.inf
    assert shifted.ci_low == shifted.ci_high == shifted.mean_difference == pytest.approx(0.1)
    lower = corrected_resampled_ttest([0.7, 0.8, 0.75], [0.8, 0.9, 0.85], 1 / 9)
    assert lower.t_statistic == -math.inf and lower.p_value == 0.0


def test_invalid_inputs_are_refused():
    with pytest.raises(ValueError, match="paired"):
        corrected_resampled_ttest([0.1, 0.2, 0.3], [0.1, 0.2], 0.1)
    with pytest.raises(ValueError, match="at least 2"):
        corrected_resampled_ttest([0.1], [0.2], 0.1)
    with pytest.raises(ValueError, match="finite"):
        corrected_resampled_ttest([0.1, math.nan], [0.2, 0.3], 0.1)
    with pytest.raises(ValueError, match="one-dimensional"):
        corrected_resampled_ttest([[0.1, 0.2]], [[0.2, 0.3]], 0.1)
    with pytest.raises(ValueError, match="alpha"):
        corrected_resampled_ttest(A, B, 0.1, alpha=0.0)
    with pytest.raises(ValueError, match="ratio"):
        corrected_resampled_ttest(A, B, math.inf)
    with pytest.raises(ValueError, match="at least 1"):
        mean_estimate([], 0.1)
    with pytest.raises(ValueError, match="finite"):
        mean_estimate([0.5, math.inf], 0.1)
    with pytest.raises(ValueError, match="alpha"):
        mean_estimate(A, 0.1, alpha=1.0)


# --------------------------------------------------------------------------------------
# McNemar
# --------------------------------------------------------------------------------------
def _correctness(only_a: int, only_b: int, both: int = 5, neither: int = 3) -> tuple[np.ndarray, np.ndarray]:
    a = [True] * only_a + [False] * only_b + [True] * both + [False] * neither
    b = [False] * only_a + [True] * only_b + [True] * both + [False] * neither
    return np.array(a), np.array(b)


def test_mcnemar_exact_by_hand():
    result = mcnemar_test(*_correctness(1, 6))
    assert isinstance(result, McNemarTest)
    assert (result.only_a_correct, result.only_b_correct) == (1, 6)
    assert result.p_value == pytest.approx(2 * (1 + 7) / 128)  # 2 (C(7,0) + C(7,1)) / 2^7
    assert result.statistic == pytest.approx((5 - 1) ** 2 / 7)
    assert result.method == "exact binomial McNemar test (two-sided)"
    assert result.to_dict()["p_value"] == result.p_value
    assert mcnemar_test(*_correctness(4, 4)).p_value == 1.0
    none = mcnemar_test(*_correctness(0, 0))
    assert none.p_value == 1.0 and none.statistic == 0.0
    # 0/1 integers are booleans too
    assert mcnemar_test([1, 0, 1], [0, 1, 1]).p_value == 1.0


def test_mcnemar_large_counts_agree_with_scipy():
    for only_a, only_b in ((130, 170), (250, 200), (40, 41), (3, 90)):
        result = mcnemar_test(*_correctness(only_a, only_b, both=400, neither=50))
        expected = stats.binomtest(only_a, only_a + only_b, 0.5).pvalue
        assert result.p_value == pytest.approx(expected, rel=1e-9, abs=1e-300)


def test_mcnemar_refuses_bad_input():
    with pytest.raises(ValueError, match="same objects"):
        mcnemar_test([True, False], [True])
    with pytest.raises(ValueError, match="booleans"):
        mcnemar_test([0, 2], [1, 1])
    with pytest.raises(ValueError, match="at least one"):
        mcnemar_test([], [])


# --------------------------------------------------------------------------------------
# Per-fold values and the one-standard-error rule
# --------------------------------------------------------------------------------------
def test_fold_values_from_a_predictions_frame():
    rows = [  # (repeat, fold, true, predicted), deliberately out of order
        (1, 0, "cup", "cup"), (0, 1, "cup", "box"), (0, 0, "box", "box"), (1, 1, "box", "box"),
        (0, 1, "box", "box"), (0, 0, "cup", "box"), (1, 0, "box", "cup"), (0, 0, "cup", "cup"),
        (1, 1, "cup", "cup"), (0, 1, "cup", "cup"),
    ]
    frame = pd.DataFrame(rows, columns=["repeat", "fold", "true", "predicted"])
    frame["proba.cup"] = 0.5
    # (0,0): 2 of 3; (0,1): 2 of 3; (1,0): 1 of 2; (1,1): 2 of 2
    assert np.allclose(fold_values(frame), [2 / 3, 2 / 3, 1 / 2, 1.0])
    with pytest.raises(ValueError, match="fold, predicted"):
        fold_values(frame.drop(columns=["fold", "predicted"]))
    with pytest.raises(ValueError, match="no rows"):
        fold_values(frame.iloc[:0])
    with pytest.raises(ValueError, match="integers"):
        fold_values(frame.assign(fold=frame["fold"] + 0.5))


def test_one_standard_error_rule():
    means = [0.76, 0.78, 0.80]  # simplest first
    ses = [0.01, 0.02, 0.03]
    # best 0.80 with SE 0.03: threshold 0.77; 0.76 falls short, 0.78 is the simplest within
    assert one_standard_error_choice(means, ses) == 1
    # preference order decides among those within one SE
    assert one_standard_error_choice(means, ses, order=[2, 1, 0]) == 2
    assert one_standard_error_choice(means, ses, order=[0, 1, 2]) == 1
    # a larger SE of the best admits the simplest one
    assert one_standard_error_choice(means, [0.0, 0.0, 0.04]) == 0
    # an unknown SE (one fold) counts as zero: only the best qualifies
    assert one_standard_error_choice(means, [0.01, 0.02, math.nan]) == 2
    # exactly at the threshold counts (0.80 - 0.02 = 0.78)
    assert one_standard_error_choice(means, [0.0, 0.0, 0.02]) == 1
    # candidates restricted by order: the best among them sets the threshold
    assert one_standard_error_choice(means, ses, order=[0, 1]) == 0
    with pytest.raises(ValueError, match="one value per mean"):
        one_standard_error_choice(means, [0.1, 0.1])
    with pytest.raises(ValueError, match="out of range"):
        one_standard_error_choice(means, ses, order=[0, 3])
    with pytest.raises(ValueError, match="repeats"):
        one_standard_error_choice(means, ses, order=[1, 1])
    with pytest.raises(ValueError, match=">= 0"):
        one_standard_error_choice(means, [0.1, -0.1, 0.1])


# --------------------------------------------------------------------------------------
# Against Weka's own corrected tester
# --------------------------------------------------------------------------------------
_WEKA_ATTRIBUTES = [
    ("Key_Dataset", "{toy}"), ("Key_Run", None), ("Key_Fold", None), ("Key_Scheme", None),
    ("Key_Scheme_options", "{''}"), ("Key_Scheme_version_ID", "{1}"), ("Date_time", "numeric"),
    ("Number_of_training_instances", "numeric"), ("Number_of_testing_instances", "numeric"),
    ("Percent_correct", "numeric"),
]
_SCHEMES = ("base", "better", "similar")


def _write_experiment(path: Path, values: dict[str, np.ndarray], n_train: int, n_test: int) -> int:
    """An Experimenter result file as InstancesResultListener writes it (the columns the
    tester reads); returns the 1-based index of Percent_correct (the tester's ``-c``)."""
    runs, folds = values[_SCHEMES[0]].shape
    domains = {"Key_Run": "{" + ",".join(str(r + 1) for r in range(runs)) + "}",
               "Key_Fold": "{" + ",".join(str(f + 1) for f in range(folds)) + "}",
               "Key_Scheme": "{" + ",".join(f"weka.classifiers.{s}" for s in _SCHEMES) + "}"}
    lines = ["@relation InstanceResultListener", ""]
    lines += [f"@attribute {name} {domain or domains[name]}" for name, domain in _WEKA_ATTRIBUTES]
    lines += ["", "@data"]
    for scheme in _SCHEMES:
        for r in range(runs):
            for f in range(folds):
                percent = float(values[scheme][r, f])
                lines.append(f"toy,{r + 1},{f + 1},weka.classifiers.{scheme},'',1,20260101.0,"
                             f"{n_train},{n_test},{percent!r}")
    path.write_text("\n".join(lines) + "\n")
    return [name for name, _ in _WEKA_ATTRIBUTES].index("Percent_correct") + 1


def _weka_verdicts(arff: Path, column: int, level: float) -> tuple[float, dict[str, tuple[float, str]]]:
    """Weka's PairedCorrectedTTester at significance ``level`` against the first scheme: the
    base mean and, per other scheme, its mean and mark ('v' better, '*' worse, '' neither)."""
    command = ["java", "-Xmx256m", "-cp", str(WEKA_JAR), "weka.experiment.PairedCorrectedTTester",
               "-t", str(arff), "-c", str(column), "-D", "1", "-R", "2", "-F", "3", "-G", "4,5,6",
               "-b", "1", "-S", repr(level), "-csv"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120, check=False)
    assert result.returncode == 0, result.stderr[-2000:]
    rows = [line for line in result.stdout.splitlines() if line.startswith("toy,")]
    assert len(rows) == 1, result.stdout + result.stderr[-2000:]  # Weka exits 0 on errors
    fields = rows[0].split(",")
    assert len(fields) == 2 + 2 * (len(_SCHEMES) - 1), rows[0]
    marks = {}
    for i, scheme in enumerate(_SCHEMES[1:]):
        mean, mark = fields[2 + 2 * i], fields[3 + 2 * i].strip("' ")
        marks[scheme] = (float(mean), mark)
    return float(fields[1]), marks


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("java") is None or not WEKA_JAR.is_file(),
                    reason="Weka is not installed (apt-get install default-jre-headless weka)")
def test_verdicts_agree_with_wekas_paired_corrected_ttester(tmp_path):
    """Weka's Experimenter tester and corrected_resampled_ttest on the same 10 x 10 fold
    accuracies: the same mean differences, the same verdicts at 0.05 and 0.01, and the same
    p-value, to a relative 1e-6 (Weka prints no p-value: its verdict flips between a level
    just above ours and one just below)."""
    rng = np.random.default_rng(2003)
    runs, folds, n_train, n_test = 10, 10, 135, 15
    shared = rng.normal(80.0, 4.0, (runs, folds))  # what every scheme owes to the fold
    values = {"base": shared + rng.normal(0.0, 2.0, (runs, folds)),
              "better": shared + 4.0 + rng.normal(0.0, 2.0, (runs, folds)),
              "similar": shared + 0.3 + rng.normal(0.0, 2.0, (runs, folds))}
    values = {name: np.round(v, 4) for name, v in values.items()}
    column = _write_experiment(tmp_path / "experiment.arff", values, n_train, n_test)
    ratio = uncertainty.test_train_ratio(folds)
    assert ratio == pytest.approx(n_test / n_train)  # what Weka computes from the two size columns

    ours = {s: corrected_resampled_ttest(values[s].ravel(), values["base"].ravel(), ratio) for s in _SCHEMES[1:]}
    assert ours["better"].p_value < 0.01 and ours["better"].mean_difference > 0
    assert ours["similar"].p_value > 0.05

    for level in (0.05, 0.01):
        base_mean, weka = _weka_verdicts(tmp_path / "experiment.arff", column, level)
        assert base_mean == pytest.approx(values["base"].mean(), abs=0.005 + 1e-9)
        for scheme, test in ours.items():
            mean, mark = weka[scheme]
            assert mean - base_mean == pytest.approx(test.mean_difference, abs=0.01 + 1e-9)
            expected = ("v" if test.mean_difference > 0 else "*") if test.p_value < level else ""
            assert mark == expected, (scheme, level, test.p_value)

    # sharp: Weka calls a difference significant when its p-value <= the level
    for scheme, test in ours.items():
        for factor, expected in ((1 + 1e-6, "v" if test.mean_difference > 0 else "*"), (1 - 1e-6, "")):
            _, weka = _weka_verdicts(tmp_path / "experiment.arff", column, test.p_value * factor)
            assert weka[scheme][1] == expected, (scheme, factor, test.p_value)


def test_the_hold_out_paired_test_pairs_by_object_with_mcnemars_p():
    """10 objects: 3 only a gets right, 1 only b, 4 both, 2 neither. By hand: difference
    (3 - 1)/10 = 0.2; SE sqrt(3 + 1 - (3 - 1)^2/10)/10 = sqrt(3.6)/10; McNemar exact p =
    2 * P(Bin(4, 1/2) <= 1) = 2 * 5/16 = 0.625."""
    a = np.array([1, 1, 1, 0, 1, 1, 1, 1, 0, 0], dtype=bool)
    b = np.array([0, 0, 0, 1, 1, 1, 1, 1, 0, 0], dtype=bool)
    test = paired_tests.holdout_paired_test(a, b, alpha=0.05)
    assert test.mean_difference == pytest.approx(0.2)
    assert test.standard_error == pytest.approx(math.sqrt(3.6) / 10)
    assert test.p_value == pytest.approx(0.625)
    half = stats.norm.ppf(0.975) * math.sqrt(3.6) / 10
    assert (test.ci_low, test.ci_high) == pytest.approx((0.2 - half, 0.2 + half))
    assert not test.significant and test.n == 10 and "McNemar" in test.method
    with pytest.raises(ValueError, match="same objects"):
        paired_tests.holdout_paired_test(a, b[:5])


def test_a_claim_on_one_hold_out_split_is_not_tested_by_the_fold_test():
    from cloudsig.reproduction.evidence import fold_test, rank_verdict
    from cloudsig.reproduction.inputs import Missing

    with pytest.raises(Missing, match="one hold-out split has no folds"):
        fold_test(np.array([0.8]), np.array([0.7]), 0.25, 0.05)
    with pytest.raises(Missing, match="one hold-out split"):
        rank_verdict({"a": np.array([0.8]), "b": np.array([0.7])}, "a", 0.25, 0.05)
    assert fold_test(np.array([0.8, 0.7, 0.9]), np.array([0.6, 0.7, 0.8]), 0.1, 0.05).n == 3


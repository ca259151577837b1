"""Statistics for evidence-based verdicts: uncertainty of CV accuracies and paired tests.

A table of cross-validated accuracies says which model scored higher, not whether the gap
is larger than what the folds alone would produce. This module supplies the numbers that
turn "A beat B" into a verdict with evidence behind it:

- :func:`mean_estimate`: the mean of per-fold values (``k`` folds times ``r`` repeats) with a
  standard error and a t-interval corrected for the overlap of the training sets.
- :func:`corrected_resampled_ttest`: the corrected resampled t-test of two models evaluated on
  the same folds (Nadeau & Bengio 2003), the test of Weka Experimenter's
  ``weka.experiment.PairedCorrectedTTester`` (Bouckaert & Frank 2004).
- :func:`mcnemar_test`: the exact McNemar test of two classifiers' per-object correctness on
  one common test set (a hold-out split, where there are no folds to resample).
- :func:`binomial_standard_error`: the plain binomial uncertainty ``sqrt(p(1-p)/n)`` of an
  accuracy measured on ``n`` objects, the uncertainty a single reported figure carries.
- :func:`fold_values`: the per-(repeat, fold) accuracies of a run's predictions frame.
- :func:`one_standard_error_choice`: the one-standard-error rule for choosing the simplest
  candidate whose score is within one standard error of the best.

Why a correction: in k-fold cross-validation repeated r times, the ``n = k r`` fold scores are
not independent; every two training sets share most of their objects. The naive standard
error ``s / sqrt(n)`` then understates the real variability, and the naive paired t-test
declares differences significant far too often. Nadeau & Bengio (2003) replace the variance
factor ``1/n`` with ``1/n + n_test/n_train``, which is what Weka's corrected tester uses
(``PairedStatsCorrected``), with ``n - 1`` degrees of freedom.

References
----------
.. [1] C. Nadeau and Y. Bengio, "Inference for the generalization error", Machine Learning
   52(3), 239-281, 2003.
.. [2] R. R. Bouckaert and E. Frank, "Evaluating the replicability of significance tests for
   comparing learning algorithms", PAKDD 2004, LNCS 3056, 3-12 (Weka's
   ``PairedCorrectedTTester``).
.. [3] Q. McNemar, "Note on the sampling error of the difference between correlated
   proportions or percentages", Psychometrika 12(2), 153-157, 1947.
.. [4] L. Breiman, J. Friedman, R. Olshen and C. Stone, "Classification and Regression
   Trees", Wadsworth, 1984; T. Hastie, R. Tibshirani and J. Friedman, "The Elements of
   Statistical Learning", 2nd ed., Section 7.10, 2009 (the one-standard-error rule).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "Estimate",
    "McNemarTest",
    "PairedTest",
    "binomial_standard_error",
    "corrected_resampled_ttest",
    "corrected_variance_factor",
    "fold_values",
    "mcnemar_test",
    "mean_estimate",
    "one_standard_error_choice",
    "test_train_ratio",
]

PAIRED_METHOD = "corrected resampled t-test"
MCNEMAR_METHOD = "exact binomial McNemar test (two-sided)"

# Differences whose spread is below this fraction of the values' magnitude are rounding noise:
# the differences are "all identical". Weka's PairedStats makes the same call with an absolute
# tolerance (Utils.gr(stdDev, 0), i.e. a standard deviation above 1e-6).
_IDENTICAL_RTOL = 1e-10
# The one-standard-error rule compares means with a threshold; equality up to rounding counts.
_RULE_RTOL = 1e-12


# --------------------------------------------------------------------------------------
# Results
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Estimate:
    """A mean over cross-validation folds with its (corrected) uncertainty.

    Attributes
    ----------
    mean : float
        The mean of the per-fold values (an accuracy, or any other per-fold score).
    standard_error : float
        The corrected standard error ``sqrt((1/n + ratio) s^2)``; ``nan`` when ``n == 1``.
    ci_low, ci_high : float
        The ``(1 - alpha)`` t-interval ``mean -/+ t_{1-alpha/2, n-1} standard_error``;
        ``nan`` when ``n == 1``.
    n : int
        The number of per-fold values (``k`` folds times ``r`` repeats).
    alpha : float
        The interval's level: it covers with probability ``1 - alpha``.
    """

    mean: float
    standard_error: float
    ci_low: float
    ci_high: float
    n: int
    alpha: float

    def to_dict(self) -> dict[str, float | int]:
        """The fields as a plain dictionary (for JSON reports and tables)."""
        return {
            "mean": self.mean,
            "standard_error": self.standard_error,
            "ci_low": self.ci_low,
            "ci_high": self.ci_high,
            "n": self.n,
            "alpha": self.alpha,
        }


@dataclass(frozen=True)
class PairedTest:
    """The corrected resampled t-test of two models' per-fold values on the same folds.

    Attributes
    ----------
    mean_difference : float
        The mean of the per-fold differences ``a - b``; positive when ``a`` scored higher.
    standard_error : float
        The Nadeau-Bengio corrected standard error of the mean difference,
        ``sqrt((1/n + ratio) s_d^2)``.
    t_statistic : float
        ``mean_difference / standard_error`` (``0`` or ``+/-inf`` when every difference is the
        same, see :func:`corrected_resampled_ttest`).
    degrees_of_freedom : int
        ``n - 1``.
    p_value : float
        The two-sided p-value of the t statistic with ``n - 1`` degrees of freedom.
    ci_low, ci_high : float
        The ``(1 - alpha)`` t-interval of the mean difference.
    n : int
        The number of paired per-fold values.
    alpha : float
        The significance level of :attr:`significant` and the interval.
    method : str
        ``"corrected resampled t-test"``.
    """

    mean_difference: float
    standard_error: float
    t_statistic: float
    degrees_of_freedom: int
    p_value: float
    ci_low: float
    ci_high: float
    n: int
    alpha: float
    method: str = PAIRED_METHOD

    @property
    def significant(self) -> bool:
        """Whether the difference is significant at level ``alpha`` (``p_value < alpha``).

        Weka's tester marks ``p <= alpha``; the two differ only when the p-value equals the
        level exactly.
        """
        return bool(self.p_value < self.alpha)

    def to_dict(self) -> dict[str, Any]:
        """The fields and the verdict (``significant``) as a plain dictionary."""
        return {
            "mean_difference": self.mean_difference,
            "standard_error": self.standard_error,
            "t_statistic": self.t_statistic,
            "degrees_of_freedom": self.degrees_of_freedom,
            "p_value": self.p_value,
            "ci_low": self.ci_low,
            "ci_high": self.ci_high,
            "n": self.n,
            "alpha": self.alpha,
            "significant": self.significant,
            "method": self.method,
        }


@dataclass(frozen=True)
class McNemarTest:
    """McNemar's test of two classifiers' correctness on the same objects.

    Attributes
    ----------
    only_a_correct : int
        Objects classifier ``a`` got right and ``b`` wrong (the discordant count ``b``).
    only_b_correct : int
        Objects ``b`` got right and ``a`` wrong (the discordant count ``c``).
    statistic : float
        The continuity-corrected chi-square ``(|b - c| - 1)^2 / (b + c)`` (``0`` when
        ``b + c == 0``), reported for comparison with tables that use it; the p-value is exact.
    p_value : float
        The exact two-sided binomial p-value ``min(1, 2 BinomCDF(min(b, c); b + c, 1/2))``.
    method : str
        ``"exact binomial McNemar test (two-sided)"``.
    """

    only_a_correct: int
    only_b_correct: int
    statistic: float
    p_value: float
    method: str = MCNEMAR_METHOD

    def to_dict(self) -> dict[str, Any]:
        """The fields as a plain dictionary."""
        return {
            "only_a_correct": self.only_a_correct,
            "only_b_correct": self.only_b_correct,
            "statistic": self.statistic,
            "p_value": self.p_value,
            "method": self.method,
        }


# --------------------------------------------------------------------------------------
# Validation helpers
# --------------------------------------------------------------------------------------
def _check_alpha(alpha: float) -> float:
    alpha = float(alpha)
    if not (0.0 < alpha < 1.0):
        raise ValueError(f"alpha must lie strictly between 0 and 1, got {alpha}")
    return alpha


def _check_ratio(ratio: float) -> float:
    ratio = float(ratio)
    if not math.isfinite(ratio) or ratio < 0.0:
        raise ValueError(f"ratio (n_test / n_train) must be finite and >= 0, got {ratio}")
    return ratio


def _values(values: ArrayLike, name: str, minimum: int) -> NDArray[np.float64]:
    """``values`` as a finite 1-D float array of at least ``minimum`` entries."""
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} must be numbers: {error}") from error
    if array.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {array.shape}")
    if array.size < minimum:
        raise ValueError(f"{name} needs at least {minimum} value(s), got {array.size}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (no nan or inf)")
    return array


def _booleans(values: ArrayLike, name: str) -> NDArray[np.bool_]:
    """``values`` as a 1-D boolean array; accepts booleans or the integers 0 and 1."""
    array = np.asarray(values)
    if array.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {array.shape}")
    if array.dtype == np.bool_:
        return array
    if array.size and not (np.issubdtype(array.dtype, np.number) and np.all((array == 0) | (array == 1))):
        raise ValueError(f"{name} must be booleans (or 0/1), one per object")
    return array.astype(bool)


def _integer(value: int, name: str, minimum: int) -> int:
    # ValueError, not TypeError: the module promises one exception type for every bad input.
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ValueError(f"{name} must be an integer, got {value!r}")  # noqa: TRY004
    if value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")
    return int(value)


# --------------------------------------------------------------------------------------
# The correction
# --------------------------------------------------------------------------------------
def test_train_ratio(n_folds: int) -> float:
    """The test/train size ratio of k-fold cross-validation, ``1 / (k - 1)``.

    Each fold tests ``N/k`` objects after training on the other ``N (k-1)/k``; the ratio is
    the ``n_test / n_train`` of the Nadeau-Bengio correction (Weka computes the same ratio from
    the experiment's ``Number_of_testing_instances`` and ``Number_of_training_instances``).

    Parameters
    ----------
    n_folds : int
        The number of folds ``k`` (at least 2).

    Returns
    -------
    float
        ``1 / (k - 1)``.
    """
    k = _integer(n_folds, "n_folds", 2)
    return 1.0 / (k - 1)


# Not a test function, whatever its name says (pytest collects ``test_*`` from imports).
test_train_ratio.__test__ = False  # type: ignore[attr-defined]


def corrected_variance_factor(n: int, ratio: float) -> float:
    """The factor ``1/n + ratio`` that multiplies the sample variance in the corrected SE.

    The naive factor ``1/n`` assumes independent folds; the added ``n_test/n_train`` accounts
    for the correlation between folds whose training sets overlap (Nadeau & Bengio 2003).

    Parameters
    ----------
    n : int
        The number of per-fold values (at least 1).
    ratio : float
        ``n_test / n_train`` (``0`` gives the uncorrected factor).

    Returns
    -------
    float
        ``1 / n + ratio``.
    """
    return 1.0 / _integer(n, "n", 1) + _check_ratio(ratio)


# --------------------------------------------------------------------------------------
# Estimates and tests
# --------------------------------------------------------------------------------------
def mean_estimate(values: ArrayLike, ratio: float, alpha: float = 0.05) -> Estimate:
    """The mean of per-fold values with its corrected standard error and t-interval.

    Parameters
    ----------
    values : array_like
        The per-fold values, one per (repeat, fold): ``k r`` of them for ``r`` repeats of
        ``k``-fold cross-validation.
    ratio : float
        ``n_test / n_train`` of one fold (:func:`test_train_ratio`); ``0`` gives the naive
        ``s / sqrt(n)``.
    alpha : float, default 0.05
        The interval covers with probability ``1 - alpha``.

    Returns
    -------
    Estimate
        ``standard_error = sqrt((1/n + ratio) s^2)`` with ``s`` the sample standard deviation
        (``ddof = 1``) and the interval ``mean -/+ t_{1-alpha/2, n-1} standard_error``. With a
        single value there is no spread to measure: the standard error and the interval
        are ``nan``.

    Raises
    ------
    ValueError
        If ``values`` is empty, not one-dimensional or not finite, or ``ratio``/``alpha`` is
        out of range.
    """
    x = _values(values, "values", 1)
    ratio = _check_ratio(ratio)
    alpha = _check_alpha(alpha)
    n = int(x.size)
    mean = float(np.mean(x))
    if n == 1:
        return Estimate(mean, math.nan, math.nan, math.nan, 1, alpha)
    se = math.sqrt(corrected_variance_factor(n, ratio) * float(np.var(x, ddof=1)))
    half = float(stats.t.ppf(1.0 - alpha / 2.0, n - 1)) * se
    return Estimate(mean, se, mean - half, mean + half, n, alpha)


def corrected_resampled_ttest(a: ArrayLike, b: ArrayLike, ratio: float, alpha: float = 0.05) -> PairedTest:
    """The corrected resampled t-test of two models' per-fold values (Nadeau & Bengio 2003).

    The test of Weka Experimenter's ``PairedCorrectedTTester``: with ``d = a - b`` over the
    ``n`` common folds,

    ``t = mean(d) / sqrt((1/n + ratio) s_d^2)``, with ``n - 1`` degrees of freedom,

    and a two-sided p-value. ``ratio = 0`` gives the ordinary paired t-test.

    Parameters
    ----------
    a, b : array_like
        The two models' per-fold values on the SAME folds in the same order (e.g. both from
        :func:`fold_values` of runs that share their folds).
    ratio : float
        ``n_test / n_train`` of one fold (:func:`test_train_ratio`).
    alpha : float, default 0.05
        The significance level and the interval's ``1 - alpha`` coverage.

    Returns
    -------
    PairedTest
        When every difference is the same (up to rounding), the spread is zero and so is
        the standard error; following Weka's ``PairedStats``, the p-value is then ``1`` if
        the differences are all zero and ``0`` otherwise, the t statistic ``0`` or
        ``+/-inf``, and the interval ``[mean(d), mean(d)]``.

    Raises
    ------
    ValueError
        If ``a`` and ``b`` differ in length, have fewer than 2 values, are not finite, or
        ``ratio``/``alpha`` is out of range.
    """
    x = _values(a, "a", 2)
    y = _values(b, "b", 2)
    if x.size != y.size:
        raise ValueError(f"a and b must be paired (same folds): {x.size} values against {y.size}")
    ratio = _check_ratio(ratio)
    alpha = _check_alpha(alpha)
    n = int(x.size)
    df = n - 1
    d = x - y
    mean = float(np.mean(d))
    scale = max(float(np.max(np.abs(x))), float(np.max(np.abs(y))))
    if float(np.ptp(d)) <= _IDENTICAL_RTOL * scale:
        if abs(mean) <= _IDENTICAL_RTOL * scale:
            return PairedTest(mean, 0.0, 0.0, df, 1.0, mean, mean, n, alpha)
        return PairedTest(mean, 0.0, math.copysign(math.inf, mean), df, 0.0, mean, mean, n, alpha)
    se = math.sqrt(corrected_variance_factor(n, ratio) * float(np.var(d, ddof=1)))
    t = mean / se
    p = float(min(1.0, 2.0 * stats.t.sf(abs(t), df)))
    half = float(stats.t.ppf(1.0 - alpha / 2.0, df)) * se
    return PairedTest(mean, se, t, df, p, mean - half, mean + half, n, alpha)


def holdout_paired_test(correct_a: ArrayLike, correct_b: ArrayLike, alpha: float = 0.05) -> PairedTest:
    """Two classifiers on one hold-out split, as a :class:`PairedTest` of ``accuracy_a - accuracy_b``.

    A single test set has no folds to resample, so the pairing is by object: the p-value is
    McNemar's exact test (:func:`mcnemar_test`), the difference is ``(b - c) / n`` with ``b``
    (``c``) the objects only ``a`` (only ``b``) classified correctly, and its standard error
    the one of a difference of paired proportions, ``sqrt(b + c - (b - c)^2 / n) / n``, with a
    normal ``(1 - alpha)`` interval. ``degrees_of_freedom`` is ``n - 1`` (unused by the test).
    """
    a = np.asarray(correct_a, dtype=bool).reshape(-1)
    b_ = np.asarray(correct_b, dtype=bool).reshape(-1)
    if a.shape != b_.shape or a.size == 0:
        raise ValueError(f"need the same objects for both classifiers, got {a.size} and {b_.size}")
    n = int(a.size)
    exact = mcnemar_test(a, b_)
    only_a, only_b = exact.only_a_correct, exact.only_b_correct
    difference = (only_a - only_b) / n
    standard_error = math.sqrt(max(only_a + only_b - (only_a - only_b) ** 2 / n, 0.0)) / n
    half = float(stats.norm.ppf(1.0 - alpha / 2.0)) * standard_error
    t = difference / standard_error if standard_error > 0 else (0.0 if difference == 0 else math.copysign(math.inf, difference))
    return PairedTest(difference, standard_error, t, n - 1, exact.p_value, difference - half, difference + half, n,
                      alpha, "exact McNemar test (one hold-out split), normal interval")


def mcnemar_test(correct_a: ArrayLike, correct_b: ArrayLike) -> McNemarTest:
    """McNemar's exact test of two classifiers on the same objects.

    Only the discordant objects carry evidence: ``b`` that only ``a`` classified correctly and
    ``c`` that only ``b`` did. Under the null hypothesis of equal accuracy each discordant
    object is a fair coin, so ``min(b, c)`` is binomial with ``b + c`` trials and ``p = 1/2``;
    the exact two-sided p-value is ``min(1, 2 BinomCDF(min(b, c); b + c, 1/2))``. This is the
    test for a single hold-out split, where there are no folds to resample.

    Parameters
    ----------
    correct_a, correct_b : array_like of bool
        Per-object correctness of the two classifiers, in the same object order (booleans
        or 0/1).

    Returns
    -------
    McNemarTest
        With no discordant object the p-value is ``1`` and the statistic ``0``.

    Raises
    ------
    ValueError
        If the arrays differ in length, are empty, or are not boolean.
    """
    x = _booleans(correct_a, "correct_a")
    y = _booleans(correct_b, "correct_b")
    if x.size != y.size:
        raise ValueError(f"correct_a and correct_b must cover the same objects: {x.size} against {y.size}")
    if x.size == 0:
        raise ValueError("mcnemar_test needs at least one object")
    only_a = int(np.count_nonzero(x & ~y))
    only_b = int(np.count_nonzero(~x & y))
    discordant = only_a + only_b
    if discordant == 0:
        return McNemarTest(only_a, only_b, 0.0, 1.0)
    p = float(min(1.0, 2.0 * stats.binom.cdf(min(only_a, only_b), discordant, 0.5)))
    statistic = (abs(only_a - only_b) - 1.0) ** 2 / discordant
    return McNemarTest(only_a, only_b, float(statistic), p)


def binomial_standard_error(p: float, n: int) -> float:
    """The binomial standard error ``sqrt(p (1 - p) / n)`` of an accuracy ``p`` on ``n`` objects.

    The uncertainty a single accuracy figure carries when it was measured on ``n`` test
    objects (e.g. a figure reported in the dissertation at its own ``n``); it ignores the
    fold-to-fold variation that :func:`mean_estimate` captures.

    Parameters
    ----------
    p : float
        The accuracy, in ``[0, 1]``.
    n : int
        The number of objects it was measured on (at least 1).

    Returns
    -------
    float
        ``sqrt(p (1 - p) / n)``.
    """
    p = float(p)
    if not (0.0 <= p <= 1.0):
        raise ValueError(f"p must be a proportion in [0, 1], got {p}")
    return math.sqrt(p * (1.0 - p) / _integer(n, "n", 1))


# --------------------------------------------------------------------------------------
# From a run to the per-fold values, and choosing among candidates
# --------------------------------------------------------------------------------------
_PREDICTION_COLUMNS = ("repeat", "fold", "true", "predicted")


def fold_values(predictions: pd.DataFrame) -> NDArray[np.float64]:
    """The accuracy of each (repeat, fold) of a run, ordered by (repeat, fold).

    The per-fold values that :func:`mean_estimate` and :func:`corrected_resampled_ttest`
    take, from a run's predictions frame (as :func:`cloudsig.learning.run_model` writes it).
    Two runs on the same folds give paired values in the same order.

    Parameters
    ----------
    predictions : pandas.DataFrame
        One row per tested object with the columns ``repeat``, ``fold`` (integers), ``true``
        and ``predicted`` (labels).

    Returns
    -------
    numpy.ndarray
        One accuracy in ``[0, 1]`` per distinct (repeat, fold), sorted by repeat then fold.

    Raises
    ------
    ValueError
        If a column is missing, the frame is empty, or repeat/fold are not integers.
    """
    columns = getattr(predictions, "columns", None)
    if columns is None:
        raise ValueError("predictions must be a data frame with columns repeat, fold, true, predicted")
    missing = [c for c in _PREDICTION_COLUMNS if c not in columns]
    if missing:
        raise ValueError(f"predictions lacks the column(s) {', '.join(missing)} "
                         f"(needs {', '.join(_PREDICTION_COLUMNS)})")
    if len(predictions) == 0:
        raise ValueError("predictions has no rows")
    keys = []
    for name in ("repeat", "fold"):
        raw = np.asarray(predictions[name].to_numpy())
        try:
            as_float = raw.astype(np.float64)
        except (TypeError, ValueError) as error:
            raise ValueError(f"predictions column {name} must hold integers") from error
        if not np.all(np.isfinite(as_float)) or not np.all(as_float == np.round(as_float)):
            raise ValueError(f"predictions column {name} must hold integers (no missing values)")
        keys.append(as_float.astype(np.int64))
    correct = np.asarray(predictions["true"].to_numpy() == predictions["predicted"].to_numpy(), dtype=np.float64)
    _, inverse = np.unique(np.column_stack(keys), axis=0, return_inverse=True)
    inverse = inverse.reshape(-1)
    return np.bincount(inverse, weights=correct) / np.bincount(inverse)


def one_standard_error_choice(
    means: ArrayLike, standard_errors: ArrayLike, order: Sequence[int] | None = None,
) -> int:
    """The one-standard-error rule: the first preferred candidate within one SE of the best.

    Differences smaller than the best candidate's standard error are not evidence; the rule
    (Breiman et al. 1984; Hastie et al., ESL Section 7.10) therefore prefers the simplest
    candidate whose mean is at least ``max(mean) - SE(argmax)``.

    Parameters
    ----------
    means : array_like
        Each candidate's mean score (higher is better).
    standard_errors : array_like
        Each candidate's standard error; ``nan`` (a single fold) counts as ``0``.
    order : sequence of int, optional
        The candidates' indices to consider, simplest (most preferred) first; by default
        ``0, 1, ..., n - 1``. The best mean and its standard error are taken over these
        candidates (ties go to the lowest index).

    Returns
    -------
    int
        The index (into ``means``) of the chosen candidate.

    Raises
    ------
    ValueError
        If the arrays differ in length or are empty, a mean is not finite, a standard error
        is negative or infinite, or ``order`` has an index out of range or repeated.
    """
    m = _values(means, "means", 1)
    try:
        se = np.asarray(standard_errors, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"standard_errors must be numbers: {error}") from error
    if se.ndim != 1 or se.size != m.size:
        raise ValueError(f"standard_errors must give one value per mean: {se.size} against {m.size}")
    se = np.where(np.isnan(se), 0.0, se)
    if not np.all(np.isfinite(se)) or np.any(se < 0):
        raise ValueError("standard_errors must be >= 0 and finite (nan counts as 0)")
    if order is None:
        candidates = list(range(m.size))
    else:
        candidates = []
        for index in order:
            i = _integer(index, "order index", 0)
            if i >= m.size:
                raise ValueError(f"order index {i} is out of range for {m.size} candidates")
            if i in candidates:
                raise ValueError(f"order repeats index {i}")
            candidates.append(i)
        if not candidates:
            raise ValueError("order names no candidate")
    best = min(candidates, key=lambda i: (-m[i], i))
    threshold = float(m[best] - se[best])
    tolerance = _RULE_RTOL * max(1.0, abs(threshold))
    for i in candidates:
        if m[i] >= threshold - tolerance:
            return i
    return best  # unreachable: the best candidate always meets its own threshold

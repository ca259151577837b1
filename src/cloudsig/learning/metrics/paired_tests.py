"""Whether one model beat another: paired tests on the same folds or the same objects.

A table of cross-validated accuracies says which model scored higher, not whether the gap is
larger than what the folds alone would produce.

- :func:`corrected_resampled_ttest`: the corrected resampled t-test of two models evaluated on
  the same folds (Nadeau & Bengio 2003), the test of Weka Experimenter's
  ``weka.experiment.PairedCorrectedTTester`` (Bouckaert & Frank 2004); the naive paired t-test
  declares differences significant far too often, since the folds' training sets overlap
  (:mod:`.uncertainty` has the correction).
- :func:`mcnemar_test`: the exact McNemar test of two classifiers' per-object correctness on
  one common test set (a hold-out split, where there are no folds to resample);
  :func:`holdout_paired_test` the same split as a :class:`PairedTest`.

References
----------
.. [1] C. Nadeau and Y. Bengio, "Inference for the generalization error", Machine Learning
   52(3), 239-281, 2003.
.. [2] R. R. Bouckaert and E. Frank, "Evaluating the replicability of significance tests for
   comparing learning algorithms", PAKDD 2004, LNCS 3056, 3-12 (Weka's
   ``PairedCorrectedTTester``).
.. [3] Q. McNemar, "Note on the sampling error of the difference between correlated
   proportions or percentages", Psychometrika 12(2), 153-157, 1947.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from cloudsig.learning.metrics._checks import check_alpha, check_ratio, finite_values
from cloudsig.learning.metrics.uncertainty import corrected_variance_factor

__all__ = [
    "MCNEMAR_METHOD",
    "PAIRED_METHOD",
    "McNemarTest",
    "PairedTest",
    "corrected_resampled_ttest",
    "holdout_paired_test",
    "mcnemar_test",
]

PAIRED_METHOD = "corrected resampled t-test"
MCNEMAR_METHOD = "exact binomial McNemar test (two-sided)"

# Differences whose spread is below this fraction of the values' magnitude are rounding noise:
# the differences are "all identical". Weka's PairedStats makes the same call with an absolute
# tolerance (Utils.gr(stdDev, 0), i.e. a standard deviation above 1e-6).
_IDENTICAL_RTOL = 1e-10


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
    x = finite_values(a, "a", 2)
    y = finite_values(b, "b", 2)
    if x.size != y.size:
        raise ValueError(f"a and b must be paired (same folds): {x.size} values against {y.size}")
    ratio = check_ratio(ratio)
    alpha = check_alpha(alpha)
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


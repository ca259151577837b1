"""How sure a cross-validated score is: the mean of per-fold values with its corrected standard
error and interval, the binomial error of one figure, and the one-standard-error rule.

- :func:`mean_estimate`: the mean of per-fold values (``k`` folds times ``r`` repeats) with a
  standard error and a t-interval corrected for the overlap of the training sets;
  :func:`fold_standard_error` its standard error alone, from a run's nested per-fold values;
  :func:`clipped_interval` the interval of a score in [0, 1] (an accuracy, a ROC area) from its
  standard error, as every run, table and model card states it.
- :func:`binomial_standard_error`: the plain binomial uncertainty ``sqrt(p(1-p)/n)`` of an
  accuracy measured on ``n`` objects, the uncertainty a single reported figure carries.
- :func:`fold_values`: the per-(repeat, fold) accuracies of a run's predictions frame.
- :func:`one_standard_error_choice`: the one-standard-error rule for choosing the simplest
  candidate whose score is within one standard error of the best.

Why a correction: in k-fold cross-validation repeated r times, the ``n = k r`` fold scores are
not independent; every two training sets share most of their objects. The naive standard
error ``s / sqrt(n)`` then understates the real variability. Nadeau & Bengio (2003) replace the
variance factor ``1/n`` with ``1/n + n_test/n_train``, which is what Weka's corrected tester
uses (``PairedStatsCorrected``), with ``n - 1`` degrees of freedom. The paired tests built on
the same correction are in :mod:`.paired_tests`.

References
----------
.. [1] C. Nadeau and Y. Bengio, "Inference for the generalization error", Machine Learning
   52(3), 239-281, 2003.
.. [2] L. Breiman, J. Friedman, R. Olshen and C. Stone, "Classification and Regression
   Trees", Wadsworth, 1984; T. Hastie, R. Tibshirani and J. Friedman, "The Elements of
   Statistical Learning", 2nd ed., Section 7.10, 2009 (the one-standard-error rule).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

from cloudsig.learning.metrics._checks import (
    check_alpha,
    check_integer,
    check_ratio,
    finite_values,
)

if TYPE_CHECKING:
    import pandas as pd

__all__ = [
    "Estimate",
    "binomial_standard_error",
    "clipped_interval",
    "corrected_variance_factor",
    "fold_standard_error",
    "fold_values",
    "mean_estimate",
    "one_standard_error_choice",
    "test_train_ratio",
]

# The one-standard-error rule compares means with a threshold; equality up to rounding counts.
_RULE_RTOL = 1e-12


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
    k = check_integer(n_folds, "n_folds", 2)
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
    return 1.0 / check_integer(n, "n", 1) + check_ratio(ratio)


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
    x = finite_values(values, "values", 1)
    ratio = check_ratio(ratio)
    alpha = check_alpha(alpha)
    n = int(x.size)
    mean = float(np.mean(x))
    if n == 1:
        return Estimate(mean, math.nan, math.nan, math.nan, 1, alpha)
    se = math.sqrt(corrected_variance_factor(n, ratio) * float(np.var(x, ddof=1)))
    half = float(stats.t.ppf(1.0 - alpha / 2.0, n - 1)) * se
    return Estimate(mean, se, mean - half, mean + half, n, alpha)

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
    return math.sqrt(p * (1.0 - p) / check_integer(n, "n", 1))



def fold_standard_error(values: Sequence[float] | Sequence[Sequence[float]],
                        ratio: float) -> float | None:
    """The corrected standard error of the mean of per-fold values (:func:`mean_estimate`'s),
    from a run's values flat or nested by repeat (``[[fold, ...], ...]``); None with fewer than
    two values (a hold-out run has no spread of folds).

    The one helper behind every fold-based uncertainty the project reports: a run's accuracy
    and ROC area, Table 5.1's ROC column and the nested selection's candidates.
    """
    flat = [v for rep in values for v in (rep if isinstance(rep, Sequence) else [rep])]
    if len(flat) < 2:
        return None
    return float(mean_estimate(flat, ratio).standard_error)


def clipped_interval(center: float, standard_error: float, n: int | None,
                     alpha: float = 0.05) -> tuple[float, float]:
    """The ``1 - alpha`` interval of a score in [0, 1] from its standard error, clipped to [0, 1].

    With ``n`` per-fold values (cross-validation): ``center -/+ t_{1-alpha/2, n-1} SE`` (the
    interval of :func:`mean_estimate`, centred on the run's own score); NaN bounds with fewer
    than two values. With ``n`` None (one hold-out split, a binomial SE): the normal interval
    ``center -/+ z_{1-alpha/2} SE``.
    """
    if n is None:
        half = float(stats.norm.ppf(1 - alpha / 2)) * standard_error
    elif n > 1:
        half = float(stats.t.ppf(1 - alpha / 2, n - 1)) * standard_error
    else:
        return math.nan, math.nan
    if not math.isfinite(half):
        return math.nan, math.nan
    return max(0.0, center - half), min(1.0, center + half)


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
    m = finite_values(means, "means", 1)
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
            i = check_integer(index, "order index", 0)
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

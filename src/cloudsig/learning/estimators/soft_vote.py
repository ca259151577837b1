"""A soft vote of several fitted models (beyond the dissertation; the recognizer's finalists).

The recognizer's choice ends with a few finalists that are often within a standard error of
each other and err on different objects. Their soft vote averages their class probabilities,
each first put on a common scale by temperature scaling (``p ** (1/T)`` renormalized; Guo et
al. 2017): a boosted tree's probabilities are a softmax of votes and far sharper than a
forest's, and averaged raw the sharpest member would decide alone.

- :class:`SoftVote` is the estimator: each member on its own columns of one joined matrix,
  each with its temperature.
- :func:`cross_fitted_vote` scores the vote from the members' out-of-fold probabilities on the
  same folds, without a fit: for each fold, each member's temperature is fitted on the *other*
  folds' rows, so that no row's label calibrates its own prediction.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from sklearn.base import BaseEstimator, ClassifierMixin, clone
from sklearn.utils.validation import check_is_fitted

from cloudsig.learning.estimators.temperature import fit_temperature, temperature_scaled

__all__ = ["SoftVote", "cross_fitted_vote"]


def cross_fitted_vote(
    probabilities: Sequence[NDArray[np.float64]], truth: NDArray[np.intp],
    folds: Sequence[tuple[NDArray[np.intp], NDArray[np.intp]]],
) -> tuple[list[float], NDArray[np.float64], list[float]]:
    """The soft vote's fold accuracies from its members' out-of-fold probabilities.

    ``probabilities[m]`` holds member ``m``'s probabilities of every row (each row predicted by
    the fold model that did not see it), columns the class indices of ``truth``; ``folds`` are
    the ``(train, test)`` positions those predictions came from. For each fold the members'
    temperatures are fitted on its train rows' out-of-fold probabilities and applied to its
    test rows. Returns the fold accuracies, the vote's out-of-fold probabilities and each
    member's temperature fitted on every row (the fitted vote's).
    """
    truth = np.asarray(truth, dtype=np.intp)
    vote = np.zeros_like(np.asarray(probabilities[0], dtype=np.float64))
    accuracies = []
    for train, test in folds:
        for member in probabilities:
            vote[test] += temperature_scaled(member[test], fit_temperature(member[train], truth[train]))
        vote[test] /= len(probabilities)
        accuracies.append(float(np.mean(vote[test].argmax(axis=1) == truth[test])))
    temperatures = [fit_temperature(member, truth) for member in probabilities]
    return accuracies, vote, temperatures


class SoftVote(ClassifierMixin, BaseEstimator):
    """The mean of several models' temperature-scaled class probabilities (module doc).

    Parameters
    ----------
    members : sequence of estimators
        The models (unfitted; each is cloned and fitted on its columns).
    columns : sequence of sequences of int
        Each member's columns of the joined matrix ``X``.
    temperatures : sequence of float
        Each member's temperature (:func:`cross_fitted_vote` fits them on out-of-fold
        probabilities of the training rows).

    Attributes
    ----------
    estimators_ : list
        The fitted members.
    classes_ : ndarray
        Class labels, sorted.
    """

    def __init__(self, members: Sequence[Any] = (), columns: Sequence[Sequence[int]] = (),
                 temperatures: Sequence[float] = ()) -> None:
        self.members = members
        self.columns = columns
        self.temperatures = temperatures

    def fit(self, X: Any, y: Any) -> SoftVote:
        """Fit every member on its columns of ``X``."""
        if not self.members or not (len(self.members) == len(self.columns) == len(self.temperatures)):
            raise ValueError("a soft vote needs one column list and one temperature per member")
        X = np.asarray(X, dtype=np.float64)
        self.classes_ = np.unique(np.asarray(y))
        self.estimators_ = [clone(member).fit(X[:, list(cols)], y) for member, cols in zip(self.members, self.columns)]
        return self

    def predict_proba(self, X: Any) -> NDArray[np.float64]:
        """The members' scaled probabilities, averaged (columns in ``classes_`` order)."""
        check_is_fitted(self, "estimators_")
        X = np.asarray(X, dtype=np.float64)
        total = np.zeros((X.shape[0], len(self.classes_)))
        for estimator, cols, temperature in zip(self.estimators_, self.columns, self.temperatures):
            proba = np.zeros_like(total)
            proba[:, np.searchsorted(self.classes_, estimator.classes_)] = estimator.predict_proba(X[:, list(cols)])
            total += temperature_scaled(proba, float(temperature))
        return total / len(self.estimators_)

    def predict(self, X: Any) -> NDArray:
        """The most probable class (the first on ties)."""
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]

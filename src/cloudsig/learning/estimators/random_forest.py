"""Weka 3.6's RandomForest in numpy (Section 5.2.1, "Random Forest"): Bagging of RandomTrees.

The dissertation's forest is Weka's ``RandomForest -I 10``: ten :class:`RandomTree` s, each on a
bootstrap sample, each drawing K = int(log2 M) + 1 random attributes per node; the forest's
class distribution is the sum of its trees', normalized (:mod:`.random_tree` has the tree and
how it follows Weka).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.validation import check_is_fitted, validate_data

from cloudsig.learning.estimators.contingency import WEKA_SMALL
from cloudsig.learning.estimators.random_tree import RandomTree
from cloudsig.learning.estimators.tree_inputs import (
    column_ranks,
    instance_weights,
    nominal_sizes,
    weka_k_value,
)

__all__ = ["WekaRandomForest"]


class WekaRandomForest(ClassifierMixin, BaseEstimator):
    """Weka 3.6's ``RandomForest -I n_estimators -K 0`` (Section 5.2.1; see the module doc).

    Parameters
    ----------
    n_estimators : int
        Number of trees (``-I``; the dissertation's 10).
    max_features : int or "log2+1"
        Attributes drawn per node before stopping at the first with gain (Weka's K);
        ``"log2+1"`` or an int below 1 is Weka's ``int(log2 M) + 1``.
    min_num, max_depth, nominal_features, nominal_values
        As :class:`RandomTree`; ``nominal_values`` defaults to what the whole training set shows.
    random_state : int, numpy Generator or None
        Seed of the bootstrap samples and of each tree's seed.
    warm_start : bool
        Whether a ``fit`` on the same data keeps the trees already grown and adds the rest
        (their bootstrap draws are replayed, so the grown forest is the one a fresh fit of
        ``n_estimators`` trees gives; an int seed is needed for that).

    Attributes
    ----------
    estimators_ : list of RandomTree
        The trees, each over all of ``classes_``.
    classes_ : ndarray
        Class labels, sorted.
    k_ : int
        Attributes per node used.
    """

    def __init__(
        self,
        n_estimators: int = 10,
        max_features: Any = "log2+1",
        min_num: float = 1.0,
        max_depth: int = 0,
        nominal_features: Sequence[int] | None = None,
        nominal_values: Sequence[int] | None = None,
        random_state: Any = None,
        warm_start: bool = False,
    ) -> None:
        self.warm_start = warm_start
        self.n_estimators = n_estimators
        self.max_features = max_features
        self.min_num = min_num
        self.max_depth = max_depth
        self.nominal_features = nominal_features
        self.nominal_values = nominal_values
        self.random_state = random_state

    def __sklearn_tags__(self):  # noqa: D105
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags

    def _k(self, n_attr: int) -> int:
        rule = self.max_features
        if rule is None or rule == "log2+1":
            return weka_k_value(n_attr)
        if isinstance(rule, (int, np.integer)) and not isinstance(rule, bool):
            return min(int(rule), n_attr) if rule >= 1 else weka_k_value(n_attr)
        raise ValueError("max_features must be 'log2+1' or an int")

    def fit(self, X: Any, y: Any, sample_weight: Any = None) -> WekaRandomForest:
        """Bag ``n_estimators`` RandomTrees on bootstrap samples drawn by weight (Weka's Bagging)."""
        X, y = validate_data(self, X, y, ensure_all_finite="allow-nan", dtype=np.float64)
        if int(self.n_estimators) < 1:
            raise ValueError("n_estimators must be >= 1")
        self.classes_, y_idx = np.unique(y, return_inverse=True)
        y_idx = y_idx.astype(np.intp)
        n, n_attr = X.shape
        w = instance_weights(sample_weight, n)
        p = w / w.sum()
        self.k_ = self._k(n_attr)
        nominal = nominal_sizes(X, self.nominal_features, self.nominal_values)
        rng = np.random.default_rng(self.random_state)
        ranks = column_ranks(X) if not np.isnan(X).any() else None  # once for all the trees
        trees = self._trees_to_keep(n)
        for number in range(int(self.n_estimators)):
            counts = rng.multinomial(n, p)  # n draws with replacement, by weight; each weighs 1
            seed = int(rng.integers(0, 2**31 - 1))
            if number < len(trees):  # grown before (warm_start): its draws only advance the stream
                continue
            bag = np.flatnonzero(counts)
            tree = RandomTree(k_value=self.k_, min_num=self.min_num, max_depth=self.max_depth,
                              nominal_features=self.nominal_features,
                              nominal_values=[nominal[int(j)] for j in self.nominal_features]
                              if self.nominal_features else None, random_state=seed)
            tree.classes_ = self.classes_
            tree.n_features_in_ = n_attr
            tree._grow(X[bag], y_idx[bag], counts[bag].astype(np.float64), len(self.classes_),
                       nominal, np.random.default_rng(seed), None if ranks is None else ranks[bag])
            trees.append(tree)
        self.estimators_ = trees
        self.n_classes_ = len(self.classes_)
        return self

    def _trees_to_keep(self, n_rows: int) -> list[RandomTree]:
        """The trees a warm start keeps: those already grown on ``n_rows`` rows, or none."""
        if not self.warm_start:
            return []
        if isinstance(self.random_state, bool) or not isinstance(self.random_state, (int, np.integer)):
            raise ValueError("warm_start needs an int random_state (the grown trees' draws are replayed)")
        grown = getattr(self, "estimators_", None)
        if not grown or getattr(self, "_n_rows_", None) != n_rows:
            self._n_rows_ = n_rows
            return []
        if int(self.n_estimators) < len(grown):
            raise ValueError("warm_start: n_estimators must not be below the trees already grown")
        return list(grown)

    def predict_proba(self, X: Any) -> NDArray[np.float64]:
        """Sum of the trees' distributions, normalized (Weka's Bagging)."""
        check_is_fitted(self, "estimators_")
        X = validate_data(self, X, reset=False, ensure_all_finite="allow-nan", dtype=np.float64)
        sums = np.zeros((X.shape[0], len(self.classes_)))
        for tree in self.estimators_:
            sums += tree._proba_encoded(X)
        s = sums.sum(axis=1, keepdims=True)
        return np.divide(sums, s, out=sums.copy(), where=np.abs(s) >= WEKA_SMALL)

    def predict(self, X: Any) -> NDArray:
        """Most probable class (the first on ties, as Weka's ``maxIndex``)."""
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]

"""Weka's stratified cross-validation folds, drawn with Java's generator (Sections 5.2, 5.2.2).

Weka draws its cross-validation permutation with ``java.util.Random``:
:func:`java_random_ints` reproduces that generator exactly, :func:`weka_cv_fold_ids` Weka's
randomize-stratify-deal procedure, and :class:`WekaStratifiedKFold` wraps it as a scikit-learn
splitter: the ``-X 10`` cross-validation inside Stacking's estimator, and the evaluation's
folds (:func:`cloudsig.learning.model_selection.folds.make_folds`).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from sklearn.model_selection import BaseCrossValidator

__all__ = ["WekaStratifiedKFold", "java_random_ints", "weka_cv_fold_ids"]


_JAVA_MULT = 0x5DEECE66D
_JAVA_MASK = (1 << 48) - 1


def java_random_ints(seed: int, bounds: Sequence[int]) -> list[int]:
    """``java.util.Random(seed).nextInt(b)`` for each bound ``b`` in turn (exact LCG).

    Weka draws its cross-validation permutation with ``java.util.Random``; reproducing the
    generator makes :func:`weka_cv_fold_ids` give Weka's own folds for the same instance order.
    """
    state = (int(seed) ^ _JAVA_MULT) & _JAVA_MASK
    out: list[int] = []
    for bound in bounds:
        bound = int(bound)
        if bound <= 0:
            raise ValueError("bound must be positive")
        if bound & (bound - 1) == 0:  # power of two
            state = (state * _JAVA_MULT + 0xB) & _JAVA_MASK
            bits = state >> 17
            out.append((bound * bits) >> 31)
            continue
        while True:
            state = (state * _JAVA_MULT + 0xB) & _JAVA_MASK
            bits = state >> 17
            val = bits % bound
            # Java: while (bits - val + (bound - 1) < 0) with 32-bit overflow
            if bits - val + (bound - 1) < (1 << 31):
                break
        out.append(val)
    return out


def weka_cv_fold_ids(y: Sequence[Any], n_folds: int, seed: int) -> NDArray[np.int64]:
    """Fold index of every instance in Weka's stratified cross-validation (Section 5.2).

    Follows ``Evaluation.crossValidateModel``: ``data.randomize(new Random(seed))``, then
    ``data.stratify(n_folds)`` (group instances by class, deal them round-robin) and
    ``testCV(n_folds, f)`` (contiguous blocks). Unlike scikit-learn's ``StratifiedKFold`` it
    works when a class has fewer members than folds (such a class is absent from some test
    folds), as in the dissertation's 10-fold CV of 50 classes with about 6 objects each.

    Returns
    -------
    ndarray of int, shape (n,)
        ``fold[i]`` in ``0..n_folds-1`` for instance ``i`` (instances in their given order).
    """
    labels = list(y)
    n = len(labels)
    if n_folds < 2:
        raise ValueError("n_folds must be at least 2")
    if n < n_folds:
        raise ValueError(f"cannot make {n_folds} folds from {n} instances")
    order = list(range(n))
    # randomize: for j = n-1 .. 1: swap(j, nextInt(j + 1))
    draws = java_random_ints(seed, [j + 1 for j in range(n - 1, 0, -1)])
    for j, r in zip(range(n - 1, 0, -1), draws):
        order[j], order[r] = order[r], order[j]
    # stratify: bring instances of the class of instance(index-1) forward, by swaps
    index = 1
    while index < n:
        c1 = labels[order[index - 1]]
        for j in range(index, n):
            if labels[order[j]] == c1:
                order[index], order[j] = order[j], order[index]
                index += 1
        index += 1
    # stratStep: positions start, start+k, ... for start = 0..k-1
    dealt = [order[p] for start in range(n_folds) for p in range(start, n, n_folds)]
    fold = np.empty(n, dtype=np.int64)
    base, extra = divmod(n, n_folds)
    pos = 0
    for f in range(n_folds):
        size = base + (1 if f < extra else 0)
        for inst in dealt[pos : pos + size]:
            fold[inst] = f
        pos += size
    return fold


class WekaStratifiedKFold(BaseCrossValidator):
    """Cross-validation splitter giving Weka's stratified folds (see :func:`weka_cv_fold_ids`).

    Used as Stacking's internal ``-X 10`` cross-validation (Section 5.2.2) and by
    :func:`make_folds`.
    """

    def __init__(self, n_splits: int = 10, random_state: int = 1) -> None:
        self.n_splits = n_splits
        self.random_state = random_state

    def get_n_splits(self, X: Any = None, y: Any = None, groups: Any = None) -> int:
        """Number of folds."""
        return int(self.n_splits)

    def split(
        self, X: Any, y: Any = None, groups: Any = None
    ) -> Iterator[tuple[NDArray[np.int64], NDArray[np.int64]]]:
        """Yield ``(train_idx, test_idx)`` for each fold, indices sorted."""
        if y is None:
            raise ValueError("WekaStratifiedKFold needs y")
        y_arr = np.asarray(y)
        n_splits = min(int(self.n_splits), len(y_arr))
        fold = weka_cv_fold_ids(y_arr.tolist(), n_splits, int(self.random_state))
        for f in range(n_splits):
            yield np.flatnonzero(fold != f), np.flatnonzero(fold == f)

    def _iter_test_indices(self, X: Any = None, y: Any = None, groups: Any = None) -> Iterator:
        for _, test in self.split(X, y, groups):
            yield test

    def __repr__(self) -> str:
        return f"WekaStratifiedKFold(n_splits={self.n_splits}, random_state={self.random_state})"

"""The evaluation's cross-validation folds, the same for every model (Section 5.2): ``make_folds``.

Weka's own stratified folds (Java's generator, randomize-stratify-deal) are in
:mod:`cloudsig.learning.estimators.weka_folds`, where Stacking's ``-X`` cross-validation uses
them too; :func:`make_folds` deals them, or scikit-learn's, for the whole study.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from sklearn.model_selection import StratifiedKFold

from cloudsig.learning.estimators.weka_folds import weka_cv_fold_ids

__all__ = ["Folds", "make_folds"]

Folds = list[list[tuple[NDArray[np.int64], NDArray[np.int64]]]]


# --------------------------------------------------------------------------------------
# folds
# --------------------------------------------------------------------------------------
def make_folds(
    y: Sequence[Any],
    n_folds: int = 10,
    repeats: int = 1,
    seed: int = 1,
    stratification: str = "weka",
    min_class_policy: str = "error",
) -> Folds:
    """Stratified cross-validation folds, the same for every model (Section 5.2).

    A function of ``y`` and ``seed`` only. Repeat ``r`` uses seed ``seed + r`` (as Weka's
    Experimenter uses the run number).

    Parameters
    ----------
    y : sequence
        Class labels, in the matrix's row order.
    n_folds, repeats, seed : int
        Number of folds, of repetitions, and the seed.
    stratification : {"weka", "sklearn"}
        ``"weka"`` (default): Weka's own randomize-stratify-deal procedure with Java's
        generator (:func:`weka_cv_fold_ids`); works when a class has
        fewer members than folds (it is then absent from some test folds) and gives Weka's
        folds for the same row order and seed. ``"sklearn"``: ``StratifiedKFold(shuffle=True,
        random_state=seed + r)``, which needs every class to have ``n_folds`` members.
    min_class_policy : {"error", "reduce"}
        For ``"sklearn"`` only, when the smallest class has fewer than ``n_folds`` members:
        raise, or reduce the folds to that count.

    Returns
    -------
    list of list of (train_idx, test_idx)
        ``folds[r][f]``; index arrays sorted.

    Raises
    ------
    ValueError
        A class is too small for the folds (naming it and its count), or bad arguments.
    """
    y_arr = np.asarray(list(y)).astype(str)
    n = len(y_arr)
    if int(n_folds) < 2 or int(repeats) < 1:
        raise ValueError("n_folds must be >= 2 and repeats >= 1")
    if n < n_folds:
        raise ValueError(f"cannot make {n_folds} folds from {n} objects")
    out: Folds = []
    if stratification == "weka":
        for r in range(int(repeats)):
            fold = weka_cv_fold_ids(y_arr.tolist(), int(n_folds), int(seed) + r)
            out.append(
                [(np.flatnonzero(fold != f), np.flatnonzero(fold == f)) for f in range(n_folds)]
            )
        return out
    if stratification != "sklearn":
        raise ValueError("stratification must be 'weka' or 'sklearn'")
    classes, counts = np.unique(y_arr, return_counts=True)
    k = int(n_folds)
    if counts.min() < k:
        smallest = str(classes[int(np.argmin(counts))])
        if min_class_policy == "error":
            raise ValueError(
                f"class '{smallest}' has only {int(counts.min())} objects, fewer than the "
                f"{k} folds; use stratification='weka' or min_class_policy='reduce'"
            )
        if min_class_policy != "reduce":
            raise ValueError("min_class_policy must be 'error' or 'reduce'")
        k = int(counts.min())
        if k < 2:
            raise ValueError(f"class '{smallest}' has a single object: no stratified folds")
    for r in range(int(repeats)):
        skf = StratifiedKFold(n_splits=k, shuffle=True, random_state=int(seed) + r)
        out.append([(np.sort(tr), np.sort(te)) for tr, te in skf.split(np.zeros(n), y_arr)])
    return out

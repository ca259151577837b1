"""Weka's evaluation measures (Section 5.2): ROC areas, per-class precision/recall/F1, J48 size.

Weka's "Weighted Avg. ROC Area" (Figures 5.2, 5.7, 5.9) and per-class "ROC Area",
precision, recall and F-measure from a confusion matrix, and the J48 #Leaves / #Nodes of
Table 5.1; :func:`cloudsig.learning.model_selection.evaluation.run_model` reports them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.stats import rankdata
from sklearn.tree import DecisionTreeClassifier

from cloudsig.learning.estimators.j48 import j48_collapsed_structure

__all__ = ["j48_tree_size", "per_class_roc_auc", "weighted_roc_auc"]


# --------------------------------------------------------------------------------------
# ROC area
# --------------------------------------------------------------------------------------
def _auc_one_vs_rest(positive: NDArray[np.bool_], score: NDArray[np.floating]) -> float:
    """Area under the ROC curve by the Mann-Whitney statistic (ties count one half)."""
    n_pos = int(positive.sum())
    n_neg = positive.size - n_pos
    ranks = rankdata(score, method="average")
    return float((ranks[positive].sum() - n_pos * (n_pos + 1) / 2.0) / (n_pos * n_neg))


def per_class_roc_auc(
    y_true: Sequence[Any], proba: NDArray[np.floating], classes: Sequence[Any]
) -> dict[str, float]:
    """One-vs-rest ROC area of each class present in ``y_true`` (Weka's per-class "ROC Area").

    ``proba[:, j]`` is the score of ``classes[j]``. Classes absent from ``y_true`` (or a class
    that is all of ``y_true``) have no ROC area and are left out.
    """
    y = np.asarray(list(y_true)).astype(str)
    p = np.asarray(proba, dtype=np.float64)
    if p.shape != (len(y), len(classes)):
        raise ValueError(f"proba has shape {p.shape}, expected {(len(y), len(classes))}")
    out: dict[str, float] = {}
    for j, c in enumerate(classes):
        pos = y == str(c)
        if 0 < pos.sum() < len(y):
            out[str(c)] = _auc_one_vs_rest(pos, p[:, j])
    return out


def weighted_roc_auc(
    y_true: Sequence[Any], proba: NDArray[np.floating], classes: Sequence[Any]
) -> float:
    """Weka's "Weighted Avg. ROC Area" (Sections 5.2.1 and 5.2.2, "Evaluation").

    Per class, the one-vs-rest area under the ROC curve of the pooled out-of-fold scores
    (Mann-Whitney: ties count half), averaged with the true class counts as weights; classes
    absent from ``y_true`` are skipped. Equals ``roc_auc_score(y, proba, multi_class="ovr",
    average="weighted")``.
    """
    per = per_class_roc_auc(y_true, proba, classes)
    if not per:
        return float("nan")
    y = np.asarray(list(y_true)).astype(str)
    weights = np.array([(y == c).sum() for c in per], dtype=np.float64)
    return float(np.dot(weights, list(per.values())) / weights.sum())


# --------------------------------------------------------------------------------------
# J48 tree size
# --------------------------------------------------------------------------------------
def j48_tree_size(tree: DecisionTreeClassifier) -> tuple[int, int]:
    """Number of leaves and of nodes of a fitted tree after J48's collapse (Table 5.1).

    Applies Weka's collapse rule (a subtree whose training errors are not fewer than its
    root's own errors becomes a leaf) without changing the tree; on a
    :class:`~cloudsig.learning.estimators.j48.J48Tree` (already collapsed) it is the tree's own size.
    Splits are binary, so ``n_nodes = 2 * n_leaves - 1``.
    """
    if not hasattr(tree, "tree_"):
        raise TypeError("j48_tree_size needs a fitted scikit-learn decision tree")
    kept, leaves = j48_collapsed_structure(tree.tree_)
    return len(leaves), len(kept)



def _per_class(cm: NDArray[np.int64], classes: NDArray) -> dict[str, dict[str, float]]:
    tp = np.diag(cm).astype(np.float64)
    pred_tot = cm.sum(axis=0).astype(np.float64)
    true_tot = cm.sum(axis=1).astype(np.float64)
    prec = np.divide(tp, pred_tot, out=np.zeros_like(tp), where=pred_tot > 0)
    rec = np.divide(tp, true_tot, out=np.zeros_like(tp), where=true_tot > 0)
    f1 = np.divide(2 * prec * rec, prec + rec, out=np.zeros_like(tp), where=(prec + rec) > 0)
    return {
        str(c): {
            "precision": float(prec[i]),
            "recall": float(rec[i]),
            "f1": float(f1[i]),
            "support": int(true_tot[i]),
        }
        for i, c in enumerate(classes)
    }

"""The training inputs of Weka's RandomTree and RandomForest, checked and prepared once
(Section 5.2.1): instance weights, the nominal columns' sizes, each column's rank order, and
Weka's number of attributes per node. :mod:`.random_tree` and :mod:`.random_forest` both use
them, the forest once for all its trees.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["column_ranks", "instance_weights", "nominal_sizes", "weka_k_value"]


def weka_k_value(n_attributes: int) -> int:
    """Weka's attributes per node when ``-K`` is below 1: ``int(log2(M)) + 1`` (5.2.1)."""
    return int(math.log2(max(int(n_attributes), 1))) + 1


def column_ranks(X: NDArray[np.float64]) -> NDArray[np.intp]:
    """Each value's position in its column's sorted order (ties in any order): what the
    level-by-level split search sorts the rows of many nodes by at once."""
    order = np.argsort(X, axis=0)
    ranks = np.empty(X.shape, dtype=np.intp)
    np.put_along_axis(ranks, order, np.arange(X.shape[0])[:, None], axis=0)
    return ranks


def instance_weights(sample_weight: Any, n: int) -> NDArray[np.float64]:
    """The instances' weights (Weka's instance weights): all 1 when ``sample_weight`` is None.

    Raises
    ------
    ValueError
        Unless there is one finite, non-negative weight per instance and not all are 0.
    """
    if sample_weight is None:
        return np.ones(n, dtype=np.float64)
    w = np.asarray(sample_weight, dtype=np.float64)
    if w.shape != (n,) or np.any(w < 0) or not np.all(np.isfinite(w)) or w.sum() <= 0:
        raise ValueError("sample_weight must be finite, non-negative, one per sample, not all 0")
    return w


def nominal_sizes(
    X: NDArray[np.float64], features: Sequence[int] | None, values: Sequence[int] | None
) -> dict[int, int]:
    """Column -> number of values of the nominal columns (codes 0, 1, ... in ``X``; Weka's
    header). ``values`` gives the counts; by default one more than the largest code seen.

    Raises
    ------
    ValueError
        If ``values`` does not give one count per column or a column holds other codes.
    """
    if not features:
        return {}
    cols = [int(j) for j in features]
    if values is not None:
        if len(values) != len(cols):
            raise ValueError("nominal_values needs one count per nominal feature")
        sizes = [int(v) for v in values]
    else:
        sizes = []
        for j in cols:
            known = X[:, j][~np.isnan(X[:, j])]
            sizes.append(int(known.max()) + 1 if len(known) else 1)
    for j, size in zip(cols, sizes):
        known = X[:, j][~np.isnan(X[:, j])]
        if len(known) and (np.any(known < 0) or np.any(known >= size) or np.any(known != np.round(known))):
            raise ValueError(f"nominal feature {j} must hold codes 0..{size - 1}")
    return dict(zip(cols, sizes))

"""Information-gain ranking of attributes, as Weka's InfoGainAttributeEval (Section 5.3.1).

Section 5.3.1 ranks the attributes "using a ranking algorithm on information gain of each
attribute". In Weka that is ``InfoGainAttributeEval`` with the ``Ranker`` search:

- numeric attributes are first discretized with ``weka.filters.supervised.attribute.Discretize``
  - Fayyad & Irani's recursive minimum-description-length (MDL) discretization, with the
  "better encoding" that InfoGainAttributeEval switches on (the number of candidate cut points
  counted is the number of distinct-value boundaries in the subset);
- nominal attributes are used as they are;
- the merit is ``H(class) - H(class | attribute)`` in bits, with the counts of instances whose
  attribute value is missing distributed over the values in proportion to their frequency
  (Weka's default "missing merge").

An attribute for which MDL accepts no cut point has a single interval and gain 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from cloudsig.learning.analyses.impact import GROUP_ORDER, attribute_descriptor, attribute_group
from cloudsig.learning.estimators.contingency import LN2, xlogx

__all__ = [
    "entropy_bits",
    "group_info_gain",
    "info_gain",
    "info_gain_ranking",
    "mdl_cut_points",
]

def entropy_bits(counts: NDArray[np.floating]) -> NDArray[np.float64] | float:
    """Entropy in bits of class-count vectors along the last axis.

    Weka's ``ContingencyTables.entropy``: ``(N log N - sum c log c) / (N ln 2)``; 0 when N = 0.
    The sums are numpy's (pairwise), not Weka's in-order loops of
    :mod:`cloudsig.learning.estimators.contingency`: with the study's 50 classes the two differ
    in the last bits, and the stored rankings were made with these.
    """
    c = np.asarray(counts, dtype=np.float64)
    tot = c.sum(axis=-1)
    num = xlogx(tot) - xlogx(c).sum(axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        ent = np.where(tot > 0, num / (np.where(tot > 0, tot, 1.0) * LN2), 0.0)
    return float(ent) if ent.ndim == 0 else ent


def _conditional_entropy(table: NDArray[np.float64]) -> float:
    """``entropyConditionedOnRows``: class entropy given the row (attribute value), bits."""
    total = table.sum()
    if total <= 0:
        return 0.0
    val = xlogx(table).sum() - xlogx(table.sum(axis=1)).sum()
    return float(-val / (total * LN2))


def _fayyad_irani_accept(
    prior: NDArray[np.float64], left: NDArray[np.float64], right: NDArray[np.float64],
    n_cut_points: int,
) -> bool:
    """Fayyad & Irani's MDL stopping criterion (Weka ``Discretize.FayyadAndIranisMDL``)."""
    n = prior.sum()
    prior_ent = entropy_bits(prior)
    ent_l, ent_r = entropy_bits(left), entropy_bits(right)
    n_l, n_r = left.sum(), right.sum()
    cond = (n_l * ent_l + n_r * ent_r) / n
    gain = prior_ent - cond
    k = int((prior > 0).sum())
    k_l = int((left > 0).sum())
    k_r = int((right > 0).sum())
    delta = math.log2(3**k - 2) - (k * prior_ent - k_r * ent_r - k_l * ent_l)
    return bool(gain > (math.log2(n_cut_points) + delta) / n)


def mdl_cut_points(values: Sequence[float], y: Sequence[Any]) -> NDArray[np.float64]:
    """Cut points of Fayyad & Irani's supervised MDL discretization of one numeric attribute.

    Weka's ``Discretize`` (``-R first-last``, MDL, better encoding): sort the non-missing
    values; in a subset, among the boundaries between distinct values pick the cut (midpoint)
    minimizing the class entropy of the two halves (the first such on ties); accept it if the
    MDL criterion holds and recurse into both halves. The class entropy of every candidate cut
    is computed at once from cumulative class counts.

    Returns
    -------
    ndarray
        Sorted cut points (empty: the attribute stays one interval).
    """
    v = np.asarray(values, dtype=np.float64)
    y_arr = np.asarray(list(y)).astype(str)
    ok = ~np.isnan(v)
    v, y_arr = v[ok], y_arr[ok]
    if len(v) < 2:
        return np.empty(0)
    order = np.argsort(v, kind="stable")
    v = v[order]
    _, y_idx = np.unique(y_arr[order], return_inverse=True)
    n_classes = int(y_idx.max()) + 1
    onehot = np.zeros((len(v), n_classes), dtype=np.float64)
    onehot[np.arange(len(v)), y_idx] = 1.0
    cum = np.vstack([np.zeros((1, n_classes)), np.cumsum(onehot, axis=0)])  # cum[i] = first i
    boundary = v[:-1] < v[1:]  # boundary after position i

    cuts: list[float] = []

    def recurse(first: int, last: int) -> None:  # subset [first, last)
        if last - first < 2:
            return
        total = cum[last] - cum[first]
        cand = first + np.flatnonzero(boundary[first : last - 1])
        if cand.size == 0:
            return
        left = cum[cand + 1] - cum[first]
        right = total[None, :] - left
        n_l = left.sum(axis=1)
        n_r = right.sum(axis=1)
        cond = (n_l * entropy_bits(left) + n_r * entropy_bits(right)) / (last - first)
        prior_ent = entropy_bits(total)
        best = int(np.argmin(cond))
        if not cond[best] < prior_ent:  # Weka: only strictly lower entropies are taken
            return
        if prior_ent - cond[best] <= 0:
            return
        if not _fayyad_irani_accept(total, left[best], right[best], int(cand.size)):
            return
        i = int(cand[best])
        recurse(first, i + 1)
        cuts.append(float((v[i] + v[i + 1]) / 2.0))
        recurse(i + 1, last)

    recurse(0, len(v))
    return np.asarray(sorted(cuts), dtype=np.float64)


def _gain_from_codes(codes: NDArray[np.int64], n_values: int, y_idx: NDArray[np.intp],
                     n_classes: int) -> float:
    """Info gain of a coded attribute (``-1`` = missing), Weka's missing-merge counting."""
    table = np.zeros((n_values + 1, n_classes), dtype=np.float64)
    rows = np.where(codes < 0, n_values, codes)
    np.add.at(table, (rows, y_idx), 1.0)
    known, missing = table[:n_values], table[n_values]
    s = known.sum()
    if s > 0 and missing.sum() > 0:
        known = known + np.outer(known.sum(axis=1) / s, missing)
    class_ent = entropy_bits(known.sum(axis=0))
    return float(class_ent - _conditional_entropy(known))


def info_gain(values: Sequence[Any], y: Sequence[Any], nominal: bool | None = None) -> float:
    """Information gain (bits) of the class given one attribute (Weka InfoGainAttributeEval).

    Numeric attributes are MDL-discretized (:func:`mdl_cut_points`) first; nominal ones (strings,
    or ``nominal=True``) are used as they are. Missing values (NaN/None) are merged as Weka does.
    """
    series = pd.Series(list(values))
    y_arr = np.asarray(list(y)).astype(str)
    if len(series) != len(y_arr):
        raise ValueError("values and y differ in length")
    _, y_idx = np.unique(y_arr, return_inverse=True)
    n_classes = int(y_idx.max()) + 1 if len(y_idx) else 0
    if n_classes == 0:
        return 0.0
    if nominal is None:
        nominal = not pd.api.types.is_numeric_dtype(series)
    if nominal:
        miss = series.isna().to_numpy()
        cats = sorted({str(x) for x in series[~miss]})
        index = {c: i for i, c in enumerate(cats)}
        codes = np.array([-1 if m else index[str(x)] for x, m in zip(series, miss)], dtype=np.int64)
        return _gain_from_codes(codes, len(cats), y_idx, n_classes)
    v = pd.to_numeric(series, errors="raise").to_numpy(dtype=np.float64, na_value=np.nan)
    cuts = mdl_cut_points(v, y_arr)
    codes = np.where(np.isnan(v), -1, np.searchsorted(cuts, v, side="left")).astype(np.int64)
    return _gain_from_codes(codes, len(cuts) + 1, y_idx, n_classes)


def info_gain_ranking(X: pd.DataFrame, y: Sequence[Any]) -> pd.DataFrame:
    """Rank attributes by information gain (Section 5.3.1; Weka InfoGainAttributeEval + Ranker).

    Parameters
    ----------
    X : DataFrame
        Attribute columns (``size_class`` as its string values: nominal; the rest numeric).
    y : sequence
        Class labels.

    Returns
    -------
    DataFrame
        ``attribute``, ``info_gain`` (bits), ``descriptor``, ``group`` and ``rank`` (1 = most
        informative), sorted by decreasing gain (ties keep the column order).
    """
    rows = []
    for col in X.columns:
        nominal = str(col) in ("size_class",) or not pd.api.types.is_numeric_dtype(X[col])
        rows.append(
            {
                "attribute": str(col),
                "info_gain": info_gain(X[col].tolist(), y, nominal=nominal),
                "descriptor": attribute_descriptor(str(col)),
                "group": attribute_group(str(col)),
            }
        )
    out = pd.DataFrame(rows, columns=["attribute", "info_gain", "descriptor", "group"])
    out = out.sort_values("info_gain", ascending=False, kind="stable").reset_index(drop=True)
    out["rank"] = np.arange(1, len(out) + 1)
    return out


def group_info_gain(ranking: pd.DataFrame, by: str = "group") -> pd.DataFrame:
    """Summarize an information-gain ranking per attribute group (or per ``descriptor``).

    Returns a DataFrame with ``by``, ``max``, ``mean``, ``sum``, ``n_attributes`` and
    ``best_rank`` (rank of the group's best attribute), sorted by decreasing ``max``.
    """
    if by not in ("group", "descriptor"):
        raise ValueError("by must be 'group' or 'descriptor'")
    g = ranking.groupby(by, sort=False)
    out = pd.DataFrame(
        {
            "max": g["info_gain"].max(),
            "mean": g["info_gain"].mean(),
            "sum": g["info_gain"].sum(),
            "n_attributes": g["info_gain"].size(),
            "best_rank": g["rank"].min(),
        }
    ).reset_index()
    if by == "group":
        out["_o"] = out["group"].map({k: i for i, k in enumerate(GROUP_ORDER)})
        out = out.sort_values(["max", "_o"], ascending=[False, True], kind="stable")
        out = out.drop(columns="_o")
    else:
        out = out.sort_values(["max", "best_rank"], ascending=[False, True], kind="stable")
    return out.reset_index(drop=True)

"""Weka 3.6's RandomTree and RandomForest in numpy (Section 5.2.1, "Random Forest").

The dissertation's forest is Weka's ``RandomForest -I 10``: Bagging of ten ``RandomTree``s,
each drawing K = int(log2 M) + 1 random attributes per node (M attributes). scikit-learn's
forest differs in one rule that matters on small data: it looks at ``max_features`` attributes
per node and stops there, even when none of them gives any gain, while Weka's tree keeps
drawing until one does. :class:`RandomTree` and :class:`WekaRandomForest` follow Weka 3.6.14
(``weka.classifiers.trees.RandomTree``, ``RandomForest``, ``meta.Bagging``), read from its
source and checked against its bytecode:

- **Stopping.** A node is a leaf when the total weight of its instances is below
  ``2 * min_num`` (``-M``, 1), when it is pure (the largest class weight equals the total within
  Weka's 1e-6), or at ``max_depth`` (``-depth``, 0 = unlimited).
- **Attributes per node.** Attributes are drawn at random without replacement. After the first
  K the drawing goes on, one attribute at a time, until one has a gain above 1e-6 (Weka's
  ``Utils.gr(gain, 0)``) or none is left.
- **Splits.** A numeric attribute splits in two at the midpoint between two adjacent distinct
  values (the larger value if the midpoint rounds down onto the smaller); among its split
  points the first (smallest) with the largest gain wins, by strict ``>``. A nominal attribute
  splits into one branch per value (:attr:`RandomTree.nominal_features`). The gain is Weka's
  ``ContingencyTables.entropyOverColumns - entropyConditionedOnRows`` in bits. Among the drawn
  attributes the largest gain wins; an exact tie goes to the lower attribute index, as Weka's
  ``(gain > best) || (gain == best && index < bestIndex)``. No split is made unless the best
  gain exceeds 1e-6.
- **Leaves** hold the class weights of their training instances; a prediction is that
  distribution normalized. A branch no training instance reaches (a nominal value absent at the
  node) predicts its parent's distribution.
- **Missing values** (NaN) go down every branch with the branch's share of the node's weight,
  in training (where they also count in the gain) and in prediction, as Weka does.
- **Instance weights** count everywhere a count does (``sample_weight``).
- **The forest** is Weka's Bagging: each tree is trained on a bootstrap sample of n instances
  drawn with probability proportional to the instance weights, each drawn instance weighing 1
  (a sample's duplicates are kept as integer weights, which gives the same tree); the forest's
  distribution is the sum of its trees', normalized.

The random numbers are numpy's (a fresh random order of the attributes at each node, a
multinomial bootstrap per tree), not ``java.util.Random``: the trees are Weka's trees in
distribution, not draw for draw. With K = M and no bootstrap there is nothing random left, and
the tree is Weka's exactly (``tests/test_random_tree.py`` checks it against Weka itself).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.validation import check_is_fitted, validate_data

__all__ = ["RandomTree", "weka_k_value"]

_SMALL = 1e-6  # weka.core.Utils.SMALL
_LN2 = math.log(2.0)


def weka_k_value(n_attributes: int) -> int:
    """Weka's attributes per node when ``-K`` is below 1: ``int(log2(M)) + 1`` (5.2.1)."""
    return int(math.log2(max(int(n_attributes), 1))) + 1


def _xlogx(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """Weka's ``ContingencyTables.lnFunc`` elementwise: ``x ln x`` for x > 0, else 0."""
    out = np.zeros_like(a, dtype=np.float64)
    np.log(a, out=out, where=a > 0)
    out *= a
    return out


def _last(a: NDArray[np.float64], axis: int) -> NDArray[np.float64]:
    """Sum along ``axis`` added up in order, as Weka's loops do (numpy's ``sum`` is pairwise)."""
    return np.take(np.cumsum(a, axis=axis), -1, axis=axis)


def _entropy_over_columns(dist: NDArray[np.float64]) -> NDArray[np.float64]:
    """``ContingencyTables.entropyOverColumns`` (bits) of tables ``(..., branches, classes)``:
    the class entropy before the split, with Weka's order of additions."""
    columns = _last(dist, -2)
    total = _last(columns, -1)
    value = _last(-_xlogx(columns), -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = (value + _xlogx(total)) / (total * _LN2)
    return np.where(np.abs(total) < _SMALL, 0.0, out)


def _entropy_conditioned_on_rows(dist: NDArray[np.float64]) -> NDArray[np.float64]:
    """``ContingencyTables.entropyConditionedOnRows`` (bits) of tables ``(..., branches,
    classes)``: the class entropy after the split, with Weka's order of additions."""
    rows = _last(dist, -1)
    total = _last(rows, -1)
    terms = np.concatenate([_xlogx(dist), -_xlogx(rows)[..., None]], axis=-1)
    value = _last(terms.reshape(*terms.shape[:-2], -1), -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = -value / (total * _LN2)
    return np.where(np.abs(total) < _SMALL, 0.0, out)


def _gain(dist: NDArray[np.float64]) -> NDArray[np.float64]:
    """RandomTree's ``gain(dist, priorVal(dist))``: information gain of a split, in bits."""
    return _entropy_over_columns(dist) - _entropy_conditioned_on_rows(dist)


def _split_point_gains(left: NDArray[np.float64], total: NDArray[np.float64]) -> NDArray[np.float64]:
    """What Weka's split-point search compares: ``priorVal - entropyConditionedOnRows`` of
    ``[left, total - left]`` for every candidate (``left``: (..., C)), the prior taken once
    from ``[0, total]``."""
    prior = _entropy_over_columns(np.stack([np.zeros_like(total), total]))
    table = np.stack([left, total - left], axis=-2)
    return prior - _entropy_conditioned_on_rows(table)


def _midpoint(below: float, above: float) -> float:
    """Weka's split point between two adjacent distinct values (``RandomTree.distribution``)."""
    point = (above + below) / 2.0
    return above if point <= below else point


def _distribution(
    values: NDArray[np.float64], y: NDArray[np.intp], w: NDArray[np.float64], n_classes: int,
    n_values: int | None,
) -> tuple[float, NDArray[np.float64], NDArray[np.float64]]:
    """RandomTree's ``distribution`` for one attribute at one node, missing values included.

    Returns the split point (NaN for a nominal attribute or when no split point exists), the
    class weights per branch (missing values spread by the branch shares) and those shares.
    """
    missing = np.isnan(values)
    known = ~missing
    if n_values is not None:  # nominal: one branch per value
        dist = np.zeros((n_values, n_classes))
        np.add.at(dist, (values[known].astype(np.intp), y[known]), w[known])
        split = float("nan")
    else:
        v, yk, wk = values[known], y[known], w[known]
        order = np.argsort(v, kind="stable")
        v, yk, wk = v[order], yk[order], wk[order]
        total = np.bincount(yk, weights=wk, minlength=n_classes).astype(np.float64)
        dist = np.vstack([np.zeros(n_classes), total])
        split = float("nan")
        if len(v) > 1:
            onehot = np.zeros((len(v), n_classes))
            onehot[np.arange(len(v)), yk] = wk
            left = np.cumsum(onehot, axis=0)[:-1]
            valid = v[1:] > v[:-1]
            if valid.any():
                gains = _split_point_gains(left, total)
                gains[~valid] = -np.inf
                b = int(np.argmax(gains))  # the first of the best: Weka's strict >
                split = _midpoint(float(v[b]), float(v[b + 1]))
                dist = np.vstack([left[b], total - left[b]])
    props = dist.sum(axis=1)
    if abs(float(props.sum())) < _SMALL:
        props = np.full(len(props), 1.0 / len(props))
    else:
        props = props / props.sum()
    if missing.any():
        spread = np.bincount(y[missing], weights=w[missing], minlength=n_classes)
        dist = dist + props[:, None] * spread[None, :]
    return split, dist, props


def _seq_sum(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """Sum along the first axis, added up in order as Weka's loops do.

    numpy reduces a multi-dimensional array's first axis row by row (in order), but a vector
    pairwise; a vector goes through ``cumsum``, which is always in order.
    """
    if a.ndim == 1 or a[0].size == 1:
        return np.cumsum(a, axis=0)[-1]
    return np.add.reduce(a, axis=0)


class _Node:
    """The instances at one node as the split search needs them: rows, compact class indices
    (only the classes present), weights, class weights; with whole-number weights also their
    integer forms, the ``x ln x`` table and the class entropy before any split."""

    __slots__ = ("rows", "y", "w", "total", "table", "w_int", "total_int", "s_int", "prior")

    def __init__(self, rows: NDArray[np.intp], y: NDArray[np.intp], w: NDArray[np.float64],
                 total: NDArray[np.float64], table: NDArray[np.float64] | None) -> None:
        self.rows, self.y, self.w, self.total, self.table = rows, y, w, total, table
        if table is not None:
            self.w_int = w.astype(np.int64)
            self.total_int = total.astype(np.int64)
            self.s_int = int(self.total_int.sum())
            # entropyOverColumns of [0, total]: what the split search subtracts from
            value = float(np.cumsum(-table[self.total_int])[-1])
            self.prior = (value + float(table[self.s_int])) / (self.s_int * _LN2)


def _numeric_gains(
    V: NDArray[np.float64], node: _Node
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Best split of each numeric column of ``V`` (the node's values, no NaN): its gain, split
    point (NaN if the column is constant) and the weight share of its left branch.

    One argsort per column; the class weights left of every split point at once by a
    cumulative sum; Weka's gain of every split point, its first best (strict ``>``).
    """
    m, k = V.shape
    gains = np.zeros(k)
    splits = np.full(k, np.nan)
    shares = np.zeros(k)
    if m < 2:
        return gains, splits, shares
    srt = np.argsort(V, axis=0)
    vs = np.take_along_axis(V, srt, axis=0)
    valid = vs[1:] > vs[:-1]  # a split point lies between distinct adjacent values
    cols = np.arange(k)
    n_cls = len(node.total)
    if node.table is not None:
        table = node.table
        onehot = np.zeros((n_cls, m), dtype=np.int64)
        onehot[node.y, np.arange(m)] = node.w_int
        left = np.cumsum(onehot[:, srt], axis=1)[:, :-1]  # (C, m - 1, k)
        below = np.cumsum(node.w_int[srt], axis=0)[:-1]  # (m - 1, k)
        # entropyConditionedOnRows of [left, right]: Weka's terms in Weka's order
        terms = np.empty((2 * n_cls + 2, m - 1, k))
        np.take(table, left, out=terms[:n_cls])
        np.negative(np.take(table, below), out=terms[n_cls])
        np.take(table, node.total_int[:, None, None] - left, out=terms[n_cls + 1:2 * n_cls + 1])
        np.negative(np.take(table, node.s_int - below), out=terms[2 * n_cls + 1])
        g = node.prior - (-_seq_sum(terms) / (node.s_int * _LN2))
        g[~valid] = -np.inf
        b = np.argmax(g, axis=0)  # the first of the best split points of each column
        best = g[b, cols]
        share = below[b, cols] / node.s_int
    else:
        onehot = np.zeros((m, n_cls))
        onehot[np.arange(m), node.y] = node.w
        left = np.cumsum(onehot[srt], axis=0)[:-1]  # (m - 1, k, C)
        g = _split_point_gains(left, node.total)
        g[~valid] = -np.inf
        b = np.argmax(g, axis=0)
        chosen = left[b, cols]  # the column's gain is taken from its chosen table
        best = _gain(np.stack([chosen, node.total - chosen], axis=-2))
        share = chosen.sum(axis=-1) / node.total.sum()
    ok = valid.any(axis=0)
    gains = np.where(ok, best, 0.0)
    lo, hi = vs[b, cols], vs[b + 1, cols]
    mid = (hi + lo) / 2.0
    splits = np.where(ok, np.where(mid <= lo, hi, mid), np.nan)
    shares = np.where(ok, share, 0.0)
    return gains, splits, shares


def _level_gains(
    X: NDArray[np.float64], ranks: NDArray[np.intp], big: np.int64, rows: NDArray[np.intp],
    seg: NDArray[np.intp], y: NDArray[np.intp], w: NDArray[np.int64], attrs: NDArray[np.intp],
    tot_c: NDArray[np.int64], s_int: NDArray[np.int64], prior: NDArray[np.float64],
    table: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Best split of each node (``seg``, contiguous, 2+ rows each) on each of its attributes
    (``attrs``: a row per node): gain, split point, left share; whole-number weights.

    The arithmetic is :func:`_numeric_gains`' (Weka's terms in Weka's order), for all the
    nodes at once.
    """
    n_seg, width = attrs.shape
    m = len(rows)
    cols = np.arange(width)
    att_rows = attrs[seg]  # (m, width): each row's attributes
    keys = seg[:, None].astype(np.int64) * big + ranks[rows[:, None], att_rows]
    srt = np.argsort(keys, axis=0)  # by node, then by value
    vs = X[rows[srt], np.take_along_axis(att_rows, srt, axis=0)]
    starts = np.flatnonzero(np.r_[True, seg[1:] != seg[:-1]])  # each node's first row
    n_cls = tot_c.shape[1]
    onehot = np.zeros((n_cls, m), dtype=np.int32)  # counts stay below 2**31 (checked in _grow)
    onehot[y, np.arange(m)] = w
    cum = np.cumsum(onehot[:, srt], axis=1, dtype=np.int32)  # (C, m, width)
    wcum = np.cumsum(w[srt], axis=0)  # (m, width)
    bseg = seg[:-1]  # the node of the split point after row i (rows sorted within nodes)
    if len(starts) > 1:  # class weights within each node: subtract what the nodes before hold
        before = np.concatenate([np.zeros((n_cls, 1, width), dtype=np.int32), cum[:, starts[1:] - 1]], axis=1)
        wbefore = np.concatenate([np.zeros((1, width), dtype=wcum.dtype), wcum[starts[1:] - 1]], axis=0)
        left = cum[:, :-1] - before[:, bseg]  # (C, m - 1, width)
        below = wcum[:-1] - wbefore[bseg]
    else:
        left, below = cum[:, :-1], wcum[:-1]
    valid = (seg[1:] == seg[:-1])[:, None] & (vs[1:] > vs[:-1])
    right = tot_c.T.astype(np.int32)[:, bseg][:, :, None] - left
    terms = np.empty((2 * n_cls + 2, m - 1, width))
    np.take(table, left, out=terms[:n_cls])
    np.negative(np.take(table, below), out=terms[n_cls])
    np.take(table, right, out=terms[n_cls + 1:2 * n_cls + 1])
    np.negative(np.take(table, s_int[bseg][:, None] - below), out=terms[2 * n_cls + 1])
    g = prior[bseg][:, None] - (-_seq_sum(terms) / (s_int[bseg][:, None] * _LN2))
    g[~valid] = -np.inf
    gmax = np.maximum.reduceat(g, starts, axis=0)  # (n_seg, width)
    idx = np.arange(m - 1)[:, None]
    first = np.minimum.reduceat(np.where(g == gmax[bseg], idx, m), starts, axis=0)
    ok = gmax > -np.inf
    first = np.where(ok, first, 0)
    lo, hi = vs[first, cols], vs[first + 1, cols]
    mid = (hi + lo) / 2.0
    splits = np.where(ok, np.where(mid <= lo, hi, mid), np.nan)
    shares = np.where(ok, below[first, cols] / s_int[:, None], 0.0)
    return np.where(ok, gmax, 0.0), splits, shares


class RandomTree(ClassifierMixin, BaseEstimator):
    """Weka 3.6's ``RandomTree -K k_value -M min_num`` (Section 5.2.1; see the module doc).

    Parameters
    ----------
    k_value : int
        Attributes drawn per node before the drawing stops at the first one with gain; below 1,
        Weka's ``int(log2 M) + 1``; above M, M.
    min_num : float
        Weka's ``-M``: a node of total weight below ``2 * min_num`` is a leaf.
    max_depth : int
        Weka's ``-depth``; 0 for unlimited.
    nominal_features : sequence of int or None
        Columns that are nominal, coded 0, 1, ... (one branch per value); the others are numeric.
    nominal_values : sequence of int or None
        Number of values of each nominal column (Weka's header); default one more than the
        largest code seen in training.
    random_state : int, numpy Generator or None
        Seed of the attribute draws.

    Attributes
    ----------
    classes_ : ndarray
        Class labels, sorted.
    feature_ : ndarray of int, shape (n_nodes,)
        Split attribute of each node; -1 for a leaf.
    threshold_ : ndarray of float
        Numeric split point (left: value < threshold); NaN for nominal splits and leaves.
    children_ : ndarray of int
        Children of every inner node, node by node; node i's are
        ``children_[child_start_[i]:child_start_[i] + n_children_[i]]``.
    prop_ : ndarray of float
        Share of the node's training weight going down each child (aligned with ``children_``).
    distribution_ : ndarray of float, shape (n_nodes, n_classes)
        Training class weights at each node.
    empty_ : ndarray of bool
        Nodes no training instance reached.
    parent_ : ndarray of int
        Parent of each node (-1 for the root).
    """

    def __init__(
        self,
        k_value: int = 0,
        min_num: float = 1.0,
        max_depth: int = 0,
        nominal_features: Sequence[int] | None = None,
        nominal_values: Sequence[int] | None = None,
        random_state: Any = None,
    ) -> None:
        self.k_value = k_value
        self.min_num = min_num
        self.max_depth = max_depth
        self.nominal_features = nominal_features
        self.nominal_values = nominal_values
        self.random_state = random_state

    def __sklearn_tags__(self):  # noqa: D105
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags

    # ----------------------------------------------------------------------------------
    # fitting
    # ----------------------------------------------------------------------------------
    def fit(self, X: Any, y: Any, sample_weight: Any = None) -> RandomTree:
        """Grow the tree on ``(X, y)``, instances weighted by ``sample_weight`` (default 1)."""
        X, y = validate_data(self, X, y, ensure_all_finite="allow-nan", dtype=np.float64)
        self.classes_, y_idx = np.unique(y, return_inverse=True)
        w = _weights(sample_weight, len(y))
        keep = w > 0
        nominal = _nominal_sizes(X, self.nominal_features, self.nominal_values)
        self._grow(X[keep], y_idx[keep].astype(np.intp), w[keep], len(self.classes_), nominal,
                   np.random.default_rng(self.random_state))
        return self

    def _grow(
        self, X: NDArray[np.float64], y: NDArray[np.intp], w: NDArray[np.float64], n_classes: int,
        nominal: dict[int, int], rng: np.random.Generator, ranks: NDArray[np.intp] | None = None,
    ) -> None:
        """Build the tree on encoded data (class indices ``y`` into ``n_classes`` classes).

        With whole-number weights (a bootstrap sample's counts, or no weights) every class
        weight is an integer, so ``x ln x`` comes from a table and the gains are summed in
        integers' exact order (:meth:`_count_gains`); other weights take the general path.
        """
        n_attr = X.shape[1]
        k = int(self.k_value)
        if k > n_attr:
            k = n_attr
        if k < 1:
            k = weka_k_value(n_attr)
        min_num = float(self.min_num)
        max_depth = int(self.max_depth)
        self.n_classes_ = n_classes
        self.k_ = k
        self.nominal_values_ = {int(j): int(v) for j, v in nominal.items()}
        table = None
        if len(w) and np.all(w == np.round(w)) and w.sum() < 2**31:
            table = _xlogx(np.arange(int(w.sum()) + 1, dtype=np.float64))
        if table is not None and not nominal and not np.isnan(X).any():
            self._grow_level_by_level(X, _column_ranks(X) if ranks is None else ranks, y,
                                      w.astype(np.int64), n_classes, k, rng, table)
            return
        nominal_mask = np.zeros(n_attr, dtype=bool)
        nominal_mask[list(nominal)] = True

        feature: list[int] = [-1]
        threshold: list[float] = [float("nan")]
        kids: list[list[int]] = [[]]
        props: list[NDArray[np.float64]] = [np.zeros(0)]
        dists: list[NDArray[np.float64]] = [np.zeros(n_classes)]
        empty: list[bool] = [False]
        parent: list[int] = [-1]

        # (node, rows, weights, depth, whole-number weights)
        stack: list[tuple[int, NDArray[np.intp], NDArray[np.float64], int, bool]] = [
            (0, np.arange(len(y)), w, 0, table is not None)
        ]
        while stack:
            node, rows, weights, depth, whole = stack.pop()
            if len(rows) == 0:
                empty[node] = True
                continue
            yn = y[rows]
            counts = np.bincount(yn, weights=weights, minlength=n_classes)
            dists[node] = counts
            total = float(counts.sum())
            if (total < 2 * min_num or abs(float(counts.max()) - total) < _SMALL
                    or (max_depth > 0 and depth >= max_depth)):
                continue
            best = self._best_split(X, rows, yn, weights, counts, k, nominal, nominal_mask, rng,
                                    table if whole else None)
            if best is None:
                continue
            att, split, prop = best
            values = X[rows, att]
            missing = np.isnan(values)
            if att in nominal:
                branch = np.where(missing, -1, np.nan_to_num(values, nan=-1.0)).astype(np.intp)
                n_branches = nominal[att]
            else:
                branch = np.where(missing, -1, (values >= split).astype(np.intp))
                n_branches = 2
            feature[node] = att
            threshold[node] = split
            props[node] = prop
            children = list(range(len(feature), len(feature) + n_branches))
            kids[node] = children
            feature.extend([-1] * n_branches)
            threshold.extend([float("nan")] * n_branches)
            kids.extend([] for _ in range(n_branches))
            props.extend(np.zeros(0) for _ in range(n_branches))
            dists.extend(np.zeros(n_classes) for _ in range(n_branches))
            empty.extend([False] * n_branches)
            parent.extend([node] * n_branches)
            has_missing = bool(missing.any())
            for b in range(n_branches - 1, -1, -1):  # the first branch is built first
                sel = branch == b
                child_rows, child_w = rows[sel], weights[sel]
                child_whole = whole
                if has_missing and prop[b] > 0:  # a missing value goes down with the branch's share
                    child_rows = np.concatenate([child_rows, rows[missing]])
                    child_w = np.concatenate([child_w, prop[b] * weights[missing]])
                    child_whole = whole and bool(np.all(child_w == np.round(child_w)))
                stack.append((children[b], child_rows, child_w, depth + 1, child_whole))

        n = len(feature)
        self.feature_ = np.asarray(feature, dtype=np.intp)
        self.threshold_ = np.asarray(threshold, dtype=np.float64)
        self.n_children_ = np.asarray([len(c) for c in kids], dtype=np.intp)
        self.child_start_ = np.concatenate([[0], np.cumsum(self.n_children_)[:-1]]).astype(np.intp)
        self.children_ = np.asarray([c for cs in kids for c in cs], dtype=np.intp)
        self.prop_ = np.concatenate(props).astype(np.float64) if n else np.zeros(0)
        self.distribution_ = np.vstack(dists).astype(np.float64)
        self.empty_ = np.asarray(empty, dtype=bool)
        self.parent_ = np.asarray(parent, dtype=np.intp)

    def _grow_level_by_level(
        self, X: NDArray[np.float64], ranks: NDArray[np.intp], y: NDArray[np.intp],
        w: NDArray[np.int64], n_classes: int, k: int, rng: np.random.Generator,
        table: NDArray[np.float64],
    ) -> None:
        """Build the tree a level at a time (whole-number weights, numeric data, no NaN).

        The nodes of a level are searched together, so numpy's per-call cost is paid per level
        instead of per node: every row of the level sorted by (node, value) of each drawn
        attribute (``ranks``: each column's rank order), class weights summed within nodes, the
        gain of every split point at once, its first best per node and attribute. Nodes still
        without gain draw on together, in growing chunks. The result is the tree the node-by-node
        search (:meth:`_grow`) builds from the same random attribute orders.
        """
        n_attr = X.shape[1]
        min_num = float(self.min_num)
        max_depth = int(self.max_depth)
        big = np.int64(ranks.max() + 1 if ranks.size else 1)
        feature_l: list[NDArray[np.intp]] = []
        threshold_l: list[NDArray[np.float64]] = []
        prop_l: list[NDArray[np.float64]] = []
        nchild_l: list[NDArray[np.intp]] = []
        dist_l: list[NDArray[np.float64]] = []
        parent_l: list[NDArray[np.intp]] = [np.array([-1], dtype=np.intp)]

        rows = np.arange(len(y))
        seg = np.zeros(len(y), dtype=np.intp)  # node of each row, within the level
        n_seg = 1
        depth = 0
        while n_seg:
            yr, wr = y[rows], w[rows]
            counts = np.bincount(seg * n_classes + yr, weights=wr,
                                 minlength=n_seg * n_classes).reshape(n_seg, n_classes)
            total = _seq_sum(counts.T) if n_classes > 1 else counts[:, 0].copy()
            leaf = (total < 2 * min_num) | (np.abs(counts.max(axis=1) - total) < _SMALL)
            if max_depth > 0 and depth >= max_depth:
                leaf[:] = True
            feat = np.full(n_seg, -1, dtype=np.intp)
            thr = np.full(n_seg, np.nan)
            share = np.zeros(n_seg)
            active = np.flatnonzero(~leaf)
            if len(active):
                att, split, left_share = self._search_level(
                    X, ranks, big, rows, seg, yr, wr, counts, total, active, k, n_attr, rng, table)
                chosen = att >= 0
                feat[active[chosen]] = att[chosen]
                thr[active[chosen]] = split[chosen]
                share[active[chosen]] = left_share[chosen]
            split_seg = feat >= 0
            feature_l.append(feat)
            threshold_l.append(thr)
            nchild_l.append(np.where(split_seg, 2, 0).astype(np.intp))
            prop_l.append(share)
            dist_l.append(counts)
            # the next level: the two children of every split node, in node order
            n_before = sum(len(f) for f in feature_l)
            splitting = np.flatnonzero(split_seg)
            if not len(splitting):
                break
            child_of = np.full(n_seg, -1, dtype=np.intp)
            child_of[splitting] = np.arange(len(splitting))
            keep = split_seg[seg]
            rows, seg = rows[keep], seg[keep]
            go_right = X[rows, feat[seg]] >= thr[seg]
            new_seg = 2 * child_of[seg] + go_right
            order = np.argsort(new_seg, kind="stable")
            rows, seg = rows[order], new_seg[order]
            first_node = n_before - n_seg  # id of this level's first node
            parent_l.append(np.repeat(first_node + splitting, 2).astype(np.intp))
            n_seg = 2 * len(splitting)
            depth += 1

        feature = np.concatenate(feature_l)
        n_children = np.concatenate(nchild_l)
        n = len(feature)
        self.feature_ = feature
        self.threshold_ = np.concatenate(threshold_l)
        self.n_children_ = n_children
        self.child_start_ = np.concatenate([[0], np.cumsum(n_children)[:-1]]).astype(np.intp)
        # breadth-first numbering: the children of the i-th split node are 2i + 1 and 2i + 2
        self.children_ = np.arange(1, 1 + int(n_children.sum()), dtype=np.intp)
        shares = np.concatenate(prop_l)[feature >= 0]
        self.prop_ = np.column_stack([shares, 1.0 - shares]).ravel() if len(shares) else np.zeros(0)
        self.distribution_ = np.vstack(dist_l).astype(np.float64)
        self.empty_ = np.zeros(n, dtype=bool)
        self.parent_ = np.concatenate(parent_l)

    @staticmethod
    def _search_level(
        X: NDArray[np.float64], ranks: NDArray[np.intp], big: np.int64, rows: NDArray[np.intp],
        seg: NDArray[np.intp], yr: NDArray[np.intp], wr: NDArray[np.int64],
        counts: NDArray[np.float64], total: NDArray[np.float64], active: NDArray[np.intp],
        k: int, n_attr: int, rng: np.random.Generator, table: NDArray[np.float64],
    ) -> tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.float64]]:
        """Weka's split search for the ``active`` nodes of a level: chosen attribute (-1: none
        with gain), split point and left share of each."""
        n_act = len(active)
        present = counts[active] > 0
        code = np.cumsum(present, axis=1) - 1  # classes present, renumbered in order
        n_cls = int(present.sum(axis=1).max())
        tot_c = np.zeros((n_act, n_cls), dtype=np.int64)
        r_idx, c_idx = np.nonzero(present)
        tot_c[r_idx, code[r_idx, c_idx]] = counts[active][r_idx, c_idx].astype(np.int64)
        s_int = total[active].astype(np.int64)
        prior = (_seq_sum(-table[tot_c.T]) + table[s_int]) / (s_int * _LN2)
        perm = np.argsort(rng.random((n_act, n_attr)), axis=1)  # each node's random order

        pos_of = np.full(len(counts), -1, dtype=np.intp)
        pos_of[active] = np.arange(n_act)
        in_act = pos_of[seg] >= 0
        a_rows, a_seg = rows[in_act], pos_of[seg[in_act]]
        a_y = code[a_seg, yr[in_act]]
        a_w = wr[in_act]

        best_gain = np.full(n_act, -np.inf)
        best_att = np.full(n_act, -1, dtype=np.intp)
        best_split = np.full(n_act, np.nan)
        best_share = np.zeros(n_act)
        searching = np.arange(n_act)
        start, size = 0, k
        while len(searching) and start < n_attr:
            width = min(size, n_attr - start)
            attrs = perm[searching, start:start + width]  # (S, width)
            if len(searching) < n_act:  # only the rows of the nodes still searching
                local = np.full(n_act, -1, dtype=np.intp)
                local[searching] = np.arange(len(searching))
                sel = local[a_seg] >= 0
                s_rows, s_seg, s_y, s_w = a_rows[sel], local[a_seg[sel]], a_y[sel], a_w[sel]
            else:
                s_rows, s_seg, s_y, s_w = a_rows, a_seg, a_y, a_w
            g, sp, sh = _level_gains(X, ranks, big, s_rows, s_seg, s_y, s_w, attrs,
                                     tot_c[searching], s_int[searching], prior[searching], table)
            has_gain = g > _SMALL
            if start >= k:  # past K the drawing stops at the first attribute with gain
                first = np.where(has_gain.any(axis=1), np.argmax(has_gain, axis=1), width)
                g = np.where(np.arange(width)[None, :] <= first[:, None], g, -np.inf)
            row_best = g.max(axis=1)
            tie_att = np.where(g == row_best[:, None], attrs, n_attr).min(axis=1)
            col = np.argmax((g == row_best[:, None]) & (attrs == tie_att[:, None]), axis=1)
            cur_g, cur_a = best_gain[searching], best_att[searching]
            better = (row_best > cur_g) | ((row_best == cur_g) & (tie_att < cur_a))
            upd = searching[better]
            pick = np.arange(len(searching))[better], col[better]
            best_gain[upd] = row_best[better]
            best_att[upd] = tie_att[better]
            best_split[upd] = sp[pick]
            best_share[upd] = sh[pick]
            searching = searching[~has_gain.any(axis=1)]
            start += width
            size = max(k, 16) if start == k else 2 * size
        no_split = ~(best_gain > _SMALL)
        best_att[no_split] = -1
        return best_att, best_split, best_share

    def _best_split(
        self, X: NDArray[np.float64], rows: NDArray[np.intp], yn: NDArray[np.intp],
        weights: NDArray[np.float64], counts: NDArray[np.float64], k: int,
        nominal: dict[int, int], nominal_mask: NDArray[np.bool_], rng: np.random.Generator,
        table: NDArray[np.float64] | None,
    ) -> tuple[int, float, NDArray[np.float64]] | None:
        """The attribute, split point and branch shares Weka's node would choose, or None.

        The first ``k`` attributes of a random order are evaluated together; if none has gain
        above 1e-6 the next ones are evaluated in growing chunks, and the evaluated set ends at
        the first with gain (the attributes after it in its chunk were never drawn).
        """
        n_attr = X.shape[1]
        order = rng.permutation(n_attr)
        present = np.flatnonzero(counts > 0)  # classes absent at the node add nothing
        compact = np.full(len(counts), -1, dtype=np.intp)
        compact[present] = np.arange(len(present))
        node = _Node(rows, compact[yn], weights, counts[present], table)

        attrs = order[:k]
        g, s, share = self._evaluate(X, node, attrs, nominal, nominal_mask)
        drawn, gains, splits, shares = [attrs], [g], [s], [share]
        found = bool((g > _SMALL).any())
        start, size = k, max(k, 16)
        while not found and start < n_attr:  # past K: draw on until an attribute has gain
            attrs = order[start:start + size]
            g, s, share = self._evaluate(X, node, attrs, nominal, nominal_mask)
            hit = np.flatnonzero(g > _SMALL)
            if len(hit):  # the attributes after the first with gain were never drawn
                found = True
                cut = int(hit[0]) + 1
                attrs, g, s, share = attrs[:cut], g[:cut], s[:cut], share[:cut]
            drawn.append(attrs)
            gains.append(g)
            splits.append(s)
            shares.append(share)
            start += size
            size *= 2
        attrs_all = np.concatenate(drawn)
        g_all = np.concatenate(gains)
        best_gain = float(g_all.max())
        if not best_gain > _SMALL:
            return None
        tied = np.flatnonzero(g_all == best_gain)
        pick = int(tied[np.argmin(attrs_all[tied])])  # an exact tie goes to the lower index
        att = int(attrs_all[pick])
        split = float(np.concatenate(splits)[pick])
        left = float(np.concatenate(shares)[pick])
        if not np.isnan(left):
            return att, split, np.array([left, 1.0 - left])
        _, _, prop = _distribution(X[rows, att], node.y, weights, len(present), nominal.get(att))
        return att, split, prop

    @staticmethod
    def _evaluate(
        X: NDArray[np.float64], node: _Node, attrs: NDArray[np.intp], nominal: dict[int, int],
        nominal_mask: NDArray[np.bool_],
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Gain, split point and left branch share (NaN where not computed) of each attribute
        in ``attrs`` at ``node``.

        Numeric attributes without missing values at the node are done together
        (:func:`_count_gains` or :func:`_weighted_gains`); nominal attributes and those with
        missing values one by one through :func:`_distribution`.
        """
        V = X[np.ix_(node.rows, attrs)]
        general = nominal_mask[attrs] | np.isnan(V).any(axis=0)
        if not general.any():
            return _numeric_gains(V, node)
        gains = np.zeros(len(attrs))
        splits = np.full(len(attrs), np.nan)
        shares = np.full(len(attrs), np.nan)
        fast = np.flatnonzero(~general)
        if len(fast):
            gains[fast], splits[fast], shares[fast] = _numeric_gains(V[:, fast], node)
        for j in np.flatnonzero(general):
            split, dist, _ = _distribution(V[:, j], node.y, node.w, len(node.total),
                                           nominal.get(int(attrs[j])))
            gains[j] = float(_gain(dist))
            splits[j] = split
        return gains, splits, shares

    # ----------------------------------------------------------------------------------
    # prediction
    # ----------------------------------------------------------------------------------
    def _leaf_distributions(self) -> NDArray[np.float64]:
        """Normalized distribution each node predicts when a prediction ends there."""
        d = self.distribution_
        s = d.sum(axis=1, keepdims=True)
        norm = np.divide(d, s, out=np.zeros_like(d), where=s > 0)
        empty = np.flatnonzero(self.empty_)
        norm[empty] = norm[self.parent_[empty]]  # an empty branch predicts its parent's
        return norm

    def _proba_encoded(self, X: NDArray[np.float64]) -> NDArray[np.float64]:
        """Weka's ``distributionForInstance`` for every row (not renormalized after a missing
        value meets an empty branch, as Weka's is not)."""
        n = X.shape[0]
        out = np.zeros((n, self.n_classes_))
        leaf_dist = self._leaf_distributions()
        sample = np.arange(n)
        node = np.zeros(n, dtype=np.intp)
        weight = np.ones(n)
        via_missing = np.zeros(n, dtype=bool)
        nominal = self.nominal_values_
        is_nominal = np.zeros(len(self.feature_), dtype=bool)
        if nominal:
            is_nominal = np.isin(self.feature_, list(nominal)) & (self.feature_ >= 0)
        while len(sample):
            f = self.feature_[node]
            leaf = f < 0
            if leaf.any():
                nodes = node[leaf]
                contribution = leaf_dist[nodes] * weight[leaf, None]
                lost = self.empty_[nodes] & via_missing[leaf]  # Weka's null successor: adds nothing
                contribution[lost] = 0.0
                np.add.at(out, sample[leaf], contribution)
                inner = ~leaf
                sample, node, weight, f = sample[inner], node[inner], weight[inner], f[inner]
            if not len(sample):
                break
            values = X[sample, f]
            missing = np.isnan(values)
            start = self.child_start_[node]
            nom = is_nominal[node]
            code = np.where(missing, 0, np.nan_to_num(values, nan=0.0))
            out_of_range = nom & ~missing & ((code < 0) | (code >= self.n_children_[node]))
            missing |= out_of_range  # a nominal value the header lacks: treated as missing
            step = np.where(nom, np.clip(code, 0, None).astype(np.intp),
                            (values >= self.threshold_[node]).astype(np.intp))
            go = ~missing
            next_sample = [sample[go]]
            next_node = [self.children_[start[go] + step[go]]]
            next_weight = [weight[go]]
            next_via = [np.zeros(int(go.sum()), dtype=bool)]
            if missing.any():
                ms, mn, mw = sample[missing], node[missing], weight[missing]
                reps = self.n_children_[mn]
                offsets = np.arange(int(reps.sum())) - np.repeat(np.cumsum(reps) - reps, reps)
                edges = np.repeat(self.child_start_[mn], reps) + offsets
                next_sample.append(np.repeat(ms, reps))
                next_node.append(self.children_[edges])
                next_weight.append(np.repeat(mw, reps) * self.prop_[edges])
                next_via.append(np.ones(len(edges), dtype=bool))
            sample = np.concatenate(next_sample)
            node = np.concatenate(next_node)
            weight = np.concatenate(next_weight)
            via_missing = np.concatenate(next_via)
        return out

    def predict_proba(self, X: Any) -> NDArray[np.float64]:
        """Class distribution of each row (columns in ``classes_`` order)."""
        check_is_fitted(self, "feature_")
        X = validate_data(self, X, reset=False, ensure_all_finite="allow-nan", dtype=np.float64)
        return self._proba_encoded(X)

    def predict(self, X: Any) -> NDArray:
        """Most probable class (the first on ties, as Weka's ``maxIndex``)."""
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]

    # ----------------------------------------------------------------------------------
    # introspection
    # ----------------------------------------------------------------------------------
    @property
    def node_count(self) -> int:
        """Number of nodes, empty ones included (Weka's "Size of the tree")."""
        check_is_fitted(self, "feature_")
        return len(self.feature_)

    def to_weka_text(self, feature_names: Sequence[str] | None = None,
                     class_names: Sequence[str] | None = None) -> str:
        """The tree as Weka's ``RandomTree.toString`` prints it, without its heading."""
        check_is_fitted(self, "feature_")
        names = list(feature_names) if feature_names is not None else [
            f"x{j}" for j in range(self.n_features_in_)]
        labels = [str(c) for c in (class_names if class_names is not None else self.classes_)]
        lines: list[str] = []

        def leaf(node: int) -> str:
            d = self.distribution_[node]
            if self.empty_[node]:
                return f" : {labels[0]} (0/0)"
            top = int(np.argmax(d))
            s = float(d.sum())
            return f" : {labels[top]} ({_weka_number(s)}/{_weka_number(s - float(d[top]))})"

        def walk(node: int, level: int) -> str:
            att = int(self.feature_[node])
            if att < 0:
                return leaf(node)
            text = ""
            start = int(self.child_start_[node])
            kids = self.children_[start:start + int(self.n_children_[node])]
            for b, child in enumerate(kids):
                if att in self.nominal_values_:
                    test = f"{names[att]} = {b}"
                else:
                    sign = "<" if b == 0 else ">="
                    test = f"{names[att]} {sign} {_weka_number(float(self.threshold_[node]))}"
                text += "\n" + "|   " * level + test + walk(int(child), level + 1)
            return text

        lines.append(walk(0, 0))
        return "".join(lines)


def _weka_number(value: float) -> str:
    """``weka.core.Utils.doubleToString(value, 2)``: two decimals, trailing zeros dropped."""
    scaled = value * 100.0
    q = int(scaled + 0.5) if scaled > 0 else -int(abs(scaled) + 0.5)
    if q == 0:
        return "0"
    sign = "-" if q < 0 else ""
    digits = f"{abs(q):03d}"
    whole, frac = digits[:-2], digits[-2:].rstrip("0")
    return f"{sign}{int(whole)}" + (f".{frac}" if frac else "")


def _column_ranks(X: NDArray[np.float64]) -> NDArray[np.intp]:
    """Each value's position in its column's sorted order (ties in any order)."""
    order = np.argsort(X, axis=0)
    ranks = np.empty(X.shape, dtype=np.intp)
    np.put_along_axis(ranks, order, np.arange(X.shape[0])[:, None], axis=0)
    return ranks


def _weights(sample_weight: Any, n: int) -> NDArray[np.float64]:
    if sample_weight is None:
        return np.ones(n, dtype=np.float64)
    w = np.asarray(sample_weight, dtype=np.float64)
    if w.shape != (n,) or np.any(w < 0) or not np.all(np.isfinite(w)) or w.sum() <= 0:
        raise ValueError("sample_weight must be finite, non-negative, one per sample, not all 0")
    return w


def _nominal_sizes(
    X: NDArray[np.float64], features: Sequence[int] | None, values: Sequence[int] | None
) -> dict[int, int]:
    """Column -> number of values of the nominal columns (codes 0, 1, ... in ``X``)."""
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

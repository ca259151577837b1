"""RandomTree's split search (Section 5.2.1; Weka 3.6's ``RandomTree.distribution`` and the
attribute loop of ``RandomTree.buildTree``): the best split of one node, or of every node of
a tree level at once, on the attributes Weka's node draws.

Two ways to the same gains: one node at a time (:func:`search_node`: any data, missing values
and nominal attributes included, one ``rng.permutation`` per node), and all the nodes of a
level together (:func:`search_level`: numeric data without missing values and whole-number
weights, a level's random orders from one ``rng.random`` call), which pays numpy's per-call
cost once per level instead of once per node. Both draw attributes by
:func:`choose_attributes`. With whole-number weights every class weight is an integer, so
``x ln x`` comes from a table and the gains are summed in Weka's order from it
(:class:`NodeSample`); other weights take the float path of :mod:`.contingency`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from cloudsig.learning.estimators.contingency import LN2, WEKA_SMALL, gain, split_point_gains

#: ``evaluate(nodes, attrs)``: gain, split point and left share (NaN: not computed) of each
#: node's attributes, arrays shaped like ``attrs`` (a row per node).
Evaluator = Callable[[NDArray[np.intp], NDArray[np.intp]],
                     tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]]


def weka_midpoint(below: float, above: float) -> float:
    """Weka's split point between two adjacent distinct values (``RandomTree.distribution``)."""
    point = (above + below) / 2.0
    return above if point <= below else point


def attribute_distribution(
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
                gains = split_point_gains(left, total)
                gains[~valid] = -np.inf
                b = int(np.argmax(gains))  # the first of the best: Weka's strict >
                split = weka_midpoint(float(v[b]), float(v[b + 1]))
                dist = np.vstack([left[b], total - left[b]])
    props = dist.sum(axis=1)
    if abs(float(props.sum())) < WEKA_SMALL:
        props = np.full(len(props), 1.0 / len(props))
    else:
        props = props / props.sum()
    if missing.any():
        spread = np.bincount(y[missing], weights=w[missing], minlength=n_classes)
        dist = dist + props[:, None] * spread[None, :]
    return split, dist, props


def sum_first_axis_in_order(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """Sum along the first axis, added up in order as Weka's loops do.

    numpy reduces a multi-dimensional array's first axis row by row (in order), but a vector
    pairwise; a vector goes through ``cumsum``, which is always in order.
    """
    if a.ndim == 1 or a[0].size == 1:
        return np.cumsum(a, axis=0)[-1]
    return np.add.reduce(a, axis=0)


class NodeSample:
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
            self.prior = (value + float(table[self.s_int])) / (self.s_int * LN2)


def numeric_gains(
    V: NDArray[np.float64], node: NodeSample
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
        g = node.prior - (-sum_first_axis_in_order(terms) / (node.s_int * LN2))
        g[~valid] = -np.inf
        b = np.argmax(g, axis=0)  # the first of the best split points of each column
        best = g[b, cols]
        share = below[b, cols] / node.s_int
    else:
        onehot = np.zeros((m, n_cls))
        onehot[np.arange(m), node.y] = node.w
        left = np.cumsum(onehot[srt], axis=0)[:-1]  # (m - 1, k, C)
        g = split_point_gains(left, node.total)
        g[~valid] = -np.inf
        b = np.argmax(g, axis=0)
        chosen = left[b, cols]  # the column's gain is taken from its chosen table
        best = gain(np.stack([chosen, node.total - chosen], axis=-2))
        share = chosen.sum(axis=-1) / node.total.sum()
    ok = valid.any(axis=0)
    gains = np.where(ok, best, 0.0)
    lo, hi = vs[b, cols], vs[b + 1, cols]
    mid = (hi + lo) / 2.0
    splits = np.where(ok, np.where(mid <= lo, hi, mid), np.nan)
    shares = np.where(ok, share, 0.0)
    return gains, splits, shares


def level_gains(
    X: NDArray[np.float64], ranks: NDArray[np.intp], big: np.int64, rows: NDArray[np.intp],
    seg: NDArray[np.intp], y: NDArray[np.intp], w: NDArray[np.int64], attrs: NDArray[np.intp],
    tot_c: NDArray[np.int64], s_int: NDArray[np.int64], prior: NDArray[np.float64],
    table: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Best split of each node (``seg``, contiguous, 2+ rows each) on each of its attributes
    (``attrs``: a row per node): gain, split point, left share; whole-number weights.

    The arithmetic is :func:`numeric_gains`' (Weka's terms in Weka's order), for all the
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
    onehot = np.zeros((n_cls, m), dtype=np.int32)  # counts stay below 2**31 (checked by the grower)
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
    g = prior[bseg][:, None] - (-sum_first_axis_in_order(terms) / (s_int[bseg][:, None] * LN2))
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


def choose_attributes(
    orders: NDArray[np.intp], k: int, evaluate: Evaluator
) -> tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.float64]]:
    """Weka's attribute loop for several nodes: the attribute (-1: none has gain above 1e-6),
    split point and left share each node chooses.

    ``orders`` holds each node's random order of the attributes (a row per node). The first
    ``k`` of a node's order are evaluated together; while none has gain the node draws on in
    growing chunks, and what it has evaluated ends at the first attribute with gain (those
    after it in its chunk were never drawn). The largest gain wins, an exact tie going to the
    lower attribute index (Weka's ``(gain > best) || (gain == best && index < bestIndex)``).
    """
    n_nodes, n_attr = orders.shape
    best_gain = np.full(n_nodes, -np.inf)
    best_att = np.full(n_nodes, -1, dtype=np.intp)
    best_split = np.full(n_nodes, np.nan)
    best_share = np.zeros(n_nodes)
    searching = np.arange(n_nodes)
    start, size = 0, k
    while len(searching) and start < n_attr:
        width = min(size, n_attr - start)
        attrs = orders[searching, start:start + width]  # (S, width)
        g, sp, sh = evaluate(searching, attrs)
        has_gain = g > WEKA_SMALL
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
    best_att[~(best_gain > WEKA_SMALL)] = -1
    return best_att, best_split, best_share


def search_level(
    X: NDArray[np.float64], ranks: NDArray[np.intp], big: np.int64, rows: NDArray[np.intp],
    seg: NDArray[np.intp], yr: NDArray[np.intp], wr: NDArray[np.int64],
    counts: NDArray[np.float64], total: NDArray[np.float64], active: NDArray[np.intp],
    k: int, rng: np.random.Generator, table: NDArray[np.float64],
) -> tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.float64]]:
    """Weka's split search for the ``active`` nodes of a level (rows ``rows`` of node ``seg``,
    contiguous; numeric data, no missing value, whole-number weights ``wr``): chosen attribute
    (-1: none with gain), split point and left share of each. The level's random orders come
    from one ``rng.random`` call. ``big``: more than any rank (rows sort by node, then rank)."""
    n_attr = X.shape[1]
    n_act = len(active)
    present = counts[active] > 0
    code = np.cumsum(present, axis=1) - 1  # classes present, renumbered in order
    n_cls = int(present.sum(axis=1).max())
    tot_c = np.zeros((n_act, n_cls), dtype=np.int64)
    r_idx, c_idx = np.nonzero(present)
    tot_c[r_idx, code[r_idx, c_idx]] = counts[active][r_idx, c_idx].astype(np.int64)
    s_int = total[active].astype(np.int64)
    prior = (sum_first_axis_in_order(-table[tot_c.T]) + table[s_int]) / (s_int * LN2)
    orders = np.argsort(rng.random((n_act, n_attr)), axis=1)  # each node's random order

    pos_of = np.full(len(counts), -1, dtype=np.intp)
    pos_of[active] = np.arange(n_act)
    in_act = pos_of[seg] >= 0
    a_rows, a_seg = rows[in_act], pos_of[seg[in_act]]
    a_y = code[a_seg, yr[in_act]]
    a_w = wr[in_act]

    def evaluate(searching: NDArray[np.intp], attrs: NDArray[np.intp]):
        if len(searching) < n_act:  # only the rows of the nodes still searching
            local = np.full(n_act, -1, dtype=np.intp)
            local[searching] = np.arange(len(searching))
            sel = local[a_seg] >= 0
            s_rows, s_seg, s_y, s_w = a_rows[sel], local[a_seg[sel]], a_y[sel], a_w[sel]
        else:
            s_rows, s_seg, s_y, s_w = a_rows, a_seg, a_y, a_w
        return level_gains(X, ranks, big, s_rows, s_seg, s_y, s_w, attrs,
                           tot_c[searching], s_int[searching], prior[searching], table)

    return choose_attributes(orders, k, evaluate)


def search_node(
    X: NDArray[np.float64], rows: NDArray[np.intp], yn: NDArray[np.intp],
    weights: NDArray[np.float64], counts: NDArray[np.float64], k: int,
    nominal: dict[int, int], nominal_mask: NDArray[np.bool_], rng: np.random.Generator,
    table: NDArray[np.float64] | None,
) -> tuple[int, float, NDArray[np.float64]] | None:
    """The attribute, split point and branch shares Weka's node would choose, or None (any
    data: missing values, nominal attributes, any weights; ``table`` for whole-number weights).
    The node's random order comes from one ``rng.permutation`` call."""
    n_attr = X.shape[1]
    order = rng.permutation(n_attr)
    present = np.flatnonzero(counts > 0)  # classes absent at the node add nothing
    compact = np.full(len(counts), -1, dtype=np.intp)
    compact[present] = np.arange(len(present))
    node = NodeSample(rows, compact[yn], weights, counts[present], table)

    def evaluate(searching: NDArray[np.intp], attrs: NDArray[np.intp]):
        g, s, share = node_gains(X, node, attrs[0], nominal, nominal_mask)
        return g[None], s[None], share[None]

    att, split, left = (float(v[0]) for v in choose_attributes(order[None], k, evaluate))
    if att < 0:
        return None
    att = int(att)
    if not np.isnan(left):
        return att, split, np.array([left, 1.0 - left])
    _, _, prop = attribute_distribution(X[rows, att], node.y, weights, len(present),
                                        nominal.get(att))
    return att, split, prop


def node_gains(
    X: NDArray[np.float64], node: NodeSample, attrs: NDArray[np.intp], nominal: dict[int, int],
    nominal_mask: NDArray[np.bool_],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Gain, split point and left branch share (NaN where not computed) of each attribute
    in ``attrs`` at ``node``.

    Numeric attributes without missing values at the node are done together
    (:func:`numeric_gains`); nominal attributes and those with missing values one by one
    through :func:`attribute_distribution`.
    """
    V = X[np.ix_(node.rows, attrs)]
    general = nominal_mask[attrs] | np.isnan(V).any(axis=0)
    if not general.any():
        return numeric_gains(V, node)
    gains = np.zeros(len(attrs))
    splits = np.full(len(attrs), np.nan)
    shares = np.full(len(attrs), np.nan)
    fast = np.flatnonzero(~general)
    if len(fast):
        gains[fast], splits[fast], shares[fast] = numeric_gains(V[:, fast], node)
    for j in np.flatnonzero(general):
        split, dist, _ = attribute_distribution(V[:, j], node.y, node.w, len(node.total),
                                                nominal.get(int(attrs[j])))
        gains[j] = float(gain(dist))
        splits[j] = split
    return gains, splits, shares

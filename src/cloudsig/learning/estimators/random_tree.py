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

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.validation import check_is_fitted, validate_data

from cloudsig.learning.estimators._split_search import search_level, search_node
from cloudsig.learning.estimators.contingency import WEKA_SMALL, xlogx
from cloudsig.learning.estimators.tree_inputs import (
    column_ranks,
    instance_weights,
    nominal_sizes,
    weka_k_value,
)

__all__ = ["RandomTree", "weka_k_value"]


class _Batch:
    """Nodes the grower splits together: their ids, the rows that reach them (``seg``: the
    node's place in the batch, rows sorted by it), the rows' weights there (a missing value's
    share), whether each node's weights are all whole numbers, and their depth."""

    __slots__ = ("ids", "rows", "seg", "w", "whole", "depth")

    def __init__(self, ids: NDArray[np.intp], rows: NDArray[np.intp], seg: NDArray[np.intp],
                 w: NDArray[np.float64], whole: NDArray[np.bool_], depth: int) -> None:
        self.ids, self.rows, self.seg, self.w = ids, rows, seg, w
        self.whole, self.depth = whole, depth

    def nodes(self) -> list[_Batch]:
        """The batch as batches of one node each, in order."""
        bounds = np.searchsorted(self.seg, np.arange(len(self.ids) + 1))
        return [_Batch(self.ids[i:i + 1], self.rows[a:b], np.zeros(b - a, dtype=np.intp),
                       self.w[a:b], self.whole[i:i + 1], self.depth)
                for i, (a, b) in enumerate(zip(bounds[:-1], bounds[1:]))]

    def children(self, split: _Splits, first_id: int, X: NDArray[np.float64],
                 nominal_mask: NDArray[np.bool_], numeric_whole: bool) -> _Batch:
        """The batch of the children of the nodes that ``split`` (their ids from ``first_id``
        on, in order): each row goes down its branch; a missing value goes down every branch
        with the branch's share of its weight (none where the share is 0), after the child's
        known rows. ``numeric_whole``: no missing value, no nominal attribute, whole weights
        (the level-by-level case), so each row simply goes left or right."""
        seg_of = np.full(len(self.ids), -1, dtype=np.intp)
        seg_of[split.seg] = np.arange(len(split.seg))
        first_child = np.concatenate([[0], np.cumsum(split.n_branches)[:-1]])
        goes = seg_of[self.seg] >= 0
        rows, c_of, wts = self.rows[goes], seg_of[self.seg[goes]], self.w[goes]
        atts = split.feature[c_of]
        values = X[rows, atts]
        n_child = int(split.n_branches.sum())
        ids = first_id + np.arange(n_child, dtype=np.intp)
        if numeric_whole:
            child_seg = first_child[c_of] + (values >= split.threshold[c_of])
            order = np.argsort(child_seg, kind="stable")
            return _Batch(ids, rows[order], child_seg[order], wts[order],
                          np.ones(n_child, dtype=bool), self.depth + 1)
        missing = np.isnan(values)
        branch = np.where(nominal_mask[atts], np.nan_to_num(values, nan=0.0),
                          values >= split.threshold[c_of]).astype(np.intp)
        known = ~missing
        child = [first_child[c_of[known]] + branch[known]]
        c_rows, c_w = [rows[known]], [wts[known]]
        if missing.any():
            m_rows, m_c, m_w = rows[missing], c_of[missing], wts[missing]
            reps = split.n_branches[m_c]
            b = np.arange(int(reps.sum())) - np.repeat(np.cumsum(reps) - reps, reps)
            m_c = np.repeat(m_c, reps)
            share = split.props[first_child[m_c] + b]
            down = share > 0
            child.append((first_child[m_c] + b)[down])
            c_rows.append(np.repeat(m_rows, reps)[down])
            c_w.append((share * np.repeat(m_w, reps))[down])
        child_seg = np.concatenate(child)
        order = np.argsort(child_seg, kind="stable")  # a child's known rows, then its missing
        seg = child_seg[order]
        rows, w = np.concatenate(c_rows)[order], np.concatenate(c_w)[order]
        not_whole = (w != np.round(w)).astype(np.float64)
        fractional = np.bincount(seg, weights=not_whole, minlength=n_child) > 0
        whole = np.repeat(self.whole[split.seg], split.n_branches) & ~fractional
        return _Batch(ids, rows, seg, w, whole, self.depth + 1)


class _Splits:
    """The nodes of a batch that split: their places in the batch, attributes, split points
    (NaN for a nominal one), numbers of branches and branch shares (all nodes' in a row)."""

    __slots__ = ("seg", "feature", "threshold", "n_branches", "props")

    def __init__(self, seg: NDArray[np.intp], feature: NDArray[np.intp],
                 threshold: NDArray[np.float64], n_branches: NDArray[np.intp],
                 props: NDArray[np.float64]) -> None:
        self.seg, self.feature, self.threshold = seg, feature, threshold
        self.n_branches, self.props = n_branches, props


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
        w = instance_weights(sample_weight, len(y))
        keep = w > 0
        nominal = nominal_sizes(X, self.nominal_features, self.nominal_values)
        self._grow(X[keep], y_idx[keep].astype(np.intp), w[keep], len(self.classes_), nominal,
                   np.random.default_rng(self.random_state))
        return self

    def _grow(
        self, X: NDArray[np.float64], y: NDArray[np.intp], w: NDArray[np.float64], n_classes: int,
        nominal: dict[int, int], rng: np.random.Generator, ranks: NDArray[np.intp] | None = None,
    ) -> None:
        """Build the tree on encoded data (class indices ``y`` into ``n_classes`` classes).

        One grower, two orders of work. Numeric data without missing values and with
        whole-number weights (no weights, or a bootstrap sample's counts: every tree of the
        forest on the study's matrices) is grown a level at a time, all the nodes of a level
        searched together (:func:`~._split_search.search_level`; ``ranks``, each column's rank
        order, sorts them); anything else (missing values, nominal attributes, fractional
        weights) node by node, depth first (:func:`~._split_search.search_node`). Both build
        the tree Weka's rules give from their random attribute orders, and each keeps its own
        way of drawing them (one ``rng.random`` call per level, one ``rng.permutation`` per
        node), so a given seed gives the tree it always gave.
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
            table = xlogx(np.arange(int(w.sum()) + 1, dtype=np.float64))
        by_level = table is not None and not nominal and not np.isnan(X).any()
        if by_level and ranks is None:
            ranks = column_ranks(X)
        nominal_mask = np.zeros(n_attr, dtype=bool)
        nominal_mask[list(nominal)] = True

        # what each batch found, put together at the end (a node's children get the next free
        # ids when it splits, so ids run in the order the nodes split)
        seen: list[tuple[NDArray[np.intp], NDArray[np.float64], NDArray[np.bool_]]] = []
        splits: list[tuple[NDArray[np.intp], _Splits, int]] = []  # (ids, splits, first child)
        n_nodes = 1
        big = np.int64(ranks.max() + 1 if by_level and ranks.size else 1)

        # nodes waiting to be grown, a batch at a time: a whole level (by level) or one node
        # (depth first, the first branch first); rows sorted by their node's place in the batch
        root = np.zeros(1, dtype=np.intp)
        pending = [_Batch(root, np.arange(len(y)), np.zeros(len(y), dtype=np.intp), w,
                          np.array([table is not None]), 0)]
        while pending:
            batch = pending.pop()
            n_seg = len(batch.ids)
            yr = y[batch.rows]
            counts = np.bincount(batch.seg * n_classes + yr, weights=batch.w,
                                 minlength=n_seg * n_classes).reshape(n_seg, n_classes)
            total = counts.sum(axis=1)
            reached = np.bincount(batch.seg, minlength=n_seg) > 0
            seen.append((batch.ids, counts, ~reached))
            pure = np.abs(counts.max(axis=1) - total) < WEKA_SMALL
            leaf = ~reached | (total < 2 * min_num) | pure
            if max_depth > 0 and batch.depth >= max_depth:
                leaf[:] = True
            active = np.flatnonzero(~leaf)
            if not len(active):
                continue
            if by_level:
                att, thr, share = search_level(X, ranks, big, batch.rows, batch.seg, yr,
                                               batch.w.astype(np.int64), counts, total, active,
                                               k, rng, table)
                ok = att >= 0
                if not ok.any():
                    continue
                share = share[ok]
                split = _Splits(active[ok], att[ok], thr[ok], np.full(int(ok.sum()), 2, np.intp),
                                np.column_stack([share, 1.0 - share]).ravel())
            else:
                (i,) = active  # one node per batch
                best = search_node(X, batch.rows, yr, batch.w, counts[i], k, nominal, nominal_mask,
                                   rng, table if batch.whole[i] else None)
                if best is None:
                    continue
                att1, thr1, prop = best
                split = _Splits(active, np.array([att1], dtype=np.intp), np.array([thr1]),
                                np.array([len(prop)], dtype=np.intp), prop)
            splits.append((batch.ids[split.seg], split, n_nodes))
            children = batch.children(split, n_nodes, X, nominal_mask, by_level)
            n_nodes += len(children.ids)
            if by_level:
                pending.append(children)
            else:
                pending.extend(reversed(children.nodes()))

        self.feature_ = np.full(n_nodes, -1, dtype=np.intp)
        self.threshold_ = np.full(n_nodes, np.nan)
        self.n_children_ = np.zeros(n_nodes, dtype=np.intp)
        self.distribution_ = np.zeros((n_nodes, n_classes))
        self.empty_ = np.zeros(n_nodes, dtype=bool)
        self.parent_ = np.full(n_nodes, -1, dtype=np.intp)
        for ids, counts, empty in seen:
            self.distribution_[ids] = counts
            self.empty_[ids] = empty
        first_child = np.zeros(n_nodes, dtype=np.intp)
        prop_start = np.zeros(n_nodes, dtype=np.intp)  # where a node's shares are in all_props
        all_props, offset = [], 0
        for ids, split, first in splits:
            nb = split.n_branches
            within = np.concatenate([[0], np.cumsum(nb)[:-1]])
            self.feature_[ids] = split.feature
            self.threshold_[ids] = split.threshold
            self.n_children_[ids] = nb
            first_child[ids] = first + within
            self.parent_[first:first + int(nb.sum())] = np.repeat(ids, nb)
            prop_start[ids] = offset + within
            all_props.append(split.props)
            offset += len(split.props)
        nb = self.n_children_
        self.child_start_ = np.concatenate([[0], np.cumsum(nb)[:-1]]).astype(np.intp)
        step = np.arange(int(nb.sum())) - np.repeat(self.child_start_, nb)  # branch of each edge
        self.children_ = (np.repeat(first_child, nb) + step).astype(np.intp)
        props = np.concatenate(all_props) if all_props else np.zeros(0)
        self.prop_ = props[np.repeat(prop_start, nb) + step].astype(np.float64)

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
            return f" : {labels[top]} ({weka_number(s)}/{weka_number(s - float(d[top]))})"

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
                    test = f"{names[att]} {sign} {weka_number(float(self.threshold_[node]))}"
                text += "\n" + "|   " * level + test + walk(int(child), level + 1)
            return text

        lines.append(walk(0, 0))
        return "".join(lines)


def weka_number(value: float) -> str:
    """``weka.core.Utils.doubleToString(value, 2)``: two decimals, trailing zeros dropped."""
    scaled = value * 100.0
    q = int(scaled + 0.5) if scaled > 0 else -int(abs(scaled) + 0.5)
    if q == 0:
        return "0"
    sign = "-" if q < 0 else ""
    digits = f"{abs(q):03d}"
    whole, frac = digits[:-2], digits[-2:].rstrip("0")
    return f"{sign}{int(whole)}" + (f".{frac}" if frac else "")


"""Weka's unpruned J48 as a scikit-learn tree with J48's collapse step (Section 5.2.1).

``tree`` of Section 5.2.1 is J48 ``-U -M 2``: :class:`J48Tree` is an entropy-criterion
``DecisionTreeClassifier`` with ``min_samples_leaf=2`` whose fitted tree is collapsed as
Weka's ``C45PruneableClassifierTree.collapse()`` does (:func:`j48_collapsed_structure`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from sklearn.tree import DecisionTreeClassifier
from sklearn.tree._tree import Tree

__all__ = ["J48Tree", "j48_collapsed_structure"]


# --------------------------------------------------------------------------------------
# J48 tree (decision tree with J48's collapse step)
# --------------------------------------------------------------------------------------
def j48_collapsed_structure(tree_: Tree) -> tuple[list[int], set[int]]:
    """Apply J48's collapse rule to a fitted scikit-learn tree structure, without modifying it.

    Weka's ``C45PruneableClassifierTree.collapse()`` (run for unpruned J48 trees too): at a
    node, if the training errors of its subtree (summed over its leaves) are not fewer than the
    node's own errors as a leaf (``>= errors - 1e-3``), the subtree becomes a leaf; otherwise
    the rule is applied to the children. Errors are weighted counts
    (``weighted_n_node_samples * (1 - max class fraction)``).

    Returns
    -------
    kept : list of int
        Node ids still in the tree, in pre-order (root first, left before right).
    leaves : set of int
        The kept nodes that are leaves after collapsing.
    """
    left = tree_.children_left
    right = tree_.children_right
    n = tree_.node_count
    value = tree_.value[:, 0, :]
    frac_max = value.max(axis=1) / np.maximum(value.sum(axis=1), 1e-300)
    own_err = tree_.weighted_n_node_samples * (1.0 - frac_max)
    sub_err = own_err.copy()
    # children always have larger ids than their parent in scikit-learn's depth-first builder,
    # but do not rely on it: post-order via an explicit stack.
    order: list[int] = []
    stack = [0]
    while stack:
        node = stack.pop()
        order.append(node)
        if left[node] != -1:
            stack.append(int(left[node]))
            stack.append(int(right[node]))
    for node in reversed(order):
        if left[node] != -1:
            sub_err[node] = sub_err[left[node]] + sub_err[right[node]]
    kept: list[int] = []
    leaves: set[int] = set()
    stack = [0]
    while stack:
        node = stack.pop()
        kept.append(node)
        if left[node] == -1 or sub_err[node] >= own_err[node] - 1e-3:
            leaves.add(node)
        else:
            stack.append(int(right[node]))
            stack.append(int(left[node]))
    assert len(kept) <= n
    return kept, leaves


def _collapse_tree(tree_: Tree, n_features: int, n_classes: Any) -> Tree:
    """Return a compact copy of ``tree_`` with J48's collapse applied (see above)."""
    kept, leaves = j48_collapsed_structure(tree_)
    state = tree_.__getstate__()
    nodes = state["nodes"]
    values = state["values"]
    new_id = {old: i for i, old in enumerate(kept)}
    new_nodes = nodes[kept].copy()
    depth = np.zeros(len(kept), dtype=np.int64)
    for i, old in enumerate(kept):
        if old in leaves:
            new_nodes[i]["left_child"] = -1
            new_nodes[i]["right_child"] = -1
            new_nodes[i]["feature"] = -2
            new_nodes[i]["threshold"] = -2.0
        else:
            li, ri = new_id[int(nodes[old]["left_child"])], new_id[int(nodes[old]["right_child"])]
            new_nodes[i]["left_child"] = li
            new_nodes[i]["right_child"] = ri
    for i in range(len(kept)):  # pre-order: parents precede children
        if new_nodes[i]["left_child"] != -1:
            depth[new_nodes[i]["left_child"]] = depth[i] + 1
            depth[new_nodes[i]["right_child"]] = depth[i] + 1
    n_classes_arr = np.atleast_1d(np.asarray(n_classes, dtype=np.intp))
    new_tree = Tree(int(n_features), n_classes_arr, int(tree_.n_outputs))
    new_tree.__setstate__(
        {
            "max_depth": int(depth.max()) if len(depth) else 0,
            "node_count": len(kept),
            "nodes": np.ascontiguousarray(new_nodes),
            "values": np.ascontiguousarray(values[kept]),
        }
    )
    return new_tree


class J48Tree(DecisionTreeClassifier):
    """Decision tree standing in for Weka's unpruned J48 (Section 5.2.1, "Decision Trees").

    A ``DecisionTreeClassifier`` (entropy criterion, ``min_samples_leaf=2`` = J48 ``-M 2``)
    whose fitted tree is, when ``collapse`` is true, reduced by J48's collapse step: a subtree
    that does not reduce the training error becomes a leaf (J48 does this even with ``-U``).
    The collapsed tree is the one that predicts; ``tree_`` is compact, so ``get_n_leaves()``
    and ``tree_.node_count`` are J48's #Leaves / #Nodes for binary splits (Table 5.1).

    Parameters are those of ``DecisionTreeClassifier`` plus ``collapse``.
    """

    _parameter_constraints: dict = {
        **DecisionTreeClassifier._parameter_constraints,
        "collapse": ["boolean"],
    }

    def __init__(
        self,
        *,
        criterion: str = "entropy",
        splitter: str = "best",
        max_depth: int | None = None,
        min_samples_split: int | float = 2,
        min_samples_leaf: int | float = 2,
        min_weight_fraction_leaf: float = 0.0,
        max_features: Any = None,
        random_state: Any = None,
        max_leaf_nodes: int | None = None,
        min_impurity_decrease: float = 0.0,
        class_weight: Any = None,
        ccp_alpha: float = 0.0,
        monotonic_cst: Any = None,
        collapse: bool = True,
    ) -> None:
        super().__init__(
            criterion=criterion,
            splitter=splitter,
            max_depth=max_depth,
            min_samples_split=min_samples_split,
            min_samples_leaf=min_samples_leaf,
            min_weight_fraction_leaf=min_weight_fraction_leaf,
            max_features=max_features,
            random_state=random_state,
            max_leaf_nodes=max_leaf_nodes,
            min_impurity_decrease=min_impurity_decrease,
            class_weight=class_weight,
            ccp_alpha=ccp_alpha,
            monotonic_cst=monotonic_cst,
        )
        self.collapse = collapse

    def fit(self, X: Any, y: Any, sample_weight: Any = None, check_input: bool = True) -> J48Tree:
        """Grow the tree (DecisionTreeClassifier.fit) and collapse it as J48 does."""
        super().fit(X, y, sample_weight=sample_weight, check_input=check_input)
        if self.collapse:
            self.tree_ = _collapse_tree(self.tree_, self.n_features_in_, self.n_classes_)
        return self

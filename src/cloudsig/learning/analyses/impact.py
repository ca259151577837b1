"""Feature impact analysis (Section 5.3): attribute groups, best models, tree top attributes.

Section 5.3 measures the impact of the attributes in three ways, all on the best classifier
of each feature vector (Section 5.2):

- attribute selection (5.3.1): the attributes at the top of the decision tree, and an
  information-gain ranking (:mod:`cloudsig.learning.analyses.infogain`);
- attribute subtraction (5.3.2): retrain without one group of attributes at a time;
- singleton training (5.3.3): retrain with one group only.

The groups are the eight of Section 5.3.2: size class, degree of symmetry, distance (D1 + D2),
angle (A1 + A2), torsion (T1 + T2), area (Ar1 + Ar2), volume (V1 + V2) and the polynomial
surface.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import pandas as pd

from cloudsig.catalog.descriptors import DESCRIPTORS, GROUP_NAMES
from cloudsig.catalog.models import MODEL_NAMES
from cloudsig.errors import CloudsigError
from cloudsig.learning.columns import NOMINAL_COLUMNS

__all__ = [
    "DESCRIPTOR_GROUP",
    "GROUP_ORDER",
    "attribute_descriptor",
    "attribute_group",
    "descriptor_groups",
    "select_best",
    "singleton_sets",
    "subtraction_sets",
    "tree_top_attributes",
]

#: The eight attribute groups of Section 5.3.2, in the dissertation's order.
GROUP_ORDER: tuple[str, ...] = GROUP_NAMES

#: Shape-distribution descriptor (Section 4.3) -> its group.
DESCRIPTOR_GROUP: dict[str, str] = {name: d.group for name, d in DESCRIPTORS.items()}


def attribute_descriptor(column: str) -> str:
    """The descriptor an attribute belongs to: ``size_class``, ``symmetry``, ``D1`` .. ``V2``
    or ``poly`` (the level at which Section 5.3.1 names attributes, e.g. "A2, T2 and D2").

    Raises
    ------
    CloudsigError
        If the column name follows none of the matrix conventions.
    """
    if column in ("size_class", "symmetry"):
        return column
    head = column.split(".", 1)[0]
    if head in DESCRIPTOR_GROUP or (head == "poly" and "." in column):
        return head
    raise CloudsigError(
        f"column '{column}' belongs to no attribute group (expected size_class, symmetry, "
        "<D1..V2>.<model>.<coef> or poly.<coef>)"
    )


def attribute_group(column: str) -> str:
    """The Section 5.3.2 group of an attribute column (see :data:`GROUP_ORDER`)."""
    desc = attribute_descriptor(column)
    if desc == "poly":
        return "polynomial"
    return DESCRIPTOR_GROUP.get(desc, desc)


def descriptor_groups(columns: Sequence[str]) -> dict[str, list[str]]:
    """Partition attribute columns into the eight groups of Section 5.3.2.

    Every column lands in exactly one group (column order kept within a group); groups with no
    column are left out; keys follow :data:`GROUP_ORDER`.

    Raises
    ------
    CloudsigError
        If a column belongs to no group or is repeated.
    """
    cols = list(columns)
    dup = sorted({c for c in cols if cols.count(c) > 1})
    if dup:
        raise CloudsigError(f"repeated attribute columns: {dup[:5]}")
    groups: dict[str, list[str]] = {g: [] for g in GROUP_ORDER}
    for c in cols:
        groups[attribute_group(c)].append(c)
    return {g: v for g, v in groups.items() if v}


def subtraction_sets(columns: Sequence[str]) -> dict[str, list[str]]:
    """Attribute subtraction (Section 5.3.2): group -> the columns kept without that group."""
    groups = descriptor_groups(columns)
    return {g: [c for c in columns if c not in set(members)] for g, members in groups.items()}


def singleton_sets(columns: Sequence[str]) -> dict[str, list[str]]:
    """Singleton training (Section 5.3.3): group -> the columns of that group alone."""
    return descriptor_groups(columns)


def select_best(summary: pd.DataFrame) -> dict[str, str]:
    """The best model of each feature vector (Section 5.2.2, "Evaluation").

    Rule: highest ``accuracy``; ties broken by the higher ``weighted_roc_auc``; remaining ties
    by the order of :data:`~cloudsig.learning.models.MODEL_NAMES` (primitive before
    ensemble, simpler before more complex). Values are compared rounded to 12 decimals, so
    accuracies that are the same fraction compare equal.

    Parameters
    ----------
    summary : DataFrame
        Columns ``vector``, ``model``, ``accuracy``, ``weighted_roc_auc``.

    Returns
    -------
    dict
        ``vector -> model``.
    """
    need = {"vector", "model", "accuracy", "weighted_roc_auc"}
    if not need.issubset(summary.columns):
        raise CloudsigError(f"summary lacks columns {sorted(need - set(summary.columns))}")
    order = {m: i for i, m in enumerate(MODEL_NAMES)}
    best: dict[str, str] = {}
    for vector, sub in summary.groupby("vector", sort=True):
        keyed = sorted(
            sub.itertuples(index=False),
            key=lambda r: (
                -round(float(r.accuracy), 12),
                -round(float(r.weighted_roc_auc), 12) if pd.notna(r.weighted_roc_auc) else 0.0,
                order.get(str(r.model), len(order)),
                str(r.model),
            ),
        )
        best[str(vector)] = str(keyed[0].model)
    return best


def _first_tree(model: Any) -> Any:
    if hasattr(model, "tree_"):
        return model
    estimators = getattr(model, "estimators_", None)
    if estimators and hasattr(estimators[0], "tree_"):
        return estimators[0]
    raise TypeError(
        "tree_top_attributes needs a fitted decision tree (or a boosted/bagged ensemble of "
        "trees, whose first tree is used)"
    )


def _entry(columns: Sequence[str], feature: int) -> dict[str, str]:
    col = str(columns[feature])
    return {
        "attribute": col,
        "descriptor": attribute_descriptor(col),
        "group": attribute_group(col),
    }


def tree_top_attributes(
    tree: Any, columns: Sequence[str], merge_nominal_root: bool = True
) -> dict[str, Any]:
    """The attribute at the root of the tree and those at its first level (Section 5.3.1).

    Section 5.2.1 reports, for each feature vector, the root of the decision tree (size class)
    and the attributes in the "second level of the tree". Weka's J48 splits the nominal size
    class five ways; scikit-learn's binary tree represents that split as a chain of threshold
    splits on the ordinal code. With ``merge_nominal_root`` (default), when the root splits on
    a nominal attribute (:data:`NOMINAL_COLUMNS`), the chain of splits on that same attribute
    below the root counts as the root, and the first level is the first split on another
    attribute along each branch - the J48 reading. Leaves are not listed.

    Parameters
    ----------
    tree : fitted DecisionTreeClassifier, or AdaBoostM1 / Bagging of trees (first tree used)
    columns : sequence of str
        Attribute names in the order the tree was fitted on.

    Returns
    -------
    dict
        ``{"root": {attribute, descriptor, group} | None, "first_level": [{...}, ...]}``,
        first level in left-to-right order.
    """
    t = _first_tree(tree).tree_
    left, right, feature = t.children_left, t.children_right, t.feature
    if t.node_count == 0 or left[0] == -1:
        return {"root": None, "first_level": []}
    root_feature = int(feature[0])
    if root_feature >= len(columns):
        raise CloudsigError("columns do not match the tree's features")
    merge = merge_nominal_root and str(columns[root_feature]) in NOMINAL_COLUMNS
    first: list[dict[str, str]] = []
    stack = [int(right[0]), int(left[0])]
    while stack:
        node = stack.pop()
        if left[node] == -1:
            continue
        if merge and int(feature[node]) == root_feature:
            stack.extend([int(right[node]), int(left[node])])
            continue
        first.append(_entry(columns, int(feature[node])))
    return {"root": _entry(columns, root_feature), "first_level": first}

"""The twelve learning models of Chapter 5, built as scikit-learn estimators.

Section 5.2.1 (primitive models: decision tree, neural network, random forest) and 5.2.2
(advanced models: bagging, boosting and stacking of the primitive ones). The dissertation ran
Weka; the estimators here follow Weka's defaults as the dissertation states them and as
``/work/shared/REFERENCE-NOTES.md`` ("Weka (Chapter 5)") records them:

- ``tree``: J48 unpruned (``-U -M 2``) -> :class:`J48Tree`, an entropy-criterion
  ``DecisionTreeClassifier`` with ``min_samples_leaf=2`` followed by J48's *collapse* step.
- ``mlp``: MultilayerPerceptron (``-L 0.3 -M 0.2 -N 500 -H a``) -> inputs scaled to [-1, 1],
  one sigmoid hidden layer of ``a`` units, plain SGD with momentum
  (:class:`cloudsig.learning.mlp.SigmoidMLP`; ``implementation: sklearn`` gives the
  equivalent ``MinMaxScaler`` + ``MLPClassifier`` pipeline).
- ``forest``: RandomForest ``-I 10`` with K = int(log2 M) + 1 features per split.
- ``bagging_X``: Bagging ``-P 100 -I 10``; ``boosting_X``: AdaBoostM1 ``-P 100 -I 10``
  (:class:`cloudsig.learning.boosting.AdaBoostM1`); ``stacking_X``: Stacking ``-X 10`` of the
  fixed stack tree + forest + mlp with ``X`` as the meta classifier.

Where the estimators depart from Weka, ``docs/deviations.d/learning.md`` says how and why.
"""

from __future__ import annotations

import copy
import math
import warnings
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from sklearn.base import BaseEstimator
from sklearn.ensemble import BaggingClassifier, RandomForestClassifier, StackingClassifier
from sklearn.exceptions import ConvergenceWarning
from sklearn.impute import SimpleImputer
from sklearn.model_selection import BaseCrossValidator
from sklearn.neural_network import MLPClassifier
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import MinMaxScaler
from sklearn.tree import DecisionTreeClassifier
from sklearn.tree._tree import Tree

from cloudsig.catalog.descriptors import SIZE_CLASSES
from cloudsig.catalog.models import MODEL_NAMES as CATALOG_MODEL_NAMES
from cloudsig.catalog.models import STACK_ORDER
from cloudsig.errors import CloudsigError, ConfigError
from cloudsig.learning.boosting import AdaBoostM1
from cloudsig.learning.mlp import SigmoidMLP

__all__ = [
    "DEFAULT_HYPERPARAMETERS",
    "J48Tree",
    "META_COLUMNS",
    "MODEL_NAMES",
    "NOMINAL_COLUMNS",
    "SIZE_CLASS_ORDER",
    "QuietMLPClassifier",
    "WekaStratifiedKFold",
    "attribute_columns",
    "build_model",
    "encode_features",
    "j48_collapsed_structure",
    "java_random_ints",
    "mlp_hidden_units",
    "resolve_hyperparameters",
    "stacking_parts",
    "weka_cv_fold_ids",
]

#: The twelve models of Section 5.2, in the order used for tie-breaking (primitive first).
MODEL_NAMES: list[str] = list(CATALOG_MODEL_NAMES)

#: Matrix columns that are not attributes.
META_COLUMNS: tuple[str, ...] = ("object_id", "label", "split")

#: Attributes that are nominal in the dissertation's data (Weka would treat them as such).
NOMINAL_COLUMNS: tuple[str, ...] = ("size_class",)

#: Order of the size classes (Section 4.2), smallest first.
SIZE_CLASS_ORDER: tuple[str, ...] = SIZE_CLASSES

#: Weka defaults as the dissertation used them (Section 5.2); config.yaml copies these.
DEFAULT_HYPERPARAMETERS: dict[str, dict[str, Any]] = {
    "tree": {"criterion": "entropy", "min_samples_leaf": 2, "collapse": True},
    "mlp": {
        "hidden": "a",
        "learning_rate": 0.3,
        "momentum": 0.2,
        "epochs": 500,
        "batch_size": 32,
        "scale": "minmax_-1_1",
        "implementation": "numpy",
    },
    "forest": {"n_estimators": 10, "max_features": "log2+1", "criterion": "entropy"},
    "bagging": {"n_estimators": 10, "max_samples": 1.0},
    "boosting": {"n_estimators": 10, "use_resampling": "auto"},
    "stacking": {"cv_folds": 10},
}

_STACK_ORDER: tuple[str, ...] = STACK_ORDER  # bottom, middle, top (5.2.2)


# --------------------------------------------------------------------------------------
# features
# --------------------------------------------------------------------------------------
def attribute_columns(df: pd.DataFrame) -> list[str]:
    """Return the attribute columns of a feature matrix: every column but object_id/label/split.

    The order is the matrix's own (Section 4.4 feature vectors: size class, symmetry,
    descriptor coefficients, polynomial surface coefficients).
    """
    return [str(c) for c in df.columns if c not in META_COLUMNS]


def encode_features(
    df: pd.DataFrame, columns: Sequence[str], dtype: type = np.float64
) -> NDArray[np.floating]:
    """Encode matrix columns as a float array for scikit-learn (Section 5.2).

    ``size_class`` (an ordered nominal, Section 4.2) becomes its ordinal code 0..4 in
    :data:`SIZE_CLASS_ORDER`; every other column is taken as numeric. Missing values stay NaN
    (trees and forests handle them; the MLP pipeline imputes column means).

    Raises
    ------
    CloudsigError
        If a column is missing, a size class is unknown or a value is not numeric.
    """
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise CloudsigError(f"feature matrix lacks columns {missing[:5]}")
    out = np.empty((len(df), len(columns)), dtype=dtype)
    code = {name: i for i, name in enumerate(SIZE_CLASS_ORDER)}
    for j, col in enumerate(columns):
        values = df[col]
        if col == "size_class":
            as_str = values.astype("string")
            mapped = as_str.map(code)
            bad = sorted({str(v) for v, m in zip(as_str, mapped) if pd.isna(m) and not pd.isna(v)})
            if bad:
                raise CloudsigError(
                    f"size_class: unknown value(s) {bad}; allowed {list(SIZE_CLASS_ORDER)}"
                )
            out[:, j] = mapped.astype("float64").to_numpy(dtype=np.float64, na_value=np.nan)
        else:
            try:
                out[:, j] = pd.to_numeric(values, errors="raise").to_numpy(
                    dtype=np.float64, na_value=np.nan
                )
            except (TypeError, ValueError) as exc:
                raise CloudsigError(f"column '{col}' is not numeric: {exc}") from exc
    return out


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


class QuietMLPClassifier(MLPClassifier):
    """``MLPClassifier`` that does not warn when it stops at ``max_iter`` (Section 5.2.1).

    Weka's MultilayerPerceptron trains for exactly ``-N`` epochs; reaching ``max_iter`` is the
    intended end of training here, not a convergence failure.
    """

    def fit(self, X: Any, y: Any, sample_weight: Any = None) -> QuietMLPClassifier:
        """Fit as ``MLPClassifier.fit``, silencing ``ConvergenceWarning``."""
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", category=ConvergenceWarning)
            return super().fit(X, y, sample_weight=sample_weight)


# --------------------------------------------------------------------------------------
# Weka's stratified cross-validation folds (used by Stacking -X and by the evaluation)
# --------------------------------------------------------------------------------------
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
    :func:`cloudsig.learning.evaluation.make_folds`.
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


# --------------------------------------------------------------------------------------
# hyperparameters and model construction
# --------------------------------------------------------------------------------------
def resolve_hyperparameters(hyper: Mapping[str, Any] | None) -> dict[str, dict[str, Any]]:
    """Merge user hyperparameters over :data:`DEFAULT_HYPERPARAMETERS` (one level deep).

    Raises
    ------
    ConfigError
        For an unknown section or key.
    """
    out = copy.deepcopy(DEFAULT_HYPERPARAMETERS)
    for section, values in (hyper or {}).items():
        if section not in out:
            raise ConfigError(f"learning.hyperparameters.{section}", f"unknown; use {list(out)}")
        if not isinstance(values, Mapping):
            raise ConfigError(f"learning.hyperparameters.{section}", "must be a mapping")
        for key, val in values.items():
            if key not in out[section]:
                raise ConfigError(
                    f"learning.hyperparameters.{section}.{key}",
                    f"unknown; use {list(out[section])}",
                )
            out[section][key] = val
    return out


def mlp_hidden_units(hidden: Any, n_attributes: int, n_classes: int) -> int:
    """Hidden-layer size of the network (Section 5.2.1, "Neural Networks").

    ``"a"``: the average of inputs and outputs, rounded up - the dissertation's rule, which
    gives its 127 (Fourier-Polynomial, 203 + 50) and 157 (Gaussian-Sinusoid-Polynomial,
    263 + 50) units; ``"i"`` inputs, ``"o"`` outputs, ``"t"`` their sum (Weka's wildcards);
    or a positive integer.
    """
    if isinstance(hidden, str):
        key = hidden.strip().lower()
        rules = {
            "a": math.ceil((n_attributes + n_classes) / 2),
            "i": n_attributes,
            "o": n_classes,
            "t": n_attributes + n_classes,
        }
        if key in rules:
            return max(1, int(rules[key]))
        if key.isdigit():
            return max(1, int(key))
        raise ConfigError("learning.hyperparameters.mlp.hidden", "use 'a', 'i', 'o', 't' or an int")
    if isinstance(hidden, (int, np.integer)) and not isinstance(hidden, bool) and hidden > 0:
        return int(hidden)
    raise ConfigError("learning.hyperparameters.mlp.hidden", "use 'a', 'i', 'o', 't' or an int")


def _max_features(rule: Any, n_attributes: int) -> Any:
    if rule == "log2+1":
        return max(1, min(n_attributes, int(math.log2(max(n_attributes, 1))) + 1))
    return rule


def _primitive(name: str, hp: dict[str, dict[str, Any]], n_attr: int, n_cls: int, seed: int):
    if name == "tree":
        t = hp["tree"]
        return J48Tree(
            criterion=t["criterion"],
            min_samples_leaf=t["min_samples_leaf"],
            collapse=bool(t["collapse"]),
            random_state=seed,
        )
    if name == "mlp":
        m = hp["mlp"]
        if m["scale"] != "minmax_-1_1":
            raise ConfigError("learning.hyperparameters.mlp.scale", "only 'minmax_-1_1'")
        epochs = int(m["epochs"])
        hidden = mlp_hidden_units(m["hidden"], n_attr, n_cls)
        impl = m.get("implementation", "numpy")
        if impl == "numpy":  # same network, without scikit-learn's per-batch overhead
            return Pipeline(
                [
                    ("impute", SimpleImputer(strategy="mean", keep_empty_features=True)),
                    (
                        "mlp",
                        SigmoidMLP(
                            hidden_units=hidden,
                            learning_rate=float(m["learning_rate"]),
                            momentum=float(m["momentum"]),
                            epochs=epochs,
                            batch_size=int(m["batch_size"]),
                            random_state=seed,
                        ),
                    ),
                ]
            )
        if impl != "sklearn":
            raise ConfigError("learning.hyperparameters.mlp.implementation", "'numpy' or 'sklearn'")
        return Pipeline(
            [
                ("impute", SimpleImputer(strategy="mean", keep_empty_features=True)),
                ("scale", MinMaxScaler(feature_range=(-1, 1))),
                (
                    "mlp",
                    QuietMLPClassifier(
                        hidden_layer_sizes=(hidden,),
                        activation="logistic",
                        solver="sgd",
                        learning_rate="constant",
                        learning_rate_init=float(m["learning_rate"]),
                        momentum=float(m["momentum"]),
                        nesterovs_momentum=False,
                        alpha=0.0,
                        max_iter=epochs,
                        batch_size=int(m["batch_size"]),
                        shuffle=True,
                        tol=0.0,
                        n_iter_no_change=max(epochs, 1),
                        early_stopping=False,
                        random_state=seed,
                    ),
                ),
            ]
        )
    if name == "forest":
        f = hp["forest"]
        return RandomForestClassifier(
            n_estimators=int(f["n_estimators"]),
            criterion=f["criterion"],
            max_features=_max_features(f["max_features"], n_attr),
            bootstrap=True,
            n_jobs=1,
            random_state=seed,
        )
    raise ConfigError("learning.models", f"unknown primitive model '{name}'")


def build_model(
    name: str,
    hyper: Mapping[str, Any] | None,
    n_attributes: int,
    n_classes: int,
    seed: int,
) -> BaseEstimator:
    """Build one of the twelve models of Section 5.2 as an unfitted scikit-learn estimator.

    Parameters
    ----------
    name : str
        One of :data:`MODEL_NAMES`: ``tree``, ``mlp``, ``forest`` (5.2.1) or
        ``bagging_*``, ``boosting_*``, ``stacking_*`` of one of them (5.2.2). ``stacking_X``
        stacks tree (bottom), forest and mlp (top) with ``X`` as the meta classifier, trained on
        their class-probability outputs from an internal Weka-style stratified CV.
    hyper : mapping or None
        Hyperparameters by section (see :data:`DEFAULT_HYPERPARAMETERS`); missing keys take
        the defaults.
    n_attributes, n_classes : int
        Size of the input vector and number of classes (they size the MLP's hidden layer
        and the forest's features per split).
    seed : int
        Seed of every random step in the model.
    """
    if name not in MODEL_NAMES:
        raise ConfigError("learning.models", f"unknown model '{name}'; use {MODEL_NAMES}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError("seed must be an int")
    seed = int(seed)
    hp = resolve_hyperparameters(hyper)
    if "_" not in name:
        return _primitive(name, hp, n_attributes, n_classes, seed)
    kind, base_name = name.split("_", 1)
    if kind == "bagging":
        b = hp["bagging"]
        return BaggingClassifier(
            estimator=_primitive(base_name, hp, n_attributes, n_classes, seed),
            n_estimators=int(b["n_estimators"]),
            max_samples=float(b["max_samples"]),
            bootstrap=True,
            n_jobs=1,
            random_state=seed,
        )
    if kind == "boosting":
        b = hp["boosting"]
        return AdaBoostM1(
            estimator=_primitive(base_name, hp, n_attributes, n_classes, seed),
            n_estimators=int(b["n_estimators"]),
            use_resampling=b["use_resampling"],
            random_state=seed,
        )
    if kind == "stacking":
        stack, meta, cv = stacking_parts(base_name, hp, n_attributes, n_classes, seed)
        return StackingClassifier(
            estimators=stack,
            final_estimator=meta,
            cv=cv,
            stack_method="predict_proba",
            n_jobs=1,
            passthrough=False,
        )
    raise ConfigError("learning.models", f"unknown model '{name}'")


def stacking_parts(
    meta_name: str,
    hyper: Mapping[str, Any] | None,
    n_attributes: int,
    n_classes: int,
    seed: int,
) -> tuple[list[tuple[str, BaseEstimator]], BaseEstimator, WekaStratifiedKFold]:
    """The parts of ``stacking_<meta_name>`` (5.2.2): the stack, the meta classifier, the inner CV.

    The stack is tree (bottom), forest and mlp (top); the meta classifier sees their class
    probabilities (``3 * n_classes`` attributes); the inner CV is Weka's ``-X`` folds.
    """
    hp = resolve_hyperparameters(hyper)
    stack = [(m, _primitive(m, hp, n_attributes, n_classes, seed)) for m in _STACK_ORDER]
    meta_attributes = len(_STACK_ORDER) * n_classes  # base class-probability vectors
    meta = _primitive(meta_name, hp, meta_attributes, n_classes, seed)
    cv = WekaStratifiedKFold(n_splits=int(hp["stacking"]["cv_folds"]), random_state=seed)
    return stack, meta, cv

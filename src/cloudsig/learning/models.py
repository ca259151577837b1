"""The twelve learning models of Chapter 5, and one beyond it, built as scikit-learn estimators.

Section 5.2.1 (primitive models: decision tree, neural network, random forest) and 5.2.2
(advanced models: bagging, boosting and stacking of the primitive ones). The dissertation ran
Weka; the estimators here follow Weka's defaults as the dissertation states them and as
the project's reference notes on Weka (``REFERENCE-NOTES.md``, "Weka (Chapter 5)") record them:

- ``tree``: J48 unpruned (``-U -M 2``) -> :class:`J48Tree`, an entropy-criterion
  ``DecisionTreeClassifier`` with ``min_samples_leaf=2`` followed by J48's *collapse* step.
- ``mlp``: MultilayerPerceptron (``-L 0.3 -M 0.2 -N 500 -H a``) -> inputs scaled to [-1, 1],
  one sigmoid hidden layer of ``a`` units, plain SGD with momentum
  (:class:`cloudsig.learning.estimators.mlp.SigmoidMLP`; ``implementation: sklearn`` gives the
  equivalent ``MinMaxScaler`` + ``MLPClassifier`` pipeline).
- ``forest``: RandomForest ``-I 10`` with K = int(log2 M) + 1 features per split ->
  :class:`cloudsig.learning.estimators.random_forest.WekaRandomForest`, Bagging of Weka 3.6's RandomTree,
  which draws attributes past K until one has gain (``implementation: sklearn`` gives
  scikit-learn's ``RandomForestClassifier``, which stops at K).
- ``bagging_X``: Bagging ``-P 100 -I 10``; ``boosting_X``: AdaBoostM1 ``-P 100 -I 10``
  (:class:`cloudsig.learning.estimators.boosting.AdaBoostM1`); ``stacking_X``: Stacking ``-X 10`` of the
  fixed stack tree + forest + mlp with ``X`` as the meta classifier.
- ``gradient_boosting`` (beyond the dissertation, for ``configs/best.yaml``): scikit-learn's
  ``HistGradientBoostingClassifier`` with its defaults, early stopping off so that every run
  trains ``max_iter`` rounds on all of its training rows.
- ``linear`` (beyond the dissertation, a recognizer candidate that is not a tree): a
  multinomial logistic regression (L2, ``C``) on attributes standardized on the training rows.

Where the estimators depart from Weka, ``docs/deviations.d/learning.md`` says how and why.
The matrix columns and their encoding live in :mod:`cloudsig.learning.columns`, the J48 tree
in :mod:`cloudsig.learning.estimators.j48` and Weka's folds in :mod:`cloudsig.learning.estimators.weka_folds`; this
module re-exports them and builds the models.
"""

from __future__ import annotations

import copy
import math
import warnings
from collections.abc import Mapping
from typing import Any

import numpy as np
from sklearn.base import BaseEstimator
from sklearn.ensemble import (
    BaggingClassifier,
    HistGradientBoostingClassifier,
    RandomForestClassifier,
    StackingClassifier,
)
from sklearn.exceptions import ConvergenceWarning
from sklearn.impute import SimpleImputer
from sklearn.linear_model import LogisticRegression
from sklearn.neural_network import MLPClassifier
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import MinMaxScaler, StandardScaler

from cloudsig.catalog.models import MODEL_NAMES as CATALOG_MODEL_NAMES
from cloudsig.catalog.models import MODELS as CATALOG_MODELS
from cloudsig.catalog.models import STACK_ORDER
from cloudsig.errors import ConfigError
from cloudsig.learning.estimators.boosting import AdaBoostM1
from cloudsig.learning.columns import (
    META_COLUMNS,
    NOMINAL_COLUMNS,
    SIZE_CLASS_ORDER,
    attribute_columns,
    encode_features,
)
from cloudsig.learning.estimators.weka_folds import WekaStratifiedKFold
from cloudsig.learning.estimators.j48 import J48Tree, j48_collapsed_structure
from cloudsig.learning.estimators.mlp import SigmoidMLP
from cloudsig.learning.estimators.random_forest import WekaRandomForest

__all__ = [
    "DEFAULT_HYPERPARAMETERS",
    "J48Tree",
    "META_COLUMNS",
    "MODEL_NAMES",
    "NOMINAL_COLUMNS",
    "SIZE_CLASS_ORDER",
    "QuietMLPClassifier",
    "attribute_columns",
    "build_model",
    "encode_features",
    "j48_collapsed_structure",
    "mlp_hidden_units",
    "resolve_hyperparameters",
    "stacking_parts",
    "too_few_rows_to_learn",
]

#: The twelve models of Section 5.2 then ``gradient_boosting``, in the order used for tie-breaking.
MODEL_NAMES: list[str] = list(CATALOG_MODEL_NAMES)

#: Weka defaults as the dissertation used them (Section 5.2); config.yaml copies these.
#: ``gradient_boosting`` (not in the dissertation) takes scikit-learn's defaults.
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
    "forest": {"n_estimators": 10, "max_features": "log2+1", "criterion": "entropy", "implementation": "weka"},
    "bagging": {"n_estimators": 10, "max_samples": 1.0},
    "boosting": {"n_estimators": 10, "use_resampling": "auto"},
    "stacking": {"cv_folds": 10},
    "gradient_boosting": {
        "max_iter": 100,
        "learning_rate": 0.1,
        "max_leaf_nodes": 31,
        "min_samples_leaf": 20,
        "l2_regularization": 0.0,
    },
    "linear": {"C": 1.0, "max_iter": 2000},
}

_STACK_ORDER: tuple[str, ...] = STACK_ORDER  # bottom, middle, top (5.2.2)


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
    """The forest's attributes per split: ``"log2+1"`` is Weka's K = int(log2 M) + 1 (5.2.1)."""
    if rule == "log2+1":
        return max(1, min(n_attributes, int(math.log2(max(n_attributes, 1))) + 1))
    return rule


def _primitive(name: str, hp: dict[str, dict[str, Any]], n_attr: int, n_cls: int, seed: int,
               nominal: Mapping[int, int] | None = None):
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
        impl = f.get("implementation", "weka")
        if impl == "weka":  # Weka 3.6's RandomForest: its trees draw attributes until one has gain
            if f["criterion"] != "entropy":
                raise ConfigError("learning.hyperparameters.forest.criterion",
                                  "implementation 'weka' splits by information gain: use 'entropy'")
            k = _max_features(f["max_features"], n_attr)
            if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 1:
                raise ConfigError("learning.hyperparameters.forest.max_features",
                                  "implementation 'weka' takes 'log2+1' or a positive integer")
            nominal = dict(nominal or {})
            return WekaRandomForest(n_estimators=int(f["n_estimators"]), max_features=int(k),
                                    nominal_features=list(nominal) or None,
                                    nominal_values=list(nominal.values()) or None, random_state=seed)
        if impl != "sklearn":
            raise ConfigError("learning.hyperparameters.forest.implementation", "'weka' or 'sklearn'")
        return RandomForestClassifier(
            n_estimators=int(f["n_estimators"]),
            criterion=f["criterion"],
            max_features=_max_features(f["max_features"], n_attr),
            bootstrap=True,
            n_jobs=1,
            random_state=seed,
        )
    if name == "linear":
        lin = hp["linear"]
        return Pipeline([
            ("impute", SimpleImputer(strategy="mean", keep_empty_features=True)),
            ("scale", StandardScaler()),
            ("linear", LogisticRegression(C=float(lin["C"]), max_iter=int(lin["max_iter"]), random_state=seed)),
        ])
    if name == "gradient_boosting":
        g = hp["gradient_boosting"]
        return HistGradientBoostingClassifier(
            max_iter=int(g["max_iter"]),
            learning_rate=float(g["learning_rate"]),
            max_leaf_nodes=int(g["max_leaf_nodes"]),
            min_samples_leaf=int(g["min_samples_leaf"]),
            l2_regularization=float(g["l2_regularization"]),
            early_stopping=False,
            random_state=seed,
        )
    raise ConfigError("learning.models", f"unknown primitive model '{name}'")


def build_model(
    name: str,
    hyper: Mapping[str, Any] | None,
    n_attributes: int,
    n_classes: int,
    seed: int,
    nominal: Mapping[int, int] | None = None,
) -> BaseEstimator:
    """Build one of the twelve models of Section 5.2, or ``gradient_boosting``, as an unfitted estimator.

    Parameters
    ----------
    name : str
        One of :data:`MODEL_NAMES`: ``tree``, ``mlp``, ``forest`` (5.2.1) or
        ``bagging_*``, ``boosting_*``, ``stacking_*`` of one of them (5.2.2). ``stacking_X``
        stacks tree (bottom), forest and mlp (top) with ``X`` as the meta classifier, trained on
        their class-probability outputs from an internal Weka-style stratified CV.
        ``gradient_boosting`` is beyond the dissertation (``configs/best.yaml``).
    hyper : mapping or None
        Hyperparameters by section (see :data:`DEFAULT_HYPERPARAMETERS`); missing keys take
        the defaults.
    n_attributes, n_classes : int
        Size of the input vector and number of classes (they size the MLP's hidden layer
        and the forest's features per split).
    seed : int
        Seed of every random step in the model.
    nominal : mapping or None
        The nominal attributes, ``{column index: number of values}``
        (:func:`cloudsig.learning.columns.nominal_attributes`). Weka's forest splits them one
        branch per value, as Weka does with an ARFF's nominal attribute; the other learners
        take their ordinal codes (docs/deviations.md). None: every attribute is numeric.
    """
    if name not in MODEL_NAMES:
        raise ConfigError("learning.models", f"unknown model '{name}'; use {MODEL_NAMES}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise TypeError("seed must be an int")
    seed = int(seed)
    hp = resolve_hyperparameters(hyper)
    entry = CATALOG_MODELS[name]
    kind, base_name = entry.family, entry.base
    if kind in ("primitive", "beyond"):
        return _primitive(name, hp, n_attributes, n_classes, seed, nominal)
    if kind == "bagging":
        b = hp["bagging"]
        return BaggingClassifier(
            estimator=_primitive(base_name, hp, n_attributes, n_classes, seed, nominal),
            n_estimators=int(b["n_estimators"]),
            max_samples=float(b["max_samples"]),
            bootstrap=True,
            n_jobs=1,
            random_state=seed,
        )
    if kind == "boosting":
        b = hp["boosting"]
        return AdaBoostM1(
            estimator=_primitive(base_name, hp, n_attributes, n_classes, seed, nominal),
            n_estimators=int(b["n_estimators"]),
            use_resampling=b["use_resampling"],
            random_state=seed,
        )
    if kind == "stacking":
        stack, meta, cv = stacking_parts(base_name, hp, n_attributes, n_classes, seed, nominal)
        return StackingClassifier(
            estimators=stack,
            final_estimator=meta,
            cv=cv,
            stack_method="predict_proba",
            n_jobs=1,
            passthrough=False,
        )
    raise ConfigError("learning.models", f"unknown model '{name}'")


def too_few_rows_to_learn(name: str, hyper: Mapping[str, Any] | None, n_training_rows: int) -> str | None:
    """Why ``name`` cannot learn anything from ``n_training_rows`` rows, or None if it can.

    Gradient boosting grows no tree with fewer than two leaves of ``min_samples_leaf`` rows, and
    then predicts the class prior whatever the features. The twelve models of Section 5.2 are not
    checked: their trees split from four rows (leaves of two), and the network trains on any.
    """
    if name != "gradient_boosting":
        return None
    leaf = int(resolve_hyperparameters(hyper)["gradient_boosting"]["min_samples_leaf"])
    if n_training_rows >= 2 * leaf:
        return None
    return (f"gradient_boosting cannot split with {n_training_rows} training rows and min_samples_leaf {leaf} "
            f"(a split needs {2 * leaf}): it predicts the class prior; lower "
            "learning.hyperparameters.gradient_boosting.min_samples_leaf or use a model of the study")


def stacking_parts(
    meta_name: str,
    hyper: Mapping[str, Any] | None,
    n_attributes: int,
    n_classes: int,
    seed: int,
    nominal: Mapping[int, int] | None = None,
) -> tuple[list[tuple[str, BaseEstimator]], BaseEstimator, WekaStratifiedKFold]:
    """The parts of ``stacking_<meta_name>`` (5.2.2): the stack, the meta classifier, the inner CV.

    The stack is tree (bottom), forest and mlp (top), built with ``nominal`` as
    :func:`build_model`; the meta classifier sees their class probabilities (``3 * n_classes``
    numeric attributes); the inner CV is Weka's ``-X`` folds.
    """
    hp = resolve_hyperparameters(hyper)
    stack = [(m, _primitive(m, hp, n_attributes, n_classes, seed, nominal)) for m in _STACK_ORDER]
    meta_attributes = len(_STACK_ORDER) * n_classes  # base class-probability vectors
    meta = _primitive(meta_name, hp, meta_attributes, n_classes, seed)
    cv = WekaStratifiedKFold(n_splits=int(hp["stacking"]["cv_folds"]), random_state=seed)
    return stack, meta, cv

"""Learning and feature impact (Chapter 5): models, evaluation, impact analyses, persistence.

- :mod:`cloudsig.learning.models`: the twelve models of Section 5.2 and gradient-boosted trees beyond it (``build_model``).
- :mod:`cloudsig.learning.columns`: a matrix's attribute columns and their encoding.
- :mod:`cloudsig.learning.j48`: the J48 tree (a decision tree with J48's collapse step).
- :mod:`cloudsig.learning.folds`: Weka's stratified folds (Java's generator), ``make_folds``.
- :mod:`cloudsig.learning.boosting`: Weka's AdaBoost.M1.
- :mod:`cloudsig.learning.evaluation`: ``run_model``, one model's evaluation.
- :mod:`cloudsig.learning.metrics`: Weka's ROC areas, per-class measures, J48 tree size.
- :mod:`cloudsig.learning.impact`: attribute groups and the Section 5.3 analyses.
- :mod:`cloudsig.learning.infogain`: Weka's information-gain ranking with MDL discretization.
- :mod:`cloudsig.learning.persistence`: skops model files with checked metadata.

Its modules import scikit-learn; the package itself loads them on first use, and ``cloudsig``
itself does not import this package.
"""

from importlib import import_module
from typing import Any

#: Where each public name lives. They load on first use (PEP 562), so that importing a light
#: submodule (``cloudsig.learning.ablation``'s setting names, which the workflow reads when it
#: plans the jobs) does not import scikit-learn (~2.5 s).
_EXPORTS: dict[str, str] = {
    "AdaBoostM1": "boosting",
    "attribute_columns": "columns",
    "encode_features": "columns",
    "run_model": "evaluation",
    "make_folds": "folds",
    "descriptor_groups": "impact",
    "select_best": "impact",
    "singleton_sets": "impact",
    "subtraction_sets": "impact",
    "tree_top_attributes": "impact",
    "group_info_gain": "infogain",
    "info_gain_ranking": "infogain",
    "J48Tree": "j48",
    "j48_tree_size": "metrics",
    "per_class_roc_auc": "metrics",
    "weighted_roc_auc": "metrics",
    "DEFAULT_HYPERPARAMETERS": "models",
    "MODEL_NAMES": "models",
    "build_model": "models",
    "load_model": "persistence",
    "save_model": "persistence",
}


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'cloudsig.learning' has no attribute {name!r}")
    value = getattr(import_module(f"cloudsig.learning.{_EXPORTS[name]}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(list(globals()) + list(_EXPORTS))


__all__ = [
    "AdaBoostM1",
    "DEFAULT_HYPERPARAMETERS",
    "J48Tree",
    "MODEL_NAMES",
    "attribute_columns",
    "build_model",
    "descriptor_groups",
    "encode_features",
    "group_info_gain",
    "info_gain_ranking",
    "j48_tree_size",
    "load_model",
    "make_folds",
    "per_class_roc_auc",
    "run_model",
    "save_model",
    "select_best",
    "singleton_sets",
    "subtraction_sets",
    "tree_top_attributes",
    "weighted_roc_auc",
]

"""Learning and feature impact (Chapter 5), by role.

- :mod:`~cloudsig.learning.estimators`: the learners Weka ran, re-implemented (J48, RandomTree and
  RandomForest, the MultilayerPerceptron, AdaBoost.M1, stacking's base layer).
- :mod:`~cloudsig.learning.models`: the twelve models of Section 5.2 built from them
  (``build_model``); :mod:`~cloudsig.learning.columns`: a matrix's columns and their encoding.
- :mod:`~cloudsig.learning.metrics`: Weka's measures and the statistics of the verdicts
  (uncertainty of CV accuracies, paired tests).
- :mod:`~cloudsig.learning.model_selection`: Weka's folds, one model's evaluation
  (``run_model``) and the nested choice among candidates.
- :mod:`~cloudsig.learning.analyses`: the Section 5.3 impact analyses, information gain and the
  population / bins ablation.
- :mod:`~cloudsig.learning.study`: the learning stage's tasks as functions of files.

The layers import downward only: estimators and metrics know nothing of model selection, and
nothing here imports the recognizer (:mod:`cloudsig.recognizer`) or the reproduction.

Its modules import scikit-learn; the package itself loads them on first use, and ``cloudsig``
itself does not import this package.
"""

from importlib import import_module
from typing import Any

#: Where each public name lives. They load on first use (PEP 562), so that importing a light
#: submodule (``cloudsig.learning.analyses.ablation``'s setting names, which the workflow reads when it
#: plans the jobs) does not import scikit-learn (~2.5 s).
_EXPORTS: dict[str, str] = {
    "AdaBoostM1": "estimators.boosting",
    "attribute_columns": "columns",
    "encode_features": "columns",
    "run_model": "model_selection.evaluation",
    "make_folds": "model_selection.folds",
    "descriptor_groups": "analyses.impact",
    "select_best": "analyses.impact",
    "singleton_sets": "analyses.impact",
    "subtraction_sets": "analyses.impact",
    "tree_top_attributes": "analyses.impact",
    "group_info_gain": "analyses.infogain",
    "info_gain_ranking": "analyses.infogain",
    "J48Tree": "estimators.j48",
    "j48_tree_size": "metrics.weka",
    "per_class_roc_auc": "metrics.weka",
    "weighted_roc_auc": "metrics.weka",
    "DEFAULT_HYPERPARAMETERS": "models",
    "MODEL_NAMES": "models",
    "build_model": "models",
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
    "make_folds",
    "per_class_roc_auc",
    "run_model",
    "select_best",
    "singleton_sets",
    "subtraction_sets",
    "tree_top_attributes",
    "weighted_roc_auc",
]

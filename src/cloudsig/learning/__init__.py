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

This package imports scikit-learn; ``cloudsig`` itself does not import this package.
"""

from cloudsig.learning.boosting import AdaBoostM1
from cloudsig.learning.columns import attribute_columns, encode_features
from cloudsig.learning.evaluation import run_model
from cloudsig.learning.folds import make_folds
from cloudsig.learning.impact import (
    descriptor_groups,
    select_best,
    singleton_sets,
    subtraction_sets,
    tree_top_attributes,
)
from cloudsig.learning.infogain import group_info_gain, info_gain_ranking
from cloudsig.learning.j48 import J48Tree
from cloudsig.learning.metrics import j48_tree_size, per_class_roc_auc, weighted_roc_auc
from cloudsig.learning.models import DEFAULT_HYPERPARAMETERS, MODEL_NAMES, build_model
from cloudsig.learning.persistence import load_model, save_model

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

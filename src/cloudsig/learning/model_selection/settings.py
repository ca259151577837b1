"""The evaluation protocol of a configuration: folds, repeats and the learning seed (Section 5.2).

Light on purpose (no numpy, no scikit-learn): the workflow reads the seed when it plans the jobs.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["evaluation_settings", "learning_seed"]


def learning_seed(evaluation: Mapping[str, Any], seed: int) -> int:
    """The seed of the CV folds and the learners (Weka's ``-s``): ``evaluation.seed`` when set,
    else the global ``seed``. A separate setting lets the folds change while the data stay."""
    own = evaluation.get("seed")
    return int(seed if own is None else own)


def evaluation_settings(evaluation: Mapping[str, Any], seed: int) -> dict[str, Any]:
    """The evaluation section of a configuration and the seed, as :func:`run_model` takes them
    (the seed by :func:`learning_seed`). Under ``holdout``, ``train_cv`` (default on) also
    cross-validates the training rows with the ``cv`` section's folds and repeats."""
    cv = evaluation.get("cv", {})
    return {
        "protocol": evaluation.get("protocol", "cv"),
        "folds": int(cv.get("folds", 10)),
        "repeats": int(cv.get("repeats", 1)),
        "seed": learning_seed(evaluation, seed),
        "train_cv": bool(evaluation.get("train_cv", True)),
    }

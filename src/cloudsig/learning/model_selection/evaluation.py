"""Evaluation of the learning models: folds, Weka's metrics, one model's run (Section 5.2).

The dissertation measures every model with 10-fold cross-validation over the 300 objects
(Section 5.2) and reports accuracy, the number of correctly / incorrectly classified objects,
Weka's "Weighted Avg. ROC Area" (Figures 5.2, 5.7, 5.9), and for the tree its #Leaves, #Nodes
and building time (Table 5.1). :func:`run_model` computes all of these for one model, and also
supports a hold-out protocol (the dataset's own train/test split, as ModelNet results use).
"""

from __future__ import annotations

import dataclasses
import time
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from cloudsig.catalog.models import MODELS as CATALOG_MODELS
from cloudsig.caveats import CloudsigWarning
from cloudsig.errors import CloudsigError, ConfigError
from cloudsig.learning.estimators.boosting import AdaBoostM1
from cloudsig.learning.columns import attribute_columns, encode_features, nominal_attributes
from cloudsig.learning.model_selection.folds import Folds, make_folds
from cloudsig.learning.metrics.weka import _per_class, j48_tree_size, per_class_roc_auc, weighted_roc_auc
from cloudsig.learning.models import (
    MODEL_NAMES,
    build_model,
    mlp_hidden_units,
    resolve_hyperparameters,
    stacking_parts,
    too_few_rows_to_learn,
)
from cloudsig.learning.estimators.lockstep import Steps, contains_network, drive, fit_together, in_lockstep
from cloudsig.learning.estimators.stacking import FULL_FIT, BaseLayer, base_layer_steps, meta_fit_predict
from cloudsig.progress import Progress

__all__ = [
    "DEFAULT_EVALUATION",
    "Folds",
    "class_probabilities",
    "compute_base_layers",
    "evaluation_splits",
    "j48_tree_size",
    "make_folds",
    "per_class_roc_auc",
    "run_model",
    "weighted_roc_auc",
]

#: Evaluation defaults: the dissertation's 10-fold CV (Weka's default seed is 1).
DEFAULT_EVALUATION: dict[str, Any] = {
    "protocol": "cv",
    "folds": 10,
    "repeats": 1,
    "seed": 1,
    "stratification": "weka",
    "min_class_policy": "error",
    "train_cv": False,
}


# --------------------------------------------------------------------------------------
# one model's run
# --------------------------------------------------------------------------------------
def _resolve_evaluation(evaluation: Mapping[str, Any] | None) -> dict[str, Any]:
    ev = dict(DEFAULT_EVALUATION)
    for key, val in (evaluation or {}).items():
        if key not in ev:
            raise ConfigError(f"evaluation.{key}", f"unknown; use {list(ev)}")
        ev[key] = val
    if ev["protocol"] not in ("cv", "holdout"):
        raise ConfigError("evaluation.protocol", "must be 'cv' or 'holdout'")
    for key in ("folds", "repeats", "seed"):
        if isinstance(ev[key], bool) or not isinstance(ev[key], (int, np.integer)):
            raise ConfigError(f"evaluation.{key}", "must be an integer")
    if not isinstance(ev["train_cv"], bool):
        raise ConfigError("evaluation.train_cv", "must be true or false")
    return ev


def _in_class_order(proba: NDArray, proba_classes: NDArray, classes: NDArray) -> NDArray[np.float64]:
    """``proba`` (columns ``proba_classes``) in the column order of ``classes`` (zeros for
    classes the model never saw)."""
    out = np.zeros((proba.shape[0], len(classes)), dtype=np.float64)
    out[:, np.searchsorted(classes, np.asarray(proba_classes).astype(str))] = proba
    return out


def class_probabilities(model: Any, X: NDArray, classes: NDArray) -> NDArray[np.float64]:
    """A fitted model's class probabilities in the column order of ``classes`` (zeros for
    classes it never saw)."""
    p = np.asarray(model.predict_proba(X), dtype=np.float64)
    return _in_class_order(p, model.classes_, classes)


def evaluation_splits(
    df: pd.DataFrame, evaluation: Mapping[str, Any] | None
) -> tuple[NDArray[np.int64], NDArray[np.int64], Folds]:
    """The rows a model is fitted on, the rows it is tested on, and the CV folds (5.2).

    ``cv``: every row, and :func:`make_folds` (the same folds for every model). ``holdout``:
    the ``train`` rows and the ``test`` rows of the matrix's ``split`` column, as one split
    (the CV on the training rows, ``train_cv``, is :func:`training_folds`).
    """
    ev = _resolve_evaluation(evaluation)
    if ev["protocol"] == "holdout":
        fit_rows, test_rows = _holdout_rows(df)
        return fit_rows, test_rows, [[(fit_rows, test_rows)]]
    rows = np.arange(len(df))
    return rows, rows, _folds_of(df["label"].astype(str).to_numpy(), ev)


def training_folds(df: pd.DataFrame, evaluation: Mapping[str, Any] | None) -> Folds:
    """Under ``holdout`` with ``train_cv``, the k-fold CV of the ``train`` rows alone, as row
    numbers of ``df``: the folds of the study's protocol, made without ever seeing a test row,
    so that paired fold tests (5.2) can run on a dataset with its own split. Empty otherwise."""
    ev = _resolve_evaluation(evaluation)
    if ev["protocol"] != "holdout" or not ev["train_cv"]:
        return []
    fit_rows, _ = _holdout_rows(df)
    folds = _folds_of(df["label"].astype(str).to_numpy()[fit_rows], ev)
    return [[(fit_rows[tr], fit_rows[te]) for tr, te in repeat] for repeat in folds]


def _holdout_rows(df: pd.DataFrame) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The ``train`` and the ``test`` rows of a matrix's ``split`` column."""
    if "split" not in df.columns:
        raise CloudsigError("holdout protocol needs a 'split' column")
    split = df["split"].astype(str).to_numpy()
    fit_rows = np.flatnonzero(split == "train")
    test_rows = np.flatnonzero(split == "test")
    if len(fit_rows) == 0 or len(test_rows) == 0:
        raise CloudsigError(
            f"holdout protocol needs train and test rows; found {len(fit_rows)} train "
            f"and {len(test_rows)} test"
        )
    return fit_rows, test_rows


def _folds_of(labels: NDArray, ev: Mapping[str, Any]) -> Folds:
    return make_folds(labels, int(ev["folds"]), int(ev["repeats"]), int(ev["seed"]),
                      stratification=ev["stratification"], min_class_policy=ev["min_class_policy"])


def _layer_for(
    layers: Mapping[tuple[int, int], BaseLayer], key: tuple[int, int], tr: NDArray, te: NDArray
) -> BaseLayer:
    """The shared layer of split ``key``, checked to have been fitted on the same rows."""
    layer = layers.get(key)
    if layer is None or not (np.array_equal(layer.train_rows, tr) and np.array_equal(layer.test_rows, te)):
        raise CloudsigError(
            f"the stacking base layer has no split {key} with these rows: it was computed with "
            "another evaluation protocol, folds or seed"
        )
    return layer


@dataclass(frozen=True, eq=False)
class _Problem:
    """A feature matrix made ready for the models of 5.2: encoded attributes, labels, the rows
    to fit and test, the folds, and the resolved settings."""

    evaluation: dict[str, Any]
    hyper: dict[str, dict[str, Any]]
    columns: list[str]
    X: NDArray
    y: NDArray
    fit_rows: NDArray[np.int64]
    test_rows: NDArray[np.int64]
    splits: Folds
    train_folds: Folds

    @property
    def seed(self) -> int:
        return int(self.evaluation["seed"])

    @property
    def holdout(self) -> bool:
        return self.evaluation["protocol"] == "holdout"

    @property
    def classes(self) -> NDArray:
        return np.unique(self.y[self.fit_rows])

    @property
    def nominal(self) -> dict[int, int]:
        """The nominal attributes among the columns (:func:`nominal_attributes`)."""
        return nominal_attributes(self.columns)

    @property
    def cv_folds(self) -> Folds:
        """The folds a run cross-validates: the protocol's under ``cv``, the training rows'
        under ``holdout`` (none without ``train_cv``)."""
        return self.train_folds if self.holdout else self.splits

    def fit_plan(self) -> list[tuple[tuple[int, int], NDArray[np.int64], NDArray[np.int64], int]]:
        """Every fit of a run as ``(key, train rows, test rows, seed)``: first
        :data:`~cloudsig.learning.estimators.stacking.FULL_FIT` on all fit rows (tested on the test rows
        under ``holdout``, on none under ``cv``) with ``seed``, then each fold ``(repeat, fold)`` of
        :attr:`cv_folds` with ``seed + repeat``."""
        full_test = self.test_rows if self.holdout else self.test_rows[:0]
        return [(FULL_FIT, self.fit_rows, full_test, self.seed)] + [
            ((r, f), tr, te, self.seed + r)
            for r, rep in enumerate(self.cv_folds) for f, (tr, te) in enumerate(rep)]

    def describe(self, key: tuple[int, int], train_rows: NDArray) -> str:
        """A fit of :meth:`fit_plan` as a progress line says it: ``"fold 3/10"`` (``"repeat 2
        fold 3/10"`` with repeats) or ``"all 300 training rows"``."""
        if key == FULL_FIT:
            return f"all {len(train_rows)} training rows"
        repeat, fold = key
        where = f"fold {fold + 1}/{len(self.cv_folds[repeat])}"
        where = f"repeat {repeat + 1} {where}" if len(self.cv_folds) > 1 else where
        return f"training-split CV {where}" if self.holdout else where


def _prepare(
    df: pd.DataFrame,
    hyper: Mapping[str, Any] | None,
    evaluation: Mapping[str, Any] | None,
    columns: Sequence[str] | None,
    dtype: type,
) -> _Problem:
    """Resolve the settings, check the matrix, encode it and make its splits."""
    ev = _resolve_evaluation(evaluation)
    hp = resolve_hyperparameters(hyper)
    for col in ("object_id", "label"):
        if col not in df.columns:
            raise CloudsigError(f"feature matrix lacks column '{col}'")
    cols = list(columns) if columns is not None else attribute_columns(df)
    if not cols:
        raise CloudsigError("no attribute columns to learn from")
    fit_rows, test_rows, splits = evaluation_splits(df, ev)
    return _Problem(ev, hp, cols, encode_features(df, cols, dtype=dtype),
                    df["label"].astype(str).to_numpy(), fit_rows, test_rows, splits,
                    training_folds(df, ev))


def compute_base_layers(
    df: pd.DataFrame,
    hyper: Mapping[str, Any] | None = None,
    evaluation: Mapping[str, Any] | None = None,
    columns: Sequence[str] | None = None,
    n_threads: int = 1,
    dtype: type = np.float32,
    progress_label: str = "stacking base layer",
) -> dict[tuple[int, int], BaseLayer]:
    """The stacking base layer of every fit :func:`run_model` makes (5.2.2), computed once.

    Keys and seeds are those of the run's fit plan: :data:`~cloudsig.learning.estimators.stacking.FULL_FIT`
    for the fit on all training rows (with the test rows under ``holdout``), ``(repeat, fold)``
    for each CV fold. A progress line (:mod:`cloudsig.progress`, job ``progress_label``)
    follows each split.
    """
    problem = _prepare(df, hyper, evaluation, columns, dtype)
    n_attr, n_cls = len(problem.columns), len(problem.classes)
    full_fit, *fold_fits = problem.fit_plan()
    progress = Progress(progress_label, 1 + len(fold_fits), "split")

    def layer_steps(key: tuple[int, int], tr: NDArray, te: NDArray, s: int) -> Steps[BaseLayer]:
        # the meta classifier's name does not change the stack or the inner CV
        stack, _, cv = stacking_parts("tree", problem.hyper, n_attr, n_cls, s, problem.nominal)
        return base_layer_steps(stack, cv, problem.X, problem.y, tr, te)

    def finished(i: int) -> None:
        key, tr, _, _ = fold_fits[i]
        progress.step(problem.describe(key, tr))

    with threadpool_limits(limits=int(n_threads)):
        layers = {FULL_FIT: drive(layer_steps(*full_fit), on_trained=_network_note(progress))}
        progress.step(problem.describe(FULL_FIT, full_fit[1]))
        t0 = time.perf_counter()
        folds = drive(in_lockstep([layer_steps(*fit) for fit in fold_fits], finished),
                      on_trained=_network_note(progress))
    share = (time.perf_counter() - t0) / max(len(fold_fits), 1)
    for (key, *_), layer in zip(fold_fits, folds):
        # the folds' layers were fitted together: each is charged an equal share of the time
        layers[key] = dataclasses.replace(layer, fit_time_s=share)
    return layers


def _network_note(progress: Progress) -> Callable[[int, int], None]:
    """A callback that notes each stacked pass of networks in ``progress``'s log: the fits of
    a lockstep step end together, so within a step this is the only sign of work done."""
    def note(done: int, total: int) -> None:
        progress.note(f"networks {done}/{total} of this step trained")

    return note


def _fit_all(jobs: list[tuple[Any, NDArray, NDArray]], progress: Progress, details: list[str]) -> list[Any]:
    """Fit independent ``(model, X, y)`` jobs, one progress line each when a job is done.

    Models with networks fit in lockstep (:func:`~cloudsig.learning.estimators.lockstep.fit_together`),
    so that their networks train in stacked passes; the others one after the other.
    """
    if any(contains_network(model) for model, _, _ in jobs):
        return fit_together(jobs, on_finished=lambda i: progress.step(details[i]),
                            on_trained=_network_note(progress))
    fitted = []
    for (model, X, y), detail in zip(jobs, details):
        fitted.append(model.fit(X, y))
        progress.step(detail)
    return fitted


def _predictions_frame(records: Sequence[tuple[int, NDArray, NDArray, NDArray]], object_ids: NDArray,
                       y: NDArray, classes: NDArray) -> pd.DataFrame:
    """One row per ``(repeat, fold ids, test rows, probabilities)`` record's object, in repeat
    and fold order: ``object_id``, ``repeat``, ``fold``, ``true``, ``predicted`` (the most
    probable class) and ``proba.<class>``."""
    frames = []
    for r, fold_ids, te, proba in records:
        frame = pd.DataFrame({
            "object_id": object_ids[te],
            "repeat": np.full(len(te), r, dtype=np.int64),
            "fold": fold_ids,
            "true": y[te],
            "predicted": classes[np.argmax(proba, axis=1)],
        })
        probs = pd.DataFrame(proba, columns=[f"proba.{c}" for c in classes])
        frames.append(pd.concat([frame, probs], axis=1))
    predictions = pd.concat(frames, ignore_index=True)
    return predictions.sort_values(["repeat", "fold"], kind="stable").reset_index(drop=True)


def _training_cv_metrics(predictions: pd.DataFrame, problem: _Problem, cv_time: float) -> dict[str, Any]:
    """The cross-validation of the training rows under ``holdout`` (``train_cv``), with the
    keys a ``cv`` run has at its top level: what the reproduction summary pairs on a dataset
    with its own split, learned from training rows only."""
    classes = problem.classes
    n_rep = len(problem.train_folds)
    proba_cols = [f"proba.{c}" for c in classes]
    accs, aucs = [], []
    for r in range(n_rep):
        sub = predictions[predictions["repeat"] == r]
        accs.append(float(np.mean(sub["true"].to_numpy() == sub["predicted"].to_numpy())))
        aucs.append(weighted_roc_auc(sub["true"].to_numpy(), sub[proba_cols].to_numpy(), classes))
    folds = _fold_metrics(predictions, n_rep, classes)
    uncertainty = cv_uncertainty(folds[0], problem.train_folds, float(np.mean(accs)))
    n_correct = int((predictions["true"] == predictions["predicted"]).sum())
    return {
        "protocol": "cv",
        "folds": int(problem.evaluation["folds"]),
        "repeats": n_rep,
        "n_objects": int(len(problem.fit_rows)),
        **_scores(accs, aucs, folds, uncertainty, n_correct, len(predictions), holdout=False),
        "cv_time_s": float(cv_time),
    }


def _scores(accs: Sequence[float], aucs: Sequence[float],
            folds: tuple[list[list[float]], list[list[int]], list[list[float]]], uncertainty: Mapping[str, Any],
            n_correct: int, n_predictions: int, holdout: bool) -> dict[str, Any]:
    """A run's scores, from its per-repeat accuracies and ROC areas, its per-fold values
    (:func:`_fold_metrics`) and its accuracy's uncertainty: the keys a run's metrics and its
    training-split CV (``train_cv``) share."""
    fold_accs, fold_sizes, fold_rocs = folds
    return {
        "accuracy": float(np.mean(accs)),
        "accuracy_std": float(np.std(accs, ddof=1)) if len(accs) > 1 else 0.0,
        **uncertainty,
        "fold_accuracies": fold_accs,
        "fold_sizes": fold_sizes,
        "fold_weighted_roc_auc": fold_rocs,
        "n_correct": n_correct,
        "n_incorrect": n_predictions - n_correct,
        "weighted_roc_auc": float(np.mean(aucs)),
        **roc_interval(fold_rocs, uncertainty["test_train_ratio"], float(np.mean(aucs)), holdout),
    }


def _model_details(name: str, model: Any, n_attr: int, n_cls: int, hp: dict) -> dict[str, Any]:
    info: dict[str, Any] = {}
    if name == "tree":
        info["n_leaves"], info["n_nodes"] = j48_tree_size(model)
    if isinstance(model, AdaBoostM1):
        info["n_models"] = int(model.n_models_)
        info["boosting_resampling"] = bool(model.resampling_)
    if "mlp" in name.split("_"):
        info["mlp_hidden_units"] = mlp_hidden_units(hp["mlp"]["hidden"], n_attr, n_cls)
    if name.startswith("stacking_"):
        info["stacking_cv_folds"] = int(hp["stacking"]["cv_folds"])
    return info


def _fold_metrics(
    predictions: pd.DataFrame, n_repeats: int, classes: NDArray
) -> tuple[list[list[float]], list[list[int]], list[list[float]]]:
    """Per repeat, each fold's accuracy, test size and weighted ROC area: the units a paired
    test pairs (Weka Experimenter records the same per-fold values)."""
    accs: list[list[float]] = []
    sizes: list[list[int]] = []
    rocs: list[list[float]] = []
    hit = predictions["true"].to_numpy() == predictions["predicted"].to_numpy()
    proba = predictions[[f"proba.{c}" for c in classes]].to_numpy()
    true = predictions["true"].to_numpy()
    repeats, folds = predictions["repeat"].to_numpy(), predictions["fold"].to_numpy()
    for r in range(n_repeats):
        in_repeat = repeats == r
        masks = [in_repeat & (folds == f) for f in np.unique(folds[in_repeat])]
        accs.append([float(np.mean(hit[m])) for m in masks])
        sizes.append([int(m.sum()) for m in masks])
        rocs.append([weighted_roc_auc(true[m], proba[m], classes) for m in masks])
    return accs, sizes, rocs


def accuracy_uncertainty(
    fold_accuracies: Sequence[Sequence[float]],
    fold_sizes: Sequence[Sequence[int]],
    problem: _Problem,
    accuracy: float,
    alpha: float = 0.05,
) -> dict[str, Any]:
    """The standard error and ``1 - alpha`` interval of a run's accuracy.

    Cross-validation: the ``k x r`` fold accuracies' corrected variance of their mean,
    ``(1/(k r) + n_test/n_train) s^2`` (Nadeau and Bengio; Weka Experimenter's corrected
    tester), since the folds' training sets overlap and the plain ``s^2/(k r)`` understates the
    spread; the t interval (``k r - 1`` degrees of freedom) is centred on the run's accuracy.
    Hold-out: the binomial standard error over the test objects (one split gives no spread of
    folds) and the normal interval, clipped to [0, 1].
    """
    from cloudsig.learning.metrics.uncertainty import binomial_standard_error, clipped_interval

    if problem.holdout:
        n_test = int(sum(sum(s) for s in fold_sizes))
        se = binomial_standard_error(accuracy, n_test)
        low, high = clipped_interval(accuracy, se, None, alpha)
        return {"accuracy_se": se, "accuracy_ci_low": low, "accuracy_ci_high": high,
                "accuracy_alpha": alpha,
                "accuracy_se_method": f"binomial over the {n_test} test objects",
                "test_train_ratio": n_test / max(len(problem.fit_rows), 1)}
    return cv_uncertainty(fold_accuracies, problem.splits, accuracy, alpha)


def cv_uncertainty(fold_accuracies: Sequence[Sequence[float]], folds: Folds, accuracy: float,
                   alpha: float = 0.05) -> dict[str, Any]:
    """The corrected (Nadeau-Bengio) standard error and t interval of a cross-validated
    accuracy over ``folds`` (the cross-validation case of :func:`accuracy_uncertainty`)."""
    from cloudsig.learning.metrics.uncertainty import clipped_interval, mean_estimate

    n_test = sum(len(te) for rep in folds for _, te in rep)
    n_train = sum(len(tr) for rep in folds for tr, _ in rep)
    ratio = n_test / n_train
    values = [a for rep in fold_accuracies for a in rep]
    se = mean_estimate(values, ratio, alpha).standard_error
    low, high = clipped_interval(accuracy, se, len(values), alpha)
    return {"accuracy_se": se, "accuracy_ci_low": low, "accuracy_ci_high": high,
            "accuracy_alpha": alpha,
            "accuracy_se_method": f"corrected resampled (Nadeau-Bengio) over {len(values)} folds",
            "test_train_ratio": ratio}


def roc_interval(fold_rocs: Sequence[Sequence[float]], ratio: float, roc: float, holdout: bool,
                 alpha: float = 0.05) -> dict[str, float]:
    """The ``1 - alpha`` interval of a run's weighted ROC area from its per-fold areas (the
    corrected variance of :func:`accuracy_uncertainty`); NaN for a hold-out run (one split) or
    when a fold has no area (too few classes in it)."""
    from cloudsig.learning.metrics.uncertainty import clipped_interval, fold_standard_error

    values = [v for rep in fold_rocs for v in rep]
    if holdout or len(values) < 2 or not np.all(np.isfinite(values)):
        return {"weighted_roc_auc_ci_low": float("nan"), "weighted_roc_auc_ci_high": float("nan")}
    low, high = clipped_interval(roc, fold_standard_error(values, ratio), len(values), alpha)
    return {"weighted_roc_auc_ci_low": low, "weighted_roc_auc_ci_high": high}


def run_model(
    df: pd.DataFrame,
    model_name: str,
    hyper: Mapping[str, Any] | None = None,
    evaluation: Mapping[str, Any] | None = None,
    columns: Sequence[str] | None = None,
    n_threads: int = 1,
    dtype: type = np.float32,
    return_model: bool = False,
    base_layers: Mapping[tuple[int, int], BaseLayer] | None = None,
    progress_label: str | None = None,
) -> tuple[dict[str, Any], pd.DataFrame] | tuple[dict[str, Any], pd.DataFrame, Any]:
    """Evaluate one model of Section 5.2 on a feature matrix, as Weka's Explorer reports it.

    Parameters
    ----------
    df : DataFrame
        Feature matrix: ``object_id``, ``label``, ``split`` and the attribute columns.
    model_name : str
        One of :data:`cloudsig.learning.models.MODEL_NAMES`.
    hyper : mapping or None
        Hyperparameters (see ``DEFAULT_HYPERPARAMETERS``).
    evaluation : mapping or None
        ``protocol`` (``"cv"``: k-fold CV over all rows, the dissertation's; ``"holdout"``: fit
        on ``split == "train"``, test on ``split == "test"``), ``folds``, ``repeats``, ``seed``,
        ``stratification`` and ``min_class_policy`` (see :func:`make_folds`).
    columns : sequence of str or None
        Attributes to use (default: all, :func:`attribute_columns`); the impact analyses
        (Section 5.3) pass subsets.
    n_threads : int
        BLAS/OpenMP threads while fitting and predicting (threadpoolctl); estimators use
        ``n_jobs=1``.
    dtype : numpy dtype
        Feature dtype (float32 by default: trees use it internally; it speeds the MLP).
    return_model : bool
        Also return the model fitted on all rows (cv) or on the train rows (holdout).
    base_layers : mapping or None
        For ``stacking_*`` only: the shared base layer of every split, from
        :func:`compute_base_layers` with the same data, hyperparameters, evaluation and columns.
        Only the meta classifier is then fitted; the predictions are those of the full model,
        and ``build_time_s`` / ``cv_time_s`` include the base layer's fit times.
    progress_label : str or None
        The job its progress lines name (:mod:`cloudsig.progress`; default ``model_name``): one
        line after each fit, the fit on all rows and every fold of every repeat.

    Returns
    -------
    metrics : dict
        JSON-ready: ``accuracy`` (mean over repeats), ``accuracy_std``,
        ``accuracy_per_repeat``, ``accuracy_se`` with its ``accuracy_ci_low`` /
        ``accuracy_ci_high`` (:func:`accuracy_uncertainty`), ``fold_accuracies`` and
        ``fold_sizes`` and ``fold_weighted_roc_auc`` (per repeat, per fold: what paired tests
        pair), ``test_train_ratio``, ``n_leaves_per_fold`` / ``n_nodes_per_fold`` (tree),
        ``n_correct``/``n_incorrect`` (summed over repeats, as the
        confusion matrix), ``weighted_roc_auc`` (+ ``_std``, ``_per_repeat``), ``per_class``
        (precision, recall, f1, support, roc_auc), ``confusion_matrix`` (``labels``,
        ``matrix``: rows true, columns predicted), ``build_time_s`` (fit on all data, Weka's
        "time taken to build model"), ``cv_time_s``, and where they apply ``n_leaves``,
        ``n_nodes`` (J48 counts of the tree fitted on all data), ``n_models`` (boosting),
        ``mlp_hidden_units``, ``stacking_cv_folds``.
    predictions : DataFrame
        One row per object and repeat: ``object_id``, ``repeat``, ``fold``, ``true``,
        ``predicted`` and ``proba.<class>`` for each class.
    """
    if model_name not in MODEL_NAMES:
        raise ConfigError("learning.models", f"unknown model '{model_name}'")
    problem = _prepare(df, hyper, evaluation, columns, dtype)
    ev, hp, seed = problem.evaluation, problem.hyper, problem.seed
    X_all, y_all, test_rows, splits = problem.X, problem.y, problem.test_rows, problem.splits
    classes = problem.classes
    n_attr, n_cls = len(problem.columns), len(classes)
    shared = base_layers is not None
    if shared and not model_name.startswith("stacking_"):
        raise ValueError(f"a stacking base layer was given for '{model_name}', which does not stack")
    if shared and return_model:
        raise ValueError("a shared base layer gives no single estimator: fit without base_layers")

    def proba_of(model: Any, te: NDArray) -> NDArray:
        """Probabilities of rows ``te`` (columns ``classes``) from a fitted model."""
        return class_probabilities(model, X_all[te], classes) if len(te) else np.zeros((0, n_cls))

    def shared_fit_predict(key: tuple[int, int], tr: NDArray, te: NDArray, s: int) -> tuple[NDArray, float]:
        """The meta classifier on split ``key``'s shared base layer: probabilities, fit time."""
        layer = _layer_for(base_layers, key, tr, te)
        _, meta, _ = stacking_parts(CATALOG_MODELS[model_name].base, hp, n_attr, n_cls, s)
        proba, proba_classes, meta_time = meta_fit_predict(meta, layer)
        return _in_class_order(proba, proba_classes, classes), layer.fit_time_s + meta_time

    fold_models_n: list[int] = []
    fold_tree_sizes: list[tuple[int, int]] = []
    records = []
    full_fit, *fold_fits = problem.fit_plan()
    reason = too_few_rows_to_learn(model_name, hp, min(len(tr) for _, tr, _, _ in (full_fit, *fold_fits)))
    if reason is not None:
        warnings.warn(reason, CloudsigWarning, stacklevel=2)
    progress = Progress(progress_label or model_name, 1 + len(fold_fits), "fit")
    details = [problem.describe(key, tr) for key, tr, _, _ in fold_fits]
    full_model = None
    with threadpool_limits(limits=int(n_threads)):
        if shared:
            proba, build_time = shared_fit_predict(*full_fit)
            progress.step(problem.describe(full_fit[0], full_fit[1]))
            t1 = time.perf_counter()
            fold_probas = []
            for fit, detail in zip(fold_fits, details):
                fold_probas.append(shared_fit_predict(*fit)[0])
                progress.step(detail)
            cv_time = time.perf_counter() - t1
            cv_time += sum(layer.fit_time_s for key, layer in base_layers.items() if key != FULL_FIT)
        else:
            t0 = time.perf_counter()
            full_model = _fit_all([(build_model(model_name, hp, n_attr, n_cls, full_fit[3], problem.nominal),
                                    X_all[full_fit[1]], y_all[full_fit[1]])], progress,
                                  [problem.describe(full_fit[0], full_fit[1])])[0]
            build_time = time.perf_counter() - t0
            proba = proba_of(full_model, full_fit[2])
            t1 = time.perf_counter()
            fold_models = _fit_all([(build_model(model_name, hp, n_attr, n_cls, s, problem.nominal), X_all[tr], y_all[tr])
                                    for _, tr, _, s in fold_fits], progress, details)
            fold_probas = [proba_of(m, te) for m, (_, _, te, _) in zip(fold_models, fold_fits)]
            cv_time = time.perf_counter() - t1
            for m in fold_models:
                if isinstance(m, AdaBoostM1):
                    fold_models_n.append(int(m.n_models_))
                if model_name == "tree":
                    fold_tree_sizes.append(j48_tree_size(m))
        cv_records = [(r, np.full(len(te), f, dtype=np.int64), te, fold_proba)
                      for ((r, f), _, te, _), fold_proba in zip(fold_fits, fold_probas)]
        if problem.holdout:
            full_test = full_fit[2]
            records.append((0, np.zeros(len(full_test), dtype=np.int64), full_test, proba))
        else:
            records = cv_records

    object_ids = df["object_id"].astype(str).to_numpy()
    predictions = _predictions_frame(records, object_ids, y_all, classes)
    # metrics
    proba_cols = [f"proba.{c}" for c in classes]
    n_rep = int(predictions["repeat"].max()) + 1
    accs, aucs = [], []
    per_class_auc: dict[str, list[float]] = {}
    label_order = list(classes) + sorted(set(predictions["true"]) - set(classes))
    index = {c: i for i, c in enumerate(label_order)}
    cm = np.zeros((len(label_order), len(label_order)), dtype=np.int64)
    for r in range(n_rep):
        sub = predictions[predictions["repeat"] == r]
        t = sub["true"].to_numpy()
        p = sub["predicted"].to_numpy()
        accs.append(float(np.mean(t == p)))
        P = sub[proba_cols].to_numpy()
        aucs.append(weighted_roc_auc(t, P, classes))
        for c, a in per_class_roc_auc(t, P, classes).items():
            per_class_auc.setdefault(c, []).append(a)
        np.add.at(cm, ([index[v] for v in t], [index[v] for v in p]), 1)
    per_class = _per_class(cm, np.asarray(label_order))
    for c, vals in per_class.items():
        vals["roc_auc"] = float(np.mean(per_class_auc[c])) if c in per_class_auc else None
    n_correct = int(np.trace(cm))
    folds = _fold_metrics(predictions, n_rep, classes)
    uncertainty = accuracy_uncertainty(folds[0], folds[1], problem, float(np.mean(accs)))
    metrics: dict[str, Any] = {
        "model": model_name,
        "protocol": ev["protocol"],
        "folds": int(ev["folds"]) if ev["protocol"] == "cv" else None,
        "folds_used": len(splits[0]),
        "repeats": n_rep,
        "seed": seed,
        "n_objects": int(len(test_rows)),
        "n_attributes": n_attr,
        "n_classes": n_cls,
        **_scores(accs, aucs, folds, uncertainty, n_correct, int(cm.sum()), problem.holdout),
        "accuracy_per_repeat": accs,
        "weighted_roc_auc_std": float(np.std(aucs, ddof=1)) if n_rep > 1 else 0.0,
        "weighted_roc_auc_per_repeat": aucs,
        "build_time_s": float(build_time),
        "cv_time_s": float(cv_time) if ev["protocol"] == "cv" else 0.0,
        "n_threads": int(n_threads),
        "per_class": per_class,
        "confusion_matrix": {"labels": [str(c) for c in label_order], "matrix": cm.tolist()},
    }
    if problem.holdout and problem.train_folds:
        metrics["train_cv"] = _training_cv_metrics(
            _predictions_frame(cv_records, object_ids, y_all, classes), problem, cv_time)
    metrics.update(_model_details(model_name, full_model, n_attr, n_cls, hp))
    if fold_models_n:
        metrics["n_models_per_fold"] = fold_models_n
    if fold_tree_sizes:
        metrics["n_leaves_per_fold"] = [leaves for leaves, _ in fold_tree_sizes]
        metrics["n_nodes_per_fold"] = [nodes for _, nodes in fold_tree_sizes]
    if return_model:
        return metrics, predictions, full_model
    return metrics, predictions

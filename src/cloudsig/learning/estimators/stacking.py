"""Stacking's base layer, computed once per feature vector and shared by the three stacking models.

Section 5.2.2 stacks the same three classifiers (decision tree, random forest, neural network)
under three meta classifiers: ``stacking_tree``, ``stacking_mlp`` and ``stacking_forest`` differ
only in the model trained on the base layer's class probabilities. Fitting the base layer is
nearly all of a stacking run's cost (per evaluation split: the three base models on the split's
training rows, plus an inner 10-fold cross-validation of each), so the workflow computes it once
per vector (:func:`compute_base_layers`, rule ``stacking_base_layer``) and each stacking run only
fits its meta classifier on it (:func:`meta_fit_predict`).

:func:`base_layer_steps` reproduces exactly what ``sklearn.ensemble.StackingClassifier`` (as
:func:`cloudsig.learning.models.build_model` builds it) does in ``fit`` and ``predict_proba``:
labels encoded in sorted order; each base model fitted on all training rows; its out-of-fold
class probabilities from the inner cross-validation as the meta classifier's training input;
in the binary case the first probability column dropped. The shared and the one-model paths
give identical predictions (tests/test_stacking.py).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from sklearn.base import BaseEstimator, clone
from sklearn.preprocessing import LabelEncoder

from cloudsig.errors import CloudsigError
from cloudsig.learning.estimators.lockstep import Steps, fit_steps, in_lockstep

__all__ = [
    "FULL_FIT",
    "BaseLayer",
    "base_layer_steps",
    "layers_from_frame",
    "layers_to_frame",
    "meta_fit_predict",
]

#: Key of the base layer fitted on all training rows (the model whose build time Weka reports).
FULL_FIT: tuple[int, int] = (-1, -1)


@dataclass(frozen=True)
class BaseLayer:
    """The base layer of one stacking fit: the meta classifier's training and test inputs.

    ``classes`` are the training rows' classes in sorted order (the encoding of the meta
    classifier's targets ``y_encoded``); ``meta_train[i]`` are the out-of-fold base
    probabilities of training row ``train_rows[i]``; ``meta_test[j]`` the probabilities of test
    row ``test_rows[j]`` from the base models fitted on all training rows. ``fit_time_s`` is
    the time to fit the layer.
    """

    classes: NDArray[np.str_]
    train_rows: NDArray[np.int64]
    test_rows: NDArray[np.int64]
    y_encoded: NDArray[np.int64]
    meta_train: NDArray[np.float64]
    meta_test: NDArray[np.float64]
    fit_time_s: float


def _stacked(predictions: list[NDArray], n_classes: int) -> NDArray[np.float64]:
    """StackingClassifier's ``_concatenate_predictions`` for ``predict_proba`` outputs."""
    if n_classes == 2:
        predictions = [p[:, 1:] for p in predictions]
    return np.hstack(predictions)


def base_layer_steps(
    estimators: list[tuple[str, BaseEstimator]],
    cv: Any,
    X: NDArray,
    y: NDArray,
    train_rows: NDArray[np.int64],
    test_rows: NDArray[np.int64],
) -> Steps[BaseLayer]:
    """Fit the stacked ``estimators`` on ``X[train_rows]`` and build the meta inputs (5.2.2), as
    a step generator (:mod:`.lockstep`; ``drive(base_layer_steps(...))`` runs it alone).

    ``cv`` is the inner cross-validation that gives the meta classifier's training inputs
    (Weka's ``-X 10``); ``estimators`` are unfitted (they are cloned). Every base model of the
    split and of its inner folds is fitted in one step, so that their networks (and those of
    other splits driven in lockstep) train in stacked passes.

    The out-of-fold probabilities are ``cross_val_predict``'s with ``method="predict_proba"``:
    each inner fold's model predicts its test rows, and a class absent from its training rows
    gets probability 0. ``fit_time_s`` is the time from the first step to the end, which in
    lockstep includes the other generators' steps.
    """
    t0 = time.perf_counter()
    encoder = LabelEncoder().fit(y[train_rows])
    y_encoded = encoder.transform(y[train_rows])
    X_train, X_test = X[train_rows], X[test_rows]
    n_classes = len(encoder.classes_)
    inner = list(cv.split(X_train, y_encoded))
    jobs = [(clone(est), X_train, y_encoded) for _, est in estimators]
    jobs += [(clone(est), X_train[fit], y_encoded[fit]) for _, est in estimators for fit, _ in inner]
    fitted = yield from in_lockstep([fit_steps(*job) for job in jobs])
    full, per_fold = fitted[: len(estimators)], fitted[len(estimators) :]
    out_of_fold = []
    for e in range(len(estimators)):
        proba = np.zeros((len(train_rows), n_classes), dtype=np.float64)
        for (_, held_out), model in zip(inner, per_fold[e * len(inner) : (e + 1) * len(inner)]):
            proba[np.ix_(held_out, model.classes_)] = model.predict_proba(X_train[held_out])
        out_of_fold.append(proba)
    meta_train = _stacked(out_of_fold, n_classes)
    if len(test_rows):  # predict_proba refuses zero rows
        meta_test = _stacked([est.predict_proba(X_test) for est in full], n_classes)
    else:
        meta_test = np.zeros((0, meta_train.shape[1]))
    return BaseLayer(
        classes=np.asarray(encoder.classes_).astype(str),
        train_rows=np.asarray(train_rows, dtype=np.int64),
        test_rows=np.asarray(test_rows, dtype=np.int64),
        y_encoded=np.asarray(y_encoded, dtype=np.int64),
        meta_train=meta_train,
        meta_test=meta_test,
        fit_time_s=time.perf_counter() - t0,
    )


def meta_fit_predict(meta: BaseEstimator, layer: BaseLayer) -> tuple[NDArray[np.float64], NDArray[np.str_], float]:
    """Fit the meta classifier on the layer and predict its test rows.

    Returns the test probabilities, the class of each probability column, and the fit time.
    """
    t0 = time.perf_counter()
    model = clone(meta).fit(layer.meta_train, layer.y_encoded)
    fit_time = time.perf_counter() - t0
    if len(layer.test_rows):
        proba = np.asarray(model.predict_proba(layer.meta_test), dtype=np.float64)
    else:
        proba = np.zeros((0, len(model.classes_)))
    return proba, layer.classes[np.asarray(model.classes_, dtype=np.int64)], fit_time


# --------------------------------------------------------------------------------------
# storage: one Parquet table of every split's layer
# --------------------------------------------------------------------------------------
def layers_to_frame(layers: Mapping[tuple[int, int], BaseLayer], object_ids: NDArray) -> pd.DataFrame:
    """All layers as one table: a row per (split, role, matrix row) with its meta inputs.

    Columns: ``repeat``, ``fold`` (``-1, -1``: the fit on all training rows), ``role``
    (``train``/``test``), ``row`` (position in the feature matrix), ``object_id``, ``target``
    (the encoded class, train rows; ``-1`` for test rows), ``fit_time_s``, ``classes`` (the
    layer's classes, ``|``-joined) and ``meta.0 .. meta.{m-1}``.
    """
    frames = []
    for (repeat, fold), layer in layers.items():
        for role, rows, meta, target in (
            ("train", layer.train_rows, layer.meta_train, layer.y_encoded),
            ("test", layer.test_rows, layer.meta_test, np.full(len(layer.test_rows), -1)),
        ):
            head = pd.DataFrame(
                {
                    "repeat": np.full(len(rows), repeat, dtype=np.int64),
                    "fold": np.full(len(rows), fold, dtype=np.int64),
                    "role": role,
                    "row": rows,
                    "object_id": np.asarray(object_ids)[rows].astype(str),
                    "target": np.asarray(target, dtype=np.int64),
                    "fit_time_s": layer.fit_time_s,
                    "classes": "|".join(layer.classes),
                }
            )
            values = pd.DataFrame(meta, columns=[f"meta.{k}" for k in range(meta.shape[1])])
            frames.append(pd.concat([head, values], axis=1))
    return pd.concat(frames, ignore_index=True)


def layers_from_frame(frame: pd.DataFrame, object_ids: NDArray, source: str) -> dict[tuple[int, int], BaseLayer]:
    """Read back :func:`layers_to_frame`'s table, checking it belongs to this matrix.

    Raises
    ------
    CloudsigError
        When a row's ``object_id`` differs from the matrix's (the layer was computed from
        another matrix), naming ``source``.
    """
    ids = np.asarray(object_ids).astype(str)
    rows = frame["row"].to_numpy(dtype=np.int64)
    if rows.max(initial=-1) >= len(ids) or not np.array_equal(ids[rows], frame["object_id"].astype(str).to_numpy()):
        raise CloudsigError(f"{source}: the stacking base layer was computed from another feature matrix")
    meta_cols = [c for c in frame.columns if c.startswith("meta.")]
    layers: dict[tuple[int, int], BaseLayer] = {}
    for (repeat, fold), part in frame.groupby(["repeat", "fold"], sort=False):
        train = part[part["role"] == "train"]
        test = part[part["role"] == "test"]
        layers[(int(repeat), int(fold))] = BaseLayer(
            classes=np.asarray(str(part["classes"].iloc[0]).split("|")),
            train_rows=train["row"].to_numpy(dtype=np.int64),
            test_rows=test["row"].to_numpy(dtype=np.int64),
            y_encoded=train["target"].to_numpy(dtype=np.int64),
            meta_train=train[meta_cols].to_numpy(dtype=np.float64),
            meta_test=test[meta_cols].to_numpy(dtype=np.float64),
            fit_time_s=float(part["fit_time_s"].iloc[0]),
        )
    return layers

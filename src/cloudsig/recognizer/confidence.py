"""Calibrated confidence and an "unknown" answer for a recognizer (beyond the text).

A forest's or a boosted tree's class probabilities are votes, not frequencies: a model that
says 0.58 is not right 58 % of the time, and it answers even for an object of a class it never
saw. This module makes its confidence mean what it says, from the training rows alone:

* :func:`out_of_fold_probabilities`: the chosen model's probabilities for every training row
  from a stratified k-fold CV of those rows (each row predicted by a model that never saw it).
* :func:`fit_calibration`: a map from raw to calibrated probabilities, chosen among *none*,
  *temperature* scaling (one parameter, ``p ** (1/T)`` renormalized; Guo et al., 2017) and
  one-vs-rest *isotonic* regression (renormalized; Zadrozny and Elkan, 2002) by the log loss of
  a cross-fit on the out-of-fold rows (each calibrator fitted on the other folds' rows).
* :func:`expected_calibration_error` and :func:`reliability_bins`: how far the top
  probability is from the accuracy, bin by bin (equal-width bins of the top probability).
* :func:`rejection_threshold`: the operating point of the "unknown" answer, the largest top
  probability below which no more than a stated share of the correct out-of-fold answers fall.

Everything a calibration holds is plain numbers (:meth:`Calibration.to_dict`), stored in the
model file's metadata and applied by :mod:`cloudsig.recognizer.predict`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.learning.estimators.temperature import FLOOR as _FLOOR
from cloudsig.learning.estimators.temperature import fit_temperature, log_loss, temperature_scaled
from cloudsig.learning.estimators.temperature import normalized as _normalized

__all__ = [
    "CALIBRATION_METHODS",
    "STORED_KEYS",
    "Calibration",
    "assess_confidence",
    "class_indices",
    "confidence_report",
    "expected_calibration_error",
    "fit_calibration",
    "fit_temperature_scaling",
    "log_loss",
    "out_of_fold_probabilities",
    "rejection_threshold",
    "reliability_bins",
]

#: The calibrations :func:`fit_calibration` chooses among.
CALIBRATION_METHODS = ("none", "temperature", "isotonic")

#: What a model file keeps of a :func:`confidence_report` (with ``reject``, the default answer).
STORED_KEYS = ("calibration", "threshold", "keep_correct", "ece", "ece_raw", "unknown_share", "method_text")

@dataclass(frozen=True)
class Calibration:
    """A map from a model's class probabilities to calibrated ones.

    ``method`` is one of :data:`CALIBRATION_METHODS`; ``temperature`` is ``T`` of temperature
    scaling; ``isotonic`` holds, per class, the breakpoints ``(x, y)`` of its increasing
    step function (``np.interp`` between them).
    """

    method: str
    temperature: float = 1.0
    isotonic: tuple[tuple[tuple[float, ...], tuple[float, ...]], ...] = field(default=())

    def apply(self, proba: Any) -> NDArray[np.float64]:
        """Calibrated probabilities of ``proba`` (rows sum to one)."""
        p = np.atleast_2d(np.asarray(proba, dtype=np.float64))
        if self.method == "none":
            return _normalized(p)
        if self.method == "temperature":
            return temperature_scaled(p, self.temperature)
        if self.method == "isotonic":
            mapped = np.column_stack([np.interp(p[:, j], x, y) for j, (x, y) in enumerate(self.isotonic)])
            return _normalized(mapped)
        raise ValueError(f"unknown calibration method {self.method!r}; use {CALIBRATION_METHODS}")

    def to_dict(self) -> dict[str, Any]:
        """Plain numbers for a model file's metadata (:meth:`from_dict` reads them back)."""
        out: dict[str, Any] = {"method": self.method}
        if self.method == "temperature":
            out["temperature"] = float(self.temperature)
        if self.method == "isotonic":
            out["isotonic"] = [{"x": list(x), "y": list(y)} for x, y in self.isotonic]
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Calibration:
        method = str(data["method"])
        if method not in CALIBRATION_METHODS:
            raise ValueError(f"unknown calibration method {method!r}; use {CALIBRATION_METHODS}")
        isotonic = tuple((tuple(map(float, c["x"])), tuple(map(float, c["y"])))
                         for c in data.get("isotonic", ()))
        return cls(method, float(data.get("temperature", 1.0)), isotonic)


def fit_temperature_scaling(proba: NDArray[np.float64], truth: NDArray[np.intp]) -> Calibration:
    """The temperature scaling (between 0.05 and 20) that minimizes the log loss of ``proba``
    (:func:`cloudsig.learning.estimators.temperature.fit_temperature`)."""
    return Calibration("temperature", fit_temperature(proba, truth))


def _fit_isotonic(proba: NDArray[np.float64], truth: NDArray[np.intp]) -> Calibration:
    """One-vs-rest isotonic regressions of "the row is class j" on column j of ``proba``."""
    from sklearn.isotonic import IsotonicRegression

    curves = []
    for j in range(proba.shape[1]):
        fitted = IsotonicRegression(y_min=0.0, y_max=1.0, out_of_bounds="clip").fit(
            proba[:, j], (truth == j).astype(np.float64))
        curves.append((tuple(map(float, fitted.X_thresholds_)), tuple(map(float, fitted.y_thresholds_))))
    return Calibration("isotonic", isotonic=tuple(curves))


def _fit(method: str, proba: NDArray[np.float64], truth: NDArray[np.intp]) -> Calibration:
    if method == "none":
        return Calibration("none")
    if method == "temperature":
        return fit_temperature_scaling(proba, truth)
    if method == "isotonic":
        return _fit_isotonic(proba, truth)
    raise ValueError(f"unknown calibration method {method!r}; use {CALIBRATION_METHODS}")


def fit_calibration(proba: Any, truth: Any, folds: int = 5, seed: int = 0,
                    methods: Sequence[str] = CALIBRATION_METHODS) -> tuple[Calibration, dict[str, float]]:
    """The calibration of out-of-fold probabilities ``proba`` (rows: objects, columns: class
    indices; ``truth``: each row's class index), chosen by cross-fitted log loss.

    Each method is fitted on ``folds - 1`` folds of the rows and scored on the last, fold by
    fold (stratified by class), so that a flexible map (isotonic) is not rewarded for
    remembering its rows; the method with the lowest mean log loss is then fitted on every row.
    Returns it and each method's cross-fitted log loss.
    """
    from cloudsig.learning.model_selection.folds import make_folds

    p = np.asarray(proba, dtype=np.float64)
    y = np.asarray(truth, dtype=np.intp)
    if p.ndim != 2 or len(p) != len(y):
        raise ValueError("proba must be (rows, classes) with one class index per row")
    splits = make_folds(y.astype(str), int(folds), 1, seed, stratification="weka")[0]
    losses = {}
    for method in methods:
        held_out = np.empty(len(y), dtype=np.float64)
        for train, test in splits:
            calibrated = _fit(method, p[train], y[train]).apply(p[test])
            held_out[test] = -np.log(np.maximum(calibrated[np.arange(len(test)), y[test]], _FLOOR))
        losses[method] = float(held_out.mean())
    chosen = min(methods, key=lambda m: (losses[m], CALIBRATION_METHODS.index(m)))
    return _fit(chosen, p, y), losses


def reliability_bins(confidence: Any, correct: Any, bins: int = 10) -> list[dict[str, float]]:
    """Equal-width bins of the top probability: per non-empty bin its range, its number of
    objects, their mean top probability and their accuracy (a reliability diagram's points)."""
    conf = np.asarray(confidence, dtype=np.float64)
    hit = np.asarray(correct, dtype=bool)
    edges = np.linspace(0.0, 1.0, int(bins) + 1)
    which = np.clip(np.searchsorted(edges, conf, side="right") - 1, 0, int(bins) - 1)
    out = []
    for b in range(int(bins)):
        members = which == b
        if members.any():
            out.append({"low": float(edges[b]), "high": float(edges[b + 1]), "n": int(members.sum()),
                        "confidence": float(conf[members].mean()), "accuracy": float(hit[members].mean())})
    return out


def expected_calibration_error(confidence: Any, correct: Any, bins: int = 10) -> float:
    """The expected calibration error: over equal-width bins of the top probability, the mean
    of |accuracy − mean top probability| weighted by the bin's share of the objects."""
    table = reliability_bins(confidence, correct, bins)
    n = sum(b["n"] for b in table)
    return float(sum(b["n"] * abs(b["accuracy"] - b["confidence"]) for b in table) / n) if n else float("nan")


def rejection_threshold(confidence: Any, correct: Any, keep_correct: float) -> float:
    """The largest top probability ``t`` such that answering "unknown" below ``t`` keeps at
    least ``keep_correct`` of the correct answers (of out-of-fold predictions): objects of a
    known class lose at most ``1 - keep_correct`` of their accuracy to the "unknown" answer.
    0 when nothing is correct."""
    if not 0.0 < keep_correct <= 1.0:
        raise ValueError("keep_correct must be in (0, 1]")
    conf = np.asarray(confidence, dtype=np.float64)
    right = np.sort(conf[np.asarray(correct, dtype=bool)])
    if len(right) == 0:
        return 0.0
    may_lose = int(np.floor((1.0 - keep_correct) * len(right) + 1e-9))
    return float(right[may_lose])


def out_of_fold_probabilities(X: Any, y: Any, model: str, hyperparameters: Mapping[str, Any], seed: int,
                              folds: int = 5) -> tuple[NDArray[np.float64], NDArray[Any]]:
    """The probabilities of every row of ``X`` from a stratified ``folds``-fold CV of ``model``
    on those rows alone, columns in the order of the sorted classes (which it also returns)."""
    from cloudsig.learning.model_selection.evaluation import class_probabilities
    from cloudsig.learning.model_selection.folds import make_folds
    from cloudsig.learning.models import build_model

    X = np.asarray(X)
    labels = np.asarray(y).astype(str)
    classes = np.unique(labels)
    out = np.zeros((len(labels), len(classes)), dtype=np.float64)
    splits = make_folds(labels, int(folds), 1, seed, stratification="weka")[0]
    for train, test in splits:
        fitted = build_model(model, hyperparameters, X.shape[1], len(np.unique(labels[train])), seed)
        fitted.fit(X[train], labels[train])
        out[test] = class_probabilities(fitted, X[test], classes)
    return out, classes


def class_indices(truth: Any, classes: Sequence[Any]) -> NDArray[np.intp]:
    """Each true label's column in ``classes`` (-1 for a class the model does not know, which
    no answer can get right)."""
    index = {str(c): i for i, c in enumerate(classes)}
    return np.array([index.get(str(t), -1) for t in truth], dtype=np.intp)


def assess_confidence(proba: Any, truth: NDArray[np.intp], calibration: Calibration, threshold: float,
                      bins: int = 10) -> dict[str, Any]:
    """How a calibration and an "unknown" threshold do on probabilities ``proba`` with true
    class columns ``truth`` (:func:`class_indices`): the expected calibration error and the
    reliability bins before and after calibration, the share answered "unknown", the accuracy
    of all, of the answered, and of all with "unknown" counted as wrong."""
    raw = _normalized(np.atleast_2d(np.asarray(proba, dtype=np.float64)))
    calibrated = calibration.apply(raw)
    raw_conf, conf = raw.max(axis=1), calibrated.max(axis=1)
    raw_hit, hit = raw.argmax(axis=1) == truth, calibrated.argmax(axis=1) == truth
    answered = conf >= threshold
    return {
        "ece_raw": expected_calibration_error(raw_conf, raw_hit, bins),
        "ece": expected_calibration_error(conf, hit, bins),
        "reliability_raw": reliability_bins(raw_conf, raw_hit, bins),
        "reliability": reliability_bins(conf, hit, bins),
        "unknown_share": float(1.0 - answered.mean()),
        "accuracy": float(hit.mean()),
        "accuracy_answered": float(hit[answered].mean()) if answered.any() else float("nan"),
        "accuracy_with_unknown": float((hit & answered).mean()),
    }


def confidence_report(proba: Any, truth: Any, classes: Sequence[str], keep_correct: float, folds: int = 5,
                      seed: int = 0, bins: int = 10,
                      source: str | None = None) -> dict[str, Any]:
    """Everything the model file keeps of its confidence, from out-of-fold probabilities:
    the chosen calibration, each method's cross-fitted log loss, the rejection threshold (on
    calibrated probabilities), and :func:`assess_confidence` on those same probabilities.
    ``source`` says where the probabilities come from (default: a ``folds``-fold CV of the
    training rows)."""
    p = np.asarray(proba, dtype=np.float64)
    y = class_indices(truth, classes)
    calibration, losses = fit_calibration(p, y, folds, seed)
    calibrated = calibration.apply(p)
    threshold = rejection_threshold(calibrated.max(axis=1), calibrated.argmax(axis=1) == y, keep_correct)
    source = source or f"out-of-fold probabilities of the training rows ({folds}-fold CV)"
    return {
        "calibration": calibration.to_dict(),
        "log_loss": losses,
        "n_objects": int(len(y)),
        **assess_confidence(p, y, calibration, threshold, bins),
        "threshold": threshold,
        "keep_correct": float(keep_correct),
        "method_text": (f"{source}; the calibration with the lowest cross-fitted log loss among "
                        f"{', '.join(CALIBRATION_METHODS)}; 'unknown' below the top probability that keeps "
                        f"{100 * keep_correct:g} % of the correct out-of-fold answers"),
    }

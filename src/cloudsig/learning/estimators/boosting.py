"""AdaBoost.M1 as Weka implements it (Section 5.2.2, "Boosting").

The dissertation's boosting models are Weka's ``AdaBoostM1 -P 100 -I 10`` around J48, the
MultilayerPerceptron and RandomForest. scikit-learn's ``AdaBoostClassifier`` is SAMME (it adds
``log(K - 1)`` to each vote and stops at a different error), so this module re-implements
Weka's algorithm (``weka.classifiers.meta.AdaBoostM1``):

1. Start with the instance weights (all 1 unless ``sample_weight`` is given).
2. Each round fit a copy of the base estimator on the weighted data (*reweighting*) or on a
   weighted bootstrap sample of full size (*resampling*; up to 10 draws while the training
   error is 0), then take the weighted training error ``eps`` on the full training data.
3. If ``eps >= 0.5`` or ``eps == 0`` stop (Weka's tolerance 1e-6), discarding that model -
   unless it is the first, which is then the whole ensemble. So a base model that fits its
   training data perfectly (a forest, often an unpruned tree) ends boosting after one model.
4. Otherwise its vote weight is ``log((1 - eps) / eps)``; misclassified instances' weights are
   multiplied by ``(1 - eps) / eps`` and all weights rescaled to their previous sum.

Prediction: with one model, that model's class distribution; otherwise the vote sums
``s_c = sum of the weights of the models predicting c`` turned into a distribution with Weka's
``Utils.logs2probs`` (a softmax, ``exp(s_c - max s) / sum``).

With ``warm_start`` a fitted ensemble grows: a second ``fit`` on the same data with a larger
``n_estimators`` goes on from the last round's weights and random state, so that the grown
ensemble is the one a fresh fit of that size gives (the recognizer's halving on the ensemble's
size grows its survivors this way instead of refitting them).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from sklearn.base import BaseEstimator, ClassifierMixin, clone
from sklearn.tree import DecisionTreeClassifier
from sklearn.utils.validation import check_is_fitted, has_fit_parameter, validate_data

from cloudsig.learning.estimators.lockstep import Steps, drive, fit_steps

__all__ = ["AdaBoostM1", "MAX_RESAMPLING_ITERATIONS", "supports_sample_weight"]

#: Weka's ``MAX_NUM_RESAMPLING_ITERATIONS``: redraws of a sample whose model has zero error.
MAX_RESAMPLING_ITERATIONS = 10

_EPS = 1e-6  # weka.core.Utils.SMALL


def supports_sample_weight(estimator: Any) -> bool:
    """Whether ``estimator.fit`` takes ``sample_weight`` (a Pipeline does not)."""
    return bool(has_fit_parameter(estimator, "sample_weight"))


def _weighted_fit_params(estimator: Any, weights: NDArray[np.float64]) -> dict[str, Any]:
    """Fit keyword giving ``weights`` to the estimator (a Pipeline's last step for Pipelines)."""
    if supports_sample_weight(estimator):
        return {"sample_weight": weights}
    steps = getattr(estimator, "steps", None)
    if steps and supports_sample_weight(steps[-1][1]):
        return {f"{steps[-1][0]}__sample_weight": weights}
    raise ValueError(
        f"{type(estimator).__name__} cannot take sample weights; use use_resampling='auto'"
    )


def _reseed(estimator: BaseEstimator, seed: int) -> BaseEstimator:
    """Set every ``random_state`` parameter (nested ones too) of an estimator to ``seed``."""
    params = estimator.get_params(deep=True)
    updates = {k: seed for k in params if k == "random_state" or k.endswith("__random_state")}
    if updates:
        estimator.set_params(**updates)
    return estimator


class AdaBoostM1(ClassifierMixin, BaseEstimator):
    """Weka's AdaBoost.M1 (``-P 100 -I n_estimators``), Section 5.2.2.

    Parameters
    ----------
    estimator : estimator or None
        Base classifier (default: an entropy decision tree with ``min_samples_leaf=2``).
    n_estimators : int
        Maximum number of boosting rounds (Weka ``-I``, 10).
    use_resampling : {"auto", True, False}
        ``"auto"`` reweights when the base estimator's ``fit`` accepts ``sample_weight``
        and resamples otherwise, e.g. for a Pipeline (Weka: reweighting for
        WeightedInstancesHandlers); ``True`` is Weka's ``-Q``; ``False`` always reweights,
        giving a Pipeline's weights to its last step (``<step>__sample_weight``).
    random_state : int or None
        Seed of the per-round model seeds and of the resampling draws.
    warm_start : bool
        Whether a ``fit`` on the same data goes on from the rounds already fitted (module
        doc) instead of starting again.

    Attributes
    ----------
    estimators_ : list
        The models used, ``n_models_`` of them.
    estimator_weights_ : ndarray
        Vote weight ``log((1 - eps) / eps)`` of each model (1.0 for a lone first model).
    estimator_errors_ : ndarray
        Weighted training error of each model used.
    n_models_ : int
        Number of models actually used (Weka's ``m_NumIterationsPerformed``).
    resampling_ : bool
        Whether resampling was used.
    classes_ : ndarray
        Class labels.
    """

    def __init__(
        self,
        estimator: Any = None,
        n_estimators: int = 10,
        use_resampling: Any = "auto",
        random_state: Any = None,
        warm_start: bool = False,
    ) -> None:
        self.estimator = estimator
        self.n_estimators = n_estimators
        self.use_resampling = use_resampling
        self.random_state = random_state
        self.warm_start = warm_start

    def __sklearn_tags__(self):  # noqa: D105
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags

    def _base(self) -> BaseEstimator:
        if self.estimator is None:
            return DecisionTreeClassifier(criterion="entropy", min_samples_leaf=2)
        return self.estimator

    def fit(self, X: Any, y: Any, sample_weight: Any = None) -> AdaBoostM1:
        """Boost the base estimator on ``(X, y)`` as Weka's AdaBoostM1 does (see module doc)."""
        return drive(self.fit_steps(X, y, sample_weight=sample_weight))

    def fit_steps(self, X: Any, y: Any, sample_weight: Any = None) -> Steps[AdaBoostM1]:
        """:meth:`fit` as a step generator (:mod:`.lockstep`): one step per model fitted, so that
        the boosted networks of independent fits train together, round by round."""
        X, y = validate_data(self, X, y, ensure_all_finite=False, dtype=None)
        if int(self.n_estimators) < 1:
            raise ValueError("n_estimators must be >= 1")
        self.classes_, y_idx = np.unique(y, return_inverse=True)
        n = len(y)
        if sample_weight is None:
            weights = np.ones(n, dtype=np.float64)
        else:
            weights = np.asarray(sample_weight, dtype=np.float64).copy()
            if weights.shape != (n,) or np.any(weights < 0) or weights.sum() <= 0:
                raise ValueError("sample_weight must be non-negative, one per sample")
        base = self._base()
        if self.use_resampling == "auto":
            resample = not supports_sample_weight(base)
        elif isinstance(self.use_resampling, (bool, np.bool_)):
            resample = bool(self.use_resampling)
        else:
            raise ValueError("use_resampling must be 'auto', True or False")
        state = getattr(self, "_growth_state_", None) if self.warm_start else None
        if state is not None and (state["n"], state["resample"]) == (n, resample):
            if int(self.n_estimators) < state["next_round"]:
                raise ValueError("warm_start: n_estimators must not be below the rounds already fitted")
            estimators, betas, errors = list(self.estimators_), list(self.estimator_weights_), list(self.estimator_errors_)
            rng = np.random.default_rng()
            rng.bit_generator.state = state["rng"]
            weights, next_round, stopped = state["weights"].copy(), state["next_round"], state["stopped"]
        else:
            rng = np.random.default_rng(self.random_state)
            estimators, betas, errors, next_round, stopped = [], [], [], 0, False
        while not stopped and next_round < int(self.n_estimators):
            est = _reseed(clone(base), int(rng.integers(0, 2**31 - 1)))
            if resample:
                p = weights / weights.sum()
                for _ in range(MAX_RESAMPLING_ITERATIONS):
                    idx = rng.choice(n, size=n, replace=True, p=p)
                    yield from fit_steps(est, X[idx], y[idx])
                    wrong = self._wrong(est, X, y_idx)
                    eps = float(weights[wrong].sum() / weights.sum())
                    if abs(eps) >= _EPS:
                        break
            else:
                yield from fit_steps(est, X, y, **_weighted_fit_params(est, weights))
                wrong = self._wrong(est, X, y_idx)
                eps = float(weights[wrong].sum() / weights.sum())
            if eps >= 0.5 - _EPS or abs(eps) < _EPS:
                if next_round == 0:
                    estimators.append(est)
                    betas.append(1.0)
                    errors.append(eps)
                stopped = True
                break
            estimators.append(est)
            betas.append(float(np.log((1.0 - eps) / eps)))
            errors.append(eps)
            old_sum = weights.sum()
            weights[wrong] *= (1.0 - eps) / eps
            weights *= old_sum / weights.sum()
            next_round += 1

        self.estimators_ = estimators
        self.estimator_weights_ = np.asarray(betas, dtype=np.float64)
        self.estimator_errors_ = np.asarray(errors, dtype=np.float64)
        self.n_models_ = len(estimators)
        self.resampling_ = resample
        if self.warm_start:
            self._growth_state_ = {"n": n, "resample": resample, "rng": rng.bit_generator.state,
                                   "weights": weights.copy(), "next_round": next_round, "stopped": stopped}
        return self

    def _wrong(self, est: Any, X: NDArray, y_idx: NDArray[np.intp]) -> NDArray[np.bool_]:
        return self._predict_index(est, X) != y_idx

    def _predict_index(self, est: Any, X: NDArray) -> NDArray[np.intp]:
        """Predictions of one model as indices into ``classes_``."""
        pred = est.predict(X)
        idx = np.searchsorted(self.classes_, pred)
        idx = np.clip(idx, 0, len(self.classes_) - 1)
        if not np.all(self.classes_[idx] == pred):
            raise ValueError("base estimator predicted a label not seen in training")
        return idx

    def predict_proba(self, X: Any) -> NDArray[np.float64]:
        """Class distribution: the lone model's, or ``logs2probs`` of the weighted votes."""
        check_is_fitted(self, "estimators_")
        X = validate_data(self, X, reset=False, ensure_all_finite=False, dtype=None)
        k = len(self.classes_)
        if self.n_models_ == 1:
            est = self.estimators_[0]
            proba = np.asarray(est.predict_proba(X), dtype=np.float64)
            out = np.zeros((X.shape[0], k), dtype=np.float64)
            cols = np.searchsorted(self.classes_, est.classes_)
            out[:, cols] = proba
            return out
        sums = np.zeros((X.shape[0], k), dtype=np.float64)
        rows = np.arange(X.shape[0])
        for est, beta in zip(self.estimators_, self.estimator_weights_):
            sums[rows, self._predict_index(est, X)] += beta
        sums -= sums.max(axis=1, keepdims=True)
        e = np.exp(sums)
        return e / e.sum(axis=1, keepdims=True)

    def predict(self, X: Any) -> NDArray:
        """Most probable class (first in ``classes_`` order on ties, like Weka's maxIndex)."""
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]

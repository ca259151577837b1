"""Networks trained together give the networks trained one at a time, to the bit (Section 5.2).

:mod:`cloudsig.learning.estimators.lockstep` defers the networks of independent fits and trains
them in stacked passes (:func:`cloudsig.learning.estimators.mlp.train_networks`). These tests
check the weights against a plain one-network reference written here, alone and in stacks of
mixed shapes, and the fits built on it (bagging, boosting, stacking's base layer) against their
ordinary ``fit``.
"""

from __future__ import annotations

import numpy as np
import pytest
from sklearn.ensemble import BaggingClassifier, StackingClassifier
from sklearn.impute import SimpleImputer
from sklearn.pipeline import Pipeline

from cloudsig.learning.estimators.boosting import AdaBoostM1
from cloudsig.learning.estimators.lockstep import drive, fit_steps, fit_together
from cloudsig.learning.estimators.mlp import SigmoidMLP
from cloudsig.learning.estimators.stacking import base_layer_steps
from cloudsig.learning.estimators.weka_folds import WekaStratifiedKFold

F = np.float32


def problem(n: int, d: int, k: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """A learnable problem: class centres plus noise, every class present."""
    rng = np.random.default_rng(seed)
    y = np.arange(n) % k
    X = rng.normal(scale=2.0, size=(k, d))[y] + rng.normal(size=(n, d))
    return X, np.array([f"c{c}" for c in y])


def reference_weights(X, y, hidden, epochs, batch_size, seed, lr=0.3, momentum=0.2, sample_weight=None):
    """One network trained alone, in the plainest float32 numpy (the arithmetic order of
    :class:`SigmoidMLP`'s docstring: biases as a constant-1 input, classical momentum)."""
    rng = np.random.default_rng(seed)
    classes, y_idx = np.unique(y, return_inverse=True)
    n, d = X.shape
    k = len(classes)
    span = X.max(0) - X.min(0)
    scale = np.where(span > 0, 2.0 / np.where(span > 0, span, 1.0), 0.0)
    offset = np.where(span > 0, -X.min(0) * scale - 1.0, 0.0)
    inputs = np.hstack([X * scale + offset, np.ones((n, 1))]).astype(F)
    targets = np.eye(k, dtype=F)[y_idx]
    b1, b2 = np.sqrt(2.0 / (d + hidden)), np.sqrt(2.0 / (hidden + k))
    w1 = np.vstack([rng.uniform(-b1, b1, (d, hidden)), rng.uniform(-b1, b1, hidden)]).astype(F)
    w2 = np.vstack([rng.uniform(-b2, b2, (hidden, k)), rng.uniform(-b2, b2, k)]).astype(F)
    v1, v2 = np.zeros_like(w1), np.zeros_like(w2)
    bs = min(batch_size, n)
    with np.errstate(over="ignore"):
        for _ in range(epochs):
            perm = rng.permutation(n)
            for s in range(0, n, bs):
                rows = perm[s : s + bs]
                x, t = inputs[rows], targets[rows]
                if sample_weight is None:
                    factor = F(-lr / len(rows))
                else:
                    total = float(sample_weight[rows].sum())
                    if total <= 0:
                        continue
                    factor = (sample_weight[rows].astype(F) * F(-lr / total))[:, None]
                hid = np.reciprocal(np.exp(-(x @ w1)) + F(1))
                hid1 = np.hstack([hid, np.ones((len(rows), 1), F)])
                z = hid1 @ w2
                z = np.exp(z - z.max(axis=1, keepdims=True))
                delta = (z / z.sum(axis=1, keepdims=True) - t) * factor
                g2 = hid1.T @ delta
                delta1 = (delta @ w2[:hidden].T) * ((F(1) - hid) * hid)
                g1 = x.T @ delta1
                v1 = v1 * F(momentum) + g1
                v2 = v2 * F(momentum) + g2
                w1 += v1
                w2 += v2
    return w1, w2


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.dtype == b.dtype and np.array_equal(a.view(np.uint32), b.view(np.uint32))


def trained_together(jobs, max_stack=8):
    """Fit ``(network, X, y)`` jobs in lockstep; the networks in the order given."""
    return fit_together(jobs, max_stack=max_stack)


CASES = [  # n, d, k, hidden, batch size: full batches only, a partial last batch, one batch
    (64, 6, 4, 5, 32),
    (45, 4, 3, 3, 8),
    (20, 3, 2, 4, 32),
]


@pytest.mark.parametrize("n, d, k, hidden, bs", CASES)
def test_a_network_alone_has_the_reference_weights(n, d, k, hidden, bs):
    X, y = problem(n, d, k, seed=3)
    net = SigmoidMLP(hidden_units=hidden, epochs=7, batch_size=bs, random_state=11).fit(X, y)
    w1, w2 = reference_weights(X, y, hidden, 7, bs, 11)
    assert same_bits(net.w_hidden_, w1) and same_bits(net.w_out_, w2)


def test_networks_of_mixed_shapes_trained_together_have_the_weights_of_each_alone():
    # five shapes, two or three networks of each, in stacks of at most two: every network
    # has its own data, seed and classes, so a mixed-up shuffle or weight would show
    jobs, expected = [], []
    for case_no, (n, d, k, hidden, bs) in enumerate(CASES * 2):
        for j in range(3 if case_no % 2 else 2):
            X, y = problem(n, d, k, seed=100 * case_no + j)
            seed = 7 * case_no + j
            jobs.append((SigmoidMLP(hidden_units=hidden, epochs=6, batch_size=bs, random_state=seed), X, y))
            expected.append(reference_weights(X, y, hidden, 6, bs, seed))
    nets = trained_together(jobs, max_stack=2)
    for net, (w1, w2) in zip(nets, expected):
        assert same_bits(net.w_hidden_, w1) and same_bits(net.w_out_, w2)
    assert len({net.w_out_.tobytes() for net in nets}) == len(nets)


def test_weighted_networks_together_skip_their_own_zero_weight_batches():
    # most weights zero: with batches of 4 many batches weigh nothing, different ones per network
    jobs, expected = [], []
    for j in range(4):
        X, y = problem(40, 5, 3, seed=j)
        w = np.zeros(40)
        w[np.random.default_rng(j).choice(40, 6, replace=False)] = np.random.default_rng(j).random(6) + 0.1
        jobs.append((SigmoidMLP(hidden_units=4, epochs=5, batch_size=4, random_state=j), X, y, w))
        expected.append(reference_weights(X, y, 4, 5, 4, j, sample_weight=w))
    nets = drive(_weighted_steps(jobs))
    for net, (w1, w2) in zip(nets, expected):
        assert same_bits(net.w_hidden_, w1) and same_bits(net.w_out_, w2)


def _weighted_steps(jobs):
    for net, X, y, w in jobs:
        net.fit(X, y, sample_weight=w)
    yield
    return [net for net, *_ in jobs]


def pipeline(seed: int) -> Pipeline:
    return Pipeline([("impute", SimpleImputer()),
                     ("mlp", SigmoidMLP(hidden_units=4, epochs=8, batch_size=8, random_state=seed))])


def probabilities(models, X):
    return [m.predict_proba(X) for m in models]


@pytest.mark.parametrize("make", [
    lambda s: BaggingClassifier(pipeline(s), n_estimators=4, random_state=s),
    lambda s: AdaBoostM1(pipeline(s), n_estimators=4, random_state=s),
    lambda s: AdaBoostM1(SigmoidMLP(hidden_units=3, epochs=4, random_state=s), n_estimators=3,
                         use_resampling=False, random_state=s),
], ids=["bagging", "boosting by resampling", "boosting by reweighting"])
def test_ensembles_of_networks_fitted_in_lockstep_predict_as_fitted_alone(make):
    data = [problem(48, 5, 3, seed=s) for s in range(4)]
    alone = [make(s).fit(X, y) for s, (X, y) in enumerate(data)]
    together = fit_together([(make(s), X, y) for s, (X, y) in enumerate(data)])
    X_new = problem(30, 5, 3, seed=99)[0]
    for a, b in zip(probabilities(alone, X_new), probabilities(together, X_new)):
        assert np.array_equal(a, b)


def test_the_base_layer_in_lockstep_is_the_stacking_classifiers():
    X, y = problem(60, 5, 3, seed=5)
    stack = [("mlp", pipeline(2)), ("mlp2", pipeline(3))]
    cv = WekaStratifiedKFold(n_splits=3, random_state=1)
    rows = np.arange(48)
    layer = drive(base_layer_steps(stack, cv, X, y, rows, np.arange(48, 60)))
    reference = StackingClassifier(stack, final_estimator=None, cv=cv, stack_method="predict_proba")
    reference.fit(X[rows], y[rows])
    assert np.array_equal(layer.meta_test, reference.transform(X[48:]))


def test_predicting_before_the_step_ends_is_refused_and_unwaiting_fits_train_at_once():
    X, y = problem(30, 4, 3, seed=1)

    def premature():
        net = SigmoidMLP(hidden_units=3, epochs=2, random_state=0).fit(X, y)
        net.predict(X)
        yield

    with pytest.raises(RuntimeError, match="not been trained yet"):
        drive(premature())
    # scikit-learn's stacking predicts inside fit: fit_steps trains its networks at once
    stacking = StackingClassifier([("mlp", pipeline(1))], cv=3)
    fitted = drive(fit_steps(stacking, X, y))
    assert np.array_equal(fitted.predict_proba(X), StackingClassifier([("mlp", pipeline(1))], cv=3)
                          .fit(X, y).predict_proba(X))

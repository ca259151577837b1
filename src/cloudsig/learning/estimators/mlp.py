"""A fast one-hidden-layer sigmoid network for the ``mlp`` model (Section 5.2.1).

:class:`SigmoidMLP` trains the same network as the former scikit-learn pipeline
(``MinMaxScaler(-1, 1)`` + ``MLPClassifier(activation="logistic", solver="sgd",
momentum, nesterovs_momentum=False, alpha=0)``) but without scikit-learn's per-batch Python
overhead, which was ~85 % of a fit on the dissertation's 270 x 203 matrices:

- inputs scaled to [-1, 1] by per-feature min/max learned in ``fit`` (constant features -> 0);
- one logistic hidden layer, softmax output, mean cross-entropy per mini-batch;
- Glorot-uniform initial weights and biases as scikit-learn draws them for a logistic network
  (``U(-b, b)``, ``b = sqrt(2 / (fan_in + fan_out))``), from ``numpy.random.default_rng``;
- plain mini-batch SGD with momentum: ``v = momentum * v - lr * grad; w += v``
  (scikit-learn's ``SGDOptimizer`` with ``nesterov=False``, constant learning rate);
- a fresh permutation of the training set every epoch, a fixed number of epochs
  (no early stopping), a final partial batch as scikit-learn's ``gen_batches`` makes;
- two classes get a 2-way softmax (scikit-learn uses one logistic output: the same model);
- float32 arithmetic; biases are folded into the weight matrices (a constant-1 input column),
  and every batch is a few in-place numpy operations on preallocated buffers.

:func:`train_networks` trains networks of one shape side by side, on a leading axis of every
buffer: their initial weights, shuffles, batches and classes stay their own, and so do their
final weights, bit for bit (a stacked ``matmul`` is one BLAS call per network, every other step
is elementwise or a reduction within one network's row). It pays numpy's per-call cost once
per stack instead of once per network. A network fitted inside
:func:`cloudsig.learning.estimators.lockstep.drive` waits for its step's stacked pass; anywhere
else ``fit`` trains it at once, as a stack of one.

``sample_weight`` weights each instance's loss as scikit-learn >= 1.7 does (a batch's gradient
is ``sum(w_i g_i) / sum(w_i)``). The ``mlp`` model wraps this estimator in a ``Pipeline``
(mean imputation first), whose ``fit`` takes no ``sample_weight``, so AdaBoostM1 ``"auto"``
still boosts the network by resampling, as before.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.validation import check_is_fitted, validate_data
from threadpoolctl import threadpool_limits

__all__ = ["MAX_STACK", "SigmoidMLP", "train_networks"]

_F = np.float32


class SigmoidMLP(ClassifierMixin, BaseEstimator):
    """One-hidden-layer logistic network trained by mini-batch SGD with momentum.

    Parameters
    ----------
    hidden_units : int
        Number of sigmoid hidden units.
    learning_rate : float
        Constant SGD step size (Weka ``-L``).
    momentum : float
        Momentum (Weka ``-M``), classical (not Nesterov).
    epochs : int
        Number of passes over the training set (Weka ``-N``); training always runs them all.
    batch_size : int
        Mini-batch size (``min(batch_size, n_samples)`` is used).
    random_state : int, numpy Generator or None
        Seed of the initial weights and of the per-epoch shuffles.

    Attributes
    ----------
    classes_ : ndarray
        Class labels, sorted.
    x_scale_, x_offset_ : ndarray of float64, shape (n_features,)
        Input scaling ``x' = x * x_scale_ + x_offset_``: ``2 / (max - min)`` and
        ``-2 min / (max - min) - 1`` from the training set; both 0 for a constant feature.
    w_hidden_ : ndarray of float32, shape (n_features + 1, hidden_units)
        Input-to-hidden weights; the last row is the hidden biases.
    w_out_ : ndarray of float32, shape (hidden_units + 1, n_classes)
        Hidden-to-output weights; the last row is the output biases.
    """

    def __init__(
        self,
        hidden_units: int = 100,
        learning_rate: float = 0.3,
        momentum: float = 0.2,
        epochs: int = 500,
        batch_size: int = 32,
        random_state: Any = None,
    ) -> None:
        self.hidden_units = hidden_units
        self.learning_rate = learning_rate
        self.momentum = momentum
        self.epochs = epochs
        self.batch_size = batch_size
        self.random_state = random_state

    # read-only aliases in MLPClassifier's vocabulary (the settings are fixed by the algorithm)
    @property
    def hidden_layer_sizes(self) -> tuple[int]:
        """``(hidden_units,)``, as ``MLPClassifier`` names it."""
        return (int(self.hidden_units),)

    @property
    def learning_rate_init(self) -> float:
        """``learning_rate``, as ``MLPClassifier`` names it."""
        return self.learning_rate

    @property
    def max_iter(self) -> int:
        """``epochs``, as ``MLPClassifier`` names it."""
        return self.epochs

    activation = "logistic"
    solver = "sgd"
    nesterovs_momentum = False
    alpha = 0.0

    # ----------------------------------------------------------------------------- helpers
    def _scale_augmented(self, X: NDArray) -> NDArray[np.float32]:
        """``[scaled X, 1]`` as a C-contiguous float32 array."""
        n, d = X.shape
        out = np.empty((n, d + 1), dtype=_F)
        out[:, :d] = X * self.x_scale_ + self.x_offset_
        out[:, d] = 1.0
        return out

    def _check_params(self) -> None:
        for name in ("hidden_units", "epochs", "batch_size"):
            val = getattr(self, name)
            if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < 1:
                raise ValueError(f"{name} must be a positive int, got {val!r}")
        if not self.learning_rate > 0:
            raise ValueError("learning_rate must be positive")
        if not 0 <= self.momentum < 1:
            raise ValueError("momentum must be in [0, 1)")

    # --------------------------------------------------------------------------------- fit
    def fit(self, X: Any, y: Any, sample_weight: Any = None) -> SigmoidMLP:
        """Train the network on ``X`` (n_samples, n_features) and labels ``y``.

        Inside :func:`cloudsig.learning.estimators.lockstep.drive` the network is only set up
        here (scaling, initial weights) and trains with the other networks of its step in one
        stacked pass (:func:`train_networks`); the weights are the same either way.
        """
        self._check_params()
        X, y = validate_data(self, X, y, dtype=np.float64, y_numeric=False)
        self.classes_, y_idx = np.unique(y, return_inverse=True)
        rng = np.random.default_rng(self.random_state)
        lo, hi = X.min(axis=0), X.max(axis=0)
        span = hi - lo
        self.x_scale_ = np.where(span > 0, 2.0 / np.where(span > 0, span, 1.0), 0.0)
        self.x_offset_ = np.where(span > 0, -lo * self.x_scale_ - 1.0, 0.0)
        params = self._initial_weights(X.shape[1], len(self.classes_), rng)
        self._set_weights(params)
        self.n_iter_ = 0
        self.__dict__.pop("_untrained", None)
        if len(self.classes_) < 2:  # one class: nothing to learn
            return self
        network = _Network(self, self._scale_augmented(X), _one_hot(y_idx, len(self.classes_)),
                           _checked_weights(sample_weight, X.shape[0]), params, rng)
        pending = _DEFERRED.get()
        if pending is None:
            train_networks([network])
        else:
            self._untrained = True
            pending.append(network)
        return self

    def _initial_weights(self, d: int, k: int, rng: np.random.Generator) -> NDArray[np.float32]:
        """Glorot-uniform weights then biases per layer (scikit-learn's logistic factor 2),
        flat: the input-to-hidden block ``(d + 1, h)`` then the hidden-to-output ``(h + 1, k)``."""
        h = int(self.hidden_units)
        b1 = np.sqrt(2.0 / (d + h))
        b2 = np.sqrt(2.0 / (h + k))
        params = np.empty((d + 1) * h + (h + 1) * k, dtype=_F)
        w1 = params[: (d + 1) * h].reshape(d + 1, h)
        w2 = params[(d + 1) * h :].reshape(h + 1, k)
        w1[:d] = rng.uniform(-b1, b1, (d, h))
        w1[d] = rng.uniform(-b1, b1, h)
        w2[:h] = rng.uniform(-b2, b2, (h, k))
        w2[h] = rng.uniform(-b2, b2, k)
        return params

    def _set_weights(self, params: NDArray[np.float32]) -> None:
        """``w_hidden_`` and ``w_out_`` as arrays of their own, from the flat ``params``."""
        d1h = self.x_scale_.shape[0] + 1
        h = int(self.hidden_units)
        self.w_hidden_ = params[: d1h * h].reshape(d1h, h).copy()
        self.w_out_ = params[d1h * h :].reshape(h + 1, -1).copy()

    # ----------------------------------------------------------------------------- predict
    def predict_proba(self, X: Any) -> NDArray[np.float64]:
        """Class probabilities (softmax outputs), one row per instance, columns ``classes_``."""
        check_is_fitted(self, "w_out_")
        if getattr(self, "_untrained", False):
            raise RuntimeError("this SigmoidMLP was fitted inside a lockstep step and has not been "
                               "trained yet: predict after the step's yield")
        X = validate_data(self, X, dtype=np.float64, reset=False)
        k = len(self.classes_)
        if k < 2:
            return np.ones((X.shape[0], 1), dtype=np.float64)
        Xa = self._scale_augmented(X)
        hidden = np.ones((X.shape[0], self.w_hidden_.shape[1] + 1), dtype=_F)
        with np.errstate(over="ignore"):
            hidden[:, :-1] = 1.0 / (1.0 + np.exp(-(Xa @ self.w_hidden_)))
        z = (hidden @ self.w_out_).astype(np.float64)
        z -= z.max(axis=1, keepdims=True)
        np.exp(z, out=z)
        z /= z.sum(axis=1, keepdims=True)
        return z

    def predict(self, X: Any) -> NDArray:
        """Most probable class of each instance."""
        return self.classes_[np.argmax(self.predict_proba(X), axis=1)]


# --------------------------------------------------------------------------------------
# training: one network alone, or many of one shape in stacked passes
# --------------------------------------------------------------------------------------
#: The networks waiting for their step's stacked pass, or None when a fit trains at once.
#: Set only by :mod:`cloudsig.learning.estimators.lockstep`.
_DEFERRED: ContextVar[list[_Network] | None] = ContextVar("cloudsig_deferred_networks", default=None)

#: Networks of one shape trained in one stacked pass, at most. On 270 x 204 with 127 hidden
#: units a network costs 1.09 s alone, 0.75 s in stacks of 4 to 8 and more again from 16 on,
#: when the stacked arrays outgrow the cache (docs/performance.md).
MAX_STACK = 8


@dataclass(eq=False)
class _Network:
    """One network's training problem, set up by :meth:`SigmoidMLP.fit`.

    ``inputs`` are the scaled inputs with a constant-1 column, ``targets`` the one-hot labels,
    ``weights`` the sample weights (None: unweighted), ``params`` the flat initial weights and
    ``rng`` the generator after drawing them (it draws the epochs' shuffles next).
    """

    owner: SigmoidMLP
    inputs: NDArray[np.float32]
    targets: NDArray[np.float32]
    weights: NDArray[np.float64] | None
    params: NDArray[np.float32]
    rng: np.random.Generator

    def shape_key(self) -> tuple[Any, ...]:
        """What networks trained together must share: sizes and training settings."""
        o = self.owner
        return (self.inputs.shape, self.targets.shape[1], int(o.hidden_units), int(o.batch_size),
                float(o.learning_rate), float(o.momentum), int(o.epochs), self.weights is not None)


def _one_hot(y_idx: NDArray[np.intp], k: int) -> NDArray[np.float32]:
    targets = np.zeros((len(y_idx), k), dtype=_F)
    targets[np.arange(len(y_idx)), y_idx] = 1.0
    return targets


def _checked_weights(sample_weight: Any, n: int) -> NDArray[np.float64] | None:
    if sample_weight is None:
        return None
    sw = np.asarray(sample_weight, dtype=np.float64).reshape(-1)
    if sw.shape[0] != n or np.any(sw < 0) or not np.all(np.isfinite(sw)):
        raise ValueError("sample_weight must be finite, non-negative, one per sample")
    return sw


def train_networks(networks: Sequence[_Network], max_stack: int = MAX_STACK,
                   on_trained: Callable[[int, int], None] | None = None) -> None:
    """Train set-up networks, those of one shape together in stacks of up to ``max_stack``.

    Each network keeps its own initial weights, shuffles, batches and classes, and ends with
    the weights it would have trained alone: a stacked matrix product is one BLAS call per
    network, as alone, and every other step is elementwise or a reduction along one network's
    row (tests/test_mlp.py checks the bits). After each stack ``on_trained(done, total)``
    receives the networks trained so far and the count of ``networks``.
    """
    if len({id(net.owner) for net in networks}) != len(networks):
        raise ValueError("a network was set up twice in one step")
    groups: dict[tuple[Any, ...], list[_Network]] = {}
    for net in networks:
        groups.setdefault(net.shape_key(), []).append(net)
    done = 0
    for group in groups.values():
        for stack in _even_stacks(group, max_stack):
            trained = _train_stack(stack)
            for net, params in zip(stack, trained):
                net.owner._set_weights(params)
                net.owner.n_iter_ = int(net.owner.epochs)
                net.owner.__dict__.pop("_untrained", None)
            done += len(stack)
            if on_trained is not None:
                on_trained(done, len(networks))


def _even_stacks(group: list[_Network], max_stack: int) -> list[list[_Network]]:
    """``group`` cut into the fewest stacks of at most ``max_stack``, their sizes within one of
    each other (10 networks in stacks of 8 go as 5 + 5, not 8 + 2)."""
    count = -(-len(group) // max(int(max_stack), 1))
    bounds = [len(group) * i // count for i in range(count + 1)]
    return [group[a:b] for a, b in zip(bounds[:-1], bounds[1:])]


def _train_stack(networks: Sequence[_Network]) -> NDArray[np.float32]:
    """Mini-batch SGD with momentum for ``G`` networks of one shape; their final flat weights.

    The arrays carry the networks on a leading axis; per batch: forward (logistic hidden layer,
    softmax), output deltas pre-scaled by ``-lr / batch weight``, backward, and the momentum
    step ``v = momentum * v - lr * grad; w += v`` (scikit-learn's ``SGDOptimizer``).
    """
    first = networks[0].owner
    g = len(networks)
    n, d1 = networks[0].inputs.shape  # d1: inputs + the constant-1 column
    k = networks[0].targets.shape[1]
    h = int(first.hidden_units)
    bs = min(int(first.batch_size), n)
    lr = float(first.learning_rate)
    mom = _F(first.momentum)
    one = _F(1.0)
    weighted = networks[0].weights is not None

    inputs = np.stack([net.inputs for net in networks])  # (g, n, d1)
    targets = np.stack([net.targets for net in networks])
    params = np.stack([net.params for net in networks])  # (g, P)
    w1 = params[:, : d1 * h].reshape(g, d1, h)
    w2 = params[:, d1 * h :].reshape(g, h + 1, k)
    w2h_t = w2[:, :h].transpose(0, 2, 1)  # output weights without the bias row, transposed
    shuffled_x = np.empty_like(inputs)
    shuffled_y = np.empty_like(targets)
    flat_x, flat_y = inputs.reshape(g * n, d1), targets.reshape(g * n, k)
    flat_sx, flat_sy = shuffled_x.reshape(g * n, d1), shuffled_y.reshape(g * n, k)
    offsets = (np.arange(g) * n)[:, None]
    hidden = np.ones((g, bs, h + 1), dtype=_F)  # hidden activations + constant-1 column
    scores = np.empty((g, bs, k), dtype=_F)  # output scores -> probabilities -> deltas
    row_stat = np.empty((g, bs, 1), dtype=_F)
    delta1 = np.empty((g, bs, h), dtype=_F)  # hidden deltas
    slope = np.empty((g, bs, h), dtype=_F)
    grads = np.empty_like(params)
    g1 = grads[:, : d1 * h].reshape(g, d1, h)
    g2 = grads[:, d1 * h :].reshape(g, h + 1, k)
    vel = np.zeros_like(params)
    batches = []  # per batch: its rows and the views of the buffers it works in
    for s in range(0, n, bs):
        e = min(s + bs, n)
        hb = hidden[:, : e - s]
        batches.append((s, e, shuffled_x[:, s:e], hb, hb[:, :, :h], scores[:, : e - s],
                        row_stat[:, : e - s], delta1[:, : e - s], slope[:, : e - s], shuffled_y[:, s:e]))
    scales = [_F(-lr / (e - s)) for s, e, *_ in batches]  # unweighted: -lr / batch size
    weights = np.stack([net.weights for net in networks]) if weighted else None

    # tiny matrices: BLAS threads only add overhead (and oversubscribe parallel folds)
    with np.errstate(over="ignore"), threadpool_limits(limits=1, user_api="blas"):
        for _epoch in range(int(first.epochs)):
            perms = np.stack([net.rng.permutation(n) for net in networks])
            rows = (perms + offsets).reshape(-1)
            np.take(flat_x, rows, axis=0, out=flat_sx)
            np.take(flat_y, rows, axis=0, out=flat_sy)
            if weighted:
                sw_perm = np.take_along_axis(weights, perms, axis=1)
                ws = sw_perm.astype(_F)
            for bi, (s, e, xb, hb, hh, zb, zs, d1b, tb, yb) in enumerate(batches):
                # forward
                np.matmul(xb, w1, out=d1b)
                np.negative(d1b, out=d1b)  # logistic as 1 / (1 + exp(-z)): faster than expit
                np.exp(d1b, out=d1b)
                d1b += one
                np.reciprocal(d1b, out=hh)
                np.matmul(hb, w2, out=zb)
                np.maximum.reduce(zb, axis=2, keepdims=True, out=zs)  # np.max without its wrapper
                zb -= zs
                np.exp(zb, out=zb)
                np.add.reduce(zb, axis=2, keepdims=True, out=zs)
                zb /= zs
                # output delta, pre-scaled by -lr / (batch weight)
                zb -= yb
                idle = None
                if not weighted:
                    zb *= scales[bi]
                else:
                    totals = np.array([float(row[s:e].sum()) for row in sw_perm])
                    live = totals > 0
                    factor = np.zeros(g, dtype=_F)
                    factor[live] = (-lr / totals[live]).astype(_F)
                    zb *= (ws[:, s:e] * factor[:, None])[:, :, None]
                    if not live.all():  # a batch of zero weight: that network skips the step
                        idle = ~live
                        kept = vel[idle].copy(), params[idle].copy()
                # backward
                np.matmul(hb.transpose(0, 2, 1), zb, out=g2)
                np.matmul(zb, w2h_t, out=d1b)
                np.subtract(1.0, hh, out=tb)
                tb *= hh
                d1b *= tb
                np.matmul(xb.transpose(0, 2, 1), d1b, out=g1)
                # momentum step: v = mom * v - lr * grad (grad already scaled); w += v
                vel *= mom
                vel += grads
                params += vel
                if idle is not None:
                    vel[idle], params[idle] = kept
    return params

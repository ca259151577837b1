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

``sample_weight`` weights each instance's loss as scikit-learn >= 1.7 does (a batch's gradient
is ``sum(w_i g_i) / sum(w_i)``). The ``mlp`` model wraps this estimator in a ``Pipeline``
(mean imputation first), whose ``fit`` takes no ``sample_weight``, so AdaBoostM1 ``"auto"``
still boosts the network by resampling, as before.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.validation import check_is_fitted, validate_data
from threadpoolctl import threadpool_limits

__all__ = ["SigmoidMLP"]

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
        """Train the network on ``X`` (n_samples, n_features) and labels ``y``."""
        self._check_params()
        X, y = validate_data(self, X, y, dtype=np.float64, y_numeric=False)
        self.classes_, y_idx = np.unique(y, return_inverse=True)
        n, d = X.shape
        k = len(self.classes_)
        h = int(self.hidden_units)
        rng = np.random.default_rng(self.random_state)

        lo, hi = X.min(axis=0), X.max(axis=0)
        span = hi - lo
        self.x_scale_ = np.where(span > 0, 2.0 / np.where(span > 0, span, 1.0), 0.0)
        self.x_offset_ = np.where(span > 0, -lo * self.x_scale_ - 1.0, 0.0)

        # Glorot uniform (scikit-learn's logistic factor 2): weights, then biases, per layer
        b1 = np.sqrt(2.0 / (d + h))
        b2 = np.sqrt(2.0 / (h + k))
        params = np.empty((d + 1) * h + (h + 1) * k, dtype=_F)
        w1 = params[: (d + 1) * h].reshape(d + 1, h)
        w2 = params[(d + 1) * h :].reshape(h + 1, k)
        w1[:d] = rng.uniform(-b1, b1, (d, h))
        w1[d] = rng.uniform(-b1, b1, h)
        w2[:h] = rng.uniform(-b2, b2, (h, k))
        w2[h] = rng.uniform(-b2, b2, k)
        self.w_hidden_, self.w_out_ = w1, w2
        self.n_iter_ = 0
        if k < 2:  # one class: nothing to learn
            return self

        if sample_weight is None:
            sw = None
        else:
            sw = np.asarray(sample_weight, dtype=np.float64).reshape(-1)
            if sw.shape[0] != n or np.any(sw < 0) or not np.all(np.isfinite(sw)):
                raise ValueError("sample_weight must be finite, non-negative, one per sample")

        Xa = self._scale_augmented(X)
        Y = np.zeros((n, k), dtype=_F)
        Y[np.arange(n), y_idx] = 1.0
        bs = min(int(self.batch_size), n)
        lr = float(self.learning_rate)
        mom = _F(self.momentum)
        one = _F(1.0)

        # preallocated buffers
        Xs = np.empty_like(Xa)  # shuffled inputs of one epoch
        Ys = np.empty_like(Y)
        ws = np.empty(n, dtype=_F) if sw is not None else None
        H = np.ones((bs, h + 1), dtype=_F)  # hidden activations + constant-1 column
        Z = np.empty((bs, k), dtype=_F)  # output scores -> probabilities -> deltas
        zmax = np.empty((bs, 1), dtype=_F)
        D1 = np.empty((bs, h), dtype=_F)  # hidden deltas
        T = np.empty((bs, h), dtype=_F)
        grads = np.empty_like(params)
        g1 = grads[: (d + 1) * h].reshape(d + 1, h)
        g2 = grads[(d + 1) * h :].reshape(h + 1, k)
        vel = np.zeros_like(params)
        w2h = w2[:h]  # view: output weights without the bias row
        starts = list(range(0, n, bs))
        # per-batch gradient scale -lr / batch size (unweighted)
        scales = [_F(-lr / (min(s + bs, n) - s)) for s in starts]

        # tiny matrices: BLAS threads only add overhead (and oversubscribe parallel folds)
        with np.errstate(over="ignore"), threadpool_limits(limits=1, user_api="blas"):
            for _epoch in range(int(self.epochs)):
                perm = rng.permutation(n)
                np.take(Xa, perm, axis=0, out=Xs)
                np.take(Y, perm, axis=0, out=Ys)
                if sw is not None:
                    sw_perm = sw[perm]
                    ws[:] = sw_perm
                for bi, s in enumerate(starts):
                    e = min(s + bs, n)
                    m = e - s
                    xb = Xs[s:e]
                    hb = H[:m]
                    hh = hb[:, :h]
                    zb = Z[:m]
                    d1 = D1[:m]
                    tb = T[:m]
                    # forward
                    np.matmul(xb, w1, out=d1)
                    np.negative(d1, out=d1)  # logistic as 1 / (1 + exp(-z)): faster than expit
                    np.exp(d1, out=d1)
                    d1 += one
                    np.reciprocal(d1, out=hh)
                    np.matmul(hb, w2, out=zb)
                    np.max(zb, axis=1, keepdims=True, out=zmax[:m])
                    zb -= zmax[:m]
                    np.exp(zb, out=zb)
                    np.sum(zb, axis=1, keepdims=True, out=zmax[:m])
                    zb /= zmax[:m]
                    # output delta, pre-scaled by -lr / (batch weight)
                    zb -= Ys[s:e]
                    if ws is None:
                        zb *= scales[bi]
                    else:
                        wb = ws[s:e]
                        tot = float(sw_perm[s:e].sum())
                        if tot <= 0:
                            continue
                        zb *= (wb * _F(-lr / tot))[:, None]
                    # backward
                    np.matmul(hb.T, zb, out=g2)
                    np.matmul(zb, w2h.T, out=d1)
                    np.subtract(1.0, hh, out=tb)
                    tb *= hh
                    d1 *= tb
                    np.matmul(xb.T, d1, out=g1)
                    # momentum step: v = mom * v - lr * grad (grad already scaled); w += v
                    vel *= mom
                    vel += grads
                    params += vel
                self.n_iter_ += 1
        self.w_hidden_, self.w_out_ = w1.copy(), w2.copy()  # own arrays, not views of params
        return self

    # ----------------------------------------------------------------------------- predict
    def predict_proba(self, X: Any) -> NDArray[np.float64]:
        """Class probabilities (softmax outputs), one row per instance, columns ``classes_``."""
        check_is_fitted(self, "w_out_")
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

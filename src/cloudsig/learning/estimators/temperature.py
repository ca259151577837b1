"""Temperature scaling of class probabilities (Guo et al., "On calibration of modern neural
networks", ICML 2017), for the recognizer's calibration and its finalists' soft vote.

``p ** (1/T)`` renormalized, i.e. a softmax of the log probabilities divided by ``T``: one
parameter that softens (``T > 1``) or sharpens (``T < 1``) a model's probabilities without
changing their order, fitted by the log loss of rows the model did not see.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["FLOOR", "fit_temperature", "log_loss", "normalized", "temperature_scaled"]

#: The smallest probability a log is taken of (a tree's leaf can say 0 for the true class).
FLOOR = 1e-6


def normalized(p: NDArray[np.float64]) -> NDArray[np.float64]:
    """Rows scaled to sum to one (a row of zeros becomes uniform)."""
    total = p.sum(axis=1, keepdims=True)
    return np.where(total > 0, p / np.where(total > 0, total, 1.0), 1.0 / p.shape[1])


def log_loss(proba: NDArray[np.float64], truth: NDArray[np.intp]) -> float:
    """The mean negative log probability of the true class (probabilities floored at 1e-6)."""
    picked = proba[np.arange(len(truth)), truth]
    return float(-np.mean(np.log(np.maximum(picked, FLOOR))))


def temperature_scaled(proba: NDArray[np.float64], temperature: float) -> NDArray[np.float64]:
    """``proba`` at temperature ``temperature`` (rows sum to one)."""
    logits = np.log(np.maximum(np.atleast_2d(np.asarray(proba, dtype=np.float64)), FLOOR)) / float(temperature)
    logits -= logits.max(axis=1, keepdims=True)
    return normalized(np.exp(logits))


def fit_temperature(proba: NDArray[np.float64], truth: NDArray[np.intp]) -> float:
    """The temperature (between 0.05 and 20) that minimizes the log loss of ``proba`` against
    the class columns ``truth``."""
    from scipy.optimize import minimize_scalar

    def loss(log_t: float) -> float:
        return log_loss(temperature_scaled(proba, float(np.exp(log_t))), truth)

    best = minimize_scalar(loss, bounds=(np.log(0.05), np.log(20.0)), method="bounded", options={"xatol": 1e-4})
    return float(np.exp(best.x))

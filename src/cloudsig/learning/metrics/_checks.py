"""Argument checks shared by :mod:`.uncertainty` and :mod:`.paired_tests`: every bad input
raises ``ValueError`` with the argument's name."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray


def check_alpha(alpha: float) -> float:
    """``alpha`` as a float strictly between 0 and 1."""
    alpha = float(alpha)
    if not (0.0 < alpha < 1.0):
        raise ValueError(f"alpha must lie strictly between 0 and 1, got {alpha}")
    return alpha


def check_ratio(ratio: float) -> float:
    """``ratio`` (``n_test / n_train``) as a finite float >= 0."""
    ratio = float(ratio)
    if not math.isfinite(ratio) or ratio < 0.0:
        raise ValueError(f"ratio (n_test / n_train) must be finite and >= 0, got {ratio}")
    return ratio


def finite_values(values: ArrayLike, name: str, minimum: int) -> NDArray[np.float64]:
    """``values`` as a finite 1-D float array of at least ``minimum`` entries."""
    try:
        array = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise ValueError(f"{name} must be numbers: {error}") from error
    if array.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {array.shape}")
    if array.size < minimum:
        raise ValueError(f"{name} needs at least {minimum} value(s), got {array.size}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (no nan or inf)")
    return array



def check_integer(value: int, name: str, minimum: int) -> int:
    """``value`` as an int of at least ``minimum`` (a bool is not an integer here)."""
    # ValueError, not TypeError: the module promises one exception type for every bad input.
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ValueError(f"{name} must be an integer, got {value!r}")  # noqa: TRY004
    if value < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {value}")
    return int(value)

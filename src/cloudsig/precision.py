"""Stored precision: what is written is what every x86-64 machine computes.

OpenBLAS picks its kernels by processor (and ``OPENBLAS_CORETYPE``), so a matrix product or a
LAPACK solve can differ in its last bits from one machine to the next. Those differences are
far below anything the study measures, but left alone they reach the results through every
discrete step downstream: a point on a histogram bin edge, an iteration that stops one step
earlier. Two roundings cut them off where they start (docs/deviations.md, "Stored precision"):

* :func:`snap_to_grid`: a cloud's points on a grid of ``2**-bits`` of its extent (a power of
  two, so the snapping is exact arithmetic); with 30 bits the grid is about 1e-9 of the
  object's size, a millionth of the scanner's depth noise and six orders above the last-bit
  differences;
* :func:`stored_value` / :func:`stored_values`: every feature value (fit coefficients, R²,
  RMSE, the degree of symmetry) written to ``digits`` significant decimal digits (6 by
  default), correctly rounded by Python's float formatting.

A value whose last bits differ still rounds the same way unless it lies within those bits of a
rounding boundary, so equality across machines becomes very likely, not certain; what the two
roundings cannot absorb (fits that reach another local minimum) is measured in
docs/benchmarks.md.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["grid_step", "power_of_two_step", "round_to_grid", "snap_to_grid", "stored_value", "stored_values"]


def power_of_two_step(scale: float, bits: int) -> float:
    """``2**(floor(log2 scale) - bits)`` (``2**-bits`` for a scale that is not positive): a grid
    ``bits`` binary digits below ``scale``, on which rounding is exact arithmetic."""
    exponent = math.floor(math.log2(scale)) if scale > 0.0 else 0
    return math.ldexp(1.0, exponent - int(bits))


def round_to_grid(values: ArrayLike, scale: float, bits: int) -> NDArray[np.float64]:
    """``values`` rounded to the nearest node of the grid of :func:`power_of_two_step`
    (round half to even)."""
    step = power_of_two_step(scale, bits)
    return np.rint(np.asarray(values, dtype=np.float64) / step) * step


def grid_step(points: NDArray[np.float64], bits: int) -> float:
    """The grid spacing for ``points``: ``2**(floor(log2 extent) - bits)``, the extent being the
    largest side of the points' bounding box (1 for a single point)."""
    return power_of_two_step(_extent(points), bits)


def _extent(points: NDArray[np.float64]) -> float:
    """The largest side of the points' bounding box (0 for no points)."""
    return float(np.max(points.max(axis=0) - points.min(axis=0))) if len(points) else 0.0


def snap_to_grid(points: ArrayLike, bits: int | None) -> NDArray[np.float64]:
    """``points`` (n, 3) rounded to the nearest node of the grid of :func:`grid_step`
    (round half to even). ``bits=None`` returns the points unchanged, as float64."""
    p = np.asarray(points, dtype=np.float64)
    if bits is None or p.size == 0:
        return p
    if int(bits) < 1:
        raise ValueError(f"grid bits must be a positive integer, got {bits!r}")
    return round_to_grid(p, _extent(p), int(bits))


def stored_value(value: float, digits: int | None) -> float:
    """``value`` to ``digits`` significant decimal digits (``None``: unchanged); non-finite
    values pass through."""
    if digits is None or not math.isfinite(value):
        return float(value)
    return float(f"{float(value):.{int(digits)}g}")


def stored_values(values: Iterable[float] | ArrayLike, digits: int | None) -> NDArray[np.float64]:
    """:func:`stored_value` of every element, as a float64 array of the same shape."""
    a = np.asarray(values, dtype=np.float64)
    if digits is None:
        return a.copy()
    return np.array([stored_value(v, digits) for v in a.ravel()], dtype=np.float64).reshape(a.shape)

"""Entropies of contingency tables as Weka computes them (Section 5.2.1; ``ContingencyTables``).

A contingency table here is ``(..., branches, classes)``: the class weights in each branch of a
split (the rows) by class (the columns). Weka's RandomTree scores a split by
``entropyOverColumns - entropyConditionedOnRows`` in bits; so do :func:`gain` and
:func:`split_point_gains`, with Weka's order of additions (Weka adds in loops, in order; numpy's
``sum`` adds pairwise, which can differ in the last bit and so pick another split on a tie).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "LN2",
    "WEKA_SMALL",
    "entropy_conditioned_on_rows",
    "entropy_over_columns",
    "gain",
    "in_order_sum",
    "split_point_gains",
    "xlogx",
]

#: ``weka.core.Utils.SMALL``: Weka's tolerance for "equal" and "greater than zero".
WEKA_SMALL = 1e-6
LN2 = math.log(2.0)


def xlogx(a: NDArray[np.float64]) -> NDArray[np.float64]:
    """Weka's ``ContingencyTables.lnFunc`` elementwise: ``x ln x`` for x > 0, else 0."""
    out = np.zeros_like(a, dtype=np.float64)
    np.log(a, out=out, where=a > 0)
    out *= a
    return out


def in_order_sum(a: NDArray[np.float64], axis: int) -> NDArray[np.float64]:
    """Sum along ``axis`` added up in order, as Weka's loops do (numpy's ``sum`` is pairwise)."""
    return np.take(np.cumsum(a, axis=axis), -1, axis=axis)


def entropy_over_columns(dist: NDArray[np.float64]) -> NDArray[np.float64]:
    """``ContingencyTables.entropyOverColumns`` (bits) of tables ``(..., branches, classes)``:
    the class entropy before the split, with Weka's order of additions; 0 for an empty table."""
    columns = in_order_sum(dist, -2)
    total = in_order_sum(columns, -1)
    value = in_order_sum(-xlogx(columns), -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = (value + xlogx(total)) / (total * LN2)
    return np.where(np.abs(total) < WEKA_SMALL, 0.0, out)


def entropy_conditioned_on_rows(dist: NDArray[np.float64]) -> NDArray[np.float64]:
    """``ContingencyTables.entropyConditionedOnRows`` (bits) of tables ``(..., branches,
    classes)``: the class entropy after the split, with Weka's order of additions."""
    rows = in_order_sum(dist, -1)
    total = in_order_sum(rows, -1)
    terms = np.concatenate([xlogx(dist), -xlogx(rows)[..., None]], axis=-1)
    value = in_order_sum(terms.reshape(*terms.shape[:-2], -1), -1)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = -value / (total * LN2)
    return np.where(np.abs(total) < WEKA_SMALL, 0.0, out)


def gain(dist: NDArray[np.float64]) -> NDArray[np.float64]:
    """RandomTree's ``gain(dist, priorVal(dist))``: information gain of a split, in bits."""
    return entropy_over_columns(dist) - entropy_conditioned_on_rows(dist)


def split_point_gains(left: NDArray[np.float64], total: NDArray[np.float64]) -> NDArray[np.float64]:
    """What Weka's split-point search compares: ``priorVal - entropyConditionedOnRows`` of
    ``[left, total - left]`` for every candidate (``left``: (..., C)), the prior taken once
    from ``[0, total]``."""
    prior = entropy_over_columns(np.stack([np.zeros_like(total), total]))
    table = np.stack([left, total - left], axis=-2)
    return prior - entropy_conditioned_on_rows(table)

"""Histogram bin counts that do not depend on the last bits of the measures.

A measure that lies on a bin edge in exact arithmetic (a right angle of a box, a distance of
half the cube on a symmetric object) is computed one or two units in the last place above or
below the edge, depending on the processor's kernels (OpenBLAS's, numpy's SIMD), and
``numpy.histogram`` then puts it in one bin on one machine and in the next bin on another.
:func:`bin_counts` counts a value within ``EDGE_TOLERANCE`` of a bin width below an inner
edge in the bin above it, where exact arithmetic puts a value on the edge, so the count is
the same on every machine (docs/deviations.md, "The same numbers on every machine"). Everywhere else it is
``numpy.histogram`` with ``range=(lo, hi)``: bins ``[e_i, e_{i+1})``, the last one closed.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["EDGE_TOLERANCE", "bin_counts"]

#: Width of the band below each inner edge that counts as the edge, in bin widths: six orders
#: above the last-bit differences of a measure of order one, far below any spacing the data have.
EDGE_TOLERANCE = 1e-9


def bin_counts(values: ArrayLike, lo: float, hi: float, bins: int) -> NDArray[np.int64]:
    """Counts of ``values`` (all within ``[lo, hi]``) in ``bins`` equal bins of ``[lo, hi]``.

    The edges are ``numpy.linspace(lo, hi, bins + 1)``; a value ``v`` goes to bin ``i`` when
    ``e_i - tol <= v < e_{i+1} - tol`` for the inner edges, ``tol = EDGE_TOLERANCE * (hi - lo)
    / bins``. Values below ``lo`` or above ``hi`` are the caller's to clip.
    """
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    edges = np.linspace(lo, hi, int(bins) + 1)
    tolerance = EDGE_TOLERANCE * (hi - lo) / int(bins)
    index = np.searchsorted(edges[1:-1] - tolerance, v, side="right")
    return np.bincount(index, minlength=int(bins)).astype(np.int64)

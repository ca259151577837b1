"""Small tests on point sets that the data and the features stages share.

A module of its own (numpy only), so that neither stage's code digest takes the other's modules.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["has_distinct_points"]

#: Rows of the cloud that :func:`has_distinct_points` looks at before scanning all of it.
_DISTINCT_PREFIX = 1024


def has_distinct_points(p: NDArray[np.float64], k: int) -> bool:
    """Whether the cloud holds at least ``k`` distinct points (k small; O(k n)).

    Distinct means unequal rows (``!=`` on the coordinates; no tolerance). Used by
    :func:`cloudsig.data.io.validate_points` (k = 4) and by the shape distributions (k = the points of a tuple).
    A prefix of the cloud is tried first: ``k`` distinct points in it are ``k`` in the cloud,
    which settles the usual case without copying the whole cloud ``k`` times.
    """

    def count_at_least(rest: NDArray[np.float64]) -> bool:
        for _ in range(k):
            if len(rest) == 0:
                return False
            rest = rest[np.any(rest != rest[0], axis=1)]
        return True

    if len(p) > _DISTINCT_PREFIX and count_at_least(p[:_DISTINCT_PREFIX]):
        return True
    return count_at_least(p)

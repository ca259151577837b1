"""XYZ text clouds: ``x y z [ignored columns]`` per line."""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.io.common import _read_bytes, _text_lines
from cloudsig.errors import BadInputError


def _read_xyz(path: str | os.PathLike[str]) -> NDArray[np.float64]:
    """Read a whitespace-separated text cloud, ``x y z [ignored columns]`` per line."""
    source = str(path)
    lines = _text_lines(_read_bytes(path), source, "XYZ")
    if not lines:
        raise BadInputError(source, "no points")
    try:
        points = np.loadtxt(lines, dtype=np.float64, usecols=(0, 1, 2), ndmin=2, comments=None)
    except ValueError as exc:
        raise BadInputError(source, f"cannot parse as XYZ: {exc}") from None
    return points

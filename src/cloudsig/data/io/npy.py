"""NumPy ``.npy`` clouds: an (n, >=3) array whose first three columns are x, y, z."""

from __future__ import annotations

import io
import os

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.io.common import _read_bytes
from cloudsig.errors import BadInputError


def _read_npy(path: str | os.PathLike[str]) -> NDArray[np.float64]:
    """Read an ``.npy`` array of shape (n, 3) or (n, >=3) (first three columns are x, y, z)."""
    source = str(path)
    data = _read_bytes(path)
    if not data.startswith(b"\x93NUMPY"):
        raise BadInputError(source, "cannot parse as NPY: missing the NumPy file signature")
    try:
        array = np.load(io.BytesIO(data), allow_pickle=False)
    except (ValueError, OSError, EOFError) as exc:
        raise BadInputError(source, f"cannot parse as NPY: {exc}") from None
    if array.ndim != 2 or array.shape[1] < 3:
        raise BadInputError(
            source, f"NPY array has shape {array.shape}, expected (n, 3) or (n, >=3)"
        )
    try:
        return np.asarray(array[:, :3], dtype=np.float64)
    except (TypeError, ValueError):
        raise BadInputError(source, f"NPY array of dtype {array.dtype} is not numeric") from None

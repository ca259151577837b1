"""NumPy ``.npy`` clouds: an (n, >=3) array whose first three columns are x, y, z."""

from __future__ import annotations

import io
import os
import tokenize

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.io.common import _read_bytes
from cloudsig.errors import BadInputError

#: The NPY header readers by format version (3.0 only allows UTF-8 field names: not a cloud).
_HEADER_READERS = {
    (1, 0): np.lib.format.read_array_header_1_0,
    (2, 0): np.lib.format.read_array_header_2_0,
}


def _read_npy(path: str | os.PathLike[str]) -> NDArray[np.float64]:
    """Read an ``.npy`` array of shape (n, 3) or (n, >=3) (first three columns are x, y, z)."""
    source = str(path)
    data = _read_bytes(path)
    if not data.startswith(b"\x93NUMPY"):
        raise BadInputError(source, "cannot parse as NPY: missing the NumPy file signature")
    stream = io.BytesIO(data)
    try:
        version = np.lib.format.read_magic(stream)
        read_header = _HEADER_READERS.get(version)
        if read_header is None:
            raise BadInputError(source, f"cannot parse as NPY: format version {version} is not supported")
        shape, _, dtype = read_header(stream)
        declared = int(np.prod(shape, dtype=object)) * dtype.itemsize
        if declared > len(data) - stream.tell():
            raise BadInputError(
                source, f"truncated: header declares shape {shape} ({declared} bytes), file holds "
                f"{len(data) - stream.tell()} bytes of data"
            )
        stream.seek(0)
        array = np.load(stream, allow_pickle=False)
    except BadInputError:
        raise
    except (ValueError, OSError, EOFError, SyntaxError, tokenize.TokenError, OverflowError, TypeError,
            MemoryError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise BadInputError(source, f"cannot parse as NPY: {reason}") from None
    if array.ndim != 2 or array.shape[1] < 3:
        raise BadInputError(
            source, f"NPY array has shape {array.shape}, expected (n, 3) or (n, >=3)"
        )
    try:
        return np.asarray(array[:, :3], dtype=np.float64)
    except (TypeError, ValueError):
        raise BadInputError(source, f"NPY array of dtype {array.dtype} is not numeric") from None

"""STL meshes (binary and ASCII) with numpy only; exactly equal corners are merged into one vertex."""

from __future__ import annotations

import os
import re

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.io.common import _read_bytes
from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError

_BINARY_HEADER = 84
_BINARY_FACET = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
_VERTEX = re.compile(rb"vertex\s+(\S+)\s+(\S+)\s+(\S+)")


def _mesh_of_corners(corners: NDArray[np.float64]) -> Mesh:
    """Triangles given as (n, 3, 3) corners -> a mesh whose equal corners share a vertex."""
    vertices, inverse = np.unique(corners.reshape(-1, 3), axis=0, return_inverse=True)
    return Mesh(vertices, inverse.reshape(-1, 3).astype(np.int64))


def _read_stl(path: str | os.PathLike[str]) -> Mesh:
    """Read an STL file. A file whose size is that of a binary STL of its declared facet count is
    binary; otherwise a file starting with ``solid`` is ASCII."""
    source = str(path)
    data = _read_bytes(path)
    if len(data) >= _BINARY_HEADER:
        n_facets = int(np.frombuffer(data, "<u4", count=1, offset=80)[0])
        if len(data) == _BINARY_HEADER + n_facets * _BINARY_FACET.itemsize:
            table = np.frombuffer(data, _BINARY_FACET, count=n_facets, offset=_BINARY_HEADER)
            return _mesh_of_corners(table["corners"].astype(np.float64))
    if not data.lstrip().startswith(b"solid"):
        raise BadInputError(
            source, "cannot parse as STL: neither a binary STL of its declared size nor ASCII 'solid'"
        )
    matches = _VERTEX.findall(data)
    if not matches or len(matches) % 3:
        raise BadInputError(source, f"cannot parse as STL: {len(matches)} 'vertex' lines, not 3 per facet")
    try:
        corners = np.array(matches, dtype=np.float64)
    except ValueError:
        raise BadInputError(source, "cannot parse as STL: a 'vertex' line holds a non-number") from None
    return _mesh_of_corners(corners.reshape(-1, 3, 3))

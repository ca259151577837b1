"""The open3d fallbacks, for the formats our numpy readers do not parse (OBJ, STL, ASCII PLY,
compressed PCD). open3d is imported inside the functions: it costs about 1 s."""

from __future__ import annotations

import os

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.io.common import _read_bytes
from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError


def _open3d_mesh(path: str | os.PathLike[str], fmt: str) -> Mesh:
    """Read a mesh with open3d, which returns empty geometry on garbage: we raise instead."""
    import open3d as o3d

    _read_bytes(path)
    with o3d.utility.VerbosityContextManager(o3d.utility.VerbosityLevel.Error):
        mesh = o3d.io.read_triangle_mesh(str(path), enable_post_processing=False)
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    if len(vertices) == 0:
        raise BadInputError(str(path), f"cannot parse as {fmt}: open3d read no vertices")
    return Mesh(vertices, np.asarray(mesh.triangles, dtype=np.int64))


def _open3d_points(path: str | os.PathLike[str], fmt: str) -> NDArray[np.float64]:
    """Read a cloud with open3d (NaN points removed); empty result means the file did not parse."""
    import open3d as o3d

    _read_bytes(path)
    with o3d.utility.VerbosityContextManager(o3d.utility.VerbosityLevel.Error):
        cloud = o3d.io.read_point_cloud(str(path))
    points = np.asarray(cloud.points, dtype=np.float64)
    if len(points) == 0:
        raise BadInputError(str(path), f"cannot parse as {fmt}: open3d read no points")
    return points

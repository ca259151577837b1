"""Wavefront OBJ meshes with numpy only: ``v`` and ``f`` lines; everything else is skipped.

Faces may be polygons (fan-triangulated) with ``i``, ``i/t``, ``i//n`` or ``i/t/n`` corners and
negative (relative) indices. Groups, objects, materials, texture coordinates, normals, lines and
free-form geometry do not change the shape and are ignored. An OBJ without faces is a cloud.
"""

from __future__ import annotations

import os

import numpy as np

from cloudsig.data.io.common import PointCloud, _read_bytes, _text_lines
from cloudsig.data.io.polygons import fan_triangles
from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError


def _corner_index(token: str, n_vertices: int) -> int:
    index = int(token.split("/", 1)[0])
    if index < 0:  # relative to the vertices read so far
        return n_vertices + index
    if index == 0:
        raise ValueError("vertex index 0 (OBJ indices start at 1)")
    return index - 1


def _read_obj(path: str | os.PathLike[str]) -> Mesh | PointCloud:
    """Read the vertices and faces of an OBJ file."""
    source = str(path)
    lines = _text_lines(_read_bytes(path), source, "OBJ")
    vertex_rows: list[str] = []
    counts: list[int] = []
    corners: list[int] = []
    try:
        for line in lines:
            keyword, _, rest = line.partition(" ")
            if keyword == "v":
                vertex_rows.append(rest)
            elif keyword == "f":
                tokens = rest.split()
                counts.append(len(tokens))
                corners.extend(_corner_index(t, len(vertex_rows)) for t in tokens)
        coordinates = [row.split()[:3] for row in vertex_rows]
        short = next((i for i, c in enumerate(coordinates) if len(c) < 3), None)
        if short is not None:
            raise BadInputError(source, f"cannot parse as OBJ: 'v' line {short + 1} has fewer than 3 coordinates")
        vertices = np.array(coordinates, dtype=np.float64).reshape(-1, 3)
        corner_array = np.array(corners, dtype=np.int64)
    except (ValueError, OverflowError) as exc:
        raise BadInputError(source, f"cannot parse as OBJ: {exc}") from None
    if not len(vertices):
        raise BadInputError(source, "cannot parse as OBJ: no 'v' lines")
    if not counts:
        return PointCloud(vertices)
    return Mesh(vertices, fan_triangles(np.array(counts), corner_array))

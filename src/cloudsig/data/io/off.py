"""OFF meshes (ModelNet's format), including its glued-counts header quirk."""

from __future__ import annotations

import os
import re
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from cloudsig.data.io.common import _read_bytes, _text_lines
from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError


def _read_off(path: str | os.PathLike[str]) -> Mesh:
    """Parse OFF, with ModelNet's quirk of counts glued to the keyword ("OFF490 518 0").

    Vertex lines may carry extra columns (colours), which are ignored; polygons with more than
    three corners are fan-triangulated. The common all-triangle case is parsed in one numpy call.
    """
    source = str(path)
    lines = _text_lines(_read_bytes(path), source, "OFF")
    match = re.match(r"^([A-Z]*OFF)(.*)$", lines[0]) if lines else None
    if match is None:
        raise BadInputError(source, "cannot parse as OFF: first line is not an OFF keyword")
    rest = lines[1:]
    counts_text = match.group(2).strip()
    if not counts_text:
        if not rest:
            raise BadInputError(source, "cannot parse as OFF: no vertex/face counts")
        counts_text, rest = rest[0], rest[1:]
    try:
        counts = [int(w) for w in counts_text.split()]
        n_vertices, n_faces = counts[0], counts[1]
    except (ValueError, IndexError):
        raise BadInputError(
            source, f"cannot parse as OFF: bad counts line {counts_text!r}"
        ) from None
    if n_vertices < 0 or n_faces < 0:
        raise BadInputError(source, "cannot parse as OFF: negative counts")
    if len(rest) < n_vertices + n_faces:
        raise BadInputError(
            source,
            f"truncated: header declares {n_vertices} vertices and {n_faces} faces, "
            f"file holds {len(rest)} data lines",
        )
    try:
        vtok = np.array(" ".join(rest[:n_vertices]).split(), dtype=np.float64)
        if n_vertices and (vtok.size % n_vertices or vtok.size // n_vertices < 3):
            raise ValueError("uneven vertex lines")
        vertices = vtok.reshape(n_vertices, -1)[:, :3] if n_vertices else np.zeros((0, 3))
        face_lines = rest[n_vertices : n_vertices + n_faces]
        ftok = np.array(" ".join(face_lines).split(), dtype=np.int64)
        if ftok.size == 4 * n_faces and np.all(ftok[0::4] == 3):
            faces = ftok.reshape(-1, 4)[:, 1:]
        else:
            faces = _fan_triangulate(face_lines)
    except (ValueError, OverflowError, IndexError) as exc:
        raise BadInputError(source, f"cannot parse as OFF: {exc}") from None
    return Mesh(vertices, faces)


def _fan_triangulate(face_lines: Sequence[str]) -> NDArray[np.int64]:
    """Fan-triangulate OFF polygon lines ``k i0 i1 ... [colour]`` (slow path, mixed polygons)."""
    triangles: list[NDArray[np.int64]] = []
    for line in face_lines:
        words = np.array(line.split()[: int(line.split()[0]) + 1], dtype=np.int64)
        k, idx = int(words[0]), words[1:]
        if k < 3 or idx.size != k:
            raise ValueError(f"bad face line {line!r}")
        triangles.append(np.column_stack([np.full(k - 2, idx[0]), idx[1:-1], idx[2:]]))
    return np.concatenate(triangles) if triangles else np.zeros((0, 3), np.int64)

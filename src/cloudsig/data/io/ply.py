"""PLY: our numpy-only binary reader and writer, header comments and the provenance comment.

Our PLY files store coordinates as little-endian ``float64`` ("double") so that a cloud written
by one step is read back bit for bit by the next. ASCII PLY and polygon faces are read by
open3d (:mod:`cloudsig.data.io.native`) through :func:`cloudsig.data.io.load_geometry`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.atomic import atomic_write
from cloudsig.data.io.common import _read_bytes, _Unsupported
from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError

_PLY_TYPES: dict[str, str] = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}  # fmt: skip


@dataclass(frozen=True)
class _PlyElement:
    name: str
    count: int
    # ("scalar", dtype, name) or ("list", count dtype, item dtype, name)
    properties: tuple[tuple[str, ...], ...]


def _ply_header_lines(data: bytes, source: str) -> tuple[list[str], int]:
    """The header lines of a PLY (before ``end_header``) and the byte offset of its body."""
    if not data.startswith(b"ply"):
        raise BadInputError(source, "cannot parse as PLY: file does not start with 'ply'")
    end = data.find(b"end_header")
    if end < 0:
        raise BadInputError(source, "cannot parse as PLY: no 'end_header' line")
    newline = data.find(b"\n", end)
    body = len(data) if newline < 0 else newline + 1
    try:
        return data[:end].decode("ascii").splitlines(), body
    except UnicodeDecodeError:
        raise BadInputError(source, "cannot parse as PLY: header is not ASCII text") from None


def _ply_header(data: bytes, source: str) -> tuple[str, list[_PlyElement], int]:
    """Parse a PLY header: return (format, elements, byte offset of the body)."""
    lines, body = _ply_header_lines(data, source)
    fmt = ""
    elements: list[_PlyElement] = []
    name, count, props = "", 0, []
    for line in lines[1:]:
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        try:
            if words[0] == "format":
                fmt = words[1]
            elif words[0] == "element":
                if name:
                    elements.append(_PlyElement(name, count, tuple(props)))
                name, count, props = words[1], int(words[2]), []
            elif words[0] == "property" and words[1] == "list":
                props.append(("list", _PLY_TYPES[words[2]], _PLY_TYPES[words[3]], words[4]))
            elif words[0] == "property":
                props.append(("scalar", _PLY_TYPES[words[1]], words[2]))
            else:
                raise ValueError(line)
        except (IndexError, KeyError, ValueError):
            raise BadInputError(source, f"cannot parse as PLY: bad header line {line!r}") from None
    if name:
        elements.append(_PlyElement(name, count, tuple(props)))
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise BadInputError(source, f"cannot parse as PLY: unknown format {fmt!r}")
    if any(e.count < 0 for e in elements):
        raise BadInputError(source, "cannot parse as PLY: negative element count")
    return fmt, elements, body


def _read_ply(
    path: str | os.PathLike[str], want_faces: bool
) -> tuple[NDArray[np.float64], NDArray[np.int64] | None]:
    """Read vertices (and triangle faces if ``want_faces``) of a binary PLY with numpy only.

    Returns ``(vertices, faces)``; ``faces`` is None when the file has no face element.
    Raises :class:`_Unsupported` for ASCII PLY, polygons other than triangles, or list-valued
    elements before the ones we need (their size is unknown without a per-row walk).
    """
    source = str(path)
    data = _read_bytes(path)
    fmt, elements, offset = _ply_header(data, source)
    if fmt == "ascii":
        raise _Unsupported("ascii PLY")
    order = "<" if fmt == "binary_little_endian" else ">"
    vertices: NDArray[np.float64] | None = None
    faces: NDArray[np.int64] | None = None
    for element in elements:
        if vertices is not None and (faces is not None or not want_faces):
            break
        fields: list[tuple[Any, ...]] = []
        list_field = None
        for prop in element.properties:
            if prop[0] == "scalar":
                fields.append((prop[2], order + prop[1]))
            elif (
                element.name == "face"
                and list_field is None
                and prop[3] in ("vertex_indices", "vertex_index")
            ):
                # Fast path: assume every face is a triangle, then check the counts.
                fields.append(("__n", order + prop[1]))
                fields.append((prop[3], order + prop[2], (3,)))
                list_field = prop[3]
            else:
                raise _Unsupported(f"list property in element {element.name!r}")
        dtype = np.dtype(fields)
        available = (len(data) - offset) // dtype.itemsize if dtype.itemsize else 0
        label = (
            "vertices"
            if element.name == "vertex"
            else "faces"
            if element.name == "face"
            else element.name
        )
        if available < element.count:
            raise BadInputError(
                source,
                f"truncated: header declares {element.count} {label}, file holds {available}",
            )
        table = np.frombuffer(data, dtype=dtype, count=element.count, offset=offset)
        offset += element.count * dtype.itemsize
        if element.name == "vertex":
            names = set(dtype.names or ())
            if not {"x", "y", "z"} <= names:
                raise BadInputError(source, "cannot parse as PLY: vertex element lacks x, y, z")
            vertices = np.column_stack([table["x"], table["y"], table["z"]]).astype(np.float64)
        elif element.name == "face" and want_faces:
            if list_field is None:
                raise BadInputError(
                    source, "cannot parse as PLY: face element lacks vertex_indices"
                )
            if element.count and not np.all(table["__n"] == 3):
                raise _Unsupported("non-triangle faces")
            faces = table[list_field].astype(np.int64).reshape(-1, 3)
    if vertices is None:
        raise BadInputError(source, "cannot parse as PLY: no vertex element")
    return vertices, faces


def _ply_header_text(n_vertices: int, n_faces: int | None, comments: Sequence[str] = ()) -> bytes:
    for comment in comments:
        if "\n" in comment or "\r" in comment or not comment.isascii():
            raise ValueError("a PLY comment is one line of ASCII")
    lines = [
        "ply",
        "format binary_little_endian 1.0",
        "comment written by cloudsig",
        *(f"comment {c}" for c in comments),
        f"element vertex {n_vertices}",
        "property double x",
        "property double y",
        "property double z",
    ]
    if n_faces is not None:
        lines += [f"element face {n_faces}", "property list uchar int vertex_indices"]
    lines.append("end_header")
    return ("\n".join(lines) + "\n").encode("ascii")


def write_ply_points(
    path: str | os.PathLike[str], points: NDArray[np.floating], comments: Sequence[str] = ()
) -> None:
    """Write a cloud as binary little-endian PLY, ``double`` x y z (exact round trip); atomic.

    ``comments`` become header ``comment`` lines (one line of ASCII each): the workflow writes
    the cloud's provenance there (:func:`read_ply_comments` reads it back).
    """
    pts = np.ascontiguousarray(np.asarray(points, dtype="<f8").reshape(-1, 3))
    with atomic_write(path, "wb") as handle:
        handle.write(_ply_header_text(len(pts), None, comments))
        handle.write(pts.tobytes())


def read_ply_comments(path: str | os.PathLike[str]) -> list[str]:
    """The ``comment`` lines of a PLY header, in order, without the keyword.

    Reads only as far as ``end_header``; a file that is not PLY raises :class:`BadInputError`.
    """
    head = b""
    with open(path, "rb") as handle:
        while b"end_header" not in head:
            block = handle.read(1 << 16)
            if not block:
                break
            head += block
    lines, _ = _ply_header_lines(head, str(path))
    return [line[len("comment "):] for line in lines if line.startswith("comment ")]


#: The prefix of the PLY header comment that holds a cloud's provenance (one line of JSON).
PROVENANCE_PREFIX = "cloudsig "


def provenance_comment(record: Mapping[str, Any]) -> str:
    """A provenance record as one ASCII header comment for :func:`write_ply_points`."""
    import json

    return PROVENANCE_PREFIX + json.dumps(record, sort_keys=True, separators=(",", ":"), ensure_ascii=True)


def read_ply_provenance(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The provenance record of a cloud written with :func:`provenance_comment` ({} if none)."""
    import json

    for comment in read_ply_comments(path):
        if comment.startswith(PROVENANCE_PREFIX):
            return json.loads(comment[len(PROVENANCE_PREFIX):])
    return {}


def read_ply_points(path: str | os.PathLike[str]) -> NDArray[np.float64]:
    """Read the vertices of a binary PLY (cloud or mesh) as an (n, 3) float64 array (numpy only)."""
    try:
        vertices, _ = _read_ply(path, want_faces=False)
    except _Unsupported as exc:
        raise BadInputError(
            str(path), f"read_ply_points reads binary PLY only ({exc}); use load_geometry"
        ) from None
    return vertices


def write_ply_mesh(path: str | os.PathLike[str], mesh: Mesh) -> None:
    """Write a triangle mesh as binary little-endian PLY (double vertices, int32 faces); atomic."""
    vertices = np.ascontiguousarray(np.asarray(mesh.vertices, dtype="<f8").reshape(-1, 3))
    faces = np.asarray(mesh.faces).reshape(-1, 3)
    if len(faces) and (faces.min() < 0 or faces.max() > np.iinfo(np.int32).max):
        raise ValueError("face indices do not fit in a PLY int")
    table = np.empty(len(faces), dtype=np.dtype([("n", "u1"), ("i", "<i4", (3,))]))
    table["n"] = 3
    table["i"] = faces
    with atomic_write(path, "wb") as handle:
        handle.write(_ply_header_text(len(vertices), len(faces)))
        handle.write(vertices.tobytes())
        handle.write(table.tobytes())


def read_ply_mesh(path: str | os.PathLike[str]) -> Mesh:
    """Read a binary triangle-mesh PLY (numpy only); a PLY without faces gives a face-less mesh."""
    try:
        vertices, faces = _read_ply(path, want_faces=True)
    except _Unsupported as exc:
        raise BadInputError(
            str(path), f"read_ply_mesh reads binary triangle PLY only ({exc}); use load_geometry"
        ) from None
    return Mesh(vertices, np.zeros((0, 3), np.int64) if faces is None else faces)

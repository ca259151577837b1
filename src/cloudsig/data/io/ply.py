"""PLY: our numpy-only reader (ASCII and binary, any polygons) and writer, header comments and
the provenance comment.

Our PLY files store coordinates as little-endian ``float64`` ("double") so that a cloud written
by one step is read back bit for bit by the next. The reader is pure Python and numpy, so a
corrupt file ends in a :class:`~cloudsig.errors.BadInputError`, never in a crash of the process.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.atomic import atomic_write
from cloudsig.data.io.common import _read_bytes, open_input
from cloudsig.data.io.polygons import fan_triangles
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
    for element in elements:
        names = [prop[-1] for prop in element.properties]
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise BadInputError(
                source, f"cannot parse as PLY: element {element.name!r} repeats property {repeated[0]!r}"
            )
    return fmt, elements, body


def _label(element: _PlyElement) -> str:
    return {"vertex": "vertices", "face": "faces"}.get(element.name, element.name)


def _face_list(element: _PlyElement) -> str | None:
    """The name of a face element's corner-index list property, if it has one."""
    for prop in element.properties:
        if prop[0] == "list" and prop[3] in ("vertex_indices", "vertex_index"):
            return prop[3]
    return None


def _read_ply(
    path: str | os.PathLike[str], want_faces: bool
) -> tuple[NDArray[np.float64], NDArray[np.int64] | None]:
    """Read vertices (and faces if ``want_faces``) of an ASCII or binary PLY with numpy only.

    Returns ``(vertices, faces)``; ``faces`` is None when the file has no face element.
    Polygons are fan-triangulated. A binary element of scalar properties is read in one numpy
    call, and so is a face element of triangles; other list-valued elements are walked row by
    row. Every count the header declares is checked against the bytes the file holds before
    anything is allocated for it.
    """
    source = str(path)
    data = _read_bytes(path)
    fmt, elements, body_offset = _ply_header(data, source)
    if fmt == "ascii":
        return _read_ascii_body(data[body_offset:], elements, want_faces, source)
    order = "<" if fmt == "binary_little_endian" else ">"
    offset = body_offset

    def read_element(element: _PlyElement) -> tuple[dict[str, Any], Any]:
        nonlocal offset
        if all(prop[0] == "scalar" for prop in element.properties):
            table, offset = _binary_scalars(data, offset, element, order, source)
            return {name: table[name] for name in table.dtype.names or ()}, None
        columns, corners, offset = _binary_rows(data, offset, element, order, source)
        return columns, corners

    return _collect_elements(elements, want_faces, source, read_element)


def _collect_elements(
    elements: Sequence[_PlyElement], want_faces: bool, source: str,
    read_element: Callable[[_PlyElement], tuple[dict[str, Any], Any]],
) -> tuple[NDArray[np.float64], NDArray[np.int64] | None]:
    """Read the elements in order until the vertices (and faces) are in; the others are read
    only to get past them."""
    vertices: NDArray[np.float64] | None = None
    faces: NDArray[np.int64] | None = None
    for element in elements:
        if vertices is not None and (faces is not None or not want_faces):
            break
        columns, corners = read_element(element)
        if element.name == "vertex":
            vertices = _vertex_columns(columns, source)
        elif element.name == "face" and want_faces:
            faces = _faces_of(corners, element, source)
    if vertices is None:
        raise BadInputError(source, "cannot parse as PLY: no vertex element")
    return vertices, faces


def _vertex_columns(columns: Mapping[str, Any], source: str) -> NDArray[np.float64]:
    if not {"x", "y", "z"} <= set(columns):
        raise BadInputError(source, "cannot parse as PLY: vertex element lacks x, y, z")
    return np.column_stack([np.asarray(columns[a]) for a in "xyz"]).astype(np.float64)


def _faces_of(
    corners: tuple[NDArray[np.integer], NDArray[np.integer]] | None, element: _PlyElement, source: str
) -> NDArray[np.int64]:
    if corners is None:
        raise BadInputError(source, "cannot parse as PLY: face element lacks vertex_indices")
    counts, indices = corners
    if len(counts) and np.all(counts == 3):
        return np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    return fan_triangles(counts, indices)


def _binary_scalars(
    data: bytes, offset: int, element: _PlyElement, order: str, source: str
) -> tuple[NDArray[Any], int]:
    dtype = np.dtype([(prop[2], order + prop[1]) for prop in element.properties])
    available = (len(data) - offset) // dtype.itemsize if dtype.itemsize else 0
    if available < element.count:
        raise BadInputError(
            source, f"truncated: header declares {element.count} {_label(element)}, file holds {available}"
        )
    table = np.frombuffer(data, dtype=dtype, count=element.count, offset=offset)
    return table, offset + element.count * dtype.itemsize


def _binary_rows(
    data: bytes, offset: int, element: _PlyElement, order: str, source: str
) -> tuple[dict[str, NDArray[Any]], tuple[NDArray[np.integer], NDArray[np.integer]] | None, int]:
    """An element with list properties: the triangle fast path, else a walk row by row."""
    face_list = _face_list(element) if element.name == "face" else None
    fast = _triangle_rows(data, offset, element, order, face_list)
    if fast is not None:
        return fast
    import struct

    # (name, struct code of the value or of the list's count, its size, item code, item size)
    layout = [
        (p[-1], order + np.dtype(p[1]).char, np.dtype(p[1]).itemsize,
         np.dtype(p[2]).char if p[0] == "list" else "", np.dtype(p[2]).itemsize if p[0] == "list" else 0)
        for p in element.properties
    ]
    scalars: dict[str, list[Any]] = {p[-1]: [] for p in element.properties if p[0] == "scalar"}
    counts: list[int] = []
    indices: list[int] = []
    try:
        for _ in range(element.count):
            for name, code, size, item_code, item_size in layout:
                (value,) = struct.unpack_from(code, data, offset)
                offset += size
                if not item_code:
                    scalars[name].append(value)
                    continue
                if value < 0 or offset + value * item_size > len(data):
                    raise struct.error
                if name == face_list:
                    counts.append(int(value))
                    indices.extend(struct.unpack_from(f"{order}{value}{item_code}", data, offset))
                offset += value * item_size
    except struct.error:
        raise BadInputError(source, f"truncated: the {_label(element)} run past the end of the file") from None
    columns = {name: np.asarray(values) for name, values in scalars.items()}
    corners = None if face_list is None else (np.asarray(counts, np.int64), np.asarray(indices, np.int64))
    return columns, corners, offset


def _triangle_rows(
    data: bytes, offset: int, element: _PlyElement, order: str, face_list: str | None
) -> tuple[dict[str, NDArray[Any]], tuple[NDArray[np.integer], NDArray[np.integer]], int] | None:
    """A face element whose only list is its corner list and whose faces are all triangles,
    read in one numpy call; None when the element is not such."""
    lists = [p for p in element.properties if p[0] == "list"]
    if face_list is None or len(lists) != 1:
        return None
    fields: list[tuple[Any, ...]] = []
    for prop in element.properties:
        if prop[0] == "scalar":
            fields.append((prop[2], order + prop[1]))
        else:
            fields += [("__n", order + prop[1]), (prop[3], order + prop[2], (3,))]
    dtype = np.dtype(fields)
    if (len(data) - offset) // dtype.itemsize < element.count:
        return None
    table = np.frombuffer(data, dtype=dtype, count=element.count, offset=offset)
    if element.count and not np.all(table["__n"] == 3):
        return None
    columns = {name: table[name] for name in dtype.names if name not in ("__n", face_list)}
    counts = np.full(element.count, 3, np.int64)
    return columns, (counts, table[face_list].reshape(-1)), offset + element.count * dtype.itemsize


def _read_ascii_body(
    body: bytes, elements: Sequence[_PlyElement], want_faces: bool, source: str
) -> tuple[NDArray[np.float64], NDArray[np.int64] | None]:
    """The elements of an ASCII PLY body: whitespace-separated numbers, one row per line."""
    try:
        tokens = body.decode("ascii").split()
    except UnicodeDecodeError:
        raise BadInputError(source, "cannot parse as PLY: ASCII body holds non-ASCII bytes") from None
    position = 0

    def read_element(element: _PlyElement) -> tuple[dict[str, Any], Any]:
        nonlocal position
        try:
            columns, corners, position = _ascii_element(tokens, position, element)
        except (ValueError, IndexError, OverflowError):
            raise BadInputError(
                source, f"cannot parse as PLY: the {_label(element)} hold a non-number or run past the end"
            ) from None
        return columns, corners

    return _collect_elements(elements, want_faces, source, read_element)


def _ascii_element(
    tokens: Sequence[str], position: int, element: _PlyElement
) -> tuple[dict[str, NDArray[Any]], tuple[NDArray[np.integer], NDArray[np.integer]] | None, int]:
    width = len(element.properties)
    if all(prop[0] == "scalar" for prop in element.properties):
        if position + element.count * width > len(tokens):
            raise IndexError
        table = np.array(tokens[position : position + element.count * width], dtype=np.float64)
        table = table.reshape(element.count, width)
        columns = {prop[2]: table[:, k] for k, prop in enumerate(element.properties)}
        return columns, None, position + element.count * width
    face_list = _face_list(element) if element.name == "face" else None
    scalars: dict[str, list[float]] = {p[-1]: [] for p in element.properties if p[0] == "scalar"}
    counts: list[int] = []
    indices: list[str] = []
    for _ in range(element.count):
        for prop in element.properties:
            if prop[0] == "scalar":
                scalars[prop[2]].append(float(tokens[position]))
                position += 1
                continue
            n = int(tokens[position])
            if n < 0 or position + 1 + n > len(tokens):
                raise IndexError
            if prop[3] == face_list:
                counts.append(n)
                indices += tokens[position + 1 : position + 1 + n]
            position += 1 + n
    columns = {name: np.asarray(values) for name, values in scalars.items()}
    corners = None
    if face_list is not None:
        corners = (np.asarray(counts, np.int64), np.array(indices, dtype=np.int64))
    return columns, corners, position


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
    with open_input(path) as (fd, _):
        while b"end_header" not in head:
            block = os.read(fd, 1 << 16)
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
    """Read the vertices of a PLY (cloud or mesh) as an (n, 3) float64 array (numpy only)."""
    vertices, _ = _read_ply(path, want_faces=False)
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
    """Read a PLY mesh (numpy only; polygons fan-triangulated); a PLY without faces gives a face-less mesh."""
    vertices, faces = _read_ply(path, want_faces=True)
    return Mesh(vertices, np.zeros((0, 3), np.int64) if faces is None else faces)

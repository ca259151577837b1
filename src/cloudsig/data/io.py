"""Reading, writing and validating the geometry files cloudsig works on (Sections 3.2 and 3.5).

Section 3.2 lists three resources of 3D point clouds: laser scanners (which give clouds), other
scanners and 3D modelling packages (which give meshes). Section 3.5 says every object is brought
to metres. This module turns any of those files into a :class:`~cloudsig.data.mesh.Mesh` or a
:class:`PointCloud` in metres, and rejects unusable inputs with a
:class:`~cloudsig.errors.BadInputError` that names the file and the reason.

Only numpy is imported at module level. The binary PLY and PCD readers are our own, numpy-only
and vectorized, so a per-object job that reads or writes our intermediate PLY files never pays
open3d's import (about 1 s); open3d is imported lazily for the formats we do not parse ourselves
(OBJ, STL, ASCII PLY, compressed PCD).

Our PLY files store coordinates as little-endian ``float64`` ("double") so that a cloud written
by one step is read back bit for bit by the next: features computed downstream do not depend on
whether a cloud went through a file.
"""

from __future__ import annotations

import hashlib
import io
import os
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.atomic import atomic_write
from cloudsig.errors import BadInputError, ConfigError
from cloudsig.data.mesh import Mesh

__all__ = [
    "DEFAULT_EXTENSIONS",
    "UNIT_FACTORS",
    "DatasetEntry",
    "PointCloud",
    "load_geometry",
    "object_id_from_path",
    "read_ply_mesh",
    "read_ply_comments",
    "read_ply_points",
    "scan_dataset",
    "validate_mesh",
    "validate_points",
    "write_ply_mesh",
    "write_ply_points",
]

#: Length of one input unit in metres (Section 3.5: objects "are transformed into the meter scale").
UNIT_FACTORS: dict[str, float] = {"m": 1.0, "cm": 0.01, "mm": 0.001}

#: File extensions :func:`scan_dataset` looks for by default.
DEFAULT_EXTENSIONS: tuple[str, ...] = (".off", ".ply", ".obj", ".stl", ".pcd", ".xyz", ".npy")

_SPLITS = ("train", "test")


@dataclass(frozen=True)
class PointCloud:
    """An unstructured point cloud (Section 3.5): ``points`` (n, 3) float64 in metres."""

    points: NDArray[np.float64]

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", np.asarray(self.points, dtype=np.float64).reshape(-1, 3))


@dataclass(frozen=True)
class DatasetEntry:
    """One object file of a user dataset: id, class label, file, split (train/test/all)."""

    object_id: str
    class_name: str
    path: Path
    split: str


class _Unsupported(Exception):
    """A valid file variant our numpy readers skip; :func:`load_geometry` falls back to open3d."""


# --------------------------------------------------------------------------------------------
# PLY
# --------------------------------------------------------------------------------------------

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


# --------------------------------------------------------------------------------------------
# OFF, PCD, XYZ, NPY
# --------------------------------------------------------------------------------------------


def _read_bytes(path: str | os.PathLike[str]) -> bytes:
    try:
        data = Path(path).read_bytes()
    except FileNotFoundError:
        raise BadInputError(str(path), "file not found") from None
    except IsADirectoryError:
        raise BadInputError(str(path), "is a directory, not a file") from None
    except OSError as exc:
        raise BadInputError(str(path), f"cannot read: {exc.strerror}") from None
    if not data:
        raise BadInputError(str(path), "empty file")
    return data


def _text_lines(data: bytes, source: str, fmt: str) -> list[str]:
    """Decode a text format, strip ``#`` comments and blank lines."""
    if b"\x00" in data:
        raise BadInputError(source, f"cannot parse as {fmt}: binary data in a text format")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise BadInputError(source, f"cannot parse as {fmt}: not UTF-8 text") from None
    text = re.sub(r"#[^\n]*", "", text).strip()
    # One regex split (C speed) strips every line and drops blank ones.
    return re.split(r"\s*\n\s*", text) if text else []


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
    except ValueError as exc:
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


#: PCD (TYPE, SIZE) -> numpy dtype code; F is float, I signed and U unsigned integer.
_PCD_TYPES = {
    **{("F", size): f"f{size}" for size in (4, 8)},
    **{(kind, size): f"{kind.lower()}{size}" for kind in "IU" for size in (1, 2, 4, 8)},
}


def _read_pcd(path: str | os.PathLike[str]) -> NDArray[np.float64]:
    """Read x, y, z of an uncompressed (ascii or binary) PCD v0.7 file with numpy only.

    Rows with NaN coordinates are dropped: in PCD a NaN marks "no measurement" (PCL's
    ``is_dense = false`` convention, also what open3d does). ``binary_compressed`` raises
    :class:`_Unsupported` (open3d reads it).
    """
    source = str(path)
    data = _read_bytes(path)
    header: dict[str, list[str]] = {}
    pos = 0
    while pos < len(data) and len(header) < 64:
        end = data.find(b"\n", pos)
        end = len(data) if end < 0 else end
        try:
            line = data[pos:end].decode("ascii").strip()
        except UnicodeDecodeError:
            raise BadInputError(source, "cannot parse as PCD: header is not ASCII text") from None
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        words = line.split()
        header[words[0].upper()] = words[1:]
        if words[0].upper() == "DATA":
            break
    if "DATA" not in header or "FIELDS" not in header:
        raise BadInputError(source, "cannot parse as PCD: missing FIELDS or DATA header line")
    fields = header["FIELDS"]
    try:
        sizes = [int(s) for s in header.get("SIZE", ["4"] * len(fields))]
        types = header.get("TYPE", ["F"] * len(fields))
        counts = [int(c) for c in header.get("COUNT", ["1"] * len(fields))]
        n_points = (
            int(header["POINTS"][0])
            if "POINTS" in header
            else int(header["WIDTH"][0]) * int(header.get("HEIGHT", ["1"])[0])
        )
        mode = header["DATA"][0].lower()
        if not (len(sizes) == len(types) == len(counts) == len(fields)):
            raise ValueError
    except (ValueError, KeyError, IndexError):
        raise BadInputError(source, "cannot parse as PCD: inconsistent header") from None
    if not {"x", "y", "z"} <= set(fields):
        raise BadInputError(source, "cannot parse as PCD: fields lack x, y, z")
    if mode == "binary":
        try:
            dtype = np.dtype(
                [
                    (f if f != "_" else f"_pad{i}", "<" + _PCD_TYPES[(t.upper(), s)], (c,))
                    for i, (f, s, t, c) in enumerate(zip(fields, sizes, types, counts))
                ]
            )
        except KeyError:
            raise BadInputError(source, "cannot parse as PCD: unknown SIZE/TYPE") from None
        available = (len(data) - pos) // dtype.itemsize
        if available < n_points:
            raise BadInputError(
                source, f"truncated: header declares {n_points} points, file holds {available}"
            )
        table = np.frombuffer(data, dtype=dtype, count=n_points, offset=pos)
        points = np.column_stack([table[a][:, 0] for a in "xyz"]).astype(np.float64)
    elif mode == "ascii":
        columns = np.cumsum([0] + counts[:-1])
        usecols = [int(columns[fields.index(a)]) for a in "xyz"]
        lines = _text_lines(data[pos:], source, "PCD")
        if len(lines) < n_points:
            raise BadInputError(
                source, f"truncated: header declares {n_points} points, file holds {len(lines)}"
            )
        try:
            table = np.array(" ".join(lines[:n_points]).split(), dtype=np.float64)
            points = table.reshape(n_points, -1)[:, usecols]
        except ValueError:
            raise BadInputError(source, "cannot parse as PCD: bad ascii data") from None
    else:
        raise _Unsupported(f"PCD DATA {mode}")
    return points[~np.isnan(points).any(axis=1)]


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


def _load_raw(path: Path) -> Mesh | PointCloud:
    ext = path.suffix.lower()
    if ext == ".off":
        return _read_off(path)
    if ext == ".ply":
        try:
            vertices, faces = _read_ply(path, want_faces=True)
        except _Unsupported:
            mesh = _open3d_mesh(path, "PLY")
            return mesh if len(mesh.faces) else PointCloud(mesh.vertices)
        return PointCloud(vertices) if faces is None or len(faces) == 0 else Mesh(vertices, faces)
    if ext in (".obj", ".stl"):
        return _open3d_mesh(path, ext[1:].upper())
    if ext == ".pcd":
        try:
            return PointCloud(_read_pcd(path))
        except _Unsupported:
            return PointCloud(_open3d_points(path, "PCD"))
    if ext == ".xyz":
        return PointCloud(_read_xyz(path))
    if ext == ".npy":
        return PointCloud(_read_npy(path))
    raise BadInputError(
        str(path), f"unsupported file extension {ext!r}; supported: {', '.join(DEFAULT_EXTENSIONS)}"
    )


def load_geometry(
    path: str | os.PathLike[str], units: str = "m", validate: bool = True
) -> Mesh | PointCloud:
    """Load a mesh (.off .ply .obj .stl) or a cloud (.ply without faces, .pcd .xyz .npy) in metres.

    Section 3.5: objects from every resource are scaled to metres; ``units`` is the unit the file
    is written in ("m", "cm" or "mm"). With ``validate`` (default) the result is checked by
    :func:`validate_mesh` / :func:`validate_points`, so unusable inputs fail here, naming the file.
    """
    if units not in UNIT_FACTORS:
        raise ConfigError("units", f"unknown unit {units!r}; allowed: {', '.join(UNIT_FACTORS)}")
    factor = UNIT_FACTORS[units]
    geometry = _load_raw(Path(path))
    source = str(path)
    if isinstance(geometry, Mesh):
        geometry = Mesh(geometry.vertices * factor, geometry.faces)
        if validate:
            validate_mesh(geometry, source)
    else:
        geometry = PointCloud(geometry.points * factor)
        if validate:
            validate_points(geometry.points, source)
    return geometry


# --------------------------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------------------------


def _distinct_at_least(points: NDArray[np.float64], k: int) -> bool:
    """True if ``points`` holds at least ``k`` distinct rows (k small); O(k n), no sort."""
    remaining = np.ones(len(points), dtype=bool)
    for _ in range(k):
        idx = np.flatnonzero(remaining)
        if idx.size == 0:
            return False
        remaining &= np.any(points != points[idx[0]], axis=1)
    return True


def _check_coordinates(coords: NDArray[np.float64], source: str, what: str) -> None:
    if coords.ndim != 2 or coords.shape[1] != 3:
        raise BadInputError(source, f"{what} must have shape (n, 3), got {coords.shape}")
    if len(coords) == 0:
        raise BadInputError(source, f"empty: no {what}")
    finite = np.isfinite(coords).all(axis=1)
    if not finite.all():
        raise BadInputError(
            source, f"{int((~finite).sum())} {what} have NaN or infinite coordinates"
        )


def validate_mesh(mesh: Mesh, source: str) -> None:
    """Raise :class:`BadInputError` if ``mesh`` cannot be sampled into a cloud (Section 3.2).

    Checks: vertices present, finite coordinates, faces present, face indices in range, positive
    total surface area (relative to the bounding box, so that a collapsed mesh is caught too).
    """
    vertices = np.asarray(mesh.vertices, dtype=np.float64)
    faces = np.asarray(mesh.faces)
    _check_coordinates(vertices, source, "vertices")
    if len(faces) == 0:
        raise BadInputError(source, "mesh has no faces")
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise BadInputError(
            source,
            f"face indices out of range: [{int(faces.min())}, {int(faces.max())}] "
            f"for {len(vertices)} vertices",
        )
    area = mesh.area()
    diagonal = float(np.linalg.norm(vertices.max(axis=0) - vertices.min(axis=0)))
    if not np.isfinite(area) or area <= 1e-12 * diagonal**2:
        raise BadInputError(source, "zero total surface area (all faces degenerate)")


#: Points within this fraction of the cloud's extent from one line count as collinear (the
#: same tolerance as the dihedral's collinearity test in :mod:`cloudsig.features.distributions`).
_COLLINEAR_TOLERANCE = 1e-10


def _collinear(points: NDArray[np.float64], chunk: int = 1 << 20) -> bool:
    """True if every point lies on the line through ``points[0]`` and the point farthest from it.

    Chunked, so a multi-million-point cloud needs no full-size temporary arrays.
    """
    a = points[0]
    far, far_d2 = a, 0.0
    for start in range(0, len(points), chunk):
        r = points[start : start + chunk] - a
        d2 = np.einsum("ij,ij->i", r, r)
        i = int(np.argmax(d2))
        if d2[i] > far_d2:
            far, far_d2 = points[start + i], float(d2[i])
    length = float(np.sqrt(far_d2))
    if length == 0.0:
        return True
    u = (far - a) / length
    limit = (_COLLINEAR_TOLERANCE * length) ** 2
    for start in range(0, len(points), chunk):
        r = points[start : start + chunk] - a
        perp = r - np.outer(r @ u, u)
        if np.einsum("ij,ij->i", perp, perp).max() > limit:
            return False
    return True


def validate_points(points: NDArray[np.floating], source: str) -> None:
    """Raise :class:`BadInputError` if ``points`` is not a usable cloud.

    Checks: shape (n, 3), not empty, finite coordinates, at least 4 distinct points (the fewest
    that span a volume; the V1/V2 descriptors of Chapter 4 need tetrahedra), not all on one
    line (the torsion descriptors T1/T2 of 4.3.5 are undefined for every tuple of a collinear
    cloud). Coplanar clouds are valid: their volumes are all zero, a defined result.
    """
    pts = np.asarray(points, dtype=np.float64)
    _check_coordinates(pts, source, "points")
    if not _distinct_at_least(pts, 4):
        raise BadInputError(source, "fewer than 4 distinct points")
    if _collinear(pts):
        raise BadInputError(source, "all points are collinear (torsion descriptors T1, T2 undefined)")


# --------------------------------------------------------------------------------------------
# Datasets
# --------------------------------------------------------------------------------------------


def _safe_part(part: str) -> str:
    """Map one path component to ``[A-Za-z0-9_]``; non-ASCII/undecodable names get a hash suffix."""
    raw = os.fsencode(part)
    text = raw.decode("utf-8", errors="replace")
    safe = re.sub(r"[^A-Za-z0-9_]", "_", text) or "_"
    if not raw.isascii():
        safe += "_" + hashlib.blake2b(raw, digest_size=4).hexdigest()
    return safe


def object_id_from_path(relative_path: str | os.PathLike[str]) -> str:
    """Stable, filename-safe object id from a path relative to the dataset root.

    The extension and a ``train``/``test`` folder level below the first (class) folder are
    dropped, the remaining components joined by ``__``:
    ``"chair/train/chair_0001.off" -> "chair__chair_0001"``. Characters outside
    ``[A-Za-z0-9_]`` become ``_``; a component with non-ASCII or undecodable bytes (works on
    ``os.fsencode``, so surrogate-escaped names are fine) gets an 8-hex blake2b suffix of its raw
    bytes, so two names differing only in such characters keep distinct ids.
    """
    text = os.fsdecode(relative_path).replace("\\", "/")
    parts = [p for p in text.split("/") if p not in ("", ".")]
    if not parts:
        raise ValueError(f"empty relative path {relative_path!r}")
    stem = parts[-1]
    dot = stem.rfind(".")
    if dot > 0:
        stem = stem[:dot]
    # The first folder is the class, even if it is called "test"; a split level below it is dropped.
    folders = parts[:1] + [p for p in parts[1:-1] if p.lower() not in _SPLITS]
    if len(parts) == 1:
        folders = []
    return "__".join(_safe_part(p) for p in [*folders, stem])


def _visible(entries: Iterable[os.DirEntry[str]]) -> list[os.DirEntry[str]]:
    return sorted(
        (e for e in entries if not e.name.startswith(".")), key=lambda e: os.fsencode(e.name)
    )


def scan_dataset(
    root: str | os.PathLike[str], extensions: Sequence[str] = DEFAULT_EXTENSIONS
) -> list[DatasetEntry]:
    """List the objects of a user dataset laid out as ``<root>/<class>/[train|test/]<name>.<ext>``.

    The class label is the first folder; files in a ``train`` or ``test`` subfolder get that split,
    files directly in the class folder get ``"all"``. Other subfolders and hidden files are ignored;
    extensions match case-insensitively. Entries are sorted by their path bytes, so the order is
    the same on every machine and locale. Raises :class:`ConfigError` (key ``dataset.root``) if the
    root is missing, holds no matching file, or two files map to the same object id.
    """
    base = Path(root)
    if not base.is_dir():
        raise ConfigError("dataset.root", f"folder {str(base)!r} does not exist")
    wanted = {e.lower() if e.startswith(".") else "." + e.lower() for e in extensions}
    found: list[tuple[bytes, DatasetEntry]] = []

    def add(entry: os.DirEntry[str], class_name: str, split: str, relative: str) -> None:
        if entry.is_file() and os.path.splitext(entry.name)[1].lower() in wanted:
            found.append(
                (
                    os.fsencode(relative),
                    DatasetEntry(
                        object_id_from_path(relative), class_name, Path(entry.path), split
                    ),
                )
            )

    with os.scandir(base) as classes:
        for class_dir in _visible(classes):
            if not class_dir.is_dir():
                continue
            with os.scandir(class_dir.path) as items:
                for item in _visible(items):
                    if item.is_dir() and item.name.lower() in _SPLITS:
                        with os.scandir(item.path) as files:
                            for f in _visible(files):
                                add(
                                    f,
                                    class_dir.name,
                                    item.name.lower(),
                                    f"{class_dir.name}/{item.name}/{f.name}",
                                )
                    else:
                        add(item, class_dir.name, "all", f"{class_dir.name}/{item.name}")
    if not found:
        raise ConfigError(
            "dataset.root", f"no files with extensions {sorted(wanted)} under {str(base)!r}"
        )
    found.sort(key=lambda pair: pair[0])
    entries = [entry for _, entry in found]
    seen: dict[str, Path] = {}
    for entry in entries:
        if entry.object_id in seen:
            raise ConfigError(
                "dataset.root",
                f"files {str(seen[entry.object_id])!r} and {str(entry.path)!r} map to the same "
                f"object id "
                f"{entry.object_id!r}; rename one",
            )
        seen[entry.object_id] = entry.path
    return entries

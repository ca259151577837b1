"""The dispatch by file extension: :func:`load_geometry` (Section 3.5: every object in metres)."""

from __future__ import annotations

import os
from pathlib import Path

from cloudsig.data.io.common import DEFAULT_EXTENSIONS, UNIT_FACTORS, PointCloud, check_regular_file, file_too_large
from cloudsig.data.io.npy import _read_npy
from cloudsig.data.io.obj import _read_obj
from cloudsig.data.io.off import _read_off
from cloudsig.data.io.pcd import _read_pcd
from cloudsig.data.io.ply import _read_ply
from cloudsig.data.io.stl import _read_stl
from cloudsig.data.io.validate import validate_mesh, validate_points
from cloudsig.data.io.xyz import _read_xyz
from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError, ConfigError


def _load_raw(path: Path) -> Mesh | PointCloud:
    """The geometry of one file, by extension. Every reader is our own (numpy and Python only), so
    a file it rejects is rejected: no native reader gets a second try at it."""
    ext = path.suffix.lower()
    if ext == ".off":
        return _read_off(path)
    if ext == ".ply":
        vertices, faces = _read_ply(path, want_faces=True)
        return PointCloud(vertices) if faces is None or len(faces) == 0 else Mesh(vertices, faces)
    if ext == ".obj":
        return _read_obj(path)
    if ext == ".stl":
        return _read_stl(path)
    if ext == ".pcd":
        return PointCloud(_read_pcd(path))
    if ext == ".xyz":
        return PointCloud(_read_xyz(path))
    if ext == ".npy":
        return PointCloud(_read_npy(path))
    raise BadInputError(
        str(path), f"unsupported file extension {ext!r}; supported: {', '.join(DEFAULT_EXTENSIONS)}"
    )


#: The largest input file :func:`load_geometry` reads by default (config ``dataset.max_file_mb``):
#: a reader holds the file in memory, and a text format several times over.
DEFAULT_MAX_FILE_BYTES = 256 * 2**20


def _check_size(path: Path, max_bytes: int) -> None:
    """Refuse, before reading, a file that is missing, not a regular file or too large."""
    size = check_regular_file(path).st_size
    if size > max_bytes:
        raise file_too_large(str(path), size, max_bytes)


def load_geometry(
    path: str | os.PathLike[str], units: str = "m", validate: bool = True,
    max_bytes: int = DEFAULT_MAX_FILE_BYTES,
) -> Mesh | PointCloud:
    """Load a mesh (.off .ply .obj .stl) or a cloud (.ply without faces, .pcd .xyz .npy) in metres.

    Section 3.5: objects from every resource are scaled to metres; ``units`` is the unit the file
    is written in ("m", "cm" or "mm"). With ``validate`` (default) the result is checked by
    :func:`validate_mesh` / :func:`validate_points`, so unusable inputs fail here, naming the file.
    A file larger than ``max_bytes`` is refused before it is read.
    """
    if units not in UNIT_FACTORS:
        raise ConfigError("units", f"unknown unit {units!r}; allowed: {', '.join(UNIT_FACTORS)}")
    factor = UNIT_FACTORS[units]
    _check_size(Path(path), max_bytes)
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

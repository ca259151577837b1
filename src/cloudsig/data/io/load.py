"""The dispatch by file extension: :func:`load_geometry` (Section 3.5: every object in metres)."""

from __future__ import annotations

import os
from pathlib import Path

from cloudsig.data.io.common import DEFAULT_EXTENSIONS, UNIT_FACTORS, PointCloud, _Unsupported
from cloudsig.data.io.native import _open3d_mesh, _open3d_points
from cloudsig.data.io.npy import _read_npy
from cloudsig.data.io.off import _read_off
from cloudsig.data.io.pcd import _read_pcd
from cloudsig.data.io.ply import _read_ply
from cloudsig.data.io.validate import validate_mesh, validate_points
from cloudsig.data.io.xyz import _read_xyz
from cloudsig.data.mesh import Mesh
from cloudsig.errors import BadInputError, ConfigError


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

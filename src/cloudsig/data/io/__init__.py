"""Reading, writing and validating the geometry files cloudsig works on (Sections 3.2 and 3.5).

Section 3.2 lists three resources of 3D point clouds: laser scanners (which give clouds), other
scanners and 3D modelling packages (which give meshes). Section 3.5 says every object is brought
to metres. This package turns any of those files into a :class:`~cloudsig.data.mesh.Mesh` or a
:class:`PointCloud` in metres, and rejects unusable inputs with a
:class:`~cloudsig.errors.BadInputError` that names the file and the reason.

Only numpy is imported. Every reader is our own, pure Python and numpy and vectorized where the
format allows: a corrupt or hostile file ends in a one-line error, never in a crash of the
process (a native reader could take a whole batch of objects down with it), and a per-object
job never pays open3d's import (about 1 s).

Our PLY files store coordinates as little-endian ``float64`` ("double") so that a cloud written
by one step is read back bit for bit by the next: features computed downstream do not depend on
whether a cloud went through a file.

One module a format, plus what they share:

- :mod:`~cloudsig.data.io.common`: :class:`PointCloud`, unit factors, extensions, byte/text helpers;
- :mod:`~cloudsig.data.io.ply`: PLY reader (ASCII and binary) and writer, header comments, provenance;
- :mod:`~cloudsig.data.io.off`, :mod:`~cloudsig.data.io.obj`, :mod:`~cloudsig.data.io.stl`,
  :mod:`~cloudsig.data.io.pcd` (with :mod:`~cloudsig.data.io.lzf` for ``binary_compressed``),
  :mod:`~cloudsig.data.io.xyz`, :mod:`~cloudsig.data.io.npy`: the other readers;
- :mod:`~cloudsig.data.io.polygons`: fan triangulation of polygon faces;
- :mod:`~cloudsig.data.io.load`: :func:`load_geometry`, the dispatch by extension;
- :mod:`~cloudsig.data.io.validate`: :func:`validate_mesh`, :func:`validate_points`;
- :mod:`~cloudsig.data.io.folders`: :func:`scan_dataset`, :func:`object_id_from_path`.
"""

from __future__ import annotations

from cloudsig.data.io.common import DEFAULT_EXTENSIONS, UNIT_FACTORS, PointCloud
from cloudsig.data.io.folders import DatasetEntry, object_id_from_path, scan_dataset
from cloudsig.data.io.load import load_geometry
from cloudsig.data.io.ply import (  # noqa: F401 (three public names outside __all__, see below)
    PROVENANCE_PREFIX,
    provenance_comment,
    read_ply_comments,
    read_ply_mesh,
    read_ply_points,
    read_ply_provenance,
    write_ply_mesh,
    write_ply_points,
)
from cloudsig.data.io.validate import validate_mesh, validate_points

__all__ = [
    "DEFAULT_EXTENSIONS",
    "UNIT_FACTORS",
    "DatasetEntry",
    "PointCloud",
    "load_geometry",
    "object_id_from_path",
    "read_ply_comments",
    "read_ply_mesh",
    "read_ply_points",
    "scan_dataset",
    "validate_mesh",
    "validate_points",
    "write_ply_mesh",
    "write_ply_points",
]

# As before the split, PROVENANCE_PREFIX, provenance_comment and read_ply_provenance are
# importable from here but not listed in ``__all__``.

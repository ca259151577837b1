"""Raw model → point cloud (Sections 3.2-3.4): surface sampling, or the scanner simulation
with pose registration, or pass-through for inputs that already are clouds."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: Offset of the cloud stage's random stream from the descriptors' streams (see cloudsig.features.extraction.descriptor_seed).
CLOUD_STREAM = 1000


def make_cloud(
    row: Mapping[str, Any], cloud: Mapping[str, Any], units: str = "m", max_bytes: int | None = None
) -> NDArray[np.float64]:
    """The point cloud (metres) of one manifest row.

    ``row`` holds ``path``, ``source`` (cad, scan, mesh or cloud) and ``seed``; ``cloud`` is the
    ``cloud`` section of the configuration; ``max_bytes`` the input-size limit
    (:func:`cloudsig.data.io.load_geometry`'s default if None). The points are snapped to the
    grid of ``cloud["grid_bits"]`` (:func:`cloudsig.precision.snap_to_grid`; none when unset),
    so that the last bits of the sampling's arithmetic do not depend on the machine.
    """
    from cloudsig.data.io import PointCloud, load_geometry, validate_points
    from cloudsig.data.sampling import resample_points, sample_surface

    rng = np.random.default_rng([int(row["seed"]), CLOUD_STREAM])
    path = str(row["path"])
    limit = {} if max_bytes is None else {"max_bytes": int(max_bytes)}
    geometry = load_geometry(path, units if row["source"] in ("mesh", "cloud") else "m", **limit)
    n_points = int(cloud["n_points"])
    if isinstance(geometry, PointCloud):
        points = geometry.points
        if cloud.get("resample_point_clouds", False):
            points = resample_points(points, n_points, rng)
    elif row["source"] == "scan":
        from cloudsig.data.scan import scan_object

        points = scan_object(geometry, rng, n_points, **dict(cloud.get("scan", {})))
    else:
        points = sample_surface(geometry, n_points, rng, method=str(cloud["method"]))
    validate_points(points, path)
    from cloudsig.precision import snap_to_grid

    return snap_to_grid(points, cloud.get("grid_bits"))

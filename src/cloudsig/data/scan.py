"""A simulated handheld laser scan: poses, views and their registration (Sections 3.3, 3.4, 3.6).

Section 3.4: a Google Tango device measures depth points in its momentary *local* frame (z is
the line of gaze) and reports its pose in a fixed *global* frame as a position ``P = (px, py, pz)``
and a unit quaternion ``Q = (qx, qy, qz, w)``; each point is mapped to the global frame by a
rotation and a translation. Section 3.3: the object is scanned in a 360 degree horizontal ring
and in vertical passes over the top and bottom, and the views are pose-registered into one
cloud. Section 3.6: the estimated pose drifts ("a non-deterministic drag"), so the recorded
poses are slightly wrong and the views must be matched (we use ICP).

:func:`simulate_scan` produces such views from a mesh, :func:`register_views` stitches them.
open3d (hidden-point removal, ICP) and scipy are imported only inside the functions that need
them. Every random step draws from an explicit :class:`numpy.random.Generator`; the open3d
steps used (hidden-point removal, voxel down-sampling, point-to-point ICP) are deterministic.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cloudsig.data.mesh import Mesh
from cloudsig.data.sampling import resample_points, sample_surface
from cloudsig.precision import round_to_grid
from cloudsig.rotations import matrix_quaternion, quaternion_matrix, rotation_vector_matrix

__all__ = [
    "ICP_METHODS",
    "ScanView",
    "global_to_local",
    "local_to_global",
    "look_at_rotation",
    "quaternion_to_rotation",
    "register_views",
    "rotation_to_quaternion",
    "scan_object",
    "scan_poses",
    "simulate_scan",
]


@dataclass(frozen=True)
class ScanView:
    """One momentary scan (Section 3.4): points in the device frame and the device's recorded pose.

    ``points_local`` (k, 3) metres, z along the line of gaze; ``position`` P (3,) and
    ``quaternion`` Q = (qx, qy, qz, w) as the device reports them, drift included (Section 3.6).
    """

    points_local: NDArray[np.float64]
    position: NDArray[np.float64]
    quaternion: NDArray[np.float64]


# --------------------------------------------------------------------------------------------
# Poses
# --------------------------------------------------------------------------------------------


def quaternion_to_rotation(q: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix (3, 3) of the quaternion ``q = (qx, qy, qz, w)`` (Tango order, Section 3.4).

    ``q`` is normalized first; Hamilton convention, so ``R @ p`` rotates a column vector ``p``
    and ``q`` and ``-q`` give the same matrix (:func:`cloudsig.rotations.quaternion_matrix`).
    This is the transpose of the 3x3 block printed in Section 3.4, which is written for row
    vectors (see docs/deviations.d/scan.md).
    """
    return quaternion_matrix(q)


def rotation_to_quaternion(rotation: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternion ``(qx, qy, qz, w)``, ``w >= 0``, of a rotation matrix
    (:func:`cloudsig.rotations.matrix_quaternion`)."""
    return matrix_quaternion(rotation)


def local_to_global(
    points_local: ArrayLike, position: ArrayLike, quaternion: ArrayLike
) -> NDArray[np.float64]:
    """Device-frame points to the global frame: ``p_g = R(Q) p + P`` (Section 3.4, corrected)."""
    pts = np.asarray(points_local, dtype=np.float64).reshape(-1, 3)
    return rigid_transform(pts, quaternion_to_rotation(quaternion), np.asarray(position, dtype=np.float64).reshape(3))


def global_to_local(
    points_global: ArrayLike, position: ArrayLike, quaternion: ArrayLike
) -> NDArray[np.float64]:
    """Inverse of :func:`local_to_global`: ``p = R(Q)^T (p_g - P)``."""
    pts = np.asarray(points_global, dtype=np.float64).reshape(-1, 3)
    return rigid_transform(pts - np.asarray(position, dtype=np.float64).reshape(3), quaternion_to_rotation(quaternion).T)


def look_at_rotation(
    eye: ArrayLike, target: ArrayLike, up: ArrayLike = (0.0, 0.0, 1.0)
) -> NDArray[np.float64]:
    """Device orientation (columns: device x, y, z axes) with z gazing from ``eye`` at ``target``.

    Section 3.4: the local z-axis is the line of gaze. Device x is horizontal (perpendicular to
    ``up`` and the gaze); when gazing along ``up`` the global x-axis is used instead.
    """
    gaze = np.asarray(target, dtype=np.float64) - np.asarray(eye, dtype=np.float64)
    z_axis = gaze / _length(gaze)
    up_vec = np.asarray(up, dtype=np.float64)
    x_axis = np.cross(up_vec, z_axis)
    if _length(x_axis) < 1e-9:
        x_axis = np.cross(np.array([1.0, 0.0, 0.0]), z_axis)
        if _length(x_axis) < 1e-9:
            x_axis = np.cross(np.array([0.0, 1.0, 0.0]), z_axis)
    x_axis /= _length(x_axis)
    y_axis = np.cross(z_axis, x_axis)
    return np.column_stack([x_axis, y_axis, z_axis])


def scan_poses(
    center: ArrayLike, radius: float, n_horizontal: int = 8, n_vertical: int = 4
) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
    """True device poses ``(P, R)`` of the scanning procedure of Section 3.3, gazing at ``center``.

    First a 360 degree horizontal ring of ``n_horizontal`` views at the object's height (global
    z is up), then a 360 degree vertical ring of ``n_vertical`` views in a vertical plane at
    elevations ``360 (k + 1/2) / n_vertical`` degrees, which passes over the top and under the
    bottom of the object (for 4 views: +-45 degrees, front and back) without repeating a
    horizontal view. The vertical plane is turned by half a horizontal step from the first view.
    """
    c = np.asarray(center, dtype=np.float64).reshape(3)
    poses = []
    azimuths = 2.0 * np.pi * np.arange(n_horizontal) / max(n_horizontal, 1)
    for a in azimuths:
        eye = c + radius * np.array([np.cos(a), np.sin(a), 0.0])
        poses.append((eye, look_at_rotation(eye, c)))
    plane = np.pi / max(n_horizontal, 1)
    for k in range(n_vertical):
        e = 2.0 * np.pi * (k + 0.5) / n_vertical
        eye = c + radius * np.array(
            [np.cos(e) * np.cos(plane), np.cos(e) * np.sin(plane), np.sin(e)]
        )
        poses.append((eye, look_at_rotation(eye, c)))
    return poses


def _small_rotation(rng: np.random.Generator, sigma_rad: float) -> NDArray[np.float64]:
    """Rotation about a uniformly random axis by an angle drawn from N(0, sigma)."""
    axis = rng.normal(size=3)
    angle = rng.normal(0.0, sigma_rad)
    return rotation_vector_matrix(angle * axis / _length(axis))


# --------------------------------------------------------------------------------------------
# Simulation and registration
# --------------------------------------------------------------------------------------------


def simulate_scan(
    mesh: Mesh,
    rng: np.random.Generator,
    n_points: int = 10000,
    n_horizontal: int = 8,
    n_vertical: int = 4,
    distance_factor: float = 3.0,
    depth_noise: float = 0.002,
    pose_drift_deg: float = 1.0,
    pose_drift_m: float = 0.005,
    visibility_oversampling: float = 2.0,
    hpr_radius_factor: float = 100.0,
) -> list[ScanView]:
    """Simulate a handheld scan of ``mesh`` (Sections 3.3, 3.4, 3.6) as a list of views.

    The device circles the object at ``distance_factor`` times its bounding radius (half the box
    diagonal ``D/2``), along the poses of :func:`scan_poses`. Per view, ``visibility_oversampling
    * n_points / n_views`` points are sampled uniformly on the surface and those visible from the
    device are kept by hidden-point removal (Katz et al. 2007, open3d; spherical-flip radius
    ``hpr_radius_factor`` times the farthest point distance), so the views together hold about
    ``n_points`` points. The visible points are expressed in the device frame (z = gaze) and get
    Gaussian depth noise along z with standard deviation ``depth_noise * D``.

    The recorded pose is the true one perturbed (Section 3.6): a rotation about a random axis by
    an angle ~ N(0, ``pose_drift_deg``) and a translation ~ N(0, ``pose_drift_m * D``) per axis,
    independently per view. The first view is exact: its pose defines the global frame (Tango's
    frame is the device's start-of-service pose).
    """
    import open3d as o3d

    if n_horizontal + n_vertical < 1:
        raise ValueError("a scan needs at least one view")
    lo, hi = mesh.vertices.min(axis=0), mesh.vertices.max(axis=0)
    center = (lo + hi) / 2.0
    diagonal = _length(hi - lo)
    poses = scan_poses(center, distance_factor * diagonal / 2.0, n_horizontal, n_vertical)
    per_view = max(4, int(np.ceil(visibility_oversampling * n_points / len(poses))))
    views: list[ScanView] = []
    for k, (eye, rotation) in enumerate(poses):
        surface = sample_surface(mesh, per_view, rng)
        cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(surface))
        reach = float(np.linalg.norm(surface - eye, axis=1).max())
        _, visible = cloud.hidden_point_removal(eye, hpr_radius_factor * reach)
        local = rigid_transform(surface[np.asarray(visible, dtype=np.int64)] - eye, rotation.T)
        local[:, 2] += rng.normal(0.0, depth_noise * diagonal, size=len(local))
        if k == 0:
            recorded_rotation, recorded_eye = rotation, eye
        else:
            recorded_rotation = rigid_transform(rotation.T, _small_rotation(rng, np.deg2rad(pose_drift_deg))).T
            recorded_eye = eye + rng.normal(0.0, pose_drift_m * diagonal, size=3)
        views.append(ScanView(local, recorded_eye, rotation_to_quaternion(recorded_rotation)))
    return views


ICP_METHODS = ("point_to_plane", "point_to_point")
#: Neighbours used to estimate the model's normals for point-to-plane ICP.
_NORMAL_NEIGHBOURS = 20
#: Scale of the Cauchy weights of point-to-plane ICP, as a fraction of the correspondence distance.
_CAUCHY_FRACTION = 1.0 / 3.0


def _voxel_downsample(points: NDArray[np.float64], voxel: float) -> NDArray[np.float64]:
    """Centroid of the points in each occupied cube of side ``voxel`` (deterministic)."""
    if voxel <= 0 or len(points) == 0:
        return points
    keys = np.floor((points - points.min(axis=0)) / voxel).astype(np.int64)
    _, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    sums = np.column_stack(
        [np.bincount(inverse, weights=points[:, k], minlength=len(counts)) for k in range(3)]
    )
    return sums / counts[:, None]


def _estimate_normals(points: NDArray[np.float64], tree: Any) -> NDArray[np.float64]:
    """Unoriented unit normals: the least-variance axis of each point's nearest neighbours (PCA)."""
    k = min(_NORMAL_NEIGHBOURS, len(points))
    _, idx = tree.query(points, k=k)
    neighbours = points[idx.reshape(len(points), k)]
    centred = neighbours - neighbours.mean(axis=1, keepdims=True)
    covariance = np.einsum("nki,nkj->nij", centred, centred)
    _, vectors = np.linalg.eigh(covariance)
    return vectors[:, :, 0]


#: Default bits of the grid the registered pose is rounded to after every ICP step
#: (``register_views(pose_grid_bits=...)``, the workflow's ``cloud.scan.pose_grid_bits``):
#: rotation entries to ``2**-bits`` (about 1e-6 rad for 20), translations to that fraction of
#: the model's RMS radius (a third of a micrometre for a 30 cm object, against 2 mm of depth
#: noise). The grid must be coarse against the last-bit noise of an ICP step (about 1e-15,
#: amplified by the normal equations) so that no entry lies near a rounding boundary: with 32
#: bits four of the 90 embedded scans still registered differently under other kernels.
POSE_GRID_BITS = 20


def _length(vector: ArrayLike) -> float:
    """Euclidean length of a 3-vector in plain arithmetic (``numpy.linalg.norm`` goes through
    BLAS, whose last bits depend on the kernel)."""
    x, y, z = (float(c) for c in np.asarray(vector, dtype=np.float64).reshape(3))
    return math.sqrt((x * x + y * y) + z * z)


def rigid_transform(
    points: NDArray[np.float64], rotation: NDArray[np.float64], translation: ArrayLike = (0.0, 0.0, 0.0)
) -> NDArray[np.float64]:
    """``points @ rotation.T + translation`` for (n, 3) points, in elementwise arithmetic with a
    fixed order of the sums, so every processor gives the same bits (a BLAS product's last
    bits depend on the kernel, and a scan's points feed the registration's decisions)."""
    p = np.asarray(points, dtype=np.float64)
    r = np.asarray(rotation, dtype=np.float64)
    t = np.asarray(translation, dtype=np.float64).reshape(3)
    return ((p[:, 0:1] * r[:, 0] + p[:, 1:2] * r[:, 1]) + p[:, 2:3] * r[:, 2]) + t


def _on_pose_grid(values: NDArray[np.float64], scale: float, bits: int | None) -> NDArray[np.float64]:
    """``values`` rounded to the pose grid (a power of two times ``2**-bits``, so the rounding
    is exact arithmetic; ``bits=None`` leaves them as they are). The step that an ICP iteration computes differs in its last
    bits from one processor's kernels to another's; rounded, the pose that the next iteration
    starts from is the same everywhere, and so are its correspondences and its result
    (docs/deviations.md, "The same numbers on every machine")."""
    return values if bits is None else round_to_grid(values, scale, int(bits))


def _icp_point_to_plane(
    source: NDArray[np.float64],
    target: NDArray[np.float64],
    normals: NDArray[np.float64],
    tree: Any,
    max_distance: float,
    iterations: int,
    transform: NDArray[np.float64],
    pose_grid_bits: int | None = POSE_GRID_BITS,
) -> NDArray[np.float64]:
    """Point-to-plane ICP (Chen and Medioni 1992), linearized; numpy only, bitwise reproducible.

    Each step pairs every source point with its nearest target point within ``max_distance`` and
    solves the weighted normal equations of ``sum w ((R p + t - q) . n)^2`` for a small rotation
    (about the target's centroid, scaled by its RMS radius so rotation and translation are
    commensurate) and a translation. Cauchy weights ``w = 1 / (1 + (r / s)^2)``,
    ``s = max_distance / 3``, damp pairs from the part of the view the target does not cover.
    Directions the surface does not constrain (sliding along a plane, turning about an axis of
    revolution) have near-zero singular values; the pseudo-inverse drops them (``rcond = 1e-4``).
    Stops after ``iterations`` steps, when the step is negligible, or when the correspondences
    repeat those of one or two steps before (converged, or a 2-cycle between two pairings).
    Sums use ``einsum`` (fixed order), unlike open3d's threaded reductions, whose last bits vary
    from run to run.
    """
    centre = target.mean(axis=0)
    scale = float(np.sqrt(np.mean(np.sum((target - centre) ** 2, axis=1)))) or 1.0
    rotation, translation = transform[:3, :3].copy(), transform[:3, 3].copy()
    previous: list[NDArray[np.int64]] = []
    for _ in range(iterations):
        moved = rigid_transform(source, rotation, translation)
        distance, idx = tree.query(moved, distance_upper_bound=max_distance)
        ok = np.isfinite(distance)
        if ok.sum() < 6:
            break
        pairs = np.where(ok, idx, -1)
        if any(np.array_equal(pairs, old) for old in previous):
            break  # same correspondences as one or two steps ago: converged or cycling
        previous = [pairs, *previous[:1]]
        p, q, n = moved[ok], target[idx[ok]], normals[idx[ok]]
        a = np.hstack([np.cross((p - centre) / scale, n), n])
        b = np.einsum("ij,ij->i", q - p, n)
        w = 1.0 / (1.0 + (b / (_CAUCHY_FRACTION * max_distance)) ** 2)
        ata = np.einsum("ki,k,kj->ij", a, w, a)
        atb = np.einsum("ki,k,k->i", a, w, b)
        step = np.linalg.lstsq(ata, atb, rcond=1e-4)[0]
        delta = rotation_vector_matrix(step[:3] / scale)
        # p' = centre + delta (p - centre) + t, composed onto the current transform.
        rotation = _on_pose_grid(delta @ rotation, 1.0, pose_grid_bits)
        translation = _on_pose_grid(delta @ (translation - centre) + centre + step[3:], scale, pose_grid_bits)
        if np.linalg.norm(step) < 1e-6 * max_distance:
            break
    result = np.eye(4)
    result[:3, :3], result[:3, 3] = rotation, translation
    return result


def register_views(
    views: list[ScanView],
    voxel_size: float | None = None,
    icp_max_distance: float | None = None,
    icp_iterations: int = 50,
    icp_method: str = "point_to_plane",
    n_points: int | None = None,
    rng: np.random.Generator | None = None,
    pose_grid_bits: int | None = POSE_GRID_BITS,
) -> NDArray[np.float64]:
    """Pose registration of Section 3.3: merge views into one global cloud (metres, (n, 3)).

    Each view is taken to the global frame with its recorded pose (Section 3.4), then refined by
    ICP against the model merged so far, in scan order: the horizontal ring builds the side
    cloud and the vertical passes are registered onto it. The model is the union of the views
    registered so far, each voxel-down-sampled on its own at ``voxel_size`` (default: 1/100 of
    the bounding-box diagonal ``D`` of all views), with normals estimated once per view from that
    view alone. ICP aligns the down-sampled view coarse to fine: ``icp_iterations`` steps with
    correspondences up to ``icp_max_distance`` (default ``0.05 D``, about twice the default drift
    of :func:`simulate_scan`), then as many up to a third of it. The full-resolution view is
    moved by the found transform and appended to the result.

    ``icp_method``: "point_to_plane" (default; our numpy implementation, normals by PCA of 20
    neighbours) lets the not yet modelled part of a view slide along the surface, where
    point-to-point ICP drags the view sideways on partial overlaps; "point_to_point" uses open3d's
    ``registration_icp``. Both are bitwise reproducible (open3d's point-to-plane is not: its
    threaded sums vary in the last bit). With ``n_points`` the merged cloud is brought to that size
    by :func:`resample_points` with ``rng``. After every ICP step the pose is rounded to a grid
    of ``2**-pose_grid_bits`` (:data:`POSE_GRID_BITS`; ``None``: not rounded), so the
    registration reaches the same pose on every processor.
    """
    from scipy.spatial import cKDTree

    if not views:
        raise ValueError("no views to register")
    if icp_method not in ICP_METHODS:
        raise ValueError(f"unknown icp_method {icp_method!r}; allowed: {', '.join(ICP_METHODS)}")
    clouds = [local_to_global(v.points_local, v.position, v.quaternion) for v in views]
    everything = np.concatenate(clouds)
    diagonal = _length(everything.max(axis=0) - everything.min(axis=0))
    voxel = voxel_size if voxel_size is not None else diagonal / 100.0
    max_distance = icp_max_distance if icp_max_distance is not None else 0.05 * diagonal
    schedule = (max_distance, max_distance / 3.0)

    plane = icp_method == "point_to_plane"

    def patch(
        points: NDArray[np.float64],
    ) -> tuple[NDArray[np.float64], NDArray[np.float64] | None]:
        """A view's down-sampled points and (point-to-plane) their normals, from that view alone."""
        small = _voxel_downsample(points, voxel)
        if not plane or len(small) < 3:
            return small, np.zeros_like(small) if plane else None
        return small, _estimate_normals(small, cKDTree(small))

    merged = [clouds[0]]
    first_points, first_normals = patch(clouds[0])
    model_points, model_normals = [first_points], [first_normals]
    for cloud in clouds[1:]:
        source = _voxel_downsample(cloud, voxel)
        target = np.concatenate(model_points)
        transform = np.eye(4)
        if len(target) >= 3 and len(source) >= 3:
            if plane:
                tree = cKDTree(target)
                normals = np.concatenate(model_normals)  # type: ignore[arg-type]
                for distance in schedule:
                    transform = _icp_point_to_plane(
                        source, target, normals, tree, distance, icp_iterations, transform, pose_grid_bits
                    )
            else:
                import open3d as o3d

                reg = o3d.pipelines.registration
                pcd_source = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(source))
                pcd_target = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(target))
                criteria = reg.ICPConvergenceCriteria(max_iteration=icp_iterations)
                estimation = reg.TransformationEstimationPointToPoint()
                for distance in schedule:
                    result = reg.registration_icp(
                        pcd_source, pcd_target, distance, transform, estimation, criteria
                    )
                    transform = np.asarray(result.transformation).copy()
                    transform[:3, :3] = _on_pose_grid(transform[:3, :3], 1.0, pose_grid_bits)
                    transform[:3, 3] = _on_pose_grid(transform[:3, 3], diagonal, pose_grid_bits)
        moved = rigid_transform(cloud, transform[:3, :3], transform[:3, 3])
        merged.append(moved)
        view_points, view_normals = patch(moved)
        model_points.append(view_points)
        model_normals.append(view_normals)
    points = np.concatenate(merged)
    if n_points is not None:
        if rng is None:
            raise ValueError("register_views needs rng to resample to n_points")
        points = resample_points(points, n_points, rng)
    return points


_SIMULATE_KEYS = frozenset(inspect.signature(simulate_scan).parameters) - {
    "mesh",
    "rng",
    "n_points",
}
_REGISTER_KEYS = frozenset(inspect.signature(register_views).parameters) - {
    "views",
    "n_points",
    "rng",
}


def scan_object(
    mesh: Mesh, rng: np.random.Generator, n_points: int, **params: Any
) -> NDArray[np.float64]:
    """Scan ``mesh`` like a handheld device and return exactly ``n_points`` points (Sec. 3.3-3.6).

    ``params`` are passed to :func:`simulate_scan` or :func:`register_views` by name; an unknown
    name raises :class:`TypeError`.
    """
    unknown = set(params) - _SIMULATE_KEYS - _REGISTER_KEYS
    if unknown:
        raise TypeError(f"unknown scan parameters: {', '.join(sorted(unknown))}")
    views = simulate_scan(
        mesh, rng, n_points=n_points, **{k: v for k, v in params.items() if k in _SIMULATE_KEYS}
    )
    registration = {k: v for k, v in params.items() if k in _REGISTER_KEYS}
    return register_views(views, n_points=n_points, rng=rng, **registration)

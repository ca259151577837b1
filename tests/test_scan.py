"""Tests of cloudsig.data.sampling and cloudsig.data.scan (Sections 3.2-3.6)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from cloudsig.data.mesh import Mesh
from cloudsig.data.sampling import resample_points, sample_surface
from cloudsig.data.scan import (
    ScanView,
    global_to_local,
    local_to_global,
    quaternion_to_rotation,
    register_views,
    rotation_to_quaternion,
    scan_object,
    simulate_scan,
)


def box(
    size: tuple[float, float, float] = (1.0, 1.0, 1.0),
    origin: tuple[float, float, float] = (0, 0, 0),
) -> Mesh:
    """Axis-aligned box, 12 triangles."""
    corners = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], dtype=float)
    quads = np.array(
        [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]
    )
    faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    return Mesh(corners * np.array(size) + np.array(origin), faces)


def cylinder(
    radius: float, height: float, segments: int, center: tuple[float, float, float]
) -> Mesh:
    """Closed cylinder along z: side quads split in two, fan caps."""
    t = 2 * np.pi * np.arange(segments) / segments
    ring = np.column_stack([radius * np.cos(t), radius * np.sin(t), np.zeros(segments)])
    vertices = np.concatenate(
        [ring, ring + [0, 0, height], [[0, 0, 0], [0, 0, height]]]
    ) + np.array(center)
    k = np.arange(segments)
    k1 = (k + 1) % segments
    side = np.concatenate(
        [np.column_stack([k, k1, k1 + segments]), np.column_stack([k, k1 + segments, k + segments])]
    )
    bottom = np.column_stack([np.full(segments, 2 * segments), k1, k])
    top = np.column_stack([np.full(segments, 2 * segments + 1), k + segments, k1 + segments])
    return Mesh(vertices, np.concatenate([side, bottom, top]))


def assembly() -> Mesh:
    """An asymmetric object (box + off-centre cylinder + small block), about 0.5 m across."""
    return Mesh.merge(
        box((0.4, 0.25, 0.15)),
        cylinder(0.06, 0.3, 48, (0.3, 0.08, 0.15)),
        box((0.08, 0.08, 0.08), (0.02, 0.15, 0.15)),
    )


def mean_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Symmetric Chamfer distance (mean of the two mean nearest-neighbour distances)."""
    return 0.5 * (cKDTree(b).query(a)[0].mean() + cKDTree(a).query(b)[0].mean())


# ---------------------------------------------------------------- sampling


@pytest.mark.parametrize("method", ["uniform", "poisson"])
def test_samples_lie_on_unit_cube(method: str) -> None:
    points = sample_surface(box(), 3000, np.random.default_rng(0), method=method)
    assert points.shape == (3000, 3) and points.dtype == np.float64
    assert np.all(points >= -1e-12) and np.all(points <= 1 + 1e-12)
    distance_to_faces = np.minimum(points, 1 - points).min(axis=1)
    assert distance_to_faces.max() < 1e-12


@pytest.mark.parametrize("method", ["uniform", "poisson"])
def test_same_seed_same_samples(method: str) -> None:
    a = sample_surface(assembly(), 2000, np.random.default_rng(5), method=method)
    b = sample_surface(assembly(), 2000, np.random.default_rng(5), method=method)
    c = sample_surface(assembly(), 2000, np.random.default_rng(6), method=method)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_area_weighting() -> None:
    small = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]  # area 1/2 at z = 0
    large = [[0, 0, 1], [3, 0, 1], [0, 1, 1]]  # area 3/2 at z = 1
    mesh = Mesh(np.array(small + large, dtype=float), np.array([[0, 1, 2], [3, 4, 5]]))
    points = sample_surface(mesh, 40000, np.random.default_rng(1))
    fraction_small = np.mean(points[:, 2] == 0.0)
    assert fraction_small == pytest.approx(0.25, abs=0.01)
    # Uniform inside a triangle: the mean is the centroid.
    assert points[points[:, 2] == 0.0, :2].mean(axis=0) == pytest.approx([1 / 3, 1 / 3], abs=0.01)


def test_poisson_is_blue_noise() -> None:
    rng = np.random.default_rng(2)
    uniform = sample_surface(box(), 2000, rng)
    poisson = sample_surface(box(), 2000, rng, method="poisson")
    nn_uniform = cKDTree(uniform).query(uniform, k=2)[0][:, 1]
    nn_poisson = cKDTree(poisson).query(poisson, k=2)[0][:, 1]
    assert nn_poisson.min() > 5 * nn_uniform.min()
    assert nn_poisson.std() / nn_poisson.mean() < 0.5 * nn_uniform.std() / nn_uniform.mean()


def test_resample_points() -> None:
    rng = np.random.default_rng(3)
    points = rng.normal(size=(100, 3))
    assert np.array_equal(resample_points(points, None, rng), points)
    fewer = resample_points(points, 40, rng)
    assert fewer.shape == (40, 3) and len(np.unique(fewer, axis=0)) == 40
    more = resample_points(points, 250, rng)
    assert more.shape == (250, 3) and np.array_equal(more[:100], points)
    assert np.isin(more[100:, 0], points[:, 0]).all()


# ---------------------------------------------------------------- quaternions and frames


def test_quaternion_identity_and_axes() -> None:
    assert np.allclose(quaternion_to_rotation([0, 0, 0, 1]), np.eye(3))
    s = np.sqrt(0.5)
    rz90 = quaternion_to_rotation([0, 0, s, s])
    assert np.allclose(rz90 @ [1, 0, 0], [0, 1, 0])
    rx180 = quaternion_to_rotation([1, 0, 0, 0])
    assert np.allclose(rx180, np.diag([1, -1, -1]))
    assert np.allclose(quaternion_to_rotation([0, 0, 2 * s, 2 * s]), rz90)  # normalized


def test_random_quaternion_is_proper_rotation() -> None:
    rng = np.random.default_rng(4)
    for q in rng.normal(size=(20, 4)):
        r = quaternion_to_rotation(q)
        assert np.allclose(r @ r.T, np.eye(3)) and np.linalg.det(r) == pytest.approx(1.0)
        assert np.allclose(quaternion_to_rotation(-q), r)
        # Same convention as scipy (scalar-last, Hamilton).
        assert np.allclose(r, Rotation.from_quat(q / np.linalg.norm(q)).as_matrix())
        back = rotation_to_quaternion(r)
        assert np.allclose(quaternion_to_rotation(back), r)
        assert np.allclose(np.abs(back @ (q / np.linalg.norm(q))), 1.0)


def test_local_global_round_trip() -> None:
    rng = np.random.default_rng(5)
    points = rng.normal(size=(50, 3))
    position, quaternion = rng.normal(size=3), rng.normal(size=4)
    world = local_to_global(points, position, quaternion)
    assert np.allclose(world, points @ quaternion_to_rotation(quaternion).T + position)
    assert np.allclose(global_to_local(world, position, quaternion), points)
    with pytest.raises(ValueError):
        quaternion_to_rotation([0, 0, 0, 0])


# ---------------------------------------------------------------- registration


def test_icp_recovers_applied_drift() -> None:
    mesh = assembly()
    rng = np.random.default_rng(6)
    first = sample_surface(mesh, 4000, rng)
    second = sample_surface(mesh, 4000, rng)
    drift_r = Rotation.from_rotvec(
        np.deg2rad(3.0) * np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    )
    drift_t = np.array([0.006, -0.004, 0.003])
    # The device reports a pose off by (drift_r, drift_t): its points land displaced.
    recorded_q = drift_r.as_quat()
    views = [
        ScanView(first, np.zeros(3), np.array([0, 0, 0, 1.0])),
        ScanView(second, drift_t, recorded_q),
    ]
    before = local_to_global(second, drift_t, recorded_q)
    assert np.sqrt(np.mean(np.sum((before - second) ** 2, axis=1))) > 0.008
    merged = register_views(views)
    after = merged[len(first) :]
    rms = np.sqrt(np.mean(np.sum((after - second) ** 2, axis=1)))
    assert rms < 5e-4  # 1 % of the 3-degree drift's displacement at 0.5 m
    merged_p2p = register_views(views, icp_method="point_to_point")
    assert np.sqrt(np.mean(np.sum((merged_p2p[len(first) :] - second) ** 2, axis=1))) < 2e-3


def test_simulate_and_register_match_surface() -> None:
    mesh = assembly()
    views = simulate_scan(mesh, np.random.default_rng(7), n_points=6000)
    assert len(views) == 12
    assert all(len(v.points_local) > 50 for v in views)
    # Local frames look along +z at the object: every point is in front of the device.
    assert all(np.all(v.points_local[:, 2] > 0) for v in views)
    truth = sample_surface(mesh, 100000, np.random.default_rng(8))
    diagonal = float(np.linalg.norm(np.ptp(mesh.vertices, axis=0)))
    raw = np.concatenate([local_to_global(v.points_local, v.position, v.quaternion) for v in views])
    registered = register_views(views)
    assert registered.shape == raw.shape
    # Chamfer distance (accuracy and coverage) small relative to the object's size ...
    assert mean_distance(registered, truth) / diagonal < 0.01
    # ... and registration removes most of the pose drift's error (accuracy: scan -> surface).
    tree = cKDTree(truth)
    accuracy_raw = tree.query(raw)[0].mean() / diagonal
    accuracy_reg = tree.query(registered)[0].mean() / diagonal
    assert accuracy_reg < 0.006 and accuracy_reg < 0.75 * accuracy_raw


def test_scan_object_exact_size_and_reproducible() -> None:
    mesh = assembly()
    a = scan_object(mesh, np.random.default_rng(9), 3000, n_horizontal=6, n_vertical=2)
    b = scan_object(mesh, np.random.default_rng(9), 3000, n_horizontal=6, n_vertical=2)
    assert a.shape == (3000, 3)
    assert np.allclose(a, b, atol=1e-9)
    with pytest.raises(TypeError, match="unknown scan parameters"):
        scan_object(mesh, np.random.default_rng(9), 100, n_horizontals=3)


def test_the_pose_grid_rounds_exactly_and_can_be_turned_off():
    """The registered pose is rounded to a power-of-two grid between ICP steps (the same pose
    on every processor); ``pose_grid_bits=None`` leaves it as it is."""
    from cloudsig.data.scan import _on_pose_grid, rigid_transform

    values = np.array([0.123456789, -0.987654321, 1e-9])
    rounded = _on_pose_grid(values, 0.3, 20)
    step = 2.0 ** (-2 - 20)  # floor(log2 0.3) = -2
    np.testing.assert_array_equal(rounded / step, np.rint(values / step))
    assert np.all(np.abs(rounded - values) <= step / 2)
    assert _on_pose_grid(values, 0.3, None) is values
    rng = np.random.default_rng(0)
    points, rotation = rng.normal(size=(50, 3)), np.linalg.qr(rng.normal(size=(3, 3)))[0]
    np.testing.assert_allclose(rigid_transform(points, rotation, [1.0, 2.0, 3.0]), points @ rotation.T + [1.0, 2.0, 3.0],
                               rtol=0, atol=1e-14)

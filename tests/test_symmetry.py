"""Tests of cloudsig.features.symmetry: spherical ray-based degree of symmetry (4.3.5)."""

from __future__ import annotations

import numpy as np
import pytest

from cloudsig.errors import BadInputError, ConfigError
from cloudsig.features.geometry import normalize
from cloudsig.features.symmetry import (
    CRITICAL_DIRECTIONS,
    ROTATION_AXIS,
    SymmetryDetails,
    degree_of_symmetry,
    rotation_matrix,
)


def _sphere(n: int, seed: int) -> np.ndarray:
    u = np.random.default_rng(seed).normal(size=(n, 3))
    return u / np.linalg.norm(u, axis=1, keepdims=True)


def _cube_surface(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    face = rng.integers(0, 6, n)
    pts = rng.uniform(-1.0, 1.0, size=(n, 3))
    pts[np.arange(n), face % 3] = np.where(face < 3, 1.0, -1.0)
    return pts


def _asymmetric(seed: int) -> np.ndarray:
    """A quarter-sphere cap plus a long thin spike along an oblique axis."""
    rng = np.random.default_rng(seed)
    s = _sphere(20_000, seed)
    cap = s[(s[:, 0] > 0) & (s[:, 1] > 0)]
    axis = np.array([1.0, -1.0, 1.0]) / np.sqrt(3.0)
    spike = rng.uniform(0.0, 3.0, (3000, 1)) * axis + rng.normal(scale=0.01, size=(3000, 3))
    return np.vstack([cap, spike])


def test_critical_directions() -> None:
    d = CRITICAL_DIRECTIONS
    assert d.shape == (13, 3)
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0)
    all26 = np.vstack([d, -d])
    gram = all26 @ all26.T
    assert np.sum(np.isclose(gram, 1.0)) == 26  # 26 distinct directions
    # 3 face normals, 6 edge diagonals, 4 body diagonals
    nonzero = np.sum(np.abs(d) > 1e-12, axis=1)
    assert sorted(nonzero.tolist()) == [1] * 3 + [2] * 6 + [3] * 4
    assert np.linalg.norm(ROTATION_AXIS) == pytest.approx(1.0)


def test_rotation_matrix_is_proper() -> None:
    r = rotation_matrix(ROTATION_AXIS, 0.7)
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-14)
    assert np.linalg.det(r) == pytest.approx(1.0)
    np.testing.assert_allclose(r @ ROTATION_AXIS, ROTATION_AXIS, atol=1e-14)


def test_sphere_scores_13_at_every_rotation() -> None:
    pts = _sphere(20_000, 0)
    det = degree_of_symmetry(pts, n_rotations=6, rotation_deg=17.0, return_details=True)
    assert isinstance(det, SymmetryDetails)
    np.testing.assert_array_equal(det.per_rotation, 13.0)
    assert det.degree == 13.0
    assert degree_of_symmetry(normalize(pts)) == 13.0


def test_cube_surface_scores_13() -> None:
    pts = _cube_surface(30_000, 1)
    det = degree_of_symmetry(pts, return_details=True)
    np.testing.assert_array_equal(det.per_rotation, 13.0)
    # unrotated: the face-normal extensions are the half side, the body diagonals ~ sqrt(3)
    assert det.extension_pos[0, :3] == pytest.approx(1.0, abs=0.01)
    assert det.extension_pos[0, 9:] == pytest.approx(np.sqrt(3.0), abs=0.05)


def test_asymmetric_shape_scores_low() -> None:
    for seed in (2, 3):
        assert degree_of_symmetry(normalize(_asymmetric(seed))) < 6.0


def test_closed_hemisphere_is_symmetric_only_across_its_base() -> None:
    """Half sphere (x > 0) closed by its disc: only the 4 directions with no x part count."""
    rng = np.random.default_rng(4)
    s = _sphere(40_000, 4)
    r = np.sqrt(rng.uniform(0, 1, 10_000))
    t = rng.uniform(0, 2 * np.pi, 10_000)
    disc = np.column_stack([np.zeros_like(t), r * np.cos(t), r * np.sin(t)])
    pts = np.vstack([s[s[:, 0] > 0], disc])
    det = degree_of_symmetry(pts, n_rotations=1, return_details=True)
    no_x = np.abs(CRITICAL_DIRECTIONS[:, 0]) < 1e-12
    np.testing.assert_array_equal(det.symmetric[0], no_x)
    assert det.degree == 4.0


def test_invariance_under_translation_and_scale() -> None:
    pts = _asymmetric(5)
    ref = degree_of_symmetry(normalize(pts), return_details=True)
    moved = degree_of_symmetry(normalize(pts * 4.0 + [10.0, -2.0, 3.0]), return_details=True)
    assert moved.degree == ref.degree
    np.testing.assert_array_equal(moved.symmetric, ref.symmetric)
    # the raw cloud gives the same answer: the CoG and R are taken from the cloud
    assert degree_of_symmetry(pts * 0.01 + 5.0) == ref.degree


def test_details_are_consistent() -> None:
    pts = normalize(_asymmetric(6))
    det = degree_of_symmetry(pts, n_rotations=3, return_details=True)
    assert det.extension_pos.shape == det.extension_neg.shape == (3, 13)
    assert det.index_pos.shape == (3, 13) and det.symmetric.dtype == bool
    np.testing.assert_allclose(det.angles_rad, np.deg2rad([0.0, 15.0, 30.0]))
    assert det.small_radius == pytest.approx(0.05 * det.radius)
    np.testing.assert_allclose(det.per_rotation, det.symmetric.sum(axis=1))
    assert det.degree == pytest.approx(det.per_rotation.mean())
    x = pts - det.centre
    d = np.linalg.norm(x, axis=1)
    for ext, idx in ((det.extension_pos, det.index_pos), (det.extension_neg, det.index_neg)):
        found = idx >= 0
        np.testing.assert_allclose(ext[found], d[idx[found]])
        assert np.all(ext[~found] == 0.0)
    # the extension point of rotation 0, direction u lies near the ray along u
    u = CRITICAL_DIRECTIONS
    for j in np.flatnonzero(det.index_pos[0] >= 0):
        p = x[det.index_pos[0, j]]
        along = p @ u[j]
        assert along > 0 and np.sqrt(p @ p - along**2) <= det.small_radius + 1e-12


def test_empty_ray_counts_as_zero_extension() -> None:
    # a flat disc in the xy plane: the z rays see no point (projection 0), both extensions 0
    rng = np.random.default_rng(7)
    r = np.sqrt(rng.uniform(0, 1, 20_000))
    t = rng.uniform(0, 2 * np.pi, 20_000)
    disc = np.column_stack([r * np.cos(t), r * np.sin(t), np.zeros_like(t)])
    det = degree_of_symmetry(disc, n_rotations=1, return_details=True)
    assert det.index_pos[0, 2] == -1 and det.index_neg[0, 2] == -1
    assert det.symmetric[0, 2]


def test_bad_input() -> None:
    with pytest.raises(BadInputError, match="obj.ply"):
        degree_of_symmetry(np.tile([1.0, 2.0, 3.0], (10, 1)), source="obj.ply")
    with pytest.raises(BadInputError):
        degree_of_symmetry(np.zeros((0, 3)))
    with pytest.raises(ConfigError):
        degree_of_symmetry(_sphere(100, 0), sphere_fraction=0.0)
    with pytest.raises(ConfigError):
        degree_of_symmetry(_sphere(100, 0), n_rotations=0)

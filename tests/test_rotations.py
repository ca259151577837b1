"""One home for rotations (cloudsig.rotations): against SciPy and hand-computed cases."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from cloudsig.rotations import (
    axis_angle_matrix,
    matrix_quaternion,
    quaternion_matrix,
    rotation_vector_matrix,
)


def test_axis_angle_by_hand():
    rz90 = axis_angle_matrix([0, 0, 2.0], np.pi / 2)  # the axis need not be unit length
    assert np.allclose(rz90 @ [1, 0, 0], [0, 1, 0])
    assert np.allclose(axis_angle_matrix([1, 0, 0], np.pi), np.diag([1.0, -1.0, -1.0]))
    with pytest.raises(ValueError, match="non-zero"):
        axis_angle_matrix([0, 0, 0], 1.0)


def test_quaternions_are_scalar_last_like_scipy():
    rng = np.random.default_rng(4)
    for q in rng.normal(size=(50, 4)):
        expected = Rotation.from_quat(q).as_matrix()  # SciPy: (x, y, z, w)
        assert np.allclose(quaternion_matrix(q), expected, atol=1e-12)
        assert np.allclose(quaternion_matrix(-q), expected, atol=1e-12)
        back = matrix_quaternion(expected)
        assert back[3] >= 0 and np.isclose(np.linalg.norm(back), 1.0)
        assert np.allclose(quaternion_matrix(back), expected, atol=1e-12)
    with pytest.raises(ValueError, match="no direction"):
        quaternion_matrix([0, 0, 0, 0])


def test_axis_angle_and_rotation_vector_agree_with_scipy():
    rng = np.random.default_rng(5)
    for axis, angle in zip(rng.normal(size=(50, 3)), rng.uniform(-np.pi, np.pi, 50)):
        unit = axis / np.linalg.norm(axis)
        expected = Rotation.from_rotvec(angle * unit).as_matrix()
        assert np.allclose(axis_angle_matrix(axis, angle), expected, atol=1e-12)
        assert np.allclose(rotation_vector_matrix(angle * unit), expected, atol=1e-12)
    assert np.array_equal(rotation_vector_matrix([0.0, 0.0, 0.0]), np.eye(3))


def test_matrices_are_proper_rotations():
    rng = np.random.default_rng(6)
    for q in rng.normal(size=(20, 4)):
        r = quaternion_matrix(q)
        assert np.allclose(r @ r.T, np.eye(3)) and np.isclose(np.linalg.det(r), 1.0)

"""Rotations in one place: axis-angle (Rodrigues) and unit quaternions, as 3x3 matrices.

Quaternions are written **scalar last**, ``(x, y, z, w)``: the order of the scanning device's
recorded poses (Section 3.4) and of :meth:`scipy.spatial.transform.Rotation.from_quat`. The
matrices use the Hamilton convention and act on column vectors (``R @ p``); a row-vector
cloud ``points`` is rotated as ``points @ R.T``.

SciPy's ``Rotation`` computes the same rotations, but not bit for bit the same floats, and the
embedded dataset, the scans and the symmetry directions are defined by these formulas, so
cloudsig keeps its own (tested against SciPy in ``tests/test_rotations.py``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["axis_angle_matrix", "matrix_quaternion", "quaternion_matrix", "rotation_vector_matrix"]

#: An axis shorter than this has no direction.
_ZERO_AXIS = 1e-12


def axis_angle_matrix(axis: ArrayLike, angle: float) -> NDArray[np.float64]:
    """Proper rotation (3, 3) by ``angle`` radians about ``axis`` (Rodrigues' formula).

    ``axis`` need not be a unit vector; a zero axis raises :class:`ValueError`.
    """
    a = np.asarray(axis, dtype=np.float64)
    norm = np.linalg.norm(a)
    if norm < _ZERO_AXIS:
        raise ValueError("rotation axis must be non-zero")
    x, y, z = a / norm
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def rotation_vector_matrix(rotvec: ArrayLike) -> NDArray[np.float64]:
    """Rotation of a rotation vector: about ``rotvec`` by ``|rotvec|`` radians (identity for 0)."""
    v = np.asarray(rotvec, dtype=np.float64)
    angle = float(np.linalg.norm(v))
    if angle == 0.0:
        return np.eye(3)
    return axis_angle_matrix(v, angle)


def quaternion_matrix(q: ArrayLike, normalized: bool = False) -> NDArray[np.float64]:
    """Rotation matrix (3, 3) of the quaternion ``q = (x, y, z, w)``.

    ``q`` is normalized first unless ``normalized`` says it already has unit length; ``q`` and
    ``-q`` give the same matrix. A zero or non-finite quaternion raises :class:`ValueError`.
    """
    qa = np.asarray(q, dtype=np.float64).reshape(4)
    if not normalized:
        norm = np.linalg.norm(qa)
        if not np.isfinite(norm) or norm == 0.0:
            raise ValueError(f"quaternion {qa.tolist()} has no direction")
        qa = qa / norm
    x, y, z, w = qa
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_quaternion(rotation: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternion ``(x, y, z, w)``, ``w >= 0``, of a rotation matrix (Shepperd's method)."""
    m = np.asarray(rotation, dtype=np.float64).reshape(3, 3)
    trace = np.trace(m)
    # Pick the largest of 4w^2, 4x^2, 4y^2, 4z^2 for numerical stability.
    diag = np.array([trace, m[0, 0], m[1, 1], m[2, 2]])
    k = int(np.argmax(diag))
    if k == 0:
        s = 2.0 * np.sqrt(1.0 + trace)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
    elif k == 1:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif k == 2:
        s = 2.0 * np.sqrt(1.0 - m[0, 0] + m[1, 1] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 - m[0, 0] - m[1, 1] + m[2, 2])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4, (m[1, 0] - m[0, 1]) / s]
    qa = np.asarray(q)
    qa /= np.linalg.norm(qa)
    return -qa if qa[3] < 0 else qa

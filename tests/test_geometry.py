"""Tests of cloudsig.features.geometry: bounding box (4.3.2), size class (4.3.3), normalization (4.3.4)."""

from __future__ import annotations

import numpy as np
import pytest

from cloudsig.errors import BadInputError, ConfigError
from cloudsig.features.geometry import (
    DEFAULT_SIZE_THRESHOLDS_CM3,
    SIZE_CLASSES,
    bbox_volume_cm3,
    bounding_box,
    normalize,
    principal_axes,
    size_class,
)
from cloudsig.features.symmetry import rotation_matrix


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def test_bounding_box_of_known_box() -> None:
    rng = np.random.default_rng(0)
    lo, hi = np.array([-1.0, 2.0, 0.5]), np.array([3.0, 2.5, 7.0])
    pts = rng.uniform(lo, hi, size=(500, 3))
    pts = np.vstack([pts, lo, hi])  # the corners make the extents exact
    np.testing.assert_allclose(bounding_box(pts), hi - lo)


def test_bounding_box_single_point_and_bad_shape() -> None:
    np.testing.assert_array_equal(bounding_box([[1.0, 2.0, 3.0]]), [0.0, 0.0, 0.0])
    with pytest.raises(BadInputError, match="shape"):
        bounding_box(np.zeros((4, 2)))
    with pytest.raises(BadInputError, match="NaN"):
        bounding_box([[0.0, np.nan, 0.0]])


def test_bbox_volume_cm3() -> None:
    # the clip of Table 4.1: 9.2 x 0.9 x 34.1 mm = 0.282 cm^3 -> very small
    v = bbox_volume_cm3([0.0092, 0.0009, 0.0341])
    assert v == pytest.approx(0.92 * 0.09 * 3.41)
    assert size_class(v) == "very_small"
    assert bbox_volume_cm3([1.0, 1.0, 1.0]) == pytest.approx(1e6)


@pytest.mark.parametrize(
    ("volume", "expected"),
    [
        (0.0, "very_small"),
        (199.9, "very_small"),
        (200.0, "small"),
        (999.0, "small"),
        (1000.0, "medium"),
        (99_999.0, "medium"),
        (100_000.0, "large"),
        (9_999_999.0, "large"),
        (10_000_000.0, "very_large"),
        (50_000_000.0, "very_large"),
        (1e12, "very_large"),
    ],
)
def test_size_class_thresholds(volume: float, expected: str) -> None:
    assert size_class(volume) == expected


def test_size_classes_of_table_4_1_objects() -> None:
    """Table 4.1 boxes (mm) give the classes of Table 4.2."""
    table = {
        "Boot": ((142.5, 337.1, 300.6), "medium"),
        "Chair": ((488.3, 865.5, 611.7), "large"),
        "Clip": ((9.2, 0.9, 34.1), "very_small"),
        "Glass Bottle": ((44.4, 171.1, 44.4), "small"),
        "Truck": ((1855.8, 1730.2, 4623.1), "very_large"),
    }
    for box_mm, expected in table.values():
        assert size_class(bbox_volume_cm3(np.array(box_mm) / 1000.0)) == expected


def test_size_class_custom_and_bad_thresholds() -> None:
    assert len(DEFAULT_SIZE_THRESHOLDS_CM3) == len(SIZE_CLASSES) - 1
    assert size_class(5.0, thresholds=(1, 2, 3, 4)) == "very_large"
    assert size_class(2.0, thresholds=(1, 2, 3, 4)) == "medium"
    with pytest.raises(ConfigError):
        size_class(5.0, thresholds=(1, 3, 2, 4))
    with pytest.raises(ConfigError):
        size_class(5.0, thresholds=(1, 2, 3))
    with pytest.raises(ValueError):
        size_class(-1.0)


def test_normalize_centroid_and_radius() -> None:
    rng = np.random.default_rng(1)
    pts = rng.normal(size=(2000, 3)) * [5.0, 1.0, 0.2] + [10.0, -3.0, 7.0]
    for side in (1.0, 2.5):
        x = normalize(pts, cube_side=side)
        np.testing.assert_allclose(x.mean(axis=0), 0.0, atol=1e-12)
        assert np.linalg.norm(x, axis=1).max() == pytest.approx(side / 2, rel=1e-12)
        assert np.abs(x).max() <= side / 2 + 1e-12  # inside the cube


def test_normalize_translation_scale_rotation_invariance() -> None:
    rng = np.random.default_rng(2)
    pts = rng.normal(size=(1000, 3)) * [3.0, 1.0, 0.5]
    ref = normalize(pts)
    np.testing.assert_allclose(normalize(pts * 7.3 + [100.0, -5.0, 2.0]), ref, atol=1e-12)
    rot = _random_rotation(rng)
    # the scale factor is rotation invariant: normalize commutes with rotation
    np.testing.assert_allclose(normalize(pts @ rot.T), ref @ rot.T, atol=1e-12)


def test_normalize_pca_recovers_rotated_ellipsoid_axes() -> None:
    rng = np.random.default_rng(3)
    u = rng.normal(size=(20000, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    ellipsoid = u * [3.0, 2.0, 1.0]
    rot = rotation_matrix([0.3, -1.0, 2.0], 1.1)
    cloud = ellipsoid @ rot.T + [4.0, 5.0, 6.0]
    axes = principal_axes(cloud - cloud.mean(axis=0))
    assert np.linalg.det(axes) == pytest.approx(1.0)
    # rows are the rotated x, y, z axes up to sign
    np.testing.assert_allclose(np.abs(axes @ rot), np.eye(3), atol=0.02)
    x = normalize(cloud, align="pca")
    var = x.var(axis=0)
    assert var[0] > var[1] > var[2]
    cov = np.cov(x.T)
    assert np.abs(cov - np.diag(np.diag(cov))).max() < 1e-12


def test_normalize_pca_is_rotation_invariant_for_skewed_cloud() -> None:
    rng = np.random.default_rng(4)
    pts = rng.exponential(size=(3000, 3)) * [4.0, 2.0, 1.0]  # skewed: signs are determined
    ref = normalize(pts, align="pca")
    for seed in range(3):
        rot = _random_rotation(np.random.default_rng(seed))
        np.testing.assert_allclose(normalize(pts @ rot.T - 3.0, align="pca"), ref, atol=1e-9)


def test_normalize_degenerate_and_bad_arguments() -> None:
    with pytest.raises(BadInputError, match="all points identical"):
        normalize(np.tile([1.5, 2.0, -3.0], (10, 1)), source="obj.ply")
    with pytest.raises(BadInputError, match="obj.ply"):
        normalize(np.zeros((5, 3)), source="obj.ply")
    with pytest.raises(BadInputError):
        normalize(np.zeros((0, 3)))
    with pytest.raises(ConfigError):
        normalize(np.eye(3), align="bogus")  # type: ignore[arg-type]
    with pytest.raises(ConfigError):
        normalize(np.eye(3), cube_side=0.0)

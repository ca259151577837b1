"""The occupancy and depth images on the principal planes (cloudsig.features.views): their
sums, a flat object's depth, invariance to pose and scale, and the view_polynomial vector."""

import numpy as np
import pytest

from cloudsig.features.views import view_images, view_names


def test_each_occupancy_image_holds_every_point_and_depth_is_zero_where_empty(chair_points):
    grid = 6
    images = view_images(chair_points, grid).reshape(3, 2, grid * grid)
    assert np.allclose(images[:, 0].sum(axis=1), 1.0)
    assert np.all(images[:, 1] >= 0) and np.all(images[:, 1][images[:, 0] == 0] == 0)
    assert len(view_names(grid)) == images.size


def test_a_flat_disc_has_no_depth_on_its_own_plane_and_depth_across_it():
    rng = np.random.default_rng(0)
    r, t = np.sqrt(rng.uniform(size=4000)), rng.uniform(0, 2 * np.pi, size=4000)
    disc = np.column_stack([r * np.cos(t), 0.6 * r * np.sin(t), np.zeros(4000)])  # an ellipse: x, y fixed by PCA
    grid = 8
    images = view_images(disc, grid).reshape(3, 2, grid, grid)
    assert np.allclose(images[0, 1], 0.0)  # xy: the disc's own plane, no extent along z
    assert images[1, 1].max() > 0.05 and images[2, 1].max() > 0.05  # xz, yz: the disc seen edge-on spans y or x


def test_the_images_do_not_depend_on_pose_or_scale(chair_points):
    from scipy.spatial.transform import Rotation

    moved = Rotation.from_euler("xyz", [31, -47, 112], degrees=True).apply(chair_points) * 3.7 + [5.0, -2.0, 0.4]
    assert np.allclose(view_images(moved, 8), view_images(chair_points, 8), atol=1e-9)


def test_the_view_vector_is_built_from_a_feature_document(chair_points, feature_params):
    from cloudsig.errors import CloudsigError
    from cloudsig.features.extraction import extract_features
    from cloudsig.features.matrices import vector_attributes

    without = extract_features(chair_points, feature_params, object_seed=2)
    with pytest.raises(CloudsigError, match="views.enabled"):
        vector_attributes(without, "view_polynomial")
    features = extract_features(chair_points, {**feature_params, "views": {"enabled": True, "grid": 4}}, object_seed=2)
    names, values = vector_attributes(features, "view_polynomial")
    assert names[:2] == ["size_class", "symmetry"] and len(names) == 2 + 6 * 16 + 21
    assert np.allclose(values[2:2 + 96], view_images(chair_points, 4), atol=1e-6)

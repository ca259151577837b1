"""The ablation shares each population's tuples across its bin counts: every bin count's
histogram and fits are exactly what the feature stage computes at that setting alone, so
sharing changes no row of the ablation; the run's own setting is reused, not re-computed."""

from __future__ import annotations

import numpy as np
import pytest

from cloudsig.features.distributions import shape_distribution, shape_distributions
from cloudsig.features.extraction import compute_descriptor, extract_features
from cloudsig.features.geometry import normalize
from cloudsig.learning.analyses.ablation import (
    own_feature_seconds,
    parse_population,
    population_name,
    recompute_population,
    with_setting,
)

PARAMS = {
    "normalization": {"cube_side": 1.0, "align": "none"},
    "size_classes": {"thresholds_cm3": [200, 1000, 100000, 10000000]},
    "descriptors": {d: {"sampling_rate": 0.5, "bins": 32} for d in
                    ("D1", "D2", "A1", "A2", "T1", "T2", "Ar1", "Ar2", "V1", "V2")},
    "fits": {"order": 8, "poly_degree": 5, "stored_digits": 6, "style": "well_posed"},
    "symmetry": {"sphere_fraction": 0.05, "rotation_deg": 15.0, "n_rotations": 4},
}


@pytest.fixture(scope="module")
def cloud() -> np.ndarray:
    rng = np.random.default_rng(3)
    directions = rng.normal(size=(600, 3))
    return 0.2 * directions / np.linalg.norm(directions, axis=1, keepdims=True) * [1.0, 0.6, 0.3]


@pytest.mark.parametrize("descriptor", ["D1", "A2", "T1", "V2"])
def test_one_population_binned_at_several_counts_equals_each_count_alone(cloud, descriptor):
    normalized = normalize(cloud, cube_side=1.0)
    shared = shape_distributions(normalized, descriptor, 700, [16, 40, 64], np.random.default_rng(5))
    for hist in shared:
        alone = shape_distribution(normalized, descriptor, 700, hist.probabilities.size, np.random.default_rng(5))
        assert np.array_equal(hist.probabilities, alone.probabilities)
        assert np.array_equal(hist.edges, alone.edges)
        assert (hist.n_samples, hist.n_dropped) == (alone.n_samples, alone.n_dropped)


def test_a_population_recomputed_at_the_runs_setting_is_the_runs_own_features(cloud):
    document = {"object_id": "o", "label": "c", "features": extract_features(cloud, PARAMS, object_seed=11)}
    out = recompute_population(document, cloud, PARAMS, 0.5, [16, 32], object_seed=11)
    assert set(out) == {16, 32}
    own, seconds = out[32]
    assert seconds > 0
    for descriptor, entry in document["features"]["descriptors"].items():
        again = own["features"]["descriptors"][descriptor]
        assert again["histogram"] == entry["histogram"] and again["fits"] == entry["fits"]
    changed = with_setting(PARAMS, 0.5, 16)
    normalized = normalize(cloud, cube_side=1.0)
    alone = compute_descriptor(normalized, "A1", changed["descriptors"]["A1"], 8, 1.0, 11, digits=6)
    assert out[16][0]["features"]["descriptors"]["A1"]["fits"] == alone["fits"]
    assert own_feature_seconds(document) > 0


def test_population_names_round_trip():
    assert population_name(0.5) == "rate0.5" and population_name(10) == "rate10"
    assert parse_population("rate2") == 2.0
    with pytest.raises(ValueError, match="not an ablation population"):
        parse_population("bins32")


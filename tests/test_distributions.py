"""Tests of cloudsig.features.distributions: the ten shape distributions of 4.3.5."""

from __future__ import annotations

import numpy as np
import pytest

from cloudsig.errors import BadInputError, ConfigError
from cloudsig.features.distributions import (
    DESCRIPTORS,
    POINTS_PER_TUPLE,
    Histogram,
    measure_samples,
    population_size,
    sample_tuples,
    shape_distribution,
    support,
)
from cloudsig.features.geometry import normalize
from cloudsig.features.symmetry import rotation_matrix

REGULAR_TETRAHEDRON = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)


def _sphere(n: int, seed: int, radius: float = 0.5) -> np.ndarray:
    u = np.random.default_rng(seed).normal(size=(n, 3))
    return radius * u / np.linalg.norm(u, axis=1, keepdims=True)


def _blob(n: int = 3000, seed: int = 0) -> np.ndarray:
    """An irregular normalized cloud: anisotropic, skewed."""
    rng = np.random.default_rng(seed)
    pts = rng.normal(size=(n, 3)) * [3.0, 1.0, 0.4]
    pts[: n // 4] += [4.0, 1.0, 0.0]
    return normalize(pts)


def _tv(p: np.ndarray, q: np.ndarray) -> float:
    return 0.5 * float(np.abs(p - q).sum())


# --- sampling ---------------------------------------------------------------------------


def test_descriptor_order() -> None:
    assert DESCRIPTORS == ("D1", "D2", "A1", "A2", "T1", "T2", "Ar1", "Ar2", "V1", "V2")
    assert set(POINTS_PER_TUPLE) == set(DESCRIPTORS)


def test_population_size() -> None:
    assert population_size(10_000) == 5_000
    assert population_size(3) == 2  # round(1.5) up
    assert population_size(1, 0.1) == 1
    assert population_size(1000, 0.25) == 250
    with pytest.raises(ConfigError):
        population_size(10, 0.0)


def test_sample_tuples_distinct_and_uniform() -> None:
    rng = np.random.default_rng(0)
    idx = sample_tuples(10, 4, 200_000, rng)
    assert idx.shape == (200_000, 4) and idx.min() >= 0 and idx.max() < 10
    s = np.sort(idx, axis=1)
    assert np.all(np.diff(s, axis=1) > 0)  # no repeat inside a tuple
    for j in range(4):  # every position uniform over the 10 indices
        freq = np.bincount(idx[:, j], minlength=10) / len(idx)
        np.testing.assert_allclose(freq, 0.1, atol=0.005)
    # ordered pairs out of 3: all six equally likely
    pairs = sample_tuples(3, 2, 60_000, rng)
    freq = np.bincount(pairs[:, 0] * 3 + pairs[:, 1], minlength=9) / len(pairs)
    np.testing.assert_allclose(freq[[1, 2, 3, 5, 6, 7]], 1 / 6, atol=0.01)
    assert freq[[0, 4, 8]].sum() == 0


# --- analytic cases ------------------------------------------------------------------------


def test_d2_of_sphere_is_a_spike_at_r() -> None:
    pts = _sphere(5000, 1)
    h = shape_distribution(pts, "D2", 2000, 50, np.random.default_rng(0))
    assert h.probabilities[-1] == pytest.approx(1.0)  # the bin containing l/2 = 0.5
    assert h.edges[-2] < 0.5 <= h.edges[-1]


def test_d1_of_sphere_follows_linear_density() -> None:
    """Chord length on a sphere of radius R: f(d) = d / (2 R^2) on [0, 2R]."""
    r = 0.5
    pts = _sphere(100_000, 2, r)
    h = shape_distribution(pts, "D1", 200_000, 40, np.random.default_rng(1))
    cdf = h.edges**2 / (4 * r * r)
    expected = np.diff(cdf)
    # sampling noise of 200k samples over 40 bins gives TV ~ 0.006
    assert _tv(h.probabilities, expected) < 0.02


def test_a2_of_sphere_follows_sine_density() -> None:
    """Angle at the centre between two uniform directions: f(t) = sin(t) / 2 on [0, pi]."""
    pts = _sphere(50_000, 3)
    h = shape_distribution(pts, "A2", 100_000, 30, np.random.default_rng(2))
    expected = np.diff(-np.cos(h.edges) / 2)
    assert _tv(h.probabilities, expected) < 0.02


def test_regular_tetrahedron_angles_and_dihedral() -> None:
    rng = np.random.default_rng(3)
    a1 = measure_samples(REGULAR_TETRAHEDRON, "A1", 1000, rng)
    np.testing.assert_allclose(a1, np.pi / 3, atol=1e-12)
    t1 = measure_samples(REGULAR_TETRAHEDRON, "T1", 1000, rng)
    np.testing.assert_allclose(np.abs(t1), np.arccos(1 / 3), atol=1e-12)
    assert (t1 > 0).any() and (t1 < 0).any()  # both chiralities occur
    # A2: angle at the centre between two vertices of a regular tetrahedron
    a2 = measure_samples(REGULAR_TETRAHEDRON, "A2", 200, rng)
    np.testing.assert_allclose(a2, np.arccos(-1 / 3), atol=1e-12)


def test_hand_computed_dihedral_sign() -> None:
    """(1,0,0), (0,0,0), (0,1,0), (0,1,1) about the edge (0,0,0)-(0,1,0): -pi/2 (IUPAC)."""
    from cloudsig.features.distributions import _dihedral

    p = np.array([[1.0, 0, 0], [0, 0, 0], [0, 1, 0], [0, 1, 1]])
    b = [p[1] - p[0], p[2] - p[1], p[3] - p[2]]
    phi = _dihedral(*(v[None, :] for v in b), zero=1e-12)
    assert phi[0] == pytest.approx(-np.pi / 2)
    # the mirror image (z -> -z) flips the sign; trans configuration gives pi
    m = p * [1, 1, -1]
    phi_m = _dihedral(*((m[i + 1] - m[i])[None, :] for i in range(3)), zero=1e-12)
    assert phi_m[0] == pytest.approx(np.pi / 2)
    t = np.array([[1.0, 0, 0], [0, 0, 0], [0, 1, 0], [-1, 1, 0]])
    phi_t = _dihedral(*((t[i + 1] - t[i])[None, :] for i in range(3)), zero=1e-12)
    assert abs(phi_t[0]) == pytest.approx(np.pi)


def test_t2_uses_the_centre_on_the_shared_edge() -> None:
    # points p0=(1,0,0), p1=(0,1,0), p2=(0,1,1) with O: (p0, O, p1, p2) is the case above
    pts = np.array([[1.0, 0, 0], [0, 1, 0], [0, 1, 1]])
    rng = np.random.default_rng(0)
    t2 = measure_samples(pts, "T2", 2000, rng)
    # the ordered triple (0, 1, 2) must give exactly -pi/2; all values are finite here
    assert np.isclose(t2, -np.pi / 2).any()
    assert np.all(np.abs(t2) <= np.pi)


def test_ar1_of_equilateral_triangle() -> None:
    a = 0.3
    tri = np.array([[0, 0, 0], [a, 0, 0], [a / 2, a * np.sqrt(3) / 2, 0]])
    v = measure_samples(tri, "Ar1", 100, np.random.default_rng(0))
    np.testing.assert_allclose(v, np.sqrt(np.sqrt(3) / 4 * a * a), rtol=1e-12)


def test_v1_of_unit_right_tetrahedron() -> None:
    pts = np.vstack([np.zeros(3), np.eye(3)])
    v = measure_samples(pts, "V1", 100, np.random.default_rng(0))
    np.testing.assert_allclose(v, np.cbrt(1 / 6), rtol=1e-12)


def test_ar2_v2_with_the_centre() -> None:
    rng = np.random.default_rng(0)
    octa = np.vstack([np.eye(3), -np.eye(3)])
    ar2 = measure_samples(octa, "Ar2", 500, rng)
    # orthogonal pair: sqrt(1/2); antipodal pair: 0
    assert set(np.round(ar2, 12)) == {0.0, round(np.sqrt(0.5), 12)}
    v2 = measure_samples(octa, "V2", 500, rng)
    assert set(np.round(v2, 12)) <= {0.0, round(np.cbrt(1 / 6), 12)}


def test_support_bounds_are_attained() -> None:
    """Each upper bound of `support` is reached by its extremal normalized configuration."""
    rng = np.random.default_rng(5)
    side = 2.0
    tri = normalize([[1, 0, 0], [-0.5, np.sqrt(3) / 2, 0], [-0.5, -np.sqrt(3) / 2, 0]], side)
    octahedron = normalize(np.vstack([np.eye(3), -np.eye(3)]), side)
    cases = {
        "D1": normalize([[1, 0, 0], [-1, 0, 0]], side),
        "D2": normalize(REGULAR_TETRAHEDRON, side),
        "Ar1": tri,
        "Ar2": octahedron,
        "V1": normalize(REGULAR_TETRAHEDRON, side),
        "V2": octahedron,
    }
    for name, pts in cases.items():
        v = measure_samples(pts, name, 300, rng)
        assert v.max() == pytest.approx(support(name, side)[1], rel=1e-12), name
    assert support("A1") == (0.0, np.pi)
    assert support("T1") == (-np.pi, np.pi)
    assert support("D1", 3.0) == (0.0, 3.0)


# --- generic properties ---------------------------------------------------------------------


@pytest.mark.parametrize("name", DESCRIPTORS)
def test_histogram_properties(name: str) -> None:
    pts = _blob()
    h = shape_distribution(pts, name, 4000, 32, np.random.default_rng(7))
    assert isinstance(h, Histogram) and h.descriptor == name
    assert h.edges.shape == (33,) and h.centers.shape == (32,) and h.probabilities.shape == (32,)
    assert h.probabilities.sum() == pytest.approx(1.0)
    assert h.n_samples + h.n_dropped == 4000 and h.n_dropped == 0
    lo, hi = support(name)
    assert h.edges[0] == lo and h.edges[-1] == hi
    np.testing.assert_allclose(h.centers, 0.5 * (h.edges[1:] + h.edges[:-1]))
    v = measure_samples(pts, name, 4000, np.random.default_rng(7))
    assert np.all((v >= lo) & (v <= hi))
    # same seed, same histogram; and it is the histogram of measure_samples' values
    h2 = shape_distribution(pts, name, 4000, 32, np.random.default_rng(7))
    np.testing.assert_array_equal(h.probabilities, h2.probabilities)
    counts = np.histogram(v, bins=32, range=(lo, hi))[0]
    np.testing.assert_allclose(h.probabilities, counts / 4000)
    with pytest.raises(ValueError):
        h.probabilities[0] = 1.0  # read-only


@pytest.mark.parametrize("name", DESCRIPTORS)
def test_rotation_and_translation_invariance(name: str) -> None:
    pts = _blob(4000, 1)
    rot = rotation_matrix([1.0, -2.0, 0.5], 0.9)
    moved = normalize((pts @ rot.T) * 3.0 + [1.0, 2.0, 3.0])
    # same seed picks the same tuples: the measures agree to float precision
    a = measure_samples(pts, name, 3000, np.random.default_rng(11))
    b = measure_samples(moved, name, 3000, np.random.default_rng(11))
    diff = np.abs(a - b)
    if name.startswith("T"):
        diff = np.minimum(diff, 2 * np.pi - diff)  # the +-pi wrap
    assert diff.max() < 1e-9
    # independent samples: histograms agree within sampling noise
    # (30 bins, 60k samples: TV noise ~ 0.01; tolerance 0.03)
    h1 = shape_distribution(pts, name, 60_000, 30, np.random.default_rng(1))
    h2 = shape_distribution(moved, name, 60_000, 30, np.random.default_rng(2))
    assert _tv(h1.probabilities, h2.probabilities) < 0.03


def test_large_population_is_chunked_consistently() -> None:
    from cloudsig.features.distributions import _CHUNK

    pts = _blob(500, 2)
    big = measure_samples(pts, "V1", 2 * _CHUNK + 17, np.random.default_rng(4))
    small = measure_samples(pts, "V1", _CHUNK, np.random.default_rng(4))
    assert big.shape == (2 * _CHUNK + 17,)
    np.testing.assert_array_equal(big[:_CHUNK], small)
    h = shape_distribution(pts, "V1", 2 * _CHUNK + 17, 16, np.random.default_rng(4))
    assert h.n_samples == 2 * _CHUNK + 17


# --- degenerate clouds -------------------------------------------------------------------------


def test_collinear_cloud() -> None:
    t = np.random.default_rng(0).uniform(-1, 1, 500)
    line = normalize(t[:, None] * np.array([1.0, 2.0, 3.0]) + [0.3, 0.1, 0.0])
    rng = np.random.default_rng(1)
    for name in ("Ar1", "Ar2", "V1", "V2"):
        h = shape_distribution(line, name, 1000, 20, rng)
        assert h.probabilities[0] == pytest.approx(1.0), name
    for name in ("A1", "A2"):
        v = measure_samples(line, name, 1000, rng)
        v = v[~np.isnan(v)]
        assert np.all(np.minimum(v, np.pi - v) < 1e-6), name
    for name in ("T1", "T2"):
        with pytest.raises(BadInputError, match=f"{name}: no valid sample"):
            shape_distribution(line, name, 1000, 20, rng, source="line.ply")


def test_duplicate_points_are_dropped_not_counted() -> None:
    # three distinct points, each repeated: A1 tuples with a duplicate arm are undefined
    pts = np.repeat(np.array([[0.3, 0.0, 0.0], [-0.15, 0.2, 0.0], [-0.15, -0.2, 0.0]]), 5, axis=0)
    h = shape_distribution(pts, "A1", 5000, 18, np.random.default_rng(0))
    assert h.n_dropped > 0 and h.n_samples + h.n_dropped == 5000
    assert h.probabilities.sum() == pytest.approx(1.0)
    v = measure_samples(pts, "A1", 5000, np.random.default_rng(0))
    assert np.isnan(v).sum() == h.n_dropped


@pytest.mark.parametrize("name", [d for d in DESCRIPTORS if POINTS_PER_TUPLE[d] >= 2])
def test_all_identical_cloud_raises(name: str) -> None:
    pts = np.tile([0.1, 0.2, 0.0], (50, 1))
    with pytest.raises(BadInputError, match="obj.ply"):
        shape_distribution(pts, name, 100, 10, np.random.default_rng(0), source="obj.ply")


@pytest.mark.parametrize("name", DESCRIPTORS)
def test_too_few_points_raises(name: str) -> None:
    k = POINTS_PER_TUPLE[name]
    few = REGULAR_TETRAHEDRON[: k - 1] * 0.25
    with pytest.raises(BadInputError):
        measure_samples(few, name, 10, np.random.default_rng(0))
    if k >= 2:  # enough rows but too few distinct points
        dup = np.vstack([few, few[:1]]) if len(few) else few
        with pytest.raises(BadInputError, match="distinct"):
            measure_samples(np.vstack([dup] * 3), name, 10, np.random.default_rng(0))


def test_unnormalized_cloud_and_bad_arguments_raise() -> None:
    pts = _blob() * 10
    with pytest.raises(BadInputError, match="normalize"):
        shape_distribution(pts, "D1", 100, 10, np.random.default_rng(0))
    ok = _blob()
    with pytest.raises(ConfigError):
        shape_distribution(ok, "D3", 100, 10, np.random.default_rng(0))
    with pytest.raises(ConfigError):
        shape_distribution(ok, "D1", 0, 10, np.random.default_rng(0))
    with pytest.raises(ConfigError):
        shape_distribution(ok, "D1", 100, 0, np.random.default_rng(0))

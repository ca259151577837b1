"""Histogram bins and planar dihedrals that do not depend on the last bits of the measures
(:mod:`cloudsig.features.binning`; docs/deviations.md, "Stored precision")."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cloudsig.features.binning import EDGE_TOLERANCE, bin_counts
from cloudsig.features.distributions import _dihedral


def test_the_counts_are_numpy_histograms_away_from_the_edges():
    rng = np.random.default_rng(3)
    values = rng.uniform(-math.pi, math.pi, 200_000)
    for bins in (1, 7, 64, 128):
        expected = np.histogram(values, bins=bins, range=(-math.pi, math.pi))[0]
        np.testing.assert_array_equal(bin_counts(values, -math.pi, math.pi, bins), expected)
    assert bin_counts([math.pi, -math.pi], -math.pi, math.pi, 4).tolist() == [1, 0, 0, 1]  # last bin closed


@pytest.mark.parametrize("edge_index", [1, 16, 32, 63])
def test_a_value_on_an_edge_goes_to_the_bin_above_whichever_way_its_last_bits_fall(edge_index):
    edges = np.linspace(-math.pi, math.pi, 65)
    edge = edges[edge_index]
    below, above = np.nextafter(edge, -np.inf), np.nextafter(edge, np.inf)
    for value in (below, np.nextafter(below, -np.inf), edge, above):
        counts = bin_counts([value], -math.pi, math.pi, 64)
        assert counts.argmax() == edge_index, value
    # numpy's histogram splits them by the last bit: the case this module exists for
    assert np.histogram([below], bins=64, range=(-math.pi, math.pi))[0].argmax() == edge_index - 1


def test_a_value_clearly_below_an_edge_stays_in_its_bin():
    width = 1.0 / 10
    value = 0.5 - 10 * EDGE_TOLERANCE * width
    assert bin_counts([value], 0.0, 1.0, 10).argmax() == 4


def test_a_planar_dihedral_is_pi_or_zero_whatever_the_sign_of_its_rounding_noise():
    """A planar quadruple whose first point is lifted by +-1e-18 out of the plane: the sine's
    sign is noise, and the dihedral must not jump from pi to -pi (the first bin to the last)."""
    b2, b3 = np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]])
    for lift in (1e-18, -1e-18, 0.0):
        opposite = _dihedral(np.array([[0.0, 1.0, lift]]), b2, b3, 1e-12)  # p0 and p3 on opposite sides
        same = _dihedral(np.array([[0.0, -1.0, lift]]), b2, b3, 1e-12)
        assert opposite[0] == math.pi and same[0] == 0.0, lift
    assert abs(_dihedral(np.array([[0.0, 1.0, 1e-3]]), b2, b3, 1e-12)[0]) < math.pi  # not planar: signed

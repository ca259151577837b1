"""The ten shape distributions of dissertation 4.3.5: D1 D2 A1 A2 T1 T2 Ar1 Ar2 V1 V2.

Every descriptor is the probability distribution of one geometric measure over a population
of tuples of points drawn uniformly at random from the *normalized* cloud (centre of
geometry ``O`` at the origin, cloud inside the ball of radius ``l/2``, see
:func:`cloudsig.features.geometry.normalize`):

====  ===========================================================  ==============
name  measure                                                      random points
====  ===========================================================  ==============
D1    ``|p1 - p0|``                                                2
D2    ``|p0 - O|``                                                 1
A1    angle at ``p1`` between ``p0 - p1`` and ``p2 - p1``           3
A2    angle at ``O`` between ``p0`` and ``p1``                      2
T1    signed dihedral of ``(p0, p1, p2, p3)`` about ``p1 - p2``     4
T2    signed dihedral of ``(p0, O, p1, p2)`` about ``O - p1``       3  (footnote 3)
Ar1   ``sqrt(area(p0, p1, p2))``                                   3
Ar2   ``sqrt(area(O, p0, p1))``                                    2
V1    ``cbrt(volume(p0, p1, p2, p3))``                             4
V2    ``cbrt(volume(O, p0, p1, p2))``                              3  (footnote 4)
====  ===========================================================  ==============

The points of one tuple are distinct members of the cloud (drawn without replacement within
the tuple, with replacement across tuples). A measure that is undefined for a tuple (an angle
with a zero-length arm, a dihedral about a zero-length edge or with a collinear triple) is
NaN in :func:`measure_samples` and dropped by :func:`shape_distribution`; zero areas and
volumes are valid values. Dihedral sign: IUPAC (positive when, looking along the central edge
from its first to its second vertex, the front arm turns clockwise onto the back arm), e.g.
``(1,0,0), (0,0,0), (0,1,0), (0,1,1)`` gives ``-pi/2``.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cloudsig.catalog.descriptors import DESCRIPTOR_NAMES
from cloudsig.features.binning import bin_counts
from cloudsig.catalog.descriptors import DESCRIPTORS as _CATALOG
from cloudsig.errors import BadInputError, ConfigError
from cloudsig.features.geometry import as_points
from cloudsig.pointsets import has_distinct_points

__all__ = [
    "DESCRIPTORS",
    "POINTS_PER_TUPLE",
    "DEFAULT_SAMPLING_RATE",
    "Histogram",
    "population_size",
    "sample_tuples",
    "measure_samples",
    "support",
    "shape_distribution",
    "shape_distributions",
]

#: The ten descriptors, in the order of 4.3.5 (named in :mod:`cloudsig.catalog.descriptors`).
DESCRIPTORS: tuple[str, ...] = DESCRIPTOR_NAMES

#: How many random cloud points one sample of each descriptor needs (O is not counted).
POINTS_PER_TUPLE: dict[str, int] = {name: d.points for name, d in _CATALOG.items()}

#: Sampling rate of 4.3.5: the population is 50 % of the number of points.
DEFAULT_SAMPLING_RATE = 0.5

#: Samples processed per chunk; bounds memory for large populations. Fixed, so a seed gives
#: the same samples whatever the population.
_CHUNK = 1 << 16

#: A vector shorter than this fraction of the cloud radius counts as zero-length.
_ZERO_LENGTH = 1e-12
#: Two directions whose sine is below this count as collinear (dihedral undefined).
_COLLINEAR_SINE = 1e-10
#: A dihedral whose sine is below this fraction of its cosine is planar: exactly 0 or pi.
_PLANAR_TANGENT = 1e-12


@dataclass(frozen=True, eq=False)
class Histogram:
    """A shape distribution: probabilities over ``bins`` equal bins of the support (4.3.5).

    Attributes
    ----------
    descriptor : str
    edges : ndarray (bins + 1,)
    centers : ndarray (bins,)
    probabilities : ndarray (bins,)
        Counts divided by ``n_samples``; sums to 1.
    n_samples : int
        Valid samples counted.
    n_dropped : int
        Samples drawn but dropped because the measure was undefined; the population drawn is
        ``n_samples + n_dropped``.
    """

    descriptor: str
    edges: NDArray[np.float64]
    centers: NDArray[np.float64]
    probabilities: NDArray[np.float64]
    n_samples: int
    n_dropped: int


def population_size(n_points: int, sampling_rate: float = DEFAULT_SAMPLING_RATE) -> int:
    """Population of tuples for a cloud of ``n_points``: ``round(rate * n)``, at least 1 (4.3.5)."""
    if not (np.isfinite(sampling_rate) and sampling_rate > 0):
        raise ConfigError("sampling_rate", f"must be a positive number, got {sampling_rate!r}")
    return max(1, int(np.floor(sampling_rate * n_points + 0.5)))


def _check_descriptor(descriptor: str) -> None:
    if descriptor not in POINTS_PER_TUPLE:
        raise ConfigError("descriptor", f"unknown descriptor {descriptor!r}; one of {DESCRIPTORS}")


def sample_tuples(n_points: int, k: int, size: int, rng: np.random.Generator) -> NDArray[np.int64]:
    """Draw ``size`` tuples of ``k`` distinct indices in ``[0, n_points)``, uniformly.

    Each row is a uniformly random ordered k-subset (no repeat inside a row); rows are
    independent. Vectorized: position ``j`` draws ``r`` in ``[0, n - j)`` and maps it to the
    ``r``-th index not yet used in its row.
    """
    if n_points < k:
        raise ValueError(f"cannot draw {k} distinct indices from {n_points}")
    out = np.empty((size, k), dtype=np.int64)
    for j in range(k):  # loop over tuple positions (k <= 4), not samples
        r = rng.integers(0, n_points - j, size=size, dtype=np.int64)
        if j:
            for s in np.sort(out[:, :j], axis=1).T:  # chosen, ascending per row
                r += r >= s
        out[:, j] = r
    return out


def _dot(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.einsum("ij,ij->i", a, b)


def _cross(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _angle(a: NDArray[np.float64], b: NDArray[np.float64], zero: float) -> NDArray[np.float64]:
    """Angle in [0, pi] between rows of a and b; NaN where an arm is (near) zero-length."""
    na = np.sqrt(_dot(a, a))
    nb = np.sqrt(_dot(b, b))
    c = _cross(a, b)
    ang = np.arctan2(np.sqrt(_dot(c, c)), _dot(a, b))
    ang[(na <= zero) | (nb <= zero)] = np.nan
    return ang


def _dihedral(
    b1: NDArray[np.float64], b2: NDArray[np.float64], b3: NDArray[np.float64], zero: float
) -> NDArray[np.float64]:
    """IUPAC signed dihedral in [-pi, pi] from bond vectors b1 = p1-p0, b2 = p2-p1, b3 = p3-p2.

    NaN where the central bond is zero-length or either triple is collinear.
    """
    n1 = _cross(b1, b2)
    n2 = _cross(b2, b3)
    l1, l2, l3 = (np.sqrt(_dot(v, v)) for v in (b1, b2, b3))
    y = l2 * _dot(b1, n2)
    x = _dot(n1, n2)
    # A planar quadruple (a face of a box) has a dihedral of exactly 0 or pi, but its sine
    # comes out as +-1e-17, and the sign of that noise, which depends on the processor's
    # kernels, would put pi at -pi, in the first bin instead of the last. Planar is +0.
    y = np.where(np.abs(y) <= _PLANAR_TANGENT * np.abs(x), 0.0, y)
    phi = np.arctan2(y, x)
    s1 = np.sqrt(_dot(n1, n1))
    s2 = np.sqrt(_dot(n2, n2))
    bad = (l2 <= zero) | (s1 <= _COLLINEAR_SINE * l1 * l2) | (s2 <= _COLLINEAR_SINE * l2 * l3)
    phi[bad] = np.nan
    return phi


def _measure(descriptor: str, q: NDArray[np.float64], zero: float) -> NDArray[np.float64]:
    """Measure for gathered tuples ``q`` of shape (m, k, 3); O is the origin."""
    p0 = q[:, 0]
    if descriptor == "D2":
        return np.sqrt(_dot(p0, p0))
    p1 = q[:, 1]
    if descriptor == "D1":
        d = p1 - p0
        return np.sqrt(_dot(d, d))
    if descriptor == "A2":
        return _angle(p0, p1, zero)
    if descriptor == "Ar2":
        c = _cross(p0, p1)
        return np.sqrt(0.5 * np.sqrt(_dot(c, c)))
    p2 = q[:, 2]
    if descriptor == "A1":
        return _angle(p0 - p1, p2 - p1, zero)
    if descriptor == "T2":  # (p0, O, p1, p2) about the edge O-p1
        return _dihedral(-p0, p1, p2 - p1, zero)
    if descriptor == "Ar1":
        c = _cross(p1 - p0, p2 - p0)
        return np.sqrt(0.5 * np.sqrt(_dot(c, c)))
    if descriptor == "V2":  # O is a vertex of the base triangle
        return np.cbrt(np.abs(_dot(p0, _cross(p1, p2))) / 6.0)
    p3 = q[:, 3]
    if descriptor == "T1":
        return _dihedral(p1 - p0, p2 - p1, p3 - p2, zero)
    if descriptor == "V1":
        return np.cbrt(np.abs(_dot(p1 - p0, _cross(p2 - p0, p3 - p0))) / 6.0)
    raise ConfigError("descriptor", f"unknown descriptor {descriptor!r}")  # pragma: no cover


def _prepare(
    points: ArrayLike, descriptor: str, population: int, source: str
) -> tuple[NDArray[np.float64], float]:
    """Validate inputs; return the points and the cloud radius about the origin."""
    _check_descriptor(descriptor)
    if int(population) != population or population < 1:
        raise ConfigError("population", f"must be a positive integer, got {population!r}")
    k = POINTS_PER_TUPLE[descriptor]
    p = as_points(points, source, min_points=k)
    if not has_distinct_points(p, k):
        raise BadInputError(source, f"{descriptor}: needs at least {k} distinct point(s)")
    radius = float(np.sqrt(np.einsum("ij,ij->i", p, p).max()))
    return p, radius


def _chunks(
    p: NDArray[np.float64],
    descriptor: str,
    population: int,
    rng: np.random.Generator,
    radius: float,
) -> Iterator[NDArray[np.float64]]:
    """Yield the measures of ``population`` random tuples, ``_CHUNK`` at a time."""
    k = POINTS_PER_TUPLE[descriptor]
    zero = _ZERO_LENGTH * max(radius, np.finfo(np.float64).tiny)
    for start in range(0, population, _CHUNK):
        m = min(_CHUNK, population - start)
        idx = sample_tuples(len(p), k, m, rng)
        # np.take along axis 0 is p[idx] (the same copy), about twice as fast for large clouds.
        yield _measure(descriptor, np.take(p, idx, axis=0), zero)


def measure_samples(
    points: ArrayLike,
    descriptor: str,
    population: int,
    rng: np.random.Generator,
    source: str = "",
) -> NDArray[np.float64]:
    """Raw measures of ``population`` random tuples of the normalized cloud (4.3.5).

    Distances are in the cloud's units, angles in radians (A in [0, pi], T in [-pi, pi]),
    Ar is a square root of an area, V a cube root of a volume. Undefined measures are NaN.
    The cloud is expected normalized (CoG at the origin): D2, A2, T2, Ar2 and V2 use the
    origin as the centre of geometry.

    Raises
    ------
    BadInputError
        Invalid points, or fewer distinct points than the descriptor needs.
    """
    p, radius = _prepare(points, descriptor, population, source)
    return np.concatenate(list(_chunks(p, descriptor, int(population), rng, radius)))


def support(descriptor: str, cube_side: float = 1.0) -> tuple[float, float]:
    """True range of a descriptor on a cloud normalized into the ball of radius ``r = l/2``.

    D1 [0, 2r]; D2 [0, r]; A1, A2 [0, pi]; T1, T2 [-pi, pi];
    Ar1 [0, sqrt(3 sqrt(3)/4) r] (equilateral triangle in a great circle);
    Ar2 [0, r / sqrt(2)] (right triangle with two radii);
    V1 [0, cbrt(8 sqrt(3)/27) r] (regular inscribed tetrahedron);
    V2 [0, r / cbrt(6)] (three orthogonal radii).
    The printed ranges of 4.3.5 differ; see docs/deviations.d/features.md.
    """
    _check_descriptor(descriptor)
    r = 0.5 * float(cube_side)
    hi = {
        "D1": 2.0 * r,
        "D2": r,
        "A1": np.pi,
        "A2": np.pi,
        "Ar1": np.sqrt(3.0 * np.sqrt(3.0) / 4.0) * r,
        "Ar2": r / np.sqrt(2.0),
        "V1": np.cbrt(8.0 * np.sqrt(3.0) / 27.0) * r,
        "V2": r / np.cbrt(6.0),
    }
    if descriptor in ("T1", "T2"):
        return (-np.pi, np.pi)
    return (0.0, float(hi[descriptor]))


def shape_distribution(
    points: ArrayLike,
    descriptor: str,
    population: int,
    bins: int,
    rng: np.random.Generator,
    cube_side: float = 1.0,
    source: str = "",
) -> Histogram:
    """Probability distribution of one descriptor over ``bins`` equal bins of its support (4.3.5).

    Samples as :func:`measure_samples` (same rng stream, so the histogram equals the histogram
    of those samples), drops undefined ones, clips the rest to :func:`support` (float noise at
    the bounds) and divides the bin counts by the number of valid samples.

    Raises
    ------
    BadInputError
        Invalid points; fewer distinct points than needed; the cloud reaches outside the
        ball of radius ``cube_side / 2`` (not normalized); or no valid sample.
    """
    return shape_distributions(points, descriptor, population, (bins,), rng, cube_side, source)[0]


def shape_distributions(
    points: ArrayLike,
    descriptor: str,
    population: int,
    bins: Sequence[int],
    rng: np.random.Generator,
    cube_side: float = 1.0,
    source: str = "",
) -> tuple[Histogram, ...]:
    """One population of tuples binned at several bin counts: one :func:`shape_distribution`
    per entry of ``bins``, each exactly what :func:`shape_distribution` gives for that count
    with the same ``rng`` (the tuples are drawn once; histograms add over the chunks).

    The population x bins ablation uses it so that a population's tuples serve all its bin
    counts. Raises as :func:`shape_distribution`.
    """
    for b in bins:
        if int(b) != b or b < 1:
            raise ConfigError("bins", f"must be a positive integer, got {b!r}")
    counts_of = [int(b) for b in bins]
    if not (np.isfinite(cube_side) and cube_side > 0):
        raise ConfigError("cube_side", f"must be a positive number, got {cube_side!r}")
    p, radius = _prepare(points, descriptor, population, source)
    if radius > 0.5 * cube_side * (1.0 + 1e-9):
        raise BadInputError(
            source,
            f"{descriptor}: cloud radius {radius:.6g} exceeds cube_side/2 = {0.5 * cube_side:.6g}; "
            "normalize it first (cloudsig.features.geometry.normalize)",
        )
    lo, hi = support(descriptor, cube_side)
    counts = [np.zeros(b, dtype=np.int64) for b in counts_of]
    n_valid = 0
    for values in _chunks(p, descriptor, int(population), rng, radius):
        v = np.clip(values[~np.isnan(values)], lo, hi)
        n_valid += v.size
        for b, c in zip(counts_of, counts):
            c += bin_counts(v, lo, hi, b)
    n_dropped = int(population) - n_valid
    if n_valid == 0:
        raise BadInputError(
            source, f"{descriptor}: no valid sample among {int(population)} (degenerate cloud)"
        )
    return tuple(_histogram(descriptor, lo, hi, c, n_valid, n_dropped) for c in counts)


def _histogram(
    descriptor: str, lo: float, hi: float, counts: NDArray[np.int64], n_valid: int, n_dropped: int
) -> Histogram:
    """A read-only :class:`Histogram` of bin ``counts`` over ``[lo, hi]``."""
    edges = np.linspace(lo, hi, counts.size + 1)
    centers = 0.5 * (edges[:-1] + edges[1:])
    probabilities = counts / n_valid
    for a in (edges, centers, probabilities):
        a.setflags(write=False)
    return Histogram(descriptor, edges, centers, probabilities, n_valid, n_dropped)

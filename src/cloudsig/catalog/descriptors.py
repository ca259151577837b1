"""The features' vocabulary: descriptors, fit families, size classes, vectors and groups.

The science of each item lives in its own module (:mod:`cloudsig.features.distributions` computes
the measures, :mod:`cloudsig.features.fitting` the fits); this module names them, once, for every
stage that needs the names: the feature documents, the matrices, the impact analyses, the figures
and the summary.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass

__all__ = [
    "CURVE_FAMILIES",
    "DESCRIPTORS",
    "DESCRIPTOR_NAMES",
    "FIT_FAMILIES",
    "GROUPS",
    "GROUP_NAMES",
    "SIZE_CLASSES",
    "VECTORS",
    "VECTOR_NAMES",
    "BEYOND_VECTORS",
    "BeyondVector",
    "AT",
    "JOIN",
    "at_setting",
    "depends_on_distributions",
    "parse_setting",
    "part_setting",
    "setting_name",
    "vector_label",
    "vector_parts",
    "vector_settings",
    "Descriptor",
    "FitFamily",
    "Group",
    "Vector",
    "check_order",
    "coefficient_names",
    "curve_order",
    "descriptor_group",
    "poly_exponents",
]


@dataclass(frozen=True)
class Descriptor:
    """One shape distribution of dissertation 4.3.5.

    ``points`` counts the random cloud points of one tuple (the centre ``O`` is not counted);
    ``fit_families`` are the curve models that quantize it (Gaussian or Sinusoid first, then
    Fourier; Appendix A); ``first_figure`` is the minor number of its first example figure in
    Chapter 4 (``8`` for Figure 4.8), the next examples taking the next numbers.
    """

    name: str
    group: str
    measure: str
    points: int
    fit_families: tuple[str, ...]
    axis_label: str
    first_figure: int


_DISTANCE, _ANGLE, _TORSION = "distance (cube sides l)", "angle (rad)", "torsion angle (rad)"
_AREA, _VOLUME = "sqrt(area) (l)", "cbrt(volume) (l)"
_GAUSS, _SIN = ("gauss", "fourier"), ("sin", "fourier")

#: The ten descriptors, in the order of 4.3.5 (the order of every vector's columns). Figure 4.28
#: is the torsion sketch, so T1's examples start at 4.29.
DESCRIPTORS: dict[str, Descriptor] = {
    d.name: d
    for d in (
        Descriptor("D1", "distance", "|p1 - p0|", 2, _GAUSS, _DISTANCE, 8),
        Descriptor("D2", "distance", "|p0 - O|", 1, _GAUSS, _DISTANCE, 13),
        Descriptor("A1", "angle", "angle at p1 between p0 - p1 and p2 - p1", 3, _SIN, _ANGLE, 18),
        Descriptor("A2", "angle", "angle at O between p0 and p1", 2, _SIN, _ANGLE, 23),
        Descriptor("T1", "torsion", "signed dihedral of (p0, p1, p2, p3) about p1 - p2", 4, _SIN, _TORSION, 29),
        Descriptor("T2", "torsion", "signed dihedral of (p0, O, p1, p2) about O - p1", 3, _SIN, _TORSION, 34),
        Descriptor("Ar1", "area", "sqrt(area(p0, p1, p2))", 3, _GAUSS, _AREA, 39),
        Descriptor("Ar2", "area", "sqrt(area(O, p0, p1))", 2, _GAUSS, _AREA, 44),
        Descriptor("V1", "volume", "cbrt(volume(p0, p1, p2, p3))", 4, _GAUSS, _VOLUME, 49),
        Descriptor("V2", "volume", "cbrt(volume(O, p0, p1, p2))", 3, _GAUSS, _VOLUME, 54),
    )
}
DESCRIPTOR_NAMES: tuple[str, ...] = tuple(DESCRIPTORS)

#: The size classes of Section 4.2 (Table 4.2), smallest first: an ordered nominal attribute.
SIZE_CLASSES: tuple[str, ...] = ("very_small", "small", "medium", "large", "very_large")


@dataclass(frozen=True)
class FitFamily:
    """One of MATLAB's fit models (Appendix A): its name in feature documents and matrix columns,
    its display label, and whether it fits a curve to a distribution or a surface to the cloud."""

    name: str
    label: str
    kind: str


FIT_FAMILIES: dict[str, FitFamily] = {
    f.name: f
    for f in (
        FitFamily("gauss", "Gaussian", "curve"),
        FitFamily("sin", "Sinusoid", "curve"),
        FitFamily("fourier", "Fourier", "curve"),
        FitFamily("poly", "Poly", "surface"),
    )
}
CURVE_FAMILIES: tuple[str, ...] = tuple(n for n, f in FIT_FAMILIES.items() if f.kind == "curve")

#: The curve order of Appendix A (gauss8, sin8, fourier8) and the surface degree (poly55).
DEFAULT_CURVE_ORDER = 8
DEFAULT_POLY_DEGREE = 5


def check_order(order: int, name: str = "order") -> int:
    """``order`` as an int (numpy integers accepted) when it is a positive integer."""
    try:
        value = operator.index(order)
    except TypeError:
        value = 0
    if isinstance(order, bool) or value < 1:
        raise ValueError(f"{name} must be a positive integer, got {order!r}")
    return value


def poly_exponents(degree: int) -> list[tuple[int, int]]:
    """``(i, j)`` exponent pairs of ``x**i * y**j`` with ``i + j <= degree``, in MATLAB's polyXY
    term order: by total degree, then decreasing power of x."""
    return [(t - j, j) for t in range(degree + 1) for j in range(t + 1)]


def coefficient_names(model: str, order: int | None = None) -> tuple[str, ...]:
    """MATLAB's coefficient names, in MATLAB's order (Appendix A; REFERENCE-NOTES table).

    ``gauss``/``sin``: ``a1 b1 c1 ... an bn cn``; ``fourier``: ``a0 a1 b1 ... an bn w``;
    ``poly`` (degree ``order``, default 5, i.e. poly55): ``p00 p10 p01 p20 p11 p02 ...``.
    ``order`` defaults to 8 for the curves.
    """
    if model in ("gauss", "sin"):
        n = check_order(DEFAULT_CURVE_ORDER if order is None else order)
        return tuple(f"{p}{i}" for i in range(1, n + 1) for p in "abc")
    if model == "fourier":
        n = check_order(DEFAULT_CURVE_ORDER if order is None else order)
        return ("a0", *(f"{p}{i}" for i in range(1, n + 1) for p in "ab"), "w")
    if model == "poly":
        d = check_order(DEFAULT_POLY_DEGREE if order is None else order, "degree")
        if d > 9:
            raise ValueError("poly degree above 9 has no MATLAB name (pIJ with single digits)")
        return tuple(f"p{i}{j}" for i, j in poly_exponents(d))
    raise ValueError(f"unknown model {model!r}; expected one of {tuple(FIT_FAMILIES)}")


def curve_order(model: str, n_coefficients: int) -> int:
    """The order of a curve fit with ``n_coefficients`` coefficients (the inverse of
    :func:`coefficient_names`)."""
    if model in ("gauss", "sin"):
        if n_coefficients < 3 or n_coefficients % 3:
            raise ValueError(f"{model} needs 3*order coefficients, got {n_coefficients}")
        return n_coefficients // 3
    if model == "fourier":
        if n_coefficients < 4 or n_coefficients % 2:
            raise ValueError(f"fourier needs 2*order + 2 coefficients, got {n_coefficients}")
        return (n_coefficients - 2) // 2
    raise ValueError(f"unknown curve model {model!r}; expected one of {CURVE_FAMILIES}")


@dataclass(frozen=True)
class Vector:
    """A feature vector of Table 4.3: ``size_class``, ``symmetry``, one curve fit per descriptor
    (``curve_of``, in descriptor order) and the Poly(5,5) coefficients."""

    name: str
    label: str
    short: str
    curve_of: dict[str, str]


VECTORS: dict[str, Vector] = {
    v.name: v
    for v in (
        Vector("fourier_polynomial", "Fourier–Polynomial", "FP", {d: "fourier" for d in DESCRIPTORS}),
        Vector(
            "gaussian_sinusoid_polynomial",
            "Gaussian–Sinusoid–Polynomial",
            "GSP",
            {name: d.fit_families[0] for name, d in DESCRIPTORS.items()},
        ),
    )
}
VECTOR_NAMES: tuple[str, ...] = tuple(VECTORS)


@dataclass(frozen=True)
class BeyondVector:
    """A feature vector beyond the dissertation (the recognizer's candidates, never the
    study's): ``size_class``, ``symmetry``, the per-object histograms named by ``histograms``
    and the Poly(5,5) coefficients, laid out like the vectors of Table 4.3."""

    name: str
    label: str
    short: str
    histograms: str


#: The vectors beyond the text. ``histogram_polynomial``: the ten shape distributions' own
#: histograms instead of their fitted curves; ``ensemble_polynomial``: the ESF-style shape
#: functions split by the surface (:mod:`cloudsig.features.shape_functions`); ``view_polynomial``:
#: the occupancy and depth images on the principal planes (:mod:`cloudsig.features.views`),
#: in place of histograms. Any vectors joined
#: by ``+`` (``fourier_polynomial+ensemble_polynomial``) are a candidate too: their attributes
#: in order, each name once.
BEYOND_VECTORS: dict[str, BeyondVector] = {
    v.name: v
    for v in (
        BeyondVector("histogram_polynomial", "Histogram–Polynomial (beyond the text)", "HP", "descriptors"),
        BeyondVector("ensemble_polynomial", "Ensemble-of-shape-functions–Polynomial (beyond the text)", "EP",
                     "shape_functions"),
        BeyondVector("view_polynomial", "Views–Polynomial (beyond the text)", "VP", "views"),
    )
}

#: The separator of joined vectors' names.
JOIN = "+"


#: The mark of a part computed at another population and bin count than the run's:
#: ``fourier_polynomial:rate2_bins32`` is the Fourier-Polynomial vector whose ten distributions
#: were drawn with 2 N tuples and binned at 32 bins (a recognizer candidate, docs/deviations.md).
AT = ":"


def setting_name(sampling_rate: float, bins: int) -> str:
    """The name of one population and bin count (a file name and a vector qualifier): ``rate0.5_bins64``."""
    return f"rate{float(sampling_rate):g}_bins{int(bins)}"


def parse_setting(name: str) -> tuple[float, int]:
    """Inverse of :func:`setting_name`.

    Raises
    ------
    ValueError
        A name that is not ``rate<r>_bins<b>`` with a positive rate and at least two bins.
    """
    rate, _, bins = name.partition("_")
    try:
        if not (rate.startswith("rate") and bins.startswith("bins")):
            raise ValueError
        sampling_rate, count = float(rate[4:]), int(bins[4:])
        if not (sampling_rate > 0 and count >= 2):
            raise ValueError
    except ValueError:
        raise ValueError(f"not a population setting: {name!r} (expected rate<r>_bins<b>, "
                         "a positive rate and at least 2 bins)") from None
    return sampling_rate, count


def depends_on_distributions(vector: str) -> bool:
    """Whether a (single, unqualified) vector's attributes change with the shape distributions'
    population and bins: the study vectors' fits and the raw histograms do, the shape functions
    and the views do not."""
    return vector in VECTORS or (vector in BEYOND_VECTORS and BEYOND_VECTORS[vector].histograms == "descriptors")


def part_setting(part: str) -> tuple[str, str | None]:
    """A part's vector and its population setting (None: the run's own)."""
    vector, mark, setting = part.partition(AT)
    return vector, (setting if mark else None)


def vector_parts(name: str) -> tuple[str, ...]:
    """The known vectors a (possibly joined) vector name is made of, each with its setting mark
    when it has one (:data:`AT`).

    Raises
    ------
    ValueError
        A part that is neither a study vector nor one beyond the text, a part named twice, a bad
        setting, or a setting on a vector that does not depend on the distributions.
    """
    parts = tuple(name.split(JOIN))
    known = sorted([*VECTORS, *BEYOND_VECTORS])
    for part in parts:
        vector, setting = part_setting(part)
        if vector not in VECTORS and vector not in BEYOND_VECTORS:
            break
        if setting is not None:
            parse_setting(setting)
            if not depends_on_distributions(vector):
                raise ValueError(f"{part!r} in {name!r}: {vector} does not depend on the shape distributions, "
                                 "so it has no population setting")
    else:
        if len(set(parts)) == len(parts):
            return parts
    raise ValueError(f"unknown or repeated vector in {name!r}; join with '{JOIN}' any of {known}"
                     f" (each may be marked '{AT}rate<r>_bins<b>')")


def vector_settings(name: str) -> list[str]:
    """The population settings a vector's parts are marked with, each once, in order."""
    return list(dict.fromkeys(s for s in (part_setting(p)[1] for p in vector_parts(name)) if s is not None))


def at_setting(name: str, setting: str) -> str | None:
    """``name`` with every part that depends on the distributions computed at ``setting``
    (``fourier_polynomial+view_polynomial`` -> ``fourier_polynomial:rate2_bins32+view_polynomial``);
    None when no part depends on them (the vector would be the same)."""
    parse_setting(setting)
    parts = [part_setting(p) for p in vector_parts(name)]
    if not any(depends_on_distributions(v) for v, _ in parts):
        return None
    return JOIN.join(f"{v}{AT}{setting}" if depends_on_distributions(v) else v for v, _ in parts)


def vector_label(name: str) -> str:
    """A (possibly joined) vector's short label: ``FP``, ``EP``, ``FP+EP``, ``FP:rate2_bins32``."""
    labels = []
    for part in vector_parts(name):
        vector, setting = part_setting(part)
        short = VECTORS[vector].short if vector in VECTORS else BEYOND_VECTORS[vector].short
        labels.append(short if setting is None else f"{short}{AT}{setting}")
    return JOIN.join(labels)


@dataclass(frozen=True)
class Group:
    """An attribute group of Section 5.3.2: the descriptors (or single attributes) it holds."""

    name: str
    label: str
    members: tuple[str, ...]


def _descriptor_group(name: str) -> Group:
    members = tuple(d for d, desc in DESCRIPTORS.items() if desc.group == name)
    return Group(name, f"{name} ({', '.join(members)})", members)


#: The eight attribute groups of Section 5.3.2, in the dissertation's order. ``poly`` stands for
#: the Poly(5,5) coefficients.
GROUPS: dict[str, Group] = {
    g.name: g
    for g in (
        Group("size_class", "size class", ("size_class",)),
        Group("symmetry", "symmetry", ("symmetry",)),
        *(_descriptor_group(name) for name in ("distance", "angle", "torsion", "area", "volume")),
        Group("polynomial", "Poly(5,5) surface", ("poly",)),
    )
}
GROUP_NAMES: tuple[str, ...] = tuple(GROUPS)


def descriptor_group(descriptor: str) -> str:
    """The Section 5.3.2 group of a descriptor (``D1`` -> ``distance``)."""
    return DESCRIPTORS[descriptor].group

"""The per-object feature pipeline of Figure 4.1: bounding box → size class → normalization →
shape distributions, their fits, the Poly(5,5) surface and the degree of symmetry.

Every descriptor draws from its own random stream, seeded by the object seed and the
descriptor's position in :data:`cloudsig.features.distributions.DESCRIPTORS`, so a descriptor computed
alone (a partial re-run after one descriptor's parameters changed) is identical to the same
descriptor computed in a full run. Computed descriptors are cached under a key that hashes
everything they depend on (cloud content, normalization, their own parameters, the seed and a
digest of the source of the modules that compute features, :func:`cloudsig.provenance.code_digest`),
so an edit to, say, the fitting code invalidates every cached fit; a cache hit skips the sampling
and the fits.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.atomic import atomic_write_text
from cloudsig.catalog.descriptors import DESCRIPTORS as CATALOG_DESCRIPTORS
from cloudsig.catalog.descriptors import VECTORS as CATALOG_VECTORS
from cloudsig.features.distributions import DESCRIPTORS, population_size, shape_distributions
from cloudsig.features.geometry import bbox_volume_cm3, bounding_box, normalize, size_class
from cloudsig.provenance import code_digest

#: Which approximation functions quantize which descriptor (4.3.5, Appendix A): Gaussian for
#: distance, area and volume; Sinusoid for angle and torsion; Fourier for all ten.
CURVE_MODELS: dict[str, tuple[str, ...]] = {name: d.fit_families for name, d in CATALOG_DESCRIPTORS.items()}

#: The two feature vectors of Table 4.3 and the curve model each takes per descriptor.
VECTORS: dict[str, dict[str, str]] = {name: dict(v.curve_of) for name, v in CATALOG_VECTORS.items()}


#: The configuration sections every feature depends on (the feature stage's parameters).
FEATURE_SECTIONS = ("normalization", "size_classes", "descriptors", "fits", "symmetry")

#: Sections beyond the dissertation, part of the feature parameters only when enabled (so a run
#: without them makes the same documents as before they existed).
OPTIONAL_FEATURE_SECTIONS = ("shape_functions", "views")


def feature_params(config: Mapping[str, Any]) -> dict[str, Any]:
    """The feature-stage parameters of a workflow configuration (copies of its sections), with
    each optional section (:data:`OPTIONAL_FEATURE_SECTIONS`) whose ``enabled`` is true."""
    import copy

    params = {key: copy.deepcopy(config[key]) for key in FEATURE_SECTIONS}
    for key in OPTIONAL_FEATURE_SECTIONS:
        section = config.get(key) or {}
        if section.get("enabled"):
            params[key] = copy.deepcopy(dict(section))
    return params


def fit_style(params: Mapping[str, Any]) -> str:
    """The fit style of feature parameters ``params`` (``fits.style``; ``well_posed`` when the
    section predates the setting): the default well-posed gauss8 and sin8, or ``matlab``, the
    text's own free fits (Section 4.3.5, Appendix A; :func:`cloudsig.features.fitting.curve_fitters`)."""
    return str(params["fits"].get("style", "well_posed"))


def stored_digits(params: Mapping[str, Any]) -> int | None:
    """Significant digits of every stored feature value (``fits.stored_digits``; ``None``, full
    precision, when the section predates the setting): :mod:`cloudsig.precision`."""
    digits = params["fits"].get("stored_digits")
    return None if digits is None else int(digits)


def descriptor_seed(object_seed: int, descriptor: str) -> np.random.Generator:
    """The random stream of one descriptor of one object (independent of the other nine)."""
    return np.random.default_rng([int(object_seed), DESCRIPTORS.index(descriptor)])


def cache_key(payload: Mapping[str, Any]) -> str:
    """A short, stable hash of a JSON-serializable payload."""
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.blake2b(text.encode(), digest_size=10).hexdigest()


def points_digest(points: NDArray[np.float64]) -> str:
    """Content hash of a point array (its exact float64 bytes)."""
    return hashlib.blake2b(np.ascontiguousarray(points, dtype=np.float64).tobytes(), digest_size=16).hexdigest()


def compute_descriptor(
    normalized: NDArray[np.float64],
    descriptor: str,
    descriptor_params: Mapping[str, Any],
    fit_order: int,
    cube_side: float,
    object_seed: int,
    source: str = "",
    style: str = "well_posed",
    digits: int | None = None,
) -> dict[str, Any]:
    """One shape distribution and its curve fits, as a JSON-ready dict.

    x of every fit is the bin centre in the descriptor's own units (cube sides for D, Ar, V;
    radians for A, T); y is the probability per bin. ``style`` is the fit style
    (:func:`fit_style`); ``digits`` the significant digits the fits are stored with
    (:func:`stored_digits`).
    """
    bins = int(descriptor_params["bins"])
    return compute_descriptor_bins(
        normalized, descriptor, float(descriptor_params["sampling_rate"]), (bins,), fit_order,
        cube_side, object_seed, source, style, digits,
    )[bins]


def compute_descriptor_bins(
    normalized: NDArray[np.float64],
    descriptor: str,
    sampling_rate: float,
    bins: Sequence[int],
    fit_order: int,
    cube_side: float,
    object_seed: int,
    source: str = "",
    style: str = "well_posed",
    digits: int | None = None,
) -> dict[int, dict[str, Any]]:
    """:func:`compute_descriptor` at several bin counts of one population: the tuples are drawn
    once (:func:`~cloudsig.features.distributions.shape_distributions`) and each bin count's
    entry is exactly the one :func:`compute_descriptor` makes with that count. Each entry's
    ``timings_s.distribution`` is the shared sampling's time (what that setting alone costs)."""
    from cloudsig.features import fitting

    start = time.perf_counter()
    population = population_size(len(normalized), float(sampling_rate))
    hists = shape_distributions(
        normalized, descriptor, population=population, bins=[int(b) for b in bins],
        rng=descriptor_seed(object_seed, descriptor), cube_side=cube_side, source=source,
    )
    sampling = time.perf_counter() - start
    entries: dict[int, dict[str, Any]] = {}
    for hist in hists:
        fits: dict[str, Any] = {}
        fit_times: dict[str, float] = {}
        for model in CURVE_MODELS[descriptor]:
            t0 = time.perf_counter()
            fit = fitting.fit_curve_batch(model, hist.centers, hist.probabilities[None, :], fit_order, style)[0]
            fits[model] = fit.rounded(digits).to_dict()
            fit_times[model] = time.perf_counter() - t0
        entries[int(hist.probabilities.size)] = {
            "histogram": {
                "edges": hist.edges.tolist(),
                "probabilities": hist.probabilities.tolist(),
                "n_samples": int(hist.n_samples),
                "n_dropped": int(hist.n_dropped),
            },
            "population": population,
            "fits": fits,
            "timings_s": {"distribution": sampling, **{f"fit_{m}": t for m, t in fit_times.items()}},
        }
    return entries


def _entry_digest(entry: Mapping[str, Any]) -> str:
    return hashlib.sha256(json.dumps(entry, sort_keys=True).encode("utf-8")).hexdigest()


def _write_cached(path: Path, key: str, entry: Mapping[str, Any]) -> None:
    """A cache entry with its key and the SHA-256 of its content (checked when it is read)."""
    atomic_write_text(path, json.dumps({"key": key, "sha256": _entry_digest(entry), "entry": entry}))


def _load_cached(path: Path, key: str) -> dict[str, Any] | None:
    """The cached entry at ``path``, or None when there is none or it cannot be trusted: not
    JSON (truncated), another key, or content whose digest is not the recorded one (edited by
    hand). An untrusted entry is recomputed and overwritten, never used."""
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(record, dict) or record.get("key") != key or not isinstance(record.get("entry"), dict):
        return None
    entry = record["entry"]
    return entry if record.get("sha256") == _entry_digest(entry) else None


def extract_features(
    points: NDArray[np.float64],
    params: Mapping[str, Any],
    object_seed: int,
    cache_dir: str | Path | None = None,
    source: str = "",
) -> dict[str, Any]:
    """All features of one object (Figure 4.1), as the per-object JSON document.

    ``params`` holds ``normalization`` (cube_side, align), ``size_classes`` (thresholds_cm3),
    ``descriptors`` (per descriptor: sampling_rate, bins), ``fits`` (order, poly_degree and
    optionally style, :func:`fit_style`) and ``symmetry`` (sphere_fraction, rotation_deg, n_rotations), and beyond the dissertation, when
    present, ``shape_functions`` (n_triples, grid, bins:
    :mod:`cloudsig.features.shape_functions`) and ``views`` (grid: :mod:`cloudsig.features.views`).
    ``points`` are in metres.
    """
    from cloudsig.features.fitting import fit_poly_surface
    from cloudsig.features.symmetry import degree_of_symmetry
    from cloudsig.precision import stored_value

    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    bbox_m = bounding_box(points)
    volume = bbox_volume_cm3(bbox_m)
    size = size_class(volume, tuple(params["size_classes"]["thresholds_cm3"]))
    norm = params["normalization"]
    normalized = normalize(points, cube_side=float(norm["cube_side"]), align=str(norm["align"]), source=source)
    timings["normalization"] = time.perf_counter() - t0

    digest = points_digest(points)
    style = fit_style(params)
    digits = stored_digits(params)
    descriptors: dict[str, Any] = {}
    for descriptor in DESCRIPTORS:
        dparams = dict(params["descriptors"][descriptor])
        key = cache_key(
            {
                "cloud": digest,
                "normalization": norm,
                "descriptor": descriptor,
                "params": dparams,
                "fit_order": params["fits"]["order"],
                "fit_style": style,
                "stored_digits": digits,
                "seed": int(object_seed),
                "code": code_digest("features"),
            }
        )
        cached_path = Path(cache_dir) / f"{descriptor}-{key}.json" if cache_dir is not None else None
        entry = _load_cached(cached_path, key) if cached_path is not None and cached_path.exists() else None
        computed = entry is None
        if entry is None:
            entry = compute_descriptor(
                normalized, descriptor, dparams, int(params["fits"]["order"]),
                float(norm["cube_side"]), object_seed, source, style, digits,
            )
            if cached_path is not None:
                _write_cached(cached_path, key, entry)
        descriptors[descriptor] = {**entry, "params": dparams, "cache_key": key, "computed": computed}

    t0 = time.perf_counter()
    poly = fit_poly_surface(normalized, degree=int(params["fits"]["poly_degree"])).rounded(digits)
    timings["poly_surface"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    sym = params["symmetry"]
    symmetry = degree_of_symmetry(
        normalized,
        sphere_fraction=float(sym["sphere_fraction"]),
        rotation_deg=float(sym["rotation_deg"]),
        n_rotations=int(sym["n_rotations"]),
    )
    timings["symmetry"] = time.perf_counter() - t0
    extra: dict[str, Any] = {}
    if "shape_functions" in params:  # beyond the dissertation: the inside/outside/mixed split
        from cloudsig.features.shape_functions import shape_function_document

        t0 = time.perf_counter()
        extra["shape_functions"] = shape_function_document(
            normalized, params["shape_functions"], object_seed, float(norm["cube_side"]), digits,
        )
        timings["shape_functions"] = time.perf_counter() - t0
    if "views" in params:  # beyond the dissertation: where the mass lies, on the principal planes
        from cloudsig.features.views import view_document

        t0 = time.perf_counter()
        extra["views"] = view_document(normalized, params["views"], digits)
        timings["views"] = time.perf_counter() - t0
    return {
        "n_points": int(len(points)),
        "bounding_box_mm": (np.asarray(bbox_m) * 1000.0).tolist(),
        "bbox_volume_cm3": float(volume),
        "size_class": size,
        "symmetry": stored_value(float(symmetry), digits),
        "descriptors": descriptors,
        "poly_surface": poly.to_dict(),
        **extra,
        "timings_s": timings,
        "cloud_digest": digest,
    }


def feature_digests(features: Mapping[str, Any]) -> dict[str, str]:
    """Short digests of what an object's features store, one per part: the cloud, the size
    class, the degree of symmetry, the Poly(5,5) surface and every descriptor's histogram and
    fits (``D1.histogram``, ``D1.gauss``, ...). Two machines that store the same features give
    the same digests; a part that differs is named by its key (``tests/golden``)."""
    parts: dict[str, Any] = {
        "cloud": features["cloud_digest"],
        "size_class": features["size_class"],
        "symmetry": features["symmetry"],
        "poly": features["poly_surface"]["coefficients"],
    }
    for name, entry in features["descriptors"].items():
        parts[f"{name}.histogram"] = entry["histogram"]["probabilities"]
        for model, fit in entry["fits"].items():
            parts[f"{name}.{model}"] = [fit["coefficients"], fit["r2"], fit["rmse"]]
    return {key: cache_key({"value": value}) for key, value in sorted(parts.items())}


def read_feature_document(path: str | Path) -> dict[str, Any]:
    """One object's feature document, as the features stage writes it: ``object_id``, ``label``,
    ``split``, ``parameters`` and ``features`` (the output of :func:`extract_features`), or, for
    an object left out in skip mode, ``excluded`` (the reason) instead of ``features``.

    Raises
    ------
    BadInputError
        Naming the file, when it is not a JSON object.
    """
    from cloudsig.errors import BadInputError

    try:
        document = json.loads(Path(path).read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise BadInputError(str(path), f"not a feature document: {error}") from None
    if not isinstance(document, dict):
        raise BadInputError(str(path), "not a feature document: not a JSON object")
    return document


def failed_fits(features: Mapping[str, Any], vector: str) -> list[str]:
    """Descriptors (and ``poly``) whose fit for ``vector`` did not succeed, with their status."""
    bad = [
        f"{d}.{model}: {features['descriptors'][d]['fits'][model]['status']}"
        for d, model in VECTORS[vector].items()
        if features["descriptors"][d]["fits"][model]["status"] == "failed"
    ]
    if features["poly_surface"]["status"] == "failed":
        bad.append("poly: failed")
    return bad

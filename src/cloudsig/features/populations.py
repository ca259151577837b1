"""The ten shape distributions at another population and bin count than the run's.

The dissertation fixes the population at 50 % of the points (4.3.5) and gives no bin count; the
population x bins ablation measures both, and the recognizer may choose among them
(``recognizer.populations``). Both re-compute an object's ten descriptors here, exactly as the
feature stage computes them at that setting: the same normalization, the same object seed, the
tuples drawn once per descriptor and binned at every count asked for
(:func:`cloudsig.features.extraction.compute_descriptor_bins`). A setting equal to the run's
therefore reproduces its descriptors exactly.

A feature document carries descriptors at other settings under ``features["populations"]``
(setting name -> descriptors); a vector part marked with a setting
(:data:`cloudsig.catalog.descriptors.AT`) reads them (:mod:`cloudsig.features.matrices`).
"""

from __future__ import annotations

import copy
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.catalog.descriptors import parse_setting, setting_name

__all__ = [
    "POPULATIONS_KEY",
    "at_population",
    "attach_population",
    "merged_populations",
    "descriptors_at_population",
    "uniform_setting",
    "with_population",
    "with_setting",
]

#: The key of a feature document's ``features`` that holds descriptors at other settings.
POPULATIONS_KEY = "populations"


def uniform_setting(params: Mapping[str, Any]) -> str | None:
    """The setting name of feature parameters whose descriptors all share one population and
    bin count (the run's own setting); None when they differ."""
    found = {(float(d["sampling_rate"]), int(d["bins"])) for d in params["descriptors"].values()}
    return setting_name(*found.pop()) if len(found) == 1 else None


def with_setting(params: Mapping[str, Any], sampling_rate: float, bins: int) -> dict[str, Any]:
    """Feature parameters with every descriptor's ``sampling_rate`` and ``bins`` replaced."""
    changed = copy.deepcopy(dict(params))
    for descriptor in changed["descriptors"]:
        changed["descriptors"][descriptor] = {"sampling_rate": float(sampling_rate), "bins": int(bins)}
    return changed


def descriptors_at_population(
    points: NDArray[np.float64],
    params: Mapping[str, Any],
    sampling_rate: float,
    bins: Sequence[int],
    object_seed: int,
) -> dict[int, tuple[dict[str, Any], float]]:
    """An object's ten descriptors (histogram and curve fits each) at one population
    (``sampling_rate`` tuples per point) for each bin count of ``bins``, with the seconds each
    setting costs: the shared normalization and sampling plus that count's fits.

    ``points`` is the object's cloud as the feature stage reads it, ``params`` the run's feature
    parameters (normalization, fit order and style, stored digits) and ``object_seed`` the seed
    its features were made with.
    """
    from cloudsig.features.distributions import DESCRIPTORS
    from cloudsig.features.extraction import compute_descriptor_bins, fit_style, stored_digits
    from cloudsig.features.geometry import normalize

    start = time.perf_counter()
    norm = params["normalization"]
    normalized = normalize(points, cube_side=float(norm["cube_side"]), align=str(norm["align"]))
    shared = time.perf_counter() - start
    per_bins: dict[int, dict[str, Any]] = {int(b): {} for b in bins}
    seconds = {int(b): shared for b in bins}
    for descriptor in DESCRIPTORS:
        entries = compute_descriptor_bins(
            normalized, descriptor, sampling_rate, list(per_bins), int(params["fits"]["order"]),
            float(norm["cube_side"]), object_seed, style=fit_style(params), digits=stored_digits(params),
        )
        for b, entry in entries.items():
            per_bins[b][descriptor] = entry
            seconds[b] += sum(entry["timings_s"].values())
    return {b: (descriptors, seconds[b]) for b, descriptors in per_bins.items()}


def with_population(document: Mapping[str, Any], setting: str, descriptors: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of a feature document that also holds ``descriptors`` at ``setting``."""
    parse_setting(setting)
    features = dict(document["features"])
    features[POPULATIONS_KEY] = {**dict(features.get(POPULATIONS_KEY) or {}), setting: dict(descriptors)}
    return {**document, "features": features}


def at_population(features: Mapping[str, Any], setting: str | None) -> Mapping[str, Any]:
    """An object's features as a vector part at ``setting`` reads them: its own for None, else
    its descriptors at that setting in place of the run's.

    Raises
    ------
    CloudsigError
        The document holds no descriptors at ``setting`` (its population was not computed).
    """
    from cloudsig.errors import CloudsigError

    if setting is None:
        return features
    held = features.get(POPULATIONS_KEY) or {}
    if setting not in held:
        raise CloudsigError(f"the features hold no descriptors at {setting} "
                            f"(computed: {', '.join(sorted(held)) or 'none'})")
    return {**features, "descriptors": held[setting]}


def attach_population(documents: Sequence[Mapping[str, Any]], population: Mapping[str, Any],
                      source: str) -> list[dict[str, Any]]:
    """The documents, each with its descriptors at one population setting attached from
    ``population`` (a recognizer_population result: ``setting`` and ``descriptors`` by object
    id, read from ``source``).

    Raises
    ------
    CloudsigError
        An object of ``documents`` that ``population`` has no descriptors for.
    """
    from cloudsig.errors import CloudsigError

    held = population["descriptors"]
    missing = [str(d["object_id"]) for d in documents if d["object_id"] not in held]
    if missing:
        raise CloudsigError(f"{source}: no descriptors at {population['setting']} for {len(missing)} "
                            f"objects (first {missing[0]}); its recognizer_population job ran on other objects")
    return [with_population(d, str(population["setting"]), held[d["object_id"]]) for d in documents]


def merged_populations(parts: Sequence[tuple[str, Mapping[str, Any]]]) -> dict[str, dict[str, Any]]:
    """Batches' recognizer_population results, ``(source, result)`` each, merged by setting:
    setting -> ``{"setting", "descriptors"}`` holding every batch's objects.

    Raises
    ------
    CloudsigError
        An object in two batches' results of one setting.
    """
    from cloudsig.errors import CloudsigError

    merged: dict[str, dict[str, Any]] = {}
    for source, part in parts:
        setting = str(part["setting"])
        held = merged.setdefault(setting, {"setting": setting, "descriptors": {}})["descriptors"]
        twice = sorted(set(held) & set(part["descriptors"]))
        if twice:
            raise CloudsigError(f"{source}: object {twice[0]} is in another batch's descriptors at {setting} too")
        held.update(part["descriptors"])
    return merged

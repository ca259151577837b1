"""Which figures and tables exist, their dissertation numbers, file names and labels.

The numbering follows the dissertation: Figures 3.1-3.3 (Chapter 3), 4.2-4.6 (views of the five
example objects), 4.8-4.58 (the ten distributions of the five objects; 4.28 is the torsion
definition sketch, so T1 starts at 4.29), 4.59-4.63 (Poly(5,5) surfaces), 4.64-4.66 (symmetry),
5.1-5.17 (Chapter 5). Figures beyond the dissertation are numbered ``X.n``. Everything here is
pure Python, so the workflow can compute its targets when the Snakefile is parsed.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

from cloudsig.features.distributions import DESCRIPTORS

__all__ = [
    "CLASS_FAMILIES",
    "GROUP_LABELS",
    "MODEL_FAMILIES",
    "MODEL_LABELS",
    "VECTOR_LABELS",
    "VECTOR_SHORT",
    "class_order",
    "distribution_number",
    "example_number",
    "example_objects",
    "example_stem",
    "figure_stem",
    "impact_figures",
    "model_figures",
    "present_families",
]

#: Display names of the twelve models of Section 5.2.
MODEL_LABELS: dict[str, str] = {
    "tree": "decision tree",
    "mlp": "neural network",
    "forest": "random forest",
    "bagging_tree": "bagging: trees",
    "bagging_mlp": "bagging: neural nets",
    "bagging_forest": "bagging: random forests",
    "boosting_tree": "boosting: trees",
    "boosting_mlp": "boosting: neural nets",
    "boosting_forest": "boosting: random forests",
    "stacking_tree": "stacking: tree meta",
    "stacking_mlp": "stacking: neural-net meta",
    "stacking_forest": "stacking: forest meta",
}

#: Model families of Section 5.2: primitive (5.2.1) and the three ensembles (5.2.2).
MODEL_FAMILIES: dict[str, tuple[str, ...]] = {
    "primitive": ("tree", "mlp", "forest"),
    "bagging": ("bagging_tree", "bagging_mlp", "bagging_forest"),
    "boosting": ("boosting_tree", "boosting_mlp", "boosting_forest"),
    "stacking": ("stacking_tree", "stacking_mlp", "stacking_forest"),
}

VECTOR_LABELS: dict[str, str] = {
    "fourier_polynomial": "Fourier–Polynomial",
    "gaussian_sinusoid_polynomial": "Gaussian–Sinusoid–Polynomial",
}
VECTOR_SHORT: dict[str, str] = {"fourier_polynomial": "FP", "gaussian_sinusoid_polynomial": "GSP"}

#: The eight attribute groups of Section 5.3.2 and their display names.
GROUP_LABELS: dict[str, str] = {
    "size_class": "size class",
    "symmetry": "symmetry",
    "distance": "distance (D1, D2)",
    "angle": "angle (A1, A2)",
    "torsion": "torsion (T1, T2)",
    "area": "area (Ar1, Ar2)",
    "volume": "volume (V1, V2)",
    "polynomial": "Poly(5,5) surface",
}

#: The generator's families of confusable classes (cloudsig.data.generator), in display order.
CLASS_FAMILIES: dict[str, tuple[str, ...]] = {
    "vehicles": ("car", "sport_car", "truck", "mixer_truck"),
    "seating": ("chair", "armchair", "office_chair", "sofa", "lounge", "ottoman", "bench"),
    "footwear": ("shoe", "boot", "slipper", "wedge_shoe"),
    "vessels": ("coffee_cup", "mug", "sugar_bowl"),
    "containers": (
        "glass_bottle", "plastic_bottle", "wine_container", "spray_can",
        "beverage_can", "barrel", "oil_tank", "garbage_can",
    ),
}


def class_order(labels: Iterable[str], synthetic: bool = True) -> list[str]:
    """Labels ordered so that confusable classes sit together.

    For the embedded (synthetic) dataset: the generator's families in :data:`CLASS_FAMILIES`
    order, then the remaining classes alphabetically. Otherwise alphabetical.
    """
    present = sorted(set(str(label) for label in labels))
    if not synthetic:
        return present
    ordered = [c for family in CLASS_FAMILIES.values() for c in family if c in present]
    return ordered + [c for c in present if c not in set(ordered)]


def family_boundaries(ordered: Sequence[str]) -> list[tuple[str, int, int]]:
    """``(family, first index, last index + 1)`` of each family block present in ``ordered``."""
    out = []
    position = {c: i for i, c in enumerate(ordered)}
    for family, members in CLASS_FAMILIES.items():
        idx = sorted(position[c] for c in members if c in position)
        if idx:
            out.append((family, idx[0], idx[-1] + 1))
    return out


def example_objects(
    rows: Iterable[tuple[str, str]], classes: Sequence[str], limit: int = 5
) -> list[tuple[int, str, str]]:
    """The Chapter 4 example objects: ``(position, class, object_id)``.

    ``rows`` are ``(object_id, class)``; the first object (sorted by id) of each configured
    class present is used, at the class's position in ``classes`` (so a missing class leaves its
    figure number unused). If none of the configured classes is present (a small or foreign
    dataset), the first ``limit`` classes present (alphabetically) are used instead.
    """
    first: dict[str, str] = {}
    for object_id, class_name in sorted(rows):
        first.setdefault(str(class_name), str(object_id))
    chosen = [(i, c, first[c]) for i, c in enumerate(classes) if c in first]
    if not chosen:
        chosen = [(i, c, first[c]) for i, c in enumerate(sorted(first)[:limit])]
    return chosen


def distribution_number(descriptor: str, position: int) -> int:
    """Minor figure number (Chapter 4) of ``descriptor`` for the example at ``position`` (0-4).

    D1 4.8-4.12, D2 4.13-4.17, A1 4.18-4.22, A2 4.23-4.27, T1 4.29-4.33, ..., V2 4.54-4.58.
    """
    i = DESCRIPTORS.index(descriptor)
    return (8 if i < 4 else 9) + 5 * i + position


def example_number(family: str, position: int, descriptor: str | None = None) -> str:
    """Dissertation number of an example object's figure: ``"4.2"`` .. ``"4.63"``.

    ``family`` is ``views`` (4.2-4.6), ``distribution`` (4.8-4.58, with ``descriptor``) or
    ``poly`` (4.59-4.63); positions beyond the dissertation's five give ``"4.x<k>"``.
    """
    if position > 4:
        return f"4.x{position + 1}"
    if family == "views":
        return f"4.{2 + position}"
    if family == "poly":
        return f"4.{59 + position}"
    if family == "distribution" and descriptor is not None:
        return f"4.{distribution_number(descriptor, position)}"
    raise ValueError(f"unknown example figure family {family!r}")


def example_stem(family: str, position: int, class_name: str, descriptor: str | None = None) -> str:
    """File stem of an example object's figure, e.g. ``results/figures/fig_4_8_D1_boot``."""
    name = {"views": "views", "poly": "poly", "distribution": descriptor}[family]
    return figure_stem(example_number(family, position, descriptor), f"{name}_{class_name}")


def figure_stem(number: str, name: str) -> str:
    """``results/figures/fig_<number with _>_<name>`` (no extension)."""
    return f"results/figures/fig_{number.replace('.', '_')}_{name}"


def present_families(models: Sequence[str]) -> dict[str, list[str]]:
    """Model family -> the configured models of that family (families with none omitted)."""
    out = {f: [m for m in members if m in models] for f, members in MODEL_FAMILIES.items()}
    return {f: v for f, v in out.items() if v}


def model_figures(models: Sequence[str]) -> list[dict[str, object]]:
    """Figures 5.1-5.9 that the configured models can fill: number, name, metric, models, title."""
    fam = present_families(models)
    advanced = [m for f in ("bagging", "boosting", "stacking") for m in fam.get(f, [])]
    everything = [m for m in models]
    specs: list[tuple[str, str, str, list[str], str]] = []
    if fam.get("primitive"):
        specs += [
            ("5.1", "primitive_accuracy", "accuracy", fam["primitive"], "Accuracy of the primitive models"),
            ("5.2", "primitive_roc", "weighted_roc_auc", fam["primitive"],
             "Weighted average ROC area of the primitive models"),
        ]
    for number, family in (("5.3", "bagging"), ("5.4", "boosting"), ("5.5", "stacking")):
        if fam.get(family):
            specs.append((number, f"{family}_accuracy", "accuracy", fam[family], f"Accuracy of the {family} models"))
    if advanced:
        specs += [
            ("5.6", "advanced_accuracy", "accuracy", advanced, "Accuracy of the advanced (ensemble) models"),
            ("5.7", "advanced_roc", "weighted_roc_auc", advanced,
             "Weighted average ROC area of the advanced models"),
        ]
    if everything:
        specs += [
            ("5.8", "all_accuracy", "accuracy", everything, "Accuracy of all models"),
            ("5.9", "all_roc", "weighted_roc_auc", everything, "Weighted average ROC area of all models"),
        ]
    return [
        {"number": n, "name": name, "metric": metric, "models": list(ms), "title": title}
        for n, name, metric, ms, title in specs
    ]


_IMPACT_NUMBERS: dict[tuple[str, str, str], str] = {
    ("subtraction", "fourier_polynomial", "accuracy"): "5.10",
    ("subtraction", "fourier_polynomial", "weighted_roc_auc"): "5.11",
    ("subtraction", "gaussian_sinusoid_polynomial", "accuracy"): "5.12",
    ("subtraction", "gaussian_sinusoid_polynomial", "weighted_roc_auc"): "5.13",
    ("singleton", "fourier_polynomial", "accuracy"): "5.14",
    ("singleton", "fourier_polynomial", "weighted_roc_auc"): "5.15",
    ("singleton", "gaussian_sinusoid_polynomial", "accuracy"): "5.16",
    ("singleton", "gaussian_sinusoid_polynomial", "weighted_roc_auc"): "5.17",
}


def impact_figures(vectors: Sequence[str]) -> list[dict[str, str]]:
    """Figures 5.10-5.17 for the configured vectors: number, name, analysis, vector, metric."""
    out = []
    for (analysis, vector, metric), number in _IMPACT_NUMBERS.items():
        if vector in vectors:
            short = "accuracy" if metric == "accuracy" else "roc"
            out.append({"number": number, "name": f"{analysis}_{short}_{vector}", "analysis": analysis,
                        "vector": vector, "metric": metric})
    return sorted(out, key=lambda s: int(s["number"].split(".")[1]))


def metric_label(metric: str) -> str:
    return {"accuracy": "accuracy (%)", "weighted_roc_auc": "weighted avg. ROC area"}[metric]


def describe(mapping: Mapping[str, str], key: str) -> str:
    """``mapping[key]`` or the key with underscores as spaces."""
    return mapping.get(key, key.replace("_", " "))

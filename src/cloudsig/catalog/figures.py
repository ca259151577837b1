"""The figure and table catalogue: dissertation numbers, file stems, report categories and labels.

The numbering follows the dissertation: Figures 3.1-3.3 (Chapter 3), 4.2-4.6 (views of the five
example objects), 4.8-4.58 (the ten distributions of the five objects; 4.28 is the torsion
definition sketch, so T1 starts at 4.29), 4.59-4.63 (Poly(5,5) surfaces), 4.64-4.66 (symmetry),
5.1-5.17 (Chapter 5); Tables 3.1, 4.1, 4.2, 4.3 and 5.1. Figures beyond the dissertation are
numbered ``X.n``. A figure's number lives only here: the rules, the targets, the report labels
and the titles the scripts draw all take it from this module, and each report caption is named by
the figure's stable key (``workflow/report/<key>.rst``), not by its number. Everything here is
pure Python, so the workflow computes its targets when the Snakefile is parsed.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from cloudsig.catalog.descriptors import DESCRIPTORS, GROUPS, VECTORS
from cloudsig.catalog.layout import RESULTS, Layout
from cloudsig.catalog.models import MODEL_FAMILIES, MODELS

__all__ = [
    "CLASS_FAMILIES",
    "CONFUSION_NUMBER",
    "DISSERTATION_EXAMPLES",
    "FIGURES",
    "GROUP_LABELS",
    "MODEL_FAMILIES",
    "MODEL_LABELS",
    "TABLES",
    "TABLE_EXTS",
    "VECTOR_LABELS",
    "VECTOR_SHORT",
    "Figure",
    "Table",
    "class_order",
    "confusion_stem",
    "distribution_number",
    "example_number",
    "example_objects",
    "example_stem",
    "figure_stem",
    "impact_figures",
    "model_figures",
    "present_families",
]

#: The five example classes of Chapter 4 (Figures 4.2-4.63, Tables 4.1 and 4.2), in the
#: dissertation's order; ``figures.example_objects`` may choose others for the figures.
DISSERTATION_EXAMPLES: tuple[str, ...] = ("boot", "chair", "clip", "glass_bottle", "truck")

#: Display names of the twelve models of Section 5.2.
MODEL_LABELS: dict[str, str] = {name: m.label for name, m in MODELS.items()}
VECTOR_LABELS: dict[str, str] = {name: v.label for name, v in VECTORS.items()}
VECTOR_SHORT: dict[str, str] = {name: v.short for name, v in VECTORS.items()}
#: The eight attribute groups of Section 5.3.2 and their display names.
GROUP_LABELS: dict[str, str] = {name: g.label for name, g in GROUPS.items()}


@dataclass(frozen=True)
class Figure:
    """A figure drawn once per run: its stable key (the report caption's name), dissertation
    number, file name and report category."""

    key: str
    number: str
    name: str
    category: str
    subcategory: str

    def stem(self, layout: Layout = RESULTS) -> str:
        return figure_stem(self.number, self.name, layout)


_DATASET = ("Chapter 3: dataset", "Figures 3.1-3.3")
_SYMMETRY = ("Chapter 4: features", "Figures 4.64-4.66: degree of symmetry")
#: The figures that are not drawn per example object, model or vector.
FIGURES: dict[str, Figure] = {
    f.key: f
    for f in (
        Figure("instances_per_class", "3.1", "instances_per_class", *_DATASET),
        Figure("instances_per_size_class", "3.2", "instances_per_size_class", *_DATASET),
        Figure("instances_per_symmetry", "3.3", "instances_per_symmetry", *_DATASET),
        Figure("symmetry_directions", "4.64", "symmetry_directions", *_SYMMETRY),
        Figure("symmetric_direction", "4.65", "symmetric_direction", *_SYMMETRY),
        Figure("nonsymmetric_direction", "4.66", "nonsymmetric_direction", *_SYMMETRY),
        Figure("invariance", "X.2", "invariance", "Beyond the dissertation", "Invariance"),
    )
}
#: Figure X.1, one per feature vector: the confusion matrix of the vector's best model.
CONFUSION_NUMBER = "X.1"
#: The first figure number of each family of example-object figures (Chapter 4): views
#: 4.2-4.6, Poly(5,5) surfaces 4.59-4.63 (the distributions' numbers are the descriptors').
EXAMPLE_FIRST_FIGURE: dict[str, int] = {"views": 2, "poly": 59}


@dataclass(frozen=True)
class Table:
    """A table of the dissertation: number, file name (written as CSV, Markdown and HTML) and title."""

    key: str
    number: str
    name: str
    title: str

    def stem(self, layout: Layout = RESULTS) -> str:
        return f"{layout.tables}/table_{self.number.replace('.', '_')}_{self.name}"

    @property
    def heading(self) -> str:
        return f"Table {self.number}: {self.title}"


TABLES: dict[str, Table] = {
    t.key: t
    for t in (
        Table("classes", "3.1", "classes", "object classes and number of instances"),
        Table("bounding_boxes", "4.1", "bounding_boxes", "bounding boxes of the example objects"),
        Table("size_classes", "4.2", "size_classes", "size-class thresholds and an example object per class"),
        Table("feature_vectors", "4.3", "feature_vectors", "feature vector specifications"),
        Table("decision_trees", "5.1", "decision_trees", "decision tree specifications"),
    )
}
TABLE_EXTS: tuple[str, ...] = ("csv", "md", "html")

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
    return DESCRIPTORS[descriptor].first_figure + position


def example_number(family: str, position: int, descriptor: str | None = None) -> str:
    """Dissertation number of an example object's figure: ``"4.2"`` .. ``"4.63"``.

    ``family`` is ``views`` (4.2-4.6), ``distribution`` (4.8-4.58, with ``descriptor``) or
    ``poly`` (4.59-4.63); positions beyond the dissertation's five give ``"4.x<k>"``.
    """
    if position > 4:
        return f"4.x{position + 1}"
    if family in EXAMPLE_FIRST_FIGURE:
        return f"4.{EXAMPLE_FIRST_FIGURE[family] + position}"
    if family == "distribution" and descriptor is not None:
        return f"4.{distribution_number(descriptor, position)}"
    raise ValueError(f"unknown example figure family {family!r}")


def example_stem(family: str, position: int, class_name: str, descriptor: str | None = None,
                 layout: Layout = RESULTS) -> str:
    """File stem of an example object's figure, e.g. ``results/figures/fig_4_8_D1_boot``."""
    name = {"views": "views", "poly": "poly", "distribution": descriptor}[family]
    return figure_stem(example_number(family, position, descriptor), f"{name}_{class_name}", layout)


def figure_stem(number: str, name: str, layout: Layout = RESULTS) -> str:
    """``results/figures/fig_<number with _>_<name>`` (no extension)."""
    return f"{layout.figures}/fig_{number.replace('.', '_')}_{name}"


def confusion_stem(vector: str, layout: Layout = RESULTS) -> str:
    """File stem of Figure X.1 for one vector."""
    return figure_stem(CONFUSION_NUMBER, f"confusion_{vector}", layout)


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

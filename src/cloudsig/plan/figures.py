"""The figures and tables of a run: their example objects, their files, their report entries.

Numbers, file stems, report categories and labels come from the figure catalogue
(:mod:`cloudsig.catalog.figures`); the rules' outputs and :func:`figure_targets` are built from
the same functions, so renumbering a figure is one edit there. A file that goes into
``snakemake --report`` is described by a :class:`Reported` entry, which the workflow turns into
Snakemake's ``report()`` flag (the caption's path is the workflow's business).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from cloudsig.catalog import figures as figcat
from cloudsig.catalog.layout import RESULTS, Layout
from cloudsig.catalog.models import MODELS as MODEL_CATALOG

#: ``(position, class)`` of one Chapter 4 example: its position fixes its figure numbers.
Slot = tuple[int, str]


@dataclass(frozen=True)
class Reported:
    """A figure or table file that goes into the report: its caption's key (the caption is
    ``workflow/report/<caption>.rst``), its report category, subcategory and labels."""

    path: str
    caption: str
    category: str | None = None
    subcategory: str | None = None
    labels: dict[str, Any] = field(default_factory=dict)


def figure_style(config: Mapping[str, Any]) -> dict[str, Any]:
    """The style of every figure (``figures.style``): the figure rules' param, so a style
    change re-draws the figures and nothing else."""
    return dict((config.get("figures", {}) or {}).get("style", {}) or {})


def example_classes(config: Mapping[str, Any]) -> list[str]:
    """The classes of the Chapter 4 examples (``figures.example_objects``, else the
    dissertation's five), without repeats."""
    configured = (config.get("figures", {}) or {}).get("example_objects")
    return list(dict.fromkeys(configured or figcat.DISSERTATION_EXAMPLES))


def example_slots(classes: Sequence[str], objects: Mapping[str, Mapping[str, Any]], synthetic: bool) -> list[Slot]:
    """``[(position, class)]`` of the Chapter 4 examples, known when the Snakefile is parsed.

    Synthetic data: the configured classes present in the generator's plan ``objects`` (or,
    when none is, the first classes present). Folder data: every configured class; one absent
    from the manifest gets a placeholder figure that says so.
    """
    if synthetic:
        rows = [(oid, row["class"]) for oid, row in objects.items()]
        return [(p, c) for p, c, _ in figcat.example_objects(rows, classes)]
    return list(enumerate(classes))


def first_object_of(rows: Mapping[str, Mapping[str, Any]], classes: Iterable[str]) -> dict[str, str]:
    """Class -> its first object (by id) in the object table ``rows``, for the classes present."""
    first: dict[str, str] = {}
    for oid, row in sorted(rows.items()):
        first.setdefault(row["class"], oid)
    return {c: first[c] for c in classes if c in first}


def example_objects(rows: Mapping[str, Mapping[str, Any]], slots: Sequence[Slot]) -> dict[str, str]:
    """Example class -> its first object in the object table (classes present only)."""
    return first_object_of(rows, [c for _, c in slots])


def example_inputs(kind: str, examples: Mapping[str, str], layout: Layout = RESULTS) -> dict[str, str]:
    """The clouds (``kind`` ``cloud``) or feature documents (``features``) of the present
    examples, named ``cloud.<class>`` / ``features.<class>``."""
    pattern = layout.cloud if kind == "cloud" else layout.features
    return {f"{kind}.{c}": pattern.format(object=oid) for c, oid in examples.items()}


def example_params(slots: Sequence[Slot], examples: Mapping[str, str]) -> list[dict[str, Any]]:
    """``[{position, class, object_id (None if absent), title}]`` in slot order."""
    return [
        {
            "position": p,
            "class": c,
            "object_id": examples.get(c),
            "title": f"{c.replace('_', ' ')} ({examples[c]})" if c in examples else c.replace("_", " "),
        }
        for p, c in slots
    ]


def symmetry_object(slots: Sequence[Slot], examples: Mapping[str, str], object_ids: Sequence[str]) -> str:
    """The object whose cloud illustrates Figures 4.65 / 4.66: the first example present,
    else the first object of ``object_ids`` (sorted)."""
    for _, c in slots:
        if c in examples:
            return examples[c]
    return object_ids[0]


@dataclass(frozen=True)
class ExampleInputs:
    """The input functions and params of the rules that draw the Chapter 4 examples.

    ``manifest`` returns the object table when asked (in the workflow it waits for the
    manifest checkpoint of a folder dataset, so only the input functions call it, never the
    parse); ``slots`` are :func:`example_slots`. Each method takes Snakemake's ``wildcards``
    and ignores them: the examples are the same for every job.
    """

    manifest: Callable[[], Mapping[str, Mapping[str, Any]]]
    slots: Sequence[Slot]
    layout: Layout = RESULTS

    def objects(self) -> dict[str, str]:
        """Example class -> its first object in the object table (classes present only)."""
        return example_objects(self.manifest(), self.slots)

    def clouds(self, wildcards: object = None) -> dict[str, str]:
        """The present examples' clouds, named ``cloud.<class>``."""
        return example_inputs("cloud", self.objects(), self.layout)

    def features(self, wildcards: object = None) -> dict[str, str]:
        """The present examples' feature documents, named ``features.<class>``."""
        return example_inputs("features", self.objects(), self.layout)

    def clouds_and_features(self, wildcards: object = None) -> dict[str, str]:
        """Both (the Poly(5,5) surfaces are drawn over the cloud)."""
        return {**self.clouds(), **self.features()}

    def params(self, wildcards: object = None) -> list[dict[str, Any]]:
        """:func:`example_params` of the slots."""
        return example_params(self.slots, self.objects())

    def object_ids(self, wildcards: object = None) -> list[str]:
        """The present examples' object ids, in slot order."""
        return list(self.objects().values())

    def symmetry_object(self) -> str:
        """:func:`symmetry_object`: the first example present, else the first object."""
        return symmetry_object(self.slots, self.objects(), sorted(self.manifest()))

    def symmetry_cloud(self, wildcards: object = None) -> str:
        """The cloud of :meth:`symmetry_object`."""
        return self.layout.cloud.format(object=self.symmetry_object())

    def symmetry_features(self, wildcards: object = None) -> str:
        """The feature document of :meth:`symmetry_object`."""
        return self.layout.features.format(object=self.symmetry_object())

    def symmetry_title(self, wildcards: object = None) -> str:
        """``<class> (<object id>)`` of :meth:`symmetry_object`, for the figures' titles."""
        oid = self.symmetry_object()
        return f"{self.manifest()[oid]['class'].replace('_', ' ')} ({oid})"


def summary_inputs(
    vectors: Sequence[str], models: Sequence[str], rows: Mapping[str, Mapping[str, Any]], layout: Layout = RESULTS
) -> dict[str, str]:
    """The result files the reproduction summary reads, named: the run-wide files, per vector
    its files (a catalogue model's only when ``models`` has it) and the feature document of the
    dissertation's example classes present in ``rows``."""
    paths = layout.summary_inputs(vectors, first_object_of(rows, figcat.DISSERTATION_EXAMPLES))
    inputs = {key: paths[key] for key in ("manifest", "summary", "best_models", "invariance")}
    for vector, files in paths["vectors"].items():
        for what, path in files.items():
            model = what.split(".")[0]
            if model not in MODEL_CATALOG or model in models:
                inputs[f"{vector}.{what}"] = path
    for class_name, path in paths["examples"].items():
        inputs[f"example.{class_name}"] = path
    return inputs


def table_names(models: Sequence[str]) -> list[str]:
    """The tables this configuration can fill (Table 5.1 needs the decision tree)."""
    return [key for key in figcat.TABLES if key != "decision_trees" or "tree" in models]


def example_stems(family: str, slots: Sequence[Slot], descriptors: Sequence[str | None] = (None,)) -> list[str]:
    """The file stems of one family of example figures (``views``, ``distribution``, ``poly``)."""
    return [figcat.example_stem(family, p, c, d) for p, c in slots for d in descriptors]


def figure_targets(
    vectors: Sequence[str], models: Sequence[str], slots: Sequence[Slot], descriptors: Sequence[str],
    layout: Layout = RESULTS,
) -> list[str]:
    """Every figure (PNG + PDF) and table (CSV, Markdown, HTML) of this run, the reproduction
    summary and the configuration used."""
    stems = [figure.stem() for figure in figcat.FIGURES.values()]
    stems += example_stems("views", slots) + example_stems("distribution", slots, descriptors)
    stems += example_stems("poly", slots)
    specs = figcat.model_figures(models) + figcat.impact_figures(vectors)
    stems += [figcat.figure_stem(s["number"], s["name"]) for s in specs]
    stems += [figcat.confusion_stem(v) for v in vectors]
    out = [f"{stem}.{ext}" for stem in stems for ext in ("png", "pdf")]
    out += [f"{figcat.TABLES[t].stem()}.{ext}" for t in table_names(models) for ext in figcat.TABLE_EXTS]
    out += [layout.summary(ext) for ext in ("md", "csv", "html")]
    out += [layout.config_used]
    return out


# ------------------------------------------------------------------ the rules' output files


def figure_files(key: str, **labels: Any) -> dict[str, Reported | str]:
    """``{"png": Reported, "pdf": path}`` of one catalogue figure (``figcat.FIGURES[key]``)."""
    figure = figcat.FIGURES[key]
    png = Reported(f"{figure.stem()}.png", key, figure.category, figure.subcategory,
                   {"figure": figure.number, **labels})
    return {"png": png, "pdf": f"{figure.stem()}.pdf"}


def example_files(
    family: str, caption: str, subcategory: str, slots: Sequence[Slot], descriptors: Sequence[str | None] = (None,)
) -> dict[str, list[Reported] | list[str]]:
    """``{"png": [Reported], "pdf": [path]}`` of one family of example figures, one per slot
    (and descriptor), labelled with the figure number and the object's class."""
    png: list[Reported] = []
    pdf: list[str] = []
    for p, c in slots:
        for d in descriptors:
            stem = figcat.example_stem(family, p, c, d)
            labels: dict[str, Any] = {"figure": figcat.example_number(family, p, d), "object": c}
            if d is not None:
                labels["descriptor"] = d
            png.append(Reported(f"{stem}.png", caption, "Chapter 4: features", subcategory, labels))
            pdf.append(f"{stem}.pdf")
    return {"png": png, "pdf": pdf}


def spec_files(
    specs: Sequence[Mapping[str, Any]], caption: str, subcategory: str, label_keys: Sequence[str]
) -> dict[str, list[Reported] | list[str]]:
    """``{"png": [Reported], "pdf": [path]}`` of the Chapter 5 figures of ``specs``
    (:func:`cloudsig.catalog.figures.model_figures` or ``impact_figures``), labelled with the
    figure number and the spec's ``label_keys``."""
    stems = [figcat.figure_stem(s["number"], s["name"]) for s in specs]
    png = [
        Reported(f"{stem}.png", caption, "Chapter 5: learning", subcategory,
                 {"figure": s["number"], **{k: s[k] for k in label_keys}})
        for stem, s in zip(stems, specs)
    ]
    return {"png": png, "pdf": [f"{stem}.pdf" for stem in stems]}


def confusion_files(vectors: Sequence[str]) -> dict[str, list[Reported] | list[str]]:
    """``{"png": [Reported], "pdf": [path]}`` of the confusion matrices, one per vector."""
    png = [
        Reported(f"{figcat.confusion_stem(v)}.png", "confusion", "Beyond the dissertation", "Confusion matrices",
                 {"figure": figcat.CONFUSION_NUMBER, "vector": v})
        for v in vectors
    ]
    return {"png": png, "pdf": [f"{figcat.confusion_stem(v)}.pdf" for v in vectors]}


def table_files(key: str) -> dict[str, Reported | str]:
    """``{ext: path}`` of one catalogue table (``figcat.TABLES[key]``); its HTML goes into
    the report."""
    table = figcat.TABLES[key]
    stem = table.stem()
    return {
        ext: (Reported(f"{stem}.html", f"table_{key}", "Tables", f"Table {table.number}",
                       {"table": table.number, "format": "html"})
              if ext == "html" else f"{stem}.{ext}")
        for ext in figcat.TABLE_EXTS
    }

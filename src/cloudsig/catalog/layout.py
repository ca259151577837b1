"""The layout of a run's ``results/`` folder: one pattern per kind of output.

Patterns hold Snakemake-style wildcards (``{object}``, ``{vector}``, ``{model}``, ...): the
workflow uses them as rule inputs and outputs, and Python code fills them with
:meth:`str.format`. The library itself reads and writes the paths it is given; only this
module, the workflow and the command line's defaults know where a run keeps its files.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["RESULTS", "Layout"]


@dataclass(frozen=True)
class Layout:
    """The files of one run under ``root``, stage by stage (see ``results/README.md``)."""

    root: str = "results"

    def _p(self, relative: str) -> str:
        return f"{self.root}/{relative}"

    # ------------------------------------------------------------------ data (Chapter 3)
    @property
    def manifest(self) -> str:
        return self._p("dataset/manifest.tsv")

    @property
    def excluded(self) -> str:
        return self._p("dataset/excluded.tsv")

    @property
    def mesh(self) -> str:
        return self._p("dataset/meshes/{object}.ply")

    def contact_sheet(self, ext: str) -> str:
        return self._p(f"dataset/contact_sheet.{ext}")

    @property
    def cloud(self) -> str:
        return self._p("clouds/{object}.ply")

    def batch_index(self, folder: str, batch: str, membership: str) -> str:
        """The index of a batch job of ``folder`` (``clouds`` or ``features``), named by the
        batch and the hash of its members (:class:`cloudsig.batches.ObjectBatch`)."""
        return self._p(f"{folder}/batches/{batch}.{membership}.json")

    # ------------------------------------------------------------------ features (Chapter 4)
    @property
    def features(self) -> str:
        return self._p("features/{object}.json")

    @property
    def descriptor_cache(self) -> str:
        return self._p("cache/descriptors")

    @property
    def invariance_object(self) -> str:
        return self._p("reports/invariance/{object}.json")

    @property
    def invariance(self) -> str:
        return self._p("reports/invariance.csv")

    @property
    def stability_part(self) -> str:
        return self._p("reports/stability/part_{part}.parquet")

    def stability(self, kind: str) -> str:
        """The stability report: ``attributes`` (csv, one row per attribute), ``groups``
        (csv, per descriptor and fit family), ``table`` (md) or ``figure`` (png)."""
        names = {"attributes": "stability.csv", "groups": "stability_groups.csv",
                 "table": "stability.md", "figure": "stability.png"}
        return self._p(f"reports/{names[kind]}")

    @property
    def ablation_population(self) -> str:
        """One population's settings of the ablation (every bin count of the grid)."""
        return self._p("reports/ablation/{population}.json")

    def ablation(self, ext: str) -> str:
        """The population x bins ablation: ``csv``, ``md`` or ``png``."""
        return self._p(f"reports/ablation_population_bins.{ext}")

    def matrix(self, ext: str = "parquet") -> str:
        """A vector's matrix: ``parquet`` (what the learners read) or ``arff`` (for Weka)."""
        return self._p(f"matrices/{{vector}}.{ext}")

    @property
    def matrix_excluded(self) -> str:
        return self._p("matrices/{vector}.excluded.tsv")

    # ------------------------------------------------------------------ learning (Chapter 5)
    @property
    def stacking_base(self) -> str:
        return self._p("learning/stacking_base/{vector}.parquet")

    @property
    def run_metrics(self) -> str:
        return self._p("learning/runs/{vector}/{model}.json")

    @property
    def run_predictions(self) -> str:
        return self._p("learning/runs/{vector}/{model}.parquet")

    @property
    def learning_summary(self) -> str:
        return self._p("learning/summary.csv")

    @property
    def best_models(self) -> str:
        return self._p("impact/best_models.json")

    @property
    def attribute_selection(self) -> str:
        return self._p("impact/{vector}/attribute_selection.json")

    @property
    def info_gain(self) -> str:
        return self._p("impact/{vector}/info_gain.csv")

    @property
    def info_gain_groups(self) -> str:
        return self._p("impact/{vector}/info_gain_groups.csv")

    @property
    def impact_table(self) -> str:
        """``{analysis}`` is ``subtraction`` or ``singleton``."""
        return self._p("impact/{vector}/{analysis}.csv")

    @property
    def impact_details(self) -> str:
        return self._p("impact/{vector}/{analysis}.json")

    @property
    def final_model(self) -> str:
        return self._p("models/{vector}.skops")

    # ------------------------------------------------------------------ the recognizer (beyond the text)
    @property
    def recognizer_model(self) -> str:
        """The recognizer chosen by nested cross-validation (``recognizer.choice: auto``)."""
        return self._p("recognizer/recognizer.skops")

    @property
    def recognizer_report(self) -> str:
        """Its evidence: every halving round, the finalists, the nested estimate, the test report."""
        return self._p("recognizer/selection.json")

    @property
    def recognizer_population(self) -> str:
        """A batch's ten descriptors of every object at one population setting the recognizer's
        candidates read (``recognizer.populations``; wildcards ``setting``, e.g. ``rate2_bins32``,
        and ``batch``)."""
        return self._p("recognizer/populations/{setting}/{batch}.json")

    @property
    def recognizer_reliability(self) -> str:
        """The recognizer's reliability diagram (calibration, the "unknown" threshold)."""
        return self._p("recognizer/reliability.png")

    # ------------------------------------------------------------------ figures, tables, report
    @property
    def figures(self) -> str:
        return self._p("figures")

    @property
    def tables(self) -> str:
        return self._p("tables")

    def summary(self, ext: str) -> str:
        """The reproduction summary (``md``, ``csv`` or ``html``)."""
        return self._p(f"report/summary.{ext}")

    @property
    def config_used(self) -> str:
        return self._p("report/config_used.yaml")

    # ------------------------------------------------------------------ logs and benchmarks
    def log(self, stage: str, name: str) -> str:
        return self._p(f"logs/{stage}/{name}.log")

    def benchmark(self, rule: str, name: str | None = None) -> str:
        """A rule's Snakemake benchmark: ``benchmarks/rules/<rule>.tsv`` for a rule with one job,
        ``benchmarks/rules/<rule>/<name>.tsv`` for one job of many."""
        return self._p(f"benchmarks/rules/{rule}.tsv" if name is None else f"benchmarks/rules/{rule}/{name}.tsv")

    @property
    def benchmarks(self) -> str:
        return self._p("benchmarks")

    def summary_inputs(
        self, vectors: Iterable[str], examples: Mapping[str, str] | None = None,
        models: Iterable[str] | None = None,
    ) -> dict[str, Any]:
        """The result files the reproduction summary reads (:mod:`cloudsig.reproduction`):
        the run-wide files, per vector its matrix, every model run's metrics and predictions
        (``models``: default the study's twelve), impact tables and their per-group details, and
        per Chapter 4 example class (``examples``: class -> object id) its feature document."""
        from cloudsig.catalog.models import MODELS as CATALOG

        models = [m for m in CATALOG if CATALOG[m].family != "beyond"] if models is None else list(models)
        return {
            "manifest": self.manifest,
            "summary": self.learning_summary,
            "best_models": self.best_models,
            "invariance": self.invariance,
            "examples": {c: self.features.format(object=o) for c, o in (examples or {}).items()},
            "vectors": {
                v: {
                    "matrix": self.matrix().format(vector=v),
                    **{m: self.run_metrics.format(vector=v, model=m) for m in models},
                    **{f"{m}.predictions": self.run_predictions.format(vector=v, model=m) for m in models},
                    "attribute_selection": self.attribute_selection.format(vector=v),
                    "info_gain": self.info_gain.format(vector=v),
                    **{a: self.impact_table.format(vector=v, analysis=a) for a in ("subtraction", "singleton")},
                    **{f"{a}_details": self.impact_details.format(vector=v, analysis=a)
                       for a in ("subtraction", "singleton")},
                }
                for v in vectors
            },
        }


#: The layout of the workflow's runs (``results/`` beside the Snakefile).
RESULTS = Layout()

"""The targets of ``rule all`` and of the stage targets (``matrices``, ``learning``, ...).

One function of the configuration gives every group, so that what a run produces can be read
(and tested) without Snakemake: :func:`rule_targets`. The matrix outputs of a dataset with a
train/test split include the two ARFF halves, which a Weka user trains and tests on.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from cloudsig.catalog.descriptors import DESCRIPTOR_NAMES, VECTOR_NAMES
from cloudsig.catalog.layout import RESULTS, Layout
from cloudsig.catalog.models import MODELS
from cloudsig.plan.figures import Slot, figure_targets

#: The groups of :func:`rule_targets`, in the order ``rule all`` asks for them.
GROUPS = ("dataset", "features", "learning", "figures", "stability", "ablation", "recognizer")

#: The two impact analyses of 5.3.
ANALYSES = ("subtraction", "singleton")


def matrix_exts(holdout: bool) -> list[str]:
    """The files of a vector's matrix: Parquet (what the learners read) and ARFF (for Weka),
    and with a train/test split one ARFF a half."""
    return ["parquet", "arff"] + (["train.arff", "test.arff"] if holdout else [])


def matrix_outputs(holdout: bool, layout: Layout = RESULTS) -> dict[str, str]:
    """The matrix rule's named outputs (patterns in ``{vector}``): the matrix files of
    :func:`matrix_exts` and the matrix's excluded objects."""
    outputs = {"parquet": layout.matrix("parquet"), "arff": layout.matrix("arff"), "excluded": layout.matrix_excluded}
    if holdout:
        outputs |= {"train_arff": layout.matrix("train.arff"), "test_arff": layout.matrix("test.arff")}
    return outputs


def dataset_targets(layout: Layout = RESULTS) -> list[str]:
    """The validated object table, its excluded objects and the contact sheet (Chapter 3)."""
    return [layout.manifest, layout.excluded, layout.contact_sheet("png")]


def feature_targets(holdout: bool, layout: Layout = RESULTS) -> list[str]:
    """Both matrices of Table 4.3 (whatever ``learning.vectors`` says) and the invariance report."""
    exts = matrix_exts(holdout)
    return [*(layout.matrix(ext).format(vector=v) for v in VECTOR_NAMES for ext in exts), layout.invariance]


def learning_targets(vectors: Sequence[str], layout: Layout = RESULTS) -> list[str]:
    """The learning summary, the best models, per vector the impact tables, the attribute
    selection and the final model (Chapter 5)."""
    return [
        layout.learning_summary,
        layout.best_models,
        *(layout.impact_table.format(vector=v, analysis=a) for v in vectors for a in ANALYSES),
        *(layout.attribute_selection.format(vector=v) for v in vectors),
        *(layout.final_model.format(vector=v) for v in vectors),
    ]


def stability_targets(layout: Layout = RESULTS) -> list[str]:
    """The coefficient-stability report: its tables and its figure."""
    return [layout.stability(kind) for kind in ("attributes", "groups", "table", "figure")]


def ablation_targets(layout: Layout = RESULTS) -> list[str]:
    """The population x bins ablation: its table (CSV, Markdown) and its figure."""
    return [layout.ablation(ext) for ext in ("csv", "md", "png")]


def recognizer_targets(recognizer: Mapping[str, Any], layout: Layout = RESULTS) -> list[str]:
    """The recognizer's model and evidence when ``recognizer.choice`` is ``auto``; else none."""
    if recognizer["choice"] != "auto":
        return []
    return [layout.recognizer_model, layout.recognizer_report, layout.recognizer_reliability]


def recognizer_populations(config: Mapping[str, Any]) -> list[str]:
    """The population settings whose descriptors the recognizer's candidate vectors read
    (``recognizer.populations`` and the settings marked in ``recognizer.vectors``, less the
    run's own): one recognizer_population job each; none without a recognizer."""
    from cloudsig.features.extraction import feature_params
    from cloudsig.features.populations import uniform_setting
    from cloudsig.recognizer.training import population_settings

    if config["recognizer"]["choice"] != "auto":
        return []
    return population_settings(config["recognizer"], uniform_setting(feature_params(config)))


def rule_targets(
    config: Mapping[str, Any], holdout: bool, slots: Sequence[Slot], layout: Layout = RESULTS
) -> dict[str, list[str]]:
    """Every group of targets of a run (:data:`GROUPS`), from the validated configuration.

    ``holdout``: whether the dataset has a train/test split; ``slots``: the Chapter 4 examples
    (:func:`cloudsig.plan.figures.example_slots`), whose figures are targets.
    """
    vectors = config["learning"]["vectors"]
    models = config["learning"]["models"]
    return {
        "dataset": dataset_targets(layout),
        "features": feature_targets(holdout, layout),
        "learning": learning_targets(vectors, layout),
        "figures": figure_targets(vectors, models, slots, DESCRIPTOR_NAMES, layout),
        "stability": stability_targets(layout),
        "ablation": ablation_targets(layout),
        "recognizer": recognizer_targets(config["recognizer"], layout),
    }


def model_run_inputs(vector: str, model: str, layout: Layout = RESULTS) -> dict[str, str]:
    """A model run's inputs: the vector's matrix and, for a stacking model, the vector's
    shared base layer (5.2.2: the three stacking runs of a vector share one)."""
    inputs = {"matrix": layout.matrix().format(vector=vector)}
    if MODELS[model].family == "stacking":
        inputs["base_layers"] = layout.stacking_base.format(vector=vector)
    return inputs


def ablation_populations(sampling_rates: Sequence[float]) -> list[str]:
    """One ablation job per population (sampling rate): its tuples serve every bin count of
    the grid. Names of :func:`cloudsig.learning.analyses.ablation.population_name`."""
    from cloudsig.learning.analyses.ablation import population_name

    return [population_name(rate) for rate in sampling_rates]

"""The twelve models of Section 5.2, and the two models beyond the dissertation: their family,
display label and the hyperparameter sections (``learning.hyperparameters.<section>`` in
``config.yaml``) each one reads.

The twelve (:data:`STUDY_MODEL_NAMES`) are the study's and ``config.yaml``'s default. The
``beyond`` family holds gradient-boosted trees, which the dissertation does not use (the model of
the accuracy overlay ``configs/best.yaml``, chosen by cross-validation on training data), and a
linear model, a candidate of the recognizer that is not a tree.

The sections decide what a configuration change re-runs: the workflow gives each model run only
the sections of its model, so changing the network's epochs re-runs the runs that train a
network (``mlp``, ``bagging_mlp``, ``boosting_mlp`` and every stacking run, whose stack holds a
network) and leaves the tree and forest runs alone.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "HYPERPARAMETER_SECTIONS",
    "MODELS",
    "MODEL_FAMILIES",
    "MODEL_NAMES",
    "PRIMITIVES",
    "STACK_ORDER",
    "STUDY_MODEL_NAMES",
    "Model",
    "hyperparameter_sections",
]

#: The primitive models of 5.2.1; every ensemble of 5.2.2 is built from one of them.
PRIMITIVES: tuple[str, ...] = ("tree", "mlp", "forest")
#: The stack of every stacking model, bottom to top (5.2.2); the meta classifier names the model.
STACK_ORDER: tuple[str, ...] = ("tree", "forest", "mlp")
#: Every section of ``learning.hyperparameters``, in config order.
HYPERPARAMETER_SECTIONS: tuple[str, ...] = (
    "tree",
    "mlp",
    "forest",
    "bagging",
    "boosting",
    "stacking",
    "gradient_boosting",
    "linear",
)


@dataclass(frozen=True)
class Model:
    """One model of Section 5.2. ``base`` is the primitive it is built from (itself for a
    primitive, the meta classifier for stacking); ``sections`` are the hyperparameter sections
    its construction reads."""

    name: str
    family: str
    label: str
    base: str
    sections: tuple[str, ...]


#: Primitive -> its label, its plural in an ensemble's label, its name as a meta classifier.
_PRIMITIVE_WORDS: dict[str, tuple[str, str, str]] = {
    "tree": ("decision tree", "trees", "tree"),
    "mlp": ("neural network", "neural nets", "neural-net"),
    "forest": ("random forest", "random forests", "forest"),
}


def _label(family: str, base: str) -> str:
    single, plural, meta = _PRIMITIVE_WORDS[base]
    if family == "primitive":
        return single
    return f"stacking: {meta} meta" if family == "stacking" else f"{family}: {plural}"


def _sections(family: str, base: str) -> tuple[str, ...]:
    if family == "primitive":
        used = {base}
    elif family == "stacking":
        used = {family, base, *STACK_ORDER}
    else:
        used = {family, base}
    return tuple(s for s in HYPERPARAMETER_SECTIONS if s in used)


def _model(family: str, base: str) -> Model:
    name = base if family == "primitive" else f"{family}_{base}"
    return Model(name, family, _label(family, base), base, _sections(family, base))


#: Gradient-boosted trees (scikit-learn's histogram gradient boosting), beyond the dissertation.
GRADIENT_BOOSTING = Model(
    "gradient_boosting",
    "beyond",
    "gradient-boosted trees (beyond the dissertation)",
    "gradient_boosting",
    ("gradient_boosting",),
)

#: A multinomial logistic regression on standardized attributes, beyond the dissertation: the
#: recognizer's learner that is not a tree.
LINEAR = Model("linear", "beyond", "logistic regression on standardized attributes (beyond the dissertation)",
               "linear", ("linear",))

#: Every model, in the order used for tie-breaking: the twelve of Section 5.2 (primitive first,
#: then bagging, boosting and stacking, each of tree, network, forest), then those beyond it.
MODELS: dict[str, Model] = {
    m.name: m
    for m in (
        *(
            _model(family, base)
            for family in ("primitive", "bagging", "boosting", "stacking")
            for base in PRIMITIVES
        ),
        GRADIENT_BOOSTING,
        LINEAR,
    )
}
MODEL_NAMES: tuple[str, ...] = tuple(MODELS)
#: The twelve models of the study (Section 5.2), ``config.yaml``'s default.
STUDY_MODEL_NAMES: tuple[str, ...] = tuple(
    name for name, m in MODELS.items() if m.family != "beyond"
)
#: Family -> its models: primitive (5.2.1) and the three ensembles (5.2.2).
MODEL_FAMILIES: dict[str, tuple[str, ...]] = {
    family: tuple(m.name for m in MODELS.values() if m.family == family)
    for family in ("primitive", "bagging", "boosting", "stacking")
}


def hyperparameter_sections(models: tuple[str, ...] | list[str]) -> tuple[str, ...]:
    """The hyperparameter sections that building any of ``models`` reads, in config order."""
    used = {s for name in models for s in MODELS[name].sections}
    return tuple(s for s in HYPERPARAMETER_SECTIONS if s in used)

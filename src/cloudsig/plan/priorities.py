"""The scheduling priorities of the workflow's jobs.

The study's own chain (dataset, clouds, features, matrices, models, impact analyses, figures)
goes first, so its results come early, and the reports on the method (stability, invariance,
ablation) fill the cores it leaves idle. Snakemake prefers the higher priority among ready jobs;
none is negative, which its ILP scheduler would leave idle. The order, highest first:

1. the matrices (each gates half of the learning stage);
2. the stacking base layers;
3. the networks' bagging and boosting runs, and the subtraction analyses;
4. the network's run, then the trees' and forests' bagging and boosting runs;
5. every other job of the study (:data:`STUDY_PRIORITY`);
6. the ablation's populations, the costliest first (between 1 and 2);
7. the other reports on the method (no priority: 0).
"""

from __future__ import annotations

from collections.abc import Iterable

from cloudsig.catalog.models import MODELS

#: The priority of the study's jobs.
STUDY_PRIORITY = 10

#: Within the study, the learning stage's long jobs start first, so that the stage does not end
#: on one of them with a core idle: a share of 1 by their cost in a default run (the measured
#: times of docs/performance.md: the stacking base layers ~110 s, the networks' bagging and
#: boosting 75-110 s, the subtraction analyses ~80 s, the other runs 3-27 s). The matrices
#: come before all of them: each gates half of the stage.
LONG_JOB_SHARE = {
    "matrix": 0.95,
    "stacking_base_layer": 0.9,
    "network_ensemble": 0.8,
    "subtraction": 0.8,
    "mlp": 0.5,
    "tree_or_forest_ensemble": 0.4,
}


def model_run_priority(model: str) -> float:
    """A model run's priority: the study's, raised for the runs that take longest
    (:data:`LONG_JOB_SHARE`; ``model`` names an entry of :mod:`cloudsig.catalog.models`)."""
    entry = MODELS[model]
    if entry.base == "mlp" and entry.family in ("bagging", "boosting"):
        return STUDY_PRIORITY + LONG_JOB_SHARE["network_ensemble"]
    if entry.family in ("bagging", "boosting"):
        return STUDY_PRIORITY + LONG_JOB_SHARE["tree_or_forest_ensemble"]
    if model == "mlp":
        return STUDY_PRIORITY + LONG_JOB_SHARE["mlp"]
    return STUDY_PRIORITY


def impact_priority(analysis: str) -> float:
    """An impact analysis's priority: attribute subtraction (one model a group) is long."""
    return STUDY_PRIORITY + (LONG_JOB_SHARE["subtraction"] if analysis == "subtraction" else 0.0)


def ablation_priority(population: str, sampling_rates: Iterable[float]) -> float:
    """An ablation population's priority, in [1, 2): the costliest population (the highest
    sampling rate, most tuples) highest, so the longest report jobs start first and the run
    does not end on one long job. ``population`` is a name of
    :func:`cloudsig.learning.analyses.ablation.population_name`."""
    from cloudsig.learning.analyses.ablation import parse_population

    ordered = sorted(float(rate) for rate in sampling_rates)
    return 1 + ordered.index(parse_population(population)) / len(ordered)

"""The claims registry: :data:`RULES` (claim id -> rule), the :func:`rule` decorator and the
helpers the rules share.

A rule takes a claim of ``dissertation_numbers.yaml``, the run's :class:`RunResults` and the
:class:`~.evidence.VerdictSettings`, and returns an :class:`Outcome`: this run's value as text,
the verdict (:data:`~.evidence.VERDICTS`), the rule's text (what it tests), the p-value and the
interval of the difference where a test was made, and the basis of the verdict. It raises
:class:`Missing` when an input is not in the run. The rules themselves are in
:mod:`.claims_data` (Chapters 3-4), :mod:`.claims_learning` (Section 5.2) and
:mod:`.claims_impact` (Section 5.3); importing :mod:`cloudsig.reproduction` imports all three,
so :data:`RULES` is complete whichever module is imported first.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np

from cloudsig.catalog.figures import MODEL_LABELS, describe
from cloudsig.learning.metrics.paired_tests import PairedTest, holdout_paired_test, mcnemar_test

from .evidence import (
    CONTRADICTED,
    HOLDS,
    INCONCLUSIVE,
    Comparison,
    VerdictSettings,
    against_published,
    binomial_standard_error_at,
    fold_test,
    format_p,
)
from .inputs import VECTORS, Missing, RunResults

__all__ = ["BASES", "PP", "RULES", "Outcome", "equivalence_rule", "rule", "tested"]

#: What a verdict rests on (the ``basis`` column).
BASES = {
    "paired": "corrected resampled t-test on the same folds",
    "paired_holdout": "paired by object on the one hold-out split (McNemar's exact test)",
    "paired_train_cv": "corrected resampled t-test on the same folds of a CV of the training split (learned on training rows only)",
    "published": "against the published figure, with both uncertainties",
    "exact": "an exact property of the run",
    "descriptive": "a description of the fitted models (no sampling uncertainty measured)",
    "machine": "depends on the machine",
}


class Outcome(NamedTuple):
    """A claim's verdict: this run's value, the verdict, the rule, and the test behind it.

    ``detectable`` is what the tests can resolve, as text in their units
    (:attr:`~.evidence.Comparison.detectable`, the largest of the parts); ``decidable`` is
    False when no outcome of this run's size could make the claim hold."""

    this_run: str
    verdict: str
    rule: str
    p_value: float | None = None
    interval: str = ""
    basis: str = "descriptive"
    detectable: str = ""
    decidable: bool = True


Rule = Callable[[Mapping[str, Any], RunResults, VerdictSettings], Outcome]
RULES: dict[str, Rule] = {}


def rule(*ids: str) -> Callable[[Rule], Rule]:
    def register(fn: Rule) -> Rule:
        for i in ids:
            RULES[i] = fn
        return fn

    return register


# --------------------------------------------------------------------------- small helpers
def _pct(x: float) -> str:
    return f"{x:.2f} %"


def _tail(claim: Mapping[str, Any], n: int = 1) -> list[str]:
    return claim["id"].split(".")[-n:]


def _descriptive(matches: Sequence[bool]) -> str:
    """Holds when every part matches, contradicted when none does, inconclusive when some do."""
    return HOLDS if all(matches) else (INCONCLUSIVE if any(matches) else CONTRADICTED)


def _exact(measured: Any, published: Any) -> Outcome:
    text = f"{measured:g}" if isinstance(measured, (int, float)) else str(measured)
    return Outcome(text, HOLDS if measured == published else CONTRADICTED, "equal", basis="exact")


def _model_text(model: str, value: float | None = None, percent: bool = True) -> str:
    name = describe(MODEL_LABELS, model)
    if value is None:
        return name
    return f"{name} ({_pct(100 * value)})" if percent else f"{name} ({value:.3f})"


def _both_vectors(r: RunResults, fn: Callable[[str], Any]) -> dict[str, Any]:
    out = {}
    for v in VECTORS:
        try:
            out[v] = fn(v)
        except Missing:
            continue
    if not out:
        raise Missing("no vector")
    return out


def _test_text(comparison: Comparison, scale: float = 100.0, unit: str = "pp", digits: int = 1) -> str:
    return f"Δ = {comparison.interval(scale, digits)} {unit}".rstrip()


#: How a difference is shown: scale, unit, digits (accuracies as percentage points).
Unit = tuple[float, str, int]
PP: Unit = (100.0, "pp", 1)


def tested(this_run: str, rule_text: str, parts: Sequence[Comparison], basis: str,
           units: Unit | Sequence[Unit] = PP, interval: str | None = None) -> Outcome:
    """The outcome of a claim decided by the tests ``parts``: their combined verdict and p
    (:func:`verdict_of`, :func:`p_of`), a lone test's interval (unless ``interval`` is given),
    and what the tests can resolve, the largest detectable difference per unit."""
    per_part = [units] * len(parts) if isinstance(units[0], (int, float)) else list(units)
    if interval is None:
        interval = _test_text(parts[0], *per_part[0]) if len(parts) == 1 else ""
    largest: dict[tuple[float, str, int], float] = {}
    for c, unit in zip(parts, per_part):
        if math.isfinite(c.detectable):
            largest[unit] = max(largest.get(unit, 0.0), c.detectable)
    detectable = "; ".join(f"{scale * value:.{digits}f} {name}".rstrip()
                           for (scale, name, digits), value in largest.items())
    return Outcome(this_run, verdict_of(parts), rule_text, p_of(parts), interval, basis, detectable,
                   all(c.decidable for c in parts))


# --------------------------------------------------------------------------- paired tests
def paired(r: RunResults, a: tuple[str, str], b: tuple[str, str], settings: VerdictSettings,
           metric: str = "accuracy") -> tuple[PairedTest, str]:
    """The corrected t-test of run ``a`` minus run ``b`` (each ``(vector, model)``) on their
    common folds, and McNemar's test on their per-object predictions as a second opinion (text;
    empty when the predictions are not in the run or the metric is not accuracy). On one
    hold-out split (a single fold) accuracies are paired by object instead
    (:func:`~cloudsig.learning.metrics.paired_tests.holdout_paired_test`, McNemar's p); other metrics
    are then not tested."""
    fa, fb = r.folds(*a, metric=metric), r.folds(*b, metric=metric)
    if min(fa.size, fb.size) < 2 and metric == "accuracy":  # one hold-out split: pair by object
        ca, cb = r.correct(*a), r.correct(*b)
        common = ca.index.intersection(cb.index)
        if len(common) == 0:
            raise Missing(f"{a} and {b}: no common test objects")
        return holdout_paired_test(ca.loc[common].to_numpy(), cb.loc[common].to_numpy(), settings.alpha), ""
    test = fold_test(fa, fb, r.test_train_ratio(*a), settings.alpha)
    return test, mcnemar_text(r, a, b) if metric == "accuracy" else ""


def mcnemar_text(r: RunResults, a: tuple[str, str], b: tuple[str, str]) -> str:
    """``McNemar p = ...`` for two runs' per-object correctness, or empty when not available."""
    try:
        ca, cb = r.correct(*a), r.correct(*b)
    except Missing:
        return ""
    common = ca.index.intersection(cb.index)
    if len(common) == 0:
        return ""
    m = mcnemar_test(ca.loc[common].to_numpy(), cb.loc[common].to_numpy())
    return f"McNemar p = {format_p(m.p_value)} ({m.only_a_correct} vs {m.only_b_correct} discordant)"


def published_accuracy(measured: float, standard_error: float, published_percent: float,
                       settings: VerdictSettings) -> Outcome:
    """An accuracy against the dissertation's figure, with both uncertainties."""
    pub = published_percent / 100.0
    c = against_published(measured, standard_error, pub, binomial_standard_error_at(pub),
                          settings.margin_pp / 100.0, settings.alpha)
    text = f"{_pct(100 * measured)} ± {100 * standard_error:.1f}" if math.isfinite(standard_error) else _pct(100 * measured)
    return tested(text, _published_rule(settings, "pp", settings.margin_pp), [c], "published")


def equivalence_rule(settings: VerdictSettings, margin: str) -> str:
    """How an equivalence claim is judged (TOST at ``alpha`` with ``margin``, as text)."""
    level = 100 * (1 - 2 * settings.alpha)
    return (f"equivalence by two one-sided tests at α = {settings.alpha:g}: holds if the {level:g} % interval "
            f"of Δ lies inside ±{margin}; contradicted if it lies wholly beyond ±{margin}; else inconclusive")


def _published_rule(settings: VerdictSettings, unit: str, margin: float) -> str:
    return ("this run (± its SE) against the published value (± its binomial SE at n = 300); "
            + equivalence_rule(settings, f"{margin:g} {unit}".rstrip()))


def fold_means(r: RunResults, vector: str, models: Sequence[str], metric: str = "accuracy") -> np.ndarray:
    """Per fold, the mean over ``models`` of their per-fold values (a family's mean)."""
    return np.mean([r.folds(vector, m, metric=metric) for m in models], axis=0)


def verdict_of(parts: Sequence[Comparison]) -> str:
    from .evidence import combine

    return combine(c.verdict for c in parts)


def p_of(parts: Sequence[Comparison]) -> float | None:
    """The p-value behind a claim made on several parts: for a contradicted claim the smallest
    p of its contradicted parts (one suffices), otherwise the largest p of the parts (a claim
    that holds needs every part: the weakest link)."""
    if verdict_of(parts) == CONTRADICTED:
        parts = [c for c in parts if c.verdict == CONTRADICTED]
        ps = [c.p_value for c in parts if math.isfinite(c.p_value)]
        return min(ps) if ps else None
    ps = [c.p_value for c in parts if math.isfinite(c.p_value)]
    return max(ps) if ps else None


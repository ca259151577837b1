"""Verdicts by evidence: how a claim of the dissertation is judged against a run's uncertainty.

Every claim ends in one of four verdicts (:data:`VERDICTS`):

* **holds**: the evidence supports the claim at the stated significance level;
* **contradicted**: the evidence goes against it at that level;
* **inconclusive**: the run cannot tell (the difference is within the noise, or partly agrees);
* **not tested**: an input is missing, or the claim is about the machine (timings).

Three kinds of comparison decide the comparative and numeric claims:

* :func:`superiority` ("A beats B"): the corrected resampled t-test (Nadeau and Bengio; Weka
  Experimenter's ``PairedCorrectedTTester``) on the per-fold differences of the same folds;
  holds when A is significantly better, contradicted when significantly worse.
* :func:`sameness` ("A equals the published value", "the two vectors are similar"): the
  difference, its interval and p-value; holds when it is not significant *and* no larger than a
  stated margin, contradicted when it is significant *and* larger than the margin. The two
  conditions leave a band between them, so a verdict moves from holds to contradicted only when
  the difference moves by more than its noise.
* :func:`rank_verdict` ("X is the best / worst of these"): X against the observed best (or the
  runner-up when X is the best), by :func:`superiority`.

A numeric claim against a dissertation figure combines both uncertainties: this run's standard
error and the dissertation's own binomial standard error at its n (:func:`against_published`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

from cloudsig.learning.metrics.paired_tests import PairedTest, corrected_resampled_ttest

from .inputs import Missing

__all__ = [
    "CONTRADICTED",
    "DEFAULT_SETTINGS",
    "HOLDS",
    "INCONCLUSIVE",
    "NOT_TESTED",
    "VERDICTS",
    "Comparison",
    "VerdictSettings",
    "against_published",
    "combine",
    "fold_test",
    "rank_verdict",
    "sameness",
    "superiority",
]

HOLDS, CONTRADICTED, INCONCLUSIVE, NOT_TESTED = "holds", "contradicted", "inconclusive", "not tested"
VERDICTS = (HOLDS, CONTRADICTED, INCONCLUSIVE, NOT_TESTED)

#: The dissertation's sample: every accuracy it prints is over its 300 objects (3.5).
DISSERTATION_N = 300


@dataclass(frozen=True)
class VerdictSettings:
    """The significance level and the margins within which two values count as the same.

    ``margin_pp`` applies to accuracies (percentage points), ``margin_roc`` to ROC areas,
    ``margin_relative`` to counts (a share of the published count).
    """

    alpha: float = 0.05
    margin_pp: float = 5.0
    margin_roc: float = 0.02
    margin_relative: float = 0.10

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any] | None) -> VerdictSettings:
        """Settings from the configuration's ``verdicts`` section (missing keys: defaults)."""
        values = dict(values or {})
        unknown = set(values) - {"alpha", "margin_pp", "margin_roc", "margin_relative"}
        if unknown:
            raise ValueError(f"unknown verdict settings: {sorted(unknown)}")
        return cls(**{k: float(v) for k, v in values.items()})


DEFAULT_SETTINGS = VerdictSettings()


@dataclass(frozen=True)
class Comparison:
    """One tested difference: its size, interval, p-value and the verdict it gives."""

    difference: float
    ci_low: float
    ci_high: float
    p_value: float
    verdict: str

    def interval(self, scale: float = 1.0, digits: int = 1) -> str:
        """The difference and its interval as text, e.g. ``+2.3 [-1.0, +5.6]``."""
        if not math.isfinite(self.ci_low):
            return f"{scale * self.difference:+.{digits}f}"
        return (f"{scale * self.difference:+.{digits}f} "
                f"[{scale * self.ci_low:+.{digits}f}, {scale * self.ci_high:+.{digits}f}]")


def superiority(test: PairedTest) -> Comparison:
    """The claim "a beats b" judged by the paired test of ``a - b``: holds when significantly
    positive, contradicted when significantly negative, inconclusive otherwise."""
    if test.p_value < test.alpha:
        verdict = HOLDS if test.mean_difference > 0 else CONTRADICTED
    else:
        verdict = INCONCLUSIVE
    return Comparison(test.mean_difference, test.ci_low, test.ci_high, test.p_value, verdict)


def sameness(difference: float, standard_error: float, p_value: float, ci: tuple[float, float],
             margin: float, alpha: float) -> Comparison:
    """The claim "these two values are the same": holds when the difference is not significant
    at ``alpha`` and at most ``margin``; contradicted when it is significant and larger than
    ``margin``; inconclusive in between (a large difference within the noise, or a small one
    beyond it). Without a finite standard error the claim is inconclusive."""
    if not math.isfinite(standard_error) or not math.isfinite(p_value):
        verdict = INCONCLUSIVE
    elif p_value >= alpha and abs(difference) <= margin:
        verdict = HOLDS
    elif p_value < alpha and abs(difference) > margin:
        verdict = CONTRADICTED
    else:
        verdict = INCONCLUSIVE
    return Comparison(difference, ci[0], ci[1], p_value, verdict)


def against_published(measured: float, standard_error: float, published: float,
                      published_standard_error: float, margin: float, alpha: float) -> Comparison:
    """A run's value against a dissertation figure, with both uncertainties (normal approximation):
    ``z = (measured - published) / sqrt(se^2 + se_published^2)``, judged by :func:`sameness`."""
    difference = measured - published
    combined = math.sqrt(standard_error ** 2 + published_standard_error ** 2) if math.isfinite(standard_error) else math.nan
    if not math.isfinite(combined):
        return sameness(difference, math.nan, math.nan, (math.nan, math.nan), margin, alpha)
    if combined == 0.0:
        p = 1.0 if difference == 0 else 0.0
        return sameness(difference, 0.0, p, (difference, difference), margin, alpha)
    z = difference / combined
    p = float(2.0 * stats.norm.sf(abs(z)))
    half = float(stats.norm.ppf(1.0 - alpha / 2.0)) * combined
    return sameness(difference, combined, p, (difference - half, difference + half), margin, alpha)


def paired_sameness(test: PairedTest, margin: float) -> Comparison:
    """:func:`sameness` of a paired test's mean difference (e.g. "the two vectors are similar")."""
    return sameness(test.mean_difference, test.standard_error, test.p_value, (test.ci_low, test.ci_high),
                    margin, test.alpha)


def fold_test(a: Any, b: Any, ratio: float, alpha: float) -> PairedTest:
    """The corrected resampled t-test of per-fold values ``a - b`` on the same folds.

    Raises :class:`~.inputs.Missing` (the claim is then "not tested", with the reason) when a
    side has fewer than two folds: one hold-out split is a single test set, with nothing to
    resample (accuracies are then paired by object instead, :func:`cloudsig.learning.metrics.paired_tests.holdout_paired_test`).
    """
    if min(np.size(a), np.size(b)) < 2:
        raise Missing("one hold-out split has no folds to pair (no corrected t-test; accuracies are paired "
                      "by object with McNemar's test where the claim compares two runs)")
    return corrected_resampled_ttest(a, b, ratio, alpha)


def rank_verdict(candidates: Mapping[str, np.ndarray], claimed: str, ratio: float, alpha: float,
                 best: bool = True) -> tuple[str, str, Comparison]:
    """The claim "``claimed`` is the best (``best``) or the worst of ``candidates``".

    ``candidates`` maps a name to its per-fold values on the same folds. The observed extreme
    is the one with the highest (lowest) mean. When it is not ``claimed``, the extreme is
    tested against ``claimed``: a significant gap contradicts the claim, else it is
    inconclusive. When it is ``claimed``, ``claimed`` is tested against the runner-up: a
    significant lead makes the claim hold, else it is inconclusive.

    Returns the observed extreme, the name ``claimed`` was tested against, and the comparison
    (its difference is "claimed minus the other", so a positive value favours the claim when
    ``best``).
    """
    if claimed not in candidates or len(candidates) < 2:
        raise KeyError(f"{claimed!r} and at least one other candidate are needed")
    sign = 1.0 if best else -1.0
    means = {name: float(np.mean(v)) for name, v in candidates.items()}
    order = sorted(means, key=lambda name: -sign * means[name])  # stable: ties keep the input order
    extreme = order[0]
    other = order[1] if extreme == claimed else extreme
    test = fold_test(candidates[claimed], candidates[other], ratio, alpha)
    return extreme, other, superiority(test) if best else _flip(superiority(test))


def _flip(comparison: Comparison) -> Comparison:
    """For "the worst": a significantly *lower* value supports the claim."""
    verdict = {HOLDS: CONTRADICTED, CONTRADICTED: HOLDS}.get(comparison.verdict, comparison.verdict)
    return Comparison(comparison.difference, comparison.ci_low, comparison.ci_high, comparison.p_value, verdict)


def combine(verdicts: Iterable[str]) -> str:
    """One verdict for a claim made on several vectors or models: holds when every part holds,
    contradicted when any part is contradicted, inconclusive otherwise."""
    parts = list(verdicts)
    if not parts:
        return NOT_TESTED
    if all(v == HOLDS for v in parts):
        return HOLDS
    if any(v == CONTRADICTED for v in parts):
        return CONTRADICTED
    return INCONCLUSIVE


def binomial_standard_error_at(p: float, n: int = DISSERTATION_N) -> float:
    """The dissertation's own standard error of an accuracy ``p`` (a fraction) at its ``n``."""
    from cloudsig.learning.metrics.uncertainty import binomial_standard_error

    return binomial_standard_error(min(max(p, 0.0), 1.0), n)


def format_p(p: float | None) -> str:
    """A p-value as text (``p < 0.001`` below a thousandth)."""
    if p is None or not math.isfinite(p):
        return ""
    return "< 0.001" if p < 0.001 else f"{p:.3f}"

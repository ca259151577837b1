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
* :func:`equivalence` ("A equals the published value", "the two vectors are similar"): two
  one-sided tests (TOST) against a stated margin. It holds when the ``1 - 2 alpha`` interval of
  the difference lies inside ``(-margin, +margin)``, is contradicted when that interval lies
  wholly beyond the margin on one side, and is inconclusive otherwise: a difference lost in its
  noise is not evidence of sameness.
* :func:`rank_verdict` ("X is the best / worst of these"): X against the observed best (or the
  runner-up when X is the best), by :func:`superiority`.

Every comparison also says what this run can resolve (:attr:`Comparison.detectable`): for a
superiority test the smallest true difference it detects at ``alpha`` with 80 % power,
``(t[1 - alpha/2] + t[0.80]) se``; for an equivalence test the smallest margin it could confirm
with 80 % power when the true difference is 0, ``(t[1 - alpha] + t[0.90]) se``, and whether the
claim can hold at all at this n (:attr:`Comparison.decidable`: the ``1 - 2 alpha`` interval is
narrower than the margin band). :func:`holm` adjusts the p-values of a family of claims.

A numeric claim against a dissertation figure combines both uncertainties: this run's standard
error and the dissertation's own binomial standard error at its n (:func:`against_published`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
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
    "equivalence",
    "holm",
    "rank_verdict",
    "superiority",
]

HOLDS, CONTRADICTED, INCONCLUSIVE, NOT_TESTED = "holds", "contradicted", "inconclusive", "not tested"
VERDICTS = (HOLDS, CONTRADICTED, INCONCLUSIVE, NOT_TESTED)

#: The dissertation's sample: every accuracy it prints is over its 300 objects (3.5).
DISSERTATION_N = 300

#: The power at which :attr:`Comparison.detectable` is stated.
POWER = 0.80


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
    """One tested difference: its size, interval, p-value and the verdict it gives.

    ``ci_low``/``ci_high`` are the interval the verdict reads: ``1 - alpha`` for a superiority
    test, ``1 - 2 alpha`` for an equivalence test. ``p_value`` is that of the test behind the
    verdict (for an equivalence test the smaller of the TOST p and the p of "beyond the margin",
    so that it is below ``alpha`` exactly when the claim holds or is contradicted).
    ``detectable`` is what the run can resolve (module doc), in the difference's unit;
    ``decidable`` is False when no outcome of this run's size could make the claim hold.
    """

    difference: float
    ci_low: float
    ci_high: float
    p_value: float
    verdict: str
    detectable: float = math.nan
    decidable: bool = True

    def interval(self, scale: float = 1.0, digits: int = 1) -> str:
        """The difference and its interval as text, e.g. ``+2.3 [-1.0, +5.6]``."""
        if not math.isfinite(self.ci_low):
            return f"{scale * self.difference:+.{digits}f}"
        return (f"{scale * self.difference:+.{digits}f} "
                f"[{scale * self.ci_low:+.{digits}f}, {scale * self.ci_high:+.{digits}f}]")

    def negated(self) -> Comparison:
        """The same test read the other way round (``b - a``): the verdict stays."""
        return replace(self, difference=-self.difference, ci_low=-self.ci_high, ci_high=-self.ci_low)


def _quantile(q: float, df: float) -> float:
    """The ``q`` quantile of Student's t with ``df`` degrees of freedom (normal for inf)."""
    return float(stats.norm.ppf(q)) if not math.isfinite(df) else float(stats.t.ppf(q, df))


def _upper_tail(x: float, df: float) -> float:
    """``P(T > x)`` for Student's t with ``df`` degrees of freedom (normal for inf)."""
    return float(stats.norm.sf(x)) if not math.isfinite(df) else float(stats.t.sf(x, df))


def _degrees_of_freedom(test: PairedTest) -> float:
    """A paired test's degrees of freedom, infinite (normal quantiles) when it has none."""
    return float(test.degrees_of_freedom or math.inf)


def superiority(test: PairedTest) -> Comparison:
    """The claim "a beats b" judged by the paired test of ``a - b``: holds when significantly
    positive, contradicted when significantly negative, inconclusive otherwise."""
    if test.p_value < test.alpha:
        verdict = HOLDS if test.mean_difference > 0 else CONTRADICTED
    else:
        verdict = INCONCLUSIVE
    df = _degrees_of_freedom(test)
    detectable = (_quantile(1 - test.alpha / 2, df) + _quantile(POWER, df)) * test.standard_error
    return Comparison(test.mean_difference, test.ci_low, test.ci_high, test.p_value, verdict,
                      float(detectable), bool(math.isfinite(detectable)))


def equivalence(difference: float, standard_error: float, margin: float, alpha: float,
                degrees_of_freedom: float = math.inf) -> Comparison:
    """The claim "these two values are the same within ``margin``", by two one-sided tests.

    With ``t`` the ``1 - alpha`` quantile (``degrees_of_freedom``; normal when infinite), the
    ``1 - 2 alpha`` interval is ``difference -/+ t se``. Holds when it lies inside
    ``(-margin, +margin)`` (both one-sided tests reject at ``alpha``: TOST); contradicted when
    it lies wholly above ``+margin`` or below ``-margin`` (the difference is significantly
    beyond the margin); inconclusive otherwise, or without a finite standard error.
    """
    if not (math.isfinite(standard_error) and math.isfinite(difference)):
        return Comparison(difference, math.nan, math.nan, math.nan, INCONCLUSIVE, math.nan, False)
    t = _quantile(1 - alpha, degrees_of_freedom)
    low, high = difference - t * standard_error, difference + t * standard_error
    if standard_error > 0:
        p_same = max(_upper_tail((difference + margin) / standard_error, degrees_of_freedom),
                     _upper_tail((margin - difference) / standard_error, degrees_of_freedom))
        p_beyond = _upper_tail((abs(difference) - margin) / standard_error, degrees_of_freedom)
    else:  # no spread: the difference is known exactly
        p_same = 0.0 if abs(difference) < margin else 1.0
        p_beyond = 0.0 if abs(difference) > margin else 1.0
    if -margin < low and high < margin:
        verdict = HOLDS
    elif low > margin or high < -margin:
        verdict = CONTRADICTED
    else:
        verdict = INCONCLUSIVE
    detectable = (t + _quantile(1 - (1 - POWER) / 2, degrees_of_freedom)) * standard_error
    return Comparison(difference, low, high, min(p_same, p_beyond), verdict, float(detectable),
                      bool(t * standard_error < margin))


def against_published(measured: float, standard_error: float, published: float,
                      published_standard_error: float, margin: float, alpha: float) -> Comparison:
    """A run's value against a dissertation figure, with both uncertainties (normal
    approximation, ``se = sqrt(se^2 + se_published^2)``), judged by :func:`equivalence`."""
    combined = math.sqrt(standard_error ** 2 + published_standard_error ** 2) if math.isfinite(standard_error) else math.nan
    return equivalence(measured - published, combined, margin, alpha)


def paired_equivalence(test: PairedTest, margin: float) -> Comparison:
    """:func:`equivalence` of a paired test's mean difference (e.g. "the two vectors are
    similar"), with the test's corrected standard error and degrees of freedom."""
    return equivalence(test.mean_difference, test.standard_error, margin, test.alpha, _degrees_of_freedom(test))


def holm(p_values: Iterable[float]) -> list[float]:
    """Holm's step-down adjustment of a family of p-values (in their order; NaN stays NaN).

    The ``i``-th smallest of the ``m`` finite p-values becomes
    ``max over j <= i of min(1, (m - j + 1) p_(j))``: the family-wise error stays at most
    ``alpha`` when every claim whose adjusted p is below ``alpha`` is kept.
    """
    values = [float(p) for p in p_values]
    finite = sorted((p, i) for i, p in enumerate(values) if math.isfinite(p))
    m = len(finite)
    out = [math.nan] * len(values)
    running = 0.0
    for rank, (p, i) in enumerate(finite):
        running = max(running, min(1.0, (m - rank) * p))
        out[i] = running
    return out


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

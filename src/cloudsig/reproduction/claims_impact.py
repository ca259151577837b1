"""Claim rules of Section 5.3: the information-gain ranking (5.3.1) and the attribute groups'
impact, removed one at a time (subtraction) or used alone (singleton) (5.3.2).

Every impact run trains the vector's best model on the same CV folds as the full run, so the
groups are compared with each other, and with the full vector, by the paired corrected t-test
on their fold accuracies (:mod:`.evidence`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from cloudsig.catalog.figures import VECTOR_SHORT

from .claims import Outcome, _both_vectors, _descriptive, _pct, _published_rule, _tail, rule, tested
from .evidence import (
    CONTRADICTED,
    HOLDS,
    INCONCLUSIVE,
    VerdictSettings,
    against_published,
    binomial_standard_error_at,
    rank_verdict,
)
from .inputs import FP, GSP, Missing, RunResults


def _published_percent(claim_id: str) -> float:
    """A published accuracy (percent) from the transcribed numbers."""
    from .inputs import load_dissertation_numbers

    return float(next(c["value"] for c in load_dissertation_numbers() if c["id"] == claim_id))


# 5.3.1 ------------------------------------------------------------------
@rule("infogain.size_class_first")
def _ig_first(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    tops = _both_vectors(r, lambda v: str(r.info_gain(v).sort_values("rank").iloc[0]["attribute"]))
    text = ", ".join(f"{VECTOR_SHORT.get(v, v)}: {a}" for v, a in tops.items())
    return Outcome(text, _descriptive([a == "size_class" for a in tops.values()]),
                   "rank 1 of the information-gain ranking (info_gain.csv) on every vector; inconclusive: on one")


@rule("infogain.lowest")
def _ig_lowest(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    from cloudsig.learning.analyses.infogain import group_info_gain

    def bottom(v: str) -> list[str]:
        per = group_info_gain(r.info_gain(v), by="descriptor")
        return list(per["descriptor"].iloc[-2:])[::-1]

    lows = _both_vectors(r, bottom)
    want = set(claim["value"])
    exact = [set(b) == want for b in lows.values()]
    some = [bool(set(b) & want) for b in lows.values()]
    verdict = HOLDS if all(exact) else (INCONCLUSIVE if any(some) else CONTRADICTED)
    text = "; ".join(f"{VECTOR_SHORT.get(v, v)}: {', '.join(b)}" for v, b in lows.items())
    return Outcome(text, verdict, "the two descriptors with the lowest best-attribute gain are A2 and poly on every "
                                  "vector holds, some overlap inconclusive, none contradicted")


# 5.3.2 ------------------------------------------------------------------
def _group_folds(r: RunResults, vector: str, analysis: str, metric: str) -> dict[str, Any]:
    table = r.impact(vector, analysis)
    return {str(g): r.impact_folds(vector, analysis, str(g), metric) for g in table["group"]}


def _ratio(r: RunResults, vector: str, analysis: str) -> float:
    groups = r.impact_details(vector, analysis).get("groups", {})
    for metrics in groups.values():
        if metrics.get("test_train_ratio") is not None:
            return float(metrics["test_train_ratio"])
    raise Missing(f"{vector} {analysis}: no test/train ratio")


def _group_rank(r: RunResults, vector: str, analysis: str, metric: str, claimed: str, best: bool,
                s: VerdictSettings) -> tuple[str, str, Any]:
    cands = _group_folds(r, vector, analysis, metric)
    if claimed not in cands:
        raise Missing(f"{vector} {analysis}: {claimed}")
    return rank_verdict(cands, claimed, _ratio(r, vector, analysis), s.alpha, best=best)


def _rank_rule(what: str, s: VerdictSettings) -> str:
    return (f"{what}: the claimed group against the observed extreme (or the runner-up when it is the extreme), "
            f"corrected t-test on the same folds at α = {s.alpha:g}: holds if significantly apart in the claimed "
            "direction, contradicted if significantly apart the other way, else inconclusive")


@rule(f"subtraction.accuracy.{FP}", f"subtraction.roc.{FP}", f"subtraction.accuracy.{GSP}", f"subtraction.roc.{GSP}")
def _subtraction(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    _, which, vector = claim["id"].split(".")
    metric = "accuracy" if which == "accuracy" else "weighted_roc_auc"
    extreme, other, c = _group_rank(r, vector, "subtraction", metric, str(claim["value"]), False, s)
    t = r.impact(vector, "subtraction").set_index("group")
    change = float(t.at[extreme, metric]) - float(t.at[extreme, f"full_{metric}"])
    shown = f"{extreme} ({100 * change:+.2f} pp)" if metric == "accuracy" else f"{extreme} ({change:+.3f})"
    scale, unit, digits = (100.0, "pp", 1) if metric == "accuracy" else (1.0, "", 3)
    return tested(f"largest drop: {shown}; claimed vs {other}",
                  _rank_rule("removing the claimed group lowers the metric most", s), [c], "paired",
                  (scale, unit, digits))


@rule(f"subtraction.torsion_drop.{GSP}")
def _torsion_drop(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    """The change when torsion is removed against the published -10 points: this run's change
    has the paired SE against the full run; the dissertation's is the binomial SE of a
    difference of two accuracies at n = 300 (unpaired: its folds are not known)."""
    t = r.impact(GSP, "subtraction")
    row = t[t["group"] == "torsion"]
    if row.empty:
        raise Missing("torsion")
    row = row.iloc[0]
    change = float(row["accuracy"]) - float(row["full_accuracy"])
    se = float(row["change_se"]) if "change_se" in row and row["change_se"] == row["change_se"] else math.nan
    published = float(claim["value"]) / 100.0
    full_pub = _published_percent(f"boosting_tree.accuracy.{GSP}") / 100.0  # the best GSP run the drop is from
    pub_se = math.hypot(binomial_standard_error_at(full_pub), binomial_standard_error_at(full_pub + published))
    c = against_published(change, se, published, pub_se, s.margin_pp / 100.0, s.alpha)
    p_change = row.get("change_p_value", math.nan)
    text = f"{100 * change:+.2f} pp" + (f" ± {100 * se:.1f} (vs the full run: p {float(p_change):.3f})" if math.isfinite(se) else "")
    return tested(text, _published_rule(s, "pp", s.margin_pp), [c], "published")


@rule(f"singleton.distance.{FP}", f"singleton.torsion.{GSP}", f"singleton.symmetry.{FP}", f"singleton.symmetry.{GSP}")
def _singleton_value(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    from .claims import published_accuracy

    _, group, vector = claim["id"].split(".")
    t = r.impact(vector, "singleton")
    row = t[t["group"] == group]
    if row.empty:
        raise Missing(group)
    row = row.iloc[0]
    se = float(row["accuracy_se"]) if "accuracy_se" in row else math.nan
    return published_accuracy(float(row["accuracy"]), se, float(claim["value"]), s)


@rule(f"singleton.strongest.{FP}", f"singleton.strongest.{GSP}")
def _singleton_strongest(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    vector = _tail(claim)[0]
    parts, texts, units = [], [], []
    for metric in ("accuracy", "weighted_roc_auc"):
        extreme, other, c = _group_rank(r, vector, "singleton", metric, str(claim["value"]), True, s)
        parts.append(c)
        scale, unit, digits = (100.0, "pp", 1) if metric == "accuracy" else (1.0, "", 3)
        units.append((scale, unit, digits))
        texts.append(f"{'accuracy' if metric == 'accuracy' else 'ROC'}: {extreme} strongest; claimed vs {other} "
                     f"{c.interval(scale, digits)} {unit}".rstrip())
    return tested("; ".join(texts),
                  _rank_rule("the claimed group alone is the strongest, by accuracy and by ROC area", s),
                  parts, "paired", units, interval="")


@rule("singleton.weakest")
def _singleton_weakest(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    parts, texts = [], []
    for vector in (FP, GSP):
        try:
            extreme, other, c = _group_rank(r, vector, "singleton", "accuracy", str(claim["value"]), False, s)
        except Missing:
            continue
        acc = float(r.impact(vector, "singleton").set_index("group").at[extreme, "accuracy"])
        parts.append(c)
        texts.append(f"{VECTOR_SHORT.get(vector, vector)}: {extreme} ({_pct(100 * acc)}), claimed vs {other} "
                     f"{c.interval(100)} pp")
    if not parts:
        raise Missing("singleton tables")
    return tested("; ".join(texts),
                  _rank_rule("the claimed group alone is the weakest by accuracy on every vector", s),
                  parts, "paired", interval="")

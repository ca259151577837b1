"""Claim rules of Section 5.3: the information-gain ranking (5.3.1) and the attribute groups'
impact, removed one at a time (subtraction) or used alone (singleton) (5.3.2)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from cloudsig.catalog.figures import VECTOR_SHORT

from .claims import Outcome, _both, _both_vectors, _numeric, _pct, _tail, rule
from .inputs import FP, GSP, Missing, RunResults


# 5.3 --------------------------------------------------------------------
@rule("infogain.size_class_first")
def _ig_first(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    tops = _both_vectors(r, lambda v: str(r.info_gain(v).sort_values("rank").iloc[0]["attribute"]))
    text = ", ".join(f"{VECTOR_SHORT.get(v, v)}: {a}" for v, a in tops.items())
    return text, _both([a == "size_class" for a in tops.values()]), "rank 1 of the information-gain ranking (info_gain.csv) on every vector"


@rule("infogain.lowest")
def _ig_lowest(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    from cloudsig.learning.infogain import group_info_gain

    def bottom(v: str) -> list[str]:
        per = group_info_gain(r.info_gain(v), by="descriptor")
        return list(per["descriptor"].iloc[-2:])[::-1]

    lows = _both_vectors(r, bottom)
    want = set(claim["value"])
    exact = [set(b) == want for b in lows.values()]
    some = [bool(set(b) & want) for b in lows.values()]
    holds = "yes" if all(exact) else ("partly" if any(some) else "no")
    text = "; ".join(f"{VECTOR_SHORT.get(v, v)}: {', '.join(b)}" for v, b in lows.items())
    return text, holds, "two descriptors with the lowest best-attribute gain are A2 and poly on every vector yes, any overlap partly"


def _impact_pick(r: RunResults, vector: str, analysis: str, metric: str, lowest: bool) -> tuple[list[str], Any]:
    t = r.impact(vector, analysis)
    col = metric
    ordered = t.sort_values(col, ascending=lowest, kind="stable")
    return list(ordered["group"]), ordered


@rule(f"subtraction.accuracy.{FP}", f"subtraction.roc.{FP}", f"subtraction.accuracy.{GSP}", f"subtraction.roc.{GSP}")
def _subtraction(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    _, which, vector = claim["id"].split(".")
    metric = "accuracy" if which == "accuracy" else "weighted_roc_auc"
    groups, t = _impact_pick(r, vector, "subtraction", metric, lowest=True)
    top = t.iloc[0]
    change = float(top[metric]) - float(top[f"full_{metric}"])
    value = f"{top['group']} ({'%+.2f pp' % (100 * change) if metric == 'accuracy' else '%+.3f' % change})"
    rank = groups.index(claim["value"]) + 1 if claim["value"] in groups else 0
    holds = "yes" if rank == 1 else ("partly" if 0 < rank <= 2 else "no")
    return value, holds, f"largest drop when removed yes, second largest partly (published group ranks {rank})"


@rule(f"subtraction.torsion_drop.{GSP}")
def _torsion_drop(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    t = r.impact(GSP, "subtraction")
    row = t[t["group"] == "torsion"]
    if row.empty:
        raise Missing("torsion")
    change = 100 * (float(row.iloc[0]["accuracy"]) - float(row.iloc[0]["full_accuracy"]))
    value, holds, rule_text = _numeric("percent", float(claim["value"]), change)
    return value.replace(" %", " pp"), holds, rule_text


@rule(f"singleton.distance.{FP}", f"singleton.torsion.{GSP}", f"singleton.symmetry.{FP}", f"singleton.symmetry.{GSP}")
def _singleton_value(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    _, group, vector = claim["id"].split(".")
    t = r.impact(vector, "singleton")
    row = t[t["group"] == group]
    if row.empty:
        raise Missing(group)
    return _numeric("percent", float(claim["value"]), 100 * float(row.iloc[0]["accuracy"]))


@rule(f"singleton.strongest.{FP}", f"singleton.strongest.{GSP}")
def _singleton_strongest(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    vector = _tail(claim)[0]
    acc_groups, ta = _impact_pick(r, vector, "singleton", "accuracy", lowest=False)
    roc_groups, tr = _impact_pick(r, vector, "singleton", "weighted_roc_auc", lowest=False)
    checks = [acc_groups[0] == claim["value"], roc_groups[0] == claim["value"]]
    text = (f"accuracy: {acc_groups[0]} ({_pct(100 * float(ta.iloc[0]['accuracy']))}); "
            f"ROC: {roc_groups[0]} ({float(tr.iloc[0]['weighted_roc_auc']):.3f})")
    return text, _both(checks), "strongest group alone by accuracy and by ROC area yes, by one partly"


@rule("singleton.weakest")
def _singleton_weakest(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    lows = _both_vectors(r, lambda v: _impact_pick(r, v, "singleton", "accuracy", lowest=True)[1].iloc[0])
    text = "; ".join(f"{VECTOR_SHORT.get(v, v)}: {row['group']} ({_pct(100 * float(row['accuracy']))})"
                     for v, row in lows.items())
    return text, _both([row["group"] == claim["value"] for row in lows.values()]), "weakest group alone by accuracy on every vector (partly: one)"

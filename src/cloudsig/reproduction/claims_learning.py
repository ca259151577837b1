"""Claim rules of Section 5.2: the decision tree and the primitive models (5.2.1), the ensembles,
best models, the two feature vectors compared, learnability and invariance (5.2.2).

Comparisons between runs use the corrected resampled t-test on their common folds (every run
of a configuration shares its folds: same labels, same seed), with McNemar's test on the same
objects as a second opinion in the rule's text; see :mod:`.evidence`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from cloudsig.catalog.figures import MODEL_FAMILIES, VECTOR_SHORT
from cloudsig.learning.metrics.uncertainty import mean_estimate

from .claims import (
    Outcome,
    _both_vectors,
    _descriptive,
    _exact,
    _model_text,
    _pct,
    _published_rule,
    _tail,
    PP,
    equivalence_rule,
    fold_means,
    paired,
    published_accuracy,
    rule,
    tested,
)
from .evidence import (
    CONTRADICTED,
    HOLDS,
    INCONCLUSIVE,
    NOT_TESTED,
    VerdictSettings,
    against_published,
    binomial_standard_error_at,
    fold_test,
    format_p,
    paired_equivalence,
    rank_verdict,
    superiority,
)
from .inputs import FP, GSP, VECTORS, Missing, RunResults

_ENSEMBLES = tuple(m for f in ("bagging", "boosting", "stacking") for m in MODEL_FAMILIES[f])


def _short(vector: str) -> str:
    return VECTOR_SHORT.get(vector, vector)


def _superiority_rule(settings: VerdictSettings, what: str) -> str:
    return (f"{what}; corrected resampled t-test on the same folds at α = {settings.alpha:g}: holds if "
            "significantly better, contradicted if significantly worse, else inconclusive")


# 5.2.1 ------------------------------------------------------------------
@rule(f"tree.accuracy.{FP}", f"tree.accuracy.{GSP}")
def _tree_accuracy(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    metrics = r.run(_tail(claim)[0], "tree")
    return published_accuracy(float(metrics["accuracy"]), float(metrics.get("accuracy_se", math.nan)),
                              float(claim["value"]), s)


@rule(*[f"tree.{k}.{v}" for k in ("n_correct", "n_incorrect") for v in VECTORS])
def _tree_counts(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    """A count of (in)correctly classified objects is an accuracy times n: tested as one."""
    key, vector = claim["id"].split(".")[1:3]
    metrics = r.run(vector, "tree")
    if metrics.get(key) is None:
        raise Missing(key)
    n = int(metrics["n_correct"]) + int(metrics["n_incorrect"])
    value, published = float(metrics[key]), float(claim["value"])
    se = float(metrics.get("accuracy_se", math.nan)) * n
    pub_se = binomial_standard_error_at(published / 300.0) * 300.0
    margin = s.margin_pp / 100.0 * n
    c = against_published(value, se, published, pub_se, margin, s.alpha)
    return tested(f"{value:g} of {n}", _published_rule(s, "objects", margin), [c], "published", (1.0, "objects", 1))


@rule(*[f"tree.{k}.{v}" for k in ("n_leaves", "n_nodes") for v in VECTORS])
def _tree_size(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    """The tree's size against Table 5.1; its uncertainty is the spread of the ten fold trees'
    sizes (each grown on nine tenths of the objects), the published one unknown (0)."""
    key, vector = claim["id"].split(".")[1:3]
    metrics = r.run(vector, "tree")
    if metrics.get(key) is None:
        raise Missing(key)
    per_fold = metrics.get(f"{key}_per_fold") or []
    se = float(np.std(per_fold, ddof=1)) if len(per_fold) > 1 else math.nan
    value, published = float(metrics[key]), float(claim["value"])
    margin = s.margin_relative * published
    c = against_published(value, se, published, 0.0, margin, s.alpha)
    text = f"{value:g}" + (f" (fold trees {np.mean(per_fold):.0f} ± {se:.1f})" if math.isfinite(se) else "")
    rule_text = ("the tree on all objects against Table 5.1, with the fold trees' spread as its SE; "
                 + equivalence_rule(s, f"{100 * s.margin_relative:.0f} % ({margin:g})"))
    return tested(text, rule_text, [c], "published", (1.0, "", 1))


def _roc_against_published(metrics: Mapping[str, Any], published: float, s: VerdictSettings) -> Outcome:
    from .inputs import _fold_array

    folds = _fold_array(metrics, "weighted_roc_auc", "run")
    se = mean_estimate(folds, float(metrics["test_train_ratio"]), s.alpha).standard_error
    value = float(metrics["weighted_roc_auc"])
    c = against_published(value, se, published, 0.0, s.margin_roc, s.alpha)
    rule_text = ("this run's weighted ROC area (± its corrected SE over the folds) against the published value; "
                 + equivalence_rule(s, f"{s.margin_roc:g}"))
    return tested(f"{value:.3f} ± {se:.3f}", rule_text, [c], "published", (1.0, "", 3))


@rule(f"tree.weighted_roc_auc.{FP}", f"tree.weighted_roc_auc.{GSP}")
def _tree_roc(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _roc_against_published(r.run(_tail(claim)[0], "tree"), float(claim["value"]), s)


@rule(f"tree.build_time_s.{FP}", f"tree.build_time_s.{GSP}")
def _tree_time(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    value = r.run(_tail(claim)[0], "tree").get("build_time_s")
    if value is None:
        raise Missing("build_time_s")
    return Outcome(f"{float(value):.3f} s", NOT_TESTED, "a timing depends on the machine: shown, not judged",
                   basis="machine")


@rule("tree.root")
def _root(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    roots = _both_vectors(r, lambda v: (r.selection(v).get("root") or {}).get("group", "none"))
    text = ", ".join(f"{_short(v)}: {g}" for v, g in roots.items())
    return Outcome(text, _descriptive([g == "size_class" for g in roots.values()]),
                   "root of the tree fitted on all objects is size class (attribute_selection.json); "
                   "inconclusive: on one vector")


def _first_level(r: RunResults, vector: str) -> list[str]:
    return [e["descriptor"] for e in r.selection(vector).get("first_level", [])]


@rule("tree.first_level_symmetry")
def _first_sym(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    levels = _both_vectors(r, lambda v: _first_level(r, v))
    text = "; ".join(f"{_short(v)}: {', '.join(dict.fromkeys(ds)) or '—'}" for v, ds in levels.items())
    return Outcome(text, _descriptive(["symmetry" in ds for ds in levels.values()]),
                   "symmetry among the first-level attributes; inconclusive: on one vector")


@rule(f"tree.first_level.{FP}", f"tree.first_level.{GSP}")
def _first_set(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    got = list(dict.fromkeys(_first_level(r, _tail(claim)[0])))
    want = set(claim["value"])
    common = want & set(got)
    verdict = HOLDS if set(got) == want else (INCONCLUSIVE if common else CONTRADICTED)
    return Outcome(", ".join(got) or "—", verdict,
                   f"same descriptors holds, some shared inconclusive, none contradicted ({len(common)} of {len(want)} shared)")


@rule(f"mlp.hidden.{FP}", f"mlp.hidden.{GSP}")
def _hidden(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    value = r.run(_tail(claim)[0], "mlp").get("mlp_hidden_units")
    if value is None:
        raise Missing("mlp_hidden_units")
    return _exact(int(value), claim["value"])


def _candidates(r: RunResults, runs: Sequence[tuple[str, str]], metric: str = "accuracy") -> dict[str, np.ndarray]:
    out = {}
    for vector, model in runs:
        try:
            out[f"{vector}|{model}"] = r.folds(vector, model, metric=metric)
        except Missing:
            continue
    return out


def _rank_outcome(r: RunResults, runs: Sequence[tuple[str, str]], claimed: tuple[str, str], s: VerdictSettings,
                  best: bool, what: str, metric: str = "accuracy") -> Outcome:
    """The claim "``claimed`` is the best (worst) of ``runs`` by ``metric``" (:func:`rank_verdict`)."""
    cands = _candidates(r, runs, metric)
    key = f"{claimed[0]}|{claimed[1]}"
    if key not in cands:
        raise Missing(f"{claimed[1]} on {claimed[0]}")
    if len(cands) < 2:
        raise Missing("another model to compare with")
    ratio = r.test_train_ratio(*claimed)
    extreme, other, c = rank_verdict(cands, key, ratio, s.alpha, best=best)
    ev, em = extreme.split("|")
    ov, om = other.split("|")
    scale, unit, digits = (100.0, "pp", 1) if metric == "accuracy" else (1.0, "", 3)
    value = float(np.mean(cands[extreme]))
    shown = _model_text(em, value, percent=metric == "accuracy")
    if len({v for v, _ in runs}) > 1:
        shown += f" on {_short(ev)}"
    versus = f"{_model_text(om)}" + (f" on {_short(ov)}" if len({v for v, _ in runs}) > 1 else "")
    mc = ""
    if metric == "accuracy":
        from .claims import mcnemar_text

        mc = mcnemar_text(r, claimed, (ov, om))
    word = "best" if best else "worst"
    rule_text = (f"{what}: the claimed model against {'the runner-up' if extreme == key else 'the observed ' + word} "
                 f"({versus}); corrected t-test at α = {s.alpha:g}: holds if the claimed model is significantly "
                 f"{'ahead' if best else 'behind'}, contradicted if significantly {'behind' if best else 'ahead'}"
                 + (f"; {mc}" if mc else ""))
    return tested(f"{word}: {shown}", rule_text, [c], "paired", (scale, unit, digits))


def _runs(vector: str, models: Sequence[str] | None, r: RunResults) -> list[tuple[str, str]]:
    rows = r.models(vector, models)
    return [(vector, str(m)) for m in rows["model"]]


@rule("primitive.best_gsp")
def _best_primitive(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _rank_outcome(r, _runs(GSP, MODEL_FAMILIES["primitive"], r), (GSP, "tree"), s, True,
                         "the tree is the most accurate primitive model")


@rule("primitive.forest_lowest_gsp")
def _forest_lowest(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _rank_outcome(r, _runs(GSP, MODEL_FAMILIES["primitive"], r), (GSP, "forest"), s, False,
                         "the forest is the least accurate primitive model")


def _fp_beats_gsp(model: str, r: RunResults, s: VerdictSettings) -> Outcome:
    test, mc = paired(r, (FP, model), (GSP, model), s)
    c = superiority(test)
    fp, gsp = r.model_value(FP, model, "accuracy"), r.model_value(GSP, model, "accuracy")
    return tested(f"FP {_pct(100 * fp)}, GSP {_pct(100 * gsp)}",
                  _superiority_rule(s, "FP accuracy > GSP accuracy") + (f"; {mc}" if mc else ""), [c], "paired")


@rule("primitive.forest_fp_beats_gsp")
def _forest_fp(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _fp_beats_gsp("forest", r, s)


@rule("primitive.mlp_fp_beats_gsp")
def _mlp_fp(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _fp_beats_gsp("mlp", r, s)


@rule("primitive.roc_vs_accuracy_gsp")
def _roc_vs_acc(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    parts, texts = [], []
    for m in ("mlp", "forest"):
        try:
            acc, _ = paired(r, (GSP, "tree"), (GSP, m), s)
            roc, _ = paired(r, (GSP, m), (GSP, "tree"), s, metric="weighted_roc_auc")
        except Missing:
            continue
        a, b = superiority(acc), superiority(roc)
        parts += [a, b]
        texts.append(f"{m}: accuracy {a.interval(100)} pp below the tree (p {format_p(a.p_value)}), "
                     f"ROC {b.interval(1, 3)} above (p {format_p(b.p_value)})")
    if not parts:
        raise Missing("mlp or forest")
    return tested("; ".join(texts),
                  _superiority_rule(s, "each of net and forest: lower accuracy and higher ROC area than the tree "
                                       "(every part must hold)"), parts, "paired",
                  [PP, (1.0, "", 3)] * (len(parts) // 2), interval="")


def _consistency(r: RunResults, names: Sequence[str] | None, s: VerdictSettings) -> Outcome:
    """"FP is the more consistent vector": per fold, the spread (sd) of the models' fold
    accuracies on each vector; the paired test of GSP's spread minus FP's on the same folds."""
    spreads, texts = {}, []
    for v in VECTORS:
        models = list(r.models(v, names)["model"])
        if len(models) < 2:
            raise Missing("fewer than two models")
        per_model = np.array([r.folds(v, m) for m in models])
        spreads[v] = np.std(per_model, axis=0, ddof=1)
        texts.append(f"{_short(v)} {100 * float(r.models(v, names)['accuracy'].std(ddof=0)):.2f} pp")
    test = fold_test(spreads[GSP], spreads[FP], r.test_train_ratio(FP, models[0]), s.alpha)
    c = superiority(test)
    return tested("std of accuracy across models: " + ", ".join(texts),
                  _superiority_rule(s, "FP's spread of accuracy across the models is lower (per fold, the models' sd; "
                                       "GSP minus FP)"), [c], "paired")


@rule("primitive.fp_consistent")
def _fp_consistent_primitive(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _consistency(r, MODEL_FAMILIES["primitive"], s)


# 5.2.2 ------------------------------------------------------------------
@rule(f"bagging_forest.accuracy.{FP}", f"bagging_tree.accuracy.{GSP}", f"boosting_tree.accuracy.{GSP}",
      f"stacking_mlp.accuracy.{FP}")
def _model_accuracy(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    model, _, vector = claim["id"].split(".")
    accuracy = r.model_value(vector, model, "accuracy")
    try:
        se = r.model_value(vector, model, "accuracy_se")
    except (KeyError, Missing):
        se = math.nan  # a summary from before the uncertainty columns
    return published_accuracy(accuracy, se, float(claim["value"]), s)


@rule(f"boosting_tree.weighted_roc_auc.{FP}")
def _model_roc(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    model, _, vector = claim["id"].split(".")
    return _roc_against_published(r.run(vector, model), float(claim["value"]), s)


@rule(f"best.{FP}", f"best.{GSP}")
def _best(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    vector = _tail(claim)[0]
    runs = _runs(vector, None, r)
    if (vector, claim["value"]) not in runs:
        best = r.best(vector)
        return Outcome(_model_text(best["model"], best["accuracy"]), NOT_TESTED, f"{claim['value']} not run")
    return _rank_outcome(r, runs, (vector, str(claim["value"])), s, True, f"{claim['value']} is the most accurate model")


@rule(f"best_roc.{FP}", f"best_roc.{GSP}")
def _best_roc(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    vector = _tail(claim)[0]
    runs = _runs(vector, None, r)
    if (vector, claim["value"]) not in runs:
        return Outcome("—", NOT_TESTED, f"{claim['value']} not run")
    return _rank_outcome(r, runs, (vector, str(claim["value"])), s, True,
                         f"{claim['value']} has the highest weighted ROC area", metric="weighted_roc_auc")


@rule("best_stacking")
def _best_stacking(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    runs = [run for v in VECTORS for run in _runs(v, MODEL_FAMILIES["stacking"], r)]
    return _rank_outcome(r, runs, (FP, "stacking_mlp"), s, True,
                         "stacking with a network meta classifier on FP is the most accurate stacking run")


@rule("ensembles_beat_primitive")
def _ensembles(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    parts, texts = [], []
    for v in VECTORS:
        try:
            ens = r.models(v, _ENSEMBLES).sort_values("accuracy", ascending=False, kind="stable").iloc[0]
            pri = r.models(v, MODEL_FAMILIES["primitive"]).sort_values("accuracy", ascending=False, kind="stable").iloc[0]
            test, _ = paired(r, (v, str(ens["model"])), (v, str(pri["model"])), s)
        except Missing:
            continue
        c = superiority(test)
        parts.append(c)
        texts.append(f"{_short(v)}: {_model_text(str(ens['model']), float(ens['accuracy']))} vs "
                     f"{_model_text(str(pri['model']), float(pri['accuracy']))}, Δ {c.interval(100)} pp")
    if not parts:
        raise Missing("ensemble and primitive models")
    return tested("; ".join(texts), _superiority_rule(s, "the best ensemble beats the best primitive model on every vector"),
                  parts, "paired", interval="")


def _family_extreme(r: RunResults, family: str, worst: bool, s: VerdictSettings) -> Outcome:
    """A family's mean accuracy over its models is the highest (lowest) of the ensemble families:
    per fold, each family's mean over its models; the family against each other, paired."""
    parts, texts = [], []
    for v in VECTORS:
        members = {f: [m for m in MODEL_FAMILIES[f] if m in set(r.models(v)["model"])]
                   for f in ("bagging", "boosting", "stacking")}
        members = {f: ms for f, ms in members.items() if ms}
        if family not in members or len(members) < 2:
            continue
        try:
            means = {f: fold_means(r, v, ms) for f, ms in members.items()}
        except Missing:
            continue
        ratio = r.test_train_ratio(v, members[family][0])
        for other in members:
            if other == family:
                continue
            a, b = (means[other], means[family]) if worst else (means[family], means[other])
            c = superiority(fold_test(a, b, ratio, s.alpha))
            parts.append(c)
            shown = c.negated() if worst else c  # the text reads "family minus other" either way
            texts.append(f"{_short(v)} {family} − {other}: {shown.interval(100)} pp")
    if not parts:
        raise Missing(f"{family} and another ensemble family")
    word = "lowest" if worst else "highest"
    return tested("; ".join(texts),
                  _superiority_rule(s, f"{family}'s mean accuracy over its models is the {word} of the ensemble "
                                       "families, against each other family on every vector"),
                  parts, "paired", interval="")


@rule("bagging_best_family")
def _bagging_best(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _family_extreme(r, "bagging", False, s)


@rule("stacking_worst_family")
def _stacking_worst(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    return _family_extreme(r, "stacking", True, s)


@rule("fp_more_consistent")
def _fp_consistent(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    common = sorted(set(r.models(FP)["model"]) & set(r.models(GSP)["model"]))
    return _consistency(r, common, s)


@rule("vectors_similar")
def _similar(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    best = {v: r.models(v).sort_values("accuracy", ascending=False, kind="stable").iloc[0] for v in VECTORS}
    test, mc = paired(r, (FP, str(best[FP]["model"])), (GSP, str(best[GSP]["model"])), s)
    c = paired_equivalence(test, s.margin_pp / 100.0)
    text = (f"best FP {_model_text(str(best[FP]['model']), float(best[FP]['accuracy']))}, "
            f"best GSP {_model_text(str(best[GSP]['model']), float(best[GSP]['accuracy']))}")
    rule_text = ("best FP minus best GSP, paired on the same folds (corrected SE); "
                 + equivalence_rule(s, f"{s.margin_pp:g} pp") + (f"; {mc}" if mc else ""))
    return tested(text, rule_text, [c], "paired")


@rule("learnable")
def _learnable(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    top = r.summary.sort_values("accuracy", ascending=False, kind="stable").iloc[0]
    metrics = r.run(str(top["vector"]), str(top["model"]))
    low, high = float(metrics.get("accuracy_ci_low", math.nan)), float(metrics.get("accuracy_ci_high", math.nan))
    chance = 1.0 / max(r.manifest["class"].nunique(), 1)
    if not (math.isfinite(low) and math.isfinite(high)):
        verdict = INCONCLUSIVE
    else:
        verdict = HOLDS if low >= 0.5 else (CONTRADICTED if high < 0.5 else INCONCLUSIVE)
    return Outcome(f"{_model_text(str(top['model']), float(top['accuracy']))} on {_short(str(top['vector']))} "
                   f"[{100 * low:.1f}, {100 * high:.1f}]; chance {_pct(100 * chance)}", verdict,
                   f"the best run's {100 * (1 - s.alpha):g} % interval: holds if it lies above 50 %, "
                   "contradicted if below, else inconclusive", None,
                   f"[{100 * low:.1f}, {100 * high:.1f}] %", "published")


@rule("invariance")
def _invariance(claim: Mapping[str, Any], r: RunResults, s: VerdictSettings) -> Outcome:
    rep = r.invariance()
    rep = rep[rep["align"] == "none"] if "none" in set(rep["align"]) else rep
    cols = [c for c in rep.columns if c.endswith("_within_noise")]
    flags = rep[cols].astype(str).apply(lambda col: col.str.lower() == "true").to_numpy().ravel()
    share = float(flags.mean()) if len(flags) else float("nan")
    verdict = HOLDS if share == 1.0 else (INCONCLUSIVE if share >= 0.5 else CONTRADICTED)
    return Outcome(f"{int(flags.sum())} of {len(flags)} (group, transform) pairs within noise ({100 * share:.0f} %)",
                   verdict, "every feature group within 2 × the shuffle noise floor under translation, scaling, "
                            "rotation (align: none) holds; at least half inconclusive; fewer contradicted")


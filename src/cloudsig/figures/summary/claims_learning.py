"""Claim rules of Section 5.2: the decision tree and the primitive models (5.2.1), the ensembles,
best models, the two feature vectors compared, learnability and invariance (5.2.2)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from cloudsig.catalog.figures import MODEL_FAMILIES, VECTOR_SHORT

from .claims import Outcome, _both, _both_vectors, _model_text, _numeric, _pct, _tail, rule
from .inputs import FP, GSP, VECTORS, Missing, RunResults


# 5.2.1 ------------------------------------------------------------------
@rule(*[f"tree.{k}.{v}" for k in ("accuracy", "build_time_s", "n_leaves", "n_nodes", "weighted_roc_auc",
                                  "n_correct", "n_incorrect") for v in VECTORS])
def _tree(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    key, vector = claim["id"].split(".")[1:3]
    metrics = r.run(vector, "tree")
    value = metrics.get(key)
    if value is None:
        raise Missing(key)
    value = float(value) * (100.0 if key == "accuracy" else 1.0)
    return _numeric(claim["kind"], float(claim["value"]), value)


@rule("tree.root")
def _root(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    roots = _both_vectors(r, lambda v: (r.selection(v).get("root") or {}).get("group", "none"))
    text = ", ".join(f"{VECTOR_SHORT.get(v, v)}: {g}" for v, g in roots.items())
    return text, _both([g == "size_class" for g in roots.values()]), "root of the tree fitted on all objects is size class (attribute_selection.json)"


def _first_level(r: RunResults, vector: str) -> list[str]:
    return [e["descriptor"] for e in r.selection(vector).get("first_level", [])]


@rule("tree.first_level_symmetry")
def _first_sym(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    levels = _both_vectors(r, lambda v: _first_level(r, v))
    text = "; ".join(f"{VECTOR_SHORT.get(v, v)}: {', '.join(dict.fromkeys(ds)) or '—'}" for v, ds in levels.items())
    return text, _both(["symmetry" in ds for ds in levels.values()]), "symmetry among the first-level attributes"


@rule(f"tree.first_level.{FP}", f"tree.first_level.{GSP}")
def _first_set(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    got = list(dict.fromkeys(_first_level(r, _tail(claim)[0])))
    want = set(claim["value"])
    common = want & set(got)
    holds = "yes" if set(got) == want else ("partly" if common else "no")
    return ", ".join(got) or "—", holds, f"same descriptors yes, some shared partly ({len(common)} of {len(want)} shared)"


@rule(f"mlp.hidden.{FP}", f"mlp.hidden.{GSP}")
def _hidden(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    value = r.run(_tail(claim)[0], "mlp").get("mlp_hidden_units")
    if value is None:
        raise Missing("mlp_hidden_units")
    return _numeric("exact", claim["value"], int(value))


def _argbest(rows: Any, metric: str = "accuracy", worst: bool = False) -> tuple[str, float]:
    rows = rows.sort_values(metric, ascending=worst, kind="stable")
    return str(rows.iloc[0]["model"]), float(rows.iloc[0][metric])


@rule("primitive.best_gsp")
def _best_primitive(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    model, acc = _argbest(r.models(GSP, MODEL_FAMILIES["primitive"]))
    return _model_text(model, acc), "yes" if model == "tree" else "no", "the most accurate primitive model is the tree"


@rule("primitive.forest_lowest_gsp")
def _forest_lowest(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    rows = r.models(GSP, MODEL_FAMILIES["primitive"])
    if "forest" not in set(rows["model"]) or len(rows) < 2:
        raise Missing("forest and another primitive model")
    model, acc = _argbest(rows, worst=True)
    return f"least accurate: {_model_text(model, acc)}", "yes" if model == "forest" else "no", "the least accurate primitive model is the forest"


def _fp_beats_gsp(model: str, r: RunResults) -> Outcome:
    fp, gsp = r.model_value(FP, model, "accuracy"), r.model_value(GSP, model, "accuracy")
    return f"FP {_pct(100 * fp)}, GSP {_pct(100 * gsp)}", "yes" if fp > gsp else "no", "FP accuracy > GSP accuracy"


@rule("primitive.forest_fp_beats_gsp")
def _forest_fp(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    return _fp_beats_gsp("forest", r)


@rule("primitive.mlp_fp_beats_gsp")
def _mlp_fp(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    return _fp_beats_gsp("mlp", r)


@rule("primitive.roc_vs_accuracy_gsp")
def _roc_vs_acc(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    t_acc, t_roc = r.model_value(GSP, "tree", "accuracy"), r.model_value(GSP, "tree", "weighted_roc_auc")
    checks, parts = [], []
    for m in ("mlp", "forest"):
        try:
            acc, roc = r.model_value(GSP, m, "accuracy"), r.model_value(GSP, m, "weighted_roc_auc")
        except Missing:
            continue
        checks.append(acc < t_acc and roc > t_roc)
        parts.append(f"{m}: {_pct(100 * acc)} / {roc:.3f}")
    if not checks:
        raise Missing("mlp or forest")
    text = f"tree {_pct(100 * t_acc)} / {t_roc:.3f}; " + "; ".join(parts)
    return text, _both(checks), "each of net and forest: lower accuracy and higher ROC area than the tree (partly: one)"


def _consistency(r: RunResults, names: Sequence[str] | None) -> Outcome:
    stds = {}
    for v in VECTORS:
        rows = r.models(v, names)
        if len(rows) < 2:
            raise Missing("fewer than two models")
        stds[v] = float(rows["accuracy"].std(ddof=0)) * 100
    text = f"std of accuracy across models: FP {stds[FP]:.2f} pp, GSP {stds[GSP]:.2f} pp"
    return text, "yes" if stds[FP] < stds[GSP] else "no", "FP's standard deviation of accuracy across the models is lower"


@rule("primitive.fp_consistent")
def _fp_consistent_primitive(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    return _consistency(r, MODEL_FAMILIES["primitive"])


# 5.2.2 ------------------------------------------------------------------
@rule(f"bagging_forest.accuracy.{FP}", f"bagging_tree.accuracy.{GSP}", f"boosting_tree.accuracy.{GSP}",
      f"stacking_mlp.accuracy.{FP}", f"boosting_tree.weighted_roc_auc.{FP}")
def _model_metric(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    model, metric, vector = claim["id"].split(".")
    value = r.model_value(vector, model, metric) * (100.0 if metric == "accuracy" else 1.0)
    return _numeric(claim["kind"], float(claim["value"]), value)


def _rank_of(rows: Any, model: str, metric: str) -> int:
    ordered = list(rows.sort_values(metric, ascending=False, kind="stable")["model"])
    return ordered.index(model) + 1 if model in ordered else 0


@rule(f"best.{FP}", f"best.{GSP}")
def _best(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    vector = _tail(claim)[0]
    best = r.best(vector)
    rows = r.models(vector)
    if claim["value"] not in set(rows["model"]):
        return _model_text(best["model"], best["accuracy"]), "not tested", f"{claim['value']} not run"
    rank = _rank_of(rows, claim["value"], "accuracy")
    holds = "yes" if best["model"] == claim["value"] else ("partly" if rank <= 3 else "no")
    return (_model_text(best["model"], best["accuracy"]), holds,
            f"same best model (best_models.json) yes, published model in the top 3 partly (rank {rank} of {len(rows)})")


@rule(f"best_roc.{FP}", f"best_roc.{GSP}")
def _best_roc(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    vector = _tail(claim)[0]
    rows = r.models(vector)
    model, roc = _argbest(rows, "weighted_roc_auc")
    if claim["value"] not in set(rows["model"]):
        return _model_text(model, roc, percent=False), "not tested", f"{claim['value']} not run"
    rank = _rank_of(rows, claim["value"], "weighted_roc_auc")
    holds = "yes" if model == claim["value"] else ("partly" if rank <= 3 else "no")
    return _model_text(model, roc, percent=False), holds, f"highest ROC area yes, top 3 partly (rank {rank} of {len(rows)})"


@rule("best_stacking")
def _best_stacking(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    rows = r.summary[r.summary["model"].isin(MODEL_FAMILIES["stacking"])]
    if rows.empty:
        raise Missing("stacking")
    rows = rows.sort_values("accuracy", ascending=False, kind="stable")
    top = rows.iloc[0]
    ok_model, ok_vector = top["model"] == "stacking_mlp", top["vector"] == FP
    holds = "yes" if ok_model and ok_vector else ("partly" if ok_model else "no")
    return (f"{_model_text(str(top['model']), float(top['accuracy']))} on {VECTOR_SHORT.get(top['vector'], top['vector'])}",
            holds, "most accurate stacking run: neural-net meta on FP yes, neural-net meta on GSP partly")


def _family_means(r: RunResults, vector: str, families: Sequence[str]) -> dict[str, float]:
    s = r.models(vector)
    out = {}
    for f in families:
        rows = s[s["model"].isin(MODEL_FAMILIES[f])]
        if not rows.empty:
            out[f] = float(rows["accuracy"].mean())
    return out


@rule("ensembles_beat_primitive")
def _ensembles(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    ensemble = [m for f in ("bagging", "boosting", "stacking") for m in MODEL_FAMILIES[f]]
    checks, parts = [], []
    for v in VECTORS:
        try:
            em, ea = _argbest(r.models(v, ensemble))
            pm, pa = _argbest(r.models(v, MODEL_FAMILIES["primitive"]))
        except Missing:
            continue
        checks.append(ea > pa)
        parts.append(f"{VECTOR_SHORT[v]}: ensemble {_pct(100 * ea)} vs primitive {_pct(100 * pa)}")
    if not checks:
        raise Missing("ensemble and primitive models")
    return "; ".join(parts), _both(checks), "best ensemble accuracy > best primitive accuracy on every vector (partly: one)"


def _family_extreme(r: RunResults, family: str, worst: bool) -> Outcome:
    checks, parts = [], []
    for v in VECTORS:
        try:
            means = _family_means(r, v, ("bagging", "boosting", "stacking"))
        except Missing:
            continue
        if family not in means or len(means) < 2:
            continue
        pick = (min if worst else max)(means, key=means.get)
        checks.append(pick == family)
        parts.append(f"{VECTOR_SHORT[v]}: " + ", ".join(f"{f} {_pct(100 * a)}" for f, a in means.items()))
    if not checks:
        raise Missing(f"{family} and another ensemble family")
    word = "lowest" if worst else "highest"
    return "; ".join(parts), _both(checks), f"{family}'s mean accuracy over its models is the {word} of the ensemble families on every vector (partly: one)"


@rule("bagging_best_family")
def _bagging_best(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    return _family_extreme(r, "bagging", worst=False)


@rule("stacking_worst_family")
def _stacking_worst(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    return _family_extreme(r, "stacking", worst=True)


@rule("fp_more_consistent")
def _fp_consistent(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    common = sorted(set(r.models(FP)["model"]) & set(r.models(GSP)["model"]))
    return _consistency(r, common)


@rule("vectors_similar")
def _similar(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    fp, gsp = float(r.models(FP)["accuracy"].max()), float(r.models(GSP)["accuracy"].max())
    d = 100 * abs(fp - gsp)
    holds = "yes" if d <= 5 else ("partly" if d <= 10 else "no")
    return f"best FP {_pct(100 * fp)}, best GSP {_pct(100 * gsp)}", holds, f"|Δ best accuracy| ≤ 5 pp yes, ≤ 10 pp partly (Δ = {d:.2f} pp)"


@rule("learnable")
def _learnable(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    s = r.summary
    top = s.sort_values("accuracy", ascending=False, kind="stable").iloc[0]
    chance = 1.0 / max(r.manifest["class"].nunique(), 1)
    acc = float(top["accuracy"])
    holds = "yes" if acc >= 0.5 else ("partly" if acc >= 5 * chance else "no")
    return (f"{_model_text(str(top['model']), acc)} on {VECTOR_SHORT.get(top['vector'], top['vector'])}; chance {_pct(100 * chance)}",
            holds, "best accuracy ≥ 50 % yes, ≥ 5 × chance partly")


@rule("invariance")
def _invariance(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    rep = r.invariance()
    rep = rep[rep["align"] == "none"] if "none" in set(rep["align"]) else rep
    cols = [c for c in rep.columns if c.endswith("_within_noise")]
    flags = rep[cols].astype(str).apply(lambda col: col.str.lower() == "true").to_numpy().ravel()
    share = float(flags.mean()) if len(flags) else float("nan")
    holds = "yes" if share == 1.0 else ("partly" if share >= 0.5 else "no")
    return (f"{int(flags.sum())} of {len(flags)} (group, transform) pairs within noise ({100 * share:.0f} %)", holds,
            "all feature groups within 2 × the shuffle noise floor under translation, scaling, rotation (align: none) yes, ≥ 50 % partly")

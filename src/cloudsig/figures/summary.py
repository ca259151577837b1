"""The reproduction summary: every published number and claim beside this run's value.

The published side comes from ``cloudsig/catalog/dissertation_numbers.yaml`` (transcribed once);
this run's side is computed here from the run's result files, never copied from the YAML. Each
claim id has one rule in :data:`RULES`; a claim whose inputs are missing (a model or vector not
in the configuration) is reported as ``not tested``.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

from cloudsig.catalog.layout import Layout
from cloudsig.catalog.figures import MODEL_FAMILIES, MODEL_LABELS, VECTOR_SHORT, describe

__all__ = [
    "COLUMNS",
    "RULES",
    "RunResults",
    "build_summary",
    "default_paths",
    "load_dissertation_numbers",
    "run_facts",
    "summary_html",
    "summary_markdown",
    "write_summary",
]

FP, GSP = "fourier_polynomial", "gaussian_sinusoid_polynomial"
VECTORS = (FP, GSP)

#: Columns of ``summary.csv`` / ``summary.md``.
COLUMNS = ("section", "claim", "dissertation", "this_run", "holds", "rule", "id")

NUMBERS_PATH = Path(__file__).resolve().parents[1] / "catalog" / "dissertation_numbers.yaml"

HEADER = (
    "# Reproduction summary\n\n"
    "Each row puts a number or claim printed in the dissertation beside the value computed from "
    "this run's results, and says whether the claim holds here under the stated rule.\n\n"
)
SYNTHETIC_NOTE = (
    "**Note:** this run uses the embedded *synthetic stand-in* dataset (procedurally generated "
    "objects with Table 3.1's class counts), not the dissertation's 300 scanned and modelled "
    "objects, so the numbers are expected to differ; what can be compared is the study's "
    "structure and its qualitative claims.\n\n"
)


def load_dissertation_numbers(path: str | os.PathLike[str] | None = None) -> list[dict[str, Any]]:
    """The transcribed claims (list of dicts with id, section, claim, value, kind)."""
    import yaml

    data = yaml.safe_load(Path(path or NUMBERS_PATH).read_text(encoding="utf-8"))
    claims = list(data["claims"])
    ids = [c["id"] for c in claims]
    if len(set(ids)) != len(ids):
        raise ValueError("duplicate claim ids in dissertation_numbers.yaml")
    return claims


# --------------------------------------------------------------------------- inputs
def default_paths(results: str | os.PathLike[str], vectors: Sequence[str] = VECTORS,
                  examples: Mapping[str, str] | None = None) -> dict[str, Any]:
    """The result files the summary reads, in the workflow's layout under ``results``
    (:meth:`cloudsig.catalog.layout.Layout.summary_inputs`).

    ``examples`` maps a Chapter 4 example class to its object id.
    """
    return Layout(str(results)).summary_inputs(vectors, examples)


class Missing(Exception):
    """An input of a claim is not in this run (model or vector not configured, file absent)."""


def _exists(path: Any, what: str = "") -> Path:
    if path is None:
        raise Missing(f"{what or 'file'} not in this run")
    if not Path(path).exists():
        raise Missing(f"{path} does not exist")
    return Path(path)


@dataclass
class RunResults:
    """Lazy access to one run's result files (see :func:`default_paths`)."""

    paths: Mapping[str, Any]
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    def _vector_path(self, vector: str, key: str) -> Path:
        return _exists(self.paths.get("vectors", {}).get(vector, {}).get(key), f"{vector} {key}")

    def _load(self, key: str, loader: Callable[[], Any]) -> Any:
        if key not in self._cache:
            self._cache[key] = loader()
        return self._cache[key]

    def json(self, path: Path) -> Any:
        return self._load(f"json:{path}", lambda: json.loads(path.read_text(encoding="utf-8")))

    def csv(self, path: Path, **kw: Any) -> Any:
        import pandas as pd

        return self._load(f"csv:{path}", lambda: pd.read_csv(path, **kw))

    @cached_property
    def manifest(self) -> Any:
        return self.csv(_exists(self.paths.get("manifest"), "manifest"), sep="\t")

    @cached_property
    def summary(self) -> Any:
        return self.csv(_exists(self.paths.get("summary"), "summary"))

    def model_value(self, vector: str, model: str, metric: str) -> float:
        s = self.summary
        row = s[(s["vector"] == vector) & (s["model"] == model)]
        if row.empty:
            raise Missing(f"{vector}/{model}")
        return float(row.iloc[0][metric])

    def models(self, vector: str, names: Sequence[str] | None = None) -> Any:
        """Summary rows of ``vector`` (restricted to ``names``), or Missing when none."""
        s = self.summary
        rows = s[s["vector"] == vector]
        if names is not None:
            rows = rows[rows["model"].isin(list(names))]
        if rows.empty:
            raise Missing(f"{vector}: no models of {names}")
        return rows

    def best(self, vector: str) -> Mapping[str, Any]:
        best = self.json(_exists(self.paths.get("best_models"), "best_models"))["best"]
        if vector not in best:
            raise Missing(vector)
        return best[vector]

    def run(self, vector: str, model: str) -> Mapping[str, Any]:
        return self.json(self._vector_path(vector, model))

    def selection(self, vector: str) -> Mapping[str, Any]:
        return self.json(self._vector_path(vector, "attribute_selection"))

    def info_gain(self, vector: str) -> Any:
        return self.csv(self._vector_path(vector, "info_gain"))

    def impact(self, vector: str, analysis: str) -> Any:
        return self.csv(self._vector_path(vector, analysis))

    def invariance(self) -> Any:
        return self.csv(_exists(self.paths.get("invariance"), "invariance"))

    def example(self, class_name: str) -> Mapping[str, Any]:
        path = _exists(self.paths.get("examples", {}).get(class_name), f"an object of class {class_name}")
        document = self.json(path)
        if "features" not in document:
            raise Missing(f"{class_name}: excluded")
        return document["features"]

    def attribute_columns(self, vector: str) -> list[str]:
        def load() -> list[str]:
            import pyarrow.parquet as pq

            names = pq.read_schema(self._vector_path(vector, "matrix")).names
            return [c for c in names if c not in ("object_id", "label", "split")]

        return self._load(f"columns:{vector}", load)


# --------------------------------------------------------------------------- comparison rules
def _pct(x: float) -> str:
    return f"{x:.2f} %"


def _numeric(kind: str, published: float, measured: float) -> tuple[str, str, str]:
    """(this run's value as text, holds, rule) of a numeric claim."""
    if measured is None or not math.isfinite(measured):
        return "n/a", "not tested", "value is not finite"
    if kind == "percent":
        d = measured - published
        holds = "yes" if abs(d) <= 5 else ("partly" if abs(d) <= 10 else "no")
        return f"{measured:.2f} %", holds, f"|Δ| ≤ 5 pp yes, ≤ 10 pp partly (Δ = {d:+.2f} pp)"
    if kind == "roc":
        d = measured - published
        holds = "yes" if abs(d) <= 0.02 else ("partly" if abs(d) <= 0.05 else "no")
        return f"{measured:.3f}", holds, f"|Δ| ≤ 0.02 yes, ≤ 0.05 partly (Δ = {d:+.3f})"
    if kind == "count":
        rel = abs(measured - published) / max(abs(published), 1e-12)
        holds = "yes" if rel <= 0.10 else ("partly" if rel <= 0.25 else "no")
        return f"{measured:g}", holds, f"within 10 % yes, 25 % partly (off by {100 * rel:.0f} %)"
    if kind == "seconds":
        ratio = max(measured, 1e-9) / max(published, 1e-9)
        r = max(ratio, 1 / ratio)
        holds = "yes" if r <= 3 else ("partly" if r <= 10 else "no")
        return f"{measured:.3f} s", holds, f"within a factor 3 yes, 10 partly (×{ratio:.2g}; machine-dependent)"
    if kind == "exact":
        holds = "yes" if measured == published else "no"
        return f"{measured:g}", holds, "equal"
    raise ValueError(f"unknown numeric kind {kind!r}")


Outcome = tuple[str, str, str]
RULES: dict[str, Callable[[Mapping[str, Any], RunResults], Outcome]] = {}


def rule(*ids: str) -> Callable[[Callable[..., Outcome]], Callable[..., Outcome]]:
    def register(fn: Callable[..., Outcome]) -> Callable[..., Outcome]:
        for i in ids:
            RULES[i] = fn
        return fn

    return register


def _tail(claim: Mapping[str, Any], n: int = 1) -> list[str]:
    return claim["id"].split(".")[-n:]


def _both(results: Sequence[bool]) -> str:
    return "yes" if all(results) else ("partly" if any(results) else "no")


def _model_text(model: str, value: float | None = None, percent: bool = True) -> str:
    name = describe(MODEL_LABELS, model)
    if value is None:
        return name
    return f"{name} ({_pct(100 * value)})" if percent else f"{name} ({value:.3f})"


# Chapter 3 --------------------------------------------------------------
@rule("dataset.n_objects")
def _n_objects(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    return _numeric("exact", claim["value"], len(r.manifest))


@rule("dataset.n_classes")
def _n_classes(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    return _numeric("exact", claim["value"], r.manifest["class"].nunique())


@rule("dataset.largest_class")
def _largest(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    counts = r.manifest["class"].value_counts()
    top = sorted(counts[counts == counts.max()].index)
    holds = "yes" if top == [claim["value"]] else ("partly" if claim["value"] in top else "no")
    return f"{', '.join(top)} ({int(counts.max())})", holds, "the class with the most instances"


# Chapter 4 --------------------------------------------------------------
@rule(*[f"bbox.{c}" for c in ("boot", "chair", "clip", "glass_bottle", "truck")])
def _bbox(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    f = r.example(_tail(claim)[0])
    mine = sorted(float(v) for v in f["bounding_box_mm"])
    theirs = sorted(float(v) for v in claim["value"])
    close = all(abs(a - b) <= 0.25 * b for a, b in zip(mine, theirs))
    ratio = math.prod(mine) / max(math.prod(theirs), 1e-12)
    holds = "yes" if close else ("partly" if 0.5 <= ratio <= 2.0 else "no")
    text = " × ".join(f"{v:.1f}" for v in f["bounding_box_mm"]) + " mm"
    return text, holds, ("sorted sides each within 25 % yes; box volume within a factor 2 partly "
                         f"(volume ×{ratio:.2g}; axes differ: objects are randomly rotated)")


@rule(*[f"size_class.{c}" for c in ("clip", "glass_bottle", "boot", "chair", "truck")])
def _size(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    f = r.example(_tail(claim)[0])
    got = str(f["size_class"])
    return f"{got} ({float(f['bbox_volume_cm3']):,.0f} cm³)", "yes" if got == claim["value"] else "no", "same size class"


def _descriptor_counts(columns: Sequence[str]) -> dict[str, int]:
    from cloudsig.learning.impact import attribute_descriptor

    counts: dict[str, int] = {}
    for c in columns:
        d = attribute_descriptor(c)
        if d not in ("size_class", "symmetry", "poly"):
            counts[d] = counts.get(d, 0) + 1
    return counts


@rule(f"vector.length.{FP}", f"vector.length.{GSP}")
def _length(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    return _numeric("exact", claim["value"], len(r.attribute_columns(_tail(claim)[0])))


@rule(f"vector.per_descriptor.{FP}", f"vector.per_descriptor.{GSP}")
def _per_descriptor(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    counts = _descriptor_counts(r.attribute_columns(_tail(claim)[0]))
    values = sorted(set(counts.values()))
    if len(values) != 1:
        return ", ".join(f"{k}: {v}" for k, v in counts.items()), "no", "same count for all ten descriptors"
    value, holds, rule_text = _numeric("exact", claim["value"], values[0])
    return f"{value} × {len(counts)}", holds if len(counts) == 10 else "partly", rule_text + " (× 10 descriptors)"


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


def _per_vector_exact(claim: Mapping[str, Any], values: Mapping[str, Any]) -> Outcome:
    text = ", ".join(f"{VECTOR_SHORT.get(v, v)}: {x}" for v, x in values.items())
    return text, _both([x == claim["value"] for x in values.values()]), "equal in every vector (partly: some)"


@rule("vector.poly")
def _poly(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    return _per_vector_exact(claim, _both_vectors(
        r, lambda v: sum(1 for c in r.attribute_columns(v) if c.startswith("poly."))))


@rule("vector.nominal")
def _nominal(claim: Mapping[str, Any], r: RunResults) -> Outcome:
    def nominal(v: str) -> int:
        import pyarrow as pa
        import pyarrow.parquet as pq

        schema = pq.read_schema(r._vector_path(v, "matrix"))
        return sum(1 for f in schema if f.name in r.attribute_columns(v)
                   and not (pa.types.is_floating(f.type) or pa.types.is_integer(f.type)))

    return _per_vector_exact(claim, _both_vectors(r, nominal))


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


# --------------------------------------------------------------------------- the summary
def _published(claim: Mapping[str, Any]) -> str:
    value, kind = claim["value"], claim["kind"]
    if kind == "percent":
        return f"{float(value):.2f} %" if not str(claim["id"]).startswith("subtraction.torsion_drop") else f"{float(value):+.0f} pp"
    if kind == "bbox":
        return " × ".join(f"{float(v):.1f}" for v in value) + " mm"
    if kind == "seconds":
        return f"{float(value):.2f} s"
    if kind == "model":
        return describe(MODEL_LABELS, str(value))
    if isinstance(value, list):
        return ", ".join(str(v) for v in value)
    return str(value)


def build_summary(paths: Mapping[str, Any], claims: Sequence[Mapping[str, Any]] | None = None) -> Any:
    """One row per claim: section, claim, dissertation, this_run, holds, rule, id (a DataFrame)."""
    import pandas as pd

    claims = load_dissertation_numbers() if claims is None else claims
    results = RunResults(paths)
    rows = []
    for claim in claims:
        fn = RULES.get(claim["id"])
        if fn is None:
            raise KeyError(f"no rule computes claim {claim['id']!r}")
        try:
            value, holds, rule_text = fn(claim, results)
        except Missing as missing:
            value, holds, rule_text = "not in this run", "not tested", f"input missing: {missing}"
        rows.append({"section": claim["section"], "claim": claim["claim"], "dissertation": _published(claim),
                     "this_run": value, "holds": holds, "rule": rule_text, "id": claim["id"]})
    return pd.DataFrame(rows, columns=list(COLUMNS))


def run_facts(paths: Mapping[str, Any]) -> str:
    """One line on what this run covered (objects, classes, models), from its result files."""
    r = RunResults(paths)
    parts = []
    try:
        parts.append(f"{len(r.manifest)} objects in {r.manifest['class'].nunique()} classes")
    except Missing:
        pass
    try:
        models = list(dict.fromkeys(r.summary["model"]))
        vectors = list(dict.fromkeys(r.summary["vector"]))
        parts.append(f"{len(models)} models × {len(vectors)} feature vectors")
    except Missing:
        pass
    return ("This run: " + "; ".join(parts) + ".\n\n") if parts else ""


def _tally(frame: Any) -> str:
    counts = frame["holds"].value_counts()
    parts = [f"{counts.get(k, 0)} {k}" for k in ("yes", "partly", "no", "not tested")]
    return f"{len(frame)} claims: " + ", ".join(parts) + ".\n\n"


def summary_markdown(frame: Any, synthetic: bool = True, facts: str = "") -> str:
    """The summary as Markdown (header, tally, one table row per claim)."""
    from cloudsig.figures.tables import to_markdown

    body = HEADER + (SYNTHETIC_NOTE if synthetic else "") + facts + _tally(frame)
    return body + to_markdown(frame.drop(columns=["id"]))


def summary_html(frame: Any, synthetic: bool = True, facts: str = "") -> str:
    """A standalone HTML page of the summary (for the Snakemake report)."""
    import html

    colors = {"yes": "#d4edda", "partly": "#fff3cd", "no": "#f8d7da", "not tested": "#e2e3e5"}
    head = "".join(f"<th>{html.escape(c)}</th>" for c in COLUMNS if c != "id")
    body = []
    for row in frame.itertuples(index=False):
        cells = "".join(
            f"<td style='background:{colors.get(row.holds, '')}'>{html.escape(str(getattr(row, c)))}</td>"
            if c == "holds" else f"<td>{html.escape(str(getattr(row, c)))}</td>"
            for c in COLUMNS if c != "id"
        )
        body.append(f"<tr>{cells}</tr>")
    note = ("<p><b>Note:</b> this run uses the embedded synthetic stand-in dataset, not the "
            "dissertation's objects, so numbers are expected to differ.</p>") if synthetic else ""
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>Reproduction summary</title>"
            "<style>body{font-family:sans-serif;font-size:13px}table{border-collapse:collapse}"
            "td,th{border:1px solid #bbb;padding:3px 6px;vertical-align:top}th{background:#eee}</style>"
            f"</head><body><h1>Reproduction summary</h1>{note}<p>{html.escape(facts.strip())}</p>"
            f"<p>{html.escape(_tally(frame).strip())}</p>"
            f"<table><tr>{head}</tr>{''.join(body)}</table></body></html>\n")


def write_summary(frame: Any, md_path: str | os.PathLike[str], csv_path: str | os.PathLike[str],
                  html_path: str | os.PathLike[str] | None = None, synthetic: bool = True,
                  facts: str = "") -> None:
    """Write the summary as Markdown, CSV (and HTML), each atomically."""
    from cloudsig.atomic import atomic_write_text

    atomic_write_text(md_path, summary_markdown(frame, synthetic, facts))
    atomic_write_text(csv_path, frame.to_csv(index=False))
    if html_path is not None:
        atomic_write_text(html_path, summary_html(frame, synthetic, facts))

"""The summary itself: one row per claim (:func:`build_summary`), a line on what the run covered
(:func:`run_facts`), and its Markdown, CSV and HTML renderings (:func:`write_summary`)."""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from typing import Any

from cloudsig.catalog.figures import MODEL_LABELS, describe

from .claims import BASES, RULES, Outcome
from .evidence import (
    CONTRADICTED,
    DEFAULT_SETTINGS,
    HOLDS,
    INCONCLUSIVE,
    NOT_TESTED,
    VERDICTS,
    VerdictSettings,
    format_p,
    holm,
)
from .inputs import Missing, RunResults, load_dissertation_numbers

#: Columns of ``summary.csv`` / ``summary.md``.
COLUMNS = ("section", "claim", "dissertation", "this_run", "verdict", "p_value", "p_holm", "verdict_holm",
           "interval", "detectable", "decidable", "scope", "basis", "rule", "id")

#: A claim about the dissertation's own objects: a figure it printed for its runs (accuracies,
#: counts, ROC areas, timings), the boxes and size classes of named objects, its dataset's counts,
#: and the attributes of its fitted trees. Any other dataset can only compare, not decide, them.
OBJECT_KINDS = frozenset({"percent", "count", "roc", "bbox", "seconds"})
OBJECT_PREFIXES = ("dataset.", "size_class.", "tree.first_level")


def claim_scope(claim: Mapping[str, Any]) -> str:
    """``"objects"`` for a claim about the dissertation's own objects (:data:`OBJECT_KINDS`,
    :data:`OBJECT_PREFIXES`), ``"method"`` for one about the method (a comparison of models,
    vectors or attribute groups, a property of the features), which any dataset can test."""
    if claim["kind"] in OBJECT_KINDS or str(claim["id"]).startswith(OBJECT_PREFIXES):
        return "objects"
    return "method"

HEADER = (
    "# Reproduction summary\n\n"
    "Each row puts a number or claim printed in the dissertation beside the value computed from "
    "this run's results, and judges the claim by evidence: **holds** (the run supports it at the "
    "stated significance level), **contradicted** (the run goes against it at that level), "
    "**inconclusive** (the run cannot tell: the difference is within the noise, or it agrees in "
    "part) or **not tested** (an input is missing, or the claim is about the machine). "
    "Comparisons between runs use the corrected resampled t-test on the same folds (Nadeau and "
    "Bengio; Weka Experimenter's PairedCorrectedTTester), with McNemar's test on the same objects "
    "as a second opinion; a figure against the dissertation's uses this run's standard error and "
    "the dissertation's own binomial standard error at its n = 300. A claim that two values are "
    "the same is judged by equivalence (two one-sided tests): it holds only when the 1 − 2α "
    "interval of the difference lies inside ± the margin, so a difference lost in its noise is "
    "inconclusive, not the same. `p_value` and `interval` (the difference and its interval) belong "
    "to the test the rule names; `p_holm` is that p adjusted by Holm's method over every tested "
    "claim of this summary, and `verdict_holm` the verdict it gives (a holds or contradicted whose "
    "adjusted p is not below α becomes inconclusive; marked *changed*). `detectable` is what the "
    "test can resolve: for a test of a difference, the smallest true difference it detects at α "
    "with 80 % power; for an equivalence test, the smallest margin it could confirm with 80 % "
    "power. `decidable` is no when no outcome at this run's size could make the claim hold (the "
    "1 − 2α interval is wider than the margin band). The basis column says what the verdict rests "
    "on.\n\n"
)
SYNTHETIC_NOTE = (
    "**Note:** this run uses the embedded *synthetic stand-in* dataset (procedurally generated "
    "objects with Table 3.1's class counts), not the dissertation's 300 scanned and modelled "
    "objects, so the numbers are expected to differ; what can be compared is the study's "
    "structure and its qualitative claims.\n\n"
)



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


#: Why a claim about the dissertation's own objects is not judged on another dataset.
NOT_THE_TEXTS_OBJECTS = ("about the dissertation's own objects, which this dataset does not stand in for: "
                         "its value is shown, not judged")


def build_summary(paths: Mapping[str, Any], claims: Sequence[Mapping[str, Any]] | None = None,
                  settings: VerdictSettings = DEFAULT_SETTINGS, stand_in: bool = True) -> Any:
    """One row per claim (a DataFrame of :data:`COLUMNS`), each judged by its rule under
    ``settings`` (the significance level and the margins of sameness).

    ``stand_in``: whether the dataset stands in for the dissertation's objects (the embedded
    data, built from Table 3.1). On any other dataset a claim about those objects
    (:func:`claim_scope`) is shown, not judged: only the claims about the method are tested.
    """
    import pandas as pd

    claims = load_dissertation_numbers() if claims is None else claims
    results = RunResults(paths)
    basis_of = _bases(results)
    rows, p_values = [], []
    for claim in claims:
        fn = RULES.get(claim["id"])
        if fn is None:
            raise KeyError(f"no rule computes claim {claim['id']!r}")
        try:
            out = fn(claim, results, settings)
        except Missing as missing:
            out = Outcome("not in this run", "not tested", f"input missing: {missing}", basis="")
        if not stand_in and claim_scope(claim) == "objects":
            out = Outcome(out.this_run, NOT_TESTED, NOT_THE_TEXTS_OBJECTS, basis="")
        tested_claim = out.verdict != NOT_TESTED and out.p_value is not None and math.isfinite(out.p_value)
        p_values.append(float(out.p_value) if tested_claim else math.nan)
        rows.append({"section": claim["section"], "claim": claim["claim"], "dissertation": _published(claim),
                     "this_run": out.this_run, "verdict": out.verdict, "p_value": format_p(out.p_value),
                     "interval": out.interval, "detectable": out.detectable,
                     "decidable": ("yes" if out.decidable else "no") if tested_claim else "",
                     "scope": claim_scope(claim), "rule": out.rule,
                     "basis": basis_of(out.basis),
                     "id": claim["id"]})
    for row, p_raw, p_adjusted in zip(rows, p_values, holm(p_values)):
        row["p_holm"] = format_p(p_adjusted)
        row["verdict_holm"] = family_wise_verdict(row["verdict"], p_adjusted, settings.alpha) if math.isfinite(p_raw) else row["verdict"]
    frame = pd.DataFrame(rows, columns=list(COLUMNS))
    frame.attrs["verdict_settings"] = settings
    frame.attrs["note"] = _dataset_note(results, stand_in)
    return frame


def _dataset_note(results: RunResults, stand_in: bool) -> str:
    """What the verdicts of a run on a dataset other than the stand-in rest on (empty for the stand-in)."""
    notes = []
    if results.training_cv:
        notes.append("this dataset has its own train/test split. Every accuracy, ROC area and fold a claim "
                     "uses comes from the cross-validation of the training split alone (the same folds for "
                     "every model, learned on training rows only, the corrected t-test); the test split's "
                     "accuracies are in the learning summary.")
    elif results.holdout():
        notes.append("this dataset has its own train/test split and no CV of its training split "
                     "(`evaluation.train_cv: false`): comparisons pair the test objects, and claims that "
                     "need folds are not tested.")
    if not stand_in:
        notes.append("it is not the embedded stand-in, so the claims about the dissertation's own objects "
                     "are shown, not judged; the claims about the method are tested.")
    return ("**Note:** " + " Also, ".join(notes) + "\n\n") if notes else ""


def _bases(results: RunResults) -> Any:
    """How the basis column names a rule's basis in this run: a paired test on a hold-out run
    pairs the training split's CV folds (``train_cv``) or, without them, the test objects."""
    def basis_of(basis: str) -> str:
        if basis == "paired" and results.holdout():
            basis = "paired_train_cv" if results.training_cv else "paired_holdout"
        return BASES.get(basis, basis)
    return basis_of


def family_wise_verdict(verdict: str, p_adjusted: float, alpha: float) -> str:
    """The verdict after Holm's adjustment: a holds or contradicted stands only when its
    adjusted p is below ``alpha``; otherwise the claim is inconclusive family-wise."""
    if verdict in (HOLDS, CONTRADICTED) and not p_adjusted < alpha:
        return INCONCLUSIVE
    return verdict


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
    settings = frame.attrs.get("verdict_settings", DEFAULT_SETTINGS)

    def counted(verdicts: Any) -> str:
        counts = verdicts.value_counts()
        return ", ".join(f"{counts.get(k, 0)} {k}" for k in VERDICTS)

    n_tested = int((frame["p_holm"] != "").sum())
    changed = int((frame["verdict"] != frame["verdict_holm"]).sum())
    undecidable = int((frame["decidable"] == "no").sum())

    def by_scope(scope: str) -> str:
        part = frame.loc[frame["scope"] == scope, "verdict"]
        return f"{len(part)}: " + counted(part)

    scopes = (f"About the method (comparisons of models, vectors and attribute groups; properties of the "
              f"features), which any dataset can test, {by_scope('method')}. About the dissertation's own "
              f"objects (its printed accuracies, counts and ROC areas, its objects' boxes and size classes, "
              f"its fitted trees; another dataset can compare but not decide them), {by_scope('objects')}. ")
    return (f"{len(frame)} claims, per claim at α = {settings.alpha:g}: " + counted(frame["verdict"])
            + f". Family-wise (Holm over the {n_tested} claims with a test): " + counted(frame["verdict_holm"])
            + f"; {changed} verdict{'s' if changed != 1 else ''} change under Holm. "
            + f"{undecidable} of the {n_tested} tested claims cannot hold at this run's size, whatever the truth "
            "(their 1 − 2α interval is wider than the margin band). "
            + scopes
            + f"The same within {settings.margin_pp:g} pp for accuracies, {settings.margin_roc:g} for ROC areas, "
            f"{100 * settings.margin_relative:g} % for counts.\n\n")


def _shown(frame: Any) -> Any:
    """The table as the Markdown and HTML pages show it: a verdict Holm changes is marked."""
    shown = frame.drop(columns=["id"]).copy()
    moved = shown["verdict"] != shown["verdict_holm"]
    shown.loc[moved, "verdict_holm"] = shown.loc[moved, "verdict_holm"] + " (*changed*)"
    return shown


def summary_markdown(frame: Any, synthetic: bool = True, facts: str = "") -> str:
    """The summary as Markdown (header, tally, one table row per claim)."""
    from cloudsig.tabular import to_markdown

    body = HEADER + (SYNTHETIC_NOTE if synthetic else "") + frame.attrs.get("note", "") + facts + _tally(frame)
    return body + to_markdown(_shown(frame))


def summary_html(frame: Any, synthetic: bool = True, facts: str = "") -> str:
    """A standalone HTML page of the summary (for the Snakemake report)."""
    import html

    colors = {"holds": "#d4edda", "inconclusive": "#fff3cd", "contradicted": "#f8d7da", "not tested": "#e2e3e5"}
    head = "".join(f"<th>{html.escape(c)}</th>" for c in COLUMNS if c != "id")
    body = []
    for row in _shown(frame).itertuples(index=False):
        cells = "".join(
            f"<td style='background:{colors.get(row.verdict, '')}'>{html.escape(str(getattr(row, c)))}</td>"
            if c == "verdict" else f"<td>{html.escape(str(getattr(row, c)))}</td>"
            for c in COLUMNS if c != "id"
        )
        body.append(f"<tr>{cells}</tr>")
    note = ("<p><b>Note:</b> this run uses the embedded synthetic stand-in dataset, not the "
            "dissertation's objects, so numbers are expected to differ.</p>") if synthetic else ""
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>Reproduction summary</title>"
            "<style>body{font-family:sans-serif;font-size:13px}table{border-collapse:collapse}"
            "td,th{border:1px solid #bbb;padding:3px 6px;vertical-align:top}th{background:#eee}</style>"
            f"</head><body><h1>Reproduction summary</h1>{note}"
            f"<p>{html.escape(frame.attrs.get('note', '').replace('**', '').strip())}</p><p>{html.escape(facts.strip())}</p>"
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

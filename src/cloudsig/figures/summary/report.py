"""The summary itself: one row per claim (:func:`build_summary`), a line on what the run covered
(:func:`run_facts`), and its Markdown, CSV and HTML renderings (:func:`write_summary`)."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

from cloudsig.catalog.figures import MODEL_LABELS, describe

from .claims import RULES
from .inputs import Missing, RunResults, load_dissertation_numbers

#: Columns of ``summary.csv`` / ``summary.md``.
COLUMNS = ("section", "claim", "dissertation", "this_run", "holds", "rule", "id")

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

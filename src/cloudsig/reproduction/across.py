"""The dissertation's claims side by side across datasets: which conclusions carry over.

Each run of the workflow judges the dissertation's claims on its own dataset
(``results/report/summary.csv``). The claims *about the method* (a comparison of models,
vectors or attribute groups, a property of the features; ``scope`` = ``method``) can be tested
on any dataset; :func:`claims_across` puts their verdicts from two or more runs in one table, so
a reader sees which conclusions hold on real data and which are specific to the text's objects.
``cloudsig claims-across NAME=SUMMARY.csv ...`` writes it.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from cloudsig.errors import CloudsigError

__all__ = ["REQUIRED", "across_markdown", "claims_across", "read_summary"]

#: The columns of a summary that the table reads.
REQUIRED = ("id", "section", "claim", "verdict", "interval", "scope")


def read_summary(path: str | Path) -> Any:
    """A run's ``summary.csv``, checked to have the columns of :data:`REQUIRED`.

    Raises
    ------
    CloudsigError
        When the file is missing, unreadable or lacks a column (a summary written before claims
        had a scope), naming the file.
    """
    import pandas as pd

    path = Path(path)
    if not path.is_file():
        raise CloudsigError(f"{path}: no such summary (results/report/summary.csv of a finished run)")
    try:
        frame = pd.read_csv(path, dtype=str, keep_default_na=False)
    except (ValueError, UnicodeDecodeError) as error:
        raise CloudsigError(f"{path}: not a summary CSV ({error})") from error
    missing = [c for c in REQUIRED if c not in frame.columns]
    if missing:
        raise CloudsigError(f"{path}: lacks the columns {missing} (re-run its reproduction_summary rule)")
    if frame["id"].duplicated().any():
        raise CloudsigError(f"{path}: a claim appears twice ({frame['id'][frame['id'].duplicated()].iloc[0]})")
    return frame


def claims_across(summaries: Mapping[str, Any], scope: str | None = "method") -> Any:
    """One row per claim, one verdict and interval column per dataset, in the first run's order.

    ``summaries`` maps a dataset's name to its summary frame (:func:`read_summary`); ``scope``
    keeps the claims of that scope (None: all). A claim a run does not have is ``absent`` there.
    ``agreement`` says whether the datasets that tested the claim agree: ``all <verdict>``, or
    ``differs``; ``not tested anywhere`` when none did.
    """
    if len(summaries) < 2:
        raise CloudsigError("claims across datasets needs two or more runs' summaries")
    names = list(summaries)
    first = summaries[names[0]]
    base = first if scope is None else first[first["scope"] == scope]
    table = base[["id", "section", "claim"]].copy()
    for name in names:
        frame = summaries[name].set_index("id")
        table[f"{name} verdict"] = [frame.at[i, "verdict"] if i in frame.index else "absent" for i in table["id"]]
        table[f"{name} interval"] = [frame.at[i, "interval"] if i in frame.index else "" for i in table["id"]]
    verdicts = table[[f"{name} verdict" for name in names]]
    table["agreement"] = [_agreement(list(row)) for row in verdicts.itertuples(index=False)]
    return table.reset_index(drop=True)


def _agreement(verdicts: list[str]) -> str:
    tested = [v for v in verdicts if v not in ("not tested", "absent")]
    if not tested:
        return "not tested anywhere"
    return f"all {tested[0]}" if len(set(tested)) == 1 else "differs"


def across_markdown(table: Any, names: list[str]) -> str:
    """The table as Markdown with a count of how many claims agree, for docs and reports."""
    from cloudsig.tabular import to_markdown

    counts = table["agreement"].value_counts()
    agree = int(sum(n for key, n in counts.items() if key.startswith("all ")))
    head = (f"# The dissertation's claims across datasets\n\n{len(table)} claims about the method, judged on "
            f"{', '.join(names)}: {agree} with the same verdict wherever tested, {int(counts.get('differs', 0))} "
            f"that differ, {int(counts.get('not tested anywhere', 0))} tested nowhere.\n\n")
    return head + to_markdown(table.drop(columns=["id"]))

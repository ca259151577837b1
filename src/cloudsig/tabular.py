"""Tables as text: Markdown and HTML from a data frame, and the three files of a written table.

Ground floor: every stage that writes a report table (the stability and ablation reports, the
reproduction summary, the Weka parity check, the figures' tables) uses these, and they import
nothing of cloudsig beyond :mod:`cloudsig.atomic`.
"""

from __future__ import annotations

import math
import os
from typing import Any

from cloudsig.atomic import atomic_write_text

__all__ = ["to_html", "to_markdown", "write_table"]


def _cell(value: Any) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if isinstance(value, float):
        return f"{value:,.0f}" if abs(value) >= 1e4 else f"{value:.6g}"
    return str(value).replace("|", "\\|")


def to_markdown(frame: Any, title: str = "", note: str = "") -> str:
    """A GitHub-flavoured Markdown table (no tabulate dependency)."""
    columns = [str(c) for c in frame.columns]
    lines = [f"**{title}**", ""] if title else []
    lines.append("| " + " | ".join(columns) + " |")
    lines.append("|" + "|".join("---" for _ in columns) + "|")
    for row in frame.itertuples(index=False):
        lines.append("| " + " | ".join(_cell(v) for v in row) + " |")
    if note:
        lines += ["", note]
    return "\n".join(lines) + "\n"


def to_html(frame: Any, title: str = "", note: str = "") -> str:
    """A standalone HTML page with the table (for the Snakemake report, which shows HTML inline)."""
    import html

    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in frame.columns)
    rows = "".join("<tr>" + "".join(f"<td>{html.escape(_cell(v))}</td>" for v in row) + "</tr>"
                   for row in frame.itertuples(index=False))
    return ("<!DOCTYPE html><html><head><meta charset='utf-8'>"
            f"<title>{html.escape(title)}</title><style>body{{font-family:sans-serif;font-size:13px}}"
            "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px}"
            "th{background:#eee}</style></head><body>"
            f"<h2>{html.escape(title)}</h2><table><tr>{head}</tr>{rows}</table>"
            f"<p>{html.escape(note)}</p></body></html>\n")


def write_table(frame: Any, csv_path: str | os.PathLike[str], md_path: str | os.PathLike[str],
                title: str = "", note: str = "", html_path: str | os.PathLike[str] | None = None) -> None:
    """Write ``frame`` to CSV and Markdown (and HTML), each atomically."""
    atomic_write_text(csv_path, frame.to_csv(index=False, float_format="%.6g"))
    atomic_write_text(md_path, to_markdown(frame, title, note))
    if html_path is not None:
        atomic_write_text(html_path, to_html(frame, title, note))

"""The claims registry: :data:`RULES` (claim id -> rule), the :func:`rule` decorator and the
helpers the rules share.

A rule takes a claim of ``dissertation_numbers.yaml`` and the run's :class:`RunResults` and returns
an :data:`Outcome`: (this run's value as text, holds, rule text), ``holds`` being one of ``yes``,
``partly``, ``no``, ``not tested``; it raises :class:`Missing` when an input is not in the run.
The rules themselves are in :mod:`.claims_data` (Chapters 3-4), :mod:`.claims_learning`
(Section 5.2) and :mod:`.claims_impact` (Section 5.3); importing :mod:`cloudsig.figures.summary`
imports all three, so :data:`RULES` is complete whichever module is imported first.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from cloudsig.catalog.figures import MODEL_LABELS, describe

from .inputs import VECTORS, Missing, RunResults

__all__ = ["RULES", "Outcome", "rule"]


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

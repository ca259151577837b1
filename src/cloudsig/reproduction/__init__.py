"""The reproduction summary: every published number and claim beside this run's value.

The published side comes from ``cloudsig/catalog/dissertation_numbers.yaml`` (transcribed once);
this run's side is computed here from the run's result files, never copied from the YAML. Each
claim id has one rule in :data:`RULES`; a claim whose inputs are missing (a model or vector not
in the configuration) is reported as ``not tested``.

Modules:

* :mod:`.inputs`: the published numbers (:func:`load_dissertation_numbers`) and the run's result
  files (:func:`default_paths`, :class:`RunResults`, :class:`Missing`);
* :mod:`.evidence`: the verdicts (holds / contradicted / inconclusive / not tested) and how a
  paired test or a published figure decides them (:class:`VerdictSettings`);
* :mod:`.claims`: the registry (:data:`RULES`, :func:`rule`) and the comparison helpers;
* the rules, by chapter: :mod:`.claims_data` (Chapters 3-4: dataset, example objects, feature
  vectors), :mod:`.claims_learning` (Section 5.2: models) and :mod:`.claims_impact`
  (Section 5.3: information gain, attribute-group impact);
* :mod:`.report`: one row per claim (:func:`build_summary`), :func:`run_facts` and the
  Markdown / CSV / HTML output (:func:`write_summary`).

Importing this package imports every rule module, so :data:`RULES` holds every rule exactly once
whichever submodule is imported first.
"""

from __future__ import annotations

# The rule modules register their rules in RULES when imported: import every one, in chapter
# order (Chapters 3-4, Section 5.2, Section 5.3), the order of the former single module.
# isort: off
from . import claims_data, claims_learning, claims_impact  # noqa: F401
# isort: on
from .claims import RULES
from .evidence import VERDICTS, VerdictSettings
from .claims import Outcome as Outcome
from .claims import rule as rule
from .inputs import FP as FP
from .inputs import GSP as GSP
from .inputs import NUMBERS_PATH as NUMBERS_PATH
from .inputs import VECTORS as VECTORS
from .inputs import Missing as Missing
from .inputs import RunResults, default_paths, load_dissertation_numbers
from .report import (
    COLUMNS,
    build_summary,
    run_facts,
    summary_html,
    summary_markdown,
    write_summary,
)
from .report import HEADER as HEADER
from .report import SYNTHETIC_NOTE as SYNTHETIC_NOTE

__all__ = [
    "COLUMNS",
    "RULES",
    "VERDICTS",
    "VerdictSettings",
    "RunResults",
    "build_summary",
    "default_paths",
    "load_dissertation_numbers",
    "run_facts",
    "summary_html",
    "summary_markdown",
    "write_summary",
]

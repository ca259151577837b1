"""The summary's inputs: the dissertation's published numbers and this run's result files.

:func:`load_dissertation_numbers` reads the transcribed claims of
``cloudsig/catalog/dissertation_numbers.yaml`` (:data:`NUMBERS_PATH`); :func:`default_paths` names
a run's result files in the workflow's layout and :class:`RunResults` reads them lazily. An input
that is not in the run raises :class:`Missing`, which the summary reports as ``not tested``.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from importlib.resources import files
from pathlib import Path
from typing import Any

from cloudsig.catalog.layout import Layout

FP, GSP = "fourier_polynomial", "gaussian_sinusoid_polynomial"
VECTORS = (FP, GSP)

#: The transcribed claims (in the study catalog, :mod:`cloudsig.catalog`).
NUMBERS_PATH = Path(files("cloudsig.catalog").joinpath("dissertation_numbers.yaml")).resolve()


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


def _fold_array(metrics: Mapping[str, Any], metric: str, what: str) -> Any:
    """The flattened per-fold values of a run's metrics (``fold_accuracies`` or
    ``fold_weighted_roc_auc``)."""
    import numpy as np

    key = {"accuracy": "fold_accuracies", "weighted_roc_auc": "fold_weighted_roc_auc"}[metric]
    values = metrics.get(key)
    if not values:
        raise Missing(f"{what}: no per-fold {metric} (a run from before per-fold results)")
    return np.asarray([v for repeat in values for v in repeat], dtype=np.float64)


#: The summary columns a run's training-split CV replaces (:func:`as_judged`).
_CV_SUMMARY_COLUMNS = ("accuracy", "accuracy_se", "accuracy_ci_low", "accuracy_ci_high", "accuracy_std",
                       "weighted_roc_auc", "weighted_roc_auc_ci_low", "weighted_roc_auc_ci_high",
                       "n_correct", "n_incorrect", "n_objects")


def as_judged(metrics: Mapping[str, Any]) -> Mapping[str, Any]:
    """A run's metrics as the summary judges them: on a dataset with its own split, the
    cross-validation of the training rows (``train_cv``) in place of the test split's numbers,
    so that every fold-based claim is paired on folds learned from training rows only."""
    cv = metrics.get("train_cv")
    return {**metrics, **cv} if cv else metrics


def _exists(path: Any, what: str = "") -> Path:
    if path is None:
        raise Missing(f"{what or 'file'} not in this run")
    if not Path(path).exists():
        raise Missing(f"{path} does not exist")
    return Path(path)


@dataclass
class RunResults:
    """Lazy access to one run's result files (see :func:`default_paths`).

    On a hold-out run with a training-split CV (:attr:`training_cv`), every accuracy, ROC area
    and fold it serves is that CV's (:func:`as_judged`): the summary, the runs, the best models
    and the impact tables alike. The test split's numbers stay in the learning stage's files.
    """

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

    def _raw_summary(self) -> Any:
        return self.csv(_exists(self.paths.get("summary"), "summary"))

    def _first_run(self) -> Mapping[str, Any]:
        """The raw metrics of the summary's first run (what a run-wide property is read from);
        empty when there is none."""
        try:
            first = self._raw_summary().iloc[0]
            return self._raw_run(str(first["vector"]), str(first["model"]))
        except (Missing, IndexError):
            return {}

    @cached_property
    def summary(self) -> Any:
        table = self._raw_summary()
        if not self.training_cv:
            return table
        runs = [self._run_or_nothing(str(v), str(m)) for v, m in zip(table["vector"], table["model"])]
        return table.assign(**{column: [run.get(column, float("nan")) for run in runs]
                               for column in _CV_SUMMARY_COLUMNS})

    @cached_property
    def training_cv(self) -> bool:
        """Whether the runs were held out with a CV of their training rows (``evaluation.train_cv``):
        the summary then judges that CV, not the one test split."""
        return "train_cv" in self._first_run()

    def model_value(self, vector: str, model: str, metric: str) -> float:
        s = self.summary
        row = s[(s["vector"] == vector) & (s["model"] == model)]
        if row.empty:
            raise Missing(f"{vector}/{model}")
        if metric not in row.columns:
            raise Missing(f"{metric} (a summary from before this column)")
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
        if not self.training_cv:
            return best[vector]
        from cloudsig.learning.study import BEST_RUN_KEYS

        judged = self.run(vector, str(best[vector]["model"]))
        return {**best[vector], **{key: judged[key] for key in ("accuracy", "weighted_roc_auc", *BEST_RUN_KEYS)
                                     if key in judged}}

    def _raw_run(self, vector: str, model: str) -> Mapping[str, Any]:
        return self.json(self._vector_path(vector, model))

    def run(self, vector: str, model: str) -> Mapping[str, Any]:
        """A run's metrics as judged (:func:`as_judged`)."""
        return as_judged(self._raw_run(vector, model))

    def _run_or_nothing(self, vector: str, model: str) -> Mapping[str, Any]:
        """:meth:`run`, or no metrics (NaN in the judged summary) when its file is not an input."""
        try:
            return self.run(vector, model)
        except Missing:
            return {}

    def folds(self, vector: str, model: str, metric: str = "accuracy") -> Any:
        """A run's per-fold values of ``metric`` (``accuracy`` or ``weighted_roc_auc``), all
        repeats in order: what a paired test pairs."""
        return _fold_array(self.run(vector, model), metric, f"{vector}/{model}")

    def holdout(self) -> bool:
        """Whether the runs were evaluated on one hold-out split (``evaluation.protocol: holdout``)."""
        return self._first_run().get("protocol") == "holdout"

    def test_train_ratio(self, vector: str, model: str) -> float:
        ratio = self.run(vector, model).get("test_train_ratio")
        if ratio is None:
            raise Missing(f"{vector}/{model}: no test/train ratio")
        return float(ratio)

    def correct(self, vector: str, model: str) -> Any:
        """Per (repeat, object), whether the run classified it correctly (its predictions file;
        Missing when the claims are judged on a training-split CV, whose predictions it lacks)."""
        if self.training_cv:
            raise Missing("the predictions file holds the test split, not the training-split CV the claims pair")

        def load() -> Any:
            import pandas as pd

            frame = pd.read_parquet(self._vector_path(vector, f"{model}.predictions"),
                                    columns=["object_id", "repeat", "true", "predicted"])
            hit = frame["true"].astype(str) == frame["predicted"].astype(str)
            return pd.Series(hit.to_numpy(), index=pd.MultiIndex.from_frame(frame[["repeat", "object_id"]]))

        return self._load(f"correct:{vector}:{model}", load)

    def impact_details(self, vector: str, analysis: str) -> Mapping[str, Any]:
        details = self.json(self._vector_path(vector, f"{analysis}_details"))
        if not self.training_cv:
            return details
        return {**details, "groups": {g: as_judged(m) for g, m in details.get("groups", {}).items()}}

    def impact_folds(self, vector: str, analysis: str, group: str, metric: str = "accuracy") -> Any:
        """The per-fold values of one impact run (a group removed or used alone)."""
        groups = self.impact_details(vector, analysis).get("groups", {})
        if group not in groups:
            raise Missing(f"{vector} {analysis}: {group}")
        return _fold_array(groups[group], metric, f"{vector} {analysis} {group}")

    def selection(self, vector: str) -> Mapping[str, Any]:
        return self.json(self._vector_path(vector, "attribute_selection"))

    def info_gain(self, vector: str) -> Any:
        return self.csv(self._vector_path(vector, "info_gain"))

    def impact(self, vector: str, analysis: str) -> Any:
        """An impact table (5.3.2); on a training-split CV, its rows remade from that CV
        (:func:`cloudsig.learning.study.impact_row`)."""
        table = self.csv(self._vector_path(vector, analysis))
        if not self.training_cv:
            return table
        import pandas as pd

        from cloudsig.learning.study import impact_row

        groups, best = self.impact_details(vector, analysis)["groups"], self.best(vector)
        return pd.DataFrame([impact_row(vector, analysis, str(g), groups[str(g)], best) for g in table["group"]])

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

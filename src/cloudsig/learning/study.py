"""The learning stage's tasks (Chapter 5) as functions of files: what each rule script calls.

Each function reads its inputs, calls :mod:`cloudsig.learning`, and writes its outputs
atomically with the parameters and code version that made them.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from cloudsig.atomic import atomic_write, atomic_write_text
from cloudsig.learning.model_selection.settings import evaluation_settings
from cloudsig.provenance import code_version


#: Columns of ``results/learning/summary.csv`` (timing columns last).
SUMMARY_COLUMNS = (
    "vector", "model", "accuracy", "accuracy_se", "accuracy_ci_low", "accuracy_ci_high", "accuracy_std",
    "weighted_roc_auc", "weighted_roc_auc_ci_low", "weighted_roc_auc_ci_high", "weighted_roc_auc_std",
    "n_correct", "n_incorrect", "n_objects", "n_attributes", "n_leaves", "n_nodes", "n_models",
    "build_time_s", "cv_time_s",
)
TIMING_COLUMNS = ("build_time_s", "cv_time_s")


def read_matrix(path: str | Path) -> pd.DataFrame:  # noqa: F821
    """A feature matrix written by :func:`cloudsig.features.matrices.write_parquet`."""
    import pandas as pd

    return pd.read_parquet(path)


def fit_on_all_objects(
    frame: pd.DataFrame, model: str, hyperparameters: Mapping[str, Any], seed: int  # noqa: F821
) -> tuple[Any, list[str]]:
    """``model`` built (:func:`cloudsig.learning.models.build_model`) and fitted on every row of
    a feature matrix, with the attribute columns it was fitted on (5.3.1 and the final model)."""
    from cloudsig.learning.columns import nominal_attributes
    from cloudsig.learning.models import attribute_columns, build_model, encode_features

    columns = attribute_columns(frame)
    y = frame["label"].to_numpy()
    estimator = build_model(model, hyperparameters, len(columns), len(set(y)), seed, nominal_attributes(columns))
    return estimator.fit(encode_features(frame, columns), y), columns


def _write_json(path: str | Path, payload: Mapping[str, Any]) -> None:
    atomic_write_text(path, json.dumps(payload, indent=1, sort_keys=True, default=_jsonable) + "\n")


def _jsonable(value: Any) -> Any:
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON serializable: {type(value).__name__}")


def write_base_layers(
    matrix_path: str | Path,
    hyperparameters: Mapping[str, Any],
    evaluation: Mapping[str, Any],
    seed: int,
    threads: int,
    layers_path: str | Path,
    provenance: Mapping[str, Any],
) -> None:
    """Compute the stacking base layer of every evaluation split once (5.2.2) and write it as
    Parquet, with its provenance in the schema metadata; the three stacking runs read it."""
    from cloudsig.features.matrices import write_parquet
    from cloudsig.learning.model_selection.evaluation import compute_base_layers
    from cloudsig.learning.estimators.stacking import layers_to_frame

    frame = read_matrix(matrix_path)
    layers = compute_base_layers(frame, hyperparameters, evaluation_settings(evaluation, seed), n_threads=threads,
                                 progress_label=_job_label(provenance, "stacking_base_layer"))
    table = layers_to_frame(layers, frame["object_id"].to_numpy())
    write_parquet(table, layers_path, {**provenance, "hyperparameters": dict(hyperparameters)})


def run_and_write(
    matrix_path: str | Path,
    model: str,
    hyperparameters: Mapping[str, Any],
    evaluation: Mapping[str, Any],
    seed: int,
    threads: int,
    metrics_path: str | Path,
    predictions_path: str | Path,
    provenance: Mapping[str, Any],
    columns: Sequence[str] | None = None,
    base_layers_path: str | Path | None = None,
) -> dict[str, Any]:
    """Evaluate one model on one matrix; write its metrics JSON and predictions Parquet.

    A stacking model given ``base_layers_path`` (from :func:`write_base_layers` on the same
    matrix and settings) fits only its meta classifier on the shared base layer. Its progress
    lines name the job ``"<stage> <model>@<vector>"`` from ``provenance``.
    """
    import pandas as pd

    from cloudsig.learning.model_selection.evaluation import run_model
    from cloudsig.learning.estimators.stacking import layers_from_frame

    frame = read_matrix(matrix_path)
    layers = None
    if base_layers_path is not None:
        table = pd.read_parquet(base_layers_path)
        layers = layers_from_frame(table, frame["object_id"].to_numpy(), str(base_layers_path))
    metrics, predictions = run_model(
        frame, model, hyperparameters, evaluation_settings(evaluation, seed), columns=columns,
        n_threads=threads, base_layers=layers, progress_label=_job_label(provenance, "model_run", model),
    )
    metrics = {**metrics, "model": model, "shared_base_layer": layers is not None,
               "provenance": dict(provenance)}
    _write_json(metrics_path, metrics)
    with atomic_write(predictions_path, "wb") as handle:
        predictions.to_parquet(handle, index=False)
    return metrics


def _job_label(provenance: Mapping[str, Any], stage: str, model: str | None = None) -> str:
    """How a progress line names a job: its stage and ``<model>@<vector>`` (or the vector)."""
    vector = provenance.get("vector")
    target = f"{model}@{vector}" if model and vector else (model or vector or "")
    return f"{provenance.get('stage', stage)} {target}".rstrip()


def summary_row(metrics: Mapping[str, Any], vector: str) -> dict[str, Any]:
    """One summary row from a run's metrics."""
    row = {key: metrics.get(key) for key in SUMMARY_COLUMNS}
    row["vector"] = vector
    return row


def write_summary(run_paths: Sequence[str | Path], summary_path: str | Path) -> None:
    """``summary.csv``: one row per (vector, model), in the order of the run list."""
    import pandas as pd

    rows = []
    for path in run_paths:
        metrics = json.loads(Path(path).read_text(encoding="utf-8"))
        rows.append(summary_row(metrics, metrics["provenance"]["vector"]))
    frame = pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))
    atomic_write_text(summary_path, frame.to_csv(index=False, float_format="%.6g"))


#: What the impact analyses pair with: the best run's folds and their uncertainty.
BEST_RUN_KEYS = ("accuracy_se", "accuracy_ci_low", "accuracy_ci_high", "accuracy_se_method",
                  "fold_accuracies", "fold_sizes", "test_train_ratio")


def write_best_models(summary_path: str | Path, best_path: str | Path, rule: str,
                      run_paths: Sequence[str | Path] = ()) -> None:
    """The best model per vector, chosen by ``rule`` from the summary (never hard-coded).

    With ``run_paths`` (the runs' metrics files), each best entry also carries its run's fold
    accuracies, so the impact analyses (5.3.2) can test their change against it on the same
    folds.
    """
    import pandas as pd

    from cloudsig.learning.analyses.impact import select_best

    summary = pd.read_csv(summary_path)
    best = select_best(summary)
    runs = {}
    for path in run_paths:
        metrics = json.loads(Path(path).read_text(encoding="utf-8"))
        runs[(metrics["provenance"]["vector"], metrics["model"])] = metrics
    payload: dict[str, Any] = {"rule": rule, "rule_text": "highest accuracy; ties by weighted ROC area; then model order", "best": {}}
    for vector, model in best.items():
        row = summary[(summary["vector"] == vector) & (summary["model"] == model)].iloc[0]
        payload["best"][vector] = {
            "model": model,
            "accuracy": float(row["accuracy"]),
            "weighted_roc_auc": float(row["weighted_roc_auc"]),
            **{key: runs[(vector, model)][key] for key in BEST_RUN_KEYS if (vector, model) in runs},
        }
    payload["code"] = code_version()
    _write_json(best_path, payload)


def best_model_of(best_path: str | Path, vector: str) -> dict[str, Any]:
    """The entry of ``vector`` in ``best_models.json``."""
    return json.loads(Path(best_path).read_text(encoding="utf-8"))["best"][vector]


def attribute_selection(
    matrix_path: str | Path,
    hyperparameters: Mapping[str, Any],
    seed: int,
    selection_path: str | Path,
    ranking_path: str | Path,
    groups_path: str | Path,
) -> None:
    """5.3.1: root and first-level attributes of the tree on all data; information-gain ranking."""
    from cloudsig.learning.analyses.impact import tree_top_attributes
    from cloudsig.learning.analyses.infogain import group_info_gain, info_gain_ranking

    frame = read_matrix(matrix_path)
    tree, columns = fit_on_all_objects(frame, "tree", hyperparameters, seed)
    ranking = info_gain_ranking(frame[columns], frame["label"].to_numpy())
    top = tree_top_attributes(tree, columns)
    _write_json(selection_path, {**top, "code": code_version()})
    atomic_write_text(ranking_path, ranking.to_csv(index=False, float_format="%.6g"))
    atomic_write_text(groups_path, group_info_gain(ranking).to_csv(index=False, float_format="%.6g"))


def impact_columns(columns: Sequence[str], analysis: str, group: str) -> list[str]:
    """The attributes kept by one subtraction (all but ``group``) or singleton (only ``group``) run."""
    from cloudsig.learning.analyses.impact import singleton_sets, subtraction_sets

    sets = subtraction_sets(columns) if analysis == "subtraction" else singleton_sets(columns)
    return list(sets[group])


def change_against_full(metrics: Mapping[str, Any], best: Mapping[str, Any], alpha: float = 0.05) -> dict[str, Any]:
    """The paired corrected t-test of one impact run against the full vector's best run, on the
    same CV folds (5.3.2): the change's standard error, ``1 - alpha`` interval and p-value.

    NaN when the best run's folds are not known (an old ``best_models.json``) or the protocol
    has a single split (hold-out: no folds to pair).
    """
    from cloudsig.learning.metrics.paired_tests import corrected_resampled_ttest

    nan = float("nan")
    full = [a for rep in best.get("fold_accuracies", []) for a in rep]
    mine = [a for rep in metrics["fold_accuracies"] for a in rep]
    if len(full) < 2 or len(full) != len(mine) or best.get("fold_sizes") != metrics["fold_sizes"]:
        return {"change_se": nan, "change_ci_low": nan, "change_ci_high": nan, "change_p_value": nan}
    test = corrected_resampled_ttest(mine, full, float(metrics["test_train_ratio"]), alpha)
    return {"change_se": test.standard_error, "change_ci_low": test.ci_low,
            "change_ci_high": test.ci_high, "change_p_value": test.p_value}


def impact_row(vector: str, analysis: str, group: str, metrics: Mapping[str, Any],
               best: Mapping[str, Any]) -> dict[str, Any]:
    """One group's row of an impact table: its run's accuracy and ROC area with their
    uncertainty, and the change against the full vector's best run (:func:`change_against_full`)."""
    return {
        "vector": vector,
        "model": best["model"],
        "analysis": analysis,
        "group": group,
        "n_attributes": metrics["n_attributes"],
        "accuracy": metrics["accuracy"],
        "accuracy_se": metrics["accuracy_se"],
        "accuracy_ci_low": metrics["accuracy_ci_low"],
        "accuracy_ci_high": metrics["accuracy_ci_high"],
        "accuracy_std": metrics.get("accuracy_std"),
        "weighted_roc_auc": metrics["weighted_roc_auc"],
        "weighted_roc_auc_std": metrics.get("weighted_roc_auc_std"),
        "accuracy_change": metrics["accuracy"] - best["accuracy"],
        "roc_change": metrics["weighted_roc_auc"] - best["weighted_roc_auc"],
        "full_accuracy": best["accuracy"],
        "full_weighted_roc_auc": best["weighted_roc_auc"],
        **change_against_full(metrics, best),
    }


def impact_analysis(
    matrix_path: str | Path,
    best_path: str | Path,
    vector: str,
    analysis: str,
    groups: Sequence[str],
    hyperparameters: Mapping[str, Any],
    evaluation: Mapping[str, Any],
    seed: int,
    threads: int,
    table_path: str | Path,
    details_path: str | Path,
) -> None:
    """5.3.2 / 5.3.3: the vector's best model on each group's attribute subset, one row per group,
    with the change in accuracy and ROC area against the full vector's best run.

    With ``threads`` above 1 the groups run side by side, one a thread (the fits release the GIL
    in their compiled parts; each group's run is seeded on its own, so the numbers do not depend
    on the threads). A progress line follows each group as it ends (and each group's fits,
    :func:`run_model`)."""
    from concurrent.futures import ThreadPoolExecutor, as_completed

    import pandas as pd
    from threadpoolctl import threadpool_limits

    from cloudsig.learning.model_selection.evaluation import run_model
    from cloudsig.learning.models import attribute_columns
    from cloudsig.progress import Progress

    best = best_model_of(best_path, vector)
    frame = read_matrix(matrix_path)
    columns = attribute_columns(frame)
    label = f"impact_analysis {analysis} {best['model']}@{vector}"
    progress = Progress(label, len(groups), "group")
    workers = max(1, min(int(threads), len(groups)))

    def group_run(group: str) -> dict[str, Any]:
        return run_model(frame, best["model"], hyperparameters, evaluation_settings(evaluation, seed),
                         columns=impact_columns(columns, analysis, group),
                         n_threads=threads if workers == 1 else 1,
                         progress_label=f"{label} group {group}")[0]

    details: dict[str, Any] = {}
    # one BLAS thread a group, set once: threadpoolctl's limits are process-wide
    with threadpool_limits(limits=int(threads) if workers == 1 else 1), \
            ThreadPoolExecutor(max_workers=workers) as pool:
        runs = {pool.submit(group_run, group): group for group in groups}
        for done in as_completed(runs):
            details[runs[done]] = done.result()
            progress.step(f"{runs[done]}: accuracy {details[runs[done]]['accuracy']:.4f}")
    details = {group: details[group] for group in groups}
    rows = [impact_row(vector, analysis, group, metrics, best)
            for group, metrics in details.items()]
    _write_json(details_path, {"vector": vector, "analysis": analysis, "model": best["model"],
                               "groups": details, "code": code_version()})
    atomic_write_text(table_path, pd.DataFrame(rows).to_csv(index=False, float_format="%.6g"))

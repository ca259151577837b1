"""The population and the bins, measured: one fixed model's accuracy against both.

The dissertation fixes the shape distributions' population at 50 % of the points (4.3.5) and
does not give the number of bins. The ablation re-computes every object's ten distributions and
their curve fits with another population (``sampling_rate`` tuples per point) and bin count,
keeps the features that do not depend on them (bounding box, size class, symmetry, Poly(5,5)),
builds both feature vectors and evaluates one fixed model on each: with the run's
cross-validation, and on a dataset with a train/test split by cross-validation on the training
objects only (the test split is never used to choose a setting).

A setting's accuracy is a mean over the folds, so it carries the folds' corrected standard error
and 95 % interval, and the per-fold accuracies themselves: every setting is evaluated on the
same folds (the same objects, labels and seed), so two settings are compared by the corrected
resampled t-test on those folds, not by the larger number. Each setting is tested against the
faithful one (:data:`FAITHFUL_SETTING`), and the setting recommended for each vector is chosen
by the one-standard-error rule: the simplest (fewest tuples, then fewest bins) within one
standard error of the best.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from cloudsig.catalog.descriptors import parse_setting, setting_name
from cloudsig.features.populations import uniform_setting, with_setting

__all__ = [
    "ALPHA",
    "FAITHFUL_SETTING",
    "ablation_markdown",
    "cap_per_class",
    "compare_settings",
    "evaluate_vectors",
    "objects_digest",
    "own_feature_seconds",
    "parse_population",
    "parse_setting",
    "population_name",
    "recompute_population",
    "reference_setting",
    "settings",
    "setting_name",
    "training_documents",
    "uniform_setting",
    "verdicts",
    "with_setting",
]


#: The dissertation's own setting: the text's population (50 % of the points, 4.3.5: 0.5 N
#: tuples) at 64 bins, the project's default since the text gives no bin count. Every other
#: setting is tested against it.
FAITHFUL_SETTING = "rate0.5_bins64"

#: The level of the ablation's tests and intervals (Weka Experimenter's default).
ALPHA = 0.05


def settings(sampling_rates: Iterable[float], bins: Iterable[int]) -> list[str]:
    """Every (population, bins) combination, as setting names."""
    return [setting_name(rate, b) for rate in sampling_rates for b in bins]


def cap_per_class(documents: Sequence[Mapping[str, Any]], cap: int | None) -> list[Mapping[str, Any]]:
    """The first ``cap`` objects (by id) of each class and split; all of them if ``cap`` is None.

    A large dataset's ablation can run on a deterministic, class-balanced subset: the nine
    settings each re-fit every distribution of every object.
    """
    ordered = sorted(documents, key=lambda d: str(d["object_id"]))
    if cap is None:
        return ordered
    kept: list[Mapping[str, Any]] = []
    counts: dict[tuple[str, str], int] = {}
    for document in ordered:
        key = (str(document["label"]), str(document.get("split", "all")))
        if counts.get(key, 0) < int(cap):
            counts[key] = counts.get(key, 0) + 1
            kept.append(document)
    return kept


def training_documents(
    documents: Sequence[Mapping[str, Any]], evaluation: Mapping[str, Any]
) -> tuple[list[Mapping[str, Any]], dict[str, Any]]:
    """The objects and the evaluation an ablation may choose settings on: a dataset with a
    train/test split gives its training objects, cross-validated with the run's folds, so that
    no setting is ever chosen on the test split; any other dataset all objects, as configured."""
    train = [d for d in documents if d.get("split") == "train"]
    if not train:
        return list(documents), dict(evaluation)
    return train, {**dict(evaluation), "protocol": "cv"}


def reference_setting(names: Iterable[str], run_setting: str | None = None) -> str | None:
    """The setting the others are tested against: :data:`FAITHFUL_SETTING` when the grid has
    it, else the run's own setting when the grid has that, else None (no paired tests)."""
    names = list(names)
    for candidate in (FAITHFUL_SETTING, run_setting):
        if candidate is not None and candidate in names:
            return candidate
    return None


def objects_digest(object_ids: Iterable[Any]) -> str:
    """A short digest of the objects of a matrix, in row order: two settings whose digests are
    equal were cross-validated on the same folds (the folds are a function of the rows' labels
    and the seed), so their per-fold accuracies pair."""
    joined = "\n".join(str(o) for o in object_ids)
    return hashlib.sha256(joined.encode("utf-8")).hexdigest()[:16]


def population_name(sampling_rate: float) -> str:
    """The file-name form of one population (all its bin counts): ``rate0.5``."""
    return f"rate{float(sampling_rate):g}"


def parse_population(name: str) -> float:
    """Inverse of :func:`population_name`."""
    if not name.startswith("rate"):
        raise ValueError(f"not an ablation population name: {name!r} (expected rate<r>)")
    return float(name[4:])


def recompute_population(
    document: Mapping[str, Any],
    points: NDArray[np.float64],
    params: Mapping[str, Any],
    sampling_rate: float,
    bins: Sequence[int],
    object_seed: int,
) -> dict[int, tuple[dict[str, Any], float]]:
    """Copies of an object's feature document whose ten descriptors are re-computed at one
    population for each bin count of ``bins``, with the seconds each setting costs
    (:func:`cloudsig.features.populations.descriptors_at_population`: a setting equal to the
    run's reproduces its descriptors exactly)."""
    from cloudsig.features.populations import descriptors_at_population

    return {b: ({**document, "features": {**document["features"], "descriptors": descriptors}}, seconds)
            for b, (descriptors, seconds) in descriptors_at_population(points, params, sampling_rate, bins,
                                                                      object_seed).items()}


def own_feature_seconds(document: Mapping[str, Any]) -> float:
    """What the run's own ten distributions and their fits cost for one object, from the
    timings its feature document recorded (the ablation reuses them rather than re-computing)."""
    return float(sum(sum(entry.get("timings_s", {}).values())
                     for entry in document["features"]["descriptors"].values()))


def evaluate_vectors(
    documents: Sequence[Mapping[str, Any]],
    vectors: Sequence[str],
    model: str,
    hyperparameters: Mapping[str, Any],
    evaluation: Mapping[str, Any],
    seed: int,
    progress_label: str = "ablation",
) -> list[dict[str, Any]]:
    """Accuracy with its uncertainty, weighted ROC area and objects used of ``model`` on each
    vector's matrix, with the run's evaluation section (protocol, folds, repeats) and seed.
    Each fit's progress line names the job ``"<progress_label> <model>@<vector>"``.

    Each row carries the accuracy's corrected standard error and 95 % interval, the per-fold
    accuracies (one list per repeat; the paired tests' units), the folds' test/train ratio and
    a digest of the objects (equal digests: the same folds). An object with a failed fit is
    left out of that vector (and counted).
    """
    from cloudsig.features.matrices import build_matrix
    from cloudsig.learning.model_selection.evaluation import run_model
    from cloudsig.learning.model_selection.settings import evaluation_settings

    rows = []
    for vector in vectors:
        frame, excluded = build_matrix(documents, vector, on_bad_object="skip")
        metrics, _ = run_model(frame, model, hyperparameters, evaluation_settings(evaluation, seed),
                               progress_label=f"{progress_label} {model}@{vector}")
        rows.append(
            {
                "vector": vector,
                "model": model,
                "accuracy": float(metrics["accuracy"]),
                "accuracy_se": float(metrics["accuracy_se"]),
                "accuracy_ci_low": float(metrics["accuracy_ci_low"]),
                "accuracy_ci_high": float(metrics["accuracy_ci_high"]),
                "fold_accuracies": [[float(a) for a in rep] for rep in metrics["fold_accuracies"]],
                "test_train_ratio": float(metrics["test_train_ratio"]),
                "weighted_roc_area": float(metrics["weighted_roc_auc"]),
                "n_objects": len(frame),
                "n_excluded": len(excluded),
                "objects_digest": objects_digest(frame["object_id"]),
            }
        )
    return rows


def _flat(folds: Any) -> list[float]:
    """Per-fold accuracies as one list, repeat by repeat (a CSV cell holds them as JSON)."""
    if isinstance(folds, str):
        folds = json.loads(folds)
    return [float(a) for rep in folds for a in (rep if isinstance(rep, list) else [rep])]


def compare_settings(
    frame: pd.DataFrame,  # noqa: F821
    reference: str | None,
    alpha: float = ALPHA,
) -> pd.DataFrame:  # noqa: F821
    """The ablation's rows with the evidence: each setting against ``reference`` on the same
    folds, and the setting each vector's one-standard-error rule recommends.

    Added columns: ``n_folds`` (folds times repeats), ``reference`` (the setting compared
    with), ``delta`` (mean per-fold accuracy difference, setting minus reference),
    ``delta_ci_low`` / ``delta_ci_high`` (its ``1 - alpha`` interval), ``p_value`` (the
    corrected resampled t-test, two-sided), ``significant`` (``p < alpha``), ``paired`` (the two
    rows share their objects and folds: otherwise no test, the columns empty) and
    ``recommended`` (the one-SE choice: among the settings ordered by fewest tuples, then
    fewest bins, the first whose accuracy is at least the best's minus the best's SE). The
    reference row has ``delta`` 0 and no test.
    """
    from cloudsig.learning.metrics.paired_tests import corrected_resampled_ttest
    from cloudsig.learning.metrics.uncertainty import one_standard_error_choice

    out = frame.copy().reset_index(drop=True)
    names = [setting_name(r, b) for r, b in zip(out["sampling_rate"], out["bins"])]
    out["n_folds"] = [len(_flat(f)) for f in out["fold_accuracies"]]
    out["reference"] = reference
    for column in ("delta", "delta_ci_low", "delta_ci_high", "p_value"):
        out[column] = math.nan
    out["significant"] = False
    out["paired"] = False
    out["recommended"] = False
    for _, rows in out.groupby("vector", sort=False):
        index = list(rows.index)
        ref = [i for i in index if names[i] == reference]
        if ref:
            r = ref[0]
            base = _flat(out.at[r, "fold_accuracies"])
            for i in index:
                same = (out.at[i, "objects_digest"] == out.at[r, "objects_digest"]
                        and out.at[i, "n_folds"] == out.at[r, "n_folds"])
                if not same:
                    continue
                out.at[i, "paired"] = True
                if i == r:
                    out.at[i, "delta"] = 0.0
                    continue
                test = corrected_resampled_ttest(_flat(out.at[i, "fold_accuracies"]), base,
                                                 float(out.at[i, "test_train_ratio"]), alpha)
                out.at[i, "delta"] = test.mean_difference
                out.at[i, "delta_ci_low"] = test.ci_low
                out.at[i, "delta_ci_high"] = test.ci_high
                out.at[i, "p_value"] = test.p_value
                out.at[i, "significant"] = test.significant
        order = sorted(range(len(index)), key=lambda k: (float(out.at[index[k], "sampling_rate"]),
                                                          int(out.at[index[k], "bins"])))
        chosen = one_standard_error_choice(out.loc[index, "accuracy"].to_numpy(dtype=float),
                                           out.loc[index, "accuracy_se"].to_numpy(dtype=float), order)
        out.at[index[chosen], "recommended"] = True
    return out


def verdicts(compared: pd.DataFrame, alpha: float = ALPHA) -> list[str]:  # noqa: F821
    """One plain sentence per vector: the best setting, the one-SE recommendation, and whether
    any setting beats (or falls below) the reference at level ``alpha``."""
    lines = []
    for vector, rows in compared.groupby("vector", sort=False):
        best = rows.loc[rows["accuracy"].idxmax()]
        chosen = rows[rows["recommended"]].iloc[0]
        reference = rows["reference"].iloc[0]
        text = (f"**{vector}**: best accuracy {best['accuracy']:.3f} ± {best['accuracy_se']:.3f} "
                f"at {_label(best)}; the one-standard-error rule recommends {_label(chosen)} "
                f"({chosen['accuracy']:.3f} ± {chosen['accuracy_se']:.3f}), the simplest setting within "
                "one SE of the best.")
        ref_rows = rows[[setting_name(r, b) == reference for r, b in zip(rows["sampling_rate"], rows["bins"])]]
        if reference is None or ref_rows.empty:
            text += " No reference setting in the grid: no paired tests."
        else:
            tested = rows[rows["paired"] & rows["p_value"].notna()]
            better = tested[tested["significant"] & (tested["delta"] > 0)]
            worse = tested[tested["significant"] & (tested["delta"] < 0)]
            ref_label = _label(ref_rows.iloc[0])
            ref_words = (f"the dissertation's setting ({ref_label})" if reference == FAITHFUL_SETTING
                         else f"the run's own setting ({ref_label})")
            if better.empty:
                text += (f" **No setting beats {ref_words} at α = {alpha:g}**"
                         f" ({len(tested)} paired tests over {int(ref_rows.iloc[0]['n_folds'])} folds).")
            else:
                text += (f" Better than {ref_words} at α = {alpha:g}: "
                         + ", ".join(f"{_label(row)} (Δ {row['delta']:+.3f}, p = {row['p_value']:.3g})"
                                     for _, row in better.iterrows()) + ".")
            if chosen["paired"] and not chosen["significant"] and not np.isnan(chosen["p_value"]):
                text += (f" The recommendation's own difference from it (Δ {chosen['delta']:+.3f}, "
                         f"p = {chosen['p_value']:.3g}) is not significant: keeping {ref_words} is as "
                         "well supported.")
            if not worse.empty:
                text += (" Worse: " + ", ".join(f"{_label(row)} (Δ {row['delta']:+.3f}, p = {row['p_value']:.3g})"
                                                 for _, row in worse.iterrows()) + ".")
            unpaired = rows[~rows["paired"]]
            if not unpaired.empty:
                text += (" Not tested (other objects than the reference, so other folds): "
                         + ", ".join(_label(row) for _, row in unpaired.iterrows()) + ".")
        lines.append(text)
    return lines


def _label(row: Mapping[str, Any]) -> str:
    return f"{float(row['sampling_rate']):g} N, {int(row['bins'])} bins"


def _test_cells(row: Mapping[str, Any]) -> tuple[str, str, str]:
    """A row's Δ, Δ interval and p as Markdown cells ("reference" for the reference row)."""
    if setting_name(row["sampling_rate"], row["bins"]) == row["reference"]:
        return "reference", "", ""
    if not row["paired"] or math.isnan(row["p_value"]):
        return "", "", ""
    return (f"{row['delta']:+.3f}" + (" *" if row["significant"] else ""),
            f"[{row['delta_ci_low']:+.3f}, {row['delta_ci_high']:+.3f}]", f"{row['p_value']:.3g}")


def ablation_markdown(compared: pd.DataFrame, alpha: float = ALPHA) -> str:  # noqa: F821
    """The ablation as Markdown: accuracy ± SE and its interval per (population, bins) and
    vector, each setting's paired test against the reference, the one-SE recommendation, the
    cost, and one verdict per vector (from :func:`compare_settings`' frame)."""
    from cloudsig.tabular import to_markdown

    shown = compared[["sampling_rate", "bins", "vector", "model"]].copy()
    level = f"{100 * (1 - alpha):g} %"
    shown["accuracy ± SE"] = [f"{a:.3f} ± {se:.3f}"
                              for a, se in zip(compared["accuracy"], compared["accuracy_se"])]
    shown[f"{level} CI"] = [f"[{lo:.3f}, {hi:.3f}]" for lo, hi in
                            zip(compared["accuracy_ci_low"], compared["accuracy_ci_high"])]
    cells = [_test_cells(row) for _, row in compared.iterrows()]
    delta, interval, p = ([c[k] for c in cells] for k in range(3))
    shown["Δ vs reference"] = delta
    shown[f"Δ {level} CI"] = interval
    shown["p"] = p
    shown["1-SE choice"] = ["yes" if r else "" for r in compared["recommended"]]
    shown["weighted_roc_area"] = compared["weighted_roc_area"].round(3)
    for column in ("n_objects", "n_excluded"):
        shown[column] = compared[column]
    shown["feature_seconds_per_object"] = compared["feature_seconds_per_object"].round(3)
    shown["load_average"] = compared["load_average"].round(2)
    reference = compared["reference"].iloc[0] if len(compared) else None
    folds = int(compared["n_folds"].max()) if len(compared) else 0
    note = ("sampling_rate: tuples per point (0.5 = the dissertation's 50 %). "
            f"accuracy ± SE and its {level} interval: the mean over the {folds} cross-validation folds "
            "(folds x repeats) with the corrected resampled (Nadeau-Bengio) standard error. "
            f"Δ vs reference: the mean per-fold difference from {reference or 'no reference'} "
            "(the dissertation's 0.5 N at the default 64 bins, or the run's own setting when the grid "
            "lacks it), on the same folds, with its interval and the two-sided p of the corrected "
            f"resampled t-test; * marks p < {alpha:g}. Each test is at α = {alpha:g} on its own, "
            "not corrected for the number of settings. 1-SE choice: the simplest setting (fewest "
            "tuples, then fewest bins) whose accuracy is within one SE of the best's. "
            "feature_seconds_per_object: the ten distributions and their curve fits of one object, "
            "one core (the population's sampling, shared by its bin counts, plus that count's fits), "
            "measured at the load average shown (the 1-minute load when the population's job ended); "
            "for the run's own setting, whose features are reused, the timings its feature documents "
            "recorded.")
    verdict = "\n\n".join(verdicts(compared, alpha))
    return to_markdown(shown, title="Population x bins ablation", note=note + "\n\n" + verdict)

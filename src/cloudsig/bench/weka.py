"""Parity with real Weka: the dissertation's classifiers run by Weka on cloudsig's ARFF matrices,
beside cloudsig's own runs of the same models on the same data (Chapter 5 was done in Weka).

- :func:`weka_classifier` maps a model of :mod:`cloudsig.catalog.models` and cloudsig's
  hyperparameters to Weka's command line (J48 ``-U``, RandomForest ``-I 10``,
  MultilayerPerceptron ``-H a -L 0.3 -M 0.2 -N 500``, and Bagging, AdaBoostM1 and Stacking of
  each).
- :func:`run_weka_cv` runs Weka's own stratified cross-validation (``-x folds -s seed``) and
  reads its accuracy and weighted ROC area; :func:`run_weka_split` trains on one ARFF and tests
  on another.
- :func:`weka_folds` asks Weka which rows each fold of ``-x folds -s seed`` tests (its filter
  ``StratifiedRemoveFolds`` builds the folds exactly as its cross-validation does), so that
  cloudsig's Weka-faithful fold assignment can be checked against Weka itself.
- :func:`parity` puts repeated cross-validation of both sides in one table, with the spread
  over seeds that tells a real difference from fold noise; :func:`holdout_parity` does the same
  for a dataset with a train/test split (ModelNet10's), both sides trained on the train rows
  and tested on the test rows.

Weka 3.6 is Debian's ``weka`` package; the jar's path is an argument (the command line's
default is Debian's ``/usr/share/java/weka.jar``).
"""

from __future__ import annotations

import re
import subprocess
import tempfile
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["holdout_parity", "holdout_parity_report", "parity", "parity_summary", "run_weka_cv", "run_weka_split", "weka_classifier", "weka_folds"]

_CLASSES = {
    "tree": "weka.classifiers.trees.J48",
    "forest": "weka.classifiers.trees.RandomForest",
    "mlp": "weka.classifiers.functions.MultilayerPerceptron",
}
_ENSEMBLES = {"bagging": "weka.classifiers.meta.Bagging", "boosting": "weka.classifiers.meta.AdaBoostM1"}


def _primitive_options(base: str, hp: Mapping[str, Mapping[str, Any]], seed: int) -> list[str]:
    if base == "tree":
        return ["-U", "-M", str(hp["tree"]["min_samples_leaf"])]
    if base == "forest":
        return ["-I", str(hp["forest"]["n_estimators"]), "-K", "0", "-S", str(seed)]
    mlp = hp["mlp"]
    return ["-L", str(mlp["learning_rate"]), "-M", str(mlp["momentum"]), "-N", str(mlp["epochs"]),
            "-V", "0", "-S", str(seed), "-E", "20", "-H", str(mlp["hidden"])]


def weka_classifier(model: str, hyperparameters: Mapping[str, Any] | None = None, seed: int = 1) -> list[str]:
    """Weka's class name and options for one of the twelve models (Section 5.2)."""
    from cloudsig.catalog.models import MODELS, STACK_ORDER
    from cloudsig.learning.models import resolve_hyperparameters

    hp = resolve_hyperparameters(hyperparameters)
    entry = MODELS[model]
    if entry.family == "beyond":
        raise ValueError(f"{model} is beyond the dissertation and has no Weka counterpart")
    base = [_CLASSES[entry.base], *_primitive_options(entry.base, hp, seed)]
    if entry.family == "primitive":
        return base
    if entry.family in _ENSEMBLES:
        section = hp[entry.family]
        options = ["-S", str(seed), "-I", str(section["n_estimators"])]
        if entry.family == "bagging":
            options = ["-P", str(int(round(100 * float(section["max_samples"])))), *options]
        return [_ENSEMBLES[entry.family], *options, "-W", base[0], "--", *base[1:]]
    stack = [" ".join([_CLASSES[m], *_primitive_options(m, hp, seed)]) for m in STACK_ORDER]
    return ["weka.classifiers.meta.Stacking", "-X", str(hp["stacking"]["cv_folds"]), "-M", " ".join(base),
            "-S", str(seed), *(option for b in stack for option in ("-B", b))]


_CORRECT = re.compile(r"Correctly Classified Instances\s+(\d+)\s+([\d.]+)\s*%")
_WEIGHTED = re.compile(r"Weighted Avg\.\s+(.*)$", re.MULTILINE)


def _java(jar: str | Path, arguments: Sequence[str], timeout: float, memory_mb: int) -> tuple[str, float]:
    start = time.perf_counter()
    result = subprocess.run(["java", f"-Xmx{memory_mb}m", "-cp", str(jar), *arguments],
                            capture_output=True, text=True, timeout=timeout, check=False)
    seconds = time.perf_counter() - start
    if result.returncode != 0:
        raise RuntimeError(f"weka {' '.join(arguments[:1])} failed: {(result.stderr or result.stdout)[-500:]}")
    return result.stdout, seconds


def _evaluation(text: str) -> dict[str, float]:
    """Accuracy (%) and weighted ROC area of the last evaluation section of Weka's output."""
    correct = _CORRECT.findall(text)
    weighted = _WEIGHTED.findall(text)
    if not correct or not weighted:
        raise RuntimeError(f"cannot read Weka's evaluation from: {text[-800:]}")
    columns = weighted[-1].split()  # TP rate, FP rate, precision, recall, F-measure, ROC area
    return {"accuracy": float(correct[-1][1]), "weighted_roc_auc": float(columns[5])}


def _split_options(classifier: list[str]) -> tuple[list[str], list[str]]:
    """A classifier's command line cut where the base classifier's options start (``--``): the
    evaluation options go before them."""
    if "--" not in classifier:
        return classifier, []
    cut = classifier.index("--")
    return classifier[:cut], classifier[cut:]


def run_weka_cv(
    jar: str | Path, arff: str | Path, model: str, hyperparameters: Mapping[str, Any] | None = None,
    folds: int = 10, seed: int = 1, timeout: float = 7200, memory_mb: int = 2048,
) -> dict[str, float]:
    """Weka's stratified ``folds``-fold cross-validation (``-x folds -s seed``) of ``model``;
    accuracy (%), weighted ROC area and the wall time of the whole run (s)."""
    head, tail = _split_options(weka_classifier(model, hyperparameters, seed))
    arguments = [*head, "-t", str(arff), "-x", str(folds), "-s", str(seed), "-v", "-o", "-i", *tail]
    text, seconds = _java(jar, arguments, timeout, memory_mb)
    return {**_evaluation(text), "time_s": seconds}


def run_weka_split(
    jar: str | Path, train: str | Path, test: str | Path, model: str,
    hyperparameters: Mapping[str, Any] | None = None, seed: int = 1, timeout: float = 7200, memory_mb: int = 2048,
) -> dict[str, float]:
    """``model`` trained by Weka on ``train`` and evaluated on ``test``."""
    head, tail = _split_options(weka_classifier(model, hyperparameters, seed))
    text, seconds = _java(jar, [*head, "-t", str(train), "-T", str(test), "-v", "-o", "-i", *tail], timeout, memory_mb)
    return {**_evaluation(text), "time_s": seconds}


def weka_folds(jar: str | Path, frame: Any, folds: int = 10, seed: int = 1) -> np.ndarray:
    """The fold (0-based) that tests each row of ``frame`` in Weka's ``-x folds -s seed``.

    Each row gets its index as an extra numeric attribute; Weka's ``StratifiedRemoveFolds``
    (``-S seed -N folds -F k``) then returns the rows of test fold ``k``.
    """
    from cloudsig.features.matrices import write_arff

    tagged = frame.copy()
    tagged.insert(3, "__row", np.arange(len(frame), dtype=float))
    out = np.full(len(frame), -1, dtype=np.int64)
    with tempfile.TemporaryDirectory() as work:
        source = Path(work) / "tagged.arff"
        write_arff(tagged, source, "tagged")
        for k in range(1, folds + 1):
            target = Path(work) / f"fold{k}.arff"
            _java(jar, ["weka.filters.supervised.instance.StratifiedRemoveFolds", "-i", str(source),
                        "-o", str(target), "-c", "last", "-S", str(seed), "-N", str(folds), "-F", str(k)], 600, 1024)
            text = target.read_text(encoding="utf-8")
            data = text[text.upper().index("@DATA") + 5:]
            for line in data.splitlines():
                if line.strip() and not line.startswith("%"):
                    out[int(float(line.split(",")[0]))] = k - 1  # __row is the first attribute
    if (out < 0).any():
        raise RuntimeError("Weka's folds do not cover every row")
    return out


def _cloudsig_cv(frame: Any, model: str, hyperparameters: Mapping[str, Any] | None, folds: int, seed: int) -> dict:
    return _cloudsig_run(frame, model, hyperparameters,
                         {"protocol": "cv", "folds": folds, "repeats": 1, "seed": seed, "stratification": "weka"})


def _cloudsig_run(frame: Any, model: str, hyperparameters: Mapping[str, Any] | None,
                  evaluation: Mapping[str, Any]) -> dict:
    from cloudsig.learning.model_selection.evaluation import run_model

    start = time.perf_counter()
    metrics, _ = run_model(frame, model, hyperparameters, evaluation)
    return {"accuracy": 100.0 * float(metrics["accuracy"]),  # run_model's accuracy is a fraction
            "weighted_roc_auc": float(metrics["weighted_roc_auc"]), "time_s": time.perf_counter() - start}


def _paired_row(vector: str, model: str, seed: int, weka: Mapping[str, float], ours: Mapping[str, float]) -> dict:
    """One row of a parity table: both sides' figures, prefixed ``weka_`` and ``cloudsig_``."""
    return {"vector": vector, "model": model, "seed": seed,
            **{f"weka_{k}": v for k, v in weka.items()}, **{f"cloudsig_{k}": v for k, v in ours.items()}}


def parity(
    jar: str | Path, matrices: Mapping[str, tuple[str | Path, str | Path]], models: Sequence[str],
    seeds: Sequence[int] = (1, 2, 3, 4, 5), hyperparameters: Mapping[str, Any] | None = None, folds: int = 10,
) -> list[dict[str, Any]]:
    """One row per vector, model and seed: Weka's and cloudsig's cross-validated accuracy (%),
    weighted ROC area and time. ``matrices`` maps a vector to its (Parquet, ARFF) files, which
    hold the same rows in the same order."""
    import pandas as pd

    rows = []
    for vector, (parquet, arff) in matrices.items():
        frame = pd.read_parquet(parquet)
        for model in models:
            for seed in seeds:
                weka = run_weka_cv(jar, arff, model, hyperparameters, folds, seed)
                ours = _cloudsig_cv(frame, model, hyperparameters, folds, seed)
                rows.append(_paired_row(vector, model, seed, weka, ours))
    return rows


def holdout_parity(
    jar: str | Path, matrices: Mapping[str, tuple[str | Path, str | Path, str | Path]], models: Sequence[str],
    seeds: Sequence[int] = (1,), hyperparameters: Mapping[str, Any] | None = None,
) -> list[dict[str, Any]]:
    """One row per vector, model and seed: Weka and cloudsig each train ``model`` on the train
    rows and test it on the test rows; accuracy (%), weighted ROC area and time of both.

    ``matrices`` maps a vector to its Parquet matrix (with a ``split`` column) and its train and
    test ARFF halves, which hold the Parquet's train and test rows. The test rows are the same
    for both sides, so a seed changes only the learners' own randomness (bootstrap samples,
    random features, initial weights); J48 has none.
    """
    import pandas as pd

    rows = []
    for vector, (parquet, train_arff, test_arff) in matrices.items():
        frame = pd.read_parquet(parquet)
        for model in models:
            for seed in seeds:
                weka = run_weka_split(jar, train_arff, test_arff, model, hyperparameters, seed)
                ours = _cloudsig_run(frame, model, hyperparameters, {"protocol": "holdout", "seed": seed})
                rows.append(_paired_row(vector, model, seed, weka, ours))
    return rows


def parity_summary(rows: Sequence[Mapping[str, Any]]) -> Any:
    """Per vector and model: mean and sd over seeds of each side, the difference of the means
    (cloudsig - Weka, points) and its noise, the standard error ``sqrt(sd_w^2/n + sd_c^2/n)``;
    ``beyond_noise`` when the difference exceeds twice that."""
    import pandas as pd

    frame = pd.DataFrame(rows)
    out = []
    for (vector, model), group in frame.groupby(["vector", "model"], sort=False):
        n = len(group)
        w, c = group["weka_accuracy"], group["cloudsig_accuracy"]
        noise = float(np.sqrt(w.var(ddof=1) / n + c.var(ddof=1) / n)) if n > 1 else float("nan")
        delta = float(c.mean() - w.mean())
        out.append({
            "vector": vector, "model": model, "seeds": n,
            "weka_accuracy": w.mean(), "weka_sd": w.std(ddof=1), "cloudsig_accuracy": c.mean(),
            "cloudsig_sd": c.std(ddof=1), "delta": delta, "noise": noise,
            "beyond_noise": bool(abs(delta) > 2 * noise) if n > 1 else None,
            "weka_roc": group["weka_weighted_roc_auc"].mean(), "cloudsig_roc": group["cloudsig_weighted_roc_auc"].mean(),
            "weka_time_s": group["weka_time_s"].mean(), "cloudsig_time_s": group["cloudsig_time_s"].mean(),
        })
    return pd.DataFrame(out)


def per_fold(
    jar: str | Path, frame: Any, model: str, hyperparameters: Mapping[str, Any] | None = None,
    folds: int = 10, seed: int = 1,
) -> list[dict[str, Any]]:
    """Both sides on the same folds (cloudsig's Weka-faithful assignment, which
    :func:`weka_folds` checks against Weka's): per test fold, Weka's and cloudsig's accuracy (%)
    of ``model`` trained on the other folds. What is left of a difference is the learners'."""
    from cloudsig.features.matrices import write_arff
    from cloudsig.learning.columns import attribute_columns, encode_features, nominal_attributes
    from cloudsig.learning.estimators.weka_folds import weka_cv_fold_ids
    from cloudsig.learning.models import build_model

    fold_of = weka_cv_fold_ids(frame["label"].to_numpy(), folds, seed)
    labels = sorted(frame["label"].unique())
    columns = attribute_columns(frame)
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for k in range(folds):
            train, test = frame[fold_of != k], frame[fold_of == k]
            paths = [Path(work) / f"{name}{k}.arff" for name in ("train", "test")]
            for part, path in zip((train, test), paths):
                write_arff(part, path, "fold", labels=labels)
            weka = run_weka_split(jar, paths[0], paths[1], model, hyperparameters, seed)
            estimator = build_model(model, hyperparameters, len(columns), len(labels), seed,
                                    nominal_attributes(columns))
            estimator.fit(encode_features(train, columns), train["label"].to_numpy())
            ours = float(np.mean(estimator.predict(encode_features(test, columns)) == test["label"].to_numpy()))
            rows.append({"model": model, "fold": k + 1, "n_test": len(test),
                         "weka_accuracy": weka["accuracy"], "cloudsig_accuracy": 100.0 * ours})
    return rows


def _ensemble_sizes(hyperparameters: Mapping[str, Any] | None) -> str:
    """The members of the bagging and boosting models, for a report's heading."""
    from cloudsig.learning.models import resolve_hyperparameters

    hp = resolve_hyperparameters(hyperparameters)
    return f"bagging {hp['bagging']['n_estimators']} and boosting {hp['boosting']['n_estimators']} members"


def parity_report(
    jar: str | Path, matrices: Mapping[str, tuple[str | Path, str | Path]], models: Sequence[str],
    seeds: Sequence[int], fold_models: Sequence[str], output: Path,
    hyperparameters: Mapping[str, Any] | None = None,
) -> Path:
    """Run :func:`parity` (with ``hyperparameters`` over the defaults), the fold check and
    :func:`per_fold`; write ``<output>.csv`` (summary), ``<output>.runs.csv``,
    ``<output>_<vector>_folds.csv`` and ``<output>.md``; return the last."""
    import pandas as pd

    from cloudsig.atomic import atomic_write_text
    from cloudsig.tabular import to_markdown
    from cloudsig.learning.estimators.weka_folds import weka_cv_fold_ids

    def markdown_table(frame: Any) -> str:
        return to_markdown(frame.round(2)).rstrip("\n")

    output.parent.mkdir(parents=True, exist_ok=True)
    rows = parity(jar, matrices, models, seeds, hyperparameters)
    summary = parity_summary(rows)
    pd.DataFrame(rows).to_csv(output.with_suffix(".runs.csv"), index=False)
    summary.to_csv(output.with_suffix(".csv"), index=False)
    sections = [f"## Repeated 10-fold cross-validation (accuracy %, mean and sd over seeds "
                f"{', '.join(map(str, seeds))}; delta = cloudsig - Weka; noise = its standard error; "
                f"{_ensemble_sizes(hyperparameters)})",
                "", markdown_table(summary)]
    for vector, (parquet, _) in matrices.items():
        frame = pd.read_parquet(parquet)
        labels = frame["label"].to_numpy()
        same = all(np.array_equal(weka_folds(jar, frame, 10, s), weka_cv_fold_ids(labels, 10, s)) for s in seeds)
        folds = pd.DataFrame([r for m in fold_models for r in per_fold(jar, frame, m)])
        folds.to_csv(output.with_name(f"{output.name}_{vector}_folds.csv"), index=False)
        difference = (folds["cloudsig_accuracy"] - folds["weka_accuracy"]).abs()
        means = folds.groupby("model", sort=False).agg(weka_accuracy=("weka_accuracy", "mean"),
                                                       cloudsig_accuracy=("cloudsig_accuracy", "mean"))
        means["mean_abs_fold_difference"] = difference.groupby(folds["model"], sort=False).mean()
        sections += ["", f"## {vector}: both sides on the same folds (seed 1)", "",
                     f"Weka's `-x 10 -s <seed>` folds are cloudsig's (`weka_cv_fold_ids`) for seeds "
                     f"{', '.join(map(str, seeds))}: **{'yes' if same else 'no'}**.", "",
                     markdown_table(means.reset_index()), "", markdown_table(folds)]
    path = output.with_suffix(".md")
    atomic_write_text(path, "\n".join(sections) + "\n")
    return path


def holdout_parity_report(
    jar: str | Path, matrices: Mapping[str, tuple[str | Path, str | Path, str | Path]], models: Sequence[str],
    seeds: Sequence[int], output: Path, hyperparameters: Mapping[str, Any] | None = None,
) -> Path:
    """Run :func:`holdout_parity` (with ``hyperparameters`` over the defaults); write
    ``<output>.csv`` (summary), ``<output>.runs.csv`` and ``<output>.md``; return the last."""
    import pandas as pd

    from cloudsig.atomic import atomic_write_text
    from cloudsig.tabular import to_markdown

    output.parent.mkdir(parents=True, exist_ok=True)
    rows = holdout_parity(jar, matrices, models, seeds, hyperparameters)
    summary = parity_summary(rows)
    pd.DataFrame(rows).to_csv(output.with_suffix(".runs.csv"), index=False)
    summary.to_csv(output.with_suffix(".csv"), index=False)
    n_test = {vector: int((pd.read_parquet(parquet, columns=["split"])["split"] == "test").sum())
              for vector, (parquet, _, _) in matrices.items()}
    heading = (f"## Train/test split (accuracy %, mean and sd over seeds {', '.join(map(str, seeds))}; "
               f"delta = cloudsig - Weka; noise = its standard error over seeds; {_ensemble_sizes(hyperparameters)})")
    rows_tested = ", ".join(f"{v}: {n}" for v, n in n_test.items())
    text = "\n".join([heading, "", f"Both sides train on the train rows and test on the same test rows ({rows_tested}).",
                      "", to_markdown(summary.round(2)).rstrip("\n"), ""])
    path = output.with_suffix(".md")
    atomic_write_text(path, text)
    return path

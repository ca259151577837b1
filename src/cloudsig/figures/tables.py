"""The dissertation's tables rebuilt from a run's results, each written as CSV and Markdown.

Table 3.1 (classes and instances), 4.1 (bounding boxes of the example objects), 4.2 (size
thresholds with an example object per class), 4.3 (feature vector specifications, counted from
the matrices' real columns) and 5.1 (decision tree specifications).
"""

from __future__ import annotations

import math
import os
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

from cloudsig.atomic import atomic_write_text
from cloudsig.catalog.figures import VECTOR_LABELS, describe

__all__ = [
    "bounding_box_table",
    "class_table",
    "decision_tree_note",
    "decision_tree_table",
    "feature_vector_table",
    "roc_standard_error",
    "size_class_table",
    "write_config",
]


def class_table(classes: Iterable[str], order: Sequence[str] | None = None) -> Any:
    """Table 3.1: ``#``, ``class``, ``instances`` (manifest classes, in ``order`` where given)."""
    import pandas as pd

    counts = Counter(str(c) for c in classes)
    names = [c for c in (order or []) if c in counts] + sorted(c for c in counts if c not in set(order or []))
    frame = pd.DataFrame({"#": range(1, len(names) + 1), "class": names, "instances": [counts[n] for n in names]})
    return frame


def bounding_box_table(examples: Sequence[Mapping[str, Any]]) -> Any:
    """Table 4.1: the example objects' bounding boxes (mm), box volume (cm³) and size class.

    ``examples``: dicts with ``object_id``, ``class`` and the per-object ``features`` document.
    """
    import pandas as pd

    rows = []
    for ex in examples:
        f = ex["features"]
        length, width, height = (float(v) for v in f["bounding_box_mm"])
        rows.append({"object": ex["class"], "object_id": ex["object_id"], "length_mm": round(length, 1),
                     "width_mm": round(width, 1), "height_mm": round(height, 1),
                     "volume_cm3": float(f["bbox_volume_cm3"]), "size_class": f["size_class"]})
    return pd.DataFrame(rows, columns=["object", "object_id", "length_mm", "width_mm", "height_mm",
                                       "volume_cm3", "size_class"])


def size_class_table(objects: Sequence[Mapping[str, Any]], thresholds_cm3: Sequence[float],
                     preferred: Sequence[str] = ()) -> Any:
    """Table 4.2: the five size classes, their volume bounds (cm³) and an example object.

    ``objects``: dicts with ``object_id``, ``class``, ``size_class``, ``volume_cm3``. The example
    of a size class is the first of the ``preferred`` object ids (the Chapter 4 examples) that
    falls in it, else the object (by id) whose volume is closest to the class's geometric centre.
    """
    import pandas as pd

    from cloudsig.features.geometry import SIZE_CLASSES

    bounds = [0.0, *[float(t) for t in thresholds_cm3], math.inf]
    rows = []
    for i, name in enumerate(SIZE_CLASSES):
        members = sorted((o for o in objects if o["size_class"] == name), key=lambda o: o["object_id"])
        chosen = next((o for pid in preferred for o in members if o["object_id"] == pid), None)
        if chosen is None and members:
            lo, hi = max(bounds[i], 1e-3), (bounds[i + 1] if math.isfinite(bounds[i + 1]) else bounds[i] * 100)
            centre = math.sqrt(lo * hi)
            chosen = min(members, key=lambda o: abs(math.log(max(o["volume_cm3"], 1e-12) / centre)))
        rows.append(
            {
                "size_class": name.replace("_", " "),
                "min_volume_cm3": bounds[i],
                "max_volume_cm3": bounds[i + 1] if math.isfinite(bounds[i + 1]) else None,
                "n_objects": len(members),
                "example_object": chosen["class"].replace("_", " ") if chosen else "",
                "example_object_id": chosen["object_id"] if chosen else "",
                "example_volume_cm3": float(chosen["volume_cm3"]) if chosen else None,
            }
        )
    return pd.DataFrame(rows)


def feature_vector_table(columns_by_vector: Mapping[str, Sequence[str]],
                         nominal_by_vector: Mapping[str, Iterable[str]] | None = None) -> Any:
    """Table 4.3 counted from the matrices' attribute columns.

    Nominal: the non-numeric attributes (size class). Numerical: symmetry, the descriptor
    coefficients (per descriptor x 10 when all ten have the same count) and the Poly(5,5)
    coefficients. ``nominal_by_vector`` names each vector's non-numeric columns (from the
    matrix dtypes); without it ``size_class`` is the nominal attribute.
    """
    import pandas as pd

    from cloudsig.learning.analyses.impact import attribute_descriptor

    rows = []
    for vector, columns in columns_by_vector.items():
        given = set(nominal_by_vector.get(vector, ())) if nominal_by_vector else {"size_class"}
        nominal = [c for c in columns if c in given]
        per_descriptor: Counter[str] = Counter()
        n_sym = n_poly = 0
        for c in columns:
            if c in nominal:
                continue
            d = attribute_descriptor(c)
            if d == "symmetry":
                n_sym += 1
            elif d == "poly":
                n_poly += 1
            elif d != "size_class":
                per_descriptor[d] += 1
        counts = sorted(set(per_descriptor.values()))
        n_desc = sum(per_descriptor.values())
        desc_text = (f"{counts[0]} × {len(per_descriptor)}" if len(counts) == 1 else
                     " + ".join(f"{k}:{v}" for k, v in per_descriptor.items()))
        rows.append(
            {
                "feature_vector": describe(VECTOR_LABELS, vector),
                "nominal_size_class": len(nominal),
                "numerical_symmetry": n_sym,
                "numerical_descriptors": desc_text,
                "numerical_descriptor_total": n_desc,
                "numerical_poly_surface": n_poly,
                "length": len(columns),
            }
        )
    return pd.DataFrame(rows)


#: Table 5.1's rows: label, metrics key, display format.
TREE_ROWS: tuple[tuple[str, str, str], ...] = (
    ("Accuracy", "accuracy", "percent"),
    ("Building Time (s)", "build_time_s", "seconds"),
    ("#Leaves", "n_leaves", "int"),
    ("#Nodes", "n_nodes", "int"),
    ("Average ROC Area", "weighted_roc_auc", "roc"),
    ("#Correctly Classified", "n_correct", "int"),
    ("#Incorrectly Classified", "n_incorrect", "int"),
)


def _format(value: Any, kind: str) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if kind == "percent":
        return f"{100 * float(value):.2f}%"
    if kind == "seconds":
        return f"{float(value):.2f}"
    if kind == "roc":
        return f"{float(value):.3f}"
    return f"{int(value)}"


def _sd(values: Any) -> float | None:
    """The sample standard deviation (``ddof = 1``) of the finite values, None below two."""
    if not isinstance(values, Sequence) or isinstance(values, str):
        return None
    finite = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    if len(finite) < 2:
        return None
    mean = sum(finite) / len(finite)
    return math.sqrt(sum((v - mean) ** 2 for v in finite) / (len(finite) - 1))


def _finite(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(float(value))


def roc_standard_error(metrics: Mapping[str, Any]) -> float | None:
    """The corrected resampled standard error of a run's weighted ROC area, from its per-fold
    ROC areas (``fold_weighted_roc_auc``) and ``test_train_ratio`` as the accuracy's is from
    its fold accuracies; None without them or with a single fold (hold-out)."""
    folds, ratio = metrics.get("fold_weighted_roc_auc"), metrics.get("test_train_ratio")
    if not isinstance(folds, Sequence) or not _finite(ratio):
        return None
    values = [float(v) for rep in folds for v in (rep if isinstance(rep, Sequence) else [rep])
              if v is not None and math.isfinite(float(v))]
    from cloudsig.learning.metrics.uncertainty import fold_standard_error

    return fold_standard_error(values, float(ratio))


def _tree_cell(metrics: Mapping[str, Any], key: str, kind: str) -> str:
    """One cell of Table 5.1: the value, and its uncertainty where the run has one: the
    accuracy ± its standard error in percentage points, the ROC area ± its corrected standard
    error, the leaves and nodes with the fold trees' standard deviation."""
    text = _format(metrics.get(key), kind)
    if not text:
        return text
    if key == "accuracy" and _finite(metrics.get("accuracy_se")):
        return f"{text} ± {100 * float(metrics['accuracy_se']):.1f}"
    if key == "weighted_roc_auc":
        se = roc_standard_error(metrics)
        return f"{text} ± {se:.3f}" if se is not None else text
    if key in ("n_leaves", "n_nodes"):
        sd = _sd(metrics.get(f"{key}_per_fold"))
        return f"{text} (sd {sd:.1f})" if sd is not None else text
    return text


def decision_tree_table(tree_runs: Mapping[str, Mapping[str, Any]]) -> Any:
    """Table 5.1: the decision tree's specifications per vector, from ``runs/{vector}/tree.json``.

    The dissertation's rows in its order (:data:`TREE_ROWS`). Where the run holds them, the
    accuracy shows ± its standard error in percentage points ("75.33% ± 2.9"), the ROC area ±
    its corrected standard error, and #Leaves / #Nodes (of the tree fitted on all objects) the
    standard deviation over the cross-validation folds' trees ("54 (sd 4.2)"); a run made before
    those existed gives the bare values. :func:`decision_tree_note` says what each one is.
    """
    import pandas as pd

    rows = []
    for label, key, kind in TREE_ROWS:
        row = {"Descriptor": label}
        for vector, metrics in tree_runs.items():
            row[describe(VECTOR_LABELS, vector)] = _tree_cell(metrics, key, kind)
        rows.append(row)
    return pd.DataFrame(rows)


def decision_tree_note(tree_runs: Mapping[str, Mapping[str, Any]]) -> str:
    """The note under Table 5.1: where the numbers come from and what each ± and sd is, naming
    only the uncertainties that :func:`decision_tree_table` shows for these runs."""
    parts = [("From results/learning/runs/{vector}/tree.json: cross-validated accuracy and ROC area; "
              "building time, leaves and nodes of the tree fitted on all objects.")]
    runs = list(tree_runs.values())
    methods = list(dict.fromkeys(str(m.get("accuracy_se_method") or "") for m in runs
                                 if _finite(m.get("accuracy_se"))))
    if methods:
        how = "; ".join(m for m in methods if m)
        parts.append("Accuracy ± its standard error in percentage points" + (f" ({how})." if how else "."))
        intervals = [f"{describe(VECTOR_LABELS, v)} {100 * float(m['accuracy_ci_low']):.2f}–"
                     f"{100 * float(m['accuracy_ci_high']):.2f} %"
                     for v, m in tree_runs.items()
                     if _finite(m.get("accuracy_ci_low")) and _finite(m.get("accuracy_ci_high"))]
        if intervals:
            parts.append("95 % intervals of the accuracy: " + "; ".join(intervals) + ".")
    if any(roc_standard_error(m) is not None for m in runs):
        parts.append("Average ROC Area ± its corrected resampled standard error over the folds.")
    counts = sorted({len(m.get(f"{k}_per_fold") or []) for m in runs for k in ("n_leaves", "n_nodes")
                     if _sd(m.get(f"{k}_per_fold")) is not None})
    if counts:
        over = " / ".join(str(n) for n in counts)
        parts.append(f"(sd …) after #Leaves and #Nodes: their standard deviation over the {over} "
                     "cross-validation folds' trees.")
    return " ".join(parts)


def write_config(config: Mapping[str, Any], path: str | os.PathLike[str]) -> None:
    """The configuration a run used, as YAML (atomically), for the report."""
    import json

    import yaml

    plain = json.loads(json.dumps(dict(config), default=str))
    atomic_write_text(path, "# The configuration this run used (config.yaml + overlays).\n"
                      + yaml.safe_dump(plain, sort_keys=False, allow_unicode=True))

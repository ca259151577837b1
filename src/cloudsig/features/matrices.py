"""The two feature matrices of Table 4.3, as Parquet (with provenance) and as Weka ARFF.

Columns: ``object_id``, ``label``, ``split`` (identification, not attributes), then the
attributes: ``size_class`` (ordered nominal), ``symmetry``, one column per fitted coefficient
named ``<descriptor>.<model>.<coefficient>`` (e.g. ``D2.fourier.a3``, ``A1.sin.b2``) in the
order of :data:`cloudsig.features.distributions.DESCRIPTORS`, and the 21 ``poly.pij`` coefficients in
MATLAB's poly55 order. Fourier–Polynomial has 203 attributes, Gaussian–Sinusoid–Polynomial 263.
A vector part at another population setting (``fourier_polynomial:rate2_bins32``, a recognizer
candidate; :mod:`cloudsig.features.populations`) names its distribution attributes with that
mark too (``D2.fourier.a3:rate2_bins32``).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from cloudsig.atomic import atomic_write, atomic_write_text
from cloudsig.catalog.descriptors import AT, BEYOND_VECTORS, part_setting, vector_parts
from cloudsig.errors import CloudsigError
from cloudsig.features.extraction import DESCRIPTORS, VECTORS, failed_fits
from cloudsig.features.geometry import SIZE_CLASSES
from cloudsig.features.populations import at_population

ID_COLUMNS = ("object_id", "label", "split")


def attribute_names(features: Mapping[str, Any], vector: str) -> list[str]:
    """Attribute column names of ``vector`` for one object's feature document."""
    names = ["size_class", "symmetry"]
    for descriptor, model in VECTORS[vector].items():
        fit = features["descriptors"][descriptor]["fits"][model]
        names += [f"{descriptor}.{model}.{c}" for c in fit["coefficient_names"]]
    names += [f"poly.{c}" for c in features["poly_surface"]["coefficient_names"]]
    return names


def attribute_values(features: Mapping[str, Any], vector: str) -> list[Any]:
    """Attribute values of ``vector`` in the order of :func:`attribute_names`."""
    values: list[Any] = [features["size_class"], float(features["symmetry"])]
    for descriptor, model in VECTORS[vector].items():
        values += [_number(v) for v in features["descriptors"][descriptor]["fits"][model]["coefficients"]]
    values += [_number(v) for v in features["poly_surface"]["coefficients"]]
    return values


def _number(value: Any) -> float:
    return math.nan if value is None else float(value)


def _beyond_histograms(features: Mapping[str, Any], vector: str) -> list[tuple[str, float]]:
    """The histogram attributes of a vector beyond the text, as (name, value) pairs."""
    if BEYOND_VECTORS[vector].histograms == "descriptors":
        return [(f"{d}.hist.{k}", float(p)) for d in DESCRIPTORS
                for k, p in enumerate(features["descriptors"][d]["histogram"]["probabilities"])]
    section = BEYOND_VECTORS[vector].histograms
    stored = features.get(section)
    if stored is None:
        raise CloudsigError(f"the feature documents hold no {section.replace('_', ' ')}: set {section}.enabled "
                            f"to true to build {vector}")
    if section == "views":
        from cloudsig.features.views import view_names

        return list(zip(view_names(int(stored["params"]["grid"])), map(_number, stored["values"]), strict=True))
    return [(f"esf.{name}.{k}", _number(v)) for name, values in stored["histograms"].items()
            for k, v in enumerate(values)]


def _part_attributes(features: Mapping[str, Any], part: str) -> list[tuple[str, Any]]:
    """(name, value) of one part's attributes: a study vector or one beyond the text, at the
    run's setting or, marked with another (``fourier_polynomial:rate2_bins32``), from the
    descriptors at that setting, the names of the attributes that depend on them marked too."""
    vector, setting = part_setting(part)
    features = at_population(features, setting)
    if vector in VECTORS:
        pairs = list(zip(attribute_names(features, vector), attribute_values(features, vector), strict=True))
    else:
        names = features["poly_surface"]["coefficient_names"]
        pairs = [("size_class", features["size_class"]), ("symmetry", float(features["symmetry"])),
                 *_beyond_histograms(features, vector),
                 *((f"poly.{c}", _number(v)) for c, v in zip(names, features["poly_surface"]["coefficients"],
                                                              strict=True))]
    if setting is None:
        return pairs
    return [(f"{name}{AT}{setting}" if name.partition(".")[0] in DESCRIPTORS else name, value)
            for name, value in pairs]


def _attributes(features: Mapping[str, Any], vector: str) -> list[tuple[str, Any]]:
    """(name, value) of every attribute of a study vector, a vector beyond the text or vectors
    joined by ``+``, each part at its own setting (each name once, the first part's value)."""
    pairs = [pair for part in vector_parts(vector) for pair in _part_attributes(features, part)]
    seen: set[str] = set()
    return [(name, value) for name, value in pairs if not (name in seen or seen.add(name))]


def vector_attributes(features: Mapping[str, Any], vector: str) -> tuple[list[str], list[Any]]:
    """Attribute names and values of any vector (:func:`cloudsig.catalog.descriptors.vector_parts`),
    in one pass; for a study vector exactly :func:`attribute_names` and :func:`attribute_values`."""
    if vector in VECTORS:
        return attribute_names(features, vector), attribute_values(features, vector)
    pairs = _attributes(features, vector)
    return [name for name, _ in pairs], [value for _, value in pairs]


def vector_failures(features: Mapping[str, Any], vector: str) -> list[str]:
    """The failed fits a vector's attributes rest on (its study parts' fits and the Poly(5,5)
    surface): :func:`cloudsig.features.extraction.failed_fits` of each part."""
    bad: list[str] = []
    for part in vector_parts(vector):
        base, setting = part_setting(part)
        part_failures = failed_fits(at_population(features, setting), base) if base in VECTORS else (
            ["poly: failed"] if features["poly_surface"]["status"] == "failed" else [])
        if setting is not None:
            part_failures = [f if f.startswith("poly") else f"{f} ({setting})" for f in part_failures]
        bad += [b for b in part_failures if b not in bad]
    return bad


def build_matrix(
    documents: Sequence[Mapping[str, Any]],
    vector: str,
    on_bad_object: str = "fail",
) -> tuple["pd.DataFrame", list[tuple[str, str]]]:  # noqa: F821
    """One row per object document (each holds ``object_id``, ``label``, ``split``, ``features``).

    An object with a failed fit either stops the build (``on_bad_object="fail"``: a
    :class:`~cloudsig.errors.CloudsigError` naming object and descriptor) or is left out and returned in the excluded list
    (``"skip"``). Never is a NaN written into the matrix.
    """
    import pandas as pd

    if vector not in VECTORS:
        try:
            vector_parts(vector)
        except ValueError:
            raise ValueError(f"unknown feature vector {vector!r}; choose one of {sorted(VECTORS)}") from None
    rows: list[list[Any]] = []
    excluded: list[tuple[str, str]] = []
    columns: list[str] | None = None
    for doc in documents:
        feats = doc["features"]
        bad = vector_failures(feats, vector)
        if bad:
            reason = f"failed fits ({vector}): " + ", ".join(bad)
            if on_bad_object == "fail":
                raise CloudsigError(f"object {doc['object_id']}: {reason}")
            excluded.append((doc["object_id"], reason))
            continue
        names, values = vector_attributes(feats, vector)
        if columns is None:
            columns = names
        elif names != columns:
            raise CloudsigError(f"object {doc['object_id']}: attribute layout differs from the first object")
        rows.append([doc["object_id"], doc["label"], doc.get("split", "all"), *values])
    if columns is None:
        raise CloudsigError(f"no object left to build the {vector} matrix")
    frame = pd.DataFrame(rows, columns=[*ID_COLUMNS, *columns])
    frame["size_class"] = pd.Categorical(frame["size_class"], categories=list(SIZE_CLASSES), ordered=True)
    return frame, excluded


def write_parquet(frame: "pd.DataFrame", path: str | Path, provenance: Mapping[str, Any]) -> None:  # noqa: F821
    """Write the matrix with its provenance (parameters, code version) in the schema metadata.

    Written without pandas' own metadata timestamps so equal inputs give byte-identical files.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(frame, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    meta[b"cloudsig"] = json.dumps(provenance, sort_keys=True, default=str).encode()
    table = table.replace_schema_metadata(meta)
    with atomic_write(path, "wb") as handle:
        pq.write_table(table, handle, compression="zstd")


#: The comment line that carries a row's object id and split, just before the row: Weka and
#: other ARFF readers skip comments, so the file holds only what the learners use.
ROW_COMMENT = "% object {object_id} split {split}"


def write_arff(
    frame: "pd.DataFrame",  # noqa: F821
    path: str | Path,
    relation: str,
    comment: str = "",
    labels: Sequence[str] | None = None,
) -> None:
    """Write the matrix as Weka ARFF, the learners' attributes and the class only.

    ``size_class`` and the class are nominal, every coefficient numeric; Weka's J48,
    RandomForest and MultilayerPerceptron train on the file as it is. Each data row follows a
    comment line ``% object <id> split <split>`` (:data:`ROW_COMMENT`), so the rows can be told
    apart and matched to the Parquet matrix (:func:`read_arff_ids`). ``labels`` are the class
    values to declare (default: those present), so that a train and a test file of one split
    declare the same classes, as Weka requires.
    """
    attributes = [c for c in frame.columns if c not in ID_COLUMNS]
    lines = [f"% {line}" for line in comment.splitlines()]
    lines += [f"@RELATION {_arff_quote(relation)}", ""]
    for column in attributes:
        if column == "size_class":
            lines.append("@ATTRIBUTE size_class {" + ",".join(SIZE_CLASSES) + "}")
        else:
            lines.append(f"@ATTRIBUTE '{column}' NUMERIC")
    classes = sorted(frame["label"].unique()) if labels is None else list(labels)
    lines.append("@ATTRIBUTE class {" + ",".join(_arff_quote(v) for v in classes) + "}")
    lines += ["", "@DATA"]
    split = frame["split"] if "split" in frame.columns else ["all"] * len(frame)
    for record, object_id, row_split in zip(frame[attributes + ["label"]].itertuples(index=False, name=None),
                                            frame["object_id"], split):
        *values, label = record
        fields = [str(v) if c == "size_class" else repr(float(v)) for c, v in zip(attributes, values)]
        lines.append(ROW_COMMENT.format(object_id=object_id, split=row_split))
        lines.append(",".join([*fields, _arff_quote(label)]))
    atomic_write_text(path, "\n".join(lines) + "\n")


def write_split_arffs(
    frame: "pd.DataFrame", train_path: str | Path, test_path: str | Path, relation: str, comment: str = ""  # noqa: F821
) -> None:
    """The train and the test rows of a holdout dataset (column ``split``) as two ARFF files
    that declare the same classes (Weka's ``-t train.arff -T test.arff``)."""
    labels = sorted(frame["label"].unique())
    for split, path in (("train", train_path), ("test", test_path)):
        rows = frame[frame["split"] == split]
        if rows.empty:
            raise CloudsigError(f"{path}: the matrix has no '{split}' rows")
        write_arff(rows, path, f"{relation}-{split}", comment, labels=labels)


def read_arff_ids(path: str | Path) -> list[tuple[str, str]]:
    """``(object_id, split)`` of each data row of an ARFF written by :func:`write_arff`, in order."""
    prefix, _, _ = ROW_COMMENT.partition("{object_id}")
    out = []
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        if line.startswith(prefix):
            object_id, _, split = line[len(prefix):].partition(" split ")
            out.append((object_id, split))
    return out


def _arff_quote(value: str) -> str:
    """An ARFF name or nominal value: bare when it is letters, digits and ``_``, quoted otherwise."""
    text = str(value)
    return text if text.replace("_", "").isalnum() else "'" + text.replace("\\", "\\\\").replace("'", "\\'") + "'"

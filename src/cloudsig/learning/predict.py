"""Recognize new objects with a saved best model: the workflow's own loading → cloud →
features path, with the parameters stored in the model file.

A new file's sampling seed comes from its content (:func:`content_seed`), never from its name:
the same object under another name or in another folder gets the same cloud, the same
features and the same prediction.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

#: What a model's ``pipeline`` metadata must hold for predict to rebuild the workflow's features.
PIPELINE_KEYS = ("cloud", "features", "units")


def content_seed(seed: int, data: bytes) -> int:
    """The object seed of a file with content ``data``, under the global ``seed``.

    :func:`cloudsig.data.generator.object_seed` of ``seed`` and the SHA-256 of the bytes: the
    same construction and range (0 to 2**63 - 1) as the workflow's object seeds, stable across
    platforms and Python runs (no ``hash()``), and independent of the file's name.
    """
    from cloudsig.data.generator import object_seed

    return object_seed(int(seed), "sha256:" + hashlib.sha256(data).hexdigest())


def input_limit(pipeline: Mapping[str, Any]) -> int:
    """The largest input file (bytes) predict reads: the model's stored ``max_bytes`` if its
    pipeline has one, else :func:`cloudsig.data.io.load_geometry`'s default (the workflow's
    limit unless ``dataset.max_file_mb`` was changed)."""
    from cloudsig.data.io.load import DEFAULT_MAX_FILE_BYTES

    limit = pipeline.get("max_bytes")
    return DEFAULT_MAX_FILE_BYTES if limit is None else int(limit)


def read_input(path: str, max_bytes: int) -> bytes:
    """The bytes of one input file, read once and never more than ``max_bytes`` of them.

    Raises
    ------
    BadInputError
        Naming the file: missing, unreadable, or larger than ``max_bytes``.
    """
    from cloudsig.errors import BadInputError

    try:
        with open(path, "rb") as handle:
            data = handle.read(max_bytes + 1)
    except FileNotFoundError:
        raise BadInputError(str(path), "file not found") from None
    except OSError as exc:
        raise BadInputError(str(path), f"cannot read: {exc.strerror}") from None
    if len(data) > max_bytes:
        limit = f"above the limit of {max_bytes} bytes (dataset.max_file_mb)"
        raise BadInputError(str(path), f"file too large: {limit}")
    return data


def file_features(path: str, pipeline: Mapping[str, Any], seed: int) -> dict[str, Any]:
    """Feature document of one mesh or cloud file, made exactly as the workflow makes it.

    Every setting comes from ``pipeline`` (a model's stored ``cloud``, ``units``, ``features``
    and, if stored, ``max_bytes``). One object seed, from ``seed`` and the file's content,
    drives both the surface sampling and the shape-distribution tuples, as the workflow's one
    object seed drives both.
    """
    from cloudsig.data.clouds import make_cloud
    from cloudsig.features.extraction import extract_features

    max_bytes = input_limit(pipeline)
    object_seed = content_seed(seed, read_input(path, max_bytes))
    row = {"path": path, "source": "mesh", "seed": object_seed}
    points = make_cloud(row, pipeline["cloud"], pipeline["units"], max_bytes)
    return extract_features(points, pipeline["features"], object_seed, source=str(path))


def model_pipeline(model_path: str, metadata: Mapping[str, Any]) -> tuple[dict[str, Any], int]:
    """The stored pipeline and seed of a model, checked to be complete (a model without them
    cannot reproduce its features, and falling back to defaults would silently change them).

    Raises
    ------
    CloudsigError
        Naming the model file and the missing entries.
    """
    from cloudsig.errors import CloudsigError

    stored = metadata.get("pipeline")
    pipeline = dict(stored) if isinstance(stored, Mapping) else {}
    lacking = [f"pipeline.{key}" for key in PIPELINE_KEYS if key not in pipeline]
    lacking += [] if "seed" in metadata else ["seed"]
    if lacking:
        raise CloudsigError(
            f"{model_path}: the model's metadata lacks {', '.join(lacking)}; retrain it (make reproduce)"
        )
    return pipeline, int(metadata["seed"])


def predict_files(model_path: str, files: Sequence[str], top: int = 5) -> list[dict[str, Any]]:
    """Predicted class and top-``top`` probabilities per file; a failing file gets its error."""
    import pandas as pd

    from cloudsig.errors import CloudsigError
    from cloudsig.features.matrices import attribute_names, attribute_values
    from cloudsig.learning.models import encode_features
    from cloudsig.learning.persistence import load_model

    estimator, metadata = load_model(model_path)
    pipeline, seed = model_pipeline(model_path, metadata)
    columns = list(metadata["columns"])
    results: list[dict[str, Any]] = []
    for path in files:
        try:
            features = file_features(path, pipeline, seed)
            if attribute_names(features, metadata["vector"]) != columns:
                raise CloudsigError(f"{path}: feature layout differs from the model's")
            frame = pd.DataFrame([attribute_values(features, metadata["vector"])], columns=columns)
            if frame.isna().any(axis=None):
                raise CloudsigError(f"{path}: a curve fit failed, features incomplete")
            proba = estimator.predict_proba(encode_features(frame, columns))[0]
            order = np.argsort(-proba, kind="stable")[:top]
            classes = [str(c) for c in estimator.classes_]
            results.append(
                {
                    "file": str(path),
                    "ok": True,
                    "predicted": classes[order[0]],
                    "top": [{"class": classes[i], "probability": float(proba[i])} for i in order],
                }
            )
        except (CloudsigError, OSError, ValueError) as error:
            message = str(error)
            if not message.startswith(f"{path}: "):  # every error line names its file
                message = f"{path}: {message}"
            results.append({"file": str(path), "ok": False, "error": message})
    return results

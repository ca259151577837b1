"""Recognize new objects with a saved best model: the workflow's own loading → cloud →
features path, with the parameters stored in the model file."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np


def file_features(path: str, pipeline: Mapping[str, Any], seed: int) -> dict[str, Any]:
    """Feature document of one mesh or cloud file, made exactly as the workflow makes it."""
    from cloudsig.data.clouds import make_cloud
    from cloudsig.data.generator import object_seed
    from cloudsig.features.extraction import extract_features

    # The file name seeds the sampling; undecodable bytes of a name are taken as \xNN text.
    object_id = os.fsencode(os.path.basename(os.fsdecode(path))).decode("utf-8", "backslashreplace")
    row = {"path": path, "source": "mesh", "seed": object_seed(seed, object_id)}
    points = make_cloud(row, pipeline["cloud"], pipeline.get("units", "m"))
    return extract_features(points, pipeline["features"], int(row["seed"]), source=str(path))


def predict_files(model_path: str, files: Sequence[str], top: int = 5) -> list[dict[str, Any]]:
    """Predicted class and top-``top`` probabilities per file; a failing file gets its error."""
    import pandas as pd

    from cloudsig.errors import CloudsigError
    from cloudsig.features.matrices import attribute_names, attribute_values
    from cloudsig.learning.models import encode_features
    from cloudsig.learning.persistence import load_model

    estimator, metadata = load_model(model_path)
    columns = list(metadata["columns"])
    results: list[dict[str, Any]] = []
    for path in files:
        try:
            features = file_features(path, metadata["pipeline"], int(metadata["seed"]))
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

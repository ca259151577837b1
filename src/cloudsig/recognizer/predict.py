"""Recognize new objects with a saved best model: the workflow's own loading → cloud →
features path, with the parameters stored in the model file.

A new file's sampling seed comes from its content (:func:`content_seed`), never from its name:
the same object under another name or in another folder gets the same cloud, the same
features and the same prediction.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterator, Mapping, Sequence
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
    """The bytes of one input file, read once, never more than ``max_bytes`` of them and never
    waiting on a FIFO or a device (:func:`cloudsig.data.io.common.read_input_bytes`).

    Raises
    ------
    BadInputError
        Naming the file: missing, unreadable, not a regular file, or larger than ``max_bytes``.
    """
    from cloudsig.data.io.common import read_input_bytes

    return read_input_bytes(path, max_bytes)


def file_features(path: str, pipeline: Mapping[str, Any], seed: int,
                  populations: Sequence[str] = ()) -> dict[str, Any]:
    """Feature document of one mesh or cloud file, made exactly as the workflow makes it.

    Every setting comes from ``pipeline`` (a model's stored ``cloud``, ``units``, ``features``
    and, if stored, ``max_bytes``). One object seed, from ``seed`` and the file's content,
    drives both the surface sampling and the shape-distribution tuples, as the workflow's one
    object seed drives both. The ten descriptors are also computed at each population setting
    of ``populations`` (the settings a model's vector is marked with), as the workflow's
    recognizer_population rule computes them (:mod:`cloudsig.features.populations`).
    """
    from cloudsig.catalog.descriptors import parse_setting
    from cloudsig.data.clouds import make_cloud
    from cloudsig.features.extraction import extract_features
    from cloudsig.features.populations import descriptors_at_population, with_population

    max_bytes = input_limit(pipeline)
    object_seed = content_seed(seed, read_input(path, max_bytes))
    row = {"path": path, "source": "mesh", "seed": object_seed}
    points = make_cloud(row, pipeline["cloud"], pipeline["units"], max_bytes)
    document = {"features": extract_features(points, pipeline["features"], object_seed, source=str(path))}
    for setting in populations:
        rate, bins = parse_setting(setting)
        descriptors, _ = descriptors_at_population(points, pipeline["features"], rate, [bins], object_seed)[bins]
        document = with_population(document, setting, descriptors)
    return document["features"]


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


def expand_inputs(paths: Sequence[str], recursive: bool = False) -> list[str]:
    """The files to recognize: each file as given, each folder's mesh and cloud files (by
    extension, :data:`cloudsig.data.io.DEFAULT_EXTENSIONS`) in name order, and with
    ``recursive`` those of its sub-folders too. A path that does not exist is kept, so that its
    prediction reports it.

    Raises
    ------
    CloudsigError
        A folder that holds no input file.
    """
    from pathlib import Path

    from cloudsig.data.io import DEFAULT_EXTENSIONS
    from cloudsig.errors import CloudsigError

    files: list[str] = []
    for path in paths:
        folder = Path(path)
        if not folder.is_dir():
            files.append(str(path))
            continue
        candidates = folder.rglob("*") if recursive else folder.iterdir()
        # every name with an input extension that is not a folder: a FIFO or a device is then
        # refused by name when it is read, not skipped in silence
        found = sorted(str(f) for f in candidates if not f.is_dir() and f.suffix.lower() in DEFAULT_EXTENSIONS)
        if not found:
            where = "or its sub-folders " if recursive else ""
            raise CloudsigError(f"{path}: no mesh or cloud file ({' '.join(DEFAULT_EXTENSIONS)}) in this folder {where}")
        files += found
    return files


#: What :meth:`Recognizer.predict` answers for an object it is not sure enough of.
UNKNOWN = "unknown"


class Recognizer:
    """A loaded model file and its stored pipeline: recognizes one file at a time.

    ``Recognizer(path).predict(file)`` gives the predicted class and the top probabilities of
    one mesh or cloud file, or its error line; the file's features are made with the model's
    own stored settings (:func:`file_features`). Any model the workflow saves loads here: a
    study vector's best model (``results/models/``) or the recognizer chosen by nested
    cross-validation (``results/recognizer/recognizer.skops``).

    A model with a stored ``confidence`` (:mod:`cloudsig.recognizer.confidence`, fitted on its
    training rows' out-of-fold predictions) gives calibrated probabilities, and answers
    :data:`UNKNOWN` when the top one is below its threshold. ``reject`` (default: the model's
    setting) switches that answer on or off; ``threshold`` replaces the stored operating point.
    """

    def __init__(self, model_path: str, reject: bool | None = None, threshold: float | None = None) -> None:
        from cloudsig.recognizer.confidence import Calibration
        from cloudsig.recognizer.persistence import load_model

        self.estimator, self.metadata = load_model(model_path)
        self.pipeline, self.seed = model_pipeline(model_path, self.metadata)
        self.columns = list(self.metadata["columns"])
        self.classes = [str(c) for c in self.estimator.classes_]
        confidence = self.metadata.get("confidence") or {}
        self.calibration = Calibration.from_dict(confidence["calibration"]) if confidence else None
        stored = confidence.get("threshold")
        self.threshold = float(threshold) if threshold is not None else (None if stored is None else float(stored))
        self.reject = bool(confidence.get("reject", True) if reject is None else reject) and self.threshold is not None

    def predict(self, path: str, top: int = 5) -> dict[str, Any]:
        """The predicted class (or :data:`UNKNOWN`) and the top-``top`` probabilities of one
        file, or its error line."""
        from cloudsig.errors import CloudsigError

        try:
            proba = self._probabilities(path)
        except (CloudsigError, OSError, ValueError) as error:
            message = str(error)
            if not message.startswith(f"{path}: "):  # every error line names its file
                message = f"{path}: {message}"
            return {"file": str(path), "ok": False, "error": message}
        if self.calibration is not None:
            proba = self.calibration.apply(proba)[0]
        order = np.argsort(-proba, kind="stable")[:top]
        best = self.classes[order[0]]
        result = {
            "file": str(path),
            "ok": True,
            "predicted": UNKNOWN if self.reject and proba[order[0]] < self.threshold else best,
            "top": [{"class": self.classes[i], "probability": float(proba[i])} for i in order],
            "calibrated": self.calibration is not None,
        }
        if self.threshold is not None:
            result["threshold"] = self.threshold
        return result

    def _probabilities(self, path: str) -> Any:
        import pandas as pd

        from cloudsig.errors import CloudsigError
        from cloudsig.features.matrices import vector_attributes
        from cloudsig.learning.models import encode_features

        from cloudsig.catalog.descriptors import vector_settings

        vector = self.metadata["vector"]
        features = file_features(path, self.pipeline, self.seed, vector_settings(vector))
        names, values = vector_attributes(features, vector)
        if names != self.columns:
            raise CloudsigError(f"{path}: feature layout differs from the model's")
        frame = pd.DataFrame([values], columns=self.columns)
        if frame.isna().any(axis=None):
            raise CloudsigError(f"{path}: a curve fit failed, features incomplete")
        return self.estimator.predict_proba(encode_features(frame, self.columns))[0]


_WORKER: Recognizer | None = None


def _start_worker(model_path: str, reject: bool | None, threshold: float | None) -> None:
    global _WORKER
    _WORKER = Recognizer(model_path, reject, threshold)


def _predict_in_worker(path: str, top: int) -> dict[str, Any]:
    assert _WORKER is not None
    return _WORKER.predict(path, top)


def iter_predictions(model_path: str, files: Sequence[str], top: int = 5, jobs: int = 1,
                     reject: bool | None = None, threshold: float | None = None) -> Iterator[dict[str, Any]]:
    """Predictions of ``files`` in their order, each yielded as soon as it (and every file
    before it) is done; with ``jobs > 1`` the files are recognized by that many worker
    processes, each loading the model once. The results do not depend on ``jobs``.
    ``reject`` and ``threshold``: the "unknown" answer, as :class:`Recognizer` takes them.

    Raises
    ------
    CloudsigError
        The model file cannot be loaded (before any file is read).
    """
    if top < 1:
        raise ValueError(f"top must be at least 1, got {top}")
    recognizer = Recognizer(model_path, reject, threshold)  # fails early and clearly on a bad model file
    if jobs <= 1 or len(files) <= 1:
        for path in files:
            yield recognizer.predict(path, top)
        return
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=min(jobs, len(files)), initializer=_start_worker,
                             initargs=(model_path, reject, threshold)) as pool:
        yield from pool.map(_predict_in_worker, files, [top] * len(files))


def predict_files(model_path: str, files: Sequence[str], top: int = 5, jobs: int = 1,
                  reject: bool | None = None, threshold: float | None = None) -> list[dict[str, Any]]:
    """Predicted class and top-``top`` probabilities per file; a failing file gets its error."""
    return list(iter_predictions(model_path, files, top, jobs, reject, threshold))


def feature_pipeline(config_path: str | None, model_path: str | None, units: str | None) -> tuple[dict, int]:
    """The pipeline and seed ``cloudsig features`` uses: a model file's stored settings
    (``--model``), a configuration file (``--config``), or the packaged defaults (the workflow's
    ``config.yaml`` defaults), so that the command works from any directory."""
    from cloudsig.data.dataset import max_file_bytes
    from cloudsig.features.extraction import feature_params

    if model_path is not None:
        from cloudsig.recognizer.persistence import read_metadata
        from cloudsig.recognizer.predict import model_pipeline

        pipeline, seed = model_pipeline(model_path, read_metadata(model_path))
    else:
        from cloudsig.config import packaged_defaults, read_config

        config = read_config(config_path) if config_path is not None else packaged_defaults()
        pipeline = {"features": feature_params(config), "cloud": config["cloud"],
                    "units": config["dataset"]["units"],
                    "max_bytes": max_file_bytes(config["dataset"])}
        seed = int(config["seed"])
    if units is not None:
        pipeline = {**pipeline, "units": units}
    return pipeline, seed

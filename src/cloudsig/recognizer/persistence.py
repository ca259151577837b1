"""Saving and loading trained models safely (skops, never pickle).

A cloudsig model file is a skops archive (``skops.io.dump``; a zip of ``schema.json`` and
arrays, loadable without executing code) with one extra entry, ``cloudsig-metadata.json``:
the caller's metadata (vector, columns, classes, feature parameters, code version, ...), the
library versions that wrote it, and a SHA-256 over the metadata and every entry of the skops
payload. Loading checks that checksum, then refuses any type outside :data:`ALLOWED_TYPES`
(skops reports the types a file would construct before constructing them), so a modified or
foreign file fails with a clear :class:`~cloudsig.errors.CloudsigError` instead of running.

A model from another version is refused, never silently mis-applied (:func:`check_versions`):
loading needs the cloudsig release (major.minor) that wrote it, whose feature pipeline the
model's columns describe, and the scikit-learn release (major.minor) whose estimators it holds.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from cloudsig.atomic import atomic_write
from cloudsig.errors import CloudsigError

__all__ = ["ALLOWED_TYPES", "METADATA_ENTRY", "MOVED_TYPES", "check_versions", "load_model", "read_metadata", "save_model"]

#: Name of the metadata entry inside the skops zip.
METADATA_ENTRY = "cloudsig-metadata.json"
_FORMAT = "cloudsig-model"
_FORMAT_VERSION = 1

#: Types a cloudsig model file may contain beyond skops' default trusted set (which covers
#: scikit-learn's estimators): exactly those the twelve models of Section 5.2,
#: ``gradient_boosting`` and the recognizer's soft vote are made of (checked by the tests for
#: every model). Anything else is refused.
ALLOWED_TYPES: frozenset[str] = frozenset(
    {
        "cloudsig.learning.estimators.boosting.AdaBoostM1",
        "cloudsig.learning.estimators.j48.J48Tree",
        "cloudsig.learning.estimators.mlp.SigmoidMLP",
        "cloudsig.learning.estimators.random_forest.WekaRandomForest",
        "cloudsig.learning.estimators.random_tree.RandomTree",
        "cloudsig.learning.estimators.soft_vote.SoftVote",
        "cloudsig.learning.estimators.weka_folds.WekaStratifiedKFold",
        "cloudsig.learning.models.QuietMLPClassifier",
        "numpy.dtype",
        "sklearn.ensemble._hist_gradient_boosting.predictor.TreePredictor",
        "sklearn.neural_network._stochastic_optimizers.SGDOptimizer",
        "sklearn.tree._tree.Tree",
        "sklearn.utils._bunch.Bunch",
    }
)

#: Where a class that a model file names lived before it moved: a file written by an older
#: layout names the old module, and loading reads it as the new one. The old paths are never
#: imported, so the moves left no modules behind to keep them importable.
MOVED_TYPES: dict[str, str] = {
    "cloudsig.learning.boosting.AdaBoostM1": "cloudsig.learning.estimators.boosting.AdaBoostM1",
    "cloudsig.learning.folds.WekaStratifiedKFold": "cloudsig.learning.estimators.weka_folds.WekaStratifiedKFold",
    "cloudsig.learning.j48.J48Tree": "cloudsig.learning.estimators.j48.J48Tree",
    "cloudsig.learning.mlp.SigmoidMLP": "cloudsig.learning.estimators.mlp.SigmoidMLP",
    "cloudsig.learning.models.J48Tree": "cloudsig.learning.estimators.j48.J48Tree",
    "cloudsig.learning.models.WekaStratifiedKFold": "cloudsig.learning.estimators.weka_folds.WekaStratifiedKFold",
    "cloudsig.learning.random_tree.RandomTree": "cloudsig.learning.estimators.random_tree.RandomTree",
    "cloudsig.learning.random_tree.WekaRandomForest": "cloudsig.learning.estimators.random_forest.WekaRandomForest",
}


def _canonical(obj: Any) -> bytes:
    try:
        return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=True).encode()
    except (TypeError, ValueError) as exc:
        raise CloudsigError(f"model metadata is not JSON serializable: {exc}") from exc


def _payload_digest(archive: zipfile.ZipFile) -> str:
    h = hashlib.sha256()
    for name in sorted(n for n in archive.namelist() if n != METADATA_ENTRY):
        data = archive.read(name)
        h.update(name.encode())
        h.update(len(data).to_bytes(8, "little"))
        h.update(data)
    return h.hexdigest()


def _checksum(metadata: Mapping[str, Any], saved_with: Mapping[str, Any], payload: str) -> str:
    return hashlib.sha256(
        _canonical({"metadata": metadata, "saved_with": saved_with, "payload_sha256": payload})
    ).hexdigest()


def _versions() -> dict[str, str]:
    import numpy
    import sklearn
    import skops

    try:
        from cloudsig import __version__ as cloudsig_version
    except ImportError:  # pragma: no cover
        cloudsig_version = "unknown"
    return {
        "cloudsig": str(cloudsig_version),
        "scikit-learn": sklearn.__version__,
        "skops": skops.__version__,
        "numpy": numpy.__version__,
    }


def save_model(path: str | os.PathLike[str], estimator: Any, metadata: Mapping[str, Any]) -> None:
    """Write a fitted estimator and its metadata to ``path`` (atomic; skops format).

    Parameters
    ----------
    path : path
        Output file (conventionally ``*.skops``).
    estimator : fitted estimator
        Any of the models of :func:`cloudsig.learning.models.build_model`.
    metadata : mapping
        JSON-serializable: what a later prediction needs (vector, columns, classes, feature
        parameters, seed, code version).
    """
    import skops.io as sio

    meta = json.loads(_canonical(dict(metadata)))
    raw = sio.dumps(estimator)
    with zipfile.ZipFile(io.BytesIO(raw)) as src:
        payload = _payload_digest(src)
        entries = [(info, src.read(info.filename)) for info in src.infolist()]
    saved_with = _versions()
    envelope = {
        "format": _FORMAT,
        "format_version": _FORMAT_VERSION,
        "metadata": meta,
        "saved_with": saved_with,
        "payload_sha256": payload,
        "sha256": _checksum(meta, saved_with, payload),
    }
    with atomic_write(path, "wb") as handle:
        with zipfile.ZipFile(handle, "w", compression=zipfile.ZIP_DEFLATED) as out:
            for info, data in entries:
                out.writestr(info, data)
            out.writestr(METADATA_ENTRY, json.dumps(envelope, indent=1, sort_keys=True))


def _open_envelope(path: str | os.PathLike[str]) -> dict[str, Any]:
    p = Path(path)
    if not p.is_file():
        raise CloudsigError(f"{p}: no such model file")
    if not zipfile.is_zipfile(p):
        raise CloudsigError(
            f"{p}: not a cloudsig model file (not a skops zip archive; pickles are never loaded)"
        )
    try:
        with zipfile.ZipFile(p) as archive:
            names = set(archive.namelist())
            if METADATA_ENTRY not in names or "schema.json" not in names:
                raise CloudsigError(f"{p}: not a cloudsig model file (no cloudsig metadata)")
            envelope = json.loads(archive.read(METADATA_ENTRY))
            payload = _payload_digest(archive)
    except (zipfile.BadZipFile, json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise CloudsigError(f"{p}: not a cloudsig model file ({exc})") from exc
    if not isinstance(envelope, dict) or envelope.get("format") != _FORMAT:
        raise CloudsigError(f"{p}: not a cloudsig model file (unknown format)")
    if envelope.get("format_version") != _FORMAT_VERSION:
        raise CloudsigError(
            f"{p}: model file format version {envelope.get('format_version')} is not "
            f"supported (this cloudsig reads version {_FORMAT_VERSION})"
        )
    expected = _checksum(envelope.get("metadata"), envelope.get("saved_with"), payload)
    if envelope.get("payload_sha256") != payload or envelope.get("sha256") != expected:
        raise CloudsigError(
            f"{p}: checksum mismatch - the model or its metadata was modified after saving"
        )
    return envelope


def _release(version: str) -> tuple[str, ...]:
    return tuple(str(version).split(".")[:2])


def check_versions(path: str | os.PathLike[str], saved_with: Mapping[str, Any]) -> None:
    """Refuse a model written by another cloudsig or scikit-learn release (major.minor).

    A cloudsig release fixes the feature pipeline that the model's columns come from, and a
    scikit-learn release the estimators' internals; patch releases change neither. The message
    names both versions, so the user can retrain (``make reproduce``) or install the other one.
    """
    installed = _versions()
    for package in ("cloudsig", "scikit-learn"):
        wrote = str(saved_with.get(package, "unknown"))
        if _release(wrote) != _release(installed[package]):
            raise CloudsigError(
                f"{path}: model written with {package} {wrote}, this is {package} "
                f"{installed[package]}: retrain it with this version (make reproduce) or install "
                f"{package} {'.'.join(_release(wrote))}"
            )


def read_metadata(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The checked metadata of a model file, without loading the estimator."""
    return dict(_open_envelope(path)["metadata"])


def load_model(path: str | os.PathLike[str]) -> tuple[Any, dict[str, Any]]:
    """Load a model file written by :func:`save_model`; return ``(estimator, metadata)``.

    Raises
    ------
    CloudsigError
        The file is not a cloudsig model file (e.g. a pickle), its checksum does not match
        (metadata or model modified), it was written by another release
        (:func:`check_versions`), or it would construct a type outside :data:`ALLOWED_TYPES`.
    """
    import skops.io as sio

    envelope = _open_envelope(path)
    check_versions(path, envelope.get("saved_with") or {})
    data = _with_moved_types(Path(path).read_bytes())
    try:
        untrusted = sio.get_untrusted_types(data=data)
    except Exception as exc:  # skops raises various errors on malformed schemas
        raise CloudsigError(f"{path}: not a readable skops model ({exc})") from exc
    refused = sorted(set(untrusted) - ALLOWED_TYPES)
    if refused:
        raise CloudsigError(
            f"{path}: refusing to load types outside cloudsig's allow-list: {refused}"
        )
    try:
        estimator = sio.loads(data, trusted=list(untrusted))
    except Exception as exc:
        raise CloudsigError(f"{path}: could not load the model ({exc})") from exc
    return estimator, dict(envelope["metadata"])


def _moved(node: Any) -> Any:
    """A skops schema node with every class of :data:`MOVED_TYPES` named by its new module."""
    if isinstance(node, list):
        return [_moved(item) for item in node]
    if not isinstance(node, dict):
        return node
    node = {key: _moved(value) for key, value in node.items()}
    name = f"{node.get('__module__')}.{node.get('__class__')}"
    if name in MOVED_TYPES:
        node["__module__"], _, node["__class__"] = MOVED_TYPES[name].rpartition(".")
    return node


def _with_moved_types(data: bytes) -> bytes:
    """The skops archive with its schema's moved class paths renamed (the payload was checked
    against its checksum before; this rewrites a copy in memory, never the file)."""
    with zipfile.ZipFile(io.BytesIO(data)) as archive:
        schema = json.loads(archive.read("schema.json"))
        renamed = _moved(schema)
        if renamed == schema:
            return data
        out = io.BytesIO()
        with zipfile.ZipFile(out, "w", compression=zipfile.ZIP_DEFLATED) as copy:
            for info in archive.infolist():
                data_of_entry = json.dumps(renamed) if info.filename == "schema.json" else archive.read(info)
                copy.writestr(info, data_of_entry)
    return out.getvalue()

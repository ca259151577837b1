"""The small public API: recognize files, extract their features, read a model's card.

    from cloudsig import Recognizer, extract_features, model_card

:class:`Recognizer` (:class:`cloudsig.recognizer.predict.Recognizer`) loads a saved model once and
recognizes mesh or cloud files with the model's own stored pipeline. :func:`extract_features`
makes one file's feature document exactly as the workflow does, with a model's settings or the
workflow's defaults. :func:`model_card` reads what a model file says about itself without
loading its estimator. The deep modules stay where they are for everything else.
"""

from __future__ import annotations

from typing import Any

__all__ = ["extract_features", "model_card"]


def extract_features(path: str, model: str | None = None, config: str | None = None) -> dict[str, Any]:
    """The feature document of one mesh or cloud file (the ``features`` of the workflow's
    per-object JSON): bounding box, size class, symmetry, the ten shape distributions with their
    fits, the Poly(5,5) surface, and the shape functions where the settings turn them on.

    The settings are a model file's stored pipeline (``model``, so the features match what that
    model was trained on), a configuration file (``config``), or the workflow's defaults. The
    sampling seed comes from the file's content, so the same file gives the same features under
    any name.

    Raises
    ------
    CloudsigError
        Naming the file: missing, unreadable, not a mesh or cloud, too large; or both ``model``
        and ``config`` given.
    """
    from cloudsig.recognizer.predict import feature_pipeline
    from cloudsig.errors import CloudsigError
    from cloudsig.recognizer.predict import file_features

    if model is not None and config is not None:
        raise CloudsigError("give model or config, not both")
    pipeline, seed = feature_pipeline(config, model, None)
    return file_features(path, pipeline, seed)


def model_card(path: str) -> dict[str, Any]:
    """The card of a saved model (:func:`cloudsig.recognizer.card.model_card`): its model, vector,
    classes and training objects, its accuracy with standard error and 95 % interval and how it
    was measured, and for a recognizer chosen by nested cross-validation the choice and the
    runner-up. Reads the file's checked metadata only."""
    from cloudsig.recognizer.card import model_card as card_of
    from cloudsig.recognizer.persistence import read_metadata

    return card_of(read_metadata(path))

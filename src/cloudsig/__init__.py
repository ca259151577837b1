"""cloudsig: recognize objects from their 3-D point clouds with shape-distribution signatures.

The package implements the three phases of the dissertation the project reproduces
(data collection, Chapter 3; feature extraction, Chapter 4 and Appendix A; learning and
feature impact, Chapter 5) as pure, typed functions. The Snakemake workflow in the
repository root only wires them together.

The public API is three names, loaded on first use (PEP 562) so that ``import cloudsig`` stays
light (no numpy, scipy or scikit-learn until one is used)::

    from cloudsig import Recognizer, extract_features, model_card
"""

from importlib import import_module
from typing import Any

__version__ = "0.1.0"

#: Where each public name lives.
_EXPORTS: dict[str, str] = {
    "Recognizer": "cloudsig.recognizer.predict",
    "extract_features": "cloudsig.api",
    "model_card": "cloudsig.api",
}

__all__ = ["Recognizer", "extract_features", "model_card"]


def __getattr__(name: str) -> Any:
    if name not in _EXPORTS:
        raise AttributeError(f"module 'cloudsig' has no attribute {name!r}")
    value = getattr(import_module(_EXPORTS[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(list(globals()) + list(_EXPORTS))

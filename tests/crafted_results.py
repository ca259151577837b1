"""Helpers for tests that craft a run's result files by hand (the reproduction summary's tests)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from cloudsig.features.distributions import DESCRIPTORS

FP, GSP = "fourier_polynomial", "gaussian_sinusoid_polynomial"


def write_shape_matrix(results: Path, vector: str) -> None:
    """A one-row matrix with the columns of ``vector`` (18 coefficients a descriptor for FP, 24
    for GSP, 21 polynomial ones, size class and symmetry) at ``results/matrices/<vector>.parquet``:
    what the summary's vector-length claims read."""
    n = 18 if vector == FP else 24
    cols = {"object_id": ["a"], "label": ["x"], "split": ["all"], "size_class": ["small"], "symmetry": [1.0]}
    cols |= {f"{d}.m.c{k}": [0.0] for d in DESCRIPTORS for k in range(n)} | {f"poly.p{k}": [0.0] for k in range(21)}
    (results / "matrices").mkdir(exist_ok=True)
    pd.DataFrame(cols).to_parquet(results / f"matrices/{vector}.parquet")

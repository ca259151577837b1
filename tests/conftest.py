"""Shared fixtures: the repository root, the default feature parameters, small clouds."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def default_config() -> dict:
    return yaml.safe_load((ROOT / "config.yaml").read_text(encoding="utf-8"))


@pytest.fixture()
def feature_params(default_config) -> dict:
    """Feature parameters of config.yaml with fewer bins (fast, same code paths)."""
    from cloudsig.features.extraction import feature_params as sections

    params = sections(default_config)
    for entry in params["descriptors"].values():
        entry["bins"] = 32
    return params


@pytest.fixture(scope="session")
def chair_points() -> np.ndarray:
    from cloudsig.data.generator import generate_object
    from cloudsig.data.sampling import sample_surface

    return sample_surface(generate_object("chair", 7), 2000, np.random.default_rng(7))


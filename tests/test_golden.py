"""The golden feature digests: the stored features of five embedded objects, made once on one
machine (tools/make-golden-digests.py) and checked here on every machine CI runs on.

A failure names the object and the parts that differ (the cloud, a descriptor's histogram or
one fit): either a change altered the features (re-make the file and say so in the commit) or
this machine computes other stored values than the one that made the file, which is what the
stored precision is there to prevent (docs/deviations.md, "Stored precision").
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import pytest
import yaml

from cloudsig.data.dataset import synthetic_object_cloud
from cloudsig.features.extraction import extract_features, feature_digests, feature_params

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = json.loads((ROOT / "tests" / "golden" / "feature_digests.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def config() -> dict:
    return yaml.safe_load((ROOT / "config.yaml").read_text(encoding="utf-8"))


def test_the_golden_file_was_made_with_the_default_feature_settings(config):
    """The digests hold only for the settings they were made with: a changed default must
    re-make them (tools/make-golden-digests.py)."""
    for key, value in GOLDEN["config"].items():
        assert config[key] == value, f"config.yaml's {key} differs from the golden file's: re-make it"


@pytest.mark.parametrize("object_id", sorted(GOLDEN["objects"]))
def test_stored_features_match_the_golden_digests(config, object_id):
    with tempfile.TemporaryDirectory() as tmp:
        points, row = synthetic_object_cloud(object_id, config["dataset"], config["seed"], config["cloud"], tmp)
        features = extract_features(points, feature_params(config), row["seed"], source=row["source"])
    mine, golden = feature_digests(features), GOLDEN["objects"][object_id]
    assert set(mine) == set(golden)
    differing = sorted(key for key in golden if mine[key] != golden[key])
    assert not differing, f"{object_id}: stored features differ from the golden file in {differing}"


def test_a_changed_value_changes_its_part_only(config):
    """The digest of a part moves when one stored value moves, and no other part's does."""
    with tempfile.TemporaryDirectory() as tmp:
        points, row = synthetic_object_cloud("boot_003", config["dataset"], config["seed"], config["cloud"], tmp)
        features = extract_features(points, feature_params(config), row["seed"], source=row["source"])
    before = feature_digests(features)
    fit = features["descriptors"]["D2"]["fits"]["gauss"]
    fit["coefficients"] = [fit["coefficients"][0] * (1 + 1e-5), *fit["coefficients"][1:]]
    after = feature_digests(features)
    assert {key for key in before if before[key] != after[key]} == {"D2.gauss"}

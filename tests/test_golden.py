"""The golden feature digests: the stored features of every 15th embedded object (20 of 300,
scans among them), made once on one machine (tools/make-golden-digests.py) and checked here on
the machine CI runs on, and under two other machines' kernels emulated on it
(:mod:`cloudsig.determinism`).

The objects are chosen by their position in the sorted ids, not by how stable they are, so the
check fails wherever a kernel still changes a stored value: before the fitting engine and the
edge-robust histograms, the code of that time differed from its own native digests on several
of these objects under the same emulated settings (docs/performance.md, "One fitting engine").

A failure names the object and the parts that differ (the cloud, a descriptor's histogram or
one fit): either a change altered the features (re-make the file and say so in the commit) or
this machine computes other stored values than the one that made the file (docs/deviations.md,
"The same numbers on every machine").
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from cloudsig import determinism
from cloudsig.features.extraction import feature_digests

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = json.loads((ROOT / "tests" / "golden" / "feature_digests.json").read_text(encoding="utf-8"))
#: Two emulated machines that this x86-64 processor can always run: an older OpenBLAS kernel
#: and numpy without its AVX2 code paths.
EMULATED = ("openblas-sandybridge", "numpy-x86-64-v2")


@pytest.fixture(scope="module")
def config() -> dict:
    return yaml.safe_load((ROOT / "config.yaml").read_text(encoding="utf-8"))


def test_the_golden_file_was_made_with_the_default_feature_settings(config):
    """The digests hold only for the settings they were made with: a changed default must
    re-make them (tools/make-golden-digests.py)."""
    for key, value in GOLDEN["config"].items():
        assert config[key] == value, f"config.yaml's {key} differs from the golden file's: re-make it"


def test_the_golden_objects_are_every_kth_object_scans_included(config):
    ids = determinism.embedded_object_ids(config)
    assert sorted(GOLDEN["objects"]) == determinism.every_kth_object(ids, GOLDEN["every"])
    assert len(GOLDEN["objects"]) >= 20
    from cloudsig.data.generator import dataset_plan

    plan = {s.object_id: s.source for s in dataset_plan(config["seed"], scan_fraction=config["dataset"]["scan_fraction"])}
    assert sum(plan[o] == "scan" for o in GOLDEN["objects"]) >= 3


@pytest.fixture(scope="module")
def native(config) -> dict:
    return determinism.object_digests(config, sorted(GOLDEN["objects"]))


def _differing(mine: dict, golden: dict) -> dict:
    return determinism.compare(golden, mine)


def test_stored_features_match_the_golden_digests(native):
    assert not _differing(native, GOLDEN["objects"]), "stored features differ from the golden file"


@pytest.mark.parametrize("setting", EMULATED)
def test_stored_features_match_the_golden_digests_under_other_kernels(config, setting):
    emulated = determinism.digests_under(setting, config, sorted(GOLDEN["objects"]))
    assert not _differing(emulated, GOLDEN["objects"]), f"under {setting}, stored features differ"


def test_a_changed_value_changes_its_part_only(config):
    """The digest of a part moves when one stored value moves, and no other part's does."""
    import tempfile

    from cloudsig.data.dataset import synthetic_object_cloud
    from cloudsig.features.extraction import extract_features, feature_params

    with tempfile.TemporaryDirectory() as tmp:
        points, row = synthetic_object_cloud("boot_003", config["dataset"], config["seed"], config["cloud"], tmp)
        features = extract_features(points, feature_params(config), row["seed"], source=row["source"])
    before = feature_digests(features)
    fit = features["descriptors"]["D2"]["fits"]["gauss"]
    fit["coefficients"] = [fit["coefficients"][0] * (1 + 1e-5), *fit["coefficients"][1:]]
    after = feature_digests(features)
    assert {key for key in before if before[key] != after[key]} == {"D2.gauss"}


def test_the_comparison_names_the_differing_part():
    golden = {"a_001": {"cloud": "x", "D1.gauss": "y"}}
    assert determinism.compare(golden, {"a_001": {"cloud": "x", "D1.gauss": "z"}}) == {"a_001": ["D1.gauss"]}
    assert determinism.compare(golden, {}) == {"a_001": ["D1.gauss", "cloud"]}

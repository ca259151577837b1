"""Bad configurations fail before any job runs, naming the key and what is allowed."""

from __future__ import annotations

import copy
import subprocess
import sys

import pytest

from cloudsig.config import check_config, validate_schema
from cloudsig.errors import ConfigError

SCHEMA = "workflow/schemas/config.schema.yaml"


@pytest.fixture()
def config(default_config):
    return copy.deepcopy(default_config)


def test_default_config_is_valid(repo_root, config):
    validate_schema(config, repo_root / SCHEMA)
    check_config(config)


@pytest.mark.parametrize(
    ("edit", "key", "says"),
    [
        (lambda c: c["dataset"].update(bogus=1), "dataset.bogus", "allowed keys here"),
        (lambda c: c.update(extra_section={}), "extra_section", "allowed keys here"),
        (lambda c: c["cloud"].update(n_points="many"), "cloud.n_points", "not of type 'integer'"),
        (lambda c: c["cloud"].update(n_points=3), "cloud.n_points", "less than the minimum"),
        (lambda c: c["normalization"].update(align="rotate"), "normalization.align", "allowed values: ['none', 'pca']"),
        (lambda c: c["dataset"].update(units="inch"), "dataset.units", "allowed values: ['m', 'cm', 'mm']"),
        (lambda c: c["descriptors"]["A2"].update(bins=2), "descriptors.A2.bins", "minimum"),
        (lambda c: c["learning"].update(models=["svm"]), "learning.models.0", "allowed values"),
        (lambda c: c["evaluation"].update(protocol="loo"), "evaluation.protocol", "allowed values"),
        (lambda c: c["recognizer"].update(choice="best"), "recognizer.choice", "allowed values"),
        (lambda c: c["recognizer"]["halving"].update(factor=1), "recognizer.halving.factor", "minimum"),
        (lambda c: c["shape_functions"].update(grid=2), "shape_functions.grid", "minimum"),
        (lambda c: c["recognizer"].update(populations=[{"sampling_rate": 2.0, "bins": 1}]),
         "recognizer.populations.0.bins", "minimum"),
        (lambda c: c["recognizer"].update(populations=[{"sampling_rate": 0, "bins": 32}]),
         "recognizer.populations.0.sampling_rate", "less than or equal to the minimum"),
        (lambda c: c["recognizer"].update(vectors=["fourier_polynomial:rate2"]), "recognizer.vectors.0", "does not match"),
    ],
)
def test_schema_errors_name_the_key(repo_root, config, edit, key, says):
    edit(config)
    with pytest.raises(ConfigError) as error:
        validate_schema(config, repo_root / SCHEMA)
    assert error.value.key == key
    assert says in str(error.value)


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        (lambda c: c["dataset"].update(kind="folder", root="/no/such/folder"), "dataset.root"),
        (lambda c: c["dataset"].update(kind="folder", root=None), "dataset.root"),
        (lambda c: c["dataset"].update(classes=["unicorn"]), "dataset.classes"),
        (lambda c: c["size_classes"].update(thresholds_cm3=[1000, 200, 3000, 4000]), "size_classes.thresholds_cm3"),
        (lambda c: c["evaluation"].update(protocol="holdout"), "evaluation.protocol"),
        (lambda c: c["recognizer"].update(choice="auto", vectors=["fourier_polynomial+voxels"]), "recognizer.vectors[0]"),
        (lambda c: c["recognizer"].update(choice="auto", vectors=["ensemble_polynomial"]), "recognizer.vectors[0]"),
        (lambda c: c["recognizer"].update(choice="auto", vectors=["fourier_polynomial", "view_polynomial"]),
         "recognizer.vectors[1]"),
        (lambda c: c["recognizer"].update(choice="auto", models={"svm": {"model": "svm"}}), "recognizer.models.svm.model"),
        (lambda c: c["recognizer"].update(choice="auto", vectors=["fourier_polynomial", "view_polynomial:rate2_bins32"]),
         "recognizer.vectors[1]"),
    ],
)
def test_cross_field_errors_name_the_key(config, edit, key):
    edit(config)
    with pytest.raises(ConfigError) as error:
        check_config(config)
    assert error.value.key == key


def test_snakemake_refuses_a_bad_overlay_before_any_job(repo_root, tmp_path):
    overlay = tmp_path / "bad.yaml"
    overlay.write_text("dataset:\n  units: inch\n")
    result = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "--configfile", str(overlay)],
        cwd=repo_root, capture_output=True, text=True, timeout=120,
    )
    assert result.returncode != 0
    assert "config key 'dataset.units'" in result.stdout + result.stderr


@pytest.mark.parametrize("name", ["best.yaml", "modelnet10.yaml"])
def test_the_shipped_overlays_are_valid(repo_root, config, name):
    import yaml
    from snakemake.utils import update_config  # the merge Snakemake applies to --configfile files

    update_config(config, yaml.safe_load((repo_root / "configs" / name).read_text(encoding="utf-8")))
    validate_schema(config, repo_root / SCHEMA)
    if name == "best.yaml":  # on the embedded dataset; modelnet10.yaml's root lies outside the repository
        check_config(config)

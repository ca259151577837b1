"""The code digest: a cache that knows the code.

An edit to the fitting code must invalidate every cached descriptor (and change the parameter
the workflow's feature jobs carry); an edit to a figure module must not.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from cloudsig.provenance import code_digest, module_closure

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "cloudsig"


@pytest.fixture()
def package_copy(tmp_path) -> Path:
    """A copy of the package, importable from ``tmp_path / "src"``."""
    target = tmp_path / "src" / "cloudsig"
    shutil.copytree(PACKAGE, target, ignore=shutil.ignore_patterns("__pycache__"))
    return target


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text(encoding="utf-8")
    assert old in text, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new, 1), encoding="utf-8")


def test_closure_follows_imports_inside_functions():
    # the extraction module imports fitting and symmetry only inside functions
    closure = module_closure(("cloudsig.features.extraction",))
    assert {"cloudsig.features.extraction", "cloudsig.features.fitting", "cloudsig.features.symmetry", "cloudsig.features.distributions"} <= set(closure)
    assert not any(name.startswith("cloudsig.figures") for name in closure)
    assert not any(name.startswith("cloudsig.learning") for name in closure)


def test_a_package_root_takes_all_its_modules():
    closure = module_closure(("cloudsig.reproduction",))
    # every module of the package, whether or not the rest of the package imports it
    assert {"cloudsig.reproduction.report", "cloudsig.reproduction.claims_impact"} <= set(closure)
    closure = module_closure(("cloudsig.figures",))
    assert {"cloudsig.figures.style", "cloudsig.figures.tables", "cloudsig.figures.symmetry"} <= set(closure)


def test_the_figures_and_the_reproduction_have_separate_digests():
    """A claim rule is not in the figures' code, and no figure is in the summary's."""
    figures = module_closure(("cloudsig.figures",))
    reproduction = module_closure(("cloudsig.reproduction",))
    assert not any(name.startswith("cloudsig.reproduction") for name in figures)
    assert not any(name.startswith("cloudsig.figures") for name in reproduction)


def test_the_features_digest_takes_the_catalog_it_reads_and_not_the_figures():
    closure = module_closure(("cloudsig.features.extraction",))
    assert "cloudsig.catalog.descriptors" in closure and "cloudsig.features.fitting.gaussian" in closure
    assert not {m for m in closure if m.startswith(("cloudsig.catalog.figures", "cloudsig.figures", "cloudsig.data.io"))}


def test_digest_of_a_copy_equals_the_installed_one(package_copy):
    for stage in ("cloud", "features", "matrix", "learning", "figures"):
        assert code_digest(stage, package_copy) == code_digest(stage)


def test_an_edited_fit_changes_the_feature_digest_not_the_cloud_digest(package_copy):
    before = {stage: code_digest(stage, package_copy) for stage in ("cloud", "features")}
    edit(package_copy / "features" / "fitting" / "solver.py", "INNER_RCOND: float | None = 1e-6", "INNER_RCOND: float | None = 1e-2")
    from cloudsig import provenance

    provenance._cached_digest.cache_clear()
    assert code_digest("features", package_copy) != before["features"]
    assert code_digest("cloud", package_copy) == before["cloud"]


def test_an_edited_figure_module_leaves_the_feature_digest(package_copy):
    before = code_digest("features", package_copy), code_digest("figures", package_copy)
    with (package_copy / "figures" / "style.py").open("a", encoding="utf-8") as handle:
        handle.write("\nEXTRA_MARGIN = 0.1\n")
    from cloudsig import provenance

    provenance._cached_digest.cache_clear()
    assert code_digest("features", package_copy) == before[0]
    assert code_digest("figures", package_copy) != before[1]


EXTRACT = textwrap.dedent(
    """
    import json, sys
    import numpy as np
    from cloudsig.features.extraction import extract_features
    params = json.loads(sys.argv[1])
    points = np.random.default_rng(4).normal(size=(400, 3))
    document = extract_features(points, params, 11, cache_dir=sys.argv[2])
    print(json.dumps(sorted(d for d, e in document["descriptors"].items() if e["computed"])))
    """
)


def computed_descriptors(package_copy: Path, params: dict, cache: Path) -> list[str]:
    """Extract features in a fresh interpreter that imports the package copy."""
    env = {**os.environ, "PYTHONPATH": str(package_copy.parent)}
    result = subprocess.run(
        [sys.executable, "-c", EXTRACT, json.dumps(params), str(cache)],
        capture_output=True, text=True, env=env, timeout=120, check=True,
    )
    return json.loads(result.stdout.splitlines()[-1])


def test_the_descriptor_cache_is_invalidated_by_a_fit_edit_only(package_copy, feature_params, tmp_path):
    cache = tmp_path / "cache"
    for entry in feature_params["descriptors"].values():
        entry["bins"] = 16
    everything = sorted(feature_params["descriptors"])
    assert computed_descriptors(package_copy, feature_params, cache) == everything
    assert computed_descriptors(package_copy, feature_params, cache) == []
    with (package_copy / "figures" / "style.py").open("a", encoding="utf-8") as handle:
        handle.write("\nEXTRA_MARGIN = 0.1\n")
    assert computed_descriptors(package_copy, feature_params, cache) == []
    edit(package_copy / "features" / "fitting" / "solver.py", "INNER_RCOND: float | None = 1e-6", "INNER_RCOND: float | None = 1e-2")
    assert computed_descriptors(package_copy, feature_params, cache) == everything

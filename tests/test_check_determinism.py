"""``cloudsig check-determinism``: re-computation under emulated kernels, its report and its
failure paths (:mod:`cloudsig.determinism`)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from cloudsig import determinism


def _cli(repo_root, *args):
    return subprocess.run([sys.executable, "-m", "cloudsig.cli", "check-determinism", *args], cwd=repo_root,
                          capture_output=True, text=True, timeout=600)


def test_one_object_under_an_emulated_kernel_is_identical_and_reported(repo_root, tmp_path):
    report = tmp_path / "report.json"
    done = _cli(repo_root, "--objects", "boot_003", "--settings", "numpy-x86-64-v2", "--json", str(report))
    assert done.returncode == 0, done.stderr
    assert "numpy-x86-64-v2" in done.stdout and "1 of 1" in done.stdout
    saved = json.loads(report.read_text())
    assert saved["objects"] == ["boot_003"] and saved["reports"][0]["differing"] == {}


def test_an_unknown_setting_or_object_is_a_clear_error(repo_root):
    done = _cli(repo_root, "--objects", "boot_003", "--settings", "openblas-pentium")
    assert done.returncode == 1 and "unknown settings" in done.stderr
    with pytest.raises(RuntimeError, match="not an object of the embedded dataset"):
        import yaml

        config = yaml.safe_load((repo_root / "config.yaml").read_text())
        determinism.digests_under("native", config, ["no_such_object_001"])


def test_a_folder_dataset_is_refused_by_name():
    with pytest.raises(ValueError, match="dataset.kind: folder"):
        determinism.embedded_object_ids({"seed": 1, "dataset": {"kind": "folder"}})


def test_every_kth_object_is_chosen_by_position():
    ids = [f"o_{i:03d}" for i in range(10)][::-1]
    assert determinism.every_kth_object(ids, 3) == ["o_000", "o_003", "o_006", "o_009"]
    assert determinism.every_kth_object(ids, 4, offset=1) == ["o_001", "o_005", "o_009"]
    with pytest.raises(ValueError):
        determinism.every_kth_object(ids, 0)


def test_a_setting_that_cannot_run_is_reported_not_raised(monkeypatch):
    def fail(setting, config, object_ids, timeout_s=3600.0):
        if setting == "native":
            return {"a_001": {"cloud": "x"}}
        raise RuntimeError(f"setting {setting} failed (exit status -4): ")

    monkeypatch.setattr(determinism, "digests_under", fail)
    (report,) = determinism.check_determinism({}, ["a_001"], ["openblas-skylakex"])
    assert report.error and report.objects == 0
    assert "not runnable" in determinism.format_reports([report])

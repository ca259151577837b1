"""cloudsig.bench: the package's public names, the feature parameters passed in (the CLI reads
``--config``; nothing in the library reads the repository's config.yaml), the benchmark child
and the workflow summary on a tiny synthetic run. No timing is checked."""

from __future__ import annotations

import inspect
import shutil
from pathlib import Path

import pytest
import yaml

import cloudsig.bench
from cloudsig.cli import bench_feature_params, build_parser, main
from cloudsig.errors import CloudsigError
from cloudsig.features.extraction import FEATURE_SECTIONS, feature_params


@pytest.fixture()
def no_benchmark(monkeypatch):
    """Replace the driver (looked up in cloudsig.bench by the CLI) by one that records its call."""
    calls: list[tuple[tuple, dict]] = []

    def fake(*args, **kwargs):
        calls.append((args, kwargs))
        return 0

    monkeypatch.setattr("cloudsig.bench.run_benchmarks", fake)
    return calls


def test_public_names():
    for name in cloudsig.bench.__all__:
        assert hasattr(cloudsig.bench, name), name
    from cloudsig.bench import (  # noqa: F401  (what tools/ and benchmarks/ import)
        STEP_GROUPS,
        _bench_cloud,
        latest_snakemake_log,
        machine,
        measure_in_subprocess,
        null_job_seconds,
        workflow_summary,
        write_workflow_summary,
    )


def test_library_reads_no_config():
    """No default feature parameters: every function that needs them is given them."""
    assert not hasattr(cloudsig.bench, "default_feature_params")
    required = {
        cloudsig.bench.bench_objects: "feature_params",
        cloudsig.bench.bench_scaling: "feature_params",
        cloudsig.bench.bench_population: "feature_params",
        cloudsig.bench.run_benchmarks: "feature_params",
        cloudsig.bench.measure_in_subprocess: "params",
        cloudsig.bench.workflow_summary: "results",
    }
    for function, name in required.items():
        assert inspect.signature(function).parameters[name].default is inspect.Parameter.empty, function
    for path in Path(cloudsig.bench.__file__).parent.glob("*.py"):
        text = path.read_text(encoding="utf-8")
        assert "parents[" not in text and "__file__" not in text, path


def test_bench_config_missing(tmp_path, monkeypatch, capsys, no_benchmark):
    monkeypatch.chdir(tmp_path)
    missing = tmp_path / "nowhere" / "missing.yaml"
    assert main(["bench", "features", "--config", str(missing)]) != 0
    err = capsys.readouterr().err.strip()
    assert str(missing) in err and "\n" not in err and "Traceback" not in err
    # the default is config.yaml in the current folder (here: none)
    assert main(["bench", "features"]) != 0
    assert "config.yaml" in capsys.readouterr().err
    assert no_benchmark == []


def test_bench_config_given(tmp_path, monkeypatch, repo_root, no_benchmark):
    """The feature parameters come from the file named by --config, wherever the package is."""
    config = yaml.safe_load((repo_root / "config.yaml").read_text(encoding="utf-8"))
    first = next(iter(config["descriptors"]))
    config["descriptors"][first]["bins"] = 17
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(config), encoding="utf-8")
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    out, results = tmp_path / "out", tmp_path / "res"
    assert main(["bench", "all", "--config", str(path), "--output", str(out), "--results", str(results)]) == 0
    (args, kwargs), = no_benchmark
    assert args == ("all", str(out))
    assert kwargs["results"] == str(results)
    assert kwargs["feature_params"] == feature_params(config)
    assert kwargs["feature_params"]["descriptors"][first]["bins"] == 17


def test_bench_config_default_is_cwd(tmp_path, monkeypatch, repo_root, no_benchmark):
    shutil.copy(repo_root / "config.yaml", tmp_path / "config.yaml")
    monkeypatch.chdir(tmp_path)
    args = build_parser().parse_args(["bench", "features"])
    assert (args.config, args.output, args.results) == ("config.yaml", "results/benchmarks", "results")
    params = bench_feature_params(args.config)
    assert set(params) == set(FEATURE_SECTIONS)
    assert main(["bench", "features"]) == 0
    assert no_benchmark[0][1]["feature_params"] == params


def test_bench_config_bad(tmp_path):
    lacking = tmp_path / "lacking.yaml"
    lacking.write_text("seed: 1\nnormalization: {cube_side: 1.0}\n", encoding="utf-8")
    with pytest.raises(CloudsigError, match="lacking.yaml.*descriptors"):
        bench_feature_params(str(lacking))
    broken = tmp_path / "broken.yaml"
    broken.write_text("a: [1, 2\n", encoding="utf-8")
    with pytest.raises(CloudsigError, match="broken.yaml is not valid YAML") as error:
        bench_feature_params(str(broken))
    assert "\n" not in str(error.value)


def test_measure_child(tmp_path, monkeypatch, feature_params):
    """`python -m cloudsig.bench measure` (the child) runs at the parameters it is given, from a
    folder without a config.yaml."""
    monkeypatch.chdir(tmp_path)
    points = cloudsig.bench._bench_cloud(400)
    result = cloudsig.bench.measure_in_subprocess(points, 0.5, "total", params=feature_params)
    assert result["n_points"] == 400
    assert result["population"] == 200
    assert result["total_s"] > 0
    assert {f"{group}_s" for group in cloudsig.bench.STEP_GROUPS} <= set(result)


def test_workflow_summary_synthetic(tmp_path):
    rules = tmp_path / "results" / "benchmarks" / "rules"
    (rules / "features").mkdir(parents=True)
    header = "s\tmax_rss\tmean_load\tcpu_time\n"
    (rules / "features" / "b_a.tsv").write_text(header + "2.0\t120\t0.5\t1.8\n", encoding="utf-8")
    (rules / "features" / "b_m.tsv").write_text(header + "3.0\t130\t0.5\t2.7\n", encoding="utf-8")
    (rules / "matrix.tsv").write_text(header + "1.0\t200\t0.4\t0.9\n", encoding="utf-8")
    result = cloudsig.bench.workflow_summary(tmp_path / "results", cores=2, elapsed_s=5.0)
    assert list(result["stages"]["rule"]) == ["features", "matrix"]
    summary = result["summary"]
    assert summary["n_jobs"] == 3 and summary["job_wall_s"] == pytest.approx(6.0)
    assert summary["core_s"] == pytest.approx(10.0)
    table = cloudsig.bench.stage_table_markdown(result)
    assert table.startswith("| stage |") and "| matrix | 1 |" in table
    with pytest.raises(FileNotFoundError, match="benchmarks"):
        cloudsig.bench.workflow_summary(tmp_path / "empty")

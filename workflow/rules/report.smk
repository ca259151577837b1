# The reproduction summary (every published number beside this run's value) and the
# configuration of the run, both for `snakemake --report results/report.html`.


def summary_inputs(wildcards):
    """The result files the summary reads (models and vectors of this configuration only)."""
    inputs = {
        "manifest": "results/dataset/manifest.tsv",
        "summary": "results/learning/summary.csv",
        "best_models": "results/impact/best_models.json",
        "invariance": "results/reports/invariance.csv",
    }
    for vector in VECTORS:
        inputs[f"{vector}.matrix"] = f"results/matrices/{vector}.parquet"
        inputs[f"{vector}.attribute_selection"] = f"results/impact/{vector}/attribute_selection.json"
        inputs[f"{vector}.info_gain"] = f"results/impact/{vector}/info_gain.csv"
        inputs[f"{vector}.subtraction"] = f"results/impact/{vector}/subtraction.csv"
        inputs[f"{vector}.singleton"] = f"results/impact/{vector}/singleton.csv"
        for model in ("tree", "mlp"):
            if model in MODELS:
                inputs[f"{vector}.{model}"] = f"results/learning/runs/{vector}/{model}.json"
    for class_name, object_id in dissertation_example_ids().items():
        inputs[f"example.{class_name}"] = f"results/features/{object_id}.json"
    return inputs


rule reproduction_summary:
    input:
        unpack(summary_inputs),
    output:
        md="results/report/summary.md",
        csv="results/report/summary.csv",
        html=report("results/report/summary.html", caption="../report/summary.rst",
                    category="Reproduction summary", labels={"file": "summary (HTML)"}),
    params:
        synthetic=SYNTHETIC,
    log:
        log_path("figures", "reproduction_summary"),
    resources:
        mem_mb=1000,
        runtime=5,
    script:
        "../scripts/reproduction_summary.py"


rule config_used:
    output:
        config=report("results/report/config_used.yaml", caption="../report/config_used.rst",
                      category="Reproduction summary", labels={"file": "configuration used"}),
    params:
        config=config,
    log:
        log_path("figures", "config_used"),
    resources:
        mem_mb=200,
        runtime=1,
    run:
        import json

        import yaml

        from cloudsig.atomic import atomic_write_text

        plain = json.loads(json.dumps(dict(params.config), default=str))
        atomic_write_text(output.config, "# The configuration this run used (config.yaml + overlays).\n"
                          + yaml.safe_dump(plain, sort_keys=False, allow_unicode=True))

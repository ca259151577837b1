# Phase 3 (5.2): every model cross-validated on every feature vector, and their summary.
# The three stacking runs of a vector share one base layer (rule stacking_base_layer).


rule stacking_base_layer:
    input:
        matrix="results/matrices/{vector}.parquet",
    output:
        layers="results/learning/stacking_base/{vector}.parquet",
    params:
        code=code_digest("learning"),
        hyperparameters=config["learning"]["hyperparameters"],
        evaluation=config["evaluation"],
        seed=config["seed"],
    log:
        log_path("learning", "{vector}.stacking_base_layer"),
    benchmark:
        "results/benchmarks/rules/stacking_base_layer/{vector}.tsv"
    threads: config["learning"]["threads"]
    resources:
        mem_mb=1500,
        runtime=60,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/stacking_base_layer.py"


rule model_run:
    input:
        unpack(model_run_inputs),
    output:
        metrics="results/learning/runs/{vector}/{model}.json",
        predictions="results/learning/runs/{vector}/{model}.parquet",
    params:
        code=code_digest("learning"),
        hyperparameters=config["learning"]["hyperparameters"],
        evaluation=config["evaluation"],
        seed=config["seed"],
    log:
        log_path("learning", "{vector}.{model}"),
    benchmark:
        "results/benchmarks/rules/model_run/{vector}.{model}.tsv"
    threads: config["learning"]["threads"]
    resources:
        mem_mb=1500,
        runtime=60,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/model_run.py"


rule learning_summary:
    input:
        runs=expand("results/learning/runs/{vector}/{model}.json", vector=VECTORS, model=MODELS),
    output:
        summary="results/learning/summary.csv",
    params:
        code=code_digest("learning"),
    log:
        log_path("learning", "summary"),
    benchmark:
        "results/benchmarks/rules/learning_summary.tsv"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/learning_summary.py"

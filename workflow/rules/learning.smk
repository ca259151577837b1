# Phase 3 (5.2): every model cross-validated on every feature vector, and their summary.
# The three stacking runs of a vector share one base layer (rule stacking_base_layer).
# Each job's hyperparameter param holds only the sections its models read
# (cloudsig.catalog.models), so changing, say, the network's epochs re-runs the network-based
# runs and not the tree or forest runs.


rule stacking_base_layer:
    input:
        matrix=LAYOUT.matrix("parquet"),
    output:
        layers=LAYOUT.stacking_base,
    params:
        code=code_digest("learning"),
        hyperparameters=hyperparameters_of(MODEL_FAMILIES["stacking"]),
        evaluation=config["evaluation"],
        seed=LEARNING_SEED,
    log:
        log_path("learning", "{vector}.stacking_base_layer"),
    benchmark:
        LAYOUT.benchmark("stacking_base_layer", "{vector}")
    threads: config["learning"]["threads"]
    resources:
        mem_mb=1500,
        runtime=60,
    priority: STUDY_PRIORITY + LONG_JOB_SHARE["stacking_base_layer"]
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/stacking_base_layer.py"


rule model_run:
    input:
        unpack(model_run_inputs),
    output:
        metrics=LAYOUT.run_metrics,
        predictions=LAYOUT.run_predictions,
    params:
        code=code_digest("learning"),
        hyperparameters=model_hyperparameters,
        evaluation=config["evaluation"],
        seed=LEARNING_SEED,
    log:
        log_path("learning", "{vector}.{model}"),
    benchmark:
        LAYOUT.benchmark("model_run", "{vector}.{model}")
    threads: config["learning"]["threads"]
    resources:
        mem_mb=1500,
        runtime=60,
    priority: model_run_priority
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/model_run.py"


rule learning_summary:
    input:
        runs=expand(LAYOUT.run_metrics, vector=VECTORS, model=MODELS),
    output:
        summary=LAYOUT.learning_summary,
    params:
        code=code_digest("learning"),
    log:
        log_path("learning", "summary"),
    benchmark:
        LAYOUT.benchmark("learning_summary")
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/learning_summary.py"

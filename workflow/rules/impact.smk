# Phase 3 (5.3): best model per vector, attribute selection, subtraction, singleton training,
# and the retrained best model that `cloudsig predict` loads. Attribute selection reads the
# decision tree's hyperparameters only. The impact analyses and the final model train the
# vector's best model, which is known only once best_models.json exists, so they take every
# model section (a change to any model rewrites the summary and best_models.json, which
# re-runs them in any case).


rule best_models:
    input:
        summary=LAYOUT.learning_summary,
        runs=expand(LAYOUT.run_metrics, vector=VECTORS, model=MODELS),
    output:
        best=LAYOUT.best_models,
    params:
        code=code_digest("learning"),
        rule=config["impact"]["selection_rule"],
    log:
        log_path("impact", "best_models"),
    benchmark:
        LAYOUT.benchmark("best_models")
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/best_models.py"


rule attribute_selection:
    input:
        matrix=LAYOUT.matrix("parquet"),
    output:
        selection=LAYOUT.attribute_selection,
        ranking=LAYOUT.info_gain,
        groups=LAYOUT.info_gain_groups,
    params:
        code=code_digest("learning"),
        hyperparameters=hyperparameters_of(["tree"]),
        seed=LEARNING_SEED,
    log:
        log_path("impact", "{vector}.attribute_selection"),
    benchmark:
        LAYOUT.benchmark("attribute_selection", "{vector}")
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/attribute_selection.py"


rule impact_analysis:
    input:
        matrix=LAYOUT.matrix("parquet"),
        best=LAYOUT.best_models,
    output:
        table=LAYOUT.impact_table,
        details=LAYOUT.impact_details,
    wildcard_constraints:
        analysis="subtraction|singleton",
    params:
        code=code_digest("learning"),
        groups=GROUPS,
        hyperparameters=config["learning"]["hyperparameters"],
        evaluation=config["evaluation"],
        seed=LEARNING_SEED,
    log:
        log_path("impact", "{vector}.{analysis}"),
    benchmark:
        LAYOUT.benchmark("impact_analysis", "{vector}.{analysis}")
    threads: config["learning"]["threads"]
    resources:
        mem_mb=3000,
        runtime=60,
    priority: impact_priority
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/impact_analysis.py"


rule final_model:
    input:
        matrix=LAYOUT.matrix("parquet"),
        best=LAYOUT.best_models,
        predictions=lambda wildcards: [LAYOUT.run_predictions.format(vector=wildcards.vector, model=m) for m in MODELS],
    output:
        model=LAYOUT.final_model,
    params:
        code=code_digest("final_model"),
        hyperparameters=config["learning"]["hyperparameters"],
        seed=LEARNING_SEED,
        features=feature_params(),
        cloud=config["cloud"],
        units=config["dataset"]["units"],
        max_bytes=max_file_bytes(config["dataset"]),
        evaluation=config["evaluation"],
        dataset=config["dataset"],
        config_digest=CONFIG_DIGEST,
        confidence=config["recognizer"].get("confidence", {}),
    log:
        log_path("impact", "{vector}.final_model"),
    benchmark:
        LAYOUT.benchmark("final_model", "{vector}")
    threads: 1
    resources:
        mem_mb=3000,
        runtime=30,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/final_model.py"

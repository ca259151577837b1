# Phase 3 (5.3): best model per vector, attribute selection, subtraction, singleton training,
# and the retrained best model that `cloudsig predict` loads.


rule best_models:
    input:
        summary="results/learning/summary.csv",
    output:
        best="results/impact/best_models.json",
    params:
        code=code_digest("learning"),
        rule=config["impact"]["selection_rule"],
    log:
        log_path("impact", "best_models"),
    benchmark:
        "results/benchmarks/rules/best_models.tsv"
    threads: 1
    resources:
        mem_mb=500,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/best_models.py"


rule attribute_selection:
    input:
        matrix="results/matrices/{vector}.parquet",
    output:
        selection="results/impact/{vector}/attribute_selection.json",
        ranking="results/impact/{vector}/info_gain.csv",
        groups="results/impact/{vector}/info_gain_groups.csv",
    params:
        code=code_digest("learning"),
        hyperparameters=config["learning"]["hyperparameters"],
        seed=config["seed"],
    log:
        log_path("impact", "{vector}.attribute_selection"),
    benchmark:
        "results/benchmarks/rules/attribute_selection/{vector}.tsv"
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/attribute_selection.py"


rule impact_analysis:
    input:
        matrix="results/matrices/{vector}.parquet",
        best="results/impact/best_models.json",
    output:
        table="results/impact/{vector}/{analysis}.csv",
        details="results/impact/{vector}/{analysis}.json",
    wildcard_constraints:
        analysis="subtraction|singleton",
    params:
        code=code_digest("learning"),
        groups=GROUPS,
        hyperparameters=config["learning"]["hyperparameters"],
        evaluation=config["evaluation"],
        seed=config["seed"],
    log:
        log_path("impact", "{vector}.{analysis}"),
    benchmark:
        "results/benchmarks/rules/impact_analysis/{vector}.{analysis}.tsv"
    threads: config["learning"]["threads"]
    resources:
        mem_mb=3000,
        runtime=60,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/impact_analysis.py"


rule final_model:
    input:
        matrix="results/matrices/{vector}.parquet",
        best="results/impact/best_models.json",
    output:
        model="results/models/{vector}.skops",
    params:
        code=code_digest("learning"),
        hyperparameters=config["learning"]["hyperparameters"],
        seed=config["seed"],
        features=feature_params(),
        cloud=config["cloud"],
        units=config["dataset"]["units"],
    log:
        log_path("impact", "{vector}.final_model"),
    benchmark:
        "results/benchmarks/rules/final_model/{vector}.tsv"
    threads: 1
    resources:
        mem_mb=3000,
        runtime=30,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/final_model.py"

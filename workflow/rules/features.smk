# Phase 2 (Chapter 4): per-object features, with descriptors cached by a hash of their
# parameters and of the code that computes them. One job per batch of objects (the batches of
# clouds.smk), one process for the whole batch, one JSON per object.


for batch in BATCHES:

    rule:
        name:
            f"features_{batch.name}"
        input:
            clouds=[f"results/clouds/{o}.ply" for o in batch.objects],
        output:
            features=[f"results/features/{o}.json" for o in batch.objects],
        params:
            objects=list(batch.objects),
            rows=batch_rows(batch),
            features=feature_params(),
            on_bad_object=config["dataset"]["on_bad_object"],
            cache_root="results/cache/descriptors",
            code=code_digest("features"),
        log:
            log_path("features", batch.name),
        benchmark:
            f"results/benchmarks/rules/features/{batch.name}.tsv"
        group:
            "per_object"
        threads: 1
        resources:
            mem_mb=400 + config["cloud"]["n_points"] // 1000,
            runtime=batch_runtime(batch),
        conda:
            "../../envs/cloudsig.yaml"
        script:
            "../scripts/features.py"


rule invariance:
    input:
        clouds=invariance_clouds,
    output:
        report="results/reports/invariance.csv",
    params:
        features=feature_params(),
        invariance=config["invariance"],
        seed=config["seed"],
    log:
        log_path("features", "invariance"),
    benchmark:
        "results/benchmarks/rules/invariance.tsv"
    threads: 1
    resources:
        mem_mb=1000,
        runtime=60,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/invariance.py"

# Phase 2 (Chapter 4): per-object features, with descriptors cached by a hash of their
# parameters and of the code that computes them. One job per batch of objects (the batches of
# clouds.smk), one process for the whole batch, one JSON per object.


for batch in BATCHES:

    rule:
        name:
            f"features_{batch.name}"
        input:
            clouds=batch_index("clouds", batch),
        output:
            index=batch_index("features", batch),
            features=[LAYOUT.features.format(object=o) for o in batch.objects],
        params:
            batch=batch.name,
            progress_plan=PROGRESS_PLAN,
            objects=list(batch.objects),
            rows=batch_rows(batch),
            features=feature_params(),
            on_bad_object=config["dataset"]["on_bad_object"],
            cache_root=LAYOUT.descriptor_cache,
            code=code_digest("features"),
        log:
            log_path("features", batch.name),
        benchmark:
            LAYOUT.benchmark("features", batch.name)
        group:
            "per_object"
        threads: 1
        resources:
            mem_mb=400 + config["cloud"]["n_points"] // 1000,
            runtime=batch_runtime(batch),
        priority: STUDY_PRIORITY
        conda:
            "../../envs/cloudsig.yaml"
        script:
            "../scripts/features.py"


# The invariance report (4.2, 5.2.2): one job per sampled object, so the transforms' feature
# extractions spread over the cores; the report only gathers their rows.


rule invariance_object:
    input:
        cloud=LAYOUT.cloud,
        features=LAYOUT.features,
    output:
        rows=LAYOUT.invariance_object,
    params:
        code=code_digest("invariance"),
        features=feature_params(),
        invariance=config["invariance"],
        seed=config["seed"],
        object_seed=invariance_object_seed,
    log:
        log_path("invariance", "{object}"),
    benchmark:
        LAYOUT.benchmark("invariance_object", "{object}")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/invariance_object.py"


rule invariance:
    input:
        rows=invariance_rows,
    output:
        report=LAYOUT.invariance,
    params:
        code=code_digest("invariance"),
    log:
        log_path("features", "invariance"),
    benchmark:
        LAYOUT.benchmark("invariance")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/invariance.py"

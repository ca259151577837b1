# Phase 2 (Chapter 4): per-object features, with descriptors cached by a hash of their parameters.


rule features:
    input:
        unpack(feature_inputs),
    output:
        features="results/features/{object}.json",
    params:
        features=feature_params(),
        row=manifest_row,
        on_bad_object=config["dataset"]["on_bad_object"],
        cache_dir="results/cache/descriptors/{object}",
    log:
        log_path("features", "{object}"),
    benchmark:
        "results/benchmarks/rules/features/{object}.tsv"
    group:
        "per_object"
    threads: 1
    resources:
        mem_mb=400 + config["cloud"]["n_points"] // 1000,
        runtime=1 + config["cloud"]["n_points"] // 100_000,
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

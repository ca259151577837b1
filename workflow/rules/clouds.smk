# Phase 1b (Sections 3.2-3.4): one point cloud per object, sampled or scanned and registered.


rule cloud:
    input:
        unpack(cloud_inputs),
    output:
        cloud="results/clouds/{object}.ply",
    params:
        row=manifest_row,
        cloud=config["cloud"],
        units=config["dataset"]["units"],
    log:
        log_path("clouds", "{object}"),
    benchmark:
        "results/benchmarks/rules/cloud/{object}.tsv"
    group:
        "per_object"
    threads: 1
    resources:
        mem_mb=500 + config["cloud"]["n_points"] // 1000,
        runtime=1 + config["cloud"]["n_points"] // 100_000,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/cloud.py"

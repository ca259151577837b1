# Phase 2 output (Table 4.3): the two feature matrices, Parquet for Python and ARFF for Weka
# (and, for a dataset with a train/test split, the ARFF of each half).


rule matrix:
    input:
        manifest=LAYOUT.manifest,
        feature_batches=feature_batch_indexes(),
    output:
        **matrix_outputs(),
    params:
        code=code_digest("matrix"),
        on_bad_object=config["dataset"]["on_bad_object"],
        seed=config["seed"],
        features=feature_params(),
    log:
        log_path("matrices", "{vector}"),
    benchmark:
        LAYOUT.benchmark("matrix", "{vector}")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    priority: STUDY_PRIORITY + LONG_JOB_SHARE["matrix"]
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/matrix.py"

# Beyond the dissertation: the recognizer chosen for the data (recognizer.choice: auto, the
# default of configs/best.yaml). One job reads every feature document, chooses a vector and a
# model by successive halving and the one-standard-error rule on the training rows only,
# estimates that choice by nested cross-validation, fits it on the training rows and, where the
# dataset has a test split, tests it there once (cloudsig.recognizer.training).


rule recognizer:
    input:
        manifest=LAYOUT.manifest,
        feature_batches=feature_batch_indexes(),
    output:
        model=LAYOUT.recognizer_model,
        report=LAYOUT.recognizer_report,
    params:
        code=code_digest("recognizer"),
        settings=config["recognizer"],
        hyperparameters=hyperparameters_of([spec["model"] for spec in config["recognizer"]["models"].values()]),
        seed=LEARNING_SEED,
        on_bad_object=config["dataset"]["on_bad_object"],
        features=feature_params(),
        cloud=config["cloud"],
        units=config["dataset"]["units"],
        max_bytes=max_file_bytes(config["dataset"]),
        dataset=config["dataset"],
        config_digest=CONFIG_DIGEST,
    log:
        log_path("recognizer", "recognizer"),
    benchmark:
        LAYOUT.benchmark("recognizer")
    threads: config["recognizer"]["threads"]
    resources:
        mem_mb=4000,
        runtime=120,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/recognizer.py"


# The reliability diagram of the recognizer's confidence, drawn from its evidence (a style
# change re-draws it without re-choosing the recognizer).
rule fig_recognizer_reliability:
    input:
        report=LAYOUT.recognizer_report,
    output:
        figure=LAYOUT.recognizer_reliability,
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
    log:
        log_path("figures", "fig_recognizer_reliability"),
    resources:
        mem_mb=500,
        runtime=2,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_recognizer_reliability.py"

# Beyond the dissertation: the recognizer chosen for the data (recognizer.choice: auto, the
# default of configs/best.yaml). One job reads every feature document, chooses a vector and a
# model by successive halving and the one-standard-error rule on the training rows only,
# estimates that choice by nested cross-validation, fits it on the training rows and, where the
# dataset has a test split, tests it there once (cloudsig.recognizer.training). A candidate
# vector at another population setting (recognizer.populations) reads that setting's descriptors,
# re-computed for each batch of objects by one recognizer_population job (the features' batches).


for batch in BATCHES:

    rule:
        name:
            f"recognizer_population_{batch.name}"
        input:
            clouds=batch_index("clouds", batch),
            features=batch_index("features", batch),
        output:
            descriptors=LAYOUT.recognizer_population.replace("{batch}", batch.name),
        params:
            features=feature_params(),
            object_seeds={o: int(OBJECTS[o]["seed"]) for o in batch.objects},
            cloud_pattern=lambda wildcards: LAYOUT.cloud,
            code=code_digest("population"),
        wildcard_constraints:
            setting=r"rate[0-9.e-]+_bins[0-9]+",
        log:
            log_path("recognizer", f"population_{{setting}}_{batch.name}"),
        benchmark:
            LAYOUT.benchmark("recognizer_population", f"{{setting}}_{batch.name}")
        priority: STUDY_PRIORITY
        threads: 1
        resources:
            mem_mb=400 + config["cloud"]["n_points"] // 1000,
            runtime=batch_runtime(batch),
        conda:
            "../../envs/cloudsig.yaml"
        script:
            "../scripts/recognizer_population.py"


rule recognizer:
    input:
        manifest=LAYOUT.manifest,
        feature_batches=feature_batch_indexes(),
        populations=recognizer_population_files(),
    output:
        model=LAYOUT.recognizer_model,
        report=LAYOUT.recognizer_report,
    params:
        code=code_digest("recognizer"),
        settings=config["recognizer"],
        hyperparameters=hyperparameters_of([spec["model"] for spec in config["recognizer"]["models"].values()]),
        seed=LEARNING_SEED,
        run_setting=run_setting(),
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

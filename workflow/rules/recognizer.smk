# Beyond the dissertation: the recognizer chosen for the data (recognizer.choice: auto, the
# default of configs/best.yaml). One job reads every feature document, chooses a vector and a
# model by successive halving and the one-standard-error rule on the training rows only,
# estimates that choice by nested cross-validation, fits it on the training rows and, where the
# dataset has a test split, tests it there once (cloudsig.recognizer.training). A candidate
# vector at another population setting (recognizer.populations) reads that setting's descriptors,
# re-computed for every object by one recognizer_population job.


rule recognizer_population:
    input:
        manifest=LAYOUT.manifest,
        cloud_batches=[batch_index("clouds", batch) for batch in BATCHES],
        feature_batches=feature_batch_indexes(),
    output:
        descriptors=LAYOUT.recognizer_population,
    params:
        features=feature_params(),
        object_seeds={o: int(row["seed"]) for o, row in OBJECTS.items()},
        cloud_pattern=lambda wildcards: LAYOUT.cloud,
        code=code_digest("population"),
    wildcard_constraints:
        setting=r"rate[0-9.e-]+_bins[0-9]+",
    log:
        log_path("recognizer", "population_{setting}"),
    benchmark:
        LAYOUT.benchmark("recognizer_population", "{setting}")
    priority: STUDY_PRIORITY
    threads: 1
    resources:
        mem_mb=2000 + config["cloud"]["n_points"] // 100,
        runtime=360,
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

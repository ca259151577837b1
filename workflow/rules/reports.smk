# Reports beyond the dissertation on the signatures themselves: how stable each coefficient is
# under re-sampling (the instrument for fit changes), and what the population and the bins do
# to one fixed model's accuracy. Both go to results/reports/.


rule stability_part:
    input:
        clouds=stability_part_clouds,
    output:
        rows=LAYOUT.stability_part,
    params:
        objects=stability_part_objects,
        features=feature_params(),
        stability=config["stability"],
        seed=config["seed"],
        code=code_digest("stability"),
    log:
        log_path("reports", "stability_part_{part}"),
    benchmark:
        LAYOUT.benchmark("stability_part", "{part}")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=30,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/stability_part.py"


rule stability:
    input:
        parts=stability_part_files,
    output:
        attributes=LAYOUT.stability("attributes"),
        groups=LAYOUT.stability("groups"),
        table=LAYOUT.stability("table"),
    params:
        stability=config["stability"],
        code=code_digest("stability"),
    log:
        log_path("reports", "stability"),
    benchmark:
        LAYOUT.benchmark("stability")
    threads: 1
    resources:
        mem_mb=2000,
        runtime=10,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/stability.py"


rule fig_stability:
    input:
        groups=LAYOUT.stability("groups"),
    output:
        figure=LAYOUT.stability("figure"),
    params:
        style=FIG_STYLE,
        code=code_digest("figures"),
    log:
        log_path("figures", "fig_stability"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_stability.py"


rule ablation_population:
    input:
        manifest=LAYOUT.manifest,
        cloud_batches=[batch_index("clouds", batch) for batch in BATCHES],
        feature_batches=feature_batch_indexes(),
    output:
        result=LAYOUT.ablation_population,
    params:
        features=feature_params(),
        ablation=config["ablation"],
        model_hyperparameters=hyperparameters_of([config["ablation"]["model"]]),
        evaluation=config["evaluation"],
        vectors=config["learning"]["vectors"],
        seed=LEARNING_SEED,
        object_seeds={o: int(row["seed"]) for o, row in OBJECTS.items()},
        cloud_pattern=lambda wildcards: LAYOUT.cloud,
        code=code_digest("ablation"),
    wildcard_constraints:
        population=r"rate[0-9.e+-]+",
    log:
        log_path("reports", "ablation_{population}"),
    benchmark:
        LAYOUT.benchmark("ablation_population", "{population}")
    priority: ablation_priority
    threads: 1
    resources:
        mem_mb=2000 + config["cloud"]["n_points"] // 100,
        runtime=360,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/ablation_population.py"


rule ablation:
    input:
        populations=expand(LAYOUT.ablation_population, population=ablation_population_names()),
    output:
        csv=LAYOUT.ablation("csv"),
        md=LAYOUT.ablation("md"),
    params:
        code=code_digest("ablation"),
    log:
        log_path("reports", "ablation"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/ablation.py"


rule fig_ablation:
    input:
        csv=LAYOUT.ablation("csv"),
    output:
        png=LAYOUT.ablation("png"),
    params:
        style=FIG_STYLE,
        code=code_digest("figures"),
    log:
        log_path("figures", "fig_ablation"),
    threads: 1
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_ablation.py"

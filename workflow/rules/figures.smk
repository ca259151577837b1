# Figures and tables of the dissertation, re-drawn from cached results (issue 5).
#
# Every rule here reads results of the upstream stages and recomputes nothing. The style of all
# figures (config figures.style) reaches only these rules, through params, so changing a style
# key re-draws the figures and nothing else. Numbering follows the dissertation:
#   3.1-3.3 dataset; 4.2-4.6 views, 4.8-4.58 distributions, 4.59-4.63 Poly(5,5) surfaces of the
#   five example objects (config figures.example_objects); 4.64-4.66 symmetry; 5.1-5.9 model
#   comparisons; 5.10-5.17 attribute subtraction / singleton training; X.1 confusion matrices,
#   X.2 invariance. Tables 3.1, 4.1, 4.2, 4.3, 5.1 go to results/tables/ (CSV, Markdown, HTML).
# Their input functions and output helpers are in common.smk ("Figures and tables").


# ------------------------------------------------------------------ Chapter 3: Figures 3.1-3.3


rule fig_dataset:
    input:
        manifest="results/dataset/manifest.tsv",
        feature_batches=feature_batch_indexes(),
    output:
        class_png=report(f"{FIG}/fig_3_1_instances_per_class.png", caption=_caption("fig_3_1"),
                         category="Chapter 3: dataset", subcategory="Figures 3.1-3.3", labels={"figure": "3.1"}),
        class_pdf=f"{FIG}/fig_3_1_instances_per_class.pdf",
        size_png=report(f"{FIG}/fig_3_2_instances_per_size_class.png", caption=_caption("fig_3_2"),
                        category="Chapter 3: dataset", subcategory="Figures 3.1-3.3", labels={"figure": "3.2"}),
        size_pdf=f"{FIG}/fig_3_2_instances_per_size_class.pdf",
        symmetry_png=report(f"{FIG}/fig_3_3_instances_per_symmetry.png", caption=_caption("fig_3_3"),
                            category="Chapter 3: dataset", subcategory="Figures 3.1-3.3", labels={"figure": "3.3"}),
        symmetry_pdf=f"{FIG}/fig_3_3_instances_per_symmetry.pdf",
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        synthetic=SYNTHETIC,
        thresholds=config["size_classes"]["thresholds_cm3"],
    log:
        log_path("figures", "fig_dataset"),
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_dataset.py"


# ------------------------------------------------------------------ Chapter 4: example objects


rule fig_views:
    input:
        unpack(fig_example_inputs("cloud")),
    output:
        **_example_outputs("views", "fig_4_views", "Figures 4.2-4.6: views and bounding box"),
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        examples=fig_example_params,
    log:
        log_path("figures", "fig_views"),
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_views.py"


rule fig_distributions:
    input:
        unpack(fig_example_inputs("features")),
    output:
        **_example_outputs("distribution", "fig_4_distributions", "Figures 4.8-4.58: shape distributions",
                           FIG_DESCRIPTORS),
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        examples=fig_example_params,
        descriptors=list(FIG_DESCRIPTORS),
    log:
        log_path("figures", "fig_distributions"),
    resources:
        mem_mb=1000,
        runtime=10,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_distributions.py"


rule fig_poly:
    input:
        unpack(_poly_inputs),
    output:
        **_example_outputs("poly", "fig_4_poly", "Figures 4.59-4.63: Poly(5,5) surfaces"),
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        examples=fig_example_params,
    log:
        log_path("figures", "fig_poly"),
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_poly.py"


rule fig_symmetry:
    input:
        cloud=lambda w: f"results/clouds/{fig_symmetry_object()}.ply",
        features=lambda w: f"results/features/{fig_symmetry_object()}.json",
    output:
        directions_png=report(f"{FIG}/fig_4_64_symmetry_directions.png", caption=_caption("fig_4_64"),
                              category="Chapter 4: features", subcategory="Figures 4.64-4.66: degree of symmetry",
                              labels={"figure": "4.64"}),
        directions_pdf=f"{FIG}/fig_4_64_symmetry_directions.pdf",
        symmetric_png=report(f"{FIG}/fig_4_65_symmetric_direction.png", caption=_caption("fig_4_65"),
                             category="Chapter 4: features", subcategory="Figures 4.64-4.66: degree of symmetry",
                             labels={"figure": "4.65"}),
        symmetric_pdf=f"{FIG}/fig_4_65_symmetric_direction.pdf",
        nonsymmetric_png=report(f"{FIG}/fig_4_66_nonsymmetric_direction.png", caption=_caption("fig_4_66"),
                                category="Chapter 4: features", subcategory="Figures 4.64-4.66: degree of symmetry",
                                labels={"figure": "4.66"}),
        nonsymmetric_pdf=f"{FIG}/fig_4_66_nonsymmetric_direction.pdf",
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        title=lambda w: f"{manifest()[fig_symmetry_object()]['class'].replace('_', ' ')} ({fig_symmetry_object()})",
    log:
        log_path("figures", "fig_symmetry"),
    resources:
        mem_mb=1500,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_symmetry.py"


# ------------------------------------------------------------------ Chapter 5: Figures 5.1-5.17


rule fig_models:
    input:
        summary="results/learning/summary.csv",
    output:
        png=[
            report(f"{figcat.figure_stem(s['number'], s['name'])}.png", caption=_caption("fig_5_models"),
                   category="Chapter 5: learning", subcategory="Figures 5.1-5.9: model comparison",
                   labels={"figure": s["number"], "title": s["title"]})
            for s in FIG_MODEL_SPECS
        ],
        pdf=[f"{figcat.figure_stem(s['number'], s['name'])}.pdf" for s in FIG_MODEL_SPECS],
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        specs=FIG_MODEL_SPECS,
        vectors=VECTORS,
    log:
        log_path("figures", "fig_models"),
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_models.py"


rule fig_impact:
    input:
        tables=list(dict.fromkeys(f"results/impact/{s['vector']}/{s['analysis']}.csv" for s in FIG_IMPACT_SPECS)),
    output:
        png=[
            report(f"{figcat.figure_stem(s['number'], s['name'])}.png", caption=_caption("fig_5_impact"),
                   category="Chapter 5: learning", subcategory="Figures 5.10-5.17: feature impact",
                   labels={"figure": s["number"], "analysis": s["analysis"], "vector": s["vector"],
                           "metric": s["metric"]})
            for s in FIG_IMPACT_SPECS
        ],
        pdf=[f"{figcat.figure_stem(s['number'], s['name'])}.pdf" for s in FIG_IMPACT_SPECS],
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        specs=FIG_IMPACT_SPECS,
    log:
        log_path("figures", "fig_impact"),
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_impact.py"


rule fig_confusion:
    input:
        best="results/impact/best_models.json",
        runs=expand("results/learning/runs/{vector}/{model}.json", vector=VECTORS, model=MODELS),
    output:
        png=[
            report(f"{FIG}/fig_X_1_confusion_{v}.png", caption=_caption("fig_x_confusion"),
                   category="Beyond the dissertation", subcategory="Confusion matrices",
                   labels={"figure": "X.1", "vector": v})
            for v in VECTORS
        ],
        pdf=[f"{FIG}/fig_X_1_confusion_{v}.pdf" for v in VECTORS],
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        vectors=VECTORS,
        synthetic=SYNTHETIC,
    log:
        log_path("figures", "fig_confusion"),
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_confusion.py"


rule fig_invariance:
    input:
        report="results/reports/invariance.csv",
    output:
        png=report(f"{FIG}/fig_X_2_invariance.png", caption=_caption("fig_x_invariance"),
                   category="Beyond the dissertation", subcategory="Invariance", labels={"figure": "X.2"}),
        pdf=f"{FIG}/fig_X_2_invariance.pdf",
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
    log:
        log_path("figures", "fig_invariance"),
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_invariance.py"


# ------------------------------------------------------------------ tables (no style: never re-run by it)


rule table_classes:
    input:
        manifest="results/dataset/manifest.tsv",
    output:
        **_table("table_3_1_classes", "table_3_1", "3.1"),
    params:
        code=code_digest("figures"),
        synthetic=SYNTHETIC,
    log:
        log_path("figures", "table_classes"),
    resources:
        mem_mb=500,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/table_classes.py"


rule table_bounding_boxes:
    input:
        unpack(fig_example_inputs("features")),
    output:
        **_table("table_4_1_bounding_boxes", "table_4_1", "4.1"),
    params:
        code=code_digest("figures"),
        examples=fig_example_params,
    log:
        log_path("figures", "table_bounding_boxes"),
    resources:
        mem_mb=500,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/table_bounding_boxes.py"


rule table_size_classes:
    input:
        manifest="results/dataset/manifest.tsv",
        feature_batches=feature_batch_indexes(),
    output:
        **_table("table_4_2_size_classes", "table_4_2", "4.2"),
    params:
        code=code_digest("figures"),
        thresholds=config["size_classes"]["thresholds_cm3"],
        preferred=lambda w: list(fig_example_objects().values()),
    log:
        log_path("figures", "table_size_classes"),
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/table_size_classes.py"


rule table_feature_vectors:
    input:
        matrices=expand("results/matrices/{vector}.parquet", vector=VECTORS),
    output:
        **_table("table_4_3_feature_vectors", "table_4_3", "4.3"),
    params:
        code=code_digest("figures"),
        vectors=VECTORS,
    log:
        log_path("figures", "table_feature_vectors"),
    resources:
        mem_mb=1000,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/table_feature_vectors.py"


rule table_decision_trees:
    input:
        runs=expand("results/learning/runs/{vector}/tree.json", vector=VECTORS),
    output:
        **_table("table_5_1_decision_trees", "table_5_1", "5.1"),
    params:
        code=code_digest("figures"),
        vectors=VECTORS,
    log:
        log_path("figures", "table_decision_trees"),
    resources:
        mem_mb=500,
        runtime=5,
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/table_decision_trees.py"

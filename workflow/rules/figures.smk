# Figures and tables of the dissertation, re-drawn from cached results.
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
        manifest=LAYOUT.manifest,
        feature_batches=feature_batch_indexes(),
    output:
        class_png=figure_files("instances_per_class")["png"],
        class_pdf=figure_files("instances_per_class")["pdf"],
        size_png=figure_files("instances_per_size_class")["png"],
        size_pdf=figure_files("instances_per_size_class")["pdf"],
        symmetry_png=figure_files("instances_per_symmetry")["png"],
        symmetry_pdf=figure_files("instances_per_symmetry")["pdf"],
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
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_dataset.py"


# ------------------------------------------------------------------ Chapter 4: example objects


rule fig_views:
    input:
        unpack(fig_example_inputs("cloud")),
    output:
        **_example_outputs("views", "views", "Figures 4.2-4.6: views and bounding box"),
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        examples=fig_example_params,
    log:
        log_path("figures", "fig_views"),
    resources:
        mem_mb=1000,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_views.py"


rule fig_distributions:
    input:
        unpack(fig_example_inputs("features")),
    output:
        **_example_outputs("distribution", "distributions", "Figures 4.8-4.58: shape distributions",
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
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_distributions.py"


rule fig_poly:
    input:
        unpack(_poly_inputs),
    output:
        **_example_outputs("poly", "poly", "Figures 4.59-4.63: Poly(5,5) surfaces"),
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        examples=fig_example_params,
    log:
        log_path("figures", "fig_poly"),
    resources:
        mem_mb=1000,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_poly.py"


rule fig_symmetry:
    input:
        cloud=lambda w: LAYOUT.cloud.format(object=fig_symmetry_object()),
        features=lambda w: LAYOUT.features.format(object=fig_symmetry_object()),
    output:
        directions_png=figure_files("symmetry_directions")["png"],
        directions_pdf=figure_files("symmetry_directions")["pdf"],
        symmetric_png=figure_files("symmetric_direction")["png"],
        symmetric_pdf=figure_files("symmetric_direction")["pdf"],
        nonsymmetric_png=figure_files("nonsymmetric_direction")["png"],
        nonsymmetric_pdf=figure_files("nonsymmetric_direction")["pdf"],
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        title=lambda w: f"{manifest()[fig_symmetry_object()]['class'].replace('_', ' ')} ({fig_symmetry_object()})",
    log:
        log_path("figures", "fig_symmetry"),
    resources:
        mem_mb=1500,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_symmetry.py"


# ------------------------------------------------------------------ Chapter 5: Figures 5.1-5.17


rule fig_models:
    input:
        summary=LAYOUT.learning_summary,
    output:
        png=[
            report(f"{figcat.figure_stem(s['number'], s['name'])}.png", caption=_caption("models"),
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
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_models.py"


rule fig_impact:
    input:
        tables=list(dict.fromkeys(LAYOUT.impact_table.format(**s) for s in FIG_IMPACT_SPECS)),
    output:
        png=[
            report(f"{figcat.figure_stem(s['number'], s['name'])}.png", caption=_caption("impact"),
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
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_impact.py"


rule fig_confusion:
    input:
        best=LAYOUT.best_models,
        runs=expand(LAYOUT.run_metrics, vector=VECTORS, model=MODELS),
    output:
        png=[
            report(f"{figcat.confusion_stem(v)}.png", caption=_caption("confusion"),
                   category="Beyond the dissertation", subcategory="Confusion matrices",
                   labels={"figure": figcat.CONFUSION_NUMBER, "vector": v})
            for v in VECTORS
        ],
        pdf=[f"{figcat.confusion_stem(v)}.pdf" for v in VECTORS],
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
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_confusion.py"


rule fig_invariance:
    input:
        report=LAYOUT.invariance,
    output:
        **figure_files("invariance"),
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
    log:
        log_path("figures", "fig_invariance"),
    resources:
        mem_mb=1000,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/fig_invariance.py"


# ------------------------------------------------------------------ tables (no style: never re-run by it)


rule table_classes:
    input:
        manifest=LAYOUT.manifest,
    output:
        **_table("classes"),
    params:
        code=code_digest("figures"),
        synthetic=SYNTHETIC,
    log:
        log_path("figures", "table_classes"),
    resources:
        mem_mb=500,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/table_classes.py"


rule table_bounding_boxes:
    input:
        unpack(fig_example_inputs("features")),
    output:
        **_table("bounding_boxes"),
    params:
        code=code_digest("figures"),
        examples=fig_example_params,
    log:
        log_path("figures", "table_bounding_boxes"),
    resources:
        mem_mb=500,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/table_bounding_boxes.py"


rule table_size_classes:
    input:
        manifest=LAYOUT.manifest,
        feature_batches=feature_batch_indexes(),
    output:
        **_table("size_classes"),
    params:
        code=code_digest("figures"),
        thresholds=config["size_classes"]["thresholds_cm3"],
        preferred=lambda w: list(fig_example_objects().values()),
    log:
        log_path("figures", "table_size_classes"),
    resources:
        mem_mb=1000,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/table_size_classes.py"


rule table_feature_vectors:
    input:
        matrices=expand(LAYOUT.matrix(), vector=VECTORS),
    output:
        **_table("feature_vectors"),
    params:
        code=code_digest("figures"),
        vectors=VECTORS,
    log:
        log_path("figures", "table_feature_vectors"),
    resources:
        mem_mb=1000,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/table_feature_vectors.py"


rule table_decision_trees:
    input:
        runs=expand(LAYOUT.run_metrics, vector=VECTORS, model=["tree"]),
    output:
        **_table("decision_trees"),
    params:
        code=code_digest("figures"),
        vectors=VECTORS,
    log:
        log_path("figures", "table_decision_trees"),
    resources:
        mem_mb=500,
        runtime=5,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/table_decision_trees.py"

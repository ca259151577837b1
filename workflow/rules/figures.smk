# Figures and tables of the dissertation, re-drawn from cached results.
#
# Every rule here reads results of the upstream stages and recomputes nothing. The style of all
# figures (config figures.style) reaches only these rules, through params, so changing a style
# key re-draws the figures and nothing else. Numbering follows the dissertation:
#   3.1-3.3 dataset; 4.2-4.6 views, 4.8-4.58 distributions, 4.59-4.63 Poly(5,5) surfaces of the
#   five example objects (config figures.example_objects); 4.64-4.66 symmetry; 5.1-5.9 model
#   comparisons; 5.10-5.17 attribute subtraction / singleton training; X.1 confusion matrices,
#   X.2 invariance. Tables 3.1, 4.1, 4.2, 4.3, 5.1 go to results/tables/ (CSV, Markdown, HTML).
# What each rule reads and writes is planned by cloudsig.plan.figures (from the figure
# catalogue, cloudsig.catalog.figures); reported() (common.smk) marks its files for the report.

from cloudsig.catalog import figures as figcat
from cloudsig.catalog.descriptors import DESCRIPTOR_NAMES as FIG_DESCRIPTORS

#: The input functions and params of the Chapter 4 examples (they wait for the manifest).
EXAMPLES = figplan.ExampleInputs(manifest, FIG_SLOTS, LAYOUT)
FIG_MODEL_SPECS = figcat.model_figures(MODELS)
FIG_IMPACT_SPECS = figcat.impact_figures(VECTORS)


# ------------------------------------------------------------------ Chapter 3: Figures 3.1-3.3


rule fig_dataset:
    input:
        manifest=LAYOUT.manifest,
        feature_batches=feature_batch_indexes(),
    output:
        class_png=reported(figplan.figure_files("instances_per_class"))["png"],
        class_pdf=reported(figplan.figure_files("instances_per_class"))["pdf"],
        size_png=reported(figplan.figure_files("instances_per_size_class"))["png"],
        size_pdf=reported(figplan.figure_files("instances_per_size_class"))["pdf"],
        symmetry_png=reported(figplan.figure_files("instances_per_symmetry"))["png"],
        symmetry_pdf=reported(figplan.figure_files("instances_per_symmetry"))["pdf"],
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
        unpack(EXAMPLES.clouds),
    output:
        **reported(figplan.example_files("views", "views", "Figures 4.2-4.6: views and bounding box", FIG_SLOTS)),
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        examples=EXAMPLES.params,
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
        unpack(EXAMPLES.features),
    output:
        **reported(figplan.example_files("distribution", "distributions", "Figures 4.8-4.58: shape distributions",
                                         FIG_SLOTS, FIG_DESCRIPTORS)),
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        examples=EXAMPLES.params,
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
        unpack(EXAMPLES.clouds_and_features),
    output:
        **reported(figplan.example_files("poly", "poly", "Figures 4.59-4.63: Poly(5,5) surfaces", FIG_SLOTS)),
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        examples=EXAMPLES.params,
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
        cloud=EXAMPLES.symmetry_cloud,
        features=EXAMPLES.symmetry_features,
    output:
        directions_png=reported(figplan.figure_files("symmetry_directions"))["png"],
        directions_pdf=reported(figplan.figure_files("symmetry_directions"))["pdf"],
        symmetric_png=reported(figplan.figure_files("symmetric_direction"))["png"],
        symmetric_pdf=reported(figplan.figure_files("symmetric_direction"))["pdf"],
        nonsymmetric_png=reported(figplan.figure_files("nonsymmetric_direction"))["png"],
        nonsymmetric_pdf=reported(figplan.figure_files("nonsymmetric_direction"))["pdf"],
    params:
        code=code_digest("figures"),
        style=FIG_STYLE,
        title=EXAMPLES.symmetry_title,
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
        **reported(figplan.spec_files(FIG_MODEL_SPECS, "models", "Figures 5.1-5.9: model comparison", ["title"])),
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
        **reported(figplan.spec_files(FIG_IMPACT_SPECS, "impact", "Figures 5.10-5.17: feature impact",
                                      ["analysis", "vector", "metric"])),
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
        **reported(figplan.confusion_files(VECTORS)),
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
        **reported(figplan.figure_files("invariance")),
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
        **reported(figplan.table_files("classes")),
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
        unpack(EXAMPLES.features),
    output:
        **reported(figplan.table_files("bounding_boxes")),
    params:
        code=code_digest("figures"),
        examples=EXAMPLES.params,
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
        **reported(figplan.table_files("size_classes")),
    params:
        code=code_digest("figures"),
        thresholds=config["size_classes"]["thresholds_cm3"],
        preferred=EXAMPLES.object_ids,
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
        **reported(figplan.table_files("feature_vectors")),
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
        **reported(figplan.table_files("decision_trees")),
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

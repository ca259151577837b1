# Phase 1a (Chapter 3): the validated object table, the embedded meshes, the contact sheet.


# The embedded dataset's objects are known at parse time: one job writes all meshes (cheap,
# one process). A folder dataset is validated first by a checkpoint, which the per-object DAG
# is then built from (bad objects fail or are excluded there).
if SYNTHETIC:

    rule manifest:
        output:
            manifest=LAYOUT.manifest,
            excluded=LAYOUT.excluded,
            meshes=mesh_outputs(),
        params:
            code=code_digest("dataset"),
            dataset=config["dataset"],
            seed=config["seed"],
        log:
            log_path("dataset", "manifest"),
        benchmark:
            LAYOUT.benchmark("manifest")
        threads: 1
        resources:
            mem_mb=1000,
            runtime=30,
        priority: STUDY_PRIORITY
        conda:
            "../../envs/cloudsig.yaml"
        script:
            "../scripts/manifest.py"

else:

    checkpoint manifest:
        output:
            manifest=LAYOUT.manifest,
            excluded=LAYOUT.excluded,
        params:
            dataset=config["dataset"],
            seed=config["seed"],
            listing=listing_digest(),
            code=code_digest("dataset"),
        log:
            log_path("dataset", "manifest"),
        benchmark:
            LAYOUT.benchmark("manifest")
        threads: 1
        resources:
            mem_mb=1000,
            runtime=30,
        priority: STUDY_PRIORITY
        conda:
            "../../envs/cloudsig.yaml"
        script:
            "../scripts/manifest.py"


rule contact_sheet:
    input:
        manifest=LAYOUT.manifest,
    output:
        png=LAYOUT.contact_sheet("png"),
        pdf=LAYOUT.contact_sheet("pdf"),
    params:
        code=code_digest("figures"),
        units=config["dataset"]["units"],
        seed=config["seed"],
    log:
        log_path("dataset", "contact_sheet"),
    benchmark:
        LAYOUT.benchmark("contact_sheet")
    threads: 1
    resources:
        mem_mb=1000,
        runtime=10,
    priority: STUDY_PRIORITY
    conda:
        "../../envs/cloudsig.yaml"
    script:
        "../scripts/contact_sheet.py"

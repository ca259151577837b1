# Phase 1b (Sections 3.2-3.4): one point cloud per object, sampled or scanned and registered.
# One job per batch of objects (cloudsig.batches), one process for the whole batch; each object
# still gets its own file, so one object's cloud can be asked for as a target. The batch's
# index (its objects' files) is what the features job of the batch takes as input: one input a
# batch keeps the DAG of a large dataset small (cloudsig.batches.write_batch_index).
# Inputs and the tracking of a folder dataset's files: common.smk, cloud_batch_inputs.


for batch in BATCHES:

    rule:
        name:
            f"cloud_{batch.name}"
        input:
            **cloud_batch_inputs(batch),
        output:
            index=batch_index("clouds", batch),
            clouds=[LAYOUT.cloud.format(object=o) for o in batch.objects],
        params:
            batch=batch.name,
            progress_plan=PROGRESS_PLAN,
            objects=list(batch.objects),
            rows=batch_rows(batch),
            raw_files=raw_files_digest(batch),
            cloud=config["cloud"],
            units=config["dataset"]["units"],
            max_bytes=max_file_bytes(config["dataset"]),
            on_bad_object=config["dataset"]["on_bad_object"],
            code=code_digest("cloud"),
        log:
            log_path("clouds", batch.name),
        benchmark:
            LAYOUT.benchmark("cloud", batch.name)
        group:
            "per_object"
        threads: 1
        resources:
            mem_mb=500 + config["cloud"]["n_points"] // 1000,
            runtime=batch_runtime(batch),
        priority: STUDY_PRIORITY
        conda:
            "../../envs/cloudsig.yaml"
        script:
            "../scripts/cloud.py"

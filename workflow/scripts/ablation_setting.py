"""Rule ablation_setting: every object's distributions and curve fits re-computed with one
(population, bins) setting, and the fixed model evaluated on both vectors (each row with its
accuracy's SE, interval and per-fold accuracies, so that rule ablation can pair the settings)."""

from _glue import run


def main(snakemake):
    import json
    import os
    import time

    from cloudsig.atomic import atomic_write_text
    from cloudsig.batches import indexed_files
    from cloudsig.data.io import read_ply_points
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.learning.ablation import (
        cap_per_class,
        evaluate_vectors,
        parse_setting,
        recompute_distributions,
        training_documents,
        uniform_setting,
        with_setting,
    )
    from cloudsig.provenance import code_version

    settings = snakemake.params.ablation
    sampling_rate, bins = parse_setting(snakemake.wildcards.setting)
    params = with_setting(snakemake.params.features, sampling_rate, bins)
    documents = [read_feature_document(path) for path in indexed_files(snakemake.input.feature_batches)]
    documents, evaluation = training_documents([d for d in documents if "excluded" not in d],
                                               snakemake.params.evaluation)
    documents = cap_per_class(documents, settings["max_per_class"])
    start = time.perf_counter()
    feature_seconds, recomputed = 0.0, []
    for document in documents:
        points = read_ply_points(snakemake.params.cloud_pattern.format(object=document["object_id"]))
        seed = int(snakemake.params.object_seeds[document["object_id"]])
        changed, seconds = recompute_distributions(document, points, params, seed)
        feature_seconds += seconds
        recomputed.append(changed)
    rows = evaluate_vectors(recomputed, snakemake.params.vectors, settings["model"],
                            snakemake.params.model_hyperparameters, evaluation,
                            int(snakemake.params.seed))
    result = {
        "setting": snakemake.wildcards.setting,
        "sampling_rate": sampling_rate,
        "bins": bins,
        "n_objects": len(recomputed),
        "run_setting": uniform_setting(snakemake.params.features),
        "evaluation": evaluation,
        "feature_seconds": feature_seconds,
        "feature_seconds_per_object": feature_seconds / max(len(recomputed), 1),
        "wall_seconds": time.perf_counter() - start,
        "load_average": os.getloadavg()[0],
        "rows": rows,
        "provenance": {"stage": "ablation", "code": code_version(), "seed": snakemake.params.seed,
                       "parameters": params, "ablation": settings},
    }
    atomic_write_text(snakemake.output.result, json.dumps(result, indent=1, sort_keys=True))


run(snakemake, main)  # noqa: F821

"""Rule ablation_population: every object's distributions and curve fits re-computed at one
population (tuples per point), each population's tuples binned at every bin count of the grid,
and the fixed model evaluated on both vectors for each setting (each row with its accuracy's
SE, interval and per-fold accuracies, so that rule ablation can pair the settings). The run's
own setting is not re-computed: its rows are evaluated on the run's own feature documents."""

from _glue import run


def main(snakemake):
    import json
    import os
    import time

    from cloudsig.atomic import atomic_write_text
    from cloudsig.batches import indexed_files
    from cloudsig.data.io import read_ply_points
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.learning.analyses.ablation import (
        cap_per_class,
        evaluate_vectors,
        own_feature_seconds,
        parse_population,
        recompute_population,
        setting_name,
        training_documents,
        uniform_setting,
        with_setting,
    )
    from cloudsig.progress import Progress
    from cloudsig.provenance import code_version

    settings = snakemake.params.ablation
    sampling_rate = parse_population(snakemake.wildcards.population)
    run_setting = uniform_setting(snakemake.params.features)
    names = {int(b): setting_name(sampling_rate, b) for b in settings["bins"]}
    own = [b for b, name in names.items() if name == run_setting]
    recomputed_bins = [b for b in names if b not in own]
    documents = [read_feature_document(path) for path in indexed_files(snakemake.input.feature_batches)]
    documents, evaluation = training_documents([d for d in documents if "excluded" not in d],
                                               snakemake.params.evaluation)
    documents = cap_per_class(documents, settings["max_per_class"])
    start = time.perf_counter()
    by_bins = {b: [] for b in names}
    seconds = {b: 0.0 for b in names}
    job = f"ablation_population {snakemake.wildcards.population}"
    recomputing = Progress(f"{job} features", len(documents) if recomputed_bins else 0, "object")
    for document in documents:
        if recomputed_bins:
            points = read_ply_points(snakemake.params.cloud_pattern.format(object=document["object_id"]))
            seed = int(snakemake.params.object_seeds[document["object_id"]])
            for b, (changed, cost) in recompute_population(document, points, snakemake.params.features,
                                                           sampling_rate, recomputed_bins, seed).items():
                by_bins[b].append(changed)
                seconds[b] += cost
            recomputing.step(document["object_id"])
        for b in own:
            by_bins[b].append(document)
            seconds[b] += own_feature_seconds(document)
    results = []
    evaluating = Progress(job, len(names), "setting")
    for b, name in names.items():
        rows = evaluate_vectors(by_bins[b], snakemake.params.vectors, settings["model"],
                                snakemake.params.model_hyperparameters, evaluation,
                                int(snakemake.params.seed), progress_label=f"{job} {name}")
        evaluating.step(name)
        results.append({
            "setting": name,
            "sampling_rate": sampling_rate,
            "bins": b,
            "n_objects": len(by_bins[b]),
            "features_reused": b in own,
            "feature_seconds": seconds[b],
            "feature_seconds_per_object": seconds[b] / max(len(by_bins[b]), 1),
            "rows": rows,
            "parameters": with_setting(snakemake.params.features, sampling_rate, b),
        })
    result = {
        "population": snakemake.wildcards.population,
        "sampling_rate": sampling_rate,
        "run_setting": run_setting,
        "evaluation": evaluation,
        "settings": results,
        "wall_seconds": time.perf_counter() - start,
        "load_average": os.getloadavg()[0],
        "provenance": {"stage": "ablation", "code": code_version(), "seed": snakemake.params.seed,
                       "parameters": snakemake.params.features, "ablation": settings},
    }
    atomic_write_text(snakemake.output.result, json.dumps(result, indent=1, sort_keys=True))


run(snakemake, main)  # noqa: F821

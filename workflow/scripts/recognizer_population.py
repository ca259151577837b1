"""Rules recognizer_population_<batch>: each object of a batch gets its ten descriptors
re-computed at one population setting (cloudsig.features.populations), for the recognizer's
candidate vectors marked with it."""

from _glue import run


def main(snakemake):
    import json
    import os
    import time

    from cloudsig.atomic import atomic_write_text
    from cloudsig.batches import indexed_files
    from cloudsig.catalog.descriptors import parse_setting
    from cloudsig.data.io import read_ply_points
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.features.populations import descriptors_at_population
    from cloudsig.progress import Progress
    from cloudsig.provenance import code_version

    setting = snakemake.wildcards.setting
    sampling_rate, bins = parse_setting(setting)
    params = snakemake.params
    documents = [d for d in map(read_feature_document, indexed_files([snakemake.input.features]))
                 if "excluded" not in d]
    progress = Progress(f"{snakemake.rule} {setting}", len(documents), "object")
    start = time.perf_counter()
    descriptors, seconds = {}, 0.0
    for document in documents:
        object_id = document["object_id"]
        points = read_ply_points(params.cloud_pattern.format(object=object_id))
        computed, cost = descriptors_at_population(points, params.features, sampling_rate, [bins],
                                                   int(params.object_seeds[object_id]))[bins]
        descriptors[object_id] = computed
        seconds += cost
        progress.step(object_id)
    result = {
        "setting": setting, "sampling_rate": sampling_rate, "bins": bins, "descriptors": descriptors,
        "feature_seconds": seconds, "wall_seconds": time.perf_counter() - start,
        "load_average": os.getloadavg()[0],
        "provenance": {"stage": "population", "code": code_version(), "parameters": params.features,
                       "setting": setting},
    }
    atomic_write_text(snakemake.output.descriptors, json.dumps(result, sort_keys=True))


run(snakemake, main)  # noqa: F821

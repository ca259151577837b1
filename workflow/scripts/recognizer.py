"""Rule recognizer: choose, estimate, fit and save the recognizer (cloudsig.recognizer.training)."""

from _glue import run


def main(snakemake):
    import json

    from cloudsig.batches import indexed_files
    from cloudsig.features.extraction import read_feature_document
    from cloudsig.features.populations import attach_population, merged_populations
    from cloudsig.recognizer.training import save_recognizer, train_recognizer

    documents = [d for d in map(read_feature_document, indexed_files(snakemake.input.feature_batches))
                 if "excluded" not in d]
    parts = []
    for path in snakemake.input.populations:
        with open(path, encoding="utf-8") as handle:
            parts.append((path, json.load(handle)))
    for setting, population in merged_populations(parts).items():
        documents = attach_population(documents, population, f"the {setting} files of rule recognizer_population")
    params = snakemake.params
    estimator, metadata, report = train_recognizer(
        documents, params.settings, params.hyperparameters, params.seed, jobs=snakemake.threads,
        on_bad_object=params.on_bad_object, run_setting=params.run_setting,
    )
    pipeline = {"features": params.features, "cloud": params.cloud, "units": params.units,
                "max_bytes": params.max_bytes}
    save_recognizer(estimator, metadata, report, pipeline, params.dataset, params.config_digest,
                    snakemake.output.model, snakemake.output.report)


run(snakemake, main)  # noqa: F821

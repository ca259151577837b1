"""Rule final_model: the best model of one vector retrained on all data, saved for `cloudsig predict`."""

from _glue import run


def main(snakemake):
    from cloudsig.recognizer.final_model import train_final_model

    train_final_model(
        matrix_path=snakemake.input.matrix,
        best_path=snakemake.input.best,
        vector=snakemake.wildcards.vector,
        hyperparameters=snakemake.params.hyperparameters,
        seed=snakemake.params.seed,
        pipeline={
            "features": snakemake.params.features,
            "cloud": snakemake.params.cloud,
            "units": snakemake.params.units,
            "max_bytes": snakemake.params.max_bytes,
        },
        output_path=snakemake.output.model,
        predictions_paths=list(snakemake.input.predictions),
        confidence_settings=snakemake.params.confidence,
        card={"evaluation": snakemake.params.evaluation, "dataset": snakemake.params.dataset,
              "config_digest": snakemake.params.config_digest},
    )


run(snakemake, main)  # noqa: F821

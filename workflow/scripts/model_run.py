"""Rule model_run: one model cross-validated (or held out) on one feature vector (5.2)."""

from _glue import run


def main(snakemake):
    from cloudsig.learning.study import run_and_write
    from cloudsig.provenance import code_version

    run_and_write(
        matrix_path=snakemake.input.matrix,
        model=snakemake.wildcards.model,
        hyperparameters=snakemake.params.hyperparameters,
        evaluation=snakemake.params.evaluation,
        seed=snakemake.params.seed,
        threads=snakemake.threads,
        metrics_path=snakemake.output.metrics,
        predictions_path=snakemake.output.predictions,
        base_layers_path=snakemake.input.get("base_layers"),
        provenance={
            "stage": "model_run",
            "vector": snakemake.wildcards.vector,
            "code": code_version(),
            "seed": snakemake.params.seed,
        },
    )


run(snakemake, main)  # noqa: F821

"""Rule impact_run: the best classifier without one group (5.3.2) or with it alone (5.3.3)."""

from _glue import run


def main(snakemake):
    from cloudsig.study import impact_run

    impact_run(
        matrix_path=snakemake.input.matrix,
        best_path=snakemake.input.best,
        vector=snakemake.wildcards.vector,
        analysis=snakemake.wildcards.analysis,
        group=snakemake.wildcards.group,
        hyperparameters=snakemake.params.hyperparameters,
        evaluation=snakemake.params.evaluation,
        seed=snakemake.params.seed,
        threads=snakemake.threads,
        output_path=snakemake.output.metrics,
    )


run(snakemake, main)  # noqa: F821

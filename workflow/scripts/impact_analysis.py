"""Rule impact_analysis: the best classifier without each group (5.3.2) or with it alone (5.3.3)."""

from _glue import run


def main(snakemake):
    from cloudsig.learning.study import impact_analysis

    impact_analysis(
        matrix_path=snakemake.input.matrix,
        best_path=snakemake.input.best,
        vector=snakemake.wildcards.vector,
        analysis=snakemake.wildcards.analysis,
        groups=snakemake.params.groups,
        hyperparameters=snakemake.params.hyperparameters,
        evaluation=snakemake.params.evaluation,
        seed=snakemake.params.seed,
        threads=snakemake.threads,
        table_path=snakemake.output.table,
        details_path=snakemake.output.details,
    )


run(snakemake, main)  # noqa: F821

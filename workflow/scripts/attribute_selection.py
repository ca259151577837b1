"""Rule attribute_selection: top tree attributes and the information-gain ranking (5.3.1)."""

from _glue import run


def main(snakemake):
    from cloudsig.learning.study import attribute_selection

    attribute_selection(
        snakemake.input.matrix,
        snakemake.params.hyperparameters,
        snakemake.params.seed,
        snakemake.output.selection,
        snakemake.output.ranking,
        snakemake.output.groups,
    )


run(snakemake, main)  # noqa: F821

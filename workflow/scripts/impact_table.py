"""Rule impact_table: one analysis of one vector as a table, with changes against the full vector."""

from _glue import run


def main(snakemake):
    from cloudsig.study import impact_table

    impact_table(snakemake.input.full, snakemake.input.runs, snakemake.wildcards.vector, snakemake.output.table)


run(snakemake, main)  # noqa: F821

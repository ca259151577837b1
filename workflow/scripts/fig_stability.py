"""Rule fig_stability: the coefficient-stability report as a figure (median noise share per
descriptor and fit family)."""

from _glue import run


def main(snakemake):
    import pandas as pd

    from cloudsig.figures.reports import plot_stability

    plot_stability(pd.read_csv(snakemake.input.groups), snakemake.output.figure, snakemake.params.style)


run(snakemake, main)  # noqa: F821

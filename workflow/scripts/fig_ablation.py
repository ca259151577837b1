"""Rule fig_ablation: the population x bins ablation as a figure (accuracy per vector, cost)."""

from _glue import run


def main(snakemake):
    import pandas as pd

    from cloudsig.figures.reports import plot_ablation

    plot_ablation(pd.read_csv(snakemake.input.csv), snakemake.output.png, snakemake.params.style)


run(snakemake, main)  # noqa: F821

"""Rule fig_invariance: the measured invariance report as a figure (beyond the dissertation)."""

from _glue import run


def main(snakemake):
    import pandas as pd

    from cloudsig.figures.learning import plot_invariance

    plot_invariance(pd.read_csv(snakemake.input.report), [snakemake.output.png, snakemake.output.pdf],
                    snakemake.params.style)


run(snakemake, main)  # noqa: F821

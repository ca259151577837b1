"""Rule learning_summary: one row per (vector, model) run."""

from _glue import run


def main(snakemake):
    from cloudsig.learning.study import write_summary

    write_summary(snakemake.input.runs, snakemake.output.summary)


run(snakemake, main)  # noqa: F821

"""Rule best_models: each vector's best classifier by the stated rule (5.3)."""

from _glue import run


def main(snakemake):
    from cloudsig.learning.study import write_best_models

    write_best_models(snakemake.input.summary, snakemake.output.best, snakemake.params.rule,
                      run_paths=snakemake.input.runs)


run(snakemake, main)  # noqa: F821

"""Rule fig_models: accuracy and weighted ROC area of the models on both vectors (5.1-5.9)."""

from _glue import run


def main(snakemake):
    import pandas as pd

    from cloudsig.figures.learning import plot_model_bars

    summary = pd.read_csv(snakemake.input.summary)
    for spec, png, pdf in zip(snakemake.params.specs, snakemake.output.png, snakemake.output.pdf):
        plot_model_bars(summary, spec["models"], spec["metric"], f"Figure {spec['number']}: {spec['title']}",
                        [png, pdf], snakemake.params.style, vectors=snakemake.params.vectors)


run(snakemake, main)  # noqa: F821
